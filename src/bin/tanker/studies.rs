//! The paper's studies as data (`tanker report`): every number the report page prints and
//! every curve it plots is computed here, in this run, from the model core. No plotting, no I/O.
//!
//! Studies (paper figures and equations, docs/model.md sections 2-5):
//! 1. rollover threshold vs fill, T1-T5, ordinary / quasi-static / improved (Figs 6 and 9; eqs 9-22);
//! 2. amplification coefficients C_H, C_V, F_H, F_V over fill and a_y for T1 and T5 (Fig 8; eqs 16-22);
//! 3. trammel-pendulum parameters b_p/b and m_p/m vs fill, `paper` (eq 39) and `modal` (Figs 23-24);
//! 4. slosh natural frequency vs fill (Fig 21; eq 30);
//! 5. free trammel pendulum released at 30, 90 and 150 degrees (Figs 18-20; eq 24);
//! 6. forced slosh in T3 at 60% fill, a_y = 0.2 g sin(0.4 t) (Figs 25-27; eq 40);
//! 7. steady-state circular test and serpentine 0.1 sin(0.4 t) at 20 m/s, ordinary truck and
//!    T1, T3, T5 at 80% fill (Figs 31-32; eqs 41-46);
//! 8. rate of decline (phi_o - phi_t) / phi_o vs fill for T1-T5 (Fig 33; eq 47);
//! 9. dynamic rollover thresholds of the single unit in a lane change (docs/model.md section 9):
//!    T3, volume fills 0.1-0.9, steer frequencies 0.1-1.5 Hz, sloshing and rigid cargo, 20 m/s;
//! 10. the tractor tank-semitrailer (docs/model.md section 8) in a single-sine lane change at
//!     88 km/h, sloshing against rigid cargo at three fills: trailer roll, per-axle LTR, rearward
//!     amplification;
//! 11. braking (docs/model.md section 13): the load element's longitudinal force after a 0.3 g
//!     braking step, single unit's tank (T3, 5.3 m), volume fills 0.3-0.9, unbaffled and with
//!     1-3 baffles, against the rigid load, beside the undamped spring-mass's closed form;
//! 12. tip or land (docs/model.md section 11): the single unit through the wheel lift (unilateral
//!     contact, linear and Magic Formula tyres) in study 9's lane change at 1.0-1.3 times its
//!     first-lift steer, T3 at volume fills 0.3, 0.5, 0.8, sloshing and rigid: end state, peak
//!     roll and lift; and study 9's map redrawn for the tip on a coarser grid, the cells where the
//!     truck slides instead marked;
//! 13. the tilt table (docs/model.md section 11.3): the single unit's tilt-table test over volume
//!     fills 0.1-0.9, sloshing and rigid cargo, against its steady-turn threshold and T / (2 h);
//!     beside it the tractor-semitrailer's through section 3's model on the tilted table;
//!
//! and the checks of the paper's claims (a)-(k) of docs/model.md section 7 ([`claims`]).
//!
//! Fills here are the paper's **height** fractions D_h unless a field says `volume`; the model core
//! takes volume fractions, converted with [`tanker_slosh::tank::volume_fraction`].
//!
//! Sweeps run in parallel with rayon. Each study takes a `tick` callback called once per finished
//! case (for a progress bar); [`case_counts`] says how many cases each study has.

mod claims;

use rayon::prelude::*;
use serde::Serialize;

use tanker_slosh::maneuver::{self, Maneuver, ManeuverKind};
use tanker_slosh::modal::{ellipse_modes, ModalOptions};
use tanker_slosh::outputs;
use tanker_slosh::pendulum::PendulumParams;
use tanker_slosh::quasi_static::{amplification, threshold_table, Method, SemitrailerParams};
use tanker_slosh::rollover::through_lift::{self, Criterion, EndState};
use tanker_slosh::tank::volume_fraction;
use tanker_slosh::tyre::Tyres;
use tanker_slosh::vehicle::idx;
use tanker_slosh::vehicle::lift::{Contact, Drive, LiftConfig, LiftModel, LiftOutputs, Phase};
use tanker_slosh::{
    Error, Inputs, LiquidModel, Mode, Model, ModelConfig, PendulumSource, TankPreset, G,
};

/// Progress callback: called once per finished case.
pub type Tick<'a> = &'a (dyn Fn() + Sync);

/// Tank length of the single-unit truck [m] (docs/model.md section 5).
pub const TRUCK_TANK_LENGTH: f64 = 5.3;
/// Paper speed for the dynamic tests [m/s].
pub const PAPER_SPEED: f64 = 20.0;
/// Paper "steering wheel" amplitude [rad].
pub const PAPER_STEER: f64 = 0.1;
/// Steering ratio of the paper presets (docs/model.md section 5).
pub const PAPER_STEERING_RATIO: f64 = 20.0;
/// Fill height of the paper's Figs 31-32 (and errata 7).
pub const DYNAMIC_FIGURE_FILL: f64 = 0.8;
/// Fill height of the free and forced slosh tests (eq 40).
pub const SLOSH_TEST_FILL: f64 = 0.6;
/// Release angles of the free pendulum [deg] (Figs 18-20).
pub const FREE_ANGLES_DEG: [f64; 3] = [30.0, 90.0, 150.0];
/// Duration of the free-pendulum runs [s].
pub const FREE_DURATION: f64 = 20.0;
/// Duration of the forced-slosh run [s].
pub const FORCED_DURATION: f64 = 40.0;
/// Duration of the circle and serpentine runs [s].
pub const VEHICLE_DURATION: f64 = 60.0;
/// Output (and input hold) interval of every simulation [s].
pub const SIM_DT: f64 = 0.01;
/// Every how many output points a time series keeps for the plots.
pub const PLOT_EVERY: usize = 5;
/// Window at the end of a circle run whose mean is the steady value [s].
pub const STEADY_WINDOW: f64 = 20.0;
/// Band for the settling time: |phi - phi_ss| <= SETTLE_BAND |phi_ss| from then on.
pub const SETTLE_BAND: f64 = 0.05;

/// Height fills of the pendulum sweeps (studies 3, 4): 0.10, 0.15, ..., 0.95.
pub fn pendulum_fills() -> Vec<f64> {
    (2..=19).map(|i| i as f64 * 0.05).collect()
}

/// Height fills of the dynamic sweeps (study 8): 0.2, 0.3, ..., 0.9 (docs/model.md section 5).
pub fn dynamic_fills() -> Vec<f64> {
    (2..=9).map(|i| i as f64 / 10.0).collect()
}

/// The tanks of Figs 31-32.
pub const FIGURE_TANKS: [TankPreset; 3] = [TankPreset::T1, TankPreset::T3, TankPreset::T5];

/// Number of cases of each study 3..8 (index 0 = study 3), for a progress bar.
pub fn case_counts() -> [u64; 6] {
    let np = pendulum_fills().len() as u64;
    [
        5 * np,                              // 3+4: one case per tank and fill (both sources)
        0,                                   // 4 shares the cases of 3
        FREE_ANGLES_DEG.len() as u64,        // 5
        2,                                   // 6: sloshing and rigid
        2 * (FIGURE_TANKS.len() as u64 + 1), // 7: circle + serpentine, 3 tanks + ordinary
        5 * dynamic_fills().len() as u64,    // 8
    ]
}

/// A named curve.
#[derive(Debug, Clone, Serialize)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

// ------------------------------------------------------------------------------ studies 3 and 4

/// One point of the pendulum sweep.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct PendulumPoint {
    /// Fill-height fraction D_h.
    pub height_fill: f64,
    /// The volume fraction the core was given.
    pub volume_fill: f64,
    pub bp_b: f64,
    pub mp_m: f64,
    pub b_p: f64,
    pub a_p: f64,
    pub h_f: f64,
    pub pendulum_mass: f64,
    pub mass: f64,
    pub frequency_hz: f64,
    /// Outside the fitted box of eq (39) (paper source only).
    pub extrapolated: bool,
}

/// Pendulum parameters of one tank and source over [`pendulum_fills`].
#[derive(Debug, Clone, Serialize)]
pub struct PendulumCurve {
    pub tank: &'static str,
    pub source: &'static str,
    pub points: Vec<PendulumPoint>,
}

/// First-mode dominance (claim g): modal participating masses at one tank and fill.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ModeShare {
    pub tank: &'static str,
    pub height_fill: f64,
    /// m_1 / m.
    pub first: f64,
    /// m_2 / m.
    pub second: f64,
    /// m_1 / sum_n m_n: share of the first mode in the sloshing (participating) mass.
    pub first_share: f64,
}

/// Studies 3 and 4: pendulum parameters and frequencies for T1-T5, both sources, plus the modal
/// mass shares for claim (g).
#[derive(Debug, Clone, Serialize)]
pub struct PendulumStudy {
    pub curves: Vec<PendulumCurve>,
    pub mode_shares: Vec<ModeShare>,
}

impl PendulumStudy {
    pub fn curve(&self, tank: TankPreset, source: PendulumSource) -> &PendulumCurve {
        self.curves
            .iter()
            .find(|c| c.tank == tank.name() && c.source == source.name())
            .expect("every tank and source is computed")
    }
}

fn pendulum_point(
    tank: TankPreset,
    d_h: f64,
    source: PendulumSource,
) -> Result<PendulumPoint, Error> {
    let sec = tank.section();
    let volume_fill = volume_fraction(d_h);
    let p = PendulumParams::new(
        sec,
        TRUCK_TANK_LENGTH,
        tanker_slosh::WATER_DENSITY,
        volume_fill,
        source,
        LiquidModel::Sloshing,
    )?;
    Ok(PendulumPoint {
        height_fill: d_h,
        volume_fill,
        bp_b: p.b_p / sec.b,
        mp_m: p.pendulum_mass / p.mass,
        b_p: p.b_p,
        a_p: p.a_p,
        h_f: p.h_f,
        pendulum_mass: p.pendulum_mass,
        mass: p.mass,
        frequency_hz: p.frequency_hz(),
        extrapolated: p.extrapolated,
    })
}

