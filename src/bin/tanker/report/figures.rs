//! The figures of the report, drawn from the study data of `crate::studies`.

use std::path::Path;

use crate::studies::{Report, Trace, COEFFICIENTS, FIGURE_TANKS};
use tanker_slosh::quasi_static::Method;
use tanker_slosh::{PendulumSource, TankPreset};

use super::plot::{figure, Line, Panel, EXTRA_COLORS, ORDINARY_COLOR, TANK_COLORS};

/// File names of the figures, in study order.
pub const FILES: [&str; 16] = [
    "1_thresholds.svg",
    "2_amplification.svg",
    "3_pendulum_parameters.svg",
    "4_slosh_frequency.svg",
    "5_free_pendulum.svg",
    "6_forced_slosh.svg",
    "7_circle.svg",
    "7_serpentine.svg",
    "8_rate_of_decline.svg",
    ROLLOVER_FILES[0],
    ROLLOVER_FILES[1],
    "10_articulated_lane_change.svg",
    "11_braking.svg",
    "12_tip_or_land.svg",
    "12_tip_map.svg",
    "13_tilt_table.svg",
];

fn tank_color(name: &str) -> plotters::style::RGBColor {
    TankPreset::ALL
        .iter()
        .position(|t| t.name() == name)
        .map(|i| TANK_COLORS[i])
        .unwrap_or(ORDINARY_COLOR)
}

/// Draws every figure into `dir`.
pub fn draw_all(r: &Report, dir: &Path) -> Result<(), String> {
    thresholds(r, &dir.join(FILES[0]))?;
    amplification(r, &dir.join(FILES[1]))?;
    pendulum(r, &dir.join(FILES[2]))?;
    frequency(r, &dir.join(FILES[3]))?;
    free_pendulum(r, &dir.join(FILES[4]))?;
    forced(r, &dir.join(FILES[5]))?;
    vehicle(r, &dir.join(FILES[6]), true)?;
    vehicle(r, &dir.join(FILES[7]), false)?;
    decline(r, &dir.join(FILES[8]))?;
    rollover_figures(&r.rollover.rows, dir)?;
    let typical = dir.join("typical");
    std::fs::create_dir_all(&typical).map_err(|e| format!("{}: {e}", typical.display()))?;
    rollover_figures(&r.rollover_typical.rows, &typical)?;
    articulated(r, &dir.join(FILES[11]))?;
    braking(r, &dir.join(FILES[12]))?;
    tip_or_land(r, &dir.join(FILES[13]))?;
    tip_map(r, &dir.join(FILES[14]))?;
    tilt_table(r, &dir.join(FILES[15]))
}

/// The label of a run of study 12's table.
pub fn tip_run_label(
    tyres: tanker_slosh::tyre::Tyres,
    liquid: tanker_slosh::LiquidModel,
    fill: f64,
    factor: f64,
) -> String {
    format!(
        "{} tyres, {} cargo, fill {fill:.1}, {factor:.1} x first-lift steer",
        tyres.name().replace('_', " "),
        liquid.name()
    )
}

/// The legend entry of the point where a run through the lift leaves the model's range.
pub const TIP_LOST_LABEL: &str = "validity lost (curve goes on)";

