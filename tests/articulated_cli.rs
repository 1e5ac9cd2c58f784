//! The command line's tractor-semitrailer (docs/model.md section 8) through the `tanker` binary.

use std::process::Command;

use tanker_slosh::quasi_static::{Method, Scenario, SemitrailerParams};
use tanker_slosh::TankPreset;

fn tanker(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tanker"))
        .args(args)
        .output()
        .expect("run tanker");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// `simulate --vehicle tractor-semitrailer --mode roll_plane --maneuver circle --accel A --liquid
/// rigid` holds a constant a_y: its last row's roll angles are section 3's ordinary equilibrium at
/// A / g (the same vehicle, computed here with the quasi-static library), within the small-angle
/// difference of docs/model.md 8.5 (1e-3 at 0.02 g); the header carries the section's columns.
#[test]
fn roll_plane_circle_holds_the_quasi_static_equilibrium() {
    let a = 0.02 * tanker_slosh::G;
    let accel = a.to_string();
    let (ok, out, err) = tanker(&[
        "simulate",
        "--vehicle",
        "tractor-semitrailer",
        "--fills",
        "0.8,0,0.8,0.5",
        "--liquid",
        "rigid",
        "--mode",
        "roll_plane",
        "--maneuver",
        "circle",
        "--accel",
        &accel,
        "--duration",
        "60",
        "--dt",
        "1",
        "--tolerance",
        "1e-12",
    ]);
    assert!(ok, "{err}");
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for name in [
        "roll_angle",
        "roll_angle_1",
        "unsprung_roll_angle_3",
        "load_transfer_ratio_2",
        "load_transfer_ratio",
        "articulation_angle",
        "trailer_lateral_acceleration",
        "trailer_yaw_rate",
        "pendulum_angle_4",
        "slosh_force",
        "slosh_moment",
        "wheel_lift",
    ] {
        assert!(header.contains(&name), "column {name} missing: {header:?}");
    }
    let last: Vec<f64> = out
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    let col = |n: &str| last[header.iter().position(|h| *h == n).unwrap()];
    let sc = Scenario {
        fills: [0.8, 0.0, 0.8, 0.5],
        ..Scenario::new(
            SemitrailerParams::default(),
            TankPreset::T3,
            0.8,
            Method::Ordinary,
        )
    };
    // Secant on the path parameter th_s3 for a_y = 0.02 g.
    let eq = |p: f64| sc.equilibrium_at(p).unwrap().unwrap();
    let (mut p0, mut p1, mut a0) = (0.0, 1e-3, 0.0);
    let mut a1 = eq(p1).a_y;
    for _ in 0..40 {
        if (a1 - 0.02).abs() < 1e-15 {
            break;
        }
        let p2 = p1 + (0.02 - a1) * (p1 - p0) / (a1 - a0);
        (p0, a0, p1) = (p1, a1, p2);
        a1 = eq(p1).a_y;
    }
    let qs = eq(p1).roll;
    let names = [
        "roll_angle_1",
        "roll_angle_2",
        "roll_angle_3",
        "unsprung_roll_angle_1",
        "unsprung_roll_angle_2",
        "unsprung_roll_angle_3",
    ];
    for (i, n) in names.iter().enumerate() {
        let rel = (col(n) - qs[i]) / qs[i];
        assert!(rel.abs() < 1e-3, "{n}: {} vs {} ({rel:e})", col(n), qs[i]);
    }
    assert_eq!(col("roll_angle"), col("roll_angle_3"));
    assert_eq!(col("wheel_lift"), 0.0);
}

/// `threshold --fills` with four equal fills gives the table's value at that fill (the two paths
/// through the command line agree), and an uneven loading lands between the equal loadings that
/// hold less and more liquid (0 and 0.8 everywhere); bad --fills are refused by name.
#[test]
fn threshold_takes_per_compartment_fills() {
    let get = |args: &[&str]| -> serde_json::Value {
        let (ok, out, err) = tanker(args);
        assert!(ok, "{err}");
        serde_json::from_str(&out).unwrap()
    };
    let one = get(&[
        "threshold",
        "--tank",
        "T3",
        "--method",
        "ordinary",
        "--fills",
        "0.5,0.5,0.5,0.5",
        "--json",
    ]);
    let table = get(&[
        "threshold",
        "--tank",
        "T3",
        "--method",
        "ordinary",
        "--json",
    ]);
    let a = one["methods"]["ordinary"]["T3"]["threshold"]
        .as_f64()
        .unwrap();
    let b = table["methods"]["ordinary"]["T3"][5].as_f64().unwrap();
    assert_eq!(a, b);
    let uneven = get(&[
        "threshold",
        "--tank",
        "T3",
        "--method",
        "ordinary",
        "--fills",
        "0.8,0,0.8,0.5",
        "--json",
    ]);
    let u = uneven["methods"]["ordinary"]["T3"]["threshold"]
        .as_f64()
        .unwrap();
    let (empty, full08) = (
        table["methods"]["ordinary"]["T3"][0].as_f64().unwrap(),
        table["methods"]["ordinary"]["T3"][8].as_f64().unwrap(),
    );
    assert!(u < empty && u > full08, "{full08} < {u} < {empty}");
    let (ok, _, err) = tanker(&["threshold", "--fills", "0.5,1.2,0.5,0.5"]);
    assert!(
        !ok && err.contains("fill[1]") && err.contains("1.2"),
        "{err}"
    );
    let (ok, _, err) = tanker(&["threshold", "--fills", "0.5,0.5"]);
    assert!(!ok && err.contains("4 values"), "{err}");
}

/// Issue 30 item 3: the tractor-semitrailer's `valid` has the single unit's meaning on every axle,
/// body and compartment, and a pendulum never circles its tank. At 1.6 rad of steer (the circle)
/// the compartments' pendulums passed 0.5 rad with `valid` = 1 and went on to 16 and 27 rad: now
/// every row with a pendulum angle above 0.5 rad, a sprung roll above 0.15 rad or a lifted wheel
/// has `valid` = 0, the run stops (with a warning naming the compartment) before any pendulum
/// passes pi/2, and the reason of the first loss of validity is on standard error.
#[test]
fn valid_checks_every_compartment_and_the_pendulum_stops_at_its_bound() {
    let (ok, out, err) = tanker(&[
        "simulate",
        "--vehicle",
        "tractor-semitrailer",
        "--steer",
        "1.6",
        "--duration",
        "60",
    ]);
    assert!(ok, "{err}");
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| {
        header
            .iter()
            .position(|h| *h == n)
            .unwrap_or_else(|| panic!("no {n}"))
    };
    let valid = col("valid");
    let th: Vec<usize> = (1..=4)
        .map(|k| col(&format!("pendulum_angle_{k}")))
        .collect();
    let roll: Vec<usize> = (1..=3).map(|k| col(&format!("roll_angle_{k}"))).collect();
    let lift = col("wheel_lift");
    let mut rows = 0;
    let mut last_t = 0.0;
    let mut past_half = 0;
    for l in lines {
        let c: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        rows += 1;
        last_t = c[0];
        let theta = th.iter().map(|&j| c[j].abs()).fold(0.0, f64::max);
        let phi = roll.iter().map(|&j| c[j].abs()).fold(0.0, f64::max);
        assert!(
            theta <= std::f64::consts::FRAC_PI_2,
            "t {}: theta {theta}",
            c[0]
        );
        if theta > 0.5 || phi > 0.15 || c[lift] == 1.0 {
            past_half += (theta > 0.5) as usize;
            assert_eq!(c[valid], 0.0, "t {}: theta {theta}, phi {phi}", c[0]);
        }
    }
    assert!(past_half > 0 && last_t < 60.0, "{rows} rows to {last_t} s");
    assert!(err.contains("pendulum angle |theta|"), "{err}");
    assert!(err.contains("past its bound pi/2"), "{err}");

    // A valid run stays valid (the paper's 0.1 rad circle, every row).
    let (ok, out, err) = tanker(&[
        "simulate",
        "--vehicle",
        "tractor-semitrailer",
        "--duration",
        "5",
    ]);
    assert!(ok, "{err}");
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let valid = header.iter().position(|h| *h == "valid").unwrap();
    assert!(lines.all(|l| l.split(',').nth(valid) == Some("1")));
}

/// `simulate --vehicle tractor-semitrailer --tyres magic-formula` (docs/model.md 11.4): a 0.1 rad
/// road-wheel step at 20 m/s lifts a wheel with linear tyres; on a road of friction 0.2 the axle
/// groups slide instead (stderr says when), no wheel lifts and the tractor's lateral acceleration
/// stays within the tyres' friction, about 0.15 g, but for the step's transient. The implied
/// cornering stiffness is printed beside the linear one; unilateral contact, two tyre counts
/// and a count of 0 are refused by name.
#[test]
fn magic_formula_tyres_slide_where_linear_tyres_lift() {
    let run = |extra: &[&str]| {
        let mut a = vec![
            "simulate",
            "--vehicle",
            "tractor-semitrailer",
            "--maneuver",
            "step",
            "--steer",
            "2",
            "--steering-ratio",
            "20",
            "--duration",
            "4",
            "--dt",
            "0.01",
        ];
        a.extend_from_slice(extra);
        let (ok, out, err) = tanker(&a);
        assert!(ok, "{err}");
        let mut lines = out.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
        let (lift, ay) = (col("wheel_lift"), col("lateral_acceleration"));
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        let lifted = rows.iter().any(|r| r[lift] != 0.0);
        // The last second, after the step's transient.
        let late = rows[rows.len() - 100..]
            .iter()
            .map(|r| r[ay].abs())
            .fold(0.0, f64::max);
        (lifted, late / tanker_slosh::G, err)
    };
    let (lin_lifted, _, _) = run(&[]);
    assert!(lin_lifted, "linear tyres lift a wheel");
    let (lifted, late, err) = run(&["--tyres", "magic-formula", "--road-friction", "0.2"]);
    assert!(!lifted, "the slippery road lifts no wheel");
    assert!(
        late < 0.17 && late > 0.12,
        "a_y held near the friction: {late} g"
    );
    assert!(
        err.contains("cornering stiffness 329341, 606177, 1041030 N/rad")
            && err.contains("408890, 913610, 659220"),
        "{err}"
    );
    assert!(err.contains("friction limit (sliding"), "{err}");
    for (extra, want) in [
        (
            &["--contact", "unilateral"][..],
            "--contact unilateral is built for the single unit",
        ),
        (
            &["--tyres", "magic-formula", "--tyres-per-side", "1,2"][..],
            "takes 3 values",
        ),
        (
            &["--tyres", "magic-formula", "--tyres-per-side", "1,0,4"][..],
            "tyres_per_side_2 = 0 is invalid: must be 1 to 12",
        ),
    ] {
        let mut a = vec![
            "simulate",
            "--vehicle",
            "tractor-semitrailer",
            "--duration",
            "0.1",
        ];
        a.extend_from_slice(extra);
        let (ok, _, err) = tanker(&a);
        assert!(!ok && err.contains(want), "{extra:?}: {err}");
    }
}