/// Studies 3 and 4.
pub fn pendulum_study(tick: Tick) -> Result<PendulumStudy, Error> {
    let fills = pendulum_fills();
    let cases: Vec<(TankPreset, f64)> = TankPreset::ALL
        .iter()
        .flat_map(|&t| fills.iter().map(move |&d| (t, d)))
        .collect();
    let rows: Vec<Result<([PendulumPoint; 2], ModeShare), Error>> = cases
        .par_iter()
        .map(|&(tank, d)| {
            let paper = pendulum_point(tank, d, PendulumSource::Paper)?;
            let modal = pendulum_point(tank, d, PendulumSource::Modal)?;
            let sec = tank.section();
            let modes = ellipse_modes(sec.a, sec.b, d, &ModalOptions::default())
                .map_err(|e| Error::Param(tanker_slosh::ParamError::new("fill", d, e.message)))?;
            let total: f64 = modes.mass_fraction.iter().sum();
            let share = ModeShare {
                tank: tank.name(),
                height_fill: d,
                first: modes.mass_fraction[0],
                second: modes.mass_fraction.get(1).copied().unwrap_or(0.0),
                first_share: modes.mass_fraction[0] / total,
            };
            tick();
            Ok(([paper, modal], share))
        })
        .collect();
    let mut curves = Vec::new();
    let mut mode_shares = Vec::new();
    let mut it = rows.into_iter();
    for tank in TankPreset::ALL {
        let mut paper = Vec::new();
        let mut modal = Vec::new();
        for _ in &fills {
            let ([p, m], s) = it.next().expect("one row per case")?;
            paper.push(p);
            modal.push(m);
            mode_shares.push(s);
        }
        curves.push(PendulumCurve {
            tank: tank.name(),
            source: "paper",
            points: paper,
        });
        curves.push(PendulumCurve {
            tank: tank.name(),
            source: "modal",
            points: modal,
        });
    }
    Ok(PendulumStudy {
        curves,
        mode_shares,
    })
}

// ------------------------------------------------------------------------ claim (f): centroid path

/// Distance from the liquid centroid's locus to the tank wall (claim f), one tank at one fill.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct CentroidPath {
    pub tank: &'static str,
    pub height_fill: f64,
    /// Smallest and largest normal distance from the centroid locus to the wall over surface tilts
    /// theta_s in [-80, 80] deg [m].
    pub min_distance: f64,
    pub max_distance: f64,
    /// Largest deviation of the locus from an ellipse similar to the wall (same a/b, same centre),
    /// relative to its size (0 when the locus is exactly similar).
    pub similarity_error: f64,
}

/// Shortest distance from point (y, z) (centre origin) to the ellipse y^2/a^2 + z^2/b^2 = 1.
fn distance_to_ellipse(a: f64, b: f64, y: f64, z: f64) -> f64 {
    // Dense scan of the ellipse parameter, then golden-section refinement around the best sample.
    let n = 2000;
    let d2 = |t: f64| (a * t.sin() - y).powi(2) + (-b * t.cos() - z).powi(2);
    let step = 2.0 * std::f64::consts::PI / n as f64;
    let (mut best, mut bt) = (f64::INFINITY, 0.0);
    for i in 0..n {
        let t = i as f64 * step;
        let v = d2(t);
        if v < best {
            best = v;
            bt = t;
        }
    }
    let (mut lo, mut hi) = (bt - step, bt + step);
    let gr = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..80 {
        let m1 = hi - gr * (hi - lo);
        let m2 = lo + gr * (hi - lo);
        if d2(m1) < d2(m2) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    d2(0.5 * (lo + hi)).sqrt()
}

/// Claim (f): the exact centroid locus of the tilted liquid for each tank at the given fills.
pub fn centroid_paths(fills: &[f64]) -> Vec<CentroidPath> {
    let mut out = Vec::new();
    for tank in TankPreset::ALL {
        let sec = tank.section();
        for &d in fills {
            let level = sec.level_at_height(d);
            let (mut lo, mut hi, mut sim) = (f64::INFINITY, 0.0f64, 0.0f64);
            for k in -80..=80 {
                let th = (k as f64).to_radians();
                let (y1, z1) = sec.centroid(&level, th, tanker_slosh::CentroidMethod::Exact);
                // Centre origin: the bottom is at z = -b.
                let (y, z) = (y1, z1 - sec.b);
                let dist = distance_to_ellipse(sec.a, sec.b, y, z);
                lo = lo.min(dist);
                hi = hi.max(dist);
                // Similar ellipse through the rest point: y^2/(z_r b_cg)^2 + z^2/b_cg^2 = 1.
                let r = ((y / (sec.aspect_ratio() * level.b_cg)).powi(2)
                    + (z / level.b_cg).powi(2))
                .sqrt();
                sim = sim.max((r - 1.0).abs());
            }
            out.push(CentroidPath {
                tank: tank.name(),
                height_fill: d,
                min_distance: lo,
                max_distance: hi,
                similarity_error: sim,
            });
        }
    }
    out
}

// ---------------------------------------------------------------------------- simulation helper

/// Time series of the outputs a plot needs, thinned to every [`PLOT_EVERY`]-th output point, plus
/// running extremes over every output point.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Trace {
    #[serde(skip)]
    pub time: Vec<f64>,
    /// Channels by name (see [`Trace::CHANNELS`]).
    #[serde(skip)]
    pub channels: Vec<Vec<f64>>,
    /// Largest |roll| over the whole run [rad].
    pub peak_roll: f64,
    /// Largest |LTR| over the whole run.
    pub peak_ltr: f64,
    /// Mean over the last [`STEADY_WINDOW`] s of roll, yaw rate and sideslip.
    pub steady_roll: f64,
    pub steady_yaw_rate: f64,
    pub steady_sideslip: f64,
    /// Largest roll over the run (signed) [rad].
    pub max_roll: f64,
    /// Last time with |roll - steady_roll| > SETTLE_BAND |steady_roll| [s].
    pub settling_time: f64,
    /// Whether any wheel lifted (|LTR| >= 1).
    pub wheel_lift: bool,
    /// The first time the model was outside its range of validity (output `valid` false) [s].
    pub invalid_from: Option<f64>,
    /// Duration [s].
    pub duration: f64,
}

impl Trace {
    /// Channel names, in the order of `channels`.
    pub const CHANNELS: [&'static str; 10] = [
        "sideslip",
        "yaw_rate",
        "roll_rate",
        "roll_angle",
        "pendulum_angle",
        "pendulum_rate",
        "slosh_force",
        "slosh_force_vertical",
        "slosh_moment",
        "load_transfer_ratio",
    ];

    /// The thinned series of one channel.
    pub fn channel(&self, name: &str) -> &[f64] {
        let i = Self::CHANNELS
            .iter()
            .position(|c| *c == name)
            .expect("known channel");
        &self.channels[i]
    }
}

/// Runs one maneuver from rest (or from `theta0` for the pendulum) and collects a [`Trace`].
fn simulate(
    config: ModelConfig,
    fill_volume: f64,
    man: Maneuver,
    duration: f64,
    theta0: f64,
) -> Result<Trace, Error> {
    let mut model = Model::with_inputs(
        config,
        Inputs {
            fill: fill_volume,
            ..Inputs::default()
        },
    )?;
    if theta0 != 0.0 {
        let mut s = model.snapshot();
        s.x[idx::THETA] = theta0;
        model.set_state(&s)?;
    }
    let mut full_t = Vec::new();
    let mut full_roll = Vec::new();
    let mut full_r = Vec::new();
    let mut full_beta = Vec::new();
    let mut tr = Trace {
        channels: vec![Vec::new(); Trace::CHANNELS.len()],
        duration,
        ..Trace::default()
    };
    let mut k = 0usize;
    // The report's channels are rows of the core's outputs table.
    let channels = Trace::CHANNELS.map(|n| outputs::output(n).expect("a channel is an output"));
    maneuver::run(&mut model, &man, duration, SIM_DT, |t, o| {
        full_t.push(t);
        full_roll.push(o.roll_angle);
        full_r.push(o.yaw_rate);
        full_beta.push(o.sideslip);
        tr.peak_roll = tr.peak_roll.max(o.roll_angle.abs());
        tr.peak_ltr = tr.peak_ltr.max(o.load_transfer_ratio.abs());
        tr.wheel_lift |= o.wheel_lift;
        if !o.valid && tr.invalid_from.is_none() {
            tr.invalid_from = Some(t);
        }
        if k.is_multiple_of(PLOT_EVERY) {
            tr.time.push(t);
            let v = channels.iter().map(|spec| spec.value(o));
            for (c, x) in tr.channels.iter_mut().zip(v) {
                c.push(x);
            }
        }
        k += 1;
    })?;
    let t_end = *full_t.last().unwrap_or(&0.0);
    let window: Vec<usize> = (0..full_t.len())
        .filter(|&i| full_t[i] >= t_end - STEADY_WINDOW)
        .collect();
    let mean = |v: &[f64]| window.iter().map(|&i| v[i]).sum::<f64>() / window.len().max(1) as f64;
    tr.steady_roll = mean(&full_roll);
    tr.steady_yaw_rate = mean(&full_r);
    tr.steady_sideslip = mean(&full_beta);
    tr.max_roll = full_roll.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let band = SETTLE_BAND * tr.steady_roll.abs();
    tr.settling_time = full_t
        .iter()
        .zip(&full_roll)
        .filter(|(_, r)| (**r - tr.steady_roll).abs() > band)
        .map(|(t, _)| *t)
        .fold(0.0, f64::max);
    Ok(tr)
}

