//! The README's statements about the threshold table, and the report's verdicts, as assertions
//! (issue 19). The golden files (tests/golden.rs) pin the numbers; these tests pin the statements
//! made about them, so a change that keeps the numbers inside their golden tolerance but not the
//! words cannot happen, and a change of the numbers that breaks a statement fails here by name.
//!
//! Independent facts: the sentences of README.md ("How this compares with the paper's
//! statements") and the rules by which the report says *reproduced*, *partly* or *not reproduced*
//! (docs/report.md, "Reading the report"), applied here to the numbers the same run prints.

use std::process::Command;
use std::sync::OnceLock;

use serde_json::Value;
use tanker_slosh::quasi_static::{
    threshold_table, Method, SemitrailerParams, ThresholdTable, TABLE_FILLS,
};
use tanker_slosh::tank::height_fraction;
use tanker_slosh::{CentroidMethod, TankPreset};

fn table() -> &'static ThresholdTable {
    static T: OnceLock<ThresholdTable> = OnceLock::new();
    T.get_or_init(|| threshold_table(&SemitrailerParams::default(), CentroidMethod::Exact).unwrap())
}

/// Volume-fill indices of the partial fills 0.1-0.9.
const PARTIAL: std::ops::Range<usize> = 1..10;

fn th(m: Method, t: TankPreset) -> [f64; 11] {
    table().thresholds(m, t)
}

fn pct(x: f64) -> i64 {
    (100.0 * x).round() as i64
}

/// "the tank's free surface lowers the threshold well below the ordinary truck's at every partial
/// fill (10-35%)": every quasi-static threshold at volume fills 0.1-0.9 lies 10-35% (whole
/// percent) below the ordinary truck's, and the range is met at both ends.
#[test]
fn quasi_static_lies_10_to_35_percent_below_ordinary() {
    let mut drops = Vec::new();
    for t in TankPreset::ALL {
        let (o, q) = (th(Method::Ordinary, t), th(Method::QuasiStatic, t));
        for k in PARTIAL {
            drops.push(1.0 - q[k] / o[k]);
        }
    }
    let lo = drops.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = drops.iter().cloned().fold(0.0, f64::max);
    assert_eq!((pct(lo), pct(hi)), (10, 35), "drop range {lo} - {hi}");
}

/// Empty and full tanks have no free surface: the three methods give the same threshold (to
/// 1e-12) at volume fill 0 and 1.
#[test]
fn methods_agree_without_a_free_surface() {
    for t in TankPreset::ALL {
        for k in [0, 10] {
            let o = th(Method::Ordinary, t)[k];
            for m in [Method::QuasiStatic, Method::Improved] {
                assert!(
                    (th(m, t)[k] - o).abs() <= 1e-12 * o,
                    "{t:?} fill {}: {m:?} {} vs {o}",
                    TABLE_FILLS[k],
                    th(m, t)[k]
                );
            }
        }
    }
}

/// "the largest relative drop is at volume fill 0.4 (height 0.42) for every tank".
#[test]
fn largest_relative_drop_at_volume_fill_0_4() {
    for t in TankPreset::ALL {
        let (o, q) = (th(Method::Ordinary, t), th(Method::QuasiStatic, t));
        let k = PARTIAL
            .max_by(|&i, &j| (1.0 - q[i] / o[i]).total_cmp(&(1.0 - q[j] / o[j])))
            .unwrap();
        assert_eq!(TABLE_FILLS[k], 0.4, "{t:?}");
    }
    assert_eq!(format!("{:.2}", height_fraction(0.4)), "0.42");
}

/// Volume fill where T1 - T5 of the quasi-static method changes sign (linear interpolation),
/// with the number of sign changes over the partial fills.
fn crossover(t: &ThresholdTable) -> (f64, usize) {
    let (a, b) = (
        t.thresholds(Method::QuasiStatic, TankPreset::T1),
        t.thresholds(Method::QuasiStatic, TankPreset::T5),
    );
    let d: Vec<f64> = PARTIAL.map(|k| a[k] - b[k]).collect();
    let changes: Vec<usize> = (0..d.len() - 1)
        .filter(|&i| (d[i] > 0.0) != (d[i + 1] > 0.0))
        .collect();
    let i = changes[0];
    (
        TABLE_FILLS[i + 1] + 0.1 * d[i] / (d[i] - d[i + 1]),
        changes.len(),
    )
}

