//! The FMU with `vehicle = tractor_semitrailer` in Co-Simulation, through the exported FMI 2.0
//! functions (its equality with the core's `articulated::Model` driven directly is
//! `common::driver::articulated_fmu_equals_the_core`, run by tests/fmi2_api.rs and
//! tests/fmi3_api.rs). Independent facts: equal fills give equal runs whichever input carries
//! them; the refusals rest on the FMU's bad-input rules (docs/robustness.md) (an error
//! naming the variable, the value and the limit; the last good state kept); save/restore rests on
//! the fact that a restored state continues exactly as the original did.

mod common;

use std::ptr;

use common::contract::ARTICULATED_OUTPUTS;
use common::{vr, Fmu};
use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::types::*;

const TRACTOR: f64 = 2.0;
const INDIVIDUAL: f64 = 2.0;

/// The outputs the contract names for the tractor-semitrailer, plus the tractor-side ones.
const NAMES: [&str; 23] = {
    let tractor = ["lateral_acceleration", "yaw_rate", "sideslip"];
    let mut n = [""; 23];
    let mut i = 0;
    while i < n.len() {
        n[i] = if i < 20 {
            ARTICULATED_OUTPUTS[i]
        } else {
            tractor[i - 20]
        };
        i += 1;
    }
    n
};

fn steer(t: f64) -> f64 {
    0.03 * (2.0 * std::f64::consts::PI * 0.5 * t).sin()
}

/// An initialized tractor-semitrailer FMU with `setup` set before initialization.
fn tractor(setup: &[(&str, f64)]) -> Fmu {
    let mut all = vec![("vehicle", TRACTOR)];
    all.extend_from_slice(setup);
    Fmu::ready(&all)
}

/// Runs `n` steps of `h` from `t0` with the steer of [`steer`]; returns the bits of [`NAMES`] after
/// each step.
fn run(f: &Fmu, t0: f64, h: f64, n: usize) -> Vec<Vec<u64>> {
    let mut t = t0;
    let mut rows = Vec::new();
    for _ in 0..n {
        assert_eq!(f.set("steer", steer(t)), Fmi2Status::Ok);
        let s = f.step(t, h);
        assert!(
            matches!(s, Fmi2Status::Ok | Fmi2Status::Warning),
            "{:?}",
            f.messages()
        );
        t += h;
        rows.push(NAMES.iter().map(|n| f.get(n).to_bits()).collect());
    }
    rows
}

/// `compartment_fills = individual` with every fill_k equal to the common value runs exactly as
/// `common` (whose `fill` drives every compartment; `individual` ignores `fill`), also through a
/// change of the fills; a different fill_1 changes the run.
#[test]
fn individual_fills_equal_to_fill_run_as_common() {
    let common = tractor(&[("fill", 0.55)]);
    let individual = tractor(&[
        ("compartment_fills", INDIVIDUAL),
        ("fill", 0.9),
        ("fill_1", 0.55),
        ("fill_2", 0.55),
        ("fill_3", 0.55),
        ("fill_4", 0.55),
    ]);
    let other = tractor(&[
        ("compartment_fills", INDIVIDUAL),
        ("fill_1", 0.2),
        ("fill_2", 0.55),
        ("fill_3", 0.55),
        ("fill_4", 0.55),
    ]);
    let a = run(&common, 0.0, 0.01, 100);
    let b = run(&individual, 0.0, 0.01, 100);
    let c = run(&other, 0.0, 0.01, 100);
    assert_eq!(a, b);
    assert_ne!(a, c, "fill_1 drives compartment 1");
    assert_eq!(common.set("fill", 0.4), Fmi2Status::Ok);
    assert_eq!(individual.set("fill", 0.1), Fmi2Status::Ok);
    for k in ["fill_1", "fill_2", "fill_3", "fill_4"] {
        assert_eq!(individual.set(k, 0.4), Fmi2Status::Ok);
    }
    assert_eq!(
        run(&common, 1.0, 0.01, 100),
        run(&individual, 1.0, 0.01, 100)
    );
}