/// The paper's vehicle configuration for one tank and liquid model.
pub fn paper_vehicle(tank: TankPreset, liquid: LiquidModel) -> ModelConfig {
    ModelConfig {
        mode: Mode::Vehicle,
        tank: tank.section(),
        tank_length: TRUCK_TANK_LENGTH,
        liquid,
        pendulum_source: PendulumSource::Paper,
        slosh_damping_ratio: 0.0,
        speed: PAPER_SPEED,
        steering_ratio: PAPER_STEERING_RATIO,
        ..ModelConfig::default()
    }
}

fn tank_config(tank: TankPreset, liquid: LiquidModel) -> ModelConfig {
    ModelConfig {
        mode: Mode::Tank,
        tank: tank.section(),
        liquid,
        ..paper_vehicle(tank, liquid)
    }
}

// ------------------------------------------------------------------------------------- study 5

/// One free-pendulum run (study 5).
#[derive(Debug, Clone, Serialize)]
pub struct FreeRun {
    pub release_deg: f64,
    /// Measured period from the zero crossings [s].
    pub period: f64,
    /// Linear period 2 pi / omega [s].
    pub linear_period: f64,
    /// Largest relative energy error over the run.
    pub energy_drift: f64,
    /// theta [deg] over time (plotted, not serialized).
    #[serde(skip)]
    pub theta_deg: Series,
}

/// Study 5: free trammel pendulum in T3 at 60% fill height, released from rest.
#[derive(Debug, Clone, Serialize)]
pub struct FreePendulumStudy {
    pub tank: &'static str,
    pub height_fill: f64,
    pub runs: Vec<FreeRun>,
}

/// Study 5.
pub fn free_pendulum_study(tick: Tick) -> Result<FreePendulumStudy, Error> {
    let tank = TankPreset::T3;
    let vol = volume_fraction(SLOSH_TEST_FILL);
    let runs: Result<Vec<FreeRun>, Error> = FREE_ANGLES_DEG
        .par_iter()
        .map(|&deg| {
            let mut cfg = tank_config(tank, LiquidModel::Sloshing);
            cfg.solver.tolerance = 1e-10;
            let th0 = deg.to_radians();
            let mut model = Model::with_inputs(
                cfg,
                Inputs {
                    fill: vol,
                    ..Inputs::default()
                },
            )?;
            let p = *model.pendulum();
            let mut s = model.snapshot();
            s.x[idx::THETA] = th0;
            model.set_state(&s)?;
            let e0 = p.energy(th0, 0.0);
            let (mut t, mut th, mut drift) = (Vec::new(), Vec::new(), 0.0f64);
            let mut crossings = Vec::new();
            let mut prev: Option<(f64, f64)> = None;
            maneuver::run(
                &mut model,
                &Maneuver::new(ManeuverKind::Circle, 0.0),
                FREE_DURATION,
                SIM_DT,
                |time, o| {
                    t.push(time);
                    th.push(o.pendulum_angle.to_degrees());
                    drift =
                        drift.max(((p.energy(o.pendulum_angle, o.pendulum_rate) - e0) / e0).abs());
                    if let Some((t0, x0)) = prev {
                        if x0 > 0.0 && o.pendulum_angle <= 0.0 {
                            crossings.push(t0 + (time - t0) * x0 / (x0 - o.pendulum_angle));
                        }
                    }
                    prev = Some((time, o.pendulum_angle));
                },
            )?;
            let period = if crossings.len() >= 2 {
                (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
            } else {
                f64::NAN
            };
            tick();
            Ok(FreeRun {
                release_deg: deg,
                period,
                linear_period: 2.0 * std::f64::consts::PI / p.omega,
                energy_drift: drift,
                theta_deg: Series {
                    label: format!("{deg:.0} deg"),
                    x: t,
                    y: th,
                },
            })
        })
        .collect();
    Ok(FreePendulumStudy {
        tank: tank.name(),
        height_fill: SLOSH_TEST_FILL,
        runs: runs?,
    })
}

// ------------------------------------------------------------------------------------- study 6

/// Study 6: forced slosh in T3 at 60% fill height (eq 40), sloshing and rigid liquid.
#[derive(Debug, Clone, Serialize)]
pub struct ForcedSloshStudy {
    pub tank: &'static str,
    pub height_fill: f64,
    /// Liquid weight m g [N] (F_Z is plotted as F_Z + m g).
    pub weight: f64,
    pub sloshing: Trace,
    pub rigid: Trace,
    /// Peak |F_Y| [N], peak |F_Z + m g| [N], peak |M| [N m]: sloshing then rigid.
    pub peak_lateral: [f64; 2],
    pub peak_vertical: [f64; 2],
    pub peak_moment: [f64; 2],
    /// Pendulum natural frequency [Hz].
    pub slosh_frequency_hz: f64,
}

/// Study 6.
pub fn forced_slosh_study(tick: Tick) -> Result<ForcedSloshStudy, Error> {
    let tank = TankPreset::T3;
    let vol = volume_fraction(SLOSH_TEST_FILL);
    let traces: Result<Vec<Trace>, Error> = [LiquidModel::Sloshing, LiquidModel::Rigid]
        .par_iter()
        .map(|&liq| {
            let tr = simulate(
                tank_config(tank, liq),
                vol,
                Maneuver::new(ManeuverKind::Forced, 0.0),
                FORCED_DURATION,
                0.0,
            );
            tick();
            tr
        })
        .collect();
    let mut traces = traces?;
    let rigid = traces.pop().expect("two runs");
    let sloshing = traces.pop().expect("two runs");
    let p = PendulumParams::new(
        tank.section(),
        TRUCK_TANK_LENGTH,
        tanker_slosh::WATER_DENSITY,
        vol,
        PendulumSource::Paper,
        LiquidModel::Sloshing,
    )?;
    let weight = p.mass * G;
    let peak = |tr: &Trace, ch: &str, off: f64| {
        tr.channel(ch)
            .iter()
            .map(|v| (v + off).abs())
            .fold(0.0, f64::max)
    };
    Ok(ForcedSloshStudy {
        tank: tank.name(),
        height_fill: SLOSH_TEST_FILL,
        weight,
        peak_lateral: [
            peak(&sloshing, "slosh_force", 0.0),
            peak(&rigid, "slosh_force", 0.0),
        ],
        peak_vertical: [
            peak(&sloshing, "slosh_force_vertical", weight),
            peak(&rigid, "slosh_force_vertical", weight),
        ],
        peak_moment: [
            peak(&sloshing, "slosh_moment", 0.0),
            peak(&rigid, "slosh_moment", 0.0),
        ],
        slosh_frequency_hz: p.frequency_hz(),
        sloshing,
        rigid,
    })
}

// ------------------------------------------------------------------------------------- study 7

/// One vehicle of Figs 31-32.
#[derive(Debug, Clone, Serialize)]
pub struct VehicleRun {
    /// "ordinary" or the tank name.
    pub label: String,
    pub circle: Trace,
    pub serpentine: Trace,
}

/// Study 7: circle and serpentine at 20 m/s, 80% fill height; the ordinary truck carries the same
/// liquid rigidly in the T3 tank.
#[derive(Debug, Clone, Serialize)]
pub struct VehicleStudy {
    pub height_fill: f64,
    pub speed: f64,
    pub steer: f64,
    pub steering_ratio: f64,
    pub runs: Vec<VehicleRun>,
}

impl VehicleStudy {
    pub fn run(&self, label: &str) -> &VehicleRun {
        self.runs
            .iter()
            .find(|r| r.label == label)
            .expect("known vehicle")
    }
}

/// Study 7.
pub fn vehicle_study(tick: Tick) -> Result<VehicleStudy, Error> {
    let vol = volume_fraction(DYNAMIC_FIGURE_FILL);
    let mut cases: Vec<(String, TankPreset, LiquidModel, ManeuverKind)> = Vec::new();
    for kind in [ManeuverKind::Circle, ManeuverKind::Serpentine] {
        cases.push(("ordinary".into(), TankPreset::T3, LiquidModel::Rigid, kind));
        for t in FIGURE_TANKS {
            cases.push((t.name().into(), t, LiquidModel::Sloshing, kind));
        }
    }
    let traces: Result<Vec<Trace>, Error> = cases
        .par_iter()
        .map(|(_, tank, liq, kind)| {
            let tr = simulate(
                paper_vehicle(*tank, *liq),
                vol,
                Maneuver::new(*kind, PAPER_STEER),
                VEHICLE_DURATION,
                0.0,
            );
            tick();
            tr
        })
        .collect();
    let traces = traces?;
    let n = cases.len() / 2;
    let runs = (0..n)
        .map(|i| VehicleRun {
            label: cases[i].0.clone(),
            circle: traces[i].clone(),
            serpentine: traces[n + i].clone(),
        })
        .collect();
    Ok(VehicleStudy {
        height_fill: DYNAMIC_FIGURE_FILL,
        speed: PAPER_SPEED,
        steer: PAPER_STEER,
        steering_ratio: PAPER_STEERING_RATIO,
        runs,
    })
}

// ------------------------------------------------------------------------------------- study 8

/// Rate of decline at one tank and fill (eq 47): (phi_o - phi_t) / phi_o.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct DeclinePoint {
    pub height_fill: f64,
    /// Steady circle roll (mean over the last STEADY_WINDOW s): tank (sloshing) and ordinary [rad].
    pub circle_tank: f64,
    pub circle_ordinary: f64,
    /// (phi_o - phi_t) / phi_o from the steady circle.
    pub circle_rate: f64,
    /// Peak |roll| in the serpentine: tank and ordinary [rad].
    pub serpentine_tank: f64,
    pub serpentine_ordinary: f64,
    /// (phi_o - phi_t) / phi_o from the serpentine peaks.
    pub serpentine_rate: f64,
    /// Closed-form linear steady roll (Model::linear_steady_state): tank and ordinary [rad].
    pub linear_tank: f64,
    pub linear_ordinary: f64,
}

