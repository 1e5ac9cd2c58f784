//! A user's own tractor-semitrailer through the exported FMI 2.0 functions (issue 30 item 1,
//! INTERFACES.md "Own vehicles everywhere"): the `tractor.*` and `semitrailer.*` parameters run
//! exactly as the core's `articulated::Model` with the same parameters (the core is driven
//! directly, an independent path to the same equations); their values are refused by name; a
//! parameter the chosen vehicle does not use is named ignored once, at logEvents; the
//! configuration warnings are the chosen vehicle's.

mod common;

use common::{vr, Fmu};
use tanker_slosh::articulated::{self, ArticulatedConfig, ArticulatedParams, YawPlaneParams};
use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::types::*;
use tanker_slosh::outputs::OutputType;
use tanker_slosh::params::Preset;

const TRACTOR: f64 = 2.0;

/// An FMU with logging on, `setup` set, initialized.
fn ready_logging(setup: &[(&str, f64)]) -> Fmu {
    let f = Fmu::at(Some(c"file:///tmp/TankerSlosh/resources"), true);
    assert_eq!(
        unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) },
        Fmi2Status::Ok
    );
    for (n, v) in setup {
        let s = f.set(n, *v);
        assert!(
            matches!(s, Fmi2Status::Ok | Fmi2Status::Warning),
            "{n} = {v}: {:?}",
            f.messages()
        );
    }
    assert_eq!(unsafe { fmi2EnterInitializationMode(f.c) }, Fmi2Status::Ok);
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, Fmi2Status::Ok);
    f
}

/// Steps the FMU and the core side by side for 3 s of a steer sine and asserts that every output of
/// the core's table is bit for bit the FMU's; returns the largest semitrailer roll.
fn assert_runs_as_the_core(f: &Fmu, config: ArticulatedConfig) -> f64 {
    let mut core = articulated::Model::new(config).unwrap();
    let (h, mut t) = (0.01, 0.0);
    let mut largest = 0.0_f64;
    for _ in 0..300 {
        let steer = 0.03 * (std::f64::consts::PI * t).sin();
        let mut u = core.inputs();
        u.steer = steer;
        core.set_inputs(u).unwrap();
        core.step(h).unwrap();
        assert_eq!(f.set("steer", steer), Fmi2Status::Ok);
        assert!(
            matches!(f.step(t, h), Fmi2Status::Ok | Fmi2Status::Warning),
            "{:?}",
            f.messages()
        );
        t += h;
        for spec in articulated::OUTPUTS.iter() {
            let got = if spec.ty == OutputType::Boolean {
                f.get_bool(spec.name) as i32 as f64
            } else {
                f.get(spec.name)
            };
            let want = spec.value(&core.outputs());
            assert_eq!(
                got.to_bits(),
                want.to_bits(),
                "t = {t}: {} FMU {got} vs core {want}",
                spec.name
            );
        }
        largest = largest.max(core.outputs().roll_angle.abs());
    }
    largest
}

/// The core's configuration of the FMU's defaults with the tractor-semitrailer `vehicle` (the
/// FMU's cargo: water).
fn core_config(mut vehicle: ArticulatedParams) -> ArticulatedConfig {
    vehicle.roll.liquid_density = tanker_slosh::WATER_DENSITY;
    ArticulatedConfig {
        vehicle,
        ..ArticulatedConfig::default()
    }
}

