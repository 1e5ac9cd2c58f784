//! The C ABI's single unit through the wheel lift (tanker_lift_*, docs/model.md section 11): a
//! lane change past the first lift with unilateral contact and Magic Formula tyres (1.3 times
//! the amplitude that takes section 5's model to |LTR| = 1, tests/fmi2_wheel_lift.rs's) through
//! tanker_lift_step equals the core's `LiftModel` bit for bit (the face adds nothing), and a step
//! that fails leaves the model as it was.

use std::ptr;

use tanker_slosh::capi::*;
use tanker_slosh::tyre::{Tyres, TyresPerSide};
use tanker_slosh::vehicle::lift::{Contact, Drive, LiftConfig, LiftModel, Phase};
use tanker_slosh::{Inputs, Model, ModelConfig};

#[test]
fn c_lift_run_equals_the_core_bit_for_bit() {
    let mut p = std::mem::MaybeUninit::<TankerParams>::uninit();
    assert_eq!(
        tanker_params_default(p.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    let p = unsafe { p.assume_init() };
    let mut c = std::mem::MaybeUninit::<TankerLiftConfig>::uninit();
    assert_eq!(
        tanker_lift_config_default(c.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    let mut c = unsafe { c.assume_init() };
    c.contact = TankerContact::TankerContactUnilateral;
    c.tyres = TankerTyres::TankerTyresMagicFormula;
    c.road_friction = 1.0;
    let mut u = TankerInputs {
        steer: 0.0,
        a_y: 0.0,
        fill: 0.6,
    };
    let mut h: *mut TankerLiftModel = ptr::null_mut();
    assert_eq!(tanker_lift_new(&p, &u, &c, &mut h), TankerStatus::TankerOk);
    let lift = LiftConfig {
        contact: Contact::Unilateral,
        tyres: Tyres::MagicFormula,
        road_friction: 1.0,
        tyres_per_side: TyresPerSide::default(),
    };
    let mut m = LiftModel::new(ModelConfig::default(), lift, 0.6).unwrap();
    m.set_state(0.0, [0.0; 8], Phase::Contact, Drive::default())
        .unwrap();
    // 1.3 times the amplitude that takes section 5's model to |LTR| = 1 (0.5 Hz single sine).
    let sine = |amp: f64, t: f64| {
        if t < 2.0 {
            amp * (std::f64::consts::PI * t).sin()
        } else {
            0.0
        }
    };
    let mut probe = Model::with_inputs(
        ModelConfig::default(),
        Inputs {
            fill: 0.6,
            ..Inputs::default()
        },
    )
    .unwrap();
    let mut peak = 0.0f64;
    for k in 0..400 {
        probe
            .set_inputs(Inputs {
                steer: sine(0.02, k as f64 * 0.01),
                a_y: 0.0,
                fill: 0.6,
            })
            .unwrap();
        probe.step(0.01).unwrap();
        peak = peak.max(probe.outputs().load_transfer_ratio.abs());
    }
    let amp = 1.3 * 0.02 / peak;
    let mut o = std::mem::MaybeUninit::<TankerLiftOutputs>::uninit();
    let mut lifted = false;
    for k in 0..600 {
        let t = k as f64 * 0.01;
        u.steer = sine(amp, t);
        assert_eq!(
            tanker_lift_step(h, 0.01, &u, o.as_mut_ptr()),
            TankerStatus::TankerOk
        );
        let o = unsafe { o.assume_init() };
        m.set_drive(Drive {
            steer: u.steer,
            ..Drive::default()
        })
        .unwrap();
        m.step(0.01).unwrap();
        let (w, lo, uo) = (m.outputs(), m.outputs(), m.unit_outputs());
        let got = [
            o.unit.time,
            o.unit.roll_angle,
            o.unit.slosh_force,
            o.unit.load_transfer_ratio,
            o.unit.lateral_acceleration,
            o.unit_roll,
            o.lift_height[0],
            o.lift_height[1],
            o.impact_energy_loss,
        ];
        let want = [
            w.time,
            uo.roll_angle,
            uo.slosh_force,
            uo.load_transfer_ratio,
            uo.lateral_acceleration,
            lo.unit_roll,
            lo.lift_height[0],
            lo.lift_height[1],
            m.impact_energy_loss(),
        ];
        assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "t = {t}");
        assert_eq!(
            (o.rolled_over, o.sliding, o.unit.valid, o.unit.wheel_lift),
            (
                lo.rolled_over as i32,
                lo.sliding as i32,
                uo.valid as i32,
                uo.wheel_lift as i32
            )
        );
        assert_eq!((o.lifts, o.landings), (m.lifts(), m.landings()));
        assert_eq!(o.lift_height[2], 0.0);
        lifted |= o.lift_height[0] > 0.0;
    }
    assert!(lifted, "the lane change lifts no wheel");
    // A bad input fails and changes nothing.
    let mut before = std::mem::MaybeUninit::<TankerLiftOutputs>::uninit();
    assert_eq!(
        tanker_lift_outputs(h, before.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    u.fill = 1.5;
    assert_eq!(
        tanker_lift_step(h, 0.01, &u, ptr::null_mut()),
        TankerStatus::TankerInvalidArgument
    );
    let msg = unsafe { std::ffi::CStr::from_ptr(tanker_lift_last_error(h)) }
        .to_string_lossy()
        .into_owned();
    assert!(msg.contains("fill"), "{msg}");
    let mut after = std::mem::MaybeUninit::<TankerLiftOutputs>::uninit();
    assert_eq!(
        tanker_lift_outputs(h, after.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    assert_eq!(unsafe { before.assume_init() }, unsafe {
        after.assume_init()
    });
    tanker_lift_free(h);
}

fn default_params() -> TankerParams {
    let mut p = std::mem::MaybeUninit::<TankerParams>::uninit();
    assert_eq!(
        tanker_params_default(p.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    unsafe { p.assume_init() }
}

fn last_error() -> String {
    unsafe { std::ffi::CStr::from_ptr(tanker_last_error()) }
        .to_string_lossy()
        .into_owned()
}

/// tanker_tilt is the core's tilt table bit for bit; a rigid vehicle (suspension 1e8 N m/rad,
/// rigid liquid) lifts at the closed form T / (2 h) within 1%; the paper's soft truck with
/// sloshing liquid lifts earlier than with rigid liquid; a bad rate is refused by name.
#[test]
fn c_tilt_table_is_the_core_and_a_rigid_vehicle_lifts_at_t_over_2h() {
    use tanker_slosh::rollover::tilt_table::tilt_table;
    let rate = 0.25f64.to_radians();
    let p = default_params();
    let mut t = std::mem::MaybeUninit::<TankerTilt>::uninit();
    assert_eq!(
        tanker_tilt(&p, 0.6, rate, t.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    let t = unsafe { t.assume_init() };
    let core = tilt_table(ModelConfig::default(), 0.6, rate).unwrap();
    assert_eq!(t.angle.to_bits(), core.angle.to_bits());
    assert_eq!(t.roll_angle.to_bits(), core.roll_angle.to_bits());
    assert_eq!(t.tan_tilt, t.angle.tan());
    assert_eq!(t.rigid_t_over_2h, core.rigid_t_over_2h);
    // The paper's soft truck with sloshing liquid leaves the model's range before the lift (the
    // pendulum past 0.5 rad), as the core says; the face reports where and why.
    let (at, why) = core
        .left_validity
        .expect("the sloshing ramp leaves the range");
    assert_eq!(t.valid, 0);
    assert_eq!(t.invalid_angle.to_bits(), at.to_bits());
    let reason = unsafe { std::ffi::CStr::from_ptr(t.invalid_reason.as_ptr()) };
    assert_eq!(reason.to_str().unwrap(), why);
    assert!(why.contains("pendulum"), "{why}");
    let mut rigid = p;
    rigid.rigid_liquid = 1;
    rigid.truck.roll_stiffness = 1e8;
    rigid.truck.roll_damping = 1e6;
    let mut r = std::mem::MaybeUninit::<TankerTilt>::uninit();
    assert_eq!(
        tanker_tilt(&rigid, 0.6, rate, r.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    let r = unsafe { r.assume_init() };
    // The closed form from the parameters alone: T / (2 h) with h the whole vehicle's centre of
    // gravity at rest (the core's rest properties give h; T is the track).
    assert!(
        (r.tan_tilt / r.rigid_t_over_2h - 1.0).abs() < 0.01,
        "rigid vehicle: tan {} against T/(2h) {}",
        r.tan_tilt,
        r.rigid_t_over_2h
    );
    assert!((r.rigid_t_over_2h - p.truck.track_width / (2.0 * r.cg_height)).abs() < 1e-12);
    assert_eq!(
        r.valid, 1,
        "the rigid vehicle stays inside the model's range"
    );
    assert!(r.invalid_angle.is_nan() && r.invalid_reason[0] == 0);
    assert!(
        t.tan_tilt < 0.9 * r.tan_tilt,
        "soft sloshing {} against rigid {}",
        t.tan_tilt,
        r.tan_tilt
    );
    let mut bad = std::mem::MaybeUninit::<TankerTilt>::uninit();
    assert_eq!(
        tanker_tilt(&p, 0.6, 0.0, bad.as_mut_ptr()),
        TankerStatus::TankerInvalidArgument
    );
    assert!(last_error().contains("tilt rate"), "{}", last_error());
    assert_eq!(
        tanker_tilt(ptr::null(), 0.6, rate, bad.as_mut_ptr()),
        TankerStatus::TankerNullPointer
    );
}

/// tanker_lift_threshold by the tip criterion in the 0.5 Hz lane change (fill 0.5, unilateral
/// contact) against a C host's own runs through tanker_lift_step (the steer from tanker_maneuver,
/// held over each 10 ms step where the search drives it continuously, hence 2% either side): 2%
/// above the critical amplitude it tips, 2% below the safe amplitude it does not. The threshold
/// in g is the peak |a_y| of the core's own run at the critical amplitude up to its tip (the
/// face reports it, bit for bit). The bracket is as tight as asked, the
/// first-lift threshold lies below the tip's, the codes are the core's, bad codes are refused by
/// name.
#[test]
fn c_lift_threshold_brackets_the_tip() {
    use tanker_slosh::rollover::through_lift::Criterion;
    assert_eq!(
        TankerCriterion::TankerCriterionFirstLift as i32,
        Criterion::FirstLift.code()
    );
    assert_eq!(
        TankerCriterion::TankerCriterionTwoInch as i32,
        Criterion::TwoInch.code()
    );
    assert_eq!(
        TankerCriterion::TankerCriterionTip as i32,
        Criterion::Tip.code()
    );
    let p = default_params();
    let mut c = std::mem::MaybeUninit::<TankerLiftConfig>::uninit();
    assert_eq!(
        tanker_lift_config_default(c.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    let mut c = unsafe { c.assume_init() };
    c.contact = TankerContact::TankerContactUnilateral;
    let u = TankerInputs {
        steer: 0.0,
        a_y: 0.0,
        fill: 0.5,
    };
    let mut h: *mut TankerLiftModel = ptr::null_mut();
    assert_eq!(tanker_lift_new(&p, &u, &c, &mut h), TankerStatus::TankerOk);
    let threshold = |criterion: TankerCriterion| {
        let mut t = std::mem::MaybeUninit::<TankerLiftThreshold>::uninit();
        assert_eq!(
            tanker_lift_threshold(
                h,
                7,
                1.2,
                0.5,
                0.0,
                criterion as i32,
                0.01,
                1e-3,
                t.as_mut_ptr()
            ),
            TankerStatus::TankerOk,
            "{}",
            last_error()
        );
        unsafe { t.assume_init() }
    };
    let tip = threshold(TankerCriterion::TankerCriterionTip);
    assert_eq!(tip.found, 1);
    assert_eq!(tip.end_state, TankerEndState::TankerEndStateTipped as i32);
    assert!(tip.critical_steer - tip.safe_steer <= 1e-3 * tip.critical_steer);
    assert!(
        tip.threshold_g > 0.2 && tip.threshold_g < 0.7,
        "{}",
        tip.threshold_g
    );
    let first = threshold(TankerCriterion::TankerCriterionFirstLift);
    assert_eq!(first.found, 1);
    assert!(first.critical_steer < 0.9 * tip.critical_steer);
    // Independently of the search: step the lane change through tanker_lift_step at the two
    // bracketing amplitudes (a fresh model each, the manoeuvre's signal from tanker_maneuver).
    let rolled = |amp: f64| -> (bool, f64) {
        let mut m: *mut TankerLiftModel = ptr::null_mut();
        assert_eq!(tanker_lift_new(&p, &u, &c, &mut m), TankerStatus::TankerOk);
        let (mut value, mut duration) = (0.0, 0.0);
        assert_eq!(
            tanker_maneuver(7, amp, 0.5, 0.0, 0.0, &mut value, &mut duration),
            TankerStatus::TankerOk
        );
        let mut o = std::mem::MaybeUninit::<TankerLiftOutputs>::uninit();
        let (mut tipped, mut peak) = (false, 0.0f64);
        for k in 1..=(duration / 0.01).ceil() as usize {
            let t = k as f64 * 0.01;
            tanker_maneuver(7, amp, 0.5, 0.0, t, &mut value, ptr::null_mut());
            let i = TankerInputs { steer: value, ..u };
            assert_eq!(
                tanker_lift_step(m, 0.01, &i, o.as_mut_ptr()),
                TankerStatus::TankerOk
            );
            let o = unsafe { o.assume_init() };
            peak = peak.max(o.unit.lateral_acceleration.abs() / tanker_slosh::G);
            if o.rolled_over == 1 {
                tipped = true;
                break;
            }
        }
        tanker_lift_free(m);
        (tipped, peak)
    };
    assert!(
        rolled(1.02 * tip.critical_steer).0,
        "2% above the critical amplitude it tips"
    );
    // The core's run at the critical amplitude, sampled every 10 ms as the search samples it.
    let mut m = LiftModel::new(
        ModelConfig::default(),
        LiftConfig {
            contact: Contact::Unilateral,
            ..LiftConfig::default()
        },
        0.5,
    )
    .unwrap();
    let man = tanker_slosh::maneuver::Maneuver {
        frequency: 0.5,
        ..tanker_slosh::maneuver::Maneuver::new(
            tanker_slosh::maneuver::ManeuverKind::LaneChange,
            tip.critical_steer,
        )
    };
    let mut peak = 0.0f64;
    loop {
        m.step_driven(0.01, |t| Drive {
            steer: man.value(t),
            ..Drive::default()
        })
        .unwrap();
        peak = peak.max(m.outputs().lateral_acceleration.abs() / tanker_slosh::G);
        if m.outputs().rolled_over {
            break;
        }
    }
    assert_eq!(peak.to_bits(), tip.threshold_g.to_bits());
    assert!(
        !rolled(0.98 * tip.safe_steer).0,
        "2% below the safe amplitude it does not"
    );
    let mut t = std::mem::MaybeUninit::<TankerLiftThreshold>::uninit();
    assert_eq!(
        tanker_lift_threshold(h, 7, 1.2, 0.5, 0.0, 9, 0.01, 1e-3, t.as_mut_ptr()),
        TankerStatus::TankerInvalidArgument
    );
    assert!(last_error().contains("criterion"), "{}", last_error());
    tanker_lift_free(h);
}
