//! `tanker report` (issue 7): every file is written, the page links every plot, the SVGs are XML with
//! data paths, and the numbers on the page equal what the other CLI commands print for the same
//! study.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use serde_json::Value;

const FIGURES: [&str; 16] = [
    "1_thresholds.svg",
    "2_amplification.svg",
    "3_pendulum_parameters.svg",
    "4_slosh_frequency.svg",
    "5_free_pendulum.svg",
    "6_forced_slosh.svg",
    "7_circle.svg",
    "7_serpentine.svg",
    "8_rate_of_decline.svg",
    "9_rollover_frequency.svg",
    "9_rollover_fill.svg",
    "10_articulated_lane_change.svg",
    "11_braking.svg",
    "12_tip_or_land.svg",
    "12_tip_map.svg",
    "13_tilt_table.svg",
];

struct Run {
    dir: PathBuf,
    stdout_json: Value,
    seconds: f64,
}

fn tanker(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_tanker"))
        .args(args)
        .output()
        .expect("run tanker");
    assert!(
        out.status.success(),
        "tanker {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

/// One report run shared by every test of this file.
fn run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!(
            "tanker-report-test-{}-{}",
            std::process::id(),
            nanos()
        ));
        let t = std::time::Instant::now();
        let out = Command::new(env!("CARGO_BIN_EXE_tanker"))
            .args(["report", "--json", "--out"])
            .arg(&dir)
            .output()
            .expect("run tanker report");
        let seconds = t.elapsed().as_secs_f64();
        assert!(
            out.status.success(),
            "tanker report failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        // stderr is not a terminal here: no progress bar output.
        assert!(
            out.stderr.is_empty(),
            "unexpected stderr: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let stdout_json = serde_json::from_slice(&out.stdout).expect("--json prints JSON");
        Run {
            dir,
            stdout_json,
            seconds,
        }
    })
}

fn nanos() -> u128 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0)
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()))
}

/// Text of every element with an id on the page.
fn page_ids() -> &'static HashMap<String, String> {
    static IDS: OnceLock<HashMap<String, String>> = OnceLock::new();
    IDS.get_or_init(|| {
        let html = read(&run().dir.join("index.html"));
        let doc = roxmltree::Document::parse_with_options(
            &html,
            roxmltree::ParsingOptions {
                allow_dtd: true,
                ..Default::default()
            },
        )
        .expect("index.html is well-formed XHTML");
        let mut ids = HashMap::new();
        for n in doc.descendants().filter(|n| n.is_element()) {
            if let Some(id) = n.attribute("id") {
                let text: String = n
                    .descendants()
                    .filter(|d| d.is_text())
                    .filter_map(|d| d.text())
                    .collect();
                assert!(
                    ids.insert(id.to_string(), text).is_none(),
                    "duplicate id {id}"
                );
            }
        }
        ids
    })
}

fn page(id: &str) -> &'static str {
    page_ids()
        .get(id)
        .unwrap_or_else(|| panic!("no element #{id} on the page"))
}

fn report_json() -> Value {
    serde_json::from_str(&read(&run().dir.join("report.json"))).expect("report.json is JSON")
}

#[test]
fn writes_every_file_and_runs_fast() {
    let r = run();
    for f in FIGURES.iter().chain(&["index.html", "report.json"]) {
        let p = r.dir.join(f);
        assert!(
            p.is_file() && std::fs::metadata(&p).unwrap().len() > 1000,
            "{f} missing or empty"
        );
    }
    // The issue's budget is 60 s on 2 cores in release; a debug test build is slower, so only
    // guard against a gross regression here (the release timing is measured by scripts/run.sh).
    assert!(r.seconds < 600.0, "report took {} s", r.seconds);
}

#[test]
fn stdout_json_is_report_json() {
    let a = report_json();
    let b = &run().stdout_json;
    assert_eq!(&a, b);
    for key in [
        "thresholds",
        "amplification",
        "pendulum",
        "free_pendulum",
        "forced_slosh",
        "vehicle",
        "decline",
        "rollover",
        "claims",
        "meta",
    ] {
        assert!(a.get(key).is_some(), "report.json lacks {key}");
    }
}

#[test]
fn page_links_every_plot_and_the_errata() {
    let html = read(&run().dir.join("index.html"));
    for f in FIGURES {
        assert!(
            html.contains(&format!("<img src=\"{f}\"")),
            "page does not embed {f}"
        );
    }
    assert!(html.contains("href=\"#errata\""));
    assert!(page("errata").contains("Errata"));
    // The errata list (8 items of docs/model.md section 6) is on the page itself.
    assert_eq!(html.matches("<li>").count(), 8);
    assert!(html.contains("below 1 as printed"));
}

#[test]
fn every_svg_is_xml_with_data_paths() {
    for f in FIGURES {
        let text = read(&run().dir.join(f));
        let doc =
            roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{f} is not XML: {e}"));
        assert_eq!(doc.root_element().tag_name().name(), "svg", "{f}");
        // The tip map's lines run over 8 frequencies, and only through the cells that tip.
        let points = if f == "12_tip_map.svg" { 3 } else { 8 };
        let long_lines = doc
            .descendants()
            .filter(|n| n.tag_name().name() == "polyline")
            .filter(|n| {
                n.attribute("points")
                    .map(|p| p.split_whitespace().count())
                    .unwrap_or(0)
                    >= points
            })
            .count();
        assert!(
            long_lines >= 2,
            "{f}: only {long_lines} data polylines with >= {points} points"
        );
        let texts = doc
            .descendants()
            .filter(|n| n.tag_name().name() == "text")
            .count();
        assert!(
            texts >= 10,
            "{f}: {texts} text elements (axis labels missing?)"
        );
    }
}

#[test]
fn threshold_table_equals_tanker_threshold_json() {
    threshold_table_equals(&["threshold", "--json"], "thr", "thresholds");
}