/// Study 8: rate of decline for T1-T5 over [`dynamic_fills`].
#[derive(Debug, Clone, Serialize)]
pub struct DeclineStudy {
    pub tanks: Vec<(&'static str, Vec<DeclinePoint>)>,
}

impl DeclineStudy {
    pub fn points(&self, tank: TankPreset) -> &[DeclinePoint] {
        &self
            .tanks
            .iter()
            .find(|(t, _)| *t == tank.name())
            .expect("every tank")
            .1
    }
}

/// Study 8.
pub fn decline_study(tick: Tick) -> Result<DeclineStudy, Error> {
    let fills = dynamic_fills();
    let cases: Vec<(TankPreset, f64)> = TankPreset::ALL
        .iter()
        .flat_map(|&t| fills.iter().map(move |&d| (t, d)))
        .collect();
    let pts: Result<Vec<DeclinePoint>, Error> = cases
        .par_iter()
        .map(|&(tank, d)| {
            let vol = volume_fraction(d);
            let run = |liq, kind| {
                simulate(
                    paper_vehicle(tank, liq),
                    vol,
                    Maneuver::new(kind, PAPER_STEER),
                    VEHICLE_DURATION,
                    0.0,
                )
            };
            let ct = run(LiquidModel::Sloshing, ManeuverKind::Circle)?;
            let co = run(LiquidModel::Rigid, ManeuverKind::Circle)?;
            let st = run(LiquidModel::Sloshing, ManeuverKind::Serpentine)?;
            let so = run(LiquidModel::Rigid, ManeuverKind::Serpentine)?;
            let linear = |liq| -> Result<f64, Error> {
                let mut m = Model::with_inputs(
                    paper_vehicle(tank, liq),
                    Inputs {
                        fill: vol,
                        ..Inputs::default()
                    },
                )?;
                m.set_inputs(Inputs {
                    steer: PAPER_STEER,
                    fill: vol,
                    ..Inputs::default()
                })?;
                Ok(m.linear_steady_state()[2])
            };
            tick();
            Ok(DeclinePoint {
                height_fill: d,
                circle_tank: ct.steady_roll,
                circle_ordinary: co.steady_roll,
                circle_rate: (co.steady_roll - ct.steady_roll) / co.steady_roll,
                serpentine_tank: st.peak_roll,
                serpentine_ordinary: so.peak_roll,
                serpentine_rate: (so.peak_roll - st.peak_roll) / so.peak_roll,
                linear_tank: linear(LiquidModel::Sloshing)?,
                linear_ordinary: linear(LiquidModel::Rigid)?,
            })
        })
        .collect();
    let pts = pts?;
    let n = fills.len();
    let tanks = TankPreset::ALL
        .iter()
        .enumerate()
        .map(|(i, t)| (t.name(), pts[i * n..(i + 1) * n].to_vec()))
        .collect();
    Ok(DeclineStudy { tanks })
}

// ------------------------------------------------------------------------------- studies 1 and 2

/// Study 1: rollover thresholds [g] of the default tractor tank-semitrailer, exactly the table of
/// `tanker threshold --json` (volume fills 0, 0.1, ..., 1; exact centroid).
#[derive(Debug, Clone, Serialize)]
pub struct ThresholdStudy {
    /// Volume fills of the table.
    pub fills: Vec<f64>,
    /// The same fills as height fractions (the paper's measure).
    pub height_fills: Vec<f64>,
    /// (method name, [(tank, 11 thresholds)]).
    pub methods: Vec<(&'static str, Vec<(&'static str, Vec<f64>)>)>,
    /// Entries whose threshold point had some roll angle above 0.2 rad, out of all entries.
    pub large_roll_entries: usize,
    /// Improved-method entries with the lateral-shift cap active at the threshold.
    pub capped_entries: usize,
    pub entries: usize,
}

impl ThresholdStudy {
    /// The 11 thresholds of one method and tank.
    pub fn get(&self, method: Method, tank: TankPreset) -> &[f64] {
        let m = &self
            .methods
            .iter()
            .find(|(n, _)| *n == method.name())
            .expect("every method")
            .1;
        &m.iter()
            .find(|(t, _)| *t == tank.name())
            .expect("every tank")
            .1
    }
}

/// Study 1 (the paper preset).
pub fn threshold_study() -> Result<ThresholdStudy, Error> {
    threshold_study_of(tanker_slosh::params::Preset::Paper)
}

/// Study 1 on the tractor-semitrailer of a preset (`tanker threshold --preset NAME --json`).
pub fn threshold_study_of(preset: tanker_slosh::params::Preset) -> Result<ThresholdStudy, Error> {
    let vehicle: SemitrailerParams =
        tanker_slosh::articulated::ArticulatedParams::preset(preset).roll;
    let table = threshold_table(&vehicle, tanker_slosh::CentroidMethod::Exact)?;
    let methods = Method::ALL
        .iter()
        .map(|&m| {
            (
                m.name(),
                TankPreset::ALL
                    .iter()
                    .map(|&t| (t.name(), table.thresholds(m, t).to_vec()))
                    .collect(),
            )
        })
        .collect();
    Ok(ThresholdStudy {
        fills: table.fills.to_vec(),
        height_fills: table
            .fills
            .iter()
            .map(|&v| tanker_slosh::tank::height_fraction(v))
            .collect(),
        methods,
        large_roll_entries: table
            .results
            .iter()
            .filter(|r| r.warnings.large_roll)
            .count(),
        capped_entries: table
            .results
            .iter()
            .filter(|r| r.warnings.y_cap_active)
            .count(),
        entries: table.results.len(),
    })
}

/// Study 2: amplification coefficients (after clamping to the fitted box and the taper above
/// D = 0.8) over height fill at several a_y, for T1 and T5.
#[derive(Debug, Clone, Serialize)]
pub struct AmplificationStudy {
    pub height_fills: Vec<f64>,
    pub accelerations: Vec<f64>,
    /// (tank, coefficient name, a_y index, values over `height_fills`).
    pub curves: Vec<(&'static str, &'static str, usize, Vec<f64>)>,
    /// Smallest value of each coefficient inside the fitted box (D 0.4-0.8, a_y 0.1-0.4 g) for each
    /// of T1-T5: (tank, coefficient, min, D, a_y).
    pub minima: Vec<(&'static str, &'static str, f64, f64, f64)>,
}

/// Coefficient names in the order of [`tanker_slosh::quasi_static::Amplification`].
pub const COEFFICIENTS: [&str; 4] = ["C_H", "C_V", "F_H", "F_V"];

fn coeffs(a: &tanker_slosh::quasi_static::Amplification) -> [f64; 4] {
    [a.c_h, a.c_v, a.f_h, a.f_v]
}

/// Study 2.
pub fn amplification_study() -> AmplificationStudy {
    let height_fills: Vec<f64> = (0..=100).map(|i| i as f64 / 100.0).collect();
    let accelerations = vec![0.1, 0.25, 0.4];
    let mut curves = Vec::new();
    for tank in [TankPreset::T1, TankPreset::T5] {
        for (k, name) in COEFFICIENTS.iter().enumerate() {
            for (j, &a) in accelerations.iter().enumerate() {
                let v = height_fills
                    .iter()
                    .map(|&d| coeffs(&amplification(tank, d, a))[k])
                    .collect();
                curves.push((tank.name(), *name, j, v));
            }
        }
    }
    let mut minima = Vec::new();
    for tank in TankPreset::ALL {
        for (k, name) in COEFFICIENTS.iter().enumerate() {
            let mut best = (f64::INFINITY, 0.0, 0.0);
            for i in 0..=40 {
                let d = 0.4 + 0.4 * i as f64 / 40.0;
                for j in 0..=30 {
                    let a = 0.1 + 0.3 * j as f64 / 30.0;
                    let v = coeffs(&amplification(tank, d, a))[k];
                    if v < best.0 {
                        best = (v, d, a);
                    }
                }
            }
            minima.push((tank.name(), *name, best.0, best.1, best.2));
        }
    }
    AmplificationStudy {
        height_fills,
        accelerations,
        curves,
        minima,
    }
}

pub use claims::{claims, Claim};

// ------------------------------------------------------------------------------------ study 9

/// Tank of the dynamic rollover study.
pub const ROLLOVER_TANK: TankPreset = TankPreset::T3;

/// Volume fills (0.1, ..., 0.9) and steer frequencies [Hz] (0.1, ..., 1.5) of study 9.
pub fn rollover_grid() -> (Vec<f64>, Vec<f64>) {
    (
        (1..=9).map(|i| i as f64 / 10.0).collect(),
        (1..=15).map(|i| i as f64 / 10.0).collect(),
    )
}

/// Study 9: the dynamic rollover map of the single unit (lane change), as `tanker rollover` sweeps it.
#[derive(Debug, Clone, Serialize)]
pub struct RolloverStudy {
    pub tank: &'static str,
    pub speed: f64,
    pub steering_ratio: f64,
    pub maneuver: &'static str,
    pub rows: Vec<crate::rollover::Row>,
}