/// fill_k = 1.5 or NaN is refused with an error naming the variable, the value and the limit, the
/// outputs are those of the last good state, and (after the host restores the state it saved, as
/// FMI 2.0's error state asks) the run continues exactly as one that never saw the bad value.
#[test]
fn refused_fills_name_the_variable_and_keep_the_state() {
    let setup = [
        ("compartment_fills", INDIVIDUAL),
        ("fill_1", 0.6),
        ("fill_2", 0.6),
        ("fill_3", 0.6),
        ("fill_4", 0.6),
    ];
    let clean = tractor(&setup);
    let f = tractor(&setup);
    assert_eq!(run(&clean, 0.0, 0.01, 50), run(&f, 0.0, 0.01, 50));
    assert_refused(
        &f,
        &[
            ("fill_3", 1.5, ["fill_3", "1.5", "[0, 1]"]),
            ("fill_2", f64::NAN, ["fill_2", "NaN", "finite"]),
            ("fill", -0.1, ["fill", "-0.1", "[0, 1]"]),
        ],
    );
    assert_eq!(run(&clean, 0.5, 0.01, 50), run(&f, 0.5, 0.01, 50));
}

/// Each case (variable, value, words the message must contain) is refused with an error naming
/// them and changes no output. An error leaves the instance in FMI 2.0's error state, so the host
/// restores the state saved before the first case after each.
fn assert_refused(f: &Fmu, cases: &[(&str, f64, [&str; 3])]) {
    let before: Vec<u64> = NAMES.iter().map(|n| f.get(n).to_bits()).collect();
    let mut saved: Fmi2FmuState = ptr::null_mut();
    assert_eq!(f.get_state(&mut saved), Fmi2Status::Ok);
    for &(name, v, words) in cases {
        assert_eq!(f.set(name, v), Fmi2Status::Error, "{name} = {v}");
        let msg = f.last_error();
        for w in words {
            assert!(msg.contains(w), "{name} = {v}: {msg:?} lacks {w:?}");
        }
        let after: Vec<u64> = NAMES.iter().map(|n| f.get(n).to_bits()).collect();
        assert_eq!(after, before, "{name} = {v} changed the outputs");
        assert_eq!(unsafe { fmi2SetFMUstate(f.c, saved) }, Fmi2Status::Ok);
    }
    f.free_state(&mut saved);
}

/// An FMU state saved mid-run, restored (in memory, and serialized into another instance),
/// continues bit for bit; a version-1 blob (the single unit's layout before the vehicle was
/// added: the same first 320 bytes) still decodes and continues as the version-2 one.
#[test]
fn save_and_restore_continue_bit_for_bit() {
    let f = tractor(&[
        ("compartment_fills", INDIVIDUAL),
        ("fill_1", 0.7),
        ("fill_2", 0.4),
        ("fill_3", 0.9),
        ("fill_4", 0.2),
    ]);
    run(&f, 0.0, 0.01, 50);
    let mut s: Fmi2FmuState = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), Fmi2Status::Ok);
    let want = run(&f, 0.5, 0.01, 50);
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, Fmi2Status::Ok);
    assert_eq!(run(&f, 0.5, 0.01, 50), want);

    let bytes = f.serialize(s);
    let g = Fmu::ready(&[]);
    let mut s2: Fmi2FmuState = ptr::null_mut();
    assert_eq!(
        g.deserialize(&bytes, &mut s2),
        Fmi2Status::Ok,
        "{:?}",
        g.messages()
    );
    assert_eq!(unsafe { fmi2SetFMUstate(g.c, s2) }, Fmi2Status::Ok);
    assert_eq!(run(&g, 0.5, 0.01, 50), want);
    f.free_state(&mut s);
    g.free_state(&mut s2);

    // Version 1: a single unit's state.
    let u = Fmu::ready(&[("fill", 0.5)]);
    let mut t = 0.0;
    for _ in 0..30 {
        assert_eq!(u.set("steer", steer(t)), Fmi2Status::Ok);
        assert_eq!(u.step(t, 0.01), Fmi2Status::Ok);
        t += 0.01;
    }
    let mut s: Fmi2FmuState = ptr::null_mut();
    assert_eq!(u.get_state(&mut s), Fmi2Status::Ok);
    let v2 = u.serialize(s);
    let mut v1 = v2[..320].to_vec();
    v1[8..12].copy_from_slice(&1u32.to_le_bytes());
    v1[12..16].copy_from_slice(&324u32.to_le_bytes());
    assert_eq!(&v1[38..40], &[0, 0], "a single unit with common fills");
    let crc = tanker_slosh::fmi2::serialize::crc32(&v1);
    v1.extend_from_slice(&crc.to_le_bytes());
    let (a, b) = (Fmu::ready(&[]), Fmu::ready(&[]));
    for (host, blob) in [(&a, &v1), (&b, &v2)] {
        let mut st: Fmi2FmuState = ptr::null_mut();
        assert_eq!(
            host.deserialize(blob, &mut st),
            Fmi2Status::Ok,
            "{:?}",
            host.messages()
        );
        assert_eq!(unsafe { fmi2SetFMUstate(host.c, st) }, Fmi2Status::Ok);
        host.free_state(&mut st);
    }
    let single = [
        "roll_angle",
        "pendulum_angle",
        "yaw_rate",
        "load_transfer_ratio",
    ];
    let mut t = 0.3;
    for _ in 0..30 {
        for host in [&a, &b] {
            assert_eq!(host.set("steer", steer(t)), Fmi2Status::Ok);
            assert_eq!(host.step(t, 0.01), Fmi2Status::Ok);
        }
        t += 0.01;
        for n in single {
            assert_eq!(a.get(n).to_bits(), b.get(n).to_bits(), "{n}");
        }
    }
    u.free_state(&mut s);
}