/// The threshold table whose cells have ids `{prefix}-{method}-{tank}-{k}` equals what `tanker
/// {args}` prints (3 methods x 5 tanks x 11 fills at 3 decimals), and report.json's `{key}` holds
/// the CLI's numbers exactly.
fn threshold_table_equals(args: &[&str], prefix: &str, key: &str) {
    let cli: Value = serde_json::from_str(&tanker(args)).unwrap();
    let fills = cli["fills"].as_array().unwrap();
    assert_eq!(fills.len(), 11);
    let mut checked = 0;
    for method in ["ordinary", "quasi-static", "improved"] {
        for tank in ["T1", "T2", "T3", "T4", "T5"] {
            let vals = cli["methods"][method][tank].as_array().unwrap();
            assert_eq!(vals.len(), 11, "{prefix} {method} {tank}");
            for (k, v) in vals.iter().enumerate() {
                let v = v.as_f64().unwrap();
                assert_eq!(
                    page(&format!("{prefix}-{method}-{tank}-{k}")),
                    format!("{v:.3}"),
                    "{prefix} {method} {tank} fill {k}"
                );
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 165);
    let rep = report_json();
    let m = rep[key]["methods"].as_array().unwrap();
    for entry in m {
        let name = entry[0].as_str().unwrap();
        for t in entry[1].as_array().unwrap() {
            assert_eq!(
                &t[1],
                &cli["methods"][name][t[0].as_str().unwrap()],
                "{key} {name}"
            );
        }
    }
}

#[test]
fn pendulum_table_equals_tanker_pendulum_json() {
    let html = read(&run().dir.join("index.html"));
    for tank in ["T1", "T2", "T3", "T4", "T5"] {
        for source in ["paper", "modal"] {
            let id = format!("pend-{source}-{tank}");
            // The row carries the exact volume fill it was computed at.
            let key = format!("<tr id=\"{id}\" data-volume-fill=\"");
            let start = html.find(&key).unwrap_or_else(|| panic!("no row {id}")) + key.len();
            let fill = &html[start..start + html[start..].find('"').unwrap()];
            let cli: Value = serde_json::from_str(&tanker(&[
                "pendulum", "--tank", tank, "--fill", fill, "--source", source, "--json",
            ]))
            .unwrap();
            let f = |k: &str| cli[k].as_f64().unwrap();
            assert_eq!(
                page(&format!("{id}-bp_b")),
                format!("{:.4}", f("b_p") / f("b")),
                "{id} b_p/b"
            );
            assert_eq!(
                page(&format!("{id}-mp_m")),
                format!("{:.4}", f("pendulum_mass") / f("mass")),
                "{id} m_p/m"
            );
            assert_eq!(
                page(&format!("{id}-b_p")),
                format!("{:.4}", f("b_p")),
                "{id} b_p"
            );
            assert_eq!(
                page(&format!("{id}-a_p")),
                format!("{:.4}", f("a_p")),
                "{id} a_p"
            );
            assert_eq!(
                page(&format!("{id}-m_p")),
                format!("{:.1}", f("pendulum_mass")),
                "{id} m_p"
            );
            assert_eq!(
                page(&format!("{id}-h_f")),
                format!("{:.4}", f("h_f")),
                "{id} h_f"
            );
            assert_eq!(
                page(&format!("{id}-f")),
                format!("{:.4}", f("frequency_hz")),
                "{id} frequency"
            );
        }
    }
}

#[test]
fn serpentine_peak_roll_equals_tanker_simulate() {
    let fill = tanker_slosh::tank::volume_fraction(0.8).to_string();
    for (label, tank, liquid) in [
        ("T3", "T3", "sloshing"),
        ("T5", "T5", "sloshing"),
        ("ordinary", "T3", "rigid"),
    ] {
        let csv = tanker(&[
            "simulate",
            "--tank",
            tank,
            "--fill",
            &fill,
            "--liquid",
            liquid,
            "--maneuver",
            "serpentine",
            "--steer",
            "0.1",
            "--steering-ratio",
            "20",
            "--speed",
            "20",
            "--duration",
            "60",
            "--dt",
            "0.01",
        ]);
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = header.iter().position(|h| *h == "roll_angle").unwrap();
        let peak = lines
            .map(|l| l.split(',').nth(col).unwrap().parse::<f64>().unwrap().abs())
            .fold(0.0, f64::max);
        assert_eq!(
            page(&format!("veh-{label}-serp")),
            format!("{peak:.4}"),
            "{label}"
        );
    }
}

#[test]
fn claims_table_has_a_to_k_as_in_report_json() {
    let rep = report_json();
    let claims = rep["claims"].as_array().unwrap();
    let ids: Vec<&str> = claims.iter().map(|c| c["id"].as_str().unwrap()).collect();
    assert_eq!(ids, ["a", "b", "c", "d", "e", "f", "g", "h", "i", "j", "k"]);
    for c in claims {
        let row = page(&format!("claim-{}", c["id"].as_str().unwrap()));
        assert!(row.contains(c["paper"].as_str().unwrap()), "{row}");
        assert!(row.contains(c["we_get"].as_str().unwrap()), "{row}");
        let verdict = match c["verdict"].as_str().unwrap() {
            "reproduced" => "reproduced",
            "partly" => "partly",
            "not_reproduced" => "not reproduced",
            v => panic!("verdict {v}"),
        };
        assert!(row.ends_with(verdict), "{row}");
    }
}

#[test]
fn decline_table_equals_report_json() {
    let rep = report_json();
    for t in rep["decline"]["tanks"].as_array().unwrap() {
        let tank = t[0].as_str().unwrap();
        for (k, p) in t[1].as_array().unwrap().iter().enumerate() {
            for (name, key) in [("circle", "circle_rate"), ("serpentine", "serpentine_rate")] {
                let v = p[key].as_f64().unwrap();
                assert_eq!(
                    page(&format!("dec-{name}-{tank}-{k}")),
                    format!("{v:.3}"),
                    "{tank} {name} {k}"
                );
                // (phi_o - phi_t) / phi_o recomputed from the printed roll angles.
                let (o, tk) = if name == "circle" {
                    (
                        p["circle_ordinary"].as_f64().unwrap(),
                        p["circle_tank"].as_f64().unwrap(),
                    )
                } else {
                    (
                        p["serpentine_ordinary"].as_f64().unwrap(),
                        p["serpentine_tank"].as_f64().unwrap(),
                    )
                };
                assert!(((o - tk) / o - v).abs() < 1e-12);
            }
        }
    }
}

/// `tanker rollover [extra] --json` of study 9's case: T3 half full, lane change at 0.5 Hz, 20 m/s.
fn rollover_t3_half_full(extra: &[&str], liquid: &str) -> Value {
    let mut args = vec!["rollover"];
    args.extend_from_slice(extra);
    args.extend_from_slice(&[
        "--tank",
        "T3",
        "--fill",
        "0.5",
        "--frequency",
        "0.5",
        "--speed",
        "20",
        "--liquid",
        liquid,
        "--json",
    ]);
    serde_json::from_str(&tanker(&args)).unwrap()
}

/// Study 9's table equals what `tanker rollover` prints for the same case (T3, fill 0.5, lane change
/// at 0.5 Hz, the swept frequency nearest the slosh frequency 0.51 Hz, 20 m/s, ratio 20).
#[test]
fn rollover_table_matches_tanker_rollover() {
    for (liquid, id) in [("sloshing", "ro-near-s-4"), ("rigid", "ro-near-r-4")] {
        let cli = rollover_t3_half_full(&[], liquid);
        let g = cli["threshold_g"].as_f64().unwrap();
        let cell = page(id);
        assert!(
            cell.starts_with(&format!("{g:.3}")),
            "{id}: page {cell} vs tanker rollover {g}"
        );
        let st = cli["static_threshold_g"].as_f64().unwrap();
        let id_static = if liquid == "sloshing" {
            "ro-static-s-4"
        } else {
            "ro-static-r-4"
        };
        assert_eq!(page(id_static), format!("{st:.3}"));
    }
}

/// Study 10's table (the tractor tank-semitrailer's lane change at 88 km/h) equals what
/// `tanker simulate --vehicle tractor-semitrailer` writes for the same run (a separate code path:
/// the CLI's CSV), at fill 0.6 with both cargoes: peak semitrailer roll, peak |LTR| per axle group,
/// and rearward amplification as the quotient of the CSV's peak lateral accelerations.
#[test]
fn articulated_table_equals_tanker_simulate() {
    for (liquid, c) in [("sloshing", "s"), ("rigid", "r")] {
        let csv = tanker(&[
            "simulate",
            "--vehicle",
            "tractor-semitrailer",
            "--maneuver",
            "lane-change",
            "--steer",
            "0.7",
            "--steering-ratio",
            "20",
            "--speed",
            &(88.0f64 / 3.6).to_string(),
            "--fill",
            "0.6",
            "--liquid",
            liquid,
            "--duration",
            "5",
            "--dt",
            "0.001",
        ]);
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect();
        let peak = |name: &str| {
            let col = header.iter().position(|h| *h == name).unwrap();
            rows.iter().map(|r| r[col].abs()).fold(0.0, f64::max)
        };
        assert_eq!(
            page(&format!("art-roll-{c}-1")),
            format!("{:.4}", peak("roll_angle"))
        );
        for i in 1..=3 {
            assert_eq!(
                page(&format!("art-ltr{i}-{c}-1")),
                format!("{:.3}", peak(&format!("load_transfer_ratio_{i}")))
            );
        }
        let ra = peak("trailer_lateral_acceleration") / peak("lateral_acceleration");
        assert_eq!(page(&format!("art-ra-{c}-1")), format!("{ra:.3}"));
        // Figure 10's curves are cut where the CSV's `valid` first reads 0 (issue 30 item 8), and
        // the sentence under it says when.
        let (time, valid) = (
            header.iter().position(|h| *h == "time").unwrap(),
            header.iter().position(|h| *h == "valid").unwrap(),
        );
        let sentence = page("study10-validity");
        let run = format!("fill 0.6 {liquid}");
        match rows.iter().find(|r| r[valid] == 0.0) {
            // The CSV's time is printed in decimal, the page's from the simulated time: at a
            // half (1.645 s) the two may round to either neighbour.
            Some(r) => assert!(
                [-1e-9, 1e-9]
                    .iter()
                    .any(|d| sentence.contains(&format!("{run} at {:.2} s", r[time] + d))),
                "{run} leaves validity at {} s: {sentence}",
                r[time]
            ),
            None => assert!(!sentence.contains(&run), "{run} stays valid: {sentence}"),
        }
    }
}

/// Study 1b (issue 32): the `typical` preset's threshold table equals `tanker threshold --preset
/// typical --json` cell for cell, and report.json holds the CLI's numbers exactly.
#[test]
fn typical_threshold_table_equals_tanker_threshold_json() {
    threshold_table_equals(
        &["threshold", "--preset", "typical", "--json"],
        "thr-typical",
        "thresholds_typical",
    );
}

/// Study 9 on `typical` (issue 32): the map's cells in report.json are what `tanker rollover
/// --preset typical` prints for the same case (a separate run of the CLI), and both plots exist.
#[test]
fn typical_rollover_map_matches_tanker_rollover() {
    let rep = report_json();
    let rows = rep["rollover_typical"]["rows"].as_array().unwrap();
    assert!(!rows.is_empty());
    for liquid in ["sloshing", "rigid"] {
        let row = rows
            .iter()
            .find(|r| r["fill"] == 0.5 && r["frequency"] == 0.5 && r["liquid"] == liquid)
            .unwrap_or_else(|| panic!("no typical row at fill 0.5, 0.5 Hz, {liquid}"));
        let cli = rollover_t3_half_full(&["--preset", "typical"], liquid);
        for key in ["threshold_g", "critical_steer", "static_threshold_g"] {
            assert_eq!(row[key], cli[key], "typical {liquid} {key}");
        }
        assert!(row["threshold_g"].as_f64().unwrap() > 0.0);
    }
    for f in ["9_rollover_frequency.svg", "9_rollover_fill.svg"] {
        let text = read(&run().dir.join("typical").join(f));
        let doc = roxmltree::Document::parse(&text)
            .unwrap_or_else(|e| panic!("typical/{f} is not XML: {e}"));
        let lines = doc
            .descendants()
            .filter(|n| n.tag_name().name() == "polyline")
            .filter(|n| {
                n.attribute("points")
                    .map_or(0, |p| p.split_whitespace().count())
                    >= 3
            })
            .count();
        assert!(lines >= 2, "typical/{f}: {lines} data polylines");
    }
}

/// Study 11 (docs/model.md section 13): the braking table is there for fills 0.3-0.9 and 0-3
/// baffles; its peaks meet section 13's closed form 1 + m_x / m within 1e-4 (the linear
/// spring-mass, independent of the run); its cells equal the core's load element run the same
/// way and, for one case, `tanker load` on a constant braking motion.
#[test]
fn braking_table_matches_the_core_and_the_closed_form() {
    use tanker_slosh::liquid::{LiquidLoad, LoadConfig, LoadInputs, LoadMode};
    use tanker_slosh::{TankPreset, G};
    let json = report_json();
    let rows = json["braking"]["rows"].as_array().expect("braking rows");
    assert_eq!(rows.len(), 13 * 4);
    for r in rows {
        let (ratio, closed) = (
            r["peak_over_rigid"].as_f64().unwrap(),
            r["closed_form"].as_f64().unwrap(),
        );
        assert!(
            (ratio - closed).abs() < 1e-4,
            "fill {} baffles {}: peak/rigid {ratio} against {closed}",
            r["volume_fill"],
            r["baffles"]
        );
        assert!(ratio > 1.2, "the surge overshoots the rigid load: {ratio}");
    }
    let fills: Vec<f64> = json["braking"]["rows"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["baffles"] == 0)
        .map(|r| r["volume_fill"].as_f64().unwrap())
        .collect();
    assert_eq!(fills.len(), 13);
    assert_eq!((fills[0], fills[6], fills[12]), (0.3, 0.6, 0.9));
    for (i, b) in [(0usize, 0usize), (6, 0), (6, 2), (12, 3)] {
        let cfg = LoadConfig {
            load_mode: LoadMode::Full,
            tank_preset: Some(TankPreset::T3),
            tank: TankPreset::T3.section(),
            tank_length: 5.3,
            longitudinal_slosh: true,
            baffles_per_compartment: b,
            ..LoadConfig::default()
        };
        let rest = LoadInputs {
            fills: [fills[i]; 4],
            ..LoadInputs::default()
        };
        let mut e = LiquidLoad::new(cfg, rest).unwrap();
        let s = *e.surge(0);
        let m = e.payload(0).mass;
        let mut u = e.inputs();
        u.motion.specific_force[0] = -0.3 * G;
        e.set_inputs(u).unwrap();
        let mut peak = e.outputs().wrench.force[0];
        let period = 2.0 * std::f64::consts::PI / s.omega;
        for _ in 0..(2.0 * period / 1e-3).ceil() as usize {
            e.step(1e-3).unwrap();
            peak = peak.max(e.outputs().wrench.force[0]);
        }
        let rigid = m * 0.3 * G;
        let closed = 1.0 + s.m_x * s.bays as f64 / m;
        assert_eq!(
            page(&format!("brk-ratio-{i}-{b}")),
            format!("{:.4}", peak / rigid)
        );
        assert_eq!(page(&format!("brk-closed-{i}-{b}")), format!("{closed:.4}"));
        assert_eq!(
            page(&format!("brk-freq-{i}-{b}")),
            format!("{:.4}", e.outputs().surge_frequencies[0])
        );
        assert_eq!(
            page(&format!("brk-peak-{i}-{b}")),
            format!("{:.2}", peak / 1e3)
        );
        // Validity: each bay's surge angle (0.3 g / g)(1 - cos(omega t)) passes 0.5 rad at
        // cos(omega t) = -2/3, the first step after it (the page rounds to 1 ms).
        let lost = page(&format!("brk-valid-{i}-{b}")).parse::<f64>().unwrap();
        let crossing = (-2.0f64 / 3.0).acos() / s.omega;
        assert!(
            lost >= crossing - 5e-4 && lost <= crossing + 1.5e-3,
            "fill {} baffles {b}: validity lost at {lost} s, closed form {crossing} s",
            fills[i]
        );
    }
    // `tanker load` on a constant braking motion, fill 0.6, unbaffled.
    let f = page("brk-freq-6-0").parse::<f64>().unwrap();
    let n = (2.0 / f / 1e-3).ceil() as usize;
    let mut text = String::from("time,specific_force_x\n");
    for k in 0..=n {
        text.push_str(&format!("{},{}\n", k as f64 * 1e-3, -0.3 * G));
    }
    let p = std::env::temp_dir().join(format!("tanker-report-braking-{}.csv", std::process::id()));
    std::fs::write(&p, text).unwrap();
    let csv = tanker(&[
        "load",
        "--input",
        p.to_str().unwrap(),
        "--load-mode",
        "full",
        "--fill",
        "0.6",
        "--longitudinal-slosh",
    ]);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let c = header.iter().position(|h| *h == "force_x").unwrap();
    let peak = lines
        .map(|l| l.split(',').nth(c).unwrap().parse::<f64>().unwrap())
        .fold(f64::MIN, f64::max);
    assert_eq!(page("brk-peak-6-0"), format!("{:.2}", peak / 1e3));
}

/// Study 12's cases: (tyres as the CLI spells them, as report.json does, page id part).
const TIP_TYRES: [(&str, &str, &str); 2] = [
    ("linear", "linear", "l"),
    ("magic-formula", "magic_formula", "m"),
];
const TIP_FILLS: [&str; 3] = ["0.3", "0.5", "0.8"];

/// `tanker rollover --contact unilateral --tyres T --criterion C [extra] --json` (T3, 20 m/s,
/// ratio 20: the CLI's defaults, study 12's) and its `through_lift` object.
fn through_lift_cli(
    tyres: &str,
    criterion: &str,
    fill: &str,
    frequency: &str,
    liquid: &str,
) -> (Value, Value) {
    let text = tanker(&[
        "rollover",
        "--contact",
        "unilateral",
        "--tyres",
        tyres,
        "--criterion",
        criterion,
        "--fill",
        fill,
        "--frequency",
        frequency,
        "--liquid",
        liquid,
        "--json",
    ]);
    let v: Value = serde_json::from_str(&text).unwrap();
    let t = v["through_lift"].clone();
    (v, t)
}

/// Study 12's case of report.json.
fn tip_case(tyres: &str, liquid: &str, fill: f64) -> Value {
    report_json()["tip"]["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["tyres"] == tyres && c["liquid"] == liquid && c["volume_fill"] == fill)
        .unwrap_or_else(|| panic!("no tip case {tyres} {liquid} {fill}"))
        .clone()
}

/// Study 12's first-lift steers equal `tanker rollover --criterion first-lift --contact
/// unilateral --tyres T` (the lift model's own bisection), the section 9 column equals plain
/// `tanker rollover` (section 5's model), and with linear tyres the two agree within 1e-3: before
/// any lift the wheel-lift model is section 5's (docs/model.md 11.2, check 1), another code. The
/// peak |a_y| of the first-lift run is the CLI's threshold.
#[test]
fn tip_or_land_first_lift_steers_match_tanker_rollover() {
    for (cli_tyres, tyres, t) in TIP_TYRES {
        for liquid in ["sloshing", "rigid"] {
            for (i, fill) in TIP_FILLS.iter().enumerate() {
                let id = format!("{t}-{}-{i}", &liquid[..1]);
                let (plain, lift) = through_lift_cli(cli_tyres, "first-lift", fill, "0.5", liquid);
                let a = lift["critical_steer"].as_f64().unwrap();
                assert_eq!(page(&format!("tip-fl-{id}")), format!("{a:.4}"), "{id}");
                let s9 = plain["critical_steer"].as_f64().unwrap();
                assert_eq!(page(&format!("tip-s9-{id}")), format!("{s9:.4}"), "{id}");
                if tyres == "linear" {
                    assert!(
                        (a / s9 - 1.0).abs() < 1e-3,
                        "{id}: {a} against section 9's {s9}"
                    );
                } else {
                    // The Magic Formula's rear axle is softer than the linear tyre's (465 against
                    // 600 kN/rad) and saturates: it needs more steer to lift a wheel.
                    assert!(a > 1.1 * s9, "{id}: {a} against section 9's {s9}");
                }
                let g = lift["threshold_g"].as_f64().unwrap();
                assert_eq!(page(&format!("tip-g-{id}-0")), format!("{g:.3}"), "{id}");
                let case = tip_case(tyres, liquid, fill.parse().unwrap());
                assert_eq!(case["first_lift_steer"].as_f64().unwrap(), a, "{id}");
            }
        }
    }
}

/// Every run of study 12's table has the end state that `tanker rollover --criterion tip` (its own
/// bisection on the amplitude) implies: tipped exactly when its steer is at or above the CLI's tip
/// steer.
#[test]
fn tip_or_land_end_states_agree_with_the_tip_threshold() {
    let mut tipped = 0;
    for (cli_tyres, tyres, t) in TIP_TYRES {
        for liquid in ["sloshing", "rigid"] {
            for (i, fill) in TIP_FILLS.iter().enumerate() {
                let (_, tip) = through_lift_cli(cli_tyres, "tip", fill, "0.5", liquid);
                let a_tip = tip["critical_steer"].as_f64().unwrap();
                let case = tip_case(tyres, liquid, fill.parse().unwrap());
                for (k, run) in case["runs"].as_array().unwrap().iter().enumerate() {
                    let steer = run["steer"].as_f64().unwrap();
                    let id = format!("tip-end-{t}-{}-{i}-{k}", &liquid[..1]);
                    let expect = if steer >= a_tip { "tipped" } else { "landed" };
                    let state = page(&id);
                    assert!(
                        (expect == "tipped") == (state == "tipped"),
                        "{id}: steer {steer} against the tip steer {a_tip}: {state}"
                    );
                    tipped += usize::from(state == "tipped");
                }
            }
        }
    }
    assert!(tipped > 0, "some run of the table tips");
}

/// A CSV of `tanker simulate` as columns by name, and its standard error.
fn simulate_columns(args: &[&str]) -> (HashMap<String, Vec<f64>>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tanker"))
        .arg("simulate")
        .args(args)
        .output()
        .expect("run tanker simulate");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let mut cols: HashMap<String, Vec<f64>> = header.iter().map(|h| (h.clone(), vec![])).collect();
    for l in lines {
        for (h, v) in header.iter().zip(l.split(',')) {
            cols.get_mut(h).unwrap().push(v.parse().unwrap());
        }
    }
    (cols, String::from_utf8_lossy(&out.stderr).into_owned())
}

/// `tanker simulate --contact unilateral --tyres T --maneuver lane-change` at `steer` (its own
/// loop over the wheel-lift model, not the report's) and what it says of the run: end state, peak
/// |phi + psi| [deg], largest lift, "lifts / landings", peak |a_y| up to the first lift [g], the
/// first sample outside the range of validity before a roll-over, the landings' impact loss [J]
/// and whether an axle reached its friction limit.
fn simulate_through_lift(
    tyres: &str,
    liquid: &str,
    fill: &str,
    frequency: f64,
    steer: f64,
) -> (String, f64, f64, String, f64, Option<f64>, f64, bool) {
    let (c, err) = simulate_columns(&[
        "--contact",
        "unilateral",
        "--tyres",
        tyres,
        "--maneuver",
        "lane-change",
        "--frequency",
        &frequency.to_string(),
        "--steer",
        &steer.to_string(),
        "--fill",
        fill,
        "--liquid",
        liquid,
        "--duration",
        &(1.0 / frequency + 3.0).to_string(),
    ]);
    let n = c["time"].len();
    let end = if c["rolled_over"][n - 1] == 1.0 {
        "tipped"
    } else if c["sliding"].contains(&1.0) {
        "slid"
    } else {
        "recovered"
    };
    let peak = |v: &[f64]| v.iter().map(|x| x.abs()).fold(0.0, f64::max);
    let first = (0..n)
        .find(|&i| c["lift_height_1"][i] > 0.0 || c["load_transfer_ratio"][i].abs() >= 1.0)
        .unwrap_or(n - 1);
    let g = peak(&c["lateral_acceleration"][..=first]) / tanker_slosh::G;
    let lost = (0..n)
        .find(|&i| c["valid"][i] == 0.0 && c["rolled_over"][i] == 0.0)
        .map(|i| c["time"][i]);
    // stderr's summary: "tanker: N lift(s), M landing(s), ..."
    let summary = err
        .lines()
        .find(|l| l.contains("lift(s),"))
        .expect("the run's summary");
    let nums: Vec<&str> = summary
        .trim_start_matches("tanker: ")
        .split(", ")
        .take(2)
        .map(|p| p.split(' ').next().unwrap())
        .collect();
    let loss: f64 = summary
        .split("impact loss ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .expect("the impact loss")
        .parse()
        .unwrap();
    (
        end.to_string(),
        peak(&c["total_roll"]).to_degrees(),
        peak(&c["lift_height_1"]),
        format!("{} / {}", nums[0], nums[1]),
        g,
        lost,
        loss,
        c["sliding"].contains(&1.0),
    )
}

/// Study 12's rows equal `tanker simulate` through the lift at the same steer: end state, peak
/// roll, largest lift, lifts and landings, impact loss, peak |a_y| up to the lift, the slid and
/// validity columns, for the two plotted runs and one of each other kind (linear tyres tipping,
/// Magic Formula landing, sliding and then tipping).
#[test]
fn tip_or_land_runs_match_tanker_simulate() {
    for (cli_tyres, tyres, t, liquid, i, k) in [
        (
            "magic-formula",
            "magic_formula",
            "m",
            "rigid",
            2usize,
            3usize,
        ),
        ("magic-formula", "magic_formula", "m", "sloshing", 2, 3),
        ("linear", "linear", "l", "rigid", 1, 2),
        ("magic-formula", "magic_formula", "m", "sloshing", 0, 1),
        ("magic-formula", "magic_formula", "m", "rigid", 0, 1),
    ] {
        let fill = TIP_FILLS[i];
        let case = tip_case(tyres, liquid, fill.parse().unwrap());
        let run = &case["runs"][k];
        let steer = run["steer"].as_f64().unwrap();
        let factor = run["factor"].as_f64().unwrap();
        assert_eq!(steer, case["first_lift_steer"].as_f64().unwrap() * factor);
        let id = format!("{t}-{}-{i}-{k}", &liquid[..1]);
        assert_eq!(page(&format!("tip-steer-{id}")), format!("{steer:.4}"));
        let (end, roll, lift, lands, g, lost, loss, slid) =
            simulate_through_lift(cli_tyres, liquid, fill, 0.5, steer);
        // The CLI prints the loss to 0.1 J, the page to 10 J.
        let page_loss: f64 = page(&format!("tip-loss-{id}")).parse().unwrap();
        assert!(
            (page_loss - loss / 1e3).abs() <= 0.0051,
            "{id}: {page_loss} kJ, {loss} J"
        );
        assert_eq!(
            page(&format!("tip-slid-{id}")),
            if slid { "yes" } else { "no" }
        );
        assert_eq!(page(&format!("tip-end-{id}")), end, "{id}");
        assert_eq!(
            page(&format!("tip-roll-{id}")),
            format!("{roll:.2}"),
            "{id}"
        );
        assert_eq!(
            page(&format!("tip-lift-{id}")),
            format!("{lift:.3}"),
            "{id}"
        );
        assert_eq!(page(&format!("tip-lands-{id}")), lands, "{id}");
        assert_eq!(page(&format!("tip-g-{id}")), format!("{g:.3}"), "{id}");
        let valid = page(&format!("tip-valid-{id}"));
        match lost {
            Some(t) => assert!(
                valid.starts_with(&format!("left at {t:.2} s")),
                "{id}: {valid}"
            ),
            None => assert!(valid.starts_with("inside"), "{id}: {valid}"),
        }
    }
    // The figure's two runs: the rigid one tips and the sloshing one lands (the page says which).
    let text = page("tip-plotted");
    assert!(text.contains("rigid cargo, fill 0.8, 1.3 x first-lift steer (steer"));
    assert_eq!(page("tip-end-m-r-2-3"), "tipped");
    assert_eq!(page("tip-end-m-s-2-3"), "recovered");
}

/// Study 12's map: its cells equal `tanker rollover --criterion tip --contact unilateral --tyres
/// magic-formula` (tips and slides), and `tanker simulate` at a cell's tip steer rolls over, at a
/// slid cell's largest steer slides without a lift; the page marks validity as the CSV's `valid`
/// says.
#[test]
fn tip_map_matches_tanker_rollover_and_simulate() {
    let json = report_json();
    let map = json["tip"]["map"].as_array().unwrap();
    assert_eq!(map.len(), 5 * 8 * 2);
    let fills = ["0.1", "0.3", "0.5", "0.7", "0.9"];
    let freqs = ["0.1", "0.3", "0.5", "0.7", "0.9", "1.1", "1.3", "1.5"];
    for (i, j, liquid) in [
        (2usize, 2usize, "sloshing"),
        (2, 2, "rigid"),
        (0, 7, "rigid"),
        (4, 0, "sloshing"),
        (1, 4, "sloshing"),
    ] {
        let (fill, f) = (fills[i], freqs[j]);
        let cell = map
            .iter()
            .find(|c| {
                c["volume_fill"].as_f64() == fill.parse().ok()
                    && c["frequency"].as_f64() == f.parse().ok()
                    && c["liquid"] == liquid
            })
            .unwrap();
        let (plain, tip) = through_lift_cli("magic-formula", "tip", fill, f, liquid);
        assert_eq!(cell["first_lift_steer"], plain["critical_steer"]);
        assert_eq!(
            cell["tip_steer"], tip["critical_steer"],
            "{fill} {f} {liquid}"
        );
        assert_eq!(cell["end_state"], tip["end_state"], "{fill} {f} {liquid}");
        let id = format!("tipmap-{}-{i}-{j}", &liquid[..1]);
        let text = page(&id);
        let freq: f64 = f.parse().unwrap();
        let (steer, expect) = match tip["critical_steer"].as_f64() {
            Some(a) => {
                assert!(text.starts_with(&format!("{a:.3}")), "{id}: {text}");
                (a, "tipped")
            }
            None => {
                assert_eq!(tip["end_state"], "slid");
                assert!(text.starts_with("slides"), "{id}: {text}");
                (tip["largest_steer"].as_f64().unwrap(), "slid")
            }
        };
        let (end, _, lift, _, _, lost, _, _) =
            simulate_through_lift("magic-formula", liquid, fill, freq, steer);
        assert_eq!(end, expect, "{id}");
        if expect == "tipped" {
            assert!(lift > 0.5, "{id}: a tip lifts the wheels: {lift} m");
        }
        assert_eq!(text.ends_with(" *"), lost.is_some(), "{id}: {text}");
    }
    // The counts under the map are the map's.
    let text = page("tip-map-summary");
    for liquid in ["sloshing", "rigid"] {
        let cells: Vec<&Value> = map.iter().filter(|c| c["liquid"] == liquid).collect();
        let slid = cells.iter().filter(|c| c["tip_steer"].is_null()).count();
        let lost = cells
            .iter()
            .filter(|c| !c["validity_lost"].is_null())
            .count();
        let want = format!(
            "{liquid}: {slid} of {} cells slide instead of tipping, {lost} cells'",
            cells.len()
        );
        assert!(text.contains(&want), "{want}: {text}");
    }
}

/// The sentence under study 12's table counts its end states.
#[test]
fn tip_or_land_summary_counts_the_table() {
    let json = report_json();
    let text = page("tip-summary");
    for (_, tyres, _) in TIP_TYRES {
        for liquid in ["sloshing", "rigid"] {
            let runs: Vec<Value> = json["tip"]["cases"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|c| c["tyres"] == tyres && c["liquid"] == liquid)
                .flat_map(|c| c["runs"].as_array().unwrap().clone())
                .collect();
            let n = |s: &str| runs.iter().filter(|r| r["end_state"] == s).count();
            let want = format!(
                "{} tyres, {liquid}: {} of {} tipped, {} slid, {} recovered",
                tyres.replace('_', " "),
                n("tipped"),
                runs.len(),
                n("slid"),
                n("recovered")
            );
            assert!(text.contains(&want), "{want}: {text}");
        }
    }
}

/// Study 13 (the tilt table, docs/model.md section 11.3) against the CLI: for a sloshing and a
/// rigid row, tan(tilt), T / (2 h) and where the ramp left the model's range equal `tanker tilt
/// --json` (the same rate and damping), the steady-turn threshold equals `tanker rollover --damping
/// 0.1 --json`'s static_threshold_g to rounding, and the page prints them; the summary's counts are re-counted from
/// report.json. (tanker tilt's own angle is checked against a rigid vehicle's T / (2 h) in
/// tests/wheel_lift_cli.rs and tests/capi_lift.rs.)
#[test]
fn tilt_table_equals_tanker_tilt_and_rollover() {
    let r = report_json();
    let rows = r["tilt"]["rows"].as_array().expect("tilt rows");
    assert_eq!(rows.len(), 18);
    let row = |fill: f64, liquid: &str| {
        rows.iter()
            .find(|x| {
                (x["volume_fill"].as_f64().unwrap() - fill).abs() < 1e-9 && x["liquid"] == liquid
            })
            .unwrap_or_else(|| panic!("row {fill} {liquid}"))
    };
    for (fill, liquid, i) in [(0.3, "sloshing", 2), (0.8, "rigid", 7)] {
        let x = row(fill, liquid);
        let f = format!("{fill}");
        let t: Value = serde_json::from_str(&tanker(&[
            "tilt", "--tank", "T3", "--fill", &f, "--liquid", liquid, "--json",
        ]))
        .unwrap();
        for (a, b) in [
            ("tan_tilt", "tan_tilt"),
            ("rigid_t_over_2h", "rigid_t_over_2h"),
            ("angle_deg", "tilt_angle_deg"),
        ] {
            assert_eq!(
                x[a].as_f64().unwrap(),
                t[b].as_f64().unwrap(),
                "{fill} {liquid} {a}"
            );
        }
        assert_eq!(x["invalid_at_deg"], t["invalid_at_deg"], "{fill} {liquid}");
        assert_eq!(x["invalid_reason"], t["invalid_reason"], "{fill} {liquid}");
        assert_eq!(t["valid"].as_bool().unwrap(), x["invalid_at_deg"].is_null());
        let ro: Value = serde_json::from_str(&tanker(&[
            "rollover",
            "--tank",
            "T3",
            "--fill",
            &f,
            "--liquid",
            liquid,
            "--damping",
            "0.1",
            "--json",
        ]))
        .unwrap();
        // The same steady-turn solve; `tanker rollover` assembles its configuration from the
        // preset's tables, the study from ModelConfig's defaults: equal to rounding (4 ulp seen).
        let (st, rs) = (
            x["steady_turn_g"].as_f64().unwrap(),
            ro["static_threshold_g"].as_f64().unwrap(),
        );
        assert!(
            (st / rs - 1.0).abs() < 1e-12,
            "{fill} {liquid}: {st} against {rs}"
        );
        let id = format!("{}-{i}", &liquid[..1]);
        assert_eq!(
            page(&format!("tilt-tan-{id}")),
            format!("{:.4}", x["tan_tilt"].as_f64().unwrap())
        );
        assert_eq!(
            page(&format!("tilt-steady-{id}")),
            format!("{:.4}", x["steady_turn_g"].as_f64().unwrap())
        );
        assert_eq!(
            page(&format!("tilt-rigid-{id}")),
            format!("{:.4}", x["rigid_t_over_2h"].as_f64().unwrap())
        );
        let valid_cell = page(&format!("tilt-valid-{id}"));
        match x["invalid_at_deg"].as_f64() {
            Some(a) => assert!(
                valid_cell.starts_with(&format!("at {a:.2} deg")),
                "{valid_cell}"
            ),
            None => assert_eq!(valid_cell, "no"),
        }
    }
    let count = |f: &dyn Fn(&Value) -> bool| rows.iter().filter(|x| f(x)).count();
    let above = count(&|x| x["tan_tilt"].as_f64().unwrap() > x["steady_turn_g"].as_f64().unwrap());
    let below =
        count(&|x| x["tan_tilt"].as_f64().unwrap() < x["rigid_t_over_2h"].as_f64().unwrap());
    let invalid = count(&|x| !x["invalid_at_deg"].is_null());
    let summary = page("tilt-summary");
    for text in [
        format!("steady-turn threshold in {above} of 18 rows"),
        format!("T / (2 h) in {below} of 18"),
        format!("{invalid} of 18 ramps leave"),
    ] {
        assert!(summary.contains(&text), "{summary} lacks {text}");
    }
}

/// Study 13's tractor-semitrailer: its rows (tilt angle, tan(tilt), section 3's threshold, the
/// first lift, the lifted axles, the warnings) equal `tanker tilt --vehicle tractor-semitrailer
/// --json` (the same core), the page prints them, and the summary's counts and range are
/// re-counted from report.json.
#[test]
fn semitrailer_tilt_rows_equal_tanker_tilt() {
    let r = report_json();
    let rows = r["tilt"]["semitrailer"]
        .as_array()
        .expect("tilt semitrailer rows");
    assert_eq!(rows.len(), 18);
    for (fill, liquid, i) in [(0.3, "sloshing", 2), (0.8, "rigid", 7), (0.1, "rigid", 0)] {
        let x = rows
            .iter()
            .find(|x| {
                (x["volume_fill"].as_f64().unwrap() - fill).abs() < 1e-9 && x["liquid"] == liquid
            })
            .unwrap_or_else(|| panic!("row {fill} {liquid}"));
        let f = format!("{fill}");
        let t: Value = serde_json::from_str(&tanker(&[
            "tilt",
            "--vehicle",
            "tractor-semitrailer",
            "--tank",
            "T3",
            "--fill",
            &f,
            "--liquid",
            liquid,
            "--json",
        ]))
        .unwrap();
        for (a, b) in [
            ("tan_tilt", "tan_tilt"),
            ("angle_deg", "tilt_angle_deg"),
            ("section3_g", "steady_turn_threshold"),
            ("first_lift_angle_deg", "first_lift_angle_deg"),
        ] {
            assert_eq!(
                x[a].as_f64().unwrap(),
                t[b].as_f64().unwrap(),
                "{fill} {liquid} {a}"
            );
        }
        assert_eq!(x["first_lift_axle"], t["first_lift_axle"]);
        assert_eq!(x["lifted"], t["axle"]);
        assert_eq!(x["warnings"], t["warnings"]);
        let id = format!("{}-{i}", &liquid[..1]);
        let num = |k: &str| x[k].as_f64().unwrap();
        assert_eq!(
            page(&format!("tilt-semi-angle-{id}")),
            format!("{:.3}", num("angle_deg"))
        );
        assert_eq!(
            page(&format!("tilt-semi-tan-{id}")),
            format!("{:.4}", num("tan_tilt"))
        );
        assert_eq!(
            page(&format!("tilt-semi-steady-{id}")),
            format!("{:.4}", num("section3_g"))
        );
        assert_eq!(
            page(&format!("tilt-semi-first-{id}")),
            format!(
                "{} at {:.3}",
                x["first_lift_axle"],
                num("first_lift_angle_deg")
            )
        );
        let warn = page(&format!("tilt-semi-warn-{id}"));
        match x["warnings"].as_array().unwrap().first() {
            Some(w) => assert!(warn.contains(w.as_str().unwrap()), "{warn}"),
            None => assert_eq!(warn, "none"),
        }
    }
    let ratios: Vec<f64> = rows
        .iter()
        .map(|x| x["tan_tilt"].as_f64().unwrap() / x["section3_g"].as_f64().unwrap())
        .collect();
    let above = ratios.iter().filter(|&&q| q > 1.0).count();
    let warned = rows
        .iter()
        .filter(|x| !x["warnings"].as_array().unwrap().is_empty())
        .count();
    let lo = ratios.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = ratios.iter().copied().fold(0.0, f64::max);
    let summary = page("tilt-semi-summary");
    for text in [
        format!("steady turn in {above} of 18"),
        format!("by {:.1}-{:.1}%", 100.0 * (lo - 1.0), 100.0 * (hi - 1.0)),
        format!("{warned} of 18 rows carry a warning"),
    ] {
        assert!(summary.contains(&text), "{summary} lacks {text}");
    }
}