impl RolloverStudy {
    /// The row of a fill, frequency and cargo.
    pub fn row(&self, fill: f64, frequency: f64, liquid: &str) -> Option<&crate::rollover::Row> {
        self.rows
            .iter()
            .find(|r| r.fill == fill && r.frequency == frequency && r.liquid == liquid)
    }

    /// The lowest dynamic threshold over the frequencies at a fill, with its frequency.
    pub fn worst(&self, fill: f64, liquid: &str) -> Option<(f64, f64)> {
        self.rows
            .iter()
            .filter(|r| r.fill == fill && r.liquid == liquid)
            .filter_map(|r| r.threshold_g.map(|t| (t, r.frequency)))
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }
}

/// Study 9 on the paper's truck.
pub fn rollover_study(tick: Tick) -> Result<RolloverStudy, Error> {
    rollover_study_of(tanker_slosh::params::Preset::Paper, tick)
}

/// What study 9 (and study 12, through the lift) holds fixed: `tanker rollover`'s defaults on the
/// single unit of a preset (lane change, ratio 20, paper pendulum, undamped slosh).
fn rollover_common(preset: tanker_slosh::params::Preset) -> crate::rollover::Common {
    use crate::rollover::{Common, VehicleKind};
    use tanker_slosh::maneuver::RAMP_TIME;
    use tanker_slosh::rollover::dynamic::ThresholdSettings;
    Common {
        vehicle: VehicleKind::SingleUnit,
        preset,
        maneuver: ManeuverKind::LaneChange,
        steering_ratio: PAPER_STEERING_RATIO,
        ramp_time: RAMP_TIME,
        source: PendulumSource::Paper,
        damping: 0.0,
        settings: ThresholdSettings::default(),
        compartment_fills: None,
        own: None,
    }
}

/// Study 9 on the single unit of a preset (`tanker rollover --preset NAME`).
pub fn rollover_study_of(
    preset: tanker_slosh::params::Preset,
    tick: Tick,
) -> Result<RolloverStudy, Error> {
    use crate::rollover::{cases, sweep};
    let common = rollover_common(preset);
    let (fills, freqs) = rollover_grid();
    let list = cases(
        &[ROLLOVER_TANK],
        &fills,
        &[PAPER_SPEED],
        &freqs,
        &[LiquidModel::Sloshing, LiquidModel::Rigid],
    );
    let rows = sweep(&common, &list, tick)
        .map_err(|e| tanker_slosh::ParamError::new("rollover", 0.0, e))?;
    if let Some(bad) = rows.iter().find(|r| r.status != "ok") {
        return Err(
            tanker_slosh::ParamError::new("rollover", bad.fill, bad.message.clone()).into(),
        );
    }
    Ok(RolloverStudy {
        tank: ROLLOVER_TANK.name(),
        speed: PAPER_SPEED,
        steering_ratio: PAPER_STEERING_RATIO,
        maneuver: ManeuverKind::LaneChange.name(),
        rows,
    })
}

// ----------------------------------------------------------------------------------- study 10

/// Speed of the articulated lane change: 88 km/h [m/s].
pub const ARTICULATED_SPEED: f64 = 88.0 / 3.6;
/// Steering-wheel amplitude of the articulated lane change [rad]: with ratio 20 a road-wheel
/// amplitude of 0.035 rad, a tractor peak lateral acceleration of about 0.2 g.
pub const ARTICULATED_STEER: f64 = 0.7;
/// Volume fills of the articulated lane change (every compartment the same).
pub const ARTICULATED_FILLS: [f64; 3] = [0.4, 0.6, 0.8];
/// Output interval and input hold of the articulated runs [s] (`tanker simulate --dt 0.001`).
pub const ARTICULATED_DT: f64 = 1e-3;
/// Duration of the articulated runs: the 2 s sine period of the 0.5 Hz lane change and 3 s after.
pub const ARTICULATED_DURATION: f64 = 5.0;
/// Every how many output points an articulated series keeps for the plots.
pub const ARTICULATED_PLOT_EVERY: usize = 10;

/// One articulated lane change: thinned series for the plots and the peaks over every output point.
#[derive(Debug, Clone, Serialize)]
pub struct ArticulatedRun {
    pub volume_fill: f64,
    /// "sloshing" or "rigid".
    pub liquid: &'static str,
    #[serde(skip)]
    pub time: Vec<f64>,
    /// Channels by name (see [`ArticulatedRun::CHANNELS`]).
    #[serde(skip)]
    pub channels: Vec<Vec<f64>>,
    /// Largest |semitrailer sprung roll| [rad].
    pub peak_trailer_roll: f64,
    /// Largest |LTR| of each axle group (steer, drive, semitrailer).
    pub peak_ltr: [f64; 3],
    /// Largest |a_y| of the tractor and of the semitrailer [m/s^2].
    pub peak_tractor_ay: f64,
    pub peak_trailer_ay: f64,
    /// peak_trailer_ay / peak_tractor_ay.
    pub rearward_amplification: f64,
    pub wheel_lift: bool,
    /// The first time the model was outside its range of validity (output `valid` false) [s].
    pub invalid_from: Option<f64>,
}

impl ArticulatedRun {
    /// Channel names (rows of the articulated outputs table), in the order of `channels`.
    pub const CHANNELS: [&'static str; 6] = [
        "roll_angle",
        "load_transfer_ratio_1",
        "load_transfer_ratio_2",
        "load_transfer_ratio_3",
        "lateral_acceleration",
        "trailer_lateral_acceleration",
    ];

    /// The thinned series of one channel.
    pub fn channel(&self, name: &str) -> &[f64] {
        let i = Self::CHANNELS
            .iter()
            .position(|c| *c == name)
            .expect("known channel");
        &self.channels[i]
    }
}

/// Study 10: the tractor tank-semitrailer (paper preset, T3) in a lane change.
#[derive(Debug, Clone, Serialize)]
pub struct ArticulatedStudy {
    pub tank: &'static str,
    pub speed: f64,
    pub steer: f64,
    pub steering_ratio: f64,
    pub frequency: f64,
    pub runs: Vec<ArticulatedRun>,
}

impl ArticulatedStudy {
    pub fn run(&self, fill: f64, liquid: &str) -> &ArticulatedRun {
        self.runs
            .iter()
            .find(|r| r.volume_fill == fill && r.liquid == liquid)
            .expect("known run")
    }
}

/// One articulated lane change, stepped as `tanker simulate --vehicle tractor-semitrailer` steps
/// it: the steer at the start of each output interval, held over it.
fn articulated_run(fill: f64, liquid: LiquidModel) -> Result<ArticulatedRun, Error> {
    use tanker_slosh::articulated::{self as art, ArticulatedConfig};
    let cfg = ArticulatedConfig {
        tank: ROLLOVER_TANK.section(),
        liquid,
        speed: ARTICULATED_SPEED,
        steering_ratio: PAPER_STEERING_RATIO,
        ..ArticulatedConfig::default()
    };
    let mut model = art::Model::with_inputs(
        cfg,
        art::Inputs {
            fills: [fill; 4],
            ..art::Inputs::default()
        },
    )?;
    let man = Maneuver::new(ManeuverKind::LaneChange, ARTICULATED_STEER);
    let channels =
        ArticulatedRun::CHANNELS.map(|n| art::output(n).expect("a channel is an output"));
    let mut run = ArticulatedRun {
        volume_fill: fill,
        liquid: liquid.name(),
        time: Vec::new(),
        channels: vec![Vec::new(); channels.len()],
        peak_trailer_roll: 0.0,
        peak_ltr: [0.0; 3],
        peak_tractor_ay: 0.0,
        peak_trailer_ay: 0.0,
        rearward_amplification: 0.0,
        wheel_lift: false,
        invalid_from: None,
    };
    let n = (ARTICULATED_DURATION / ARTICULATED_DT).round() as usize;
    for k in 0..=n {
        let t = model.time();
        let mut u = model.inputs();
        u.steer = man.value(t);
        model.set_inputs(u)?;
        let o = model.outputs();
        run.peak_trailer_roll = run.peak_trailer_roll.max(o.roll_angle.abs());
        for (p, l) in run.peak_ltr.iter_mut().zip(o.load_transfer_ratios) {
            *p = p.max(l.abs());
        }
        run.peak_tractor_ay = run.peak_tractor_ay.max(o.lateral_acceleration.abs());
        run.peak_trailer_ay = run
            .peak_trailer_ay
            .max(o.trailer_lateral_acceleration.abs());
        run.wheel_lift |= o.wheel_lift;
        if !o.valid && run.invalid_from.is_none() {
            run.invalid_from = Some(t);
        }
        if k.is_multiple_of(ARTICULATED_PLOT_EVERY) {
            run.time.push(t);
            for (c, spec) in run.channels.iter_mut().zip(&channels) {
                c.push(spec.value(&o));
            }
        }
        if k < n {
            model.step(ARTICULATED_DT)?;
        }
    }
    run.rearward_amplification = run.peak_trailer_ay / run.peak_tractor_ay;
    Ok(run)
}

/// Study 10.
pub fn articulated_study(tick: Tick) -> Result<ArticulatedStudy, Error> {
    let cases: Vec<(f64, LiquidModel)> = ARTICULATED_FILLS
        .iter()
        .flat_map(|&f| [(f, LiquidModel::Sloshing), (f, LiquidModel::Rigid)])
        .collect();
    let runs: Result<Vec<ArticulatedRun>, Error> = cases
        .par_iter()
        .map(|&(f, l)| {
            let r = articulated_run(f, l);
            tick();
            r
        })
        .collect();
    Ok(ArticulatedStudy {
        tank: ROLLOVER_TANK.name(),
        speed: ARTICULATED_SPEED,
        steer: ARTICULATED_STEER,
        steering_ratio: PAPER_STEERING_RATIO,
        frequency: maneuver::LANE_CHANGE_FREQUENCY,
        runs: runs?,
    })
}

