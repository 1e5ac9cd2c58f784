//! The report page (`index.html`): every plot with a short text, the tables behind them, the
//! "paper says / we get" table of docs/model.md section 7 and the errata of section 6. The page is
//! well-formed XML (XHTML syntax), so tests can parse it. Every number comes from the [`Report`].

use std::fmt::Write;

use crate::studies::{Report, FIGURE_TANKS, SETTLE_BAND, STEADY_WINDOW};
use tanker_slosh::quasi_static::Method;
use tanker_slosh::{PendulumSource, TankPreset};

use super::figures::FILES;

/// docs/model.md section 6 ("Errata: where this reading departs from the printed paper"), verbatim, so
/// the page stands alone.
pub const ERRATA: [&str; 8] = [
    "(44) D2 has a sign error; D1..D5 are the derivatives of the ball's lateral position (section 5 form).",
    "(26), (44) use the pivot distance b; in the vehicle the ball's path centre is h_s + b above the roll axis.",
    "(45) \"m_p g a_pend cos theta\" is dimensionally wrong; the gravity term follows from the section 5 form.",
    "(45) omits m_s h_s^2 and m_f H1^2 unless I_x is about the roll axis; here I_x is about the sprung CG.",
    "(37) last line is the height above the bottom, not b_f. (32) lost a sign and a square.",
    "(8) is exact only for circles (section 2).",
    "The paper's dynamic roll angles (0.05 ordinary, 0.25 / 0.10 / 0.15 rad for T1 / T3 / T5 at 80% fill) are not \
     reproducible from its own equations with any consistent parameter set; the physically consistent model gives \
     tank/rigid roll ratios of about 1.1-2.6 with the free-surface effect growing with a/b. Reproduce the paper's \
     procedures, report our numbers, and state the difference.",
    "(10) as printed multiplies W_si z_ri by (a_y + th_ui) and uses W_s3 z_r3 with W_s3 already holding W_L - W_5 \
     (double counting the liquid and the kingpin load); section 3 writes the consistent form. Table 2's fifth-wheel \
     distances disagree with each other; one height h_5 replaces them.",
];

