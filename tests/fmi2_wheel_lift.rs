//! The single unit through the wheel lift through the FMU (docs/model.md section 11; the
//! parameters `contact`, `tyres`, `road_friction`, `tyres_per_side.*` and the outputs
//! `lift_height_1`..`_3`, `rolled_over`, `sliding`): a rigid unit on a slow a_y ramp tips at the
//! core's lift and at g T / (2 h), the FMU's outputs are the core's `LiftModel`'s bit for bit, it
//! equals section 5's model before any lift, FMU states carry the lift, and bad values are
//! refused by name.

use std::ffi::CString;

mod common;
use common::{callbacks, vr, Fmu, Log};

use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::serialize::crc32;
use tanker_slosh::fmi2::types::*;
use tanker_slosh::tyre::{Tyres, TyresPerSide};
use tanker_slosh::vehicle::lift::{Contact, Drive, LiftConfig, LiftModel, Phase};
use tanker_slosh::{LiquidModel, Mode, ModelConfig, G};

/// The Real outputs compared, with what the core's wheel-lift model gives for each.
const REALS: [&str; 14] = [
    "roll_angle",
    "pendulum_angle",
    "slosh_force",
    "slosh_force_vertical",
    "slosh_moment",
    "lateral_acceleration",
    "yaw_rate",
    "sideslip",
    "roll_rate",
    "pendulum_rate",
    "load_transfer_ratio",
    "lift_height_1",
    "lift_height_2",
    "lift_height_3",
];
const BOOLS: [&str; 4] = ["wheel_lift", "rolled_over", "sliding", "valid"];

fn core_reals(m: &LiftModel) -> [f64; 14] {
    let o = m.outputs();
    let w = m.liquid_wrench();
    [
        o.roll_angle,
        o.pendulum_angle,
        w[0],
        w[1],
        w[2],
        o.lateral_acceleration,
        o.yaw_rate,
        o.sideslip,
        o.roll_rate,
        m.state()[5],
        o.load_transfer_ratio,
        o.lift_height[0],
        o.lift_height[1],
        0.0,
    ]
}

fn core_bools(m: &LiftModel) -> [bool; 4] {
    let o = m.outputs();
    [
        m.phase() != Phase::Contact || o.load_transfer_ratio.abs() >= 1.0,
        o.rolled_over,
        o.sliding,
        o.valid,
    ]
}

fn fmu_reals(f: &Fmu) -> [f64; 14] {
    REALS.map(|n| f.get(n))
}

fn fmu_bools(f: &Fmu) -> [bool; 4] {
    BOOLS.map(|n| f.get_bool(n))
}

/// The rigid vehicle of tests/wheel_lift.rs: the liquid rigid at its centroid, the suspension
/// 1e8 N m/rad and damped (a roll of about 1e-4 rad at the tipping point).
fn rigid_setup(mode: Mode) -> Vec<(&'static str, f64)> {
    vec![
        ("mode", f64::from(mode.code())),
        ("liquid", f64::from(LiquidModel::Rigid.code())),
        ("vehicle.roll_stiffness", 1e8),
        ("vehicle.roll_damping", 1e6),
        ("contact", f64::from(Contact::Unilateral.code())),
        ("fill", 0.6),
    ]
}

fn rigid_config(mode: Mode) -> ModelConfig {
    let mut cfg = ModelConfig {
        mode,
        liquid: LiquidModel::Rigid,
        ..ModelConfig::default()
    };
    cfg.truck.roll_stiffness = 1e8;
    cfg.truck.roll_damping = 1e6;
    cfg
}

fn unilateral(tyres: Tyres) -> LiftConfig {
    LiftConfig {
        contact: Contact::Unilateral,
        tyres,
        ..LiftConfig::default()
    }
}

/// The core's wheel-lift model driven as the FMU drives it: at rest in contact, the drive of the
/// inputs held over each communication step.
fn core(cfg: ModelConfig, lift: LiftConfig, fill: f64) -> LiftModel {
    let mut m = LiftModel::new(cfg, lift, fill).unwrap();
    m.set_state(0.0, [0.0; 8], Phase::Contact, Drive::default())
        .unwrap();
    m
}