/// Study 12: the two runs of [`crate::studies::TIP_PLOTTED`] (a tip and a recovery), side by
/// side: roll, lift height per axle and LTR against time.
fn tip_or_land(r: &Report, path: &Path) -> Result<(), String> {
    let runs: Vec<(String, &crate::studies::TipRun)> = crate::studies::TIP_PLOTTED
        .iter()
        .map(|&(tyres, liquid, fill, factor)| {
            let run = r.tip.case(tyres, liquid, fill).run(factor);
            (
                format!(
                    "{} {fill:.1} x{factor:.1}, {}: ",
                    liquid.name(),
                    run.end_state.name()
                ),
                run,
            )
        })
        .collect();
    let times: Vec<Vec<f64>> = runs
        .iter()
        .map(|(_, run)| run.samples.iter().map(|o| o.time).collect())
        .collect();
    // Where a run leaves the model's range (docs/limits.md) its curves go on, marked there.
    let mut columns: Vec<_> = runs
        .iter()
        .zip(&times)
        .map(|((label, run), t)| {
            let [roll, lift, ltr] = crate::lift::run_panels(t, &run.samples, label);
            let lost = run
                .validity_lost
                .and_then(|v| run.samples.iter().find(|o| o.time == v.time));
            match lost {
                Some(o) => [
                    roll.marks(
                        vec![(o.time, (o.roll_angle + o.unit_roll).to_degrees())],
                        TIP_LOST_LABEL,
                    ),
                    lift.marks(vec![(o.time, o.lift_height[0])], TIP_LOST_LABEL),
                    ltr.marks(vec![(o.time, o.load_transfer_ratio)], TIP_LOST_LABEL),
                ],
                None => [roll, lift, ltr],
            }
            .into_iter()
        })
        .collect();
    // Row-major: roll, lift and LTR of the two runs side by side.
    let mut panels = Vec::new();
    for _ in 0..3 {
        for c in &mut columns {
            panels.extend(c.next());
        }
    }
    let t = &r.tip;
    let title = format!(
        "12. Tip or land: lane change {} Hz at {} m/s, {}, contact {}, {} tyres (section 11)",
        t.frequency,
        t.speed,
        t.tank,
        t.contact,
        crate::studies::TIP_PLOTTED[0].0.name().replace('_', " ")
    );
    figure(path, &title, (3, 2), (620, 300), &panels)
}

/// Study 12's map: the tip steer over section 9's first-lift steer against the lane change's
/// frequency, one line per fill, a panel per cargo; crosses where no steer up to
/// [`crate::studies::TIP_MAX_FACTOR`] times the first-lift steer tips the truck (it slides),
/// open circles where the critical run left the model's range before the tip.
fn tip_map(r: &Report, path: &Path) -> Result<(), String> {
    let t = &r.tip;
    let (fills, freqs) = crate::studies::tip_map_grid();
    let mut data = Vec::new();
    for liquid in ["sloshing", "rigid"] {
        let mut owned = Vec::new();
        let (mut slid, mut bad) = (Vec::new(), Vec::new());
        for (k, &fill) in fills.iter().enumerate() {
            let (mut x, mut y) = (Vec::new(), Vec::new());
            for &f in &freqs {
                let Some(c) = t.cell(fill, f, liquid) else {
                    continue;
                };
                match c.tip_steer {
                    Some(a) => {
                        let ratio = a / c.first_lift_steer;
                        x.push(f);
                        y.push(ratio);
                        if c.validity_lost.is_some() {
                            bad.push((f, ratio));
                        }
                    }
                    None => slid.push((f, c.largest_steer / c.first_lift_steer)),
                }
            }
            owned.push((
                format!("volume fill {fill:.1}"),
                x,
                y,
                TANK_COLORS[k % TANK_COLORS.len()],
            ));
        }
        data.push((liquid, owned, slid, bad));
    }
    let panels: Vec<Panel> = data
        .iter()
        .map(|(liquid, owned, slid, bad)| {
            let mut p = Panel::new(
                format!("{liquid} cargo"),
                "lane-change steer frequency [Hz]",
                "tip steer / first-lift steer (section 9)",
            )
            .reference(1.0);
            for (label, x, y, color) in owned {
                p = p.line(Line::new(label.clone(), x, y.clone(), *color));
            }
            if !slid.is_empty() {
                p = p.crosses(
                    slid.clone(),
                    format!("slides: no tip up to {} x", crate::studies::TIP_MAX_FACTOR),
                );
            }
            if !bad.is_empty() {
                p = p.marks(bad.clone(), "validity lost before the tip");
            }
            p
        })
        .collect();
    let title = format!(
        "12. Tip threshold of the lane change, {} tyres (road friction {}), contact {}, {} at {} m/s",
        t.map_tyres.replace('_', " "),
        t.road_friction,
        t.contact,
        t.tank,
        t.speed
    );
    figure(path, &title, (1, 2), (620, 460), &panels)
}

