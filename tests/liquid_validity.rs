//! The load element's range of validity (docs/limits.md; docs/liquid_load.md "Validity") in every
//! face: output `valid` false exactly while a pendulum angle is above 0.5 rad or a bay's surge
//! pendulum angle abs(u omega_x^2 / g) is, the first loss located against closed forms (the
//! quasi-static pendulum angle tan(theta) = (a / b) f_y / f_z of docs/model.md section 4, and the
//! undamped surge step u = (f_x / omega_x^2)(1 - cos(omega_x t)) of section 13), and a step that would
//! carry a pendulum past pi/2 refused with the last good state kept (the core, the FMU's Discard,
//! the C ABI).

use std::ffi::CStr;

mod common;
use common::liquid_load::Load;

use tanker_slosh::capi::*;
use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::types::*;
use tanker_slosh::liquid::{LiquidLoad, LoadConfig, LoadInputs, MAX_COMPARTMENTS};
use tanker_slosh::pendulum::PENDULUM_BOUND;
use tanker_slosh::{Error, G};

const H: f64 = 1e-3;

fn inputs(f: [f64; 3]) -> LoadInputs {
    let mut u = LoadInputs::default();
    u.motion.specific_force = f;
    u
}

fn every_angle_inside(e: &LiquidLoad) -> bool {
    let n = e.config().compartments;
    e.outputs().pendulum_angles[..n]
        .iter()
        .all(|t| t.abs() <= 0.5)
}

/// A slow ramp of f_y with a well-damped pendulum: `valid` is false exactly while some
/// |theta_k| > 0.5, and the first loss comes where the quasi-static angle of the closed form,
/// atan((a / b) f_y / g), reaches 0.5 rad (within 1% of that f_y: the pendulum lags the ramp;
/// a / b = a_p / b_p, eq 23),
/// for one compartment and the semitrailer's four at different fills.
#[test]
fn valid_turns_false_where_the_quasi_static_angle_passes_half_a_radian() {
    for base in [LoadConfig::default(), LoadConfig::semitrailer()] {
        let config = LoadConfig {
            slosh_damping_ratio: 0.7,
            ..base
        };
        let mut u = inputs([0.0, 0.0, G]);
        u.fills = [0.5, 0.7, 0.6, 0.8];
        let mut e = LiquidLoad::new(config, u).unwrap();
        let (a, b) = (config.tank.a, config.tank.b);
        let expected = G * (b / a) * 0.5f64.tan();
        // Per second: a quasi-static ramp (the damped pendulum lags a ramp by about 2 zeta /
        // omega, 0.4 s here: 0.4% of the f_y at the crossing).
        let rate = 0.004 * G;
        let mut first: Option<f64> = None;
        let (mut seen_valid, mut seen_invalid) = (false, false);
        for i in 0..100_000 {
            let fy = rate * i as f64 * H;
            u.motion.specific_force[1] = fy;
            e.set_inputs(u).unwrap();
            let o = e.outputs();
            assert_eq!(o.valid(), every_angle_inside(&e), "step {i}: {o:?}");
            if o.valid() {
                seen_valid = true;
            } else {
                seen_invalid = true;
                let breach = o.invalid.unwrap();
                assert!(std::ptr::eq(
                    breach.limit,
                    &tanker_slosh::params::PENDULUM_ANGLE
                ));
                first.get_or_insert(fy);
            }
            e.step(H).unwrap();
        }
        assert!(seen_valid && seen_invalid);
        let first = first.unwrap();
        assert!(
            (first - expected).abs() <= 0.01 * expected,
            "{} compartments: validity lost at f_y = {first} m/s2, closed form {expected}",
            config.compartments
        );
    }
}