/// A softer semitrailer suspension (`semitrailer.k_f3`) and a heavier tractor front
/// (`tractor.m_f`) run exactly as the core with those parameters, the yaw plane following the roll
/// plane as in a vehicle file (`YawPlaneParams::for_vehicle`) except an explicitly set
/// `semitrailer.yaw_inertia`; the run differs from the default vehicle's. With `preset = typical`
/// set after `semitrailer.k_f3`, the set value stays and the rest is the typical semitrailer.
#[test]
fn own_semitrailer_parameters_run_as_the_core() {
    let default = ready_logging(&[("vehicle", TRACTOR)]);
    let own = ready_logging(&[
        ("vehicle", TRACTOR),
        ("semitrailer.k_f3", 250e3),
        ("tractor.m_f", 5000.0),
        ("semitrailer.yaw_inertia", 300e3),
    ]);
    assert_eq!(own.get("semitrailer.k_f3"), 250e3);
    let mut p = ArticulatedParams::default();
    p.roll.k_f3 = 250e3;
    p.roll.m_f = 5000.0;
    p.yaw = YawPlaneParams::for_vehicle(&p.roll);
    p.yaw.trailer_yaw_inertia = 300e3;
    // The tractor's yaw inertia followed its new mass.
    assert_eq!(own.get("tractor.yaw_inertia"), p.yaw.tractor_yaw_inertia);
    assert_ne!(
        p.yaw.tractor_yaw_inertia,
        ArticulatedParams::default().yaw.tractor_yaw_inertia
    );
    let roll_own = assert_runs_as_the_core(&own, core_config(p));
    let roll_default = assert_runs_as_the_core(&default, core_config(ArticulatedParams::default()));
    assert!(roll_default > 1e-3, "the run rolls: {roll_default}");
    assert!(
        (roll_own - roll_default).abs() > 0.01 * roll_default,
        "the own parameters change the run: {roll_own} vs {roll_default}"
    );

    let typical = ready_logging(&[
        ("vehicle", TRACTOR),
        ("semitrailer.k_f3", 250e3),
        ("preset", Preset::Typical.code() as f64),
    ]);
    let mut p = ArticulatedParams::preset(Preset::Typical);
    p.roll.k_f3 = 250e3;
    p.yaw = YawPlaneParams::for_vehicle(&p.roll);
    assert_eq!(typical.get("semitrailer.m_t"), p.roll.m_t);
    assert_runs_as_the_core(&typical, core_config(p));
}

/// The error of setting `name = value` after `setup` in a fresh instance (an error puts FMI 2.0's
/// instance in its error state: one refusal per instance).
fn refused(setup: &[(&str, f64)], name: &str, value: f64) -> String {
    let f = Fmu::new();
    for (n, v) in setup {
        assert_eq!(f.set(n, *v), Fmi2Status::Ok, "{:?}", f.messages());
    }
    assert_eq!(f.set(name, value), Fmi2Status::Error, "{name} = {value}");
    f.last_error()
}

/// A bad value is refused naming the FMU's variable, the value and the limit, whichever vehicle is
/// chosen; the tank's limits take the semitrailer's track `semitrailer.t_3` for the
/// tractor-semitrailer (and not the single unit's `vehicle.track_width`, which it does not use).
#[test]
fn semitrailer_limits_are_refused_by_name() {
    for vehicle in [1.0, TRACTOR] {
        let e = refused(&[("vehicle", vehicle)], "semitrailer.k_f3", -1.0);
        assert!(
            e.contains("semitrailer.k_f3 = -1 is invalid: must be finite and > 0"),
            "{e}"
        );
    }
    let ts = [("vehicle", TRACTOR)];
    let e = refused(&ts, "semitrailer.t_3", 20.0);
    assert!(
        e.contains("semitrailer.t_3 = 20 is invalid: must be <= 4 m"),
        "{e}"
    );
    let e = refused(&ts, "tractor.kappa_fr", 1.5);
    assert!(
        e.contains("tractor.kappa_fr = 1.5 is invalid: must lie in [0, 1]"),
        "{e}"
    );
    let e = refused(&ts, "tractor.yaw_inertia", 1.0);
    assert!(
        e.contains("tractor.yaw_inertia = 1 is invalid: must be >= "),
        "{e}"
    );
    // The default tank T3 (2a = 2.14 m) on a 1 m semitrailer track: refused by its track.
    let e = refused(&ts, "semitrailer.t_3", 1.0);
    assert!(
        e.contains("tank_half_width = ") && e.contains("tank width 2a / semitrailer.t_3 = 2.1"),
        "{e}"
    );
    // The single unit's narrow track does not refuse the tractor-semitrailer's tank; choosing the
    // single unit then does.
    let e = refused(
        &[("vehicle", TRACTOR), ("vehicle.track_width", 1.0)],
        "vehicle",
        1.0,
    );
    assert!(e.contains("tank width 2a / vehicle.track_width"), "{e}");
}

/// The texts of the messages at `category` that contain `what`.
fn logged(f: &Fmu, category: &str, what: &str) -> Vec<String> {
    f.messages()
        .into_iter()
        .filter(|m| m.category == category && m.text.contains(what))
        .map(|m| m.text)
        .collect()
}