/// Study 13: the tilt table against the steady-turn threshold over fill (the panel of `tanker
/// tilt --plot`).
fn tilt_table(r: &Report, path: &Path) -> Result<(), String> {
    use tanker_slosh::LiquidModel;
    let t = &r.tilt;
    let fills = crate::studies::TILT_FILLS;
    let series: Vec<crate::lift::TiltSeries> = [LiquidModel::Sloshing, LiquidModel::Rigid]
        .into_iter()
        .map(|liquid| {
            let rows: Vec<_> = fills.iter().map(|&f| t.row(f, liquid.name())).collect();
            crate::lift::TiltSeries {
                liquid,
                tan: rows.iter().map(|x| x.tan_tilt).collect(),
                steady: rows.iter().map(|x| x.steady_turn_g).collect(),
                rigid: rows.iter().map(|x| x.rigid_t_over_2h).collect(),
                invalid: rows.iter().map(|x| x.invalid_at_deg.is_some()).collect(),
            }
        })
        .collect();
    let title = format!(
        "13. Tilt table at {} deg/s, tank {}, slosh damping {} (section 11.3)",
        t.rate_deg_s, t.tank, t.slosh_damping_ratio
    );
    let panel = crate::lift::tilt_panel(
        "tilt table against the steady-turn threshold",
        &fills,
        &series,
    );
    figure(path, &title, (1, 1), (800, 480), &[panel])
}

/// Study 11: peak/rigid longitudinal force of the braking step against fill, one colour per
/// number of baffles, the closed form 1 + m_x / m dashed; and the surge frequency.
fn braking(r: &Report, path: &Path) -> Result<(), String> {
    let b = &r.braking;
    let fills = crate::studies::BRAKING_FILLS;
    let mut ratio = Panel::new(
        "peak force_x / rigid m |f_x|",
        "fill (volume fraction)",
        "peak / rigid",
    )
    .reference(1.0);
    let mut freq = Panel::new(
        "surge frequency of one bay",
        "fill (volume fraction)",
        "f_x [Hz]",
    );
    for (k, &n) in crate::studies::BRAKING_BAFFLES.iter().enumerate() {
        let of = |f: fn(&crate::studies::BrakingRow) -> f64| -> Vec<f64> {
            fills.iter().map(|&x| f(b.row(x, n))).collect()
        };
        let label = if n == 0 {
            "unbaffled".to_string()
        } else {
            format!("{n} baffle{}", if n > 1 { "s" } else { "" })
        };
        ratio = ratio
            .line(Line::new(
                label.clone(),
                &fills,
                of(|r| r.peak_over_rigid),
                TANK_COLORS[k],
            ))
            .line(
                Line::new(
                    format!("{label}: 1 + m_x/m"),
                    &fills,
                    of(|r| r.closed_form),
                    TANK_COLORS[k],
                )
                .dashed(),
            );
        freq = freq.line(Line::new(
            label,
            &fills,
            of(|r| r.surge_frequency),
            TANK_COLORS[k],
        ));
    }
    let title = format!(
        "11. Braking step {} g, tank {} {} m, longitudinal slosh (section 13)",
        b.braking_g, b.tank, b.tank_length
    );
    figure(path, &title, (2, 1), (560, 340), &[ratio, freq])
}

