//! The single unit through the wheel lift through FMI 3.0 (docs/model.md section 11): the
//! parameters `contact`, `tyres` (Enumerations, fmi3SetInt64), `road_friction` and
//! `tyres_per_side.*` (Int32), the outputs `lift_height_1`..`_3`, `rolled_over`, `sliding`; a
//! rigid unit on a slow a_y ramp in Co-Simulation gives the core's `LiftModel` bit for bit, lifts
//! at g T / (2 h) within 1% and ends with Discard and terminateSimulation on its side; Model
//! Exchange refuses the options by name.

mod common;
use common::fmi3::Instance3;

use tanker_slosh::fmi3::api::*;
use tanker_slosh::fmi3::types::Fmi3Status;
use tanker_slosh::fmu::variables::{by_name, Type};
use tanker_slosh::vehicle::lift::{Contact, Drive, LiftConfig, LiftModel, Phase};
use tanker_slosh::{LiquidModel, Mode, ModelConfig, G};

fn vr(name: &str) -> u32 {
    by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

fn set(f: &Instance3, name: &str, v: f64) -> Fmi3Status {
    let r = vr(name);
    match by_name(name).unwrap().ty {
        Type::Real => unsafe { fmi3SetFloat64(f.c, &r, 1, &v, 1) },
        Type::Enumeration(_) => unsafe { fmi3SetInt64(f.c, &r, 1, &(v as i64), 1) },
        Type::Integer => unsafe { fmi3SetInt32(f.c, &r, 1, &(v as i32), 1) },
        Type::Boolean => unsafe { fmi3SetBoolean(f.c, &r, 1, &(v as u8), 1) },
    }
}

fn get(f: &Instance3, name: &str) -> f64 {
    let mut x = 0.0;
    assert_eq!(
        unsafe { fmi3GetFloat64(f.c, &vr(name), 1, &mut x, 1) },
        Fmi3Status::Ok
    );
    x
}

fn get_bool(f: &Instance3, name: &str) -> bool {
    let mut x = 0u8;
    assert_eq!(
        unsafe { fmi3GetBoolean(f.c, &vr(name), 1, &mut x, 1) },
        Fmi3Status::Ok
    );
    x != 0
}

/// The rigid unit of tests/wheel_lift.rs in mode roll_plane with unilateral contact, in Step
/// Mode at t = 0.
fn ready() -> Instance3 {
    let f = Instance3::instantiate(false, tanker_slosh::fmi3::instantiation_token());
    for (n, v) in [
        ("mode", f64::from(Mode::RollPlane.code())),
        ("liquid", f64::from(LiquidModel::Rigid.code())),
        ("vehicle.roll_stiffness", 1e8),
        ("vehicle.roll_damping", 1e6),
        ("contact", f64::from(Contact::Unilateral.code())),
        ("tyres_per_side.rear", 3.0),
        ("fill", 0.6),
    ] {
        assert_eq!(set(&f, n, v), Fmi3Status::Ok, "{n}: {:?}", f.log);
    }
    assert_eq!(
        unsafe { fmi3EnterInitializationMode(f.c, 0, 0.0, 0.0, 0, 0.0) },
        Fmi3Status::Ok
    );
    assert_eq!(unsafe { fmi3ExitInitializationMode(f.c) }, Fmi3Status::Ok);
    f
}

/// A 0.1 m/s^3 a_y ramp held over 10 ms steps: the FMU's outputs are the core's bit for bit, the
/// first lift is at the core's a_y and within 1% of g T / (2 h), lift_height_1 rises from 0,
/// rolled_over turns true and the step to the unit's side returns Discard with
/// terminateSimulation.
#[test]
fn rigid_unit_on_a_slow_ramp_equals_the_core_and_tips_at_t_over_2h() {
    let f = ready();
    let mut n = 0i32;
    assert_eq!(
        unsafe { fmi3GetInt32(f.c, &vr("tyres_per_side.rear"), 1, &mut n, 1) },
        Fmi3Status::Ok
    );
    assert_eq!(n, 3);
    let mut cfg = ModelConfig {
        mode: Mode::RollPlane,
        liquid: LiquidModel::Rigid,
        ..ModelConfig::default()
    };
    cfg.truck.roll_stiffness = 1e8;
    cfg.truck.roll_damping = 1e6;
    let mut lift = LiftConfig {
        contact: Contact::Unilateral,
        ..LiftConfig::default()
    };
    lift.tyres_per_side.rear = 3;
    let mut m = LiftModel::new(cfg, lift, 0.6).unwrap();
    m.set_state(0.0, [0.0; 8], Phase::Contact, Drive::default())
        .unwrap();
    let (h_cg, _, _) = m.rest_properties();
    let closed = G * cfg.truck.track_width / (2.0 * h_cg);
    let (mut lift_ay, mut rolled, mut ended) = (None, false, false);
    for k in 0..20_000 {
        let (t, h) = (k as f64 * 0.01, 0.01);
        let a_y = 0.1 * t;
        assert_eq!(set(&f, "a_y", a_y), Fmi3Status::Ok);
        let (mut ev, mut term, mut early, mut last) = (0u8, 0u8, 0u8, 0.0);
        let st = unsafe { fmi3DoStep(f.c, t, h, 1, &mut ev, &mut term, &mut early, &mut last) };
        let core = m
            .set_drive(Drive {
                a_y,
                ..Drive::default()
            })
            .and_then(|()| m.step(h));
        if st == Fmi3Status::Discard {
            assert!(core.is_err() && term == 1);
            ended = true;
            break;
        }
        assert!(st <= Fmi3Status::Warning, "{st:?}");
        core.unwrap();
        let o = m.outputs();
        let w = m.liquid_wrench();
        for (name, v) in [
            ("roll_angle", o.roll_angle),
            ("load_transfer_ratio", o.load_transfer_ratio),
            ("lift_height_1", o.lift_height[0]),
            ("lift_height_2", o.lift_height[1]),
            ("lift_height_3", 0.0),
            ("slosh_force", w[0]),
            ("slosh_moment", w[2]),
            ("lateral_acceleration", o.lateral_acceleration),
        ] {
            assert_eq!(get(&f, name).to_bits(), v.to_bits(), "{name} at t = {t}");
        }
        assert_eq!(get_bool(&f, "rolled_over"), o.rolled_over);
        assert_eq!(get_bool(&f, "sliding"), o.sliding);
        assert_eq!(get_bool(&f, "valid"), o.valid);
        if lift_ay.is_none() {
            if get_bool(&f, "wheel_lift") {
                lift_ay = Some(a_y);
                assert!(m.lifts() == 1 && get_bool(&f, "valid"));
            } else {
                assert_eq!(get(&f, "lift_height_1"), 0.0);
            }
        }
        rolled |= o.rolled_over;
    }
    let ay = lift_ay.expect("no lift");
    assert!((ay / closed - 1.0).abs() < 0.01, "{ay} vs {closed}");
    assert!(rolled && ended, "rolled {rolled} ended {ended}");
}

/// Model Exchange refuses unilateral contact by name, saying why, and takes Magic Formula tyres
/// (with bilateral contact); an unknown item and road_friction 3 are refused by name in
/// Co-Simulation.
#[test]
fn refused_by_name() {
    let f = Instance3::instantiate(true, tanker_slosh::fmi3::instantiation_token());
    assert_eq!(set(&f, "contact", 2.0), Fmi3Status::Error);
    let log = f.log.lock().unwrap().join("\n");
    assert!(
        log.contains("contact = unilateral is invalid in Model Exchange")
            && log.contains("new degree of freedom"),
        "{log}"
    );
    let f = Instance3::instantiate(true, tanker_slosh::fmi3::instantiation_token());
    assert_eq!(set(&f, "tyres", 2.0), Fmi3Status::Ok);
    for (n, v, want) in [
        ("contact", 0.0, "2 (unilateral)"),
        ("road_friction", 3.0, "(0, 2]"),
        ("tyres_per_side.front", 0.0, "1 (singles) to 4"),
    ] {
        let f = Instance3::instantiate(false, tanker_slosh::fmi3::instantiation_token());
        assert_eq!(set(&f, n, v), Fmi3Status::Error);
        let log = f.log.lock().unwrap().join("\n");
        assert!(log.contains(n) && log.contains(want), "{log}");
    }
}