/// `stop_on_wheel_lift` ends the run when any axle group lifts: a roll-plane run at a_y = 6 m/s^2
/// (above the section 3 first lift-off, about 0.3-0.4 g) returns Discard at the step where some
/// abs(load_transfer_ratio_k) reaches 1, and `wheel_lift` is true then.
#[test]
fn stop_on_wheel_lift_on_any_axle() {
    let f = tractor(&[("mode", 2.0), ("a_y", 6.0), ("stop_on_wheel_lift", 1.0)]);
    let mut t = 0.0;
    let mut stopped = None;
    for _ in 0..500 {
        let s = f.step(t, 0.01);
        t += 0.01;
        let ltr = [
            "load_transfer_ratio_1",
            "load_transfer_ratio_2",
            "load_transfer_ratio_3",
        ]
        .map(|n| f.get(n).abs());
        let lifted = ltr.iter().any(|l| *l >= 1.0);
        assert_eq!(f.get_bool("wheel_lift"), lifted);
        if s == Fmi2Status::Discard {
            assert!(lifted, "{ltr:?}");
            stopped = Some(t);
            break;
        }
        assert!(!lifted, "lift at t = {t} without Discard");
    }
    assert!(stopped.is_some(), "no wheel lift in 5 s at a_y = 6 m/s^2");
    let mut term = 0;
    assert_eq!(
        unsafe { fmi2GetBooleanStatus(f.c, FMI2_TERMINATED, &mut term) },
        Fmi2Status::Ok
    );
    assert_eq!(term, 1);
}

/// The single unit reads the documented 0 on the tractor-semitrailer's own outputs (never NaN),
/// and refuses bad values of the inputs it does not read.
#[test]
fn single_unit_reads_zero_on_the_semitrailer_outputs() {
    let f = Fmu::ready(&[]);
    for k in 0..100 {
        assert_eq!(f.set("steer", 0.05), Fmi2Status::Ok);
        assert_eq!(f.step(k as f64 * 0.01, 0.01), Fmi2Status::Ok);
    }
    assert!(f.get("roll_angle").abs() > 1e-3);
    for n in &NAMES[1..18] {
        if *n != "load_transfer_ratio" {
            assert_eq!(f.get(n), 0.0, "{n}");
        }
    }
    // The single unit does not read fill_1..fill_4, but a bad one is refused all the same, as is
    // a bad steer beside kept fills (the single unit's own check); nothing changes.
    assert_refused(
        &f,
        &[
            ("fill_4", 1.5, ["fill_4", "1.5", "[0, 1]"]),
            ("steer", f64::INFINITY, ["steer", "inf", "finite"]),
            ("fill", 1.01, ["fill", "1.01", "[0, 1]"]),
        ],
    );
    assert_eq!(f.set("fill_4", 0.3), Fmi2Status::Ok);
}

/// A Model Exchange instance (no resource location, logging off) reporting to `cb`.
fn model_exchange_instance(cb: &Fmi2CallbackFunctions) -> Fmi2Component {
    let guid = std::ffi::CString::new(tanker_slosh::fmi2::guid()).unwrap();
    let c = unsafe {
        fmi2Instantiate(
            c"me".as_ptr(),
            FMI2_MODEL_EXCHANGE,
            guid.as_ptr(),
            ptr::null(),
            cb,
            0,
            0,
        )
    };
    assert!(!c.is_null());
    c
}

/// Model Exchange takes the tractor-semitrailer like any fixed parameter before initialization
/// (its continuous states and event indicators: tests/fmi2_model_exchange.rs).
#[test]
fn model_exchange_takes_the_tractor_semitrailer() {
    let log = Box::new(common::Log::default());
    let cb = common::callbacks(&log);
    unsafe {
        let c = model_exchange_instance(&cb);
        let r = vr("vehicle");
        assert_eq!(fmi2SetInteger(c, &r, 1, &2), Fmi2Status::Ok);
        // (Values are read from Initialization Mode on, FMI 2.0 section 3.2.3.)
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        let mut v = 0;
        assert_eq!(fmi2GetInteger(c, &r, 1, &mut v), Fmi2Status::Ok);
        assert_eq!(v, 2);
        fmi2FreeInstance(c);
    }
}

