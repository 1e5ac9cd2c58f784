//! Tests of the tractor tank-semitrailer in motion (docs/model.md section 8), each against a fact
//! independent of the dynamic model: section 3's quasi-static model of the same parameters, the
//! closed-form linear steady state, kinematics, and statics.

use tanker_slosh::articulated::equations::idx;
use tanker_slosh::articulated::model::linear_steady_state;
use tanker_slosh::articulated::{ArticulatedConfig, ArticulatedParams, Inputs, Model, ModelState};
use tanker_slosh::quasi_static::{Method, Scenario};
use tanker_slosh::{LiquidModel, Mode, TankPreset, G};

const TANK: TankPreset = TankPreset::T3;

fn config(mode: Mode, liquid: LiquidModel) -> ArticulatedConfig {
    let mut c = ArticulatedConfig {
        mode,
        liquid,
        tank: TANK.section(),
        ..ArticulatedConfig::default()
    };
    c.solver.tolerance = 1e-12;
    c
}

fn scenario(v: &ArticulatedParams, fills: [f64; 4], method: Method) -> Scenario {
    Scenario {
        fills,
        ..Scenario::new(v.roll, TANK, fills[0], method)
    }
}

/// Simulates until the state settles (max change over 1 s below `tol` relative), returns the model.
fn settle(mut m: Model, tol: f64, max_time: f64) -> Model {
    let mut last = *m.state();
    while m.time() < max_time {
        for _ in 0..10 {
            m.step(0.1).unwrap();
        }
        let x = *m.state();
        let scale = x.amax().max(1e-300);
        if (x - last).amax() <= tol * scale {
            return m;
        }
        last = x;
    }
    panic!("did not settle within {max_time} s: {:?}", m.state());
}

/// The quasi-static equilibrium (section 3) at lateral acceleration `a_g` [g]: the path is
/// parameterised by th_s3, so the th_s3 giving `a_g` is found by the secant method.
fn quasi_static_at(sc: &Scenario, a_g: f64) -> [f64; 6] {
    let (mut p0, mut p1) = (0.0, 1e-3);
    let eq = |p: f64| sc.equilibrium_at(p).unwrap().expect("on the path");
    let (mut a0, mut a1) = (0.0, eq(p1).a_y);
    for _ in 0..50 {
        let p2 = p1 + (a_g - a1) * (p1 - p0) / (a1 - a0);
        (p0, a0, p1) = (p1, a1, p2);
        a1 = eq(p1).a_y;
        if (a1 - a_g).abs() < 1e-15 {
            break;
        }
    }
    eq(p1).roll
}

/// Section 8's yaw-plane geometry reproduces section 3's loads (9) by statics, at any fills:
/// independent fact = `quasi_static::Scenario::loads`, computed from kappa_t, kappa_L, kappa_fr.
#[test]
fn stations_reproduce_section_3_loads() {
    let v = ArticulatedParams::paper();
    for fills in [
        [0.0; 4],
        [1.0; 4],
        [0.5; 4],
        [0.8, 0.0, 0.8, 0.5],
        [0.1, 0.9, 0.3, 0.0],
    ] {
        let m = Model::with_inputs(
            config(Mode::Vehicle, LiquidModel::Rigid),
            Inputs {
                fills,
                ..Inputs::default()
            },
        )
        .unwrap();
        let ld = scenario(&v, fills, Method::Ordinary).loads().unwrap();
        let b = m.bodies();
        for i in 0..3 {
            assert!(
                (b.w_axle[i] - ld.w[i]).abs() <= 1e-9 * ld.w[i],
                "{fills:?} axle {i}: {} vs {}",
                b.w_axle[i],
                ld.w[i]
            );
        }
        assert!(
            (b.w_5 - ld.w_5).abs() <= 1e-9 * ld.w_5,
            "{fills:?}: W_5 {} vs {}",
            b.w_5,
            ld.w_5
        );
    }
}

/// Check 1 of section 8: roll plane, rigid cargo, constant a_y = 0.02 g: the six steady roll angles
/// equal section 3's ordinary-truck equilibrium within 1e-3 relative, and the difference (from the
/// small-angle forms of section 3) falls like a_y^2.
#[test]
fn roll_plane_steady_state_is_the_quasi_static_equilibrium() {
    let v = ArticulatedParams::paper();
    for fills in [[0.5; 4], [0.8, 0.0, 0.8, 0.5], [1.0; 4]] {
        let sc = scenario(&v, fills, Method::Ordinary);
        let mut errs = Vec::new();
        for a_g in [0.02, 0.01] {
            let inputs = Inputs {
                a_y: a_g * G,
                fills,
                ..Inputs::default()
            };
            let m = settle(
                Model::with_inputs(config(Mode::RollPlane, LiquidModel::Rigid), inputs).unwrap(),
                1e-11,
                200.0,
            );
            let qs = quasi_static_at(&sc, a_g);
            let x = m.state();
            let dynamic = [
                x[idx::S],
                x[idx::S + 1],
                x[idx::S + 2],
                x[idx::U],
                x[idx::U + 1],
                x[idx::U + 2],
            ];
            let rel = (0..6)
                .map(|i| ((dynamic[i] - qs[i]) / qs[i]).abs())
                .fold(0.0, f64::max);
            println!("fills {fills:?} a_y {a_g} g: dynamic {dynamic:?}\n  quasi-static {qs:?}\n  largest relative difference {rel:.3e}");
            errs.push(rel);
        }
        assert!(errs[0] < 1e-3, "{fills:?}: {}", errs[0]);
        let order = (errs[0] / errs[1]).log2();
        println!(
            "fills {fills:?}: difference ratio 0.02 g / 0.01 g = {:.3} (order {order:.3})",
            errs[0] / errs[1]
        );
        assert!(
            (order - 2.0).abs() < 0.1,
            "{fills:?}: the difference falls with order {order}, not 2"
        );
    }
}