/// A rigid unit in mode roll_plane on a slow ramp a_y = 0.1 m/s^3 t (held over each 10 ms step):
/// through the FMU with contact = unilateral it first lifts at the a_y where the core's
/// `LiftModel` lifts and at g T / (2 h) within 1% (h the unit's centre-of-gravity height at rest,
/// the closed form of tests/wheel_lift.rs); lift_height_1 and _2 are 0 before the lift and rise
/// past the two-inch line after it, rolled_over turns true, the step where the unit lies on its
/// side returns Discard and asks to terminate; every output equals the core's bit for bit on the
/// way.
#[test]
fn rigid_unit_on_a_slow_ramp_tips_at_t_over_2h_as_the_core_bit_for_bit() {
    let f = Fmu::ready(&rigid_setup(Mode::RollPlane));
    let mut m = core(
        rigid_config(Mode::RollPlane),
        unilateral(Tyres::Linear),
        0.6,
    );
    let (h_cg, _, _) = m.rest_properties();
    let closed = G * m.model().config().truck.track_width / (2.0 * h_cg);
    let h = 0.01;
    let (mut lift_ay, mut core_lift_ay, mut rolled_at, mut max_lift) = (None, None, None, 0.0f64);
    let mut discarded = false;
    for k in 0..20_000 {
        let t = k as f64 * h;
        let a_y = 0.1 * t;
        assert_eq!(f.set("a_y", a_y), Fmi2Status::Ok);
        let st = f.step(t, h);
        let core_step = m
            .set_drive(Drive {
                a_y,
                ..Drive::default()
            })
            .and_then(|()| m.step(h));
        if st == Fmi2Status::Discard {
            assert!(core_step.is_err(), "the core went on at t = {t}");
            discarded = true;
            break;
        }
        assert!(
            matches!(st, Fmi2Status::Ok | Fmi2Status::Warning),
            "t = {t}: {st:?} {:?}",
            f.messages()
        );
        core_step.unwrap();
        let (a, b) = (fmu_reals(&f), core_reals(&m));
        for i in 0..REALS.len() {
            assert_eq!(
                a[i].to_bits(),
                b[i].to_bits(),
                "{} at t = {t}: {} vs {}",
                REALS[i],
                a[i],
                b[i]
            );
        }
        assert_eq!(fmu_bools(&f), core_bools(&m), "t = {t}");
        let lift = f.get("lift_height_1");
        assert_eq!(lift.to_bits(), f.get("lift_height_2").to_bits());
        if lift_ay.is_none() {
            if f.get_bool("wheel_lift") {
                lift_ay = Some(f.get("lateral_acceleration"));
            } else {
                assert_eq!(lift, 0.0, "t = {t}");
            }
        }
        if core_lift_ay.is_none() && m.lifts() > 0 {
            core_lift_ay = Some(m.outputs().lateral_acceleration);
        }
        max_lift = max_lift.max(lift);
        if rolled_at.is_none() && f.get_bool("rolled_over") {
            rolled_at = Some(t + h);
            assert!(!f.get_bool("valid"));
        }
        assert_eq!(f.get("lift_height_3"), 0.0);
    }
    let ay = lift_ay.expect("no lift through the FMU");
    assert_eq!(Some(ay), core_lift_ay);
    let err = ay / closed - 1.0;
    assert!(
        err.abs() < 0.01,
        "a_y at lift {ay} vs g T/(2h) {closed}: {err:e}"
    );
    assert!(rolled_at.is_some(), "rolled_over never turned true");
    assert!(max_lift > 0.0508, "largest lift height {max_lift}");
    assert!(discarded, "the unit never reached its side");
    let mut terminate = 0;
    assert_eq!(
        unsafe { fmi2GetBooleanStatus(f.c, FMI2_TERMINATED, &mut terminate) },
        Fmi2Status::Ok
    );
    assert_eq!(terminate, 1);
    println!(
        "FMU ramp: lift at a_y {ay:.5} m/s^2 (g T/2h {closed:.5}, {err:.2e}), rolled over at {:?} s, largest lift {max_lift:.3} m",
        rolled_at
    );
}

/// A 0.5 Hz single-sine lane change of road-wheel amplitude `amp` [rad] (steering ratio 1).
fn sine(amp: f64, t: f64) -> f64 {
    if t < 2.0 {
        amp * (std::f64::consts::PI * t).sin()
    } else {
        0.0
    }
}