// ----------------------------------------------------------------------------------- study 11

/// The braking step of study 11 [g].
pub const BRAKING_G: f64 = 0.3;
/// Volume fills of study 11.
pub const BRAKING_FILLS: [f64; 13] = [
    0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9,
];
/// Baffles per compartment of study 11.
pub const BRAKING_BAFFLES: [usize; 4] = [0, 1, 2, 3];
/// Step of study 11's runs [s].
pub const BRAKING_DT: f64 = 1e-3;
/// Study 11 runs over this many periods of the surge.
pub const BRAKING_PERIODS: f64 = 2.0;

/// One braking step: the load element in "full" mode, undamped, from rest.
#[derive(Debug, Clone, Serialize)]
pub struct BrakingRow {
    pub volume_fill: f64,
    pub baffles: usize,
    /// Linear surge frequency of one bay [Hz].
    pub surge_frequency: f64,
    /// The bays' surge masses together over the liquid's mass, m_x / m.
    pub surge_mass_fraction: f64,
    /// Liquid mass m [kg].
    pub liquid_mass: f64,
    /// The rigid load's longitudinal force m |f_x| [N].
    pub rigid_force: f64,
    /// The largest force_x over the run [N].
    pub peak_force: f64,
    pub peak_over_rigid: f64,
    /// Section 13's closed form of an undamped spring-mass, 1 + m_x / m.
    pub closed_form: f64,
    /// The largest surge displacement (the bays' mean) [m].
    pub peak_surge_displacement: f64,
    /// When the element left its range of validity (a bay's surge pendulum angle past 0.5 rad,
    /// docs/limits.md) [s]; None when it stayed inside. Undamped at 0.3 g the angle peaks at
    /// 2 x 0.3 = 0.6 rad, so every row loses validity, at cos(omega_x t) = -2/3, before the peak.
    pub invalid_time: Option<f64>,
}

/// Study 11: braking with longitudinal slosh.
#[derive(Debug, Clone, Serialize)]
pub struct BrakingStudy {
    pub tank: &'static str,
    pub tank_length: f64,
    pub braking_g: f64,
    pub dt: f64,
    pub rows: Vec<BrakingRow>,
}

impl BrakingStudy {
    pub fn row(&self, fill: f64, baffles: usize) -> &BrakingRow {
        self.rows
            .iter()
            .find(|r| r.volume_fill == fill && r.baffles == baffles)
            .expect("known row")
    }
}

/// The load element of study 11: one compartment (T3, 5.3 m, water), "full", longitudinal slosh
/// with `baffles`, undamped.
pub fn braking_config(baffles: usize) -> tanker_slosh::liquid::LoadConfig {
    use tanker_slosh::liquid::{LoadConfig, LoadMode};
    LoadConfig {
        load_mode: LoadMode::Full,
        tank_preset: Some(ROLLOVER_TANK),
        tank: ROLLOVER_TANK.section(),
        tank_length: TRUCK_TANK_LENGTH,
        longitudinal_slosh: true,
        baffles_per_compartment: baffles,
        ..LoadConfig::default()
    }
}

/// One braking step: from rest, f_x = -0.3 g held, over [`BRAKING_PERIODS`] surge periods.
fn braking_row(fill: f64, baffles: usize) -> Result<BrakingRow, Error> {
    use tanker_slosh::liquid::{LiquidLoad, LoadInputs};
    let rest = LoadInputs {
        fills: [fill; 4],
        ..LoadInputs::default()
    };
    let mut e = LiquidLoad::new(braking_config(baffles), rest)?;
    let s = *e.surge(0);
    let m = e.payload(0).mass;
    let mut u = e.inputs();
    u.motion.specific_force[0] = -BRAKING_G * G;
    e.set_inputs(u)?;
    let period = 2.0 * std::f64::consts::PI / s.omega;
    let (mut peak, mut u_peak) = (e.outputs().wrench.force[0], 0.0f64);
    let mut invalid_time = None;
    for _ in 0..(BRAKING_PERIODS * period / BRAKING_DT).ceil() as usize {
        e.step(BRAKING_DT)?;
        let o = e.outputs();
        peak = peak.max(o.wrench.force[0]);
        u_peak = u_peak.max(o.surge_displacements[0]);
        if !o.valid() {
            invalid_time.get_or_insert(e.time());
        }
    }
    let mx = s.m_x * s.bays as f64;
    let rigid = m * BRAKING_G * G;
    Ok(BrakingRow {
        volume_fill: fill,
        baffles,
        surge_frequency: e.outputs().surge_frequencies[0],
        surge_mass_fraction: mx / m,
        liquid_mass: m,
        rigid_force: rigid,
        peak_force: peak,
        peak_over_rigid: peak / rigid,
        closed_form: 1.0 + mx / m,
        peak_surge_displacement: u_peak,
        invalid_time,
    })
}

/// Study 11.
pub fn braking_study(tick: Tick) -> Result<BrakingStudy, Error> {
    let cases: Vec<(f64, usize)> = BRAKING_FILLS
        .iter()
        .flat_map(|&f| BRAKING_BAFFLES.map(|b| (f, b)))
        .collect();
    let rows: Result<Vec<BrakingRow>, Error> = cases
        .par_iter()
        .map(|&(f, b)| {
            let r = braking_row(f, b);
            tick();
            r
        })
        .collect();
    Ok(BrakingStudy {
        tank: ROLLOVER_TANK.name(),
        tank_length: TRUCK_TANK_LENGTH,
        braking_g: BRAKING_G,
        dt: BRAKING_DT,
        rows: rows?,
    })
}

// ----------------------------------------------------------------------------------- study 12

/// Volume fills of study 12's "tip or land" table.
pub const TIP_FILLS: [f64; 3] = [0.3, 0.5, 0.8];
/// The table's steer amplitudes over each case's own first-lift steer.
pub const TIP_FACTORS: [f64; 4] = [1.0, 1.1, 1.2, 1.3];
/// The tyre models of study 12 (Magic Formula: the 315/80 R22.5 tyre at the data's dry road,
/// docs/model.md 11.1).
pub const TIP_TYRES: [Tyres; 2] = [Tyres::Linear, Tyres::MagicFormula];
/// The two runs of the time-series figure: (tyres, cargo, volume fill, factor), a tip and a
/// recovery from the table.
pub const TIP_PLOTTED: [(Tyres, LiquidModel, f64, f64); 2] = [
    (Tyres::MagicFormula, LiquidModel::Rigid, 0.8, 1.3),
    (Tyres::MagicFormula, LiquidModel::Sloshing, 0.8, 1.3),
];
/// The coarse grid of study 12's map (a subset of study 9's, whose first-lift steers are the
/// searches' first guesses): volume fills 0.1, 0.3, ..., 0.9 and frequencies 0.1, 0.3, ..., 1.5 Hz.
pub fn tip_map_grid() -> (Vec<f64>, Vec<f64>) {
    (
        (0..5).map(|i| (2 * i + 1) as f64 / 10.0).collect(),
        (0..8).map(|i| (2 * i + 1) as f64 / 10.0).collect(),
    )
}
/// The map's searches grow the first guess up to this many times before they call a cell
/// untipped (`tanker rollover --criterion tip`'s limit).
pub const TIP_MAX_FACTOR: f64 = 20.0;

/// Where a run through the lift first left the model's range of validity before it rolled over
/// (LiftOutputs::valid false for a reason other than the roll-over itself).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct LiftValidity {
    /// The first such output sample [s].
    pub time: f64,
    pub reason: &'static str,
}

/// One run of the wheel-lift model through the lane change, sampled every [`SIM_DT`].
#[derive(Debug, Clone, Serialize)]
pub struct TipRun {
    /// The amplitude over the case's first-lift steer, and the steer [rad steering wheel].
    pub factor: f64,
    pub steer: f64,
    pub end_state: EndState,
    /// Largest |phi + psi| (the body's roll against the road) up to the end or the roll-over [deg].
    pub peak_roll_deg: f64,
    /// Largest lift height [m] (both axles together) up to the end or the roll-over.
    pub max_lift_height: f64,
    pub lifts: u32,
    pub landings: u32,
    pub impact_energy_loss: f64,
    /// The first sample with a lift and the peak |a_y| of the ground point up to it [g].
    pub lift_time: Option<f64>,
    pub lift_g: f64,
    /// Whether an axle reached its friction limit at some sample (Magic Formula only).
    pub slid: bool,
    pub validity_lost: Option<LiftValidity>,
    /// Every output sample (plotted, not serialized).
    #[serde(skip)]
    pub samples: Vec<LiftOutputs>,
}

/// One case of the table: tyres, cargo and fill, its first-lift steer and its runs.
#[derive(Debug, Clone, Serialize)]
pub struct TipCase {
    pub tyres: &'static str,
    pub liquid: &'static str,
    pub volume_fill: f64,
    /// Section 9's first-lift steer of section 5's model (study 9's row), the search's guess.
    pub section9_steer: f64,
    /// The smallest steer that lifts a wheel in this model (`--criterion first-lift`) [rad].
    pub first_lift_steer: f64,
    pub runs: Vec<TipRun>,
}

impl TipCase {
    pub fn run(&self, factor: f64) -> &TipRun {
        self.runs
            .iter()
            .find(|r| r.factor == factor)
            .expect("every factor")
    }
}