/// `vehicle.roll_stiffness` and `tank_length` with `vehicle = tractor_semitrailer`, or a
/// `semitrailer.*` parameter and `compartment_fills = individual` with `single_unit`, are named
/// ignored once, at logEvents, at the end of initialization (not refused, not silent); nothing is
/// named when every parameter set is used.
#[test]
fn unused_parameters_are_named_ignored_once() {
    let f = ready_logging(&[
        ("vehicle", TRACTOR),
        ("vehicle.roll_stiffness", 2e6),
        ("tank_length", 8.0),
        ("semitrailer.k_f3", 400e3),
    ]);
    for k in 0..20 {
        assert_eq!(f.step(k as f64 * 0.01, 0.01), Fmi2Status::Ok);
    }
    let m = logged(&f, "logEvents", "ignored");
    assert_eq!(m.len(), 1, "{:?}", f.messages());
    assert!(
        m[0].contains("fmi2ExitInitializationMode")
            && m[0].contains("vehicle = tractor_semitrailer does not use")
            && m[0].contains("vehicle.roll_stiffness = 2000000")
            && m[0].contains("tank_length = 8")
            && !m[0].contains("semitrailer.k_f3"),
        "{}",
        m[0]
    );
    assert_eq!(f.errors(), 0);

    let f = ready_logging(&[
        ("semitrailer.k_f3", 400e3),
        ("compartment_fills", 2.0),
        ("vehicle.roll_stiffness", 2e6),
    ]);
    let m = logged(&f, "logEvents", "ignored");
    assert_eq!(m.len(), 1, "{:?}", f.messages());
    assert!(
        m[0].contains("vehicle = single_unit does not use")
            && m[0].contains("semitrailer.k_f3 = 400000")
            && m[0].contains("compartment_fills = individual")
            && !m[0].contains("roll_stiffness"),
        "{}",
        m[0]
    );

    let f = ready_logging(&[("vehicle", TRACTOR), ("semitrailer.k_f3", 400e3)]);
    assert!(
        logged(&f, "logEvents", "ignored").is_empty(),
        "{:?}",
        f.messages()
    );
    // After fmi2Reset a new initialization names them again, once.
    let f = ready_logging(&[("vehicle", TRACTOR), ("vehicle.sprung_mass", 9000.0)]);
    assert_eq!(logged(&f, "logEvents", "ignored").len(), 1);
    assert_eq!(unsafe { fmi2Reset(f.c) }, Fmi2Status::Ok);
    assert_eq!(f.set("vehicle", TRACTOR), Fmi2Status::Ok);
    assert_eq!(f.set("vehicle.sprung_mass", 9000.0), Fmi2Status::Ok);
    assert_eq!(unsafe { fmi2EnterInitializationMode(f.c) }, Fmi2Status::Ok);
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, Fmi2Status::Ok);
    assert_eq!(logged(&f, "logEvents", "ignored").len(), 2);
}

/// The Magic Formula's `road_friction` and `tyres_per_side.*` with `tyres = linear` (the
/// default) are named ignored once at logEvents, alone or after the vehicle's; with
/// `tyres = magic_formula` they are used and not named.
#[test]
fn magic_formula_parameters_with_linear_tyres_are_named_ignored() {
    let f = ready_logging(&[("road_friction", 0.5), ("tyres_per_side.rear", 4.0)]);
    let m = logged(&f, "logEvents", "ignored");
    assert_eq!(m.len(), 1, "{:?}", f.messages());
    assert!(
        m[0].contains(
            "tyres = linear does not use road_friction = 0.5, tyres_per_side.rear = 4 \
             (the Magic Formula's parameters): ignored"
        ) && !m[0].contains("vehicle ="),
        "{}",
        m[0]
    );
    let f = ready_logging(&[("semitrailer.k_f3", 400e3), ("road_friction", 0.7)]);
    let m = logged(&f, "logEvents", "ignored");
    assert_eq!(m.len(), 1, "{:?}", f.messages());
    assert!(
        m[0].contains("semitrailer.k_f3 = 400000 (the tractor-semitrailer's parameters): ignored; tyres = linear does not use road_friction = 0.7"),
        "{}",
        m[0]
    );
    let f = ready_logging(&[("tyres", 2.0), ("road_friction", 0.5)]);
    assert!(
        logged(&f, "logEvents", "ignored").is_empty(),
        "{:?}",
        f.messages()
    );
    // The tractor-semitrailer's magic_formula tyres use road_friction but not the single unit's
    // two axles' tyre counts (its axle groups have their own, docs/model.md 11.4).
    let f = ready_logging(&[
        ("vehicle", TRACTOR),
        ("tyres", 2.0),
        ("road_friction", 0.5),
        ("tyres_per_side.rear", 4.0),
    ]);
    let m = logged(&f, "logEvents", "ignored");
    assert_eq!(m.len(), 1, "{:?}", f.messages());
    assert!(
        m[0].contains("vehicle = tractor_semitrailer does not use tyres_per_side.rear = 4")
            && !m[0].contains("road_friction"),
        "{}",
        m[0]
    );
}

