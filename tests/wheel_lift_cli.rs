//! The wheel-lift options through the `tanker` binary (docs/model.md section 11): `tanker tilt`,
//! `simulate --contact unilateral --tyres magic-formula --road-friction`, and their refusals.

use std::process::Command;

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

fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = head
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name} in {head:?}"));
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
        .collect()
}

/// `tanker tilt` of a rigid vehicle (own vehicle file: suspension 1e8 N m/rad, rigid liquid) lifts
/// at tan = T / (2 h) within 1%; JSON names tilt_angle_deg, tan_tilt and axle.
#[test]
fn tilt_table_of_a_rigid_vehicle_is_t_over_2h() {
    let dir = std::env::temp_dir().join(format!("tanker_wheel_lift_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("stiff.toml");
    std::fs::write(&file, "roll_stiffness = 1e8\nroll_damping = 1e6\n").unwrap();
    let (ok, out, err) = tanker(&[
        "tilt",
        "--vehicle-file",
        file.to_str().unwrap(),
        "--liquid",
        "rigid",
        "--rate",
        "0.5",
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (tan, ratio) = (
        v["tan_tilt"].as_f64().unwrap(),
        v["rigid_t_over_2h"].as_f64().unwrap(),
    );
    assert!((tan / ratio - 1.0).abs() < 0.01, "{tan} {ratio}");
    let deg = v["tilt_angle_deg"].as_f64().unwrap();
    assert!((deg.to_radians().tan() - tan).abs() < 1e-12);
    assert_eq!(v["axle"], serde_json::json!([1, 2]));
    // The paper's soft truck lifts earlier than its rigid counterpart.
    let (ok, out, err) = tanker(&["tilt", "--liquid", "rigid", "--json"]);
    assert!(ok, "{err}");
    let soft: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(soft["tan_tilt"].as_f64().unwrap() < 0.95 * tan);
}

/// A lane change with unilateral contact: the CSV has the lift heights, the lift and the landing
/// are reported, and `valid` is not turned false by the lift; the default simulate's CSV has no
/// wheel-lift columns (section 5's model and outputs, unchanged).
#[test]
fn simulate_through_the_lift() {
    let (ok, out, err) = tanker(&[
        "simulate",
        "--maneuver",
        "lane-change",
        "--steer",
        "1.5",
        "--duration",
        "6",
        "--contact",
        "unilateral",
    ]);
    assert!(ok, "{err}");
    let lift = column(&out, "lift_height_1");
    assert!(lift.iter().any(|h| *h > 0.05), "{err}");
    assert!(
        err.contains("wheels lift") && err.contains("land again"),
        "{err}"
    );
    assert!(err.contains("end state: recovered"), "{err}");
    let ltr = column(&out, "load_transfer_ratio");
    assert!(ltr.iter().all(|l| l.abs() <= 1.0 + 1e-9));
    let (ok, out, err) = tanker(&["simulate", "--maneuver", "lane-change", "--duration", "1"]);
    assert!(ok, "{err}");
    assert!(!out.lines().next().unwrap().contains("lift_height"));
    // Magic Formula tyres on a wet road: the truck slides, and the implied cornering stiffness
    // is printed next to the linear one.
    let (ok, _, err) = tanker(&[
        "simulate",
        "--maneuver",
        "ramp-steer",
        "--steer",
        "8",
        "--duration",
        "30",
        "--contact",
        "unilateral",
        "--tyres",
        "magic-formula",
        "--road-friction",
        "0.5",
    ]);
    assert!(ok, "{err}");
    assert!(
        err.contains("cornering stiffness front") && err.contains("the linear tyres'"),
        "{err}"
    );
    assert!(
        err.contains("end state: slid") && err.contains("0 lift(s)"),
        "{err}"
    );
}

/// Bad wheel-lift parameters are refused by name with their limits.
#[test]
fn bad_wheel_lift_parameters_are_refused() {
    for (args, want) in [
        (vec!["--road-friction", "0"], "road_friction"),
        (vec!["--road-friction", "2.5"], "(0, 2]"),
        (vec!["--tyres-per-side", "0,2"], "tyres_per_side.front"),
        (vec!["--tyres-per-side", "1,2,3"], "2 values"),
        (vec!["--contact", "sideways"], "bilateral | unilateral"),
        (vec!["--tyres", "bias"], "magic-formula"),
    ] {
        let mut a = vec!["simulate", "--duration", "1"];
        a.extend(args);
        let (ok, _, err) = tanker(&a);
        assert!(!ok && err.contains(want), "{a:?}: {err}");
    }
    let (ok, _, err) = tanker(&[
        "simulate",
        "--vehicle",
        "tractor-semitrailer",
        "--contact",
        "unilateral",
        "--duration",
        "1",
    ]);
    assert!(!ok && err.contains("single unit only"), "{err}");
    let (ok, _, err) = tanker(&["tilt", "--rate", "0"]);
    assert!(!ok && err.contains("--rate"), "{err}");
}

/// `tanker rollover --criterion`: the JSON adds `end_state` and the criterion's threshold; tip lies
/// above two-inch above the first lift; two-inch and tip need unilateral contact; on a wet road
/// with Magic Formula tyres the fishhook does not tip the truck, and the end state says it slid.
#[test]
fn rollover_criteria_and_end_state() {
    let json = |args: &[&str]| -> serde_json::Value {
        let mut a = vec!["rollover", "--json", "--contact", "unilateral"];
        a.extend_from_slice(args);
        let (ok, out, err) = tanker(&a);
        assert!(ok, "{a:?}: {err}");
        serde_json::from_str(&out).unwrap()
    };
    let tip = json(&["--criterion", "tip"]);
    let two = json(&["--criterion", "two-inch"]);
    let first = json(&["--criterion", "first-lift"]);
    assert_eq!(tip["end_state"], "tipped");
    let steer = |v: &serde_json::Value| v["through_lift"]["critical_steer"].as_f64().unwrap();
    assert!(steer(&first) < steer(&two) && steer(&two) < steer(&tip));
    // The first lift of the wheel-lift model is section 9's within the brackets.
    let s9 = first["critical_steer"].as_f64().unwrap();
    assert!(
        (steer(&first) / s9 - 1.0).abs() < 3e-4,
        "{} {s9}",
        steer(&first)
    );
    assert!(two["through_lift"]["max_lift_height"].as_f64().unwrap() >= 0.0508);
    // The README's numbers are these runs' (the paper's truck, T3 at fill 0.5, 20 m/s, 0.5 Hz).
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let start = readme.find("## Through the wheel lift").unwrap();
    let section = &readme[start..start + readme[start..].find("\n## ").unwrap()];
    for (v, digits) in [
        (steer(&first), 3),
        (steer(&two), 3),
        (steer(&tip), 3),
        (tip["through_lift"]["threshold_g"].as_f64().unwrap(), 3),
    ] {
        let text = format!("{v:.digits$}");
        assert!(section.contains(&text), "README lacks {text}");
    }
    let (ok, out, err) = tanker(&["tilt", "--json"]);
    assert!(ok, "{err}");
    let t: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in ["tan_tilt", "rigid_t_over_2h"] {
        let text = format!("{:.3}", t[key].as_f64().unwrap());
        assert!(section.contains(&text), "README lacks {key} {text}");
    }
    let wet = json(&[
        "--criterion",
        "tip",
        "--maneuver",
        "fishhook",
        "--tyres",
        "magic-formula",
        "--road-friction",
        "0.4",
    ]);
    assert_eq!(wet["end_state"], "slid");
    assert!(wet["through_lift"]["critical_steer"].is_null());
    let (ok, _, err) = tanker(&["rollover", "--criterion", "tip"]);
    assert!(!ok && err.contains("--contact unilateral"), "{err}");
    let (ok, _, err) = tanker(&["rollover", "--criterion", "tilt"]);
    assert!(!ok && err.contains("first-lift, two-inch or tip"), "{err}");
}

/// The plots: `simulate --plot` draws roll, lift height and LTR; `tilt --plot` draws the tilt table
/// against the steady-turn threshold over fills, and its tan(angle) lies above that threshold by
/// less than 5% at every fill (stderr prints both); `--plot` without the wheel-lift options is
/// refused.
#[test]
fn plots_of_the_lift_and_the_tilt_table() {
    let dir = std::env::temp_dir().join(format!("tanker_wheel_lift_plots_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let run = dir.join("run.svg");
    let (ok, _, err) = tanker(&[
        "simulate",
        "--maneuver",
        "lane-change",
        "--steer",
        "1.5",
        "--duration",
        "4",
        "--contact",
        "unilateral",
        "--plot",
        run.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let svg = std::fs::read_to_string(&run).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("Lift height") && svg.contains("<polyline"));
    let tilt = dir.join("tilt.svg");
    let (ok, _, err) = tanker(&["tilt", "--plot", tilt.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(std::fs::read_to_string(&tilt)
        .unwrap()
        .contains("<polyline"));
    let mut n = 0;
    for line in err.lines().filter(|l| l.contains("tan(tilt)")) {
        let num = |key: &str| -> f64 {
            line.split(key)
                .nth(1)
                .unwrap()
                .split_whitespace()
                .next()
                .unwrap()
                .trim_end_matches(',')
                .parse()
                .unwrap()
        };
        let (tan, stat) = (num("tan(tilt) "), num("threshold "));
        assert!(tan > stat && tan < 1.05 * stat, "{line}");
        n += 1;
    }
    assert_eq!(n, 18, "{err}");
    let (ok, _, err) = tanker(&["simulate", "--duration", "1", "--plot", "x.svg"]);
    assert!(!ok && err.contains("--plot needs"), "{err}");
}

/// The core's tilt table of the tractor-semitrailer `sc` (what `tanker tilt --vehicle
/// tractor-semitrailer` must print).
fn semitrailer_tilt(
    sc: &tanker_slosh::quasi_static::Scenario,
) -> tanker_slosh::rollover::tilt_table::SemitrailerTilt {
    tanker_slosh::rollover::tilt_table::semitrailer_tilt_table(sc).unwrap()
}

/// `tanker tilt --vehicle tractor-semitrailer`: its JSON (tilt_angle_deg, tan_tilt, axle, the
/// first and last lift, section 3's threshold, T/(2h), h, the roll, validity) is the core's
/// semitrailer_tilt_table, bit for bit, for the paper's vehicle at the default fill, a rigid
/// liquid at uneven --fills, an own --vehicle-file and --preset typical; the text prints the same
/// numbers, says the model is linear in the roll angles and warns of the roll past 0.2 rad.
#[test]
fn tilt_table_of_the_tractor_semitrailer() {
    use tanker_slosh::quasi_static::{Method, Scenario, SemitrailerParams};
    use tanker_slosh::TankPreset;
    let json = |args: &[&str]| -> serde_json::Value {
        let mut a = vec!["tilt", "--vehicle", "tractor-semitrailer", "--json"];
        a.extend_from_slice(args);
        let (ok, out, err) = tanker(&a);
        assert!(ok, "{a:?}: {err}");
        serde_json::from_str(&out).unwrap()
    };
    let same = |v: &serde_json::Value, sc: &Scenario| {
        let t = semitrailer_tilt(sc);
        // serde_json reads a float to within an ulp or so.
        let close = |k: &str, want: f64| {
            let got = v[k].as_f64().unwrap_or_else(|| panic!("{k}: {v}"));
            assert!(
                (got - want).abs() <= 1e-14 * want.abs(),
                "{k}: {got} {want}"
            );
        };
        close("tilt_angle_deg", t.angle.to_degrees());
        close("tan_tilt", t.tan_tilt());
        close("steady_turn_threshold", t.steady_turn);
        close("rigid_t_over_2h", t.rigid_t_over_2h);
        close("cg_height", t.cg_height);
        close("first_lift_angle_deg", t.first_lift.unwrap().1.to_degrees());
        assert_eq!(v["first_lift_axle"], t.first_lift.unwrap().0);
        assert_eq!(v["last_lift_axle"], serde_json::json!(t.last_lift_axle()));
        assert_eq!(v["axle"], serde_json::json!(t.lifted_axles()));
        for (k, want) in t.threshold.at.roll.iter().enumerate() {
            let got = v["roll"][k].as_f64().unwrap();
            assert!(
                (got - want).abs() <= 1e-14 * want.abs(),
                "roll[{k}]: {got} {want}"
            );
        }
        assert_eq!(v["peaked"], t.threshold.peaked);
        assert_eq!(v["warnings"], serde_json::json!(t.validity()));
        assert_eq!(v["valid"], t.validity().is_empty());
        assert_eq!(v["fills"], serde_json::json!(sc.fills));
        assert_eq!(v["method"], sc.method.name());
    };
    let paper = Scenario::new(
        SemitrailerParams::default(),
        TankPreset::T3,
        0.6,
        Method::QuasiStatic,
    );
    let v = json(&[]);
    same(&v, &paper);
    assert_eq!(v["vehicle"], "tractor-semitrailer");
    assert_eq!(v["axle"], serde_json::json!([2, 3]));
    assert!(v["model"]
        .as_str()
        .unwrap()
        .contains("linear in the roll angles"));
    assert_eq!(v["valid"], false);
    let uneven = Scenario {
        fills: [0.8, 0.0, 0.8, 0.5],
        ..Scenario::new(
            SemitrailerParams::default(),
            TankPreset::T1,
            0.8,
            Method::Ordinary,
        )
    };
    same(
        &json(&[
            "--liquid",
            "rigid",
            "--tank",
            "T1",
            "--fills",
            "0.8,0,0.8,0.5",
        ]),
        &uneven,
    );
    let dir = std::env::temp_dir().join(format!("tanker-semitilt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("stiff_trailer.json");
    std::fs::write(&file, r#"{"k_f3": 800000.0, "t_3": 2.0}"#).unwrap();
    let own = Scenario::new(
        SemitrailerParams {
            k_f3: 8e5,
            t_3: 2.0,
            ..SemitrailerParams::default()
        },
        TankPreset::T3,
        0.6,
        Method::QuasiStatic,
    );
    let (ok, out, err) = tanker(&["tilt", "--vehicle-file", file.to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    same(&serde_json::from_str(&out).unwrap(), &own);
    let typical = Scenario::new(
        tanker_slosh::articulated::ArticulatedParams::preset(tanker_slosh::params::Preset::Typical)
            .roll,
        TankPreset::T3,
        1.0,
        Method::QuasiStatic,
    );
    same(&json(&["--preset", "typical", "--fill", "1"]), &typical);
    // The text.
    let (ok, out, err) = tanker(&["tilt", "--vehicle", "tractor-semitrailer"]);
    assert!(ok, "{err}");
    let t = semitrailer_tilt(&paper);
    let (a1, th1) = t.first_lift.unwrap();
    for text in [
        format!(
            "at {:.3} deg, tan = {:.4}",
            t.angle.to_degrees(),
            t.tan_tilt()
        ),
        format!(
            "axle {a1} lifts first, at {:.3} deg, axle 3 last",
            th1.to_degrees()
        ),
        format!("threshold of the same loading: {:.4} g", t.steady_turn),
        format!(
            "T/(2h) = {:.4} (h = {:.3} m); trailer roll there {:.4} rad",
            t.rigid_t_over_2h, t.cg_height, t.threshold.at.roll[2]
        ),
        "linear in the roll angles".to_string(),
        "warning: roll angle above 0.2 rad".to_string(),
    ] {
        assert!(out.contains(&text), "no '{text}' in\n{out}");
    }
    // Refused by name.
    for (args, want) in [
        (vec!["--fill", "1.2"], "--fill 1.2"),
        (vec!["--fills", "0.5,2,0.5,0.5"], "--fills 2"),
        (vec!["--fills", "1,1"], "4 values"),
        (vec!["--rate", "1"], "--rate"),
        (vec!["--damping", "0.2"], "--damping"),
        (vec!["--tank", "custom"], "T1..T5"),
        (vec!["--liquid", "mud"], "mud"),
    ] {
        let mut a = vec!["tilt", "--vehicle", "tractor-semitrailer"];
        a.extend(args);
        let (ok, _, err) = tanker(&a);
        assert!(!ok && err.contains(want), "{a:?}: {err}");
    }
    let (ok, _, err) = tanker(&["tilt", "--fills", "1,1,1,1"]);
    assert!(!ok && err.contains("--fills"), "{err}");
    // The README's numbers are these.
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let typical = semitrailer_tilt(&typical);
    for text in [
        format!(
            "{:.3} deg, tan = {:.4} (section 3's steady turn: {:.4} g)",
            t.angle.to_degrees(),
            t.tan_tilt(),
            t.steady_turn
        ),
        format!(
            "at {:.3} deg, tan = {:.4} (T3), {:.1} % above",
            typical.angle.to_degrees(),
            typical.tan_tilt(),
            100.0 * (typical.tan_tilt() / typical.steady_turn - 1.0)
        ),
        format!("({:.4} g)", typical.steady_turn),
    ] {
        assert!(readme.contains(&text), "README lacks '{text}'");
    }
}