/// Lane changes past the first lift of section 5's model (1.3 and 1.6 times the amplitude that
/// takes it to |LTR| = 1) with contact = unilateral and magic_formula tyres, on a dry road with
/// the default tyres and on a road of friction 0.8 with single rear tyres: every output of the
/// FMU equals the core's `LiftModel` bit for bit at each 10 ms step over 6 s; the runs leave the
/// linear range (a wheel lifts or an axle slides in each).
#[test]
fn lane_change_with_magic_formula_tyres_equals_the_core_bit_for_bit() {
    let probe = Fmu::ready(&[("fill", 0.6)]);
    let mut peak = 0.0f64;
    for k in 0..400 {
        let t = k as f64 * 0.01;
        probe.set("steer", sine(0.02, t));
        assert_eq!(probe.step(t, 0.01), Fmi2Status::Ok);
        peak = peak.max(probe.get("load_transfer_ratio").abs());
    }
    for (scale, friction, rear) in [(1.3, 1.0, 2u32), (1.6, 0.8, 1)] {
        let amp = scale * 0.02 / peak;
        let f = Fmu::ready(&[
            ("fill", 0.6),
            ("contact", 2.0),
            ("tyres", 2.0),
            ("road_friction", friction),
            ("tyres_per_side.rear", f64::from(rear)),
        ]);
        let lift = LiftConfig {
            road_friction: friction,
            tyres_per_side: TyresPerSide { front: 1, rear },
            ..unilateral(Tyres::MagicFormula)
        };
        let mut m = core(ModelConfig::default(), lift, 0.6);
        let (mut lifted, mut slid) = (false, false);
        for k in 0..600 {
            let t = k as f64 * 0.01;
            let steer = sine(amp, t);
            assert!(matches!(
                f.set("steer", steer),
                Fmi2Status::Ok | Fmi2Status::Warning
            ));
            assert!(
                matches!(f.step(t, 0.01), Fmi2Status::Ok | Fmi2Status::Warning),
                "{:?}",
                f.messages()
            );
            m.set_drive(Drive {
                steer,
                ..Drive::default()
            })
            .unwrap();
            m.step(0.01).unwrap();
            let (a, b) = (fmu_reals(&f), core_reals(&m));
            for i in 0..REALS.len() {
                assert_eq!(
                    a[i].to_bits(),
                    b[i].to_bits(),
                    "{} at t = {t}: {} vs {}",
                    REALS[i],
                    a[i],
                    b[i]
                );
            }
            assert_eq!(fmu_bools(&f), core_bools(&m), "t = {t}");
            lifted |= f.get("lift_height_1") > 0.0;
            slid |= f.get_bool("sliding");
        }
        println!(
            "scale {scale}, friction {friction}: lifted {lifted} ({} lifts), slid {slid}",
            m.lifts()
        );
        assert!(lifted || slid, "scale {scale}: neither a lift nor a slide");
    }
}

/// Check 1 through the FMU: before any lift, contact = unilateral with linear tyres gives section
/// 5's outputs (the default FMU's): each of the 14 single-unit outputs within 1e-6 of its peak in
/// a lane change that lifts no wheel (sampled every 10 ms over 5 s; two independent codes, the
/// liquid's wrench included), for the sloshing and the rigid liquid.
#[test]
fn unilateral_equals_bilateral_before_any_lift() {
    for liquid in [LiquidModel::Sloshing, LiquidModel::Rigid] {
        let l = f64::from(liquid.code());
        let a = Fmu::ready(&[("fill", 0.6), ("liquid", l)]);
        let b = Fmu::ready(&[("fill", 0.6), ("liquid", l), ("contact", 2.0)]);
        let mut peak = [0.0f64; 11];
        let mut diff = [0.0f64; 11];
        for k in 0..500 {
            let t = k as f64 * 0.01;
            for f in [&a, &b] {
                f.set("steer", sine(0.02, t));
                assert_eq!(f.step(t, 0.01), Fmi2Status::Ok, "{:?}", f.messages());
            }
            let (ra, rb) = (fmu_reals(&a), fmu_reals(&b));
            for i in 0..11 {
                peak[i] = peak[i].max(ra[i].abs());
                diff[i] = diff[i].max((ra[i] - rb[i]).abs());
            }
            assert_eq!(fmu_bools(&a), fmu_bools(&b), "t = {t}");
            assert!(b.get_bool("valid") && !b.get_bool("wheel_lift"));
            assert_eq!(b.get("lift_height_1"), 0.0);
        }
        assert!(peak[10] > 0.1 && peak[10] < 0.9, "peak LTR {}", peak[10]);
        for i in 0..11 {
            assert!(
                diff[i] <= 1e-6 * peak[i].max(1e-3),
                "{liquid:?} {}: {} of {}",
                REALS[i],
                diff[i],
                peak[i]
            );
        }
        assert!(peak[2] > 1e3, "slosh_force peak {}", peak[2]);
    }
}