/// The tractor-semitrailer's configuration warnings are computed from its own masses: a heavy
/// single-unit truck it does not use warns of nothing, a 600 t semitrailer tare warns with its
/// own empty mass, a dense cargo with its own tank and masses (28.8 m3 of liquid at 3000 kg/m3
/// over 16.4 t: 5.2683).
#[test]
fn warnings_quote_the_chosen_vehicles_masses() {
    let f = Fmu::at(Some(c"file:///tmp/TankerSlosh/resources"), true);
    assert_eq!(f.set("vehicle", TRACTOR), Fmi2Status::Ok);
    assert_eq!(
        f.set("vehicle.sprung_mass", 60000.0),
        Fmi2Status::Ok,
        "{:?}",
        f.messages()
    );
    assert!(
        logged(&f, "logStatusWarning", "vehicle mass").is_empty(),
        "{:?}",
        f.messages()
    );
    assert_eq!(f.set("semitrailer.m_t", 600000.0), Fmi2Status::Warning);
    let w = logged(&f, "logStatusWarning", "vehicle mass without the liquid");
    assert_eq!(w.len(), 1, "{:?}", f.messages());
    // 4300 + 1300 + 700 + 2000 + 2100 + 600000 kg.
    assert!(w[0].contains("= 610400.0000 is above 44000 kg"), "{}", w[0]);

    let f = Fmu::at(Some(c"file:///tmp/TankerSlosh/resources"), true);
    assert_eq!(f.set("vehicle", TRACTOR), Fmi2Status::Ok);
    assert_eq!(f.set("liquid_density", 3000.0), Fmi2Status::Warning);
    let w = logged(
        &f,
        "logStatusWarning",
        "full liquid mass / empty vehicle mass",
    );
    assert_eq!(w.len(), 1, "{:?}", f.messages());
    let area = tanker_slosh::TankPreset::T3.section();
    let ratio = std::f64::consts::PI * area.a * area.b * 12.0 * 3000.0 / 16400.0;
    assert!(
        w[0].contains(&format!("= {ratio:.4} is above 4")),
        "{} ({ratio})",
        w[0]
    );
}

/// A state saved with own tractor-semitrailer parameters, serialized and restored into a fresh
/// instance, continues exactly as the original and keeps the parameters.
#[test]
fn serialized_state_keeps_the_own_parameters() {
    let setup = [
        ("vehicle", TRACTOR),
        ("semitrailer.k_f3", 250e3),
        ("tractor.wheelbase", 4.2),
    ];
    let a = ready_logging(&setup);
    for k in 0..30 {
        assert_eq!(a.set("steer", 0.02), Fmi2Status::Ok);
        assert_eq!(a.step(k as f64 * 0.01, 0.01), Fmi2Status::Ok);
    }
    let mut s: Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(a.get_state(&mut s), Fmi2Status::Ok);
    let bytes = a.serialize(s);
    let b = ready_logging(&[("vehicle", TRACTOR)]);
    let mut s2: Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(b.deserialize(&bytes, &mut s2), Fmi2Status::Ok);
    assert_eq!(
        unsafe { fmi2SetFMUstate(b.c, s2) },
        Fmi2Status::Ok,
        "{:?}",
        b.messages()
    );
    assert_eq!(b.get("semitrailer.k_f3"), 250e3);
    assert_eq!(b.get("tractor.wheelbase"), 4.2);
    // A value not set follows the preset and the roll plane, as in the original.
    assert_eq!(b.get("tractor.yaw_inertia"), a.get("tractor.yaw_inertia"));
    for k in 30..60 {
        for f in [&a, &b] {
            assert_eq!(f.set("steer", 0.02), Fmi2Status::Ok);
            assert_eq!(f.step(k as f64 * 0.01, 0.01), Fmi2Status::Ok);
        }
        assert_eq!(a.get("roll_angle").to_bits(), b.get("roll_angle").to_bits());
        assert_eq!(
            a.get("load_transfer_ratio_3").to_bits(),
            b.get("load_transfer_ratio_3").to_bits()
        );
    }
    let _ = vr("semitrailer.k_f3");
    assert_eq!(a.free_state(&mut s), Fmi2Status::Ok);
    assert_eq!(b.free_state(&mut s2), Fmi2Status::Ok);
}
