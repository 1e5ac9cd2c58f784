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

// Studies 10-13, each in its own file.
mod articulated;
pub use articulated::*;
mod braking;
pub use braking::*;
mod tip_or_land;
pub use tip_or_land::*;
mod tilt_table;
pub use tilt_table::*;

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