/// One cell of the map: the tip threshold of a fill, frequency and cargo.
#[derive(Debug, Clone, Serialize)]
pub struct TipMapCell {
    pub volume_fill: f64,
    pub frequency: f64,
    pub liquid: &'static str,
    /// Section 9's first-lift steer (study 9's row): the search's first guess [rad].
    pub first_lift_steer: f64,
    /// The smallest steer that rolls the truck over (None: none up to `largest_steer`).
    pub tip_steer: Option<f64>,
    pub largest_steer: f64,
    /// The end state of the critical run (or of the largest amplitude's when none tipped).
    pub end_state: EndState,
    pub tip_time: Option<f64>,
    pub max_lift_height: f64,
    pub runs: usize,
    /// That run's first sample outside the model's range before a roll-over.
    pub validity_lost: Option<LiftValidity>,
}

/// Study 12: the single unit through the wheel lift (docs/model.md section 11).
#[derive(Debug, Clone, Serialize)]
pub struct TipStudy {
    pub tank: &'static str,
    pub speed: f64,
    pub steering_ratio: f64,
    pub frequency: f64,
    pub contact: &'static str,
    pub road_friction: f64,
    pub tyres_per_side: [u32; 2],
    pub cases: Vec<TipCase>,
    /// The map: the tip threshold with Magic Formula tyres over [`tip_map_grid`].
    pub map_tyres: &'static str,
    pub map: Vec<TipMapCell>,
    /// The map's wall-clock time in this run [s] and the threads it ran on (the page's reason
    /// for its coarser grid).
    pub map_seconds: f64,
    pub map_threads: usize,
}

impl TipStudy {
    pub fn case(&self, tyres: Tyres, liquid: LiquidModel, fill: f64) -> &TipCase {
        self.cases
            .iter()
            .find(|c| c.tyres == tyres.name() && c.liquid == liquid.name() && c.volume_fill == fill)
            .expect("every case")
    }

    pub fn cell(&self, fill: f64, frequency: f64, liquid: &str) -> Option<&TipMapCell> {
        self.map
            .iter()
            .find(|c| c.volume_fill == fill && c.frequency == frequency && c.liquid == liquid)
    }
}

/// The wheel-lift options of study 12: unilateral contact with `tyres` (road friction 1, the
/// default tyres per side), what `tanker rollover --contact unilateral --tyres T` runs.
fn tip_lift(tyres: Tyres) -> LiftConfig {
    LiftConfig {
        contact: Contact::Unilateral,
        tyres,
        ..LiftConfig::default()
    }
}

/// Every output sample of a run of `maneuver` on a copy of `base` from rest (the first at t = 0),
/// stepped as [`through_lift::run_through`] steps it, until the manoeuvre's end or the roll-over.
fn lift_samples(base: &LiftModel, maneuver: &Maneuver, dt: f64) -> Result<Vec<LiftOutputs>, Error> {
    let duration = tanker_slosh::rollover::dynamic::maneuver_duration(maneuver)?;
    let mut m = base.clone();
    m.set_state(0.0, [0.0; 8], Phase::Contact, Drive::default())?;
    let mut out = vec![m.outputs()];
    for _ in 0..(duration / dt).ceil() as usize {
        m.step_driven(dt, |t| Drive {
            steer: maneuver.value(t),
            ..Drive::default()
        })?;
        let o = m.outputs();
        out.push(o);
        if o.rolled_over {
            break;
        }
    }
    Ok(out)
}

/// The first sample outside the model's range before a roll-over.
fn lift_validity(samples: &[LiftOutputs]) -> Option<LiftValidity> {
    samples
        .iter()
        .find(|o| !o.valid && !o.rolled_over)
        .map(|o| LiftValidity {
            time: o.time,
            reason: o.invalid.unwrap_or("outside the range of validity"),
        })
}

/// Study 9's lane change of a cell with amplitude `steer`, as `tanker rollover` builds it.
fn tip_maneuver(common: &crate::rollover::Common, frequency: f64, steer: f64) -> Maneuver {
    Maneuver {
        frequency,
        ramp_time: common.ramp_time,
        ..Maneuver::new(common.maneuver, steer)
    }
}

/// Study 9's first-lift steer of a cell (the through-lift searches' first guess, as in
/// `tanker rollover --criterion`).
fn section9_steer(
    rollover: &RolloverStudy,
    fill: f64,
    frequency: f64,
    liquid: LiquidModel,
) -> Result<f64, Error> {
    rollover
        .row(fill, frequency, liquid.name())
        .and_then(|r| r.critical_steer)
        .ok_or_else(|| {
            tanker_slosh::ParamError::new("fill", fill, "study 9 has no threshold for this cell")
                .into()
        })
}