/// Longitudinal slosh, no damping, a braking step f_x: each bay's surge follows
/// u = (f_x / omega^2)(1 - cos(omega t)), so its pendulum angle u omega^2 / g peaks at 2 f_x / g.
/// At 0.2 g (peak 0.4 rad) the element stays valid; at 0.3 g (peak 0.6 rad) it turns invalid at
/// cos(omega t) = 1 - 0.5 / 0.3, within a step of that time.
#[test]
fn surge_validity_follows_the_undamped_step_closed_form() {
    for (g_braking, stays_valid) in [(0.2, true), (0.3, false)] {
        let config = LoadConfig {
            longitudinal_slosh: true,
            ..LoadConfig::default()
        };
        let mut e = LiquidLoad::new(config, inputs([-g_braking * G, 0.0, G])).unwrap();
        let omega = 2.0 * std::f64::consts::PI * e.outputs().surge_frequencies[0];
        assert!(omega > 0.0);
        let mut first = None;
        for i in 0..20_000 {
            let o = e.outputs();
            let angle = o.surge_displacements[0] * omega * omega / G;
            assert_eq!(o.valid(), angle.abs() <= 0.5, "step {i}: angle {angle}");
            if !o.valid() {
                assert!(std::ptr::eq(
                    o.invalid.unwrap().limit,
                    &tanker_slosh::params::SURGE_ANGLE
                ));
                first.get_or_insert(e.time());
            }
            e.step(H).unwrap();
        }
        if stays_valid {
            assert_eq!(first, None, "{g_braking} g");
        } else {
            let expected = (1.0 - 0.5 / g_braking).acos() / omega;
            let t = first.expect("validity lost");
            assert!(
                (t - expected).abs() <= 1.5 * H,
                "lost at {t} s, closed form {expected} s"
            );
        }
    }
}

/// A lateral step of 2 g on an undamped pendulum overshoots its static angle atan(2 a / b) by
/// about twice: the step that would end past pi/2 is refused by name, the element keeps its last
/// state (time, angles, outputs), still takes inputs and steps again after a reset.
#[test]
fn a_step_past_the_pendulum_bound_is_refused_and_the_state_kept() {
    for base in [LoadConfig::default(), LoadConfig::semitrailer()] {
        let mut e = LiquidLoad::new(base, inputs([0.0, 2.0 * G, G])).unwrap();
        let mut refused = false;
        for _ in 0..5_000 {
            let (t, x, o) = (e.time(), *e.state(), *e.outputs());
            match e.step(H) {
                Ok(_) => {
                    let n = base.compartments;
                    assert!(e
                        .state()
                        .iter()
                        .step_by(2)
                        .take(n)
                        .all(|a| a.abs() <= PENDULUM_BOUND));
                }
                Err(Error::PendulumBound {
                    compartment,
                    angle,
                    time,
                }) => {
                    assert!((1..=base.compartments).contains(&compartment));
                    assert!(angle.abs() > PENDULUM_BOUND, "{angle}");
                    assert_eq!(time, t);
                    assert_eq!((e.time(), *e.state(), *e.outputs()), (t, x, o));
                    assert!(!e.outputs().valid(), "invalid since 0.5 rad");
                    refused = true;
                    break;
                }
                Err(err) => panic!("{err}"),
            }
        }
        assert!(refused, "the 2 g step should carry the pendulum past pi/2");
        // It takes new inputs, and a reset brings it back to rest, where it steps again.
        e.set_inputs(inputs([0.0, 0.0, G])).unwrap();
        e.reset();
        e.step(H).unwrap();
        assert!(e.outputs().valid());
    }
}

// ---- the FMU --------------------------------------------------------------------------------

