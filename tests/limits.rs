//! Physical limits and the output `valid` (issue 15 items 2, 3 and 10). The facts relied on: the
//! limits documented in docs/limits.md (the table is compared with the code), the closed-form
//! steady pendulum angle of a tank that does not roll, tan(theta) = (a_p / b_p) a_y / g with
//! a_p / b_p = a / b (docs/model.md section 4), and that a lifted wheel is outside the model.

mod common;

use common::Fmu;
use tanker_slosh::fmi2::types::Fmi2Status;
use tanker_slosh::params::{LimitAction, LIMITS};
use tanker_slosh::{Inputs, Mode, Model, ModelConfig, TankPreset, TankSection};

/// docs/limits.md has one row per limit of the code, with its value and action, in order.
#[test]
fn the_limits_table_is_the_code() {
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/limits.md")).unwrap();
    let rows: Vec<Vec<String>> = doc
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| what"))
        .map(|l| {
            l.trim_matches('|')
                .split(" | ")
                .map(|c| c.trim().replace("\\|", "|"))
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), LIMITS.len());
    for (row, l) in rows.iter().zip(LIMITS) {
        assert_eq!(row[0], l.what);
        let op = if l.upper { "<=" } else { ">=" };
        let (o, v) = row[1].split_once(' ').unwrap();
        assert_eq!(o, op, "{}", l.what);
        assert_eq!(v.parse::<f64>().unwrap(), l.value, "{}", l.what);
        assert_eq!(row[2], l.unit, "{}", l.what);
        assert_eq!(row[3], l.action.name(), "{}", l.what);
        assert_eq!(row[4], l.why, "{}", l.what);
    }
    let bits: u32 = LIMITS.iter().map(|l| l.bit).fold(0, |a, b| {
        assert_eq!(a & b, 0, "bits are unique");
        a | b
    });
    assert_eq!(bits.count_ones() as usize, LIMITS.len());
}

/// The tank of 20 m x 16 m is refused, with the value and the limit named; so is a speed of
/// 100 m/s. A tank just inside twice the track is accepted.
#[test]
fn a_tank_wider_than_any_road_vehicle_is_refused() {
    let cfg = ModelConfig {
        tank: TankSection { a: 10.0, b: 8.0 },
        ..ModelConfig::default()
    };
    let e = Model::new(cfg).unwrap_err().to_string();
    assert!(
        e.contains("tank_half_width = 10") && e.contains("track_width") && e.contains("<= 2"),
        "{e}"
    );
    let track = ModelConfig::default().truck.track_width;
    let ok = ModelConfig {
        tank: TankSection {
            a: 0.99 * track,
            b: 0.5,
        },
        ..ModelConfig::default()
    };
    assert!(Model::new(ok).is_ok());
    let tall = ModelConfig {
        tank: TankSection {
            a: 1.0,
            b: 1.01 * track,
        },
        ..ModelConfig::default()
    };
    assert!(Model::new(tall)
        .unwrap_err()
        .to_string()
        .contains("tank_half_height"));
    let fast = ModelConfig {
        speed: 100.0,
        ..ModelConfig::default()
    };
    let e = Model::new(fast).unwrap_err().to_string();
    assert!(e.contains("speed = 100") && e.contains("<= 70"), "{e}");
    // The roll-plane and tank modes ignore the speed.
    assert!(Model::new(ModelConfig {
        speed: 100.0,
        mode: Mode::Tank,
        ..ModelConfig::default()
    })
    .is_ok());

    let f = Fmu::new();
    assert_eq!(f.set("tank_half_width", 10.0), Fmi2Status::Error);
    assert!(
        f.last_error().contains("tank_half_width = 10"),
        "{}",
        f.last_error()
    );
    let g = Fmu::new();
    assert_eq!(g.set("speed", 100.0), Fmi2Status::Error);
    assert!(g.last_error().contains("speed = 100"), "{}", g.last_error());
}

