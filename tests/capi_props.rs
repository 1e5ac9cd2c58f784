//! Property tests of the C ABI (issue 8): random call sequences with random values, including NaN,
//! infinities, subnormals, 1e300 and out-of-range fills. Only valid calls succeed; a failed call
//! leaves the model exactly at its last good state; nothing panics or produces a non-finite output.

use proptest::prelude::*;
use tanker_slosh::capi::*;

fn wild_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::MIN_POSITIVE / 4.0),
        Just(-f64::MIN_POSITIVE / 4.0),
        Just(1e300),
        Just(-1e300),
        Just(0.0),
        Just(-0.0),
        -2.0..2.0f64,
        -0.2..0.2f64,
        0.0..1.0f64,
    ]
}

#[derive(Debug, Clone)]
enum Call {
    Step {
        dt: f64,
        steer: f64,
        a_y: f64,
        fill: f64,
    },
    Reset,
    Outputs,
}

fn call() -> impl Strategy<Value = Call> {
    prop_oneof![
        6 => (prop_oneof![Just(0.001), Just(0.01), Just(0.1), wild_f64()], wild_f64(), wild_f64(), wild_f64())
            .prop_map(|(dt, steer, a_y, fill)| Call::Step { dt, steer, a_y, fill }),
        1 => Just(Call::Reset),
        1 => Just(Call::Outputs),
    ]
}