/// "T1 is best at low fills and worst at high fills, T5 the reverse, ... but the cross-over lies
/// at volume 0.6-0.7 rather than 0.5 (closer to the paper with `--centroid eq8`)": quasi-static,
/// at volume fill 0.1 T1 is best and T5 worst, at 0.9 the reverse; T1 - T5 changes sign once,
/// between 0.6 and 0.7; with eq (8) the cross-over is nearer 0.5.
#[test]
fn t1_t5_crossover_between_0_6_and_0_7() {
    let best_worst = |k: usize| {
        let v: Vec<(f64, TankPreset)> = TankPreset::ALL
            .iter()
            .map(|&t| (th(Method::QuasiStatic, t)[k], t))
            .collect();
        let best = v.iter().max_by(|a, b| a.0.total_cmp(&b.0)).unwrap().1;
        let worst = v.iter().min_by(|a, b| a.0.total_cmp(&b.0)).unwrap().1;
        (best, worst)
    };
    assert_eq!(best_worst(1), (TankPreset::T1, TankPreset::T5));
    assert_eq!(best_worst(9), (TankPreset::T5, TankPreset::T1));
    let (c, n) = crossover(table());
    assert_eq!(n, 1, "T1 and T5 cross once");
    assert!((0.6..=0.7).contains(&c), "cross-over at volume fill {c}");
    let eq8 = threshold_table(&SemitrailerParams::default(), CentroidMethod::PaperEq8).unwrap();
    let (c8, _) = crossover(&eq8);
    assert!(
        (c8 - 0.5).abs() < (c - 0.5).abs(),
        "eq 8 cross-over {c8} is not closer to 0.5 than {c}"
    );
}

/// "The improved method lies 6-34% below the quasi-static one (23% on average, ...)"; "its tank
/// ranking ('T5 best above 0.45, T1 worst') is not reproduced".
#[test]
fn improved_lies_6_to_34_percent_below_quasi_static() {
    let mut red = Vec::new();
    for t in TankPreset::ALL {
        let (q, i) = (th(Method::QuasiStatic, t), th(Method::Improved, t));
        for k in PARTIAL {
            red.push(1.0 - i[k] / q[k]);
        }
    }
    let lo = red.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = red.iter().cloned().fold(0.0, f64::max);
    let mean = red.iter().sum::<f64>() / red.len() as f64;
    assert_eq!(
        (pct(lo), pct(hi), pct(mean)),
        (6, 34, 23),
        "range {lo} - {hi}, mean {mean}"
    );
    let above: Vec<usize> = PARTIAL
        .filter(|&k| height_fraction(TABLE_FILLS[k]) > 0.45)
        .collect();
    let ranking_holds = above.iter().all(|&k| {
        let v: Vec<f64> = TankPreset::ALL
            .iter()
            .map(|&t| th(Method::Improved, t)[k])
            .collect();
        let best = (0..5).max_by(|&a, &b| v[a].total_cmp(&v[b])).unwrap();
        let worst = (0..5).min_by(|&a, &b| v[a].total_cmp(&v[b])).unwrap();
        best == 4 && worst == 0
    });
    assert!(
        !ranking_holds,
        "the README says the improved ranking is not reproduced"
    );
}

/// "With the paper's soft trailer most thresholds are reached at roll angles above 0.2 rad":
/// more than half of the 165 threshold points have some roll angle above 0.2 rad, and the flag
/// agrees with the roll angles themselves.
#[test]
fn most_thresholds_above_0_2_rad_of_roll() {
    let t = table();
    let mut large = 0;
    for r in &t.results {
        let max_roll = r.at.roll.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        assert_eq!(
            r.warnings.large_roll,
            max_roll > 0.2,
            "flag vs roll {max_roll}"
        );
        large += r.warnings.large_roll as usize;
    }
    assert_eq!(t.results.len(), 165);
    assert!(2 * large > t.results.len(), "{large} of 165");
}