/// Study 10: trailer roll, the three axle LTRs and both units' lateral accelerations in the
/// articulated lane change; one colour per fill, sloshing solid, rigid dashed.
fn articulated(r: &Report, path: &Path) -> Result<(), String> {
    let a = &r.articulated;
    let chans: [(&str, &str, &str); 6] = [
        ("roll_angle", "semitrailer roll", "th_s3 [rad]"),
        (
            "lateral_acceleration",
            "tractor lateral acceleration",
            "a_y [m/s2]",
        ),
        ("load_transfer_ratio_1", "LTR steer axle", "LTR_1"),
        ("load_transfer_ratio_2", "LTR drive axles", "LTR_2"),
        ("load_transfer_ratio_3", "LTR semitrailer axles", "LTR_3"),
        (
            "trailer_lateral_acceleration",
            "semitrailer lateral acceleration",
            "a_y [m/s2]",
        ),
    ];
    let panels: Vec<Panel> = chans
        .iter()
        .map(|&(ch, title, ylabel)| {
            let mut p = Panel::new(title, "time [s]", ylabel);
            let mut ends = Vec::new();
            for (k, &fill) in crate::studies::ARTICULATED_FILLS.iter().enumerate() {
                for liquid in ["sloshing", "rigid"] {
                    let run = a.run(fill, liquid);
                    let n = valid_samples(&run.time, run.invalid_from);
                    let y = run.channel(ch);
                    if n < run.time.len() {
                        ends.push((run.time[n - 1], y[n - 1]));
                    }
                    let line = Line::new(
                        format!("volume fill {fill:.1} {liquid}"),
                        &run.time[..n],
                        y[..n].to_vec(),
                        EXTRA_COLORS[k],
                    );
                    p = p.line(if liquid == "rigid" {
                        line.dashed()
                    } else {
                        line
                    });
                }
            }
            with_ends(p, ends)
        })
        .collect();
    let title = format!(
        "10. Tractor tank-semitrailer, lane change {} Hz, steer {} rad / ratio {:.0} at {:.0} km/h, {}, fills by volume (section 8)",
        a.frequency,
        a.steer,
        a.steering_ratio,
        a.speed * 3.6,
        a.tank
    );
    figure(path, &title, (3, 2), (560, 300), &panels)
}

fn thresholds(r: &Report, path: &Path) -> Result<(), String> {
    let th = &r.thresholds;
    let panels: Vec<Panel> = Method::ALL
        .iter()
        .map(|&m| {
            let mut p = Panel::new(
                format!("{} (Figs 6, 9)", m.name()),
                "fill (volume fraction)",
                "rollover threshold [g]",
            );
            for t in TankPreset::ALL {
                p = p.line(Line::new(
                    t.name(),
                    &th.fills,
                    th.get(m, t).to_vec(),
                    tank_color(t.name()),
                ));
            }
            p
        })
        .collect();
    figure(
        path,
        "1. Rollover threshold of the tractor tank-semitrailer vs fill",
        (1, 3),
        (460, 400),
        &panels,
    )
}

fn amplification(r: &Report, path: &Path) -> Result<(), String> {
    let a = &r.amplification;
    let panels: Vec<Panel> = COEFFICIENTS
        .iter()
        .map(|&c| {
            let mut p = Panel::new(
                format!("{c} (Fig 8; T1 solid, T5 dashed)"),
                "fill height fraction D",
                c,
            )
            .reference(1.0);
            for (tank, name, j, v) in &a.curves {
                if *name != c {
                    continue;
                }
                let l = Line::new(
                    format!("{tank}, a_y {:.2} g", a.accelerations[*j]),
                    &a.height_fills,
                    v.clone(),
                    EXTRA_COLORS[*j],
                );
                p = p.line(if *tank == "T5" { l.dashed() } else { l });
            }
            p
        })
        .collect();
    figure(path, "2. Amplification coefficients (clamped to D 0.4-0.8, a_y 0.1-0.4 g; taper to 1 above D 0.8)", (2, 2), (520, 380), &panels)
}

fn pendulum(r: &Report, path: &Path) -> Result<(), String> {
    let mut fills = Vec::new();
    for t in TankPreset::ALL {
        fills.push(
            r.pendulum
                .curve(t, PendulumSource::Paper)
                .points
                .iter()
                .map(|p| p.height_fill)
                .collect::<Vec<f64>>(),
        );
    }
    let mut panels = Vec::new();
    for (title, ylabel, get) in [
        (
            "b_p / b (Fig 23)",
            "b_p / b",
            (|p: &crate::studies::PendulumPoint| p.bp_b) as fn(&_) -> f64,
        ),
        ("m_p / m (Fig 24)", "m_p / m", |p| p.mp_m),
    ] {
        let mut panel = Panel::new(
            format!("{title}; paper eq 39 solid, modal FE dashed"),
            "fill height fraction D",
            ylabel,
        );
        for (i, t) in TankPreset::ALL.iter().enumerate() {
            for src in PendulumSource::ALL {
                let c = r.pendulum.curve(*t, src);
                let l = Line::new(
                    format!("{} {}", t.name(), src.name()),
                    &fills[i],
                    c.points.iter().map(get).collect(),
                    TANK_COLORS[i],
                );
                panel = panel.line(if src == PendulumSource::Modal {
                    l.dashed()
                } else {
                    l
                });
            }
        }
        panels.push(panel);
    }
    figure(
        path,
        "3. Trammel-pendulum parameters vs fill (eq 39 fitted on D 0.4-0.9)",
        (1, 2),
        (560, 440),
        &panels,
    )
}