/// `tank_length` is the single unit's (the semitrailer's tank is the preset's 12 m): a 40 m tank
/// breaks the single unit's liquid-to-vehicle mass limit of docs/limits.md (the set call warns),
/// while the tractor-semitrailer neither warns nor runs differently.
#[test]
fn tank_length_is_the_single_units() {
    let f = Fmu::new();
    assert_eq!(f.set("tank_length", 40.0), Fmi2Status::Warning);
    let g = Fmu::new();
    assert_eq!(g.set("vehicle", TRACTOR), Fmi2Status::Ok);
    assert_eq!(
        g.set("tank_length", 40.0),
        Fmi2Status::Ok,
        "{:?}",
        g.messages()
    );
    assert!(g.messages().is_empty(), "{:?}", g.messages());
    drop(g);
    let long = tractor(&[("tank_length", 40.0)]);
    let plain = tractor(&[]);
    assert_eq!(run(&long, 0.0, 0.01, 100), run(&plain, 0.0, 0.01, 100));
}

/// Nor does a Model Exchange instance refuse the tractor-semitrailer from a saved state (one of a
/// Co-Simulation instance, serialized before initialization, when both interfaces share the state).
#[test]
fn model_exchange_takes_a_tractor_semitrailer_state() {
    let f = Fmu::new();
    assert_eq!(f.set("vehicle", TRACTOR), Fmi2Status::Ok);
    let mut s: Fmi2FmuState = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), Fmi2Status::Ok);
    let bytes = f.serialize(s);
    f.free_state(&mut s);
    let log = Box::new(common::Log::default());
    let cb = common::callbacks(&log);
    unsafe {
        let c = model_exchange_instance(&cb);
        let mut st: Fmi2FmuState = ptr::null_mut();
        let r = fmi2DeSerializeFMUstate(c, bytes.as_ptr() as *const _, bytes.len(), &mut st);
        let last = || log.msgs.lock().unwrap().last().map(|m| m.text.clone());
        assert_eq!(r, Fmi2Status::Ok, "{:?}", last());
        assert_eq!(fmi2SetFMUstate(c, st), Fmi2Status::Ok, "{:?}", last());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        let mut v = 0;
        assert_eq!(fmi2GetInteger(c, &vr("vehicle"), 1, &mut v), Fmi2Status::Ok);
        assert_eq!(v, 2);
        assert_eq!(fmi2FreeFMUstate(c, &mut st), Fmi2Status::Ok);
        fmi2FreeInstance(c);
    }
}

/// Directional derivatives of the tractor-semitrailer in Co-Simulation (a difference quotient of
/// the core, docs/model_exchange.md): d roll_angle / d steer along a step equals the central
/// difference of two copies of the instance's state with the steer moved, and the call leaves the
/// instance's outputs untouched.
#[test]
fn directional_derivatives_of_the_tractor_semitrailer() {
    let f = tractor(&[("steer", 0.02)]);
    run(&f, 0.0, 0.01, 10);
    let before: Vec<u64> = NAMES.iter().map(|n| f.get(n).to_bits()).collect();
    let (unknown, known) = (vr("der(roll_rate)"), vr("steer"));
    let mut out = f64::NAN;
    let st = unsafe { fmi2GetDirectionalDerivative(f.c, &unknown, 1, &known, 1, &1.0, &mut out) };
    assert_eq!(st, Fmi2Status::Ok, "{}", f.last_error());
    let after: Vec<u64> = NAMES.iter().map(|n| f.get(n).to_bits()).collect();
    assert_eq!(after, before);
    // The same derivative from outside: restore the state, move the steer, read der(roll_rate).
    let mut s: Fmi2FmuState = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), Fmi2Status::Ok);
    let h = 1e-6;
    let at = |steer: f64| {
        assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, Fmi2Status::Ok);
        assert_eq!(f.set("steer", steer), Fmi2Status::Ok);
        f.get("der(roll_rate)")
    };
    let cd = (at(0.02 + h) - at(0.02 - h)) / (2.0 * h);
    assert!(cd.abs() > 1e-3, "the steer moves the roll: {cd}");
    assert!(
        (out - cd).abs() < 1e-6 * (1.0 + cd.abs()),
        "FMU {out} central {cd}"
    );
    f.free_state(&mut s);
}