/// An FMU state taken while the unit pivots (after its first lift) continues bit for bit, in the
/// instance and in another one from its serialized bytes (format version 5, which carries the
/// wheel-lift configuration, phase and record); a bad tyre count in a blob is refused by name and
/// a version 4 blob still decodes.
#[test]
fn fmu_state_carries_the_lift_bit_for_bit() {
    let f = Fmu::ready(&rigid_setup(Mode::RollPlane));
    let h = 0.01;
    let mut k = 0;
    let ramp = |k: usize| 0.1 * k as f64 * h;
    while !f.get_bool("wheel_lift") {
        f.set("a_y", ramp(k));
        f.step(k as f64 * h, h);
        k += 1;
        assert!(k < 10_000);
    }
    // A few steps into the pivot, so that psi, psi' and the step size are not trivial.
    for _ in 0..5 {
        f.set("a_y", ramp(k));
        f.step(k as f64 * h, h);
        k += 1;
    }
    assert!(f.get("lift_height_1") > 0.0);
    let mut s: Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut s), Fmi2Status::Ok);
    let bytes = f.serialize(s);
    assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()), 5);
    let run = |f: &Fmu, k0: usize| -> Vec<u64> {
        let mut out = Vec::new();
        for k in k0..k0 + 50 {
            f.set("a_y", ramp(k));
            let st = f.step(k as f64 * h, h);
            out.push(st as i32 as u64);
            out.extend(fmu_reals(f).map(f64::to_bits));
            out.extend(fmu_bools(f).map(u64::from));
        }
        out
    };
    let first = run(&f, k);
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, Fmi2Status::Ok);
    assert_eq!(run(&f, k), first);
    let g = Fmu::ready(&[]);
    let mut s2: Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(
        g.deserialize(&bytes, &mut s2),
        Fmi2Status::Ok,
        "{:?}",
        g.messages()
    );
    assert_eq!(
        unsafe { fmi2SetFMUstate(g.c, s2) },
        Fmi2Status::Ok,
        "{:?}",
        g.messages()
    );
    assert_eq!(g.get("lift_height_1").to_bits(), {
        // the state restored: the outputs at the saved time
        assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, Fmi2Status::Ok);
        f.get("lift_height_1").to_bits()
    });
    assert_eq!(run(&g, k), first);
    // A blob whose tyre count is 0 (CRC made right) is refused by name; a version 4 blob (the
    // bytes before the wheel-lift block) decodes with section 5's contact and tyres.
    let reseal = |mut b: Vec<u8>| {
        let n = b.len();
        let crc = crc32(&b[..n - 4]);
        b[n - 4..].copy_from_slice(&crc.to_le_bytes());
        b
    };
    let mut bad = bytes.clone();
    bad[966] = 0;
    let mut s3: Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(g.deserialize(&reseal(bad), &mut s3), Fmi2Status::Error);
    assert!(
        g.last_error().contains("tyres_per_side.front = 0"),
        "{}",
        g.last_error()
    );
    let h = Fmu::ready(&[]);
    let mut s4: Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(h.get_state(&mut s4), Fmi2Status::Ok);
    let mut v4 = h.serialize(s4)[..968].to_vec();
    v4[8..12].copy_from_slice(&4u32.to_le_bytes());
    v4[12..16].copy_from_slice(&968u32.to_le_bytes());
    let mut s5: Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(
        h.deserialize(&reseal(v4), &mut s5),
        Fmi2Status::Ok,
        "{:?}",
        h.messages()
    );
    assert_eq!(unsafe { fmi2SetFMUstate(h.c, s5) }, Fmi2Status::Ok);
    assert!(h.inst().model().lift_model().is_none());
    f.free_state(&mut s);
    g.free_state(&mut s2);
    h.free_state(&mut s4);
    h.free_state(&mut s5);
}

/// Instantiated for `ty`, `setup` set one at a time: the status of the last set and the message.
fn try_setup(ty: i32, setup: &[(&str, f64)]) -> (Fmi2Status, String) {
    let log = Box::new(Log::default());
    let cb = Box::new(callbacks(&log));
    let guid = CString::new(tanker_slosh::fmi2::guid()).unwrap();
    let c = unsafe {
        fmi2Instantiate(
            c"test".as_ptr(),
            ty,
            guid.as_ptr(),
            std::ptr::null(),
            &*cb,
            0,
            0,
        )
    };
    assert!(!c.is_null());
    let mut st = Fmi2Status::Ok;
    for (n, v) in setup {
        let row = tanker_slosh::fmi2::variables::by_name(n).unwrap();
        st = match row.ty {
            tanker_slosh::fmi2::variables::Type::Real => unsafe { fmi2SetReal(c, &vr(n), 1, v) },
            _ => unsafe { fmi2SetInteger(c, &vr(n), 1, &(*v as i32)) },
        };
        if st != Fmi2Status::Ok {
            break;
        }
    }
    let text = log
        .msgs
        .lock()
        .unwrap()
        .iter()
        .rev()
        .find(|m| m.status == Fmi2Status::Error)
        .map(|m| m.text.clone())
        .unwrap_or_default();
    unsafe { fmi2FreeInstance(c) };
    (st, text)
}