fn frequency(r: &Report, path: &Path) -> Result<(), String> {
    let fills: Vec<f64> = r
        .pendulum
        .curve(TankPreset::T1, PendulumSource::Paper)
        .points
        .iter()
        .map(|p| p.height_fill)
        .collect();
    let mut panel = Panel::new(
        "slosh natural frequency (Fig 21); paper solid, modal dashed",
        "fill height fraction D",
        "frequency [Hz]",
    );
    for (i, t) in TankPreset::ALL.iter().enumerate() {
        for src in PendulumSource::ALL {
            let c = r.pendulum.curve(*t, src);
            let l = Line::new(
                format!("{} {}", t.name(), src.name()),
                &fills,
                c.points.iter().map(|p| p.frequency_hz).collect(),
                TANK_COLORS[i],
            );
            panel = panel.line(if src == PendulumSource::Modal {
                l.dashed()
            } else {
                l
            });
        }
    }
    figure(
        path,
        "4. Linear slosh frequency vs fill",
        (1, 1),
        (700, 460),
        &[panel],
    )
}

fn free_pendulum(r: &Report, path: &Path) -> Result<(), String> {
    let f = &r.free_pendulum;
    let panels: Vec<Panel> = f
        .runs
        .iter()
        .enumerate()
        .map(|(i, run)| {
            Panel::new(
                format!(
                    "released at {:.0} deg: period {:.3} s (linear {:.3} s)",
                    run.release_deg, run.period, run.linear_period
                ),
                "time [s]",
                "theta [deg]",
            )
            .line(Line::new(
                "",
                &run.theta_deg.x,
                run.theta_deg.y.clone(),
                EXTRA_COLORS[i],
            ))
        })
        .collect();
    figure(
        path,
        &format!(
            "5. Free trammel pendulum, {} at fill height {:.1}, no damping (Figs 18-20)",
            f.tank, f.height_fill
        ),
        (3, 1),
        (900, 230),
        &panels,
    )
}

fn forced(r: &Report, path: &Path) -> Result<(), String> {
    let f = &r.forced_slosh;
    let w = f.weight;
    let chans: [(&str, &str, f64, &str); 3] = [
        (
            "slosh_force",
            "lateral slosh force F_Y (Fig 25)",
            0.0,
            "F_Y [kN]",
        ),
        (
            "slosh_force_vertical",
            "vertical slosh force F_Z + m g (Fig 26)",
            w,
            "F_Z + m g [kN]",
        ),
        (
            "slosh_moment",
            "slosh torque about the tank's lowest point (Fig 27)",
            0.0,
            "M [kN m]",
        ),
    ];
    let panels: Vec<Panel> = chans
        .iter()
        .map(|&(ch, title, off, ylabel)| {
            let conv = |t: &Trace| {
                t.channel(ch)
                    .iter()
                    .map(|v| (v + off) / 1000.0)
                    .collect::<Vec<f64>>()
            };
            Panel::new(title, "time [s]", ylabel)
                .line(Line::new(
                    "sloshing (pendulum)",
                    &f.sloshing.time,
                    conv(&f.sloshing),
                    TANK_COLORS[2],
                ))
                .line(
                    Line::new(
                        "rigid liquid",
                        &f.rigid.time,
                        conv(&f.rigid),
                        ORDINARY_COLOR,
                    )
                    .dashed(),
                )
        })
        .collect();
    figure(
        path,
        &format!("6. Forced slosh, {} at fill height {:.1}, a_y = 0.2 g sin(0.4 t), tank not rolling (eq 40)", f.tank, f.height_fill),
        (3, 1),
        (900, 250),
        &panels,
    )
}

