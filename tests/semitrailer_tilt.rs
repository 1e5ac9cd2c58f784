use tanker_slosh::quasi_static::{Method, Scenario, SemitrailerParams};
use tanker_slosh::rollover::tilt_table::semitrailer_tilt_table;
use tanker_slosh::TankPreset;

#[test]
fn explore() {
    for method in [Method::QuasiStatic, Method::Ordinary] {
        for fill in [0.0, 0.3, 0.5, 0.6, 0.8, 1.0] {
            let sc = Scenario::new(SemitrailerParams::default(), TankPreset::T3, fill, method);
            let t = semitrailer_tilt_table(&sc).unwrap();
            println!(
                "{:?} fill {fill}: angle {:.6} deg tan {:.6} steady {:.6} rigid {:.6} h {:.4} first {:?} lifted {:?} last {:?} seq {:?} roll {:?} validity {:?}",
                method,
                t.angle.to_degrees(),
                t.tan_tilt(),
                t.steady_turn,
                t.rigid_t_over_2h,
                t.cg_height,
                t.first_lift.map(|(a, th)| (a, th.to_degrees())),
                t.lifted_axles(),
                t.last_lift_axle(),
                t.threshold.lift_sequence.iter().map(|e| (e.axle, e.a_y, e.lift)).collect::<Vec<_>>(),
                t.threshold.at.roll,
                t.validity()
            );
        }
    }
}