/// One case of the table.
fn tip_case(
    rollover: &RolloverStudy,
    tyres: Tyres,
    liquid: LiquidModel,
    fill: f64,
) -> Result<TipCase, Error> {
    let common = rollover_common(tanker_slosh::params::Preset::Paper);
    let f = maneuver::LANE_CHANGE_FREQUENCY;
    let guess = section9_steer(rollover, fill, f, liquid)?;
    let cfg = crate::rollover::config(&common, ROLLOVER_TANK, liquid, PAPER_SPEED);
    let base = LiftModel::new(cfg, tip_lift(tyres), fill)?;
    let dt = common.settings.output_step;
    let th = through_lift::critical_steer(
        &base,
        &tip_maneuver(&common, f, guess),
        Criterion::FirstLift,
        dt,
        common.settings.rel_tol.max(1e-4),
        TIP_MAX_FACTOR,
    )?;
    let first = th.critical_steer.ok_or_else(|| {
        tanker_slosh::ParamError::new("fill", fill, "no wheel lifts in the lane change")
    })?;
    let runs = TIP_FACTORS
        .iter()
        .map(|&factor| -> Result<TipRun, Error> {
            let steer = first * factor;
            let man = tip_maneuver(&common, f, steer);
            let r = through_lift::run_through(&base, &man, Criterion::FirstLift, dt)?;
            let samples = lift_samples(&base, &man, dt)?;
            Ok(TipRun {
                factor,
                steer,
                end_state: r.end_state,
                peak_roll_deg: samples
                    .iter()
                    .map(|o| (o.roll_angle + o.unit_roll).abs())
                    .fold(0.0, f64::max)
                    .to_degrees(),
                max_lift_height: r.max_lift_height,
                lifts: r.lifts,
                landings: r.landings,
                impact_energy_loss: r.impact_energy_loss,
                lift_time: r.time,
                lift_g: r.peak_a_y_g,
                slid: samples.iter().any(|o| o.sliding),
                validity_lost: lift_validity(&samples),
                samples,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(TipCase {
        tyres: tyres.name(),
        liquid: liquid.name(),
        volume_fill: fill,
        section9_steer: guess,
        first_lift_steer: first,
        runs,
    })
}

/// One cell of the map: `tanker rollover --criterion tip --contact unilateral --tyres
/// magic-formula` at the cell, and the validity of its reported run.
fn tip_map_cell(
    rollover: &RolloverStudy,
    fill: f64,
    frequency: f64,
    liquid: LiquidModel,
) -> Result<TipMapCell, Error> {
    let common = rollover_common(tanker_slosh::params::Preset::Paper);
    let guess = section9_steer(rollover, fill, frequency, liquid)?;
    let cfg = crate::rollover::config(&common, ROLLOVER_TANK, liquid, PAPER_SPEED);
    let base = LiftModel::new(cfg, tip_lift(Tyres::MagicFormula), fill)?;
    let dt = common.settings.output_step;
    let th = through_lift::critical_steer(
        &base,
        &tip_maneuver(&common, frequency, guess),
        Criterion::Tip,
        dt,
        common.settings.rel_tol.max(1e-4),
        TIP_MAX_FACTOR,
    )?;
    let reported = th.critical_steer.unwrap_or(th.largest_steer);
    let samples = lift_samples(&base, &tip_maneuver(&common, frequency, reported), dt)?;
    Ok(TipMapCell {
        volume_fill: fill,
        frequency,
        liquid: liquid.name(),
        first_lift_steer: guess,
        tip_steer: th.critical_steer,
        largest_steer: th.largest_steer,
        end_state: th.run.end_state,
        tip_time: th.run.time,
        max_lift_height: th.run.max_lift_height,
        runs: th.runs,
        validity_lost: lift_validity(&samples),
    })
}

/// The cases of study 12's table, in table order: tyres, cargo, fill.
fn tip_cases() -> Vec<(Tyres, LiquidModel, f64)> {
    let mut v = Vec::new();
    for tyres in TIP_TYRES {
        for liquid in [LiquidModel::Sloshing, LiquidModel::Rigid] {
            for fill in TIP_FILLS {
                v.push((tyres, liquid, fill));
            }
        }
    }
    v
}

/// The cells of study 12's map: fill, frequency, cargo.
fn tip_map_cells() -> Vec<(f64, f64, LiquidModel)> {
    let (fills, freqs) = tip_map_grid();
    let mut v = Vec::new();
    for &fill in &fills {
        for &f in &freqs {
            for liquid in [LiquidModel::Sloshing, LiquidModel::Rigid] {
                v.push((fill, f, liquid));
            }
        }
    }
    v
}

/// Study 12 (after study 9, whose first-lift steers are its first guesses).
pub fn tip_study(rollover: &RolloverStudy, tick: Tick) -> Result<TipStudy, Error> {
    let cases: Result<Vec<TipCase>, Error> = tip_cases()
        .par_iter()
        .map(|&(tyres, liquid, fill)| {
            let c = tip_case(rollover, tyres, liquid, fill);
            tick();
            c
        })
        .collect();
    let start = std::time::Instant::now();
    let map: Result<Vec<TipMapCell>, Error> = tip_map_cells()
        .par_iter()
        .map(|&(fill, f, liquid)| {
            let c = tip_map_cell(rollover, fill, f, liquid);
            tick();
            c
        })
        .collect();
    let map_seconds = start.elapsed().as_secs_f64();
    let lift = tip_lift(Tyres::MagicFormula);
    Ok(TipStudy {
        tank: ROLLOVER_TANK.name(),
        speed: PAPER_SPEED,
        steering_ratio: PAPER_STEERING_RATIO,
        frequency: maneuver::LANE_CHANGE_FREQUENCY,
        contact: lift.contact.name(),
        road_friction: lift.road_friction,
        tyres_per_side: [lift.tyres_per_side.front, lift.tyres_per_side.rear],
        cases: cases?,
        map_tyres: Tyres::MagicFormula.name(),
        map: map?,
        map_seconds,
        map_threads: rayon::current_num_threads(),
    })
}

// ------------------------------------------------------------------------------ study 13: tilt table

/// Study 13's volume fills.
pub const TILT_FILLS: [f64; 9] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9];
/// Study 13's tilt rate [deg/s] and slosh damping ratio: `tanker tilt`'s defaults.
pub use crate::lift::{TILT_DAMPING, TILT_RATE_DEG};

/// One fill and cargo of study 13.
#[derive(Debug, Clone, Serialize)]
pub struct TiltRow {
    pub volume_fill: f64,
    pub liquid: &'static str,
    /// The table's angle where all wheels of one side have lifted [deg] and its tangent.
    pub angle_deg: f64,
    pub tan_tilt: f64,
    /// The same truck's steady-turn threshold (section 9, vehicle mode, the default speed) [g].
    pub steady_turn_g: f64,
    /// The rigid vehicle's T / (2 h).
    pub rigid_t_over_2h: f64,
    /// Where the ramp left the wheel-lift model's range before the lift: the table's angle [deg]
    /// and why (None: valid throughout).
    pub invalid_at_deg: Option<f64>,
    pub invalid_reason: Option<&'static str>,
}

/// One fill and cargo of study 13's tractor-semitrailer (section 3's model on the tilted table).
#[derive(Debug, Clone, Serialize)]
pub struct SemitrailerTiltRow {
    pub volume_fill: f64,
    pub liquid: &'static str,
    /// The table's angle where the vehicle rolls over [deg] and its tangent.
    pub angle_deg: f64,
    pub tan_tilt: f64,
    /// Section 3's steady-turn threshold of the same loading [g].
    pub section3_g: f64,
    /// The axle that lifts first and the table's angle then [deg].
    pub first_lift_axle: Option<usize>,
    pub first_lift_angle_deg: Option<f64>,
    /// The axles lifted at the roll-over, in lifting order.
    pub lifted: Vec<usize>,
    /// What limits the answer (section 3's warnings, parameter limits); empty: nothing.
    pub warnings: Vec<String>,
}

/// Study 13: the tilt-table test (SAE J2180, ISO 16333, UN ECE R111; docs/model.md section 11.3)
/// of the paper's single unit, tank T3, over fill for sloshing and rigid cargo, against its
/// steady-turn threshold and the rigid vehicle's T / (2 h): `tanker tilt --plot`'s data; and the
/// paper's tractor-semitrailer at the same fills through section 3's model on the tilted table
/// (`tanker tilt --vehicle tractor-semitrailer`).
#[derive(Debug, Clone, Serialize)]
pub struct TiltStudy {
    pub tank: &'static str,
    pub rate_deg_s: f64,
    pub slosh_damping_ratio: f64,
    pub rows: Vec<TiltRow>,
    pub semitrailer: Vec<SemitrailerTiltRow>,
}

impl TiltStudy {
    pub fn row(&self, fill: f64, liquid: &str) -> &TiltRow {
        self.rows
            .iter()
            .find(|r| (r.volume_fill - fill).abs() < 1e-9 && r.liquid == liquid)
            .expect("study 13 row")
    }

    pub fn semitrailer_row(&self, fill: f64, liquid: &str) -> &SemitrailerTiltRow {
        self.semitrailer
            .iter()
            .find(|r| (r.volume_fill - fill).abs() < 1e-9 && r.liquid == liquid)
            .expect("study 13 tractor-semitrailer row")
    }
}

/// Runs study 13 (one `tick` per row).
pub fn tilt_study(tick: Tick) -> Result<TiltStudy, Error> {
    let cases: Vec<(LiquidModel, f64)> = [LiquidModel::Sloshing, LiquidModel::Rigid]
        .into_iter()
        .flat_map(|l| TILT_FILLS.map(|f| (l, f)))
        .collect();
    let rows = cases
        .par_iter()
        .map(|&(liquid, fill)| -> Result<TiltRow, Error> {
            let config = ModelConfig {
                tank: TankPreset::T3.section(),
                liquid,
                slosh_damping_ratio: TILT_DAMPING,
                ..ModelConfig::default()
            };
            let (t, steady_turn_g) =
                crate::lift::tilt_beside_steady_turn(config, fill, TILT_RATE_DEG.to_radians())?;
            tick();
            Ok(TiltRow {
                volume_fill: fill,
                liquid: liquid.name(),
                angle_deg: t.angle.to_degrees(),
                tan_tilt: t.tan_tilt(),
                steady_turn_g,
                rigid_t_over_2h: t.rigid_t_over_2h,
                invalid_at_deg: t.left_validity.map(|(a, _)| a.to_degrees()),
                invalid_reason: t.left_validity.map(|(_, w)| w),
            })
        })
        .collect::<Result<Vec<_>, Error>>()?;
    let semitrailer = cases
        .iter()
        .map(|&(liquid, fill)| -> Result<SemitrailerTiltRow, Error> {
            let sc = tanker_slosh::quasi_static::Scenario::new(
                SemitrailerParams::default(),
                TankPreset::T3,
                fill,
                crate::lift::semitrailer_method(liquid),
            );
            let t = tanker_slosh::rollover::tilt_table::semitrailer_tilt_table(&sc)?;
            Ok(SemitrailerTiltRow {
                volume_fill: fill,
                liquid: liquid.name(),
                angle_deg: t.angle.to_degrees(),
                tan_tilt: t.tan_tilt(),
                section3_g: t.steady_turn,
                first_lift_axle: t.first_lift.map(|(a, _)| a),
                first_lift_angle_deg: t.first_lift.map(|(_, th)| th.to_degrees()),
                lifted: t.lifted_axles(),
                warnings: t.validity(),
            })
        })
        .collect::<Result<Vec<_>, Error>>()?;
    Ok(TiltStudy {
        tank: TankPreset::T3.name(),
        rate_deg_s: TILT_RATE_DEG,
        slosh_damping_ratio: TILT_DAMPING,
        rows,
        semitrailer,
    })
}

// ------------------------------------------------------------------------------------ all studies

/// Every study's data and the claim checks: what `tanker report` plots and prints.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub thresholds: ThresholdStudy,
    pub amplification: AmplificationStudy,
    pub pendulum: PendulumStudy,
    pub centroid_paths: Vec<CentroidPath>,
    pub free_pendulum: FreePendulumStudy,
    pub forced_slosh: ForcedSloshStudy,
    pub vehicle: VehicleStudy,
    pub decline: DeclineStudy,
    pub rollover: RolloverStudy,
    pub articulated: ArticulatedStudy,
    pub braking: BrakingStudy,
    /// Study 1 on the `typical` preset (docs/model.md section 8.10).
    pub thresholds_typical: ThresholdStudy,
    /// Study 9 on the `typical` preset's single unit.
    pub rollover_typical: RolloverStudy,
    /// Study 12: through the wheel lift (docs/model.md section 11).
    pub tip: TipStudy,
    /// Study 13: the tilt table (docs/model.md section 11.3).
    pub tilt: TiltStudy,
    pub claims: Vec<Claim>,
}

/// Runs every study and checks the claims. `tick` is called once per finished case; the number of
/// cases is [`total_cases`].
pub fn run_all(tick: Tick) -> Result<Report, Error> {
    let thresholds = threshold_study()?;
    tick();
    let amplification = amplification_study();
    tick();
    let pendulum = pendulum_study(tick)?;
    let centroid_paths = centroid_paths(&[0.3, 0.6, 0.9]);
    let free_pendulum = free_pendulum_study(tick)?;
    let forced_slosh = forced_slosh_study(tick)?;
    let vehicle = vehicle_study(tick)?;
    let decline = decline_study(tick)?;
    let rollover = rollover_study(tick)?;
    let articulated = articulated_study(tick)?;
    let braking = braking_study(tick)?;
    let thresholds_typical = threshold_study_of(tanker_slosh::params::Preset::Typical)?;
    tick();
    let rollover_typical = rollover_study_of(tanker_slosh::params::Preset::Typical, tick)?;
    let tip = tip_study(&rollover, tick)?;
    let tilt = tilt_study(tick)?;
    let mut r = Report {
        thresholds,
        amplification,
        pendulum,
        centroid_paths,
        free_pendulum,
        forced_slosh,
        vehicle,
        decline,
        rollover,
        articulated,
        braking,
        thresholds_typical,
        rollover_typical,
        tip,
        tilt,
        claims: Vec::new(),
    };
    r.claims = claims(&r);
    Ok(r)
}

/// Number of `tick` calls of [`run_all`].
pub fn total_cases() -> u64 {
    let (fills, freqs) = rollover_grid();
    3 + case_counts().iter().sum::<u64>()
        + 2 * 2 * (fills.len() * freqs.len()) as u64
        + 2 * ARTICULATED_FILLS.len() as u64
        + (BRAKING_FILLS.len() * BRAKING_BAFFLES.len()) as u64
        + (tip_cases().len() + tip_map_cells().len()) as u64
        + 2 * TILT_FILLS.len() as u64
}