fn vehicle(r: &Report, path: &Path, circle: bool) -> Result<(), String> {
    let v = &r.vehicle;
    let chans: [(&str, &str, &str); 6] = [
        ("sideslip", "slip angle", "beta [rad]"),
        ("yaw_rate", "yaw rate", "r [rad/s]"),
        ("roll_rate", "roll rate", "phi' [rad/s]"),
        ("roll_angle", "roll angle", "phi [rad]"),
        ("pendulum_angle", "pendulum angle", "theta [rad]"),
        ("pendulum_rate", "pendulum rate", "theta' [rad/s]"),
    ];
    let mut labels: Vec<&str> = vec!["ordinary"];
    labels.extend(FIGURE_TANKS.iter().map(|t| t.name()));
    let panels: Vec<Panel> = chans
        .iter()
        .map(|&(ch, title, ylabel)| {
            let mut p = Panel::new(title, "time [s]", ylabel);
            let mut ends = Vec::new();
            for l in &labels {
                let run = v.run(l);
                let tr = if circle { &run.circle } else { &run.serpentine };
                if *l == "ordinary" && ch.starts_with("pendulum") {
                    continue;
                }
                let name = if *l == "ordinary" {
                    "ordinary (rigid cargo)".to_string()
                } else {
                    l.to_string()
                };
                let n = valid_samples(&tr.time, tr.invalid_from);
                let y = tr.channel(ch);
                if n < tr.time.len() {
                    ends.push((tr.time[n - 1], y[n - 1]));
                }
                let line = Line::new(name, &tr.time[..n], y[..n].to_vec(), tank_color(l));
                p = p.line(if *l == "ordinary" {
                    line.dashed()
                } else {
                    line
                });
            }
            with_ends(p, ends)
        })
        .collect();
    let title = if circle {
        format!(
            "7. Steady-state circular test: {:.0} m/s, steer {} rad / ratio {:.0}, fill height {:.1} (Fig 31)",
            v.speed, v.steer, v.steering_ratio, v.height_fill
        )
    } else {
        format!("7. Serpentine {} sin(0.4 t) rad / ratio {:.0} at {:.0} m/s, fill height {:.1} (Fig 32)", v.steer, v.steering_ratio, v.speed, v.height_fill)
    };
    figure(path, &title, (3, 2), (560, 300), &panels)
}

/// How many samples of a time series to draw: all of them while the run stayed inside the model's
/// range of validity, else up to and including the first sample at or after `invalid_from` (the
/// curve is cut there: past it the numbers are not physical, docs/limits.md).
fn valid_samples(time: &[f64], invalid_from: Option<f64>) -> usize {
    invalid_from
        .and_then(|t0| time.iter().position(|t| *t >= t0))
        .map_or(time.len(), |i| i + 1)
}

/// The legend entry of the curves' cut points.
pub const CUT_LABEL: &str = "validity lost: curve ends";

/// `p` with the points where its curves were cut marked (open circles, one legend entry).
fn with_ends<'a>(p: Panel<'a>, ends: Vec<(f64, f64)>) -> Panel<'a> {
    if ends.is_empty() {
        p
    } else {
        p.marks(ends, CUT_LABEL)
    }
}

fn decline(r: &Report, path: &Path) -> Result<(), String> {
    let d = &r.decline;
    let fills: Vec<f64> = d
        .points(TankPreset::T1)
        .iter()
        .map(|p| p.height_fill)
        .collect();
    let mut circ = Panel::new(
        "from the steady circle (mean roll, last 20 s)",
        "fill height fraction D",
        "(phi_o - phi_t) / phi_o",
    )
    .reference(0.0);
    let mut serp = Panel::new(
        "from the serpentine peak roll",
        "fill height fraction D",
        "(phi_o - phi_t) / phi_o",
    )
    .reference(0.0);
    for (i, t) in TankPreset::ALL.iter().enumerate() {
        let pts = d.points(*t);
        circ = circ.line(Line::new(
            t.name(),
            &fills,
            pts.iter().map(|p| p.circle_rate).collect(),
            TANK_COLORS[i],
        ));
        serp = serp.line(Line::new(
            t.name(),
            &fills,
            pts.iter().map(|p| p.serpentine_rate).collect(),
            TANK_COLORS[i],
        ));
    }
    figure(
        path,
        "8. Rate of decline (eq 47) vs fill, 20 m/s, steer 0.1 rad / ratio 20 (Fig 33)",
        (1, 2),
        (560, 420),
        &[circ, serp],
    )
}

