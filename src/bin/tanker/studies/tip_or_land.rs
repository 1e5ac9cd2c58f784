//! The report's study 12: tip or land (docs/model.md section 11), the single unit through the wheel
//! lift in study 9's lane change, and study 9's map redrawn for the tip. The module's conventions
//! are the parent's ([`super`]).

use super::*;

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
pub(super) fn tip_cases() -> Vec<(Tyres, LiquidModel, f64)> {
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
pub(super) fn tip_map_cells() -> Vec<(f64, f64, LiquidModel)> {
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