/// "A lifted axle can land again; the default vehicle never does": no landing event on any of
/// the 165 paths of the default vehicle, and every path has lift-offs.
#[test]
fn default_vehicle_never_lands() {
    for (n, r) in table().results.iter().enumerate() {
        assert!(!r.lift_sequence.is_empty(), "entry {n}: no lift-off");
        assert!(
            r.lift_sequence.iter().all(|e| e.lift),
            "entry {n}: a landing: {:?}",
            r.lift_sequence
        );
    }
}

// ------------------------------------------------------------------ the report's verdicts

fn report() -> &'static Value {
    static R: OnceLock<Value> = OnceLock::new();
    R.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("tanker-claims-test-{}", std::process::id()));
        let out = Command::new(env!("CARGO_BIN_EXE_tanker"))
            .args(["report", "--json", "--out"])
            .arg(&dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let _ = std::fs::remove_dir_all(&dir);
        serde_json::from_slice(&out.stdout).unwrap()
    })
}

fn claim(id: &str) -> (&'static str, String) {
    let c = report()["claims"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["id"] == id)
        .unwrap();
    (
        c["verdict"].as_str().unwrap(),
        c["we_get"].as_str().unwrap().to_string(),
    )
}

/// The numbers in a text, in order (a trailing '.' or '%' is not part of a number).
fn numbers(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    for ch in text.chars().chain(std::iter::once(' ')) {
        if ch.is_ascii_digit() || ((ch == '.' || ch == 'e' || ch == '-') && !cur.is_empty()) {
            cur.push(ch);
        } else {
            let s = cur.trim_end_matches(['.', 'e', '-']).to_string();
            if !s.is_empty() {
                out.push(s);
            }
            cur.clear();
        }
    }
    out
}

fn says(text: &str, x: f64, decimals: usize) {
    let want = format!("{x:.decimals$}");
    assert!(numbers(text).contains(&want), "expected {want} in: {text}");
}

/// The report's thresholds, from its JSON: method -> tank -> 11 values.
fn report_thresholds(method: &str, tank: &str) -> Vec<f64> {
    let m = report()["thresholds"]["methods"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m[0] == method)
        .unwrap();
    let t = m[1]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t[0] == tank)
        .unwrap();
    t[1].as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

const TANKS: [&str; 5] = ["T1", "T2", "T3", "T4", "T5"];