/// Escapes text for HTML/XML.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Number formats used on the page (the tests format the CLI's JSON the same way).
pub fn f3(v: f64) -> String {
    format!("{v:.3}")
}
pub fn f4(v: f64) -> String {
    format!("{v:.4}")
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;line-height:1.45;color:#222}\
table{border-collapse:collapse;margin:0.8em 0;font-size:0.9em}td,th{border:1px solid #bbb;padding:3px 7px;text-align:right;vertical-align:top}\
th{background:#f0f0f0}td.t{text-align:left}img{max-width:100%;border:1px solid #ddd;margin:0.5em 0}\
.reproduced{background:#e3f4e3}.partly{background:#fff4d6}.not_reproduced{background:#fbe3e3}code{background:#f4f4f4}";

/// Renders the page.
pub fn render(r: &Report, elapsed_s: f64) -> String {
    let mut h = String::new();
    let w = &mut h;
    let _ = writeln!(w, "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>");
    let _ = writeln!(w, "<title>tanker-slosh report: the paper's studies</title>\n<style>{STYLE}</style>\n</head>\n<body>");
    let _ = writeln!(
        w,
        "<h1>tanker-slosh: the studies of Zheng et al. (2017), reproduced</h1>\n<p>Written by <code>tanker report</code> \
         (tanker-slosh {}) in {:.1} s. Every number on this page and in every plot was computed in that run from the \
         model core; the same numbers are in <a href=\"report.json\">report.json</a>. The model is docs/model.md's reading of \
         the paper, which departs from the printed paper where that is inconsistent: see the <a href=\"#errata\">errata</a> \
         below. Fills: the paper's fill percentage is the fill-<em>height</em> fraction D; the rollover table (study 1) \
         uses <em>volume</em> fractions like <code>tanker threshold</code>, with the height fraction in brackets where \
         it matters.</p>",
        env!("CARGO_PKG_VERSION"),
        elapsed_s
    );
    let _ = writeln!(
        w,
        "<p>Contents: <a href=\"#claims\">paper says / we get</a>"
    );
    for (i, f) in FILES.iter().enumerate() {
        let _ = write!(w, " &#183; <a href=\"#{}\">{}</a>", anchor(f), esc(f));
        let _ = i;
    }
    let _ = writeln!(w, " &#183; <a href=\"#errata\">errata</a></p>");

    claims(w, r);
    study1(w, r);
    study2(w, r);
    study3(w, r);
    study4(w, r);
    study5(w, r);
    study6(w, r);
    study7(w, r);
    study8(w, r);
    study9(w, r);
    study10(w, r);
    study11(w, r);
    study12(w, r);
    study13(w, r);
    errata(w);
    let _ = writeln!(w, "</body>\n</html>");
    h
}

fn anchor(file: &str) -> String {
    format!("fig-{}", file.trim_end_matches(".svg"))
}

fn img(w: &mut String, file: &str, alt: &str) {
    let _ = writeln!(
        w,
        "<p id=\"{}\"><a href=\"{file}\"><img src=\"{file}\" alt=\"{}\"/></a></p>",
        anchor(file),
        esc(alt)
    );
}

fn claims(w: &mut String, r: &Report) {
    let _ = writeln!(
        w,
        "<h2 id=\"claims\">Paper says / we get</h2>\n<p>The paper's qualitative claims (docs/model.md section 7), checked \
         against this run. A verdict is computed from the numbers in the row; \"partly\" means some of the statement \
         holds in our consistent model and some does not.</p>\n<table id=\"claims-table\">\n<tr><th>claim</th><th>figures</th>\
         <th>paper says</th><th>we get</th><th>verdict</th></tr>"
    );
    for c in &r.claims {
        let v = serde_json::to_value(c.verdict)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default();
        let _ = writeln!(
            w,
            "<tr id=\"claim-{id}\" class=\"{v}\"><td class=\"t\">({id})</td><td class=\"t\">{}</td><td class=\"t\">{}</td>\
             <td class=\"t\">{}</td><td class=\"t\">{}</td></tr>",
            esc(c.figures),
            esc(c.paper),
            esc(&c.we_get),
            c.verdict.text(),
            id = c.id
        );
    }
    let _ = writeln!(w, "</table>");
}

fn study1(w: &mut String, r: &Report) {
    let th = &r.thresholds;
    let _ = writeln!(w, "<h2>1. Rollover threshold vs fill (Figs 6 and 9)</h2>");
    img(
        w,
        FILES[0],
        "rollover threshold vs fill for T1-T5, three methods",
    );
    let _ = writeln!(
        w,
        "<p>Quasi-static roll-plane model of the tractor tank-semitrailer (docs/model.md section 3, Newton solve traced with \
         the trailer roll as path parameter): threshold = largest a_y up to the point where axles 2 and 3 have both \
         lifted. <em>ordinary</em>: the same liquid mass rigid at its static centroid; <em>quasi-static</em>: centroid of \
         the tilted free surface; <em>improved</em>: amplified by C_H, C_V, F_H, F_V (eqs 16-22). Same numbers as \
         <code>tanker threshold --json</code>. With the paper's soft trailer stiffnesses the trailer rolls a lot at the \
         threshold: {} of {} table entries have a roll angle above 0.2 rad there (small-angle terms no longer hold); \
         the improved method's lateral-shift cap (a/b) b_cg is active in {} entries.</p>",
        th.large_roll_entries, th.entries, th.capped_entries
    );
    let _ = write!(
        w,
        "<table id=\"thresholds\">\n<tr><th>method</th><th>tank</th>"
    );
    for (k, f) in th.fills.iter().enumerate() {
        let _ = write!(w, "<th>{f:.1} ({:.2})</th>", th.height_fills[k]);
    }
    let _ = writeln!(w, "</tr>");
    for m in Method::ALL {
        for t in TankPreset::ALL {
            let _ = write!(
                w,
                "<tr><td class=\"t\">{}</td><td class=\"t\">{}</td>",
                m.name(),
                t.name()
            );
            for (k, v) in th.get(m, t).iter().enumerate() {
                let _ = write!(
                    w,
                    "<td id=\"thr-{}-{}-{k}\">{}</td>",
                    m.name(),
                    t.name(),
                    f3(*v)
                );
            }
            let _ = writeln!(w, "</tr>");
        }
    }
    let _ = writeln!(
        w,
        "</table>\n<p>Columns: volume fill (height fill); thresholds in g.</p>"
    );
    let ty = &r.thresholds_typical;
    let _ = writeln!(
        w,
        "<h3 id=\"study1-typical\">1b. The <code>typical</code> preset (docs/model.md section 8.10)</h3>\n\
         <p>The same table on the <code>typical</code> tractor-semitrailer (published class data composed by a rule \
         fixed before any threshold was computed; petrol, 745 kg/m<sup>3</sup>): <code>tanker threshold --preset \
         typical --json</code>. Beside it the tilt-table range of real tank vehicles, {TILT_LOW:.2}-{TILT_HIGH:.2} g \
         (0.40 g is Canada's minimum): full tank, {} (T1) to {} g (T5) with the improved method, below the range; \
         not tuned toward it (docs/model.md 8.10 says why). {} of {} entries have a roll angle above 0.2 rad.</p>",
        f3(ty.get(Method::Improved, TankPreset::T1)[10]),
        f3(ty.get(Method::Improved, TankPreset::T5)[10]),
        ty.large_roll_entries,
        ty.entries
    );
    let _ = write!(
        w,
        "<table id=\"thresholds-typical\">\n<tr><th>method</th><th>tank</th>"
    );
    for (k, f) in ty.fills.iter().enumerate() {
        let _ = write!(w, "<th>{f:.1} ({:.2})</th>", ty.height_fills[k]);
    }
    let _ = writeln!(w, "<th>tilt table [g]</th></tr>");
    for m in Method::ALL {
        for t in TankPreset::ALL {
            let _ = write!(
                w,
                "<tr><td class=\"t\">{}</td><td class=\"t\">{}</td>",
                m.name(),
                t.name()
            );
            for (k, v) in ty.get(m, t).iter().enumerate() {
                let _ = write!(
                    w,
                    "<td id=\"thr-typical-{}-{}-{k}\">{}</td>",
                    m.name(),
                    t.name(),
                    f3(*v)
                );
            }
            let _ = writeln!(w, "<td>{TILT_LOW:.2}-{TILT_HIGH:.2}</td></tr>");
        }
    }
    let _ = writeln!(w, "</table>");
}

/// The tilt-table range of real tank vehicles [g] (shared/spec/MODEL.md section 12).
const TILT_LOW: f64 = 0.35;
const TILT_HIGH: f64 = 0.45;

fn study2(w: &mut String, r: &Report) {
    let a = &r.amplification;
    let _ = writeln!(w, "<h2>2. Amplification coefficients (Fig 8)</h2>");
    img(
        w,
        FILES[1],
        "amplification coefficients vs fill for T1 and T5",
    );
    let below: Vec<String> = a
        .minima
        .iter()
        .filter(|m| m.2 < 1.0)
        .map(|(t, c, v, d, ay)| format!("{t} {c} {v:.3} (D {d:.2}, a_y {ay:.2} g)"))
        .collect();
    let _ = writeln!(
        w,
        "<p>The poly22 fits of docs/model.md section 3 (reconstructed digits), evaluated with fill and a_y clamped to the \
         fitted box D 0.4-0.8, a_y 0.1-0.4 g, and tapered linearly to 1 from D 0.8 to 1 (a full tank cannot slosh); the \
         grey line is 1. <strong>Note:</strong> several C_V and F_V values come out below 1 as printed, which a \
         max/estimate ratio should not; we keep them as printed. Smallest value inside the fitted box, where below 1: \
         {}.</p>",
        esc(&below.join("; "))
    );
    let _ = writeln!(w, "<table id=\"amplification-minima\">\n<tr><th>tank</th><th>coefficient</th><th>min in box</th><th>at D</th><th>at a_y [g]</th></tr>");
    for (t, c, v, d, ay) in &a.minima {
        let _ =
            writeln!(w, "<tr><td class=\"t\">{t}</td><td class=\"t\">{c}</td><td id=\"amp-min-{t}-{c}\">{}</td><td>{d:.2}</td><td>{ay:.2}</td></tr>", f3(*v));
    }
    let _ = writeln!(w, "</table>");
}

/// Index of the pendulum-sweep point at height fill 0.6 (the table's fill).
fn table_point(r: &Report) -> usize {
    let pts = &r
        .pendulum
        .curve(TankPreset::T1, PendulumSource::Paper)
        .points;
    (0..pts.len())
        .min_by(|&i, &j| {
            (pts[i].height_fill - 0.6)
                .abs()
                .total_cmp(&(pts[j].height_fill - 0.6).abs())
        })
        .unwrap_or(0)
}

fn study3(w: &mut String, r: &Report) {
    let _ = writeln!(w, "<h2>3. Trammel-pendulum parameters (Figs 23-24)</h2>");
    img(
        w,
        FILES[2],
        "b_p/b and m_p/m vs fill for T1-T5, paper and modal",
    );
    let k = table_point(r);
    let d = r
        .pendulum
        .curve(TankPreset::T1, PendulumSource::Paper)
        .points[k]
        .height_fill;
    let _ = writeln!(
        w,
        "<p>b_p/b and m_p/m of the equivalent trammel pendulum: <em>paper</em> = eq (39) with the repaired digits \
         (fitted on D 0.4-0.9, a/b 1-2; extrapolated outside), <em>modal</em> = first antisymmetric mode of 2-D linear \
         potential sloshing (finite elements), m_p = its participating mass. Tank length 5.3 m, water. The table gives \
         the values at fill height {d:.2}; <code>tanker pendulum --tank T --fill V --source S --json</code> with the \
         volume fill V of the row prints the same numbers.</p>"
    );
    let _ = writeln!(
        w,
        "<table id=\"pendulum\">\n<tr><th>tank</th><th>source</th><th>volume fill</th><th>b_p/b</th><th>m_p/m</th>\
         <th>b_p [m]</th><th>a_p [m]</th><th>m_p [kg]</th><th>h_f [m]</th><th>f [Hz]</th></tr>"
    );
    for t in TankPreset::ALL {
        for s in PendulumSource::ALL {
            let p = &r.pendulum.curve(t, s).points[k];
            let id = format!("pend-{}-{}", s.name(), t.name());
            let _ = writeln!(
                w,
                "<tr id=\"{id}\" data-volume-fill=\"{}\"><td class=\"t\">{}</td><td class=\"t\">{}</td><td>{}</td>\
                 <td id=\"{id}-bp_b\">{}</td><td id=\"{id}-mp_m\">{}</td><td id=\"{id}-b_p\">{}</td><td id=\"{id}-a_p\">{}</td>\
                 <td id=\"{id}-m_p\">{:.1}</td><td id=\"{id}-h_f\">{}</td><td id=\"{id}-f\">{}</td></tr>",
                p.volume_fill,
                t.name(),
                s.name(),
                f4(p.volume_fill),
                f4(p.bp_b),
                f4(p.mp_m),
                f4(p.b_p),
                f4(p.a_p),
                p.pendulum_mass,
                f4(p.h_f),
                f4(p.frequency_hz)
            );
        }
    }
    let _ = writeln!(w, "</table>");
    let dev = |f: fn(&crate::studies::PendulumPoint) -> f64| {
        let mut m = 0.0f64;
        for t in TankPreset::ALL {
            let (a, b) = (
                &r.pendulum.curve(t, PendulumSource::Paper).points,
                &r.pendulum.curve(t, PendulumSource::Modal).points,
            );
            for (x, y) in a.iter().zip(b) {
                if (0.4..=0.9 + 1e-9).contains(&x.height_fill) {
                    m = m.max((f(x) - f(y)).abs());
                }
            }
        }
        m
    };
    let _ = writeln!(
        w,
        "<p>Inside the fitted box (D 0.4-0.9) the paper's fit and the FE modes differ by at most {:.3} in b_p/b and \
         {:.3} in m_p/m.</p>",
        dev(|p| p.bp_b),
        dev(|p| p.mp_m)
    );
}

fn study4(w: &mut String, r: &Report) {
    let _ = writeln!(w, "<h2>4. Slosh natural frequency (Fig 21)</h2>");
    img(w, FILES[3], "slosh natural frequency vs fill for T1-T5");
    let mut parts = Vec::new();
    for t in TankPreset::ALL {
        let pts = &r.pendulum.curve(t, PendulumSource::Modal).points;
        let (lo, hi) = (
            pts.first().map(|p| p.frequency_hz).unwrap_or(f64::NAN),
            pts.last().map(|p| p.frequency_hz).unwrap_or(f64::NAN),
        );
        parts.push(format!("{} {lo:.3}-{hi:.3} Hz", t.name()));
    }
    let _ = writeln!(
        w,
        "<p>Linear natural frequency omega / 2 pi with omega^2 = g b_p / a_p^2 (eq 30). It rises with fill and falls \
         with a/b (the wider free surface). Modal, fill height {:.2} to {:.2}: {}.</p>",
        r.pendulum.curve(TankPreset::T1, PendulumSource::Modal).points.first().map(|p| p.height_fill).unwrap_or(f64::NAN),
        r.pendulum.curve(TankPreset::T1, PendulumSource::Modal).points.last().map(|p| p.height_fill).unwrap_or(f64::NAN),
        esc(&parts.join(", "))
    );
}

fn study5(w: &mut String, r: &Report) {
    let f = &r.free_pendulum;
    let _ = writeln!(w, "<h2>5. Free trammel pendulum (Figs 18-20)</h2>");
    img(
        w,
        FILES[4],
        "free pendulum angle vs time for three release angles",
    );
    let _ = writeln!(
        w,
        "<p>Tank mode, {} at fill height {:.1}, a_y = 0, no damping, released from rest (eq 24). Period / linear \
         period: {} (it {} with the release angle on this elliptic path, a_p / b_p = a / b). The \
         energy of eq (24) is conserved to the integrator tolerance (table).</p>",
        f.tank,
        f.height_fill,
        f.runs.iter().map(|r| format!("{:.3} at {:.0} deg", r.period / r.linear_period, r.release_deg)).collect::<Vec<_>>().join(", "),
        f.runs.windows(2).map(|p| if p[1].period > p[0].period { "grows" } else { "falls" }).collect::<Vec<_>>().join(", then ")
    );
    let _ = writeln!(
        w,
        "<table id=\"free-pendulum\">\n<tr><th>release [deg]</th><th>period [s]</th><th>linear period [s]</th><th>ratio</th><th>max energy error</th></tr>"
    );
    for run in &f.runs {
        let _ = writeln!(
            w,
            "<tr><td>{:.0}</td><td id=\"free-{:.0}-period\">{}</td><td>{}</td><td>{}</td><td>{:.1e}</td></tr>",
            run.release_deg,
            run.release_deg,
            f4(run.period),
            f4(run.linear_period),
            f3(run.period / run.linear_period),
            run.energy_drift
        );
    }
    let _ = writeln!(w, "</table>");
}

fn study6(w: &mut String, r: &Report) {
    let f = &r.forced_slosh;
    let _ = writeln!(w, "<h2>6. Forced slosh (Figs 25-27, eq 40)</h2>");
    img(
        w,
        FILES[5],
        "lateral and vertical slosh force and torque vs time",
    );
    let _ = writeln!(
        w,
        "<p>{} at fill height {:.1}, tank not rolling, a_y = 0.2 g sin(0.4 t), {:.0} s from rest. The forcing (0.064 \
         Hz) is far below the slosh frequency ({:.3} Hz), so the liquid follows quasi-statically with the free \
         oscillation started at t = 0 superposed (no damping). F_Z is shown as F_Z + m g (m g = {:.0} N). Peaks:</p>",
        f.tank, f.height_fill, f.sloshing.duration, f.slosh_frequency_hz, f.weight
    );
    let _ = writeln!(
        w,
        "<table id=\"forced\">\n<tr><th></th><th>sloshing</th><th>rigid liquid</th><th>ratio</th></tr>\n\
         <tr><td class=\"t\">peak |F_Y| [N]</td><td>{:.0}</td><td>{:.0}</td><td>{:.3}</td></tr>\n\
         <tr><td class=\"t\">peak |F_Z + m g| [N]</td><td>{:.0}</td><td>{:.0}</td><td></td></tr>\n\
         <tr><td class=\"t\">peak |M| about the lowest point [N m]</td><td>{:.0}</td><td>{:.0}</td><td>{:.3}</td></tr>\n</table>",
        f.peak_lateral[0],
        f.peak_lateral[1],
        f.peak_lateral[0] / f.peak_lateral[1],
        f.peak_vertical[0],
        f.peak_vertical[1],
        f.peak_moment[0],
        f.peak_moment[1],
        f.peak_moment[0] / f.peak_moment[1]
    );
}

fn study7(w: &mut String, r: &Report) {
    let v = &r.vehicle;
    let _ = writeln!(w, "<h2>7. Circular test and serpentine (Figs 31-32)</h2>");
    img(
        w,
        FILES[6],
        "circular test: slip angle, yaw rate, roll rate, roll angle, pendulum angle and rate",
    );
    img(
        w,
        FILES[7],
        "serpentine: slip angle, yaw rate, roll rate, roll angle, pendulum angle and rate",
    );
    let _ = writeln!(
        w,
        "<p>Single-unit tank truck (Table 3), {:.0} m/s, steer input {} rad with steering ratio {:.0} (road-wheel angle \
         {:.4} rad), fill height {:.1}, water, no slosh damping, paper pendulum source. The ordinary truck carries the \
         same liquid rigidly at its static centroid in the T3 tank. Steady values are means over the last {:.0} s; \
         settling = last time |phi - phi_ss| exceeds {:.0}% of phi_ss. Our roll angles are several times smaller than \
         the paper's (errata 7).</p>",
        v.speed,
        v.steer,
        v.steering_ratio,
        v.steer / v.steering_ratio,
        v.height_fill,
        STEADY_WINDOW,
        100.0 * SETTLE_BAND
    );
    let mut runs: Vec<(String, Option<f64>)> = Vec::new();
    let mut labels = vec!["ordinary"];
    labels.extend(FIGURE_TANKS.iter().map(|t| t.name()));
    for l in labels {
        let run = v.run(l);
        runs.push((format!("{l} circle"), run.circle.invalid_from));
        runs.push((format!("{l} serpentine"), run.serpentine.invalid_from));
    }
    validity_sentence(w, "study7-validity", &runs);
    let _ = writeln!(
        w,
        "<table id=\"vehicle\">\n<tr><th>vehicle</th><th>steady roll [rad]</th><th>circle max roll [rad]</th><th>overshoot</th>\
         <th>settling [s]</th><th>steady yaw rate [rad/s]</th><th>steady slip [rad]</th><th>circle peak |LTR|</th>\
         <th>serpentine peak roll [rad]</th><th>serpentine peak |LTR|</th></tr>"
    );
    let mut labels = vec!["ordinary"];
    labels.extend(FIGURE_TANKS.iter().map(|t| t.name()));
    for l in labels {
        let run = v.run(l);
        let (c, s) = (&run.circle, &run.serpentine);
        let _ = writeln!(
            w,
            "<tr><td class=\"t\">{l}</td><td id=\"veh-{l}-steady\">{}</td><td>{}</td><td>{:.0}%</td><td>{:.1}</td><td>{:.5}</td>\
             <td>{:.5}</td><td>{}</td><td id=\"veh-{l}-serp\">{}</td><td>{}</td></tr>",
            f4(c.steady_roll),
            f4(c.max_roll),
            100.0 * (c.max_roll - c.steady_roll) / c.steady_roll,
            c.settling_time,
            c.steady_yaw_rate,
            c.steady_sideslip,
            f3(c.peak_ltr),
            f4(s.peak_roll),
            f3(s.peak_ltr)
        );
    }
    let _ = writeln!(w, "</table>");
}

fn study8(w: &mut String, r: &Report) {
    let d = &r.decline;
    let _ = writeln!(w, "<h2>8. Rate of decline (Fig 33, eq 47)</h2>");
    img(w, FILES[8], "rate of decline vs fill for T1-T5");
    let _ = writeln!(
        w,
        "<p>(phi_o - phi_t) / phi_o with phi_o the roll of the ordinary truck (same tank, liquid rigid) and phi_t that \
         of the tank truck, same maneuvers as study 7 at every fill height 0.2-0.9. <strong>Sign:</strong> negative \
         means the tank truck rolls more than the ordinary one. The closed-form linear steady state agrees with the \
         simulated steady circle to {:.1e} in the rate.</p>",
        d.tanks
            .iter()
            .flat_map(|(_, p)| p.iter())
            .map(|p| ((p.linear_ordinary - p.linear_tank) / p.linear_ordinary - p.circle_rate).abs())
            .fold(0.0f64, f64::max)
    );
    let fills: Vec<f64> = d
        .points(TankPreset::T1)
        .iter()
        .map(|p| p.height_fill)
        .collect();
    let _ = write!(w, "<table id=\"decline\">\n<tr><th>tank</th><th>from</th>");
    for f in &fills {
        let _ = write!(w, "<th>{f:.1}</th>");
    }
    let _ = writeln!(w, "</tr>");
    for t in TankPreset::ALL {
        for (name, circle) in [("circle", true), ("serpentine", false)] {
            let _ = write!(
                w,
                "<tr><td class=\"t\">{}</td><td class=\"t\">{name}</td>",
                t.name()
            );
            for (k, p) in d.points(t).iter().enumerate() {
                let v = if circle {
                    p.circle_rate
                } else {
                    p.serpentine_rate
                };
                let _ = write!(w, "<td id=\"dec-{name}-{}-{k}\">{}</td>", t.name(), f3(v));
            }
            let _ = writeln!(w, "</tr>");
        }
    }
    let _ = writeln!(w, "</table>");
}

fn study9(w: &mut String, r: &Report) {
    let ro = &r.rollover;
    let _ = writeln!(
        w,
        "<h2>9. Dynamic rollover thresholds (docs/model.md section 9)</h2>"
    );
    img(w, FILES[9], "dynamic rollover threshold vs lane-change steer frequency, sloshing and rigid, three fills");
    let _ = writeln!(
        w,
        "<p id=\"study9-typical\">The same map on the <code>typical</code> preset's single unit (docs/model.md 8.10; \
         <code>tanker rollover --preset typical</code>, same grid, water):</p>"
    );
    img(
        w,
        &format!("typical/{}", super::figures::ROLLOVER_FILES[0]),
        "typical preset: dynamic rollover threshold vs lane-change steer frequency",
    );
    img(
        w,
        &format!("typical/{}", super::figures::ROLLOVER_FILES[1]),
        "typical preset: dynamic and static rollover thresholds vs fill",
    );
    img(
        w,
        FILES[10],
        "dynamic and static rollover thresholds vs fill",
    );
    let _ = writeln!(
        w,
        "<p>Beyond the paper: the single-unit truck ({}, {} m/s, steering ratio {}) in an open-loop {} (one sine period \
         of the steering wheel at frequency f, then 3 s straight). The dynamic threshold is the peak |a_y| up to the \
         first wheel lift at the smallest steer amplitude that lifts a wheel (bisection to 1e-4); the static one is \
         the steady turn with LTR = 1 of the same truck and cargo. Fills are volume fractions; the paper's slosh is \
         undamped. <strong>Reading the plots:</strong> the shaded band above 1 g is beyond the tyre-road friction \
         of any road (the model's tyres are linear and never saturate, so a threshold there says only that this \
         truck does not roll over before it would slide); an open circle marks a threshold reached after the \
         model had left its range of validity (docs/limits.md: roll, pendulum or tyre slip past its limit before \
         the lift), to be read as an estimate only. Same numbers as <code>tanker rollover --tank {} --fills 0.1:0.9:0.1 --frequencies 0.1:1.5:0.1 \
         --liquid sloshing,rigid --speed {}</code>.</p>",
        ro.tank, ro.speed, ro.steering_ratio, ro.maneuver, ro.tank, ro.speed
    );
    let _ = writeln!(
        w,
        "<table id=\"rollover\">\n<tr><th>fill</th><th>slosh f [Hz]</th><th>static sloshing [g]</th><th>static rigid [g]</th>\
         <th>lane change at slosh f: sloshing [g]</th><th>rigid [g]</th><th>worst sloshing [g] (at Hz)</th>\
         <th>worst rigid [g] (at Hz)</th></tr>"
    );
    let (fills, _) = crate::studies::rollover_grid();
    for (k, &fill) in fills.iter().enumerate() {
        let Some(any) = ro.rows.iter().find(|x| x.fill == fill) else {
            continue;
        };
        // The swept frequency nearest the slosh frequency.
        let fs = any.slosh_frequency;
        let near = ro
            .rows
            .iter()
            .map(|x| x.frequency)
            .min_by(|a, b| (a - fs).abs().total_cmp(&(b - fs).abs()))
            .unwrap_or(fs);
        let g = |liquid: &str, f: f64| {
            ro.row(fill, f, liquid)
                .and_then(|x| x.threshold_g)
                .map_or("-".into(), f3)
        };
        let st = |liquid: &str| {
            ro.row(fill, near, liquid)
                .and_then(|x| x.static_threshold_g)
                .map_or("-".into(), f3)
        };
        let worst = |liquid: &str| {
            ro.worst(fill, liquid)
                .map_or("-".into(), |(t, f)| format!("{} ({f:.1})", f3(t)))
        };
        let _ = writeln!(
            w,
            "<tr><td>{fill:.1}</td><td>{fs:.3}</td><td id=\"ro-static-s-{k}\">{}</td><td id=\"ro-static-r-{k}\">{}</td>\
             <td id=\"ro-near-s-{k}\">{} ({near:.1} Hz)</td><td id=\"ro-near-r-{k}\">{}</td><td id=\"ro-worst-s-{k}\">{}</td>\
             <td id=\"ro-worst-r-{k}\">{}</td></tr>",
            st("sloshing"),
            st("rigid"),
            g("sloshing", near),
            g("rigid", near),
            worst("sloshing"),
            worst("rigid")
        );
    }
    let _ = writeln!(w, "</table>");
}

/// The sentence under a time-series figure that says where its curves were cut: each run's first
/// time outside the model's range of validity (docs/limits.md), or that every run stayed inside.
fn validity_sentence(w: &mut String, id: &str, runs: &[(String, Option<f64>)]) {
    let cut: Vec<String> = runs
        .iter()
        .filter_map(|(name, t)| t.map(|t| format!("{name} at {t:.2} s")))
        .collect();
    let text = if cut.is_empty() {
        "Every run stays inside the model's range of validity (docs/limits.md): no curve is cut."
            .to_string()
    } else {
        format!(
            "Curves end (open circle, \"{}\") where a run leaves the model's range of validity \
             (output valid false, docs/limits.md), since the numbers past it are not physical: {}. \
             The peaks in the table below are over the whole run.",
            super::figures::CUT_LABEL,
            cut.join(", ")
        )
    };
    let _ = writeln!(w, "<p id=\"{id}\">{text}</p>");
}

fn study10(w: &mut String, r: &Report) {
    let a = &r.articulated;
    let _ = writeln!(
        w,
        "<h2>10. The tractor tank-semitrailer in a lane change (docs/model.md section 8)</h2>"
    );
    img(
        w,
        FILES[11],
        "tractor tank-semitrailer lane change: semitrailer roll, axle LTRs, lateral accelerations",
    );
    let _ = writeln!(
        w,
        "<p>Beyond the paper: the articulated model of section 8 (paper preset, tank {}, every compartment at the same \
         volume fill, water, no slosh damping) in an open-loop single-sine lane change of the steering wheel at {} Hz, \
         amplitude {} rad with ratio {:.0}, at {:.1} m/s (88 km/h), sloshing against the same load rigid. Peaks over \
         every 1 ms output point; rearward amplification = peak |a_y| of the semitrailer / peak |a_y| of the tractor. \
         Same numbers as <code>tanker simulate --vehicle tractor-semitrailer --maneuver lane-change --steer {} \
         --steering-ratio {:.0} --speed {} --fill F --liquid L --duration {} --dt {}</code>.</p>",
        a.tank,
        a.frequency,
        a.steer,
        a.steering_ratio,
        a.speed,
        a.steer,
        a.steering_ratio,
        a.speed,
        crate::studies::ARTICULATED_DURATION,
        crate::studies::ARTICULATED_DT
    );
    let runs: Vec<(String, Option<f64>)> = crate::studies::ARTICULATED_FILLS
        .iter()
        .flat_map(|&fill| {
            ["sloshing", "rigid"].map(|liquid| {
                (
                    format!("fill {fill:.1} {liquid}"),
                    a.run(fill, liquid).invalid_from,
                )
            })
        })
        .collect();
    validity_sentence(w, "study10-validity", &runs);
    let _ = writeln!(
        w,
        "<table id=\"articulated\">\n<tr><th>fill</th><th>cargo</th><th>peak semitrailer roll [rad]</th>\
         <th>peak |LTR_1|</th><th>peak |LTR_2|</th><th>peak |LTR_3|</th><th>peak tractor |a_y| [g]</th>\
         <th>peak semitrailer |a_y| [g]</th><th>rearward amplification</th><th>wheel lift</th></tr>"
    );
    for (k, &fill) in crate::studies::ARTICULATED_FILLS.iter().enumerate() {
        for liquid in ["sloshing", "rigid"] {
            let run = a.run(fill, liquid);
            let c = &liquid[..1];
            let _ = writeln!(
                w,
                "<tr><td>{fill:.1}</td><td class=\"t\">{liquid}</td><td id=\"art-roll-{c}-{k}\">{}</td>\
                 <td id=\"art-ltr1-{c}-{k}\">{}</td><td id=\"art-ltr2-{c}-{k}\">{}</td><td id=\"art-ltr3-{c}-{k}\">{}</td>\
                 <td>{}</td><td>{}</td><td id=\"art-ra-{c}-{k}\">{}</td><td>{}</td></tr>",
                f4(run.peak_trailer_roll),
                f3(run.peak_ltr[0]),
                f3(run.peak_ltr[1]),
                f3(run.peak_ltr[2]),
                f3(run.peak_tractor_ay / tanker_slosh::G),
                f3(run.peak_trailer_ay / tanker_slosh::G),
                f3(run.rearward_amplification),
                if run.wheel_lift { "yes" } else { "no" }
            );
        }
    }
    let _ = writeln!(w, "</table>");
}

fn study11(w: &mut String, r: &Report) {
    let b = &r.braking;
    let _ = writeln!(
        w,
        "<h2>11. Braking: longitudinal slosh in the load element (docs/model.md section 13)</h2>"
    );
    img(
        w,
        FILES[12],
        "braking step: peak longitudinal force over the rigid load's against fill, with baffles",
    );
    let _ = writeln!(
        w,
        "<p>Beyond the paper: the load element (<code>LiquidLoad.fmu</code>, <code>tanker load</code>) with          <code>longitudinal_slosh</code>, tank {} of {} m, water, load mode full, no damping, from rest under a braking          step f_x = -{} g held for {} surge periods at {} s steps. Each bay between solid baffles carries one surge          spring-mass from the modal solver's first longitudinal mode. The rigid load's force is m |f_x|; the          closed form of an undamped spring-mass stepped from rest is peak / rigid = 1 + m_x / m (m_x the bays' surge          masses together). Same numbers as <code>tanker load --load-mode full --longitudinal-slosh --baffles B</code>          on a constant braking motion.</p>",
        b.tank,
        b.tank_length,
        b.braking_g,
        crate::studies::BRAKING_PERIODS,
        b.dt
    );
    let _ = writeln!(
        w,
        "<table id=\"braking\">\n<tr><th>fill</th><th>baffles</th><th>surge frequency [Hz]</th><th>m_x / m</th>\
         <th>rigid force [kN]</th><th>peak force_x [kN]</th><th>peak / rigid</th><th>1 + m_x / m</th>\
         <th>peak surge [m]</th><th>valid until [s]</th></tr>"
    );
    for (i, &fill) in crate::studies::BRAKING_FILLS.iter().enumerate() {
        for &n in &crate::studies::BRAKING_BAFFLES {
            let x = b.row(fill, n);
            let _ = writeln!(
                w,
                "<tr><td>{fill:.2}</td><td>{n}</td><td id=\"brk-freq-{i}-{n}\">{}</td><td>{}</td><td>{:.2}</td>\
                 <td id=\"brk-peak-{i}-{n}\">{:.2}</td><td id=\"brk-ratio-{i}-{n}\">{}</td>\
                 <td id=\"brk-closed-{i}-{n}\">{}</td><td>{}</td><td id=\"brk-valid-{i}-{n}\">{}</td></tr>",
                f4(x.surge_frequency),
                f4(x.surge_mass_fraction),
                x.rigid_force / 1e3,
                x.peak_force / 1e3,
                f4(x.peak_over_rigid),
                f4(x.closed_form),
                f3(x.peak_surge_displacement),
                x.invalid_time.map_or_else(|| "throughout".to_string(), f3)
            );
        }
    }
    let _ = writeln!(w, "</table>");
    let _ = writeln!(
        w,
        "<p>The surge displacement is that of the equivalent mass: at these decelerations it reaches a sizeable          part of the bay's length, the free surface's end-wall rise exceeds what a linear mode describes, and the          liquid may reach the shell's top. The element says so: its output <code>valid</code> turns false when a          bay's surge mass, read as the pendulum of length g / omega_x^2 it stands for, passes 0.5 rad (docs/limits.md).          Undamped under a 0.3 g step that angle swings to 2 x 0.3 = 0.6 rad, so every row leaves the range of          validity (the last column: at cos(omega_x t) = -2/3, before the peak at omega_x t = pi). The peak ratios          are therefore those of the linear model carried past its range, a reading of the trend and not a          number for a real tank; docs/liquid_load.md says where they stop holding.</p>"
    );
}

/// Short id parts of study 12's cells: tyres (l, m) and cargo (s, r).
pub fn tip_id(tyres: &str, liquid: &str) -> String {
    format!(
        "{}-{}",
        if tyres == "linear" { "l" } else { "m" },
        &liquid[..1]
    )
}

/// The validity cell of a run through the lift.
fn lift_validity_text(v: Option<crate::studies::LiftValidity>) -> String {
    v.map_or_else(
        || "inside its range up to the end or the roll-over".to_string(),
        |v| format!("left at {:.2} s: {}", v.time, v.reason),
    )
}

fn study13(w: &mut String, r: &Report) {
    use crate::studies::TILT_FILLS;
    let t = &r.tilt;
    let _ = writeln!(
        w,
        "<h2>13. The tilt table (docs/model.md section 11.3)</h2>"
    );
    img(
        w,
        FILES[15],
        "tilt table: tan(tilt angle) over fill against the steady-turn threshold and T/(2h)",
    );
    let _ = writeln!(
        w,
        "<p>Beyond the paper: the tilt-table test of SAE J2180, ISO 16333 and UN ECE R111 (tank \
         vehicles). The paper's truck, tank {}, stands on a plane tilted at {} deg/s with unilateral contact \
         (the wheel-lift model of study 12), the liquid settling with slosh damping ratio {}, until all wheels of one side \
         have lifted; tan(angle) is the lateral acceleration in g that the table stands for quasi-statically. Beside it the \
         same truck's steady-turn threshold of section 9 (vehicle mode, the default speed) and the rigid vehicle's \
         T / (2 h) from the centre of gravity at rest. Same numbers as <code>tanker tilt --fill F --liquid L --json</code>; \
         the figure is <code>tanker tilt --plot</code>'s.</p>",
        t.tank, t.rate_deg_s, t.slosh_damping_ratio
    );
    let _ = writeln!(
        w,
        "<table id=\"tilt\">\n<tr><th>fill</th><th>cargo</th><th>tilt angle [deg]</th><th>tan(tilt)</th>\
         <th>steady turn [g]</th><th>tan / steady</th><th>T/(2h)</th><th>left the model's range</th></tr>"
    );
    let (mut invalid, mut above, mut below) = (0, 0, 0);
    for (i, &fill) in TILT_FILLS.iter().enumerate() {
        for liquid in ["sloshing", "rigid"] {
            let x = t.row(fill, liquid);
            invalid += usize::from(x.invalid_at_deg.is_some());
            above += usize::from(x.tan_tilt > x.steady_turn_g);
            below += usize::from(x.tan_tilt < x.rigid_t_over_2h);
            let id = format!("{}-{i}", &liquid[..1]);
            let _ = writeln!(
                w,
                "<tr><td>{fill:.1}</td><td>{liquid}</td><td id=\"tilt-angle-{id}\">{:.3}</td>\
                 <td id=\"tilt-tan-{id}\">{}</td><td id=\"tilt-steady-{id}\">{}</td><td>{}</td>\
                 <td id=\"tilt-rigid-{id}\">{}</td><td id=\"tilt-valid-{id}\">{}</td></tr>",
                x.angle_deg,
                f4(x.tan_tilt),
                f4(x.steady_turn_g),
                f4(x.tan_tilt / x.steady_turn_g),
                f4(x.rigid_t_over_2h),
                match (x.invalid_at_deg, x.invalid_reason) {
                    (Some(a), Some(why)) => format!("at {a:.2} deg: {why}"),
                    _ => "no".to_string(),
                }
            );
        }
    }
    let _ = writeln!(w, "</table>");
    let n = 2 * TILT_FILLS.len();
    let _ = writeln!(
        w,
        "<p id=\"tilt-summary\">The table reads above the steady-turn threshold in {above} of {n} rows and below \
         T / (2 h) in {below} of {n}: on the table the lateral component is g sin(angle) and the normal one g cos(angle), \
         in the turn a_y and g, the same ratio but not the same loads; the soft suspension and, with sloshing cargo, \
         the liquid's shift take the rest of T / (2 h). {invalid} of {n} ramps leave the wheel-lift model's range \
         before the lift (the last column: the paper's soft suspension rolls past 0.15 rad, the pendulum past 0.5 rad); \
         their angles are the model carried past its range, marked with open circles in the figure.</p>"
    );
    let _ = writeln!(
        w,
        "<p>The paper's tractor-semitrailer (study 10's vehicle, tank {}, every compartment at the fill) has no          wheel-lift model; its tilt table goes through section 3's quasi-static roll-plane model: on the plane tilted by th          its equations are section 3's steady turn at a_y = tan(th) with every roll stiffness divided by cos(th), and the          angle is the fixed point th = atan(A(th)) of that threshold A (axles 2 and 3 both lifted, or an earlier peak;          docs/model.md 11.3). The sloshing cargo is section 3's quasi-static method, the rigid one its ordinary truck.          Section 3's model is linear in the roll angles: these angles are its quasi-static answer, not the exact          trigonometry of the single unit's table above. Same numbers as <code>tanker tilt --vehicle tractor-semitrailer          --fill F --liquid L --json</code>.</p>",
        t.tank
    );
    let _ = writeln!(
        w,
        "<table id=\"tilt-semi\">\n<tr><th>fill</th><th>cargo</th><th>tilt angle [deg]</th><th>tan(tilt)</th>\
         <th>section 3 [g]</th><th>tan / section 3</th><th>first lift: axle at [deg]</th><th>lifted at the roll-over</th>\
         <th>warnings</th></tr>"
    );
    let (mut above, mut warned, mut lo, mut hi) = (0, 0, f64::INFINITY, 0.0_f64);
    for (i, &fill) in TILT_FILLS.iter().enumerate() {
        for liquid in ["sloshing", "rigid"] {
            let x = t.semitrailer_row(fill, liquid);
            let ratio = x.tan_tilt / x.section3_g;
            above += usize::from(ratio > 1.0);
            warned += usize::from(!x.warnings.is_empty());
            (lo, hi) = (lo.min(ratio), hi.max(ratio));
            let id = format!("{}-{i}", &liquid[..1]);
            let first = match (x.first_lift_axle, x.first_lift_angle_deg) {
                (Some(a), Some(th)) => format!("{a} at {th:.3}"),
                _ => "none".to_string(),
            };
            let lifted: Vec<String> = x.lifted.iter().map(|a| a.to_string()).collect();
            let _ = writeln!(
                w,
                "<tr><td>{fill:.1}</td><td>{liquid}</td><td id=\"tilt-semi-angle-{id}\">{:.3}</td>\
                 <td id=\"tilt-semi-tan-{id}\">{}</td><td id=\"tilt-semi-steady-{id}\">{}</td><td>{}</td>\
                 <td id=\"tilt-semi-first-{id}\">{first}</td><td>{}</td><td id=\"tilt-semi-warn-{id}\">{}</td></tr>",
                x.angle_deg,
                f4(x.tan_tilt),
                f4(x.section3_g),
                f4(ratio),
                lifted.join(", "),
                if x.warnings.is_empty() {
                    "none".to_string()
                } else {
                    x.warnings.join("; ")
                }
            );
        }
    }
    let _ = writeln!(w, "</table>");
    let _ = writeln!(
        w,
        "<p id=\"tilt-semi-summary\">The tractor-semitrailer's table reads above section 3's steady turn in {above} of {n} \
         rows, by {:.1}-{:.1}%: on the table every stiffness counts 1 / cos(th) times. {warned} of {n} rows carry a \
         warning (a trailer roll above 0.2 rad at the roll-over, where section 3's small-angle terms no longer hold): \
         estimates, not verdicts.</p>",
        100.0 * (lo - 1.0),
        100.0 * (hi - 1.0)
    );
}

fn study12(w: &mut String, r: &Report) {
    use crate::studies::{TIP_FACTORS, TIP_FILLS, TIP_MAX_FACTOR, TIP_PLOTTED};
    let t = &r.tip;
    let _ = writeln!(
        w,
        "<h2>12. Tip or land: through the wheel lift (docs/model.md section 11)</h2>"
    );
    let _ = writeln!(
        w,
        "<p>Beyond the paper, and for the <strong>single unit only</strong>: the tractor tank-semitrailer has no model \
         through the lift yet (docs/model.md 11.2), so study 10's vehicle is not in this study. Every model of studies \
         1-11 stops being physical at the first wheel lift; this one goes on. The wheel-lift model (<code>LiftModel</code>, \
         docs/model.md 11.2, MODEL.md's form (b), the rigid-contact hybrid) has contact <code>{}</code>: once one side's \
         load reaches zero the whole unit pivots about its outer tyres, and a landing is a plastic impact. Two tyre models: \
         <code>linear</code> (section 5's C alpha per axle: no friction limit) and <code>magic_formula</code> (the 315/80 \
         R22.5 truck tyre of Pacejka's book, docs/model.md 11.1, road friction {} = the data's dry road, {} tyre(s) a side \
         in front and {} behind): tyres that saturate, with a friction limit. The manoeuvre is study 9's lane change (one \
         sine period of the steering wheel at {} Hz, then 3 s straight), tank {}, {} m/s, steering ratio {}, the paper's \
         undamped slosh, fills by volume. For each tyre model, cargo and fill the first-lift steer is this model's own \
         (the smallest steering-wheel amplitude that lifts a wheel, bisected to 1e-4 from section 9's first-lift steer of \
         section 5's model: <code>tanker rollover --criterion first-lift --contact unilateral --tyres T</code>), and the \
         lane change is run at 1.0, 1.1, 1.2 and 1.3 times it. End state: <em>tipped</em> (the centre of gravity has \
         passed the outer contact line), else <em>slid</em> (an axle reached its friction limit), else \
         <em>recovered</em>. Peak roll: the largest |phi + psi| (the body against the road); lift: the largest height of \
         the lifted side (both axles lift together), each up to the end or the roll-over; the a_y column is the peak \
         |a_y| up to the first lift. Each run is <code>tanker simulate --contact unilateral --tyres T --maneuver \
         lane-change --frequency {} --steer A --steering-ratio {} --fill F --liquid L --duration 5</code>.</p>",
        t.contact,
        t.road_friction,
        t.tyres_per_side[0],
        t.tyres_per_side[1],
        t.frequency,
        t.tank,
        t.speed,
        t.steering_ratio,
        t.frequency,
        t.steering_ratio
    );
    let _ = writeln!(
        w,
        "<table id=\"tip\">\n<tr><th>tyres</th><th>cargo</th><th>fill</th><th>section 9 first-lift steer [rad]</th>\
         <th>first-lift steer here [rad]</th><th>x</th><th>steer [rad]</th><th>end state</th><th>peak roll [deg]</th>\
         <th>largest lift [m]</th><th>lifts / landings</th><th>impact loss [kJ]</th><th>peak |a_y| to the lift [g]</th>\
         <th>slid</th><th>validity</th></tr>"
    );
    for c in &t.cases {
        let i = TIP_FILLS
            .iter()
            .position(|f| *f == c.volume_fill)
            .unwrap_or(0);
        let id = tip_id(c.tyres, c.liquid);
        for (k, run) in c.runs.iter().enumerate() {
            let head = if k == 0 {
                format!(
                    "<td class=\"t\" rowspan=\"{n}\">{}</td><td class=\"t\" rowspan=\"{n}\">{}</td><td rowspan=\"{n}\">{:.1}</td>\
                     <td rowspan=\"{n}\" id=\"tip-s9-{id}-{i}\">{}</td><td rowspan=\"{n}\" id=\"tip-fl-{id}-{i}\">{}</td>",
                    c.tyres.replace('_', " "),
                    c.liquid,
                    c.volume_fill,
                    f4(c.section9_steer),
                    f4(c.first_lift_steer),
                    n = c.runs.len()
                )
            } else {
                String::new()
            };
            let _ = writeln!(
                w,
                "<tr>{head}<td>{:.1}</td><td id=\"tip-steer-{id}-{i}-{k}\">{}</td><td class=\"t\" id=\"tip-end-{id}-{i}-{k}\">{}</td>\
                 <td id=\"tip-roll-{id}-{i}-{k}\">{:.2}</td><td id=\"tip-lift-{id}-{i}-{k}\">{}</td>\
                 <td id=\"tip-lands-{id}-{i}-{k}\">{} / {}</td><td id=\"tip-loss-{id}-{i}-{k}\">{:.2}</td>\
                 <td id=\"tip-g-{id}-{i}-{k}\">{}</td><td id=\"tip-slid-{id}-{i}-{k}\">{}</td><td class=\"t\" id=\"tip-valid-{id}-{i}-{k}\">{}</td></tr>",
                run.factor,
                f4(run.steer),
                run.end_state.name(),
                run.peak_roll_deg,
                f3(run.max_lift_height),
                run.lifts,
                run.landings,
                run.impact_energy_loss / 1e3,
                if run.lift_time.is_some() {
                    f3(run.lift_g)
                } else {
                    format!("{} (no lift)", f3(run.lift_g))
                },
                if run.slid { "yes" } else { "no" },
                esc(&lift_validity_text(run.validity_lost))
            );
        }
    }
    let _ = writeln!(w, "</table>");
    // What the table shows, counted from it.
    let count = |tyres: &str, liquid: &str, state: &str| {
        t.cases
            .iter()
            .filter(|c| c.tyres == tyres && c.liquid == liquid)
            .flat_map(|c| &c.runs)
            .filter(|x| x.end_state.name() == state)
            .count()
    };
    let per = TIP_FILLS.len() * TIP_FACTORS.len();
    let mut summary = Vec::new();
    for tyres in ["linear", "magic_formula"] {
        for liquid in ["sloshing", "rigid"] {
            summary.push(format!(
                "{} tyres, {liquid}: {} of {per} tipped, {} slid, {} recovered",
                tyres.replace('_', " "),
                count(tyres, liquid, "tipped"),
                count(tyres, liquid, "slid"),
                count(tyres, liquid, "recovered")
            ));
        }
    }
    let _ = writeln!(w, "<p id=\"tip-summary\">{}.</p>", summary.join("; "));
    // Validity: where the model leaves its range, by reason, and how many before the first lift.
    let runs: Vec<&crate::studies::TipRun> = t.cases.iter().flat_map(|c| &c.runs).collect();
    let mut reasons: Vec<(&str, usize, usize)> = Vec::new();
    for x in &runs {
        if let Some(v) = x.validity_lost {
            let before = x.lift_time.is_none_or(|l| v.time < l);
            match reasons.iter_mut().find(|e| e.0 == v.reason) {
                Some(e) => {
                    e.1 += 1;
                    e.2 += usize::from(before);
                }
                None => reasons.push((v.reason, 1, usize::from(before))),
            }
        }
    }
    let lost: usize = reasons.iter().map(|e| e.1).sum();
    // The linear tyres' slip limit: how many of their runs pass it, by when at the latest.
    let slip: Vec<f64> = t
        .cases
        .iter()
        .filter(|c| c.tyres == "linear")
        .flat_map(|c| &c.runs)
        .filter_map(|x| x.validity_lost)
        .filter(|v| v.reason.contains("slip angle"))
        .map(|v| v.time)
        .collect();
    let slip = if slip.is_empty() {
        String::new()
    } else {
        format!(
            "{} linear-tyre runs pass the linear tyre's slip limit, all by {:.2} s: of the two tyre models the Magic \
             Formula rows are the ones to read.",
            slip.len(),
            slip.iter().copied().fold(0.0, f64::max)
        )
    };
    let list: Vec<String> = reasons
        .iter()
        .map(|(why, n, before)| {
            format!("{n} because {why} ({before} of them before the first lift)")
        })
        .collect();
    let _ = writeln!(
        w,
        "<p id=\"tip-validity\"><strong>Validity.</strong> {lost} of the {} runs leave the model's range of validity \
         (docs/limits.md; the roll-over itself not counted) before their end or roll-over: {}. Past that time the \
         end state is the model's carried beyond its range: read it as an estimate, not a verdict. {slip}</p>",
        runs.len(),
        esc(&list.join("; "))
    );
    img(
        w,
        FILES[13],
        "roll angle, lift height per axle and LTR against time for a tip and a recovery",
    );
    let shown: Vec<String> = TIP_PLOTTED
        .iter()
        .map(|&(tyres, liquid, fill, factor)| {
            let run = t.case(tyres, liquid, fill).run(factor);
            format!(
                "{} (steer {} rad: {}, peak roll {:.1} deg, largest lift {} m; validity: {})",
                super::figures::tip_run_label(tyres, liquid, fill, factor),
                f4(run.steer),
                run.end_state.name(),
                run.peak_roll_deg,
                f3(run.max_lift_height),
                lift_validity_text(run.validity_lost)
            )
        })
        .collect();
    let _ = writeln!(
        w,
        "<p id=\"tip-plotted\">The figure shows two runs of the table, the same fill and amplitude factor with the two \
         cargoes: left {}; right {}. Rows: the roll of the body against the road (phi + psi), of the suspension (phi) \
         and of the unit about its outer tyres (psi); the lift height per axle with the two-inch line (50.8 mm, NHTSA); \
         the load-transfer ratio, unclipped (+-1 while a side is lifted). A tipped run ends at the roll-over. \
         An open circle (\"{}\") marks where a run leaves the model's range of validity: its curves go on past \
         it, as the model's estimate.</p>",
        esc(&shown[0]),
        esc(&shown[1]),
        super::figures::TIP_LOST_LABEL
    );
    // The map.
    let (fills, freqs) = crate::studies::tip_map_grid();
    let (all_fills, all_freqs) = crate::studies::rollover_grid();
    img(
        w,
        FILES[14],
        "tip steer over the first-lift steer against lane-change frequency, slid cells marked",
    );
    let _ = writeln!(
        w,
        "<p>Study 9's map redrawn through the lift: contact {}, {} tyres (road friction {}). Each cell is the smallest \
         steering-wheel amplitude that rolls the truck over (<code>tanker rollover --criterion tip --contact unilateral \
         --tyres magic-formula --fill F --frequency f --liquid L</code>: from section 9's first-lift steer, grown by 1.25 \
         until it tips, up to {} times, then bisected to 1e-4). <strong>Slides</strong> marks the cells where no amplitude \
         up to {} times the first-lift steer tips the truck and an axle reached its friction limit: the truck slides \
         instead of tipping. The plot gives the tip steer over section 9's first-lift steer (crosses: the slid cells, at \
         the largest amplitude tried). The threshold is a steer, not a g: during a tip the ground point's a_y is not the \
         centre of gravity's (the falling body drags the contact inwards, docs/model.md 11.3), so the peak |a_y| up to \
         the roll-over is no lateral-acceleration threshold. <strong>A coarser grid than study 9's:</strong> volume \
         fills {} and frequencies {} Hz ({} of study 9's {} cells per cargo), because each cell's search takes {} to {} \
         runs of the wheel-lift model, whose Magic Formula loads are solved by Newton's method at every evaluation: \
         in this run the map's {} cells took {:.1} s on {} thread(s), so study 9's {} cells would add about {:.0} s \
         to the report.</p>",
        t.contact,
        t.map_tyres.replace('_', " "),
        t.road_friction,
        TIP_MAX_FACTOR,
        TIP_MAX_FACTOR,
        fills.iter().map(|f| format!("{f:.1}")).collect::<Vec<_>>().join(", "),
        freqs.iter().map(|f| format!("{f:.1}")).collect::<Vec<_>>().join(", "),
        fills.len() * freqs.len(),
        all_fills.len() * all_freqs.len(),
        t.map.iter().map(|c| c.runs).min().unwrap_or(0),
        t.map.iter().map(|c| c.runs).max().unwrap_or(0),
        t.map.len(),
        t.map_seconds,
        t.map_threads,
        2 * all_fills.len() * all_freqs.len(),
        t.map_seconds * (2 * all_fills.len() * all_freqs.len()) as f64 / t.map.len().max(1) as f64
    );
    let _ = write!(w, "<table id=\"tip-map\">\n<tr><th>fill</th><th>cargo</th>");
    for f in &freqs {
        let _ = write!(w, "<th>{f:.1} Hz</th>");
    }
    let _ = writeln!(w, "</tr>");
    for (i, &fill) in fills.iter().enumerate() {
        for liquid in ["sloshing", "rigid"] {
            let _ = write!(w, "<tr><td>{fill:.1}</td><td class=\"t\">{liquid}</td>");
            for (j, &f) in freqs.iter().enumerate() {
                let text = t.cell(fill, f, liquid).map_or("-".to_string(), |c| {
                    let v = match c.tip_steer {
                        Some(a) => f3(a),
                        None if c.end_state.name() == "slid" => "slides".to_string(),
                        None => format!("no tip ({})", c.end_state.name()),
                    };
                    if c.validity_lost.is_some() {
                        format!("{v} *")
                    } else {
                        v
                    }
                });
                let _ = write!(w, "<td id=\"tipmap-{}-{i}-{j}\">{text}</td>", &liquid[..1]);
            }
            let _ = writeln!(w, "</tr>");
        }
    }
    let _ = writeln!(w, "</table>");
    let mut counts = Vec::new();
    for liquid in ["sloshing", "rigid"] {
        let cells: Vec<&crate::studies::TipMapCell> =
            t.map.iter().filter(|c| c.liquid == liquid).collect();
        let slid = cells.iter().filter(|c| c.tip_steer.is_none()).count();
        let bad = cells.iter().filter(|c| c.validity_lost.is_some()).count();
        counts.push(format!(
            "{liquid}: {slid} of {} cells slide instead of tipping, {bad} cells' reported runs leave the model's range \
             before the tip or the end",
            cells.len()
        ));
    }
    let _ = writeln!(
        w,
        "<p id=\"tip-map-summary\">Tip steer in rad of steering wheel; * marks a cell whose reported run (the critical one, \
         or the largest amplitude's) left the model's range of validity (docs/limits.md) before the tip or its end, an \
         estimate only. {}.</p>",
        counts.join("; ")
    );
}

fn errata(w: &mut String) {
    let _ = writeln!(
        w,
        "<h2 id=\"errata\">Errata: where the model departs from the printed paper</h2>\n<p>From docs/model.md section 6 (the \
         paper's text copy also lost every digit 8, most minus signs and several table cells; docs/model.md is the \
         authoritative reading). Equation numbers are the paper's.</p>\n<ol>"
    );
    for e in ERRATA {
        let _ = writeln!(w, "<li>{}</li>", esc(e));
    }
    let _ = writeln!(w, "</ol>");
}