fn outputs(m: *mut TankerModel) -> TankerOutputs {
    let mut o = std::mem::MaybeUninit::<TankerOutputs>::uninit();
    assert_eq!(
        tanker_model_outputs(m, o.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    unsafe { o.assume_init() }
}

fn finite(o: &TankerOutputs) -> bool {
    [
        o.time,
        o.roll_angle,
        o.pendulum_angle,
        o.slosh_force,
        o.slosh_force_vertical,
        o.slosh_moment,
        o.lateral_acceleration,
        o.yaw_rate,
        o.sideslip,
        o.roll_rate,
        o.pendulum_rate,
        o.load_transfer_ratio,
        o.slosh_frequency,
    ]
    .iter()
    .all(|v| v.is_finite())
}

/// The time and all 13 outputs, bit for bit (wheel_lift as 0/1).
fn bits(o: &TankerOutputs) -> Vec<u64> {
    [
        o.time,
        o.roll_angle,
        o.pendulum_angle,
        o.slosh_force,
        o.slosh_force_vertical,
        o.slosh_moment,
        o.lateral_acceleration,
        o.yaw_rate,
        o.sideslip,
        o.roll_rate,
        o.pendulum_rate,
        o.load_transfer_ratio,
        o.wheel_lift as f64,
        o.slosh_frequency,
    ]
    .iter()
    .map(|v| v.to_bits())
    .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn random_call_sequences(mode in 1i32..=3, tank in 1i32..=5, calls in prop::collection::vec(call(), 1..40)) {
        let mut p = std::mem::MaybeUninit::<TankerParams>::uninit();
        prop_assert_eq!(tanker_params_tank(tank, p.as_mut_ptr()), TankerStatus::TankerOk);
        let mut p = unsafe { p.assume_init() };
        p.mode = match mode { 1 => TankerMode::TankerModeVehicle, 2 => TankerMode::TankerModeRollPlane, _ => TankerMode::TankerModeTank };
        p.steering_ratio = 20.0;
        let mut m: *mut TankerModel = std::ptr::null_mut();
        prop_assert_eq!(tanker_model_new(&p, std::ptr::null(), &mut m), TankerStatus::TankerOk);
        for c in calls {
            let before = outputs(m);
            match c {
                Call::Step { dt, steer, a_y, fill } => {
                    let u = TankerInputs { steer, a_y, fill };
                    let valid_inputs = steer.is_finite() && a_y.is_finite() && (0.0..=1.0).contains(&fill);
                    let valid_dt = dt.is_finite() && dt > 0.0 && dt <= 5e4 && before.time + dt > before.time;
                    let mut o = std::mem::MaybeUninit::<TankerOutputs>::uninit();
                    let s = tanker_model_step(m, dt, &u, o.as_mut_ptr());
                    if !(valid_inputs && valid_dt) {
                        prop_assert_eq!(s, TankerStatus::TankerInvalidArgument);
                        let msg = unsafe { std::ffi::CStr::from_ptr(tanker_model_last_error(m)) }.to_string_lossy().into_owned();
                        prop_assert!(msg.contains(" = ") && msg.contains("invalid"), "message: {}", msg);
                        // Every output (and the time) is what it was, bit for bit.
                        prop_assert_eq!(bits(&outputs(m)), bits(&before));
                    } else if s == TankerStatus::TankerOk {
                        let o = unsafe { o.assume_init() };
                        prop_assert!(finite(&o), "non-finite outputs {:?}", o);
                    } else {
                        // Huge but finite inputs (1e300) may overflow the equations: the model refuses
                        // them when they are set (an output would not be finite: invalid argument) or
                        // the integrator refuses the step; the state stays as it was.
                        prop_assert!(
                            s == TankerStatus::TankerInvalidArgument
                                || s == TankerStatus::TankerIntegrationFailed,
                            "status {:?}",
                            s
                        );
                        prop_assert_eq!(bits(&outputs(m)), bits(&before));
                    }
                }
                Call::Reset => {
                    prop_assert_eq!(tanker_model_reset(m), TankerStatus::TankerOk);
                    prop_assert_eq!(outputs(m).time, 0.0);
                }
                Call::Outputs => prop_assert!(finite(&before)),
            }
        }
        tanker_model_free(m);
    }

    #[test]
    fn random_parameters_are_validated(values in prop::collection::vec(wild_f64(), 12)) {
        let mut p = std::mem::MaybeUninit::<TankerParams>::uninit();
        prop_assert_eq!(tanker_params_default(p.as_mut_ptr()), TankerStatus::TankerOk);
        let mut p = unsafe { p.assume_init() };
        p.tank_half_width = values[0];
        p.tank_half_height = values[1].abs() + 0.1;
        p.tank_length = values[2].abs() + 1.0;
        p.truck.sprung_mass = values[3] * 1e4;
        p.speed = values[4] * 30.0;
        p.slosh_damping_ratio = values[5];
        let mut m: *mut TankerModel = std::ptr::null_mut();
        let s = tanker_model_new(&p, std::ptr::null(), &mut m);
        let valid = p.tank_half_width.is_finite() && p.tank_half_width > 0.0
            && p.tank_half_height.is_finite() && p.tank_length.is_finite()
            && p.truck.sprung_mass.is_finite() && p.truck.sprung_mass > 0.0
            && p.speed.is_finite() && p.speed > 0.0
            && p.slosh_damping_ratio.is_finite() && p.slosh_damping_ratio >= 0.0
            // docs/limits.md: a tank at most twice the track wide and tall, at most 70 m/s.
            && 2.0 * p.tank_half_width <= 2.0 * p.truck.track_width
            && 2.0 * p.tank_half_height <= 2.0 * p.truck.track_width
            && p.speed <= 70.0;
        // Valid values that are huge (1e300) or subnormal (a tank width of 5e-309 divides) may
        // overflow the model: then refused, never NaN outputs.
        let moderate = values[..6].iter().all(|v| v.abs() < 1e100 && (*v == 0.0 || v.abs() > 1e-100));
        if valid && (moderate || s == TankerStatus::TankerOk) {
            prop_assert_eq!(s, TankerStatus::TankerOk);
            prop_assert!(!m.is_null());
            prop_assert!(finite(&outputs(m)), "non-finite outputs {:?}", outputs(m));
        } else if valid {
            prop_assert_eq!(s, TankerStatus::TankerInvalidArgument);
            let msg = unsafe { std::ffi::CStr::from_ptr(tanker_last_error()) }.to_string_lossy().into_owned();
            prop_assert!(msg.contains("must be finite") || msg.contains("must stay finite"), "message: {}", msg);
            prop_assert!(m.is_null());
        } else {
            prop_assert_eq!(s, TankerStatus::TankerInvalidArgument);
            prop_assert!(m.is_null());
        }
        tanker_model_free(m);

        let mut pd = std::mem::MaybeUninit::<TankerPendulum>::uninit();
        let s = tanker_pendulum(values[6], values[7], values[8], values[9], values[10], 1, pd.as_mut_ptr());
        let valid = [values[6], values[7], values[8], values[9]].iter().all(|v| v.is_finite() && *v > 0.0)
            && (0.0..=1.0).contains(&values[10]);
        prop_assert_eq!(s == TankerStatus::TankerOk, valid);
    }
}
