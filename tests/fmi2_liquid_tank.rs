//! The FMU's parameters `liquid` (sloshing | rigid) and `tank` (T1..T5 | custom), issue 15 items 1
//! and 9. Each check rests on a fact outside the FMU: the linear steady state of the ordinary truck
//! in closed form (`Model::linear_steady_state` without a slosh mass), the pendulum of a paper tank
//! computed directly from its Table 1 axes, and the documented meaning of the enumeration values.

mod common;

use common::{vr, Fmu};
use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::types::Fmi2Status;
use tanker_slosh::{
    Inputs, LiquidModel, Model, ModelConfig, PendulumParams, PendulumSource, TankPreset,
};

fn get_int(f: &Fmu, name: &str) -> i32 {
    let mut x = 0;
    assert_eq!(
        unsafe { fmi2GetInteger(f.c, &vr(name), 1, &mut x) },
        Fmi2Status::Ok
    );
    x
}

/// `liquid = rigid` (value 2) is the ordinary truck: no slosh degree of freedom (pendulum angle and
/// slosh frequency 0) and, after 60 s of a small constant steer, the closed-form linear steady state
/// of the truck with the liquid rigid at its centroid.
#[test]
fn liquid_rigid_is_the_ordinary_truck() {
    let steer = 0.0005;
    let f = Fmu::ready(&[("liquid", 2.0), ("steer", steer), ("fill", 0.6)]);
    assert_eq!(get_int(&f, "liquid"), 2);
    let mut t = 0.0;
    for _ in 0..6000 {
        assert_eq!(f.step(t, 0.01), Fmi2Status::Ok);
        t += 0.01;
        assert_eq!(f.get("pendulum_angle"), 0.0);
    }
    assert_eq!(f.get("slosh_frequency"), 0.0);
    let cfg = ModelConfig {
        liquid: LiquidModel::Rigid,
        ..ModelConfig::default()
    };
    let m = Model::with_inputs(
        cfg,
        Inputs {
            steer,
            fill: 0.6,
            ..Inputs::default()
        },
    )
    .unwrap();
    let [_, r, phi, theta] = m.linear_steady_state();
    assert_eq!(theta, 0.0);
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(f.get("yaw_rate"), r) < 1e-4,
        "{} vs {r}",
        f.get("yaw_rate")
    );
    assert!(
        rel(f.get("roll_angle"), phi) < 1e-4,
        "{} vs {phi}",
        f.get("roll_angle")
    );
    // The sloshing default differs (the pendulum carries part of the liquid).
    let s = Fmu::ready(&[("steer", steer), ("fill", 0.6)]);
    assert_eq!(get_int(&s, "liquid"), 1);
    assert!(s.get("slosh_frequency") > 0.0);
}

/// An enumeration value outside 1..2 is refused with a message naming the items.
#[test]
fn liquid_out_of_range_is_refused() {
    let f = Fmu::new();
    assert_eq!(f.set("liquid", 3.0), Fmi2Status::Error);
    let e = f.last_error();
    assert!(
        e.contains("liquid = 3") && e.contains("sloshing") && e.contains("rigid"),
        "{e}"
    );
}

/// `tank = T1..T5` uses the paper tank's axes (the slosh frequency is that of the pendulum of the
/// Table 1 section, computed directly), whatever the axes parameters say and in whichever order
/// they are set; `custom` (the default, value 6) uses the axes, whose defaults are T3's.
#[test]
fn tank_by_name_overrides_the_axes() {
    for t in TankPreset::ALL {
        let want = PendulumParams::new(
            t.section(),
            5.3,
            1000.0,
            0.6,
            PendulumSource::Paper,
            LiquidModel::Sloshing,
        )
        .unwrap()
        .frequency_hz();
        for setup in [
            vec![("tank", t.code() as f64), ("tank_half_width", 1.1)],
            vec![("tank_half_width", 1.1), ("tank", t.code() as f64)],
        ] {
            let f = Fmu::ready(&setup);
            assert_eq!(get_int(&f, "tank"), t.code());
            let got = f.get("slosh_frequency");
            assert!(
                (got - want).abs() <= 1e-12 * want,
                "{}: {got} vs {want}",
                t.name()
            );
        }
    }
    let f = Fmu::ready(&[]);
    assert_eq!(get_int(&f, "tank"), 6);
    let t3 = PendulumParams::new(
        TankPreset::T3.section(),
        5.3,
        1000.0,
        0.6,
        PendulumSource::Paper,
        LiquidModel::Sloshing,
    )
    .unwrap()
    .frequency_hz();
    assert!((f.get("slosh_frequency") - t3).abs() <= 1e-12 * t3);
    let c = Fmu::ready(&[
        ("tank", 6.0),
        ("tank_half_width", 1.1),
        ("tank_half_height", 0.7),
    ]);
    assert!(
        (c.get("slosh_frequency") - t3).abs() > 1e-3 * t3,
        "custom axes are used"
    );
    assert_eq!(Fmu::new().set("tank", 7.0), Fmi2Status::Error);
}

/// The tank choice travels with a serialized FMU state into a fresh instance.
#[test]
fn tank_and_liquid_survive_serialization() {
    let f = Fmu::ready(&[("tank", 5.0), ("liquid", 2.0)]);
    let mut s = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut s), Fmi2Status::Ok);
    let bytes = f.serialize(s);
    let g = Fmu::new();
    let mut s2 = std::ptr::null_mut();
    assert_eq!(
        unsafe { fmi2DeSerializeFMUstate(g.c, bytes.as_ptr() as *const _, bytes.len(), &mut s2) },
        Fmi2Status::Ok
    );
    assert_eq!(unsafe { fmi2SetFMUstate(g.c, s2) }, Fmi2Status::Ok);
    assert_eq!(get_int(&g, "tank"), 5);
    assert_eq!(get_int(&g, "liquid"), 2);
}

/// The T1-T5 table of the README and of the FMU documentation are the presets' axes (Table 1:
/// area 2.4 m^2, a = sqrt(A (a/b) / pi)), to the 4 decimals printed.
#[test]
fn tank_tables_in_readme_and_documentation() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let html = tanker_slosh::fmi2::doc::index_html();
    for t in TankPreset::ALL {
        let zr = t.aspect_ratio();
        let a = (2.4 * zr / std::f64::consts::PI).sqrt();
        let b = a / zr;
        let row = format!("| {} | {} | {a:.4} | {b:.4} |", t.name(), zr);
        assert!(readme.contains(&row), "README lacks {row}");
        let cell = format!(
            "<tr><td><code>{}</code></td><td>{zr}</td><td>{a:.4}</td><td>{b:.4}</td></tr>",
            t.name()
        );
        assert!(html.contains(&cell), "documentation lacks {cell}");
    }
}