/// File names of the dynamic rollover figures (`tanker rollover --plot`, study 9 of the report).
pub const ROLLOVER_FILES: [&str; 2] = ["9_rollover_frequency.svg", "9_rollover_fill.svg"];

/// A curve with its own data, before it is lent to a [`Line`].
struct OwnedLine {
    label: String,
    x: Vec<f64>,
    y: Vec<f64>,
    color: plotters::style::RGBColor,
    dashed: bool,
    /// Per point: the threshold was reached after the model left its range of validity.
    invalid: Vec<bool>,
}

/// Lateral accelerations above this are beyond any road's tyre friction (docs/limits.md, the
/// prescribed a_y's warning limit: 1 g); the linear tyres of the model do not saturate, so a
/// threshold there is no truck's.
const FRICTION_G: f64 = 1.0;
const FRICTION_LABEL: &str = "above 1 g: beyond tyre-road friction (linear tyres)";
const INVALID_LABEL: &str = "validity lost before the lift";

struct OwnedPanel {
    title: String,
    x_label: &'static str,
    y_label: &'static str,
    lines: Vec<OwnedLine>,
}

fn draw_owned(path: &Path, title: &str, owned: &[OwnedPanel]) -> Result<(), String> {
    let panels: Vec<Panel> = owned
        .iter()
        .map(|o| {
            let mut p = Panel::new(o.title.clone(), o.x_label, o.y_label)
                .shade_above(FRICTION_G, FRICTION_LABEL);
            let mut marks = Vec::new();
            for l in &o.lines {
                let line = Line::new(l.label.clone(), &l.x, l.y.clone(), l.color);
                p = p.line(if l.dashed { line.dashed() } else { line });
                for ((x, y), bad) in l.x.iter().zip(&l.y).zip(&l.invalid) {
                    if *bad {
                        marks.push((*x, *y));
                    }
                }
            }
            if !marks.is_empty() {
                p = p.marks(marks, INVALID_LABEL);
            }
            p
        })
        .collect();
    let cols = panels.len().clamp(1, 3);
    let rows = panels.len().div_ceil(cols).max(1);
    // One panel gets the room of two (the figure's title is as wide as three small panels).
    let size = if panels.len() == 1 {
        (900, 560)
    } else {
        (520, 420)
    };
    figure(path, title, (rows, cols), size, &panels)
}