/// Claims (a), (c), (d): the printed numbers are those of the report's own threshold table, and
/// the verdicts follow the stated rules: (a) reproduced when every partial fill lies below the
/// ordinary truck and by more than 10% somewhere; (c) partly when the ranking at 0.1 and 0.9
/// holds but the cross-over is not at height 0.4-0.6; (d) reproduced when the mean reduction
/// inside the fitted box is 12-28% ("about 20%").
#[test]
fn quasi_static_verdicts_follow_from_their_numbers() {
    let (mut lo, mut hi, mut below) = (f64::INFINITY, 0.0f64, true);
    let (mut red, mut red_box) = (Vec::new(), Vec::new());
    let hf: Vec<f64> = report()["thresholds"]["height_fills"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    for t in TANKS {
        let (o, q, i) = (
            report_thresholds("ordinary", t),
            report_thresholds("quasi-static", t),
            report_thresholds("improved", t),
        );
        for k in PARTIAL {
            lo = lo.min(q[k] / o[k]);
            hi = hi.max(q[k] / o[k]);
            below &= q[k] < o[k];
            red.push(1.0 - i[k] / q[k]);
            if (0.4..=0.8).contains(&hf[k]) {
                red_box.push(1.0 - i[k] / q[k]);
            }
        }
    }
    let (v, text) = claim("a");
    says(&text, lo, 3);
    says(&text, hi, 3);
    assert!(
        text.contains(if below { ": yes" } else { ": no" }),
        "{text}"
    );
    assert_eq!(
        v,
        if below && lo < 0.9 {
            "reproduced"
        } else {
            "partly"
        }
    );

    let (v, text) = claim("c");
    let q1 = report_thresholds("quasi-static", "T1");
    let q5 = report_thresholds("quasi-static", "T5");
    let k = (1..9)
        .find(|&k| q1[k] > q5[k] && q1[k + 1] <= q5[k + 1])
        .unwrap();
    let c = TABLE_FILLS[k] + 0.1 * (q1[k] - q5[k]) / ((q1[k] - q5[k]) - (q1[k + 1] - q5[k + 1]));
    says(&text, c, 2);
    says(&text, height_fraction(c), 2);
    let h = height_fraction(c);
    assert_eq!(
        v,
        if (0.4..=0.6).contains(&h) {
            "reproduced"
        } else {
            "partly"
        },
        "cross-over at height {h}"
    );

    let (v, text) = claim("d");
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    says(&text, 100.0 * mean(&red), 0);
    says(&text, 100.0 * mean(&red_box), 0);
    says(
        &text,
        100.0 * red.iter().cloned().fold(f64::INFINITY, f64::min),
        0,
    );
    says(&text, 100.0 * red.iter().cloned().fold(0.0, f64::max), 0);
    assert_eq!(
        v,
        if (0.12..=0.28).contains(&mean(&red_box)) {
            "reproduced"
        } else {
            "partly"
        }
    );
}

/// Claim (b): the fills of the largest absolute and relative drops printed for each tank are the
/// argmax of the report's own table, and the verdict is reproduced only when all lie at height
/// fill 0.3-0.5.
#[test]
fn largest_drop_verdict_follows_from_its_numbers() {
    let (v, text) = claim("b");
    let mut all_near = true;
    for t in TANKS {
        let (o, q) = (
            report_thresholds("ordinary", t),
            report_thresholds("quasi-static", t),
        );
        let kabs = PARTIAL
            .max_by(|&i, &j| (o[i] - q[i]).total_cmp(&(o[j] - q[j])))
            .unwrap();
        let krel = PARTIAL
            .max_by(|&i, &j| (1.0 - q[i] / o[i]).total_cmp(&(1.0 - q[j] / o[j])))
            .unwrap();
        let frag = format!(
            "{t} {:.1} ({:.2}) {:.3} g",
            TABLE_FILLS[kabs],
            height_fraction(TABLE_FILLS[kabs]),
            o[kabs] - q[kabs]
        );
        assert!(text.contains(&frag), "{frag} in {text}");
        let frag = format!(
            "{t} {:.1} ({:.2}) {:.0}%",
            TABLE_FILLS[krel],
            height_fraction(TABLE_FILLS[krel]),
            100.0 * (1.0 - q[krel] / o[krel])
        );
        assert!(text.contains(&frag), "{frag} in {text}");
        all_near &= [kabs, krel]
            .iter()
            .all(|&k| (0.3..=0.5).contains(&height_fraction(TABLE_FILLS[k])));
    }
    if all_near {
        assert_eq!(v, "reproduced");
    } else {
        assert_ne!(v, "reproduced");
    }
}

/// Claims (h), (i), (j): the steady and peak roll angles printed are the report's vehicle runs;
/// the tank/ordinary ratios are their quotients; (i) is partly exactly when the peaks are in the
/// paper's order T1 > T5 > T3 > ordinary; (j) is not reproduced when the rate of decline is
/// negative at every fill (the tank always rolls more) and T5, not T1, has the largest magnitude.
#[test]
fn dynamic_verdicts_follow_from_their_numbers() {
    let runs = report()["vehicle"]["runs"].as_array().unwrap();
    let run = |l: &str| runs.iter().find(|r| r["label"] == l).unwrap();
    let get = |l: &str, m: &str, k: &str| run(l)[m][k].as_f64().unwrap();
    let (_, h) = claim("h");
    let (vi, i) = claim("i");
    let o_ss = get("ordinary", "circle", "steady_roll");
    let o_pk = get("ordinary", "serpentine", "peak_roll");
    says(&h, o_ss, 4);
    says(&i, o_pk, 4);
    for t in ["T1", "T3", "T5"] {
        says(&h, get(t, "circle", "steady_roll"), 4);
        says(&h, get(t, "circle", "steady_roll") / o_ss, 2);
        says(&i, get(t, "serpentine", "peak_roll"), 4);
        says(&i, get(t, "serpentine", "peak_roll") / o_pk, 2);
        says(&i, get(t, "serpentine", "peak_ltr"), 3);
        assert!(
            get(t, "circle", "steady_roll") > o_ss,
            "{t}: the tank truck rolls more than the ordinary one"
        );
    }
    let pk = |l: &str| get(l, "serpentine", "peak_roll");
    let order = pk("T1") > pk("T5") && pk("T5") > pk("T3") && pk("T3") > o_pk;
    assert_eq!(vi, if order { "partly" } else { "not_reproduced" });

    let (vj, j) = claim("j");
    let tanks = report()["decline"]["tanks"].as_array().unwrap();
    let mut all_neg = true;
    let mut mags = Vec::new();
    for t in tanks {
        let pts = t[1].as_array().unwrap();
        all_neg &= pts.iter().all(|p| p["circle_rate"].as_f64().unwrap() < 0.0);
        // eq (47): (phi_o - phi_t) / phi_o from the printed steady rolls.
        for p in pts {
            let (o, tk) = (
                p["circle_ordinary"].as_f64().unwrap(),
                p["circle_tank"].as_f64().unwrap(),
            );
            assert!(
                (p["circle_rate"].as_f64().unwrap() - (o - tk) / o).abs() <= 1e-12,
                "{p}"
            );
        }
        mags.push(
            pts.iter()
                .map(|p| p["circle_rate"].as_f64().unwrap().abs())
                .fold(0.0f64, f64::max),
        );
    }
    assert!(
        j.contains(if all_neg {
            "negative at every fill"
        } else {
            "of mixed sign"
        }),
        "{j}"
    );
    let worst = (0..5).max_by(|&a, &b| mags[a].total_cmp(&mags[b])).unwrap();
    let best = (0..5).min_by(|&a, &b| mags[a].total_cmp(&mags[b])).unwrap();
    says(&j, mags[worst], 2);
    says(&j, mags[best], 2);
    assert_eq!(
        vj,
        if worst == 0 && best == 4 {
            "partly"
        } else {
            "not_reproduced"
        }
    );
}

/// Claim (k): the ratios printed are the quotients of the report's articulated peaks (study 10),
/// and the verdict follows from them: reproduced when the sloshing semitrailer rolls at least twice
/// the rigid one at every fill (the paper's Fig 32 range), partly when it rolls more at every fill,
/// not reproduced otherwise.
#[test]
fn articulated_verdict_follows_from_its_numbers() {
    let runs = report()["articulated"]["runs"].as_array().unwrap();
    let run = |f: f64, l: &str| {
        runs.iter()
            .find(|r| r["volume_fill"].as_f64().unwrap() == f && r["liquid"] == l)
            .unwrap()
    };
    let (v, text) = claim("k");
    let mut ratios = Vec::new();
    for f in [0.4, 0.6, 0.8] {
        let roll = |l: &str| run(f, l)["peak_trailer_roll"].as_f64().unwrap();
        let q = roll("sloshing") / roll("rigid");
        says(&text, q, 2);
        let ltr3 = |l: &str| run(f, l)["peak_ltr"][2].as_f64().unwrap();
        says(&text, ltr3("sloshing") / ltr3("rigid"), 2);
        for l in ["sloshing", "rigid"] {
            let r = run(f, l);
            let ra =
                r["peak_trailer_ay"].as_f64().unwrap() / r["peak_tractor_ay"].as_f64().unwrap();
            assert!((r["rearward_amplification"].as_f64().unwrap() - ra).abs() <= 1e-12);
            says(&text, ra, 3);
        }
        ratios.push(q);
    }
    let want = if ratios.iter().all(|&q| q >= 2.0) {
        "reproduced"
    } else if ratios.iter().all(|&q| q > 1.0) {
        "partly"
    } else {
        "not_reproduced"
    };
    assert_eq!(v, want);
}