/// Bad values are refused by name with their limits: road_friction 0 and 3 (outside (0, 2]), a
/// contact or tyres value that is no item, a tyre count of 0 or 5; unilateral contact with vehicle
/// = tractor_semitrailer (whichever is set first), naming the parameter, while its magic_formula
/// tyres pass in both interfaces; unilateral contact in Model Exchange, saying why
/// (magic_formula tyres alone pass there); the good values pass.
#[test]
fn bad_values_are_refused_by_name() {
    let cs = FMI2_CO_SIMULATION;
    for bad in [0.0, 3.0, -1.0] {
        let (st, msg) = try_setup(cs, &[("road_friction", bad)]);
        assert_eq!(st, Fmi2Status::Error);
        assert!(
            msg.contains("road_friction") && msg.contains("(0, 2]"),
            "{msg}"
        );
    }
    let (st, msg) = try_setup(cs, &[("contact", 3.0)]);
    assert_eq!(st, Fmi2Status::Error);
    assert!(
        msg.contains("contact") && msg.contains("1 (bilateral)") && msg.contains("2 (unilateral)"),
        "{msg}"
    );
    let (st, msg) = try_setup(cs, &[("tyres", 0.0)]);
    assert_eq!(st, Fmi2Status::Error);
    assert!(
        msg.contains("tyres") && msg.contains("2 (magic_formula)"),
        "{msg}"
    );
    for (n, bad) in [("tyres_per_side.front", 0.0), ("tyres_per_side.rear", 5.0)] {
        let (st, msg) = try_setup(cs, &[(n, bad)]);
        assert_eq!(st, Fmi2Status::Error);
        assert!(msg.contains(n) && msg.contains("1 (singles) to 4"), "{msg}");
    }
    for setup in [
        [("vehicle", 2.0), ("contact", 2.0)],
        [("contact", 2.0), ("vehicle", 2.0)],
    ] {
        let (st, msg) = try_setup(cs, &setup);
        assert_eq!(st, Fmi2Status::Error);
        assert!(
            msg.contains("contact") && msg.contains("single unit only"),
            "{msg}"
        );
    }
    // The tractor-semitrailer takes magic_formula tyres with bilateral contact (docs/model.md
    // 11.4), in both interfaces.
    for ty in [cs, FMI2_MODEL_EXCHANGE] {
        let (st, msg) = try_setup(ty, &[("vehicle", 2.0), ("tyres", 2.0)]);
        assert_eq!(st, Fmi2Status::Ok, "{msg}");
    }
    // Model Exchange refuses unilateral contact (with or without magic_formula tyres) and takes
    // magic_formula tyres with bilateral contact.
    let me = FMI2_MODEL_EXCHANGE;
    for setup in [
        &[("contact", 2.0)][..],
        &[("tyres", 2.0), ("contact", 2.0)][..],
    ] {
        let (st, msg) = try_setup(me, setup);
        assert_eq!(st, Fmi2Status::Error);
        assert!(
            msg.contains("contact = unilateral is invalid in Model Exchange")
                && msg.contains("hybrid"),
            "{msg}"
        );
    }
    let (st, msg) = try_setup(me, &[("tyres", 2.0), ("road_friction", 0.3)]);
    assert_eq!(st, Fmi2Status::Ok, "{msg}");
    let (st, msg) = try_setup(
        cs,
        &[
            ("contact", 2.0),
            ("tyres", 2.0),
            ("road_friction", 2.0),
            ("tyres_per_side.front", 4.0),
            ("tyres_per_side.rear", 1.0),
        ],
    );
    assert_eq!(st, Fmi2Status::Ok, "{msg}");
    // The tilt of the road is no FMU input: the model is driven on level ground.
    let f = Fmu::ready(&[("contact", 2.0), ("tyres", 2.0)]);
    let mut n = 0;
    assert_eq!(
        unsafe { fmi2GetInteger(f.c, &vr("tyres_per_side.rear"), 1, &mut n) },
        Fmi2Status::Ok
    );
    assert_eq!(n, 2);
    assert_eq!(
        f.inst().model().lift_model().unwrap().drive(),
        Drive::default()
    );
}