/// The distinct values of `f` over `rows`, sorted.
fn distinct(rows: &[&crate::rollover::Row], f: impl Fn(&crate::rollover::Row) -> f64) -> Vec<f64> {
    let mut v: Vec<f64> = rows.iter().map(|r| f(r)).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// Dynamic threshold against steer frequency (sloshing solid, rigid dashed, three fills, the slosh
/// frequency of each fill marked) and dynamic against static thresholds over the fill (the
/// dynamic one at the worst swept frequency), one panel per tank and speed.
pub fn rollover_figures(rows: &[crate::rollover::Row], dir: &Path) -> Result<(), String> {
    use crate::rollover::Row;
    let ok: Vec<&Row> = rows.iter().filter(|r| r.status == "ok").collect();
    let mut groups: Vec<(&'static str, f64)> = Vec::new();
    for r in &ok {
        if !groups.iter().any(|g| g.0 == r.tank && g.1 == r.speed) {
            groups.push((r.tank, r.speed));
        }
    }
    let maneuver = ok.first().map_or("", |r| r.maneuver);
    let mut by_freq = Vec::new();
    let mut by_fill = Vec::new();
    for (tank, speed) in groups {
        let g: Vec<&Row> = ok
            .iter()
            .copied()
            .filter(|r| r.tank == tank && r.speed == speed)
            .collect();
        let fills = distinct(&g, |r| r.fill);
        // Three fills: the swept ones nearest 0.2, 0.5 and 0.8.
        let mut shown: Vec<f64> = [0.2, 0.5, 0.8]
            .iter()
            .map(|&t| {
                fills
                    .iter()
                    .copied()
                    .min_by(|a, b| (a - t).abs().total_cmp(&(b - t).abs()))
                    .unwrap_or(t)
            })
            .collect();
        shown.dedup();
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for r in &g {
            if let Some(t) = r.threshold_g {
                lo = lo.min(t);
                hi = hi.max(t);
            }
        }
        let mut lines = Vec::new();
        for (k, &fill) in shown.iter().enumerate() {
            let color = EXTRA_COLORS[k % 3];
            for (liquid, dashed) in [("sloshing", false), ("rigid", true)] {
                let mut pts: Vec<(f64, f64, bool)> = g
                    .iter()
                    .filter(|r| r.fill == fill && r.liquid == liquid)
                    .filter_map(|r| {
                        r.threshold_g
                            .map(|t| (r.frequency, t, r.valid == Some(false)))
                    })
                    .collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                if !pts.is_empty() {
                    lines.push(OwnedLine {
                        label: format!("volume fill {fill} {liquid}"),
                        x: pts.iter().map(|p| p.0).collect(),
                        y: pts.iter().map(|p| p.1).collect(),
                        color,
                        dashed,
                        invalid: pts.iter().map(|p| p.2).collect(),
                    });
                }
            }
            if let Some(f) = g
                .iter()
                .find(|r| r.fill == fill)
                .map(|r| r.slosh_frequency)
                .filter(|f| *f > 0.0)
            {
                lines.push(OwnedLine {
                    label: format!("slosh frequency {f:.2} Hz"),
                    x: vec![f, f],
                    y: vec![lo, hi],
                    color,
                    dashed: false,
                    invalid: vec![false; 2],
                });
            }
        }
        by_freq.push(OwnedPanel {
            title: format!("{tank} at {speed} m/s"),
            x_label: "steer frequency [Hz]",
            y_label: "dynamic rollover threshold [g]",
            lines,
        });
        // Over the fill: static (dashed) and the dynamic one at the worst swept frequency.
        let mut lines = Vec::new();
        for (liquid, color) in [("sloshing", TANK_COLORS[2]), ("rigid", ORDINARY_COLOR)] {
            let (mut xs, mut dy, mut st, mut bad) =
                (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            for &fill in &fills {
                let here: Vec<&&Row> = g
                    .iter()
                    .filter(|r| r.fill == fill && r.liquid == liquid)
                    .collect();
                // The worst swept frequency, and whether its run left validity before the lift.
                let worst = here
                    .iter()
                    .filter_map(|r| r.threshold_g.map(|t| (t, r.valid == Some(false))))
                    .fold((f64::INFINITY, false), |m, v| if v.0 < m.0 { v } else { m });
                if let (true, Some(s)) = (
                    worst.0.is_finite(),
                    here.first().and_then(|r| r.static_threshold_g),
                ) {
                    xs.push(fill);
                    dy.push(worst.0);
                    bad.push(worst.1);
                    st.push(s);
                }
            }
            if !xs.is_empty() {
                lines.push(OwnedLine {
                    label: format!("{liquid} static"),
                    x: xs.clone(),
                    y: st,
                    color,
                    dashed: true,
                    invalid: vec![false; xs.len()],
                });
                lines.push(OwnedLine {
                    label: format!("{liquid} dynamic (worst frequency)"),
                    x: xs,
                    y: dy,
                    color,
                    dashed: false,
                    invalid: bad,
                });
            }
        }
        by_fill.push(OwnedPanel {
            title: format!("{tank} at {speed} m/s"),
            x_label: "fill (volume fraction)",
            y_label: "rollover threshold [g]",
            lines,
        });
    }
    draw_owned(
        &dir.join(ROLLOVER_FILES[0]),
        &format!("9. Dynamic rollover threshold vs steer frequency ({maneuver}; sloshing solid, rigid dashed)"),
        &by_freq,
    )?;
    draw_owned(
        &dir.join(ROLLOVER_FILES[1]),
        &format!("9. Dynamic ({maneuver}) and static rollover thresholds vs fill"),
        &by_fill,
    )
}