/// Co-Simulation: `valid` is the core's at every step, the loss is logged once with the limit,
/// and the step past pi/2 returns Discard with terminate requested and the state kept.
#[test]
fn the_fmu_says_valid_and_stops_at_the_bound() {
    let fmu = Load::logging(FMI2_CO_SIMULATION);
    let mut core = LiquidLoad::new(LoadConfig::default(), inputs([0.0, 2.0 * G, G])).unwrap();
    fmu.set_ok("specific_force_y", 2.0 * G);
    assert!(fmu.valid());
    let mut discarded = false;
    for i in 0..5_000 {
        let t = i as f64 * H;
        let status = unsafe { fmi2DoStep(fmu.c, t, H, 1) };
        let core_step = core.step(H);
        if status == Fmi2Status::Discard {
            assert!(matches!(core_step, Err(Error::PendulumBound { .. })));
            let mut term: Fmi2Boolean = 0;
            assert_eq!(
                unsafe { fmi2GetBooleanStatus(fmu.c, FMI2_TERMINATED, &mut term) },
                Fmi2Status::Ok
            );
            assert_eq!(term, 1);
            assert_eq!(
                fmu.get("pendulum_angle_1"),
                core.outputs().pendulum_angles[0]
            );
            assert!(fmu.get("pendulum_angle_1").abs() <= PENDULUM_BOUND);
            assert!(!fmu.valid());
            discarded = true;
            break;
        }
        assert_eq!(status, Fmi2Status::Ok);
        core_step.unwrap();
        assert_eq!(fmu.valid(), core.outputs().valid(), "step {i}");
        assert_eq!(
            fmu.get("pendulum_angle_1").to_bits(),
            core.outputs().pendulum_angles[0].to_bits()
        );
    }
    assert!(discarded);
    let msgs = fmu.messages();
    let leaves: Vec<_> = msgs
        .iter()
        .filter(|m| m.contains("range of validity"))
        .collect();
    assert_eq!(leaves.len(), 1, "{msgs:?}");
    assert!(
        leaves[0].contains("pendulum angle |theta|") && leaves[0].contains("0.5"),
        "{}",
        leaves[0]
    );
    assert!(
        msgs.iter().any(|m| m.contains("past its bound pi/2")),
        "{msgs:?}"
    );
}

/// Model Exchange: `valid` is a discrete output, as of the last event; the element asks for a
/// step event at fmi2CompletedIntegratorStep when it would change, and one past the pendulum's
/// bound ends in terminateSimulation.
#[test]
fn model_exchange_asks_for_step_events_and_holds_valid_between_them() {
    let fmu = Load::logging(FMI2_MODEL_EXCHANGE);
    let n = tanker_slosh::fmu::liquid_load::N_STATES;
    let completed = || {
        let (mut enter, mut term): (Fmi2Boolean, Fmi2Boolean) = (-1, -1);
        assert_eq!(
            unsafe { fmi2CompletedIntegratorStep(fmu.c, 1, &mut enter, &mut term) },
            Fmi2Status::Ok
        );
        (enter != 0, term != 0)
    };
    let event = || unsafe {
        assert_eq!(fmi2EnterEventMode(fmu.c), Fmi2Status::Ok);
        let mut info = std::mem::zeroed::<Fmi2EventInfo>();
        assert_eq!(fmi2NewDiscreteStates(fmu.c, &mut info), Fmi2Status::Ok);
        assert_eq!(fmi2EnterContinuousTimeMode(fmu.c), Fmi2Status::Ok);
        info.terminate_simulation != 0
    };
    let set = |angle: f64| {
        let mut x = vec![0.0; n];
        x[0] = angle; // pendulum_angle_1
        assert_eq!(
            unsafe { fmi2SetContinuousStates(fmu.c, x.as_ptr(), n) },
            Fmi2Status::Ok
        );
    };
    unsafe { assert_eq!(fmi2EnterContinuousTimeMode(fmu.c), Fmi2Status::Ok) };
    set(0.4);
    assert_eq!(completed(), (false, false), "inside: no event");
    set(0.6);
    assert!(fmu.valid(), "no event yet: valid as of the last one");
    assert_eq!(
        completed(),
        (true, false),
        "valid would change: a step event"
    );
    assert!(!event());
    assert!(!fmu.valid(), "after the event");
    assert_eq!(completed(), (false, false));
    set(0.3);
    assert_eq!(completed(), (true, false));
    assert!(!event());
    assert!(fmu.valid());
    set(1.6);
    assert_eq!(completed(), (true, false), "past the bound");
    assert!(event(), "terminateSimulation at the bound");
    assert_eq!(completed(), (true, true));
    assert!(fmu.messages().iter().any(|m| m.contains("past its bound")));
}