/// Warning limits: accepted, warned once at logStatusWarning with logging off; a parameter warning
/// makes the call return fmi2Warning.
#[test]
fn warnings_are_logged_once_without_debug_logging() {
    let f = Fmu::new();
    f.clear();
    assert_eq!(f.set("speed", 40.0), Fmi2Status::Warning);
    assert_eq!(f.set("speed", 41.0), Fmi2Status::Ok);
    let w: Vec<_> = f
        .messages()
        .into_iter()
        .filter(|m| m.status == Fmi2Status::Warning)
        .collect();
    assert_eq!(w.len(), 1, "{w:?}");
    assert_eq!(w[0].category, "logStatusWarning");
    assert!(
        w[0].text.contains("speed = 40") && w[0].text.contains("36"),
        "{}",
        w[0].text
    );
    // steer = 1000 rad (the case) is a road-wheel angle far past any steering lock: logged
    // once, the call succeeds, and the run is marked invalid.
    let g = Fmu::ready(&[]);
    g.clear();
    assert!(g.get_bool("valid"), "at rest the model is valid");
    assert_eq!(g.set("steer", 1000.0), Fmi2Status::Ok);
    assert_eq!(g.set("steer", 999.0), Fmi2Status::Ok);
    let w: Vec<_> = g
        .messages()
        .into_iter()
        .filter(|m| m.text.contains("road-wheel angle"))
        .collect();
    assert_eq!(w.len(), 1, "{:?}", g.messages());
    assert_eq!(
        (w[0].status, w[0].category.as_str()),
        (Fmi2Status::Warning, "logStatusWarning")
    );
    let mut t = 0.0;
    for _ in 0..100 {
        assert!(matches!(
            g.step(t, 0.01),
            Fmi2Status::Ok | Fmi2Status::Warning
        ));
        t += 0.01;
    }
    assert!(!g.get_bool("valid"));
    let v: Vec<_> = g
        .messages()
        .into_iter()
        .filter(|m| m.text.contains("range of validity"))
        .collect();
    assert!(
        !v.is_empty() && v[0].status == Fmi2Status::Warning,
        "{:?}",
        g.messages()
    );
}

/// A tank that does not roll, driven by a constant a_y with critical slosh damping, settles at the
/// closed-form trammel angle atan((a/b) a_y / g): inside the 0.5 rad limit `valid` stays true, past
/// it `valid` turns false, and the FMU says so once.
#[test]
fn valid_follows_the_pendulum_limit() {
    let zr = TankPreset::T3.aspect_ratio();
    for (theta, want_valid) in [(0.45f64, true), (0.55, false)] {
        let a_y = 9.81 * theta.tan() / zr;
        let f = Fmu::ready(&[
            ("mode", 3.0),
            ("slosh_damping_ratio", 1.0),
            ("a_y", a_y),
            ("fill", 0.6),
        ]);
        f.clear();
        let mut t = 0.0;
        for _ in 0..400 {
            assert!(matches!(
                f.step(t, 0.05),
                Fmi2Status::Ok | Fmi2Status::Warning
            ));
            t += 0.05;
        }
        let got = f.get("pendulum_angle").abs();
        assert!((got - theta).abs() < 1e-4, "steady theta {got} vs {theta}");
        assert_eq!(f.get_bool("valid"), want_valid, "theta {theta}");
        let n = f
            .messages()
            .into_iter()
            .filter(|m| m.text.contains("range of validity"))
            .count();
        assert_eq!(n, (!want_valid) as usize, "{:?}", f.messages());
    }
}

/// A lifted wheel is never valid, in every mode and both liquid models (core outputs), and the
/// output `wheel_lift` implies `valid` = false at every sample.
#[test]
fn a_lifted_wheel_is_not_valid() {
    for mode in Mode::ALL {
        let cfg = ModelConfig {
            mode,
            ..ModelConfig::default()
        };
        let mut m = Model::with_inputs(
            cfg,
            Inputs {
                steer: 0.1,
                a_y: 6.0,
                fill: 0.7,
            },
        )
        .unwrap();
        let mut lifted = false;
        for _ in 0..500 {
            m.step(0.01).unwrap();
            let o = m.outputs();
            if o.wheel_lift {
                lifted = true;
                assert!(!o.valid);
                assert_eq!(o.invalid.unwrap().limit.action, LimitAction::Validity);
            }
        }
        assert!(lifted || mode == Mode::Tank, "{mode:?} lifts a wheel");
    }
}