// ---- the C ABI ------------------------------------------------------------------------------

/// The C ABI's outputs carry `valid`, the warning says when and why, and the step past pi/2 is
/// refused with the element's message and its state kept.
#[test]
fn the_c_abi_says_valid_and_refuses_the_bound() {
    let mut cfg = std::mem::MaybeUninit::<TankerLoadConfig>::uninit();
    assert_eq!(
        tanker_load_config_default(cfg.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    let cfg = unsafe { cfg.assume_init() };
    let mut inp = std::mem::MaybeUninit::<TankerLoadInputs>::uninit();
    assert_eq!(
        tanker_load_inputs_default(inp.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    let mut inp = unsafe { inp.assume_init() };
    let mut h: *mut TankerLoad = std::ptr::null_mut();
    assert_eq!(
        tanker_load_create(&cfg, &inp, &mut h),
        TankerStatus::TankerOk
    );
    inp.specific_force = [0.0, 2.0 * G, G];
    assert_eq!(tanker_load_set_inputs(h, &inp), TankerStatus::TankerOk);
    let read = || {
        let mut o = std::mem::MaybeUninit::<TankerLoadOutputs>::uninit();
        assert_eq!(
            tanker_load_outputs(h, o.as_mut_ptr()),
            TankerStatus::TankerOk
        );
        unsafe { o.assume_init() }
    };
    assert_eq!(read().valid, 1);
    assert_eq!(
        unsafe { CStr::from_ptr(tanker_load_last_warning(h)) }
            .to_str()
            .unwrap(),
        ""
    );
    let mut refused = None;
    for _ in 0..5_000 {
        let before = read();
        match tanker_load_step(h, H) {
            TankerStatus::TankerOk => assert_eq!(
                read().valid,
                i32::from(read().pendulum_angle[0].abs() <= 0.5)
            ),
            s => {
                refused = Some((s, before));
                break;
            }
        }
    }
    let (status, before) = refused.expect("refused at the bound");
    assert_eq!(status, TankerStatus::TankerIntegrationFailed);
    assert_eq!(read(), before);
    assert_eq!(read().valid, 0);
    let err = unsafe { CStr::from_ptr(tanker_load_last_error(h)) }
        .to_str()
        .unwrap()
        .to_owned();
    assert!(err.contains("past its bound pi/2"), "{err}");
    let warning = unsafe { CStr::from_ptr(tanker_load_last_warning(h)) }
        .to_str()
        .unwrap()
        .to_owned();
    assert!(
        warning.contains("range of validity") && warning.contains("pendulum angle |theta|"),
        "{warning}"
    );
    assert_eq!(
        tanker_load_last_warning(std::ptr::null()),
        tanker_load_last_warning(std::ptr::null())
    );
    tanker_load_free(h);
    let _ = MAX_COMPARTMENTS;
}

/// A step of length 0, negative or not finite is refused by name, and nothing changes.
#[test]
fn a_step_of_no_length_is_refused_by_name() {
    let mut e = LiquidLoad::new(LoadConfig::default(), inputs([0.0, 2.0, G])).unwrap();
    e.step(H).unwrap();
    let (t, x, o) = (e.time(), *e.state(), *e.outputs());
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let err = e.step(dt).unwrap_err().to_string();
        assert!(
            err.contains("step size") && err.contains("must be finite and > 0"),
            "{err}"
        );
        assert_eq!((e.time(), *e.state(), *e.outputs()), (t, x, o));
    }
}
