//! `tanker rollover`: dynamic rollover thresholds in steer manoeuvres (docs/model.md section 9), one
//! case or a sweep over tanks, fills, speeds, steer frequencies and cargoes (in parallel, with a
//! progress bar), written as a table (CSV or JSON) and plots.
//!
//! The vehicles are chosen in [`threshold_of`]: the single-unit truck (section 5) and the tractor
//! tank-semitrailer (section 8, `tanker_slosh::rollover::articulated`).

use std::collections::HashMap;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;

use tanker_slosh::articulated::{self, ArticulatedConfig, ArticulatedParams};
use tanker_slosh::maneuver::{Maneuver, ManeuverKind, RAMP_TIME};
use tanker_slosh::params::Preset;
use tanker_slosh::quasi_static::N_COMPARTMENTS;
use tanker_slosh::rollover::articulated::Articulated;
use tanker_slosh::rollover::dynamic::{
    dynamic_threshold, liquid_name, DynamicThreshold, SingleUnit, ThresholdSettings,
};
use tanker_slosh::rollover::through_lift::{self, Criterion};
use tanker_slosh::vehicle::lift::{Contact, LiftConfig, LiftModel};
use tanker_slosh::{Inputs, LiquidModel, Model, ModelConfig, Num, PendulumSource, TankPreset};

use crate::simulate::{parse_preset, parse_source};
use crate::vehicle_file::OwnVehicle;

#[derive(clap::Args, Debug)]
pub struct RolloverArgs {
    /// single-unit | tractor-semitrailer (default: single-unit, or the kind of --vehicle-file's keys).
    #[arg(long)]
    pub vehicle: Option<String>,
    /// Your own vehicle: a .toml or .json file overriding the preset's values (keys: the single
    /// unit's TruckParams or the tractor-semitrailer's SemitrailerParams field names, README "Your
    /// own vehicle"); its keys decide the vehicle unless --vehicle names it.
    #[arg(long, value_name = "FILE")]
    pub vehicle_file: Option<PathBuf>,
    /// Parameter preset of the vehicle: paper (the paper's Table 3 truck and Table 2
    /// tractor-semitrailer, docs/model.md section 8.7). Or typical: published class data composed by a
    /// rule fixed in advance (docs/model.md section 8.10).
    #[arg(long, default_value = "paper")]
    pub preset: String,
    /// ramp-steer | step-steer | lane-change | double-lane-change | fishhook.
    #[arg(long, default_value = "lane-change")]
    pub maneuver: String,
    /// Forward speed [m/s].
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    pub speed: f64,
    /// Speeds of a sweep [m/s]: a list (15,20,25) or a range start:stop:step.
    #[arg(long)]
    pub speeds: Option<String>,
    /// Steer frequency of the lane changes [Hz].
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub frequency: f64,
    /// Steer frequencies of a sweep [Hz]: a list (0.2,0.5) or a range start:stop:step (0.1:1.5:0.1).
    #[arg(long)]
    pub frequencies: Option<String>,
    /// Paper tank T1..T5.
    #[arg(long, default_value = "T3")]
    pub tank: String,
    /// Tanks of a sweep (T1,T3,T5).
    #[arg(long)]
    pub tanks: Option<String>,
    /// Liquid volume fraction, 0..1.
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub fill: f64,
    /// Fills of a sweep (volume fractions): a list (0.2,0.5,0.8) or a range (0.1:0.9:0.1).
    #[arg(long)]
    pub fills: Option<String>,
    /// Tractor-semitrailer: the four compartments' volume fractions, front to rear (a,b,c,d);
    /// replaces --fill (the row's fill is then the tank's overall volume fraction).
    #[arg(long)]
    pub compartment_fills: Option<String>,
    /// sloshing | rigid, or both as a list (sloshing,rigid: a sweep).
    #[arg(long, default_value = "sloshing")]
    pub liquid: String,
    /// Steering ratio: road-wheel angle = steering-wheel angle / ratio (the paper presets use 20).
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    pub steering_ratio: f64,
    /// Ramp time of the ramp steer [s].
    #[arg(long, default_value_t = RAMP_TIME, allow_negative_numbers = true)]
    pub ramp_time: f64,
    /// Pendulum parameters: paper (eq 39 fit) | modal (finite-element sloshing modes).
    #[arg(long, default_value = "paper")]
    pub source: String,
    /// Slosh damping ratio zeta [-] (the paper's 0: undamped).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub damping: f64,
    /// Output step [s]: LTR and a_y are sampled there and wheel lift located between samples.
    #[arg(long, default_value_t = 0.01, allow_negative_numbers = true)]
    pub dt: f64,
    /// Relative width of the final bracket on the steer amplitude.
    #[arg(long, default_value_t = 1e-4, allow_negative_numbers = true)]
    pub rel_tol: f64,
    /// Sweep table: FILE.csv or FILE.json (default for a sweep: CSV on standard output).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write the sweep's plots (SVG) into this directory.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Machine-readable output (one case: an object; a sweep: the rows as JSON).
    #[arg(long)]
    pub json: bool,
    /// first-lift (default: the first wheel lift, section 9) | two-inch (all wheels of one side
    /// 50.8 mm off the road, NHTSA's fishhook rule) | tip (roll-over); two-inch and tip need
    /// --contact unilateral. Other than first-lift, or with the wheel-lift options, one case of
    /// the single unit, and the JSON adds `end_state` (tipped | slid | recovered).
    #[arg(long, default_value = "first-lift")]
    pub criterion: String,
    #[command(flatten)]
    pub lift: crate::lift::LiftArgs,
}

/// The vehicles of `--vehicle`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum VehicleKind {
    SingleUnit,
    TractorSemitrailer,
}

impl VehicleKind {
    pub fn name(self) -> &'static str {
        match self {
            Self::SingleUnit => "single-unit",
            Self::TractorSemitrailer => "tractor-semitrailer",
        }
    }
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "single-unit" => Ok(Self::SingleUnit),
            "tractor-semitrailer" => Ok(Self::TractorSemitrailer),
            _ => Err(format!(
                "unknown vehicle '{s}' (expected single-unit or tractor-semitrailer)"
            )),
        }
    }
}

/// Everything a sweep holds fixed.
#[derive(Debug, Clone, Copy)]
pub struct Common {
    pub vehicle: VehicleKind,
    /// The vehicle's parameter preset.
    pub preset: Preset,
    pub maneuver: ManeuverKind,
    pub steering_ratio: f64,
    pub ramp_time: f64,
    pub source: PendulumSource,
    pub damping: f64,
    pub settings: ThresholdSettings,
    /// Tractor-semitrailer: per-compartment fills (else every compartment at the case's fill).
    pub compartment_fills: Option<[f64; N_COMPARTMENTS]>,
    /// The vehicle of `--vehicle-file` (else the preset's).
    pub own: Option<OwnVehicle>,
}

impl Common {
    /// The single unit's parameters: the file's or the preset's.
    pub fn truck(&self) -> tanker_slosh::params::TruckParams {
        match self.own {
            Some(OwnVehicle::SingleUnit(t)) => t,
            _ => self.preset.truck(),
        }
    }

    /// The tractor-semitrailer's parameters: the file's or the preset's.
    pub fn articulated(&self) -> ArticulatedParams {
        match self.own {
            Some(OwnVehicle::TractorSemitrailer(v)) => v,
            _ => ArticulatedParams::preset(self.preset),
        }
    }
}

/// One case of a sweep.
#[derive(Debug, Clone, Copy)]
pub struct Case {
    pub tank: TankPreset,
    pub fill: f64,
    pub speed: f64,
    pub frequency: f64,
    pub liquid: LiquidModel,
}

/// One row of the table: the case and its threshold (or why there is none).
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    pub vehicle: &'static str,
    pub maneuver: &'static str,
    pub tank: &'static str,
    pub fill: f64,
    pub speed: f64,
    /// Steer frequency [Hz] (lane changes; the other manoeuvres do not use it).
    pub frequency: f64,
    pub liquid: &'static str,
    pub steering_ratio: f64,
    /// First slosh-mode frequency of the liquid at this fill [Hz] (also on rigid rows, for reference).
    pub slosh_frequency: f64,
    /// The pendulum parameters come from eq (39) outside its fitted box (fill height 0.4-0.9).
    pub extrapolated: bool,
    pub critical_steer: Option<f64>,
    pub road_wheel_angle: Option<f64>,
    pub threshold_g: Option<f64>,
    pub axle: Option<usize>,
    pub lift_time: Option<f64>,
    pub static_threshold_g: Option<f64>,
    pub static_steer: Option<f64>,
    pub dynamic_factor: Option<f64>,
    pub rearward_amplification: Option<f64>,
    pub runs: Option<usize>,
    /// The model stayed inside its range of validity up to the lift (docs/limits.md); false: the
    /// threshold was reached after it left it, at `invalid_time` for `invalid_limit`.
    pub valid: Option<bool>,
    /// Time of the first sample past a validity limit before the lift [s].
    pub invalid_time: Option<f64>,
    /// The limited quantity broken first (`pendulum angle |theta|`, ...).
    pub invalid_limit: Option<&'static str>,
    /// Its value there and the limit's value.
    pub invalid_value: Option<f64>,
    pub invalid_bound: Option<f64>,
    pub status: &'static str,
    pub message: String,
}

fn parse_liquid(s: &str) -> Result<LiquidModel, String> {
    match s.trim() {
        "sloshing" => Ok(LiquidModel::Sloshing),
        "rigid" => Ok(LiquidModel::Rigid),
        other => Err(format!(
            "unknown liquid model '{other}' (expected sloshing or rigid)"
        )),
    }
}

fn parse_tank(s: &str) -> Result<TankPreset, String> {
    TankPreset::parse(s.trim()).ok_or_else(|| {
        format!(
            "unknown tank '{}' (expected T1, T2, T3, T4 or T5)",
            s.trim()
        )
    })
}

/// A list `a,b,c` or an inclusive range `start:stop:step` of numbers, each checked by `check`.
pub fn parse_values(
    name: &str,
    s: &str,
    check: impl Fn(f64) -> Result<(), String>,
) -> Result<Vec<f64>, String> {
    let num = |t: &str| -> Result<f64, String> {
        let t = t.trim();
        t.parse::<f64>()
            .map_err(|_| format!("--{name}: '{t}' is not a number"))
    };
    let values = if s.contains(':') {
        let parts: Vec<&str> = s.split(':').collect();
        if parts.len() != 3 {
            return Err(format!("--{name}: a range is start:stop:step, got '{s}'"));
        }
        let (a, b, h) = (num(parts[0])?, num(parts[1])?, num(parts[2])?);
        if !(a.is_finite() && b.is_finite() && h.is_finite() && h > 0.0 && b >= a) {
            return Err(format!(
                "--{name}: range '{s}' needs finite start <= stop and step > 0"
            ));
        }
        let n = ((b - a) / h + 1e-9).floor() as usize;
        if n > 100_000 {
            return Err(format!("--{name}: range '{s}' has more than 100000 values"));
        }
        // Round to the step's decimals so that 0.1:1.5:0.1 gives 0.3, not 0.30000000000000004.
        (0..=n)
            .map(|i| ((a + i as f64 * h) * 1e12).round() / 1e12)
            .collect()
    } else {
        s.split(',')
            .filter(|t| !t.trim().is_empty())
            .map(num)
            .collect::<Result<Vec<_>, _>>()?
    };
    if values.is_empty() {
        return Err(format!("--{name}: no values in '{s}'"));
    }
    for &v in &values {
        check(v).map_err(|e| format!("--{name}: {e}"))?;
    }
    Ok(values)
}

fn positive(v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("{} must be finite and > 0", Num(v)))
    }
}

fn fraction(v: f64) -> Result<(), String> {
    if (0.0..=1.0).contains(&v) {
        Ok(())
    } else {
        Err(format!(
            "fill {} must lie in [0, 1] (volume fraction)",
            Num(v)
        ))
    }
}

/// The model configuration of a case (vehicle mode).
pub fn config(common: &Common, tank: TankPreset, liquid: LiquidModel, speed: f64) -> ModelConfig {
    ModelConfig {
        tank: tank.section(),
        liquid,
        speed,
        steering_ratio: common.steering_ratio,
        pendulum_source: common.source,
        slosh_damping_ratio: common.damping,
        truck: common.truck(),
        ..ModelConfig::default()
    }
}

/// Models built once per tank and cargo (a modal pendulum table is shared by its clones).
pub struct Bases {
    models: HashMap<(&'static str, bool), Model>,
}

impl Bases {
    pub fn new(common: &Common, cases: &[Case]) -> Result<Self, String> {
        let mut models = HashMap::new();
        for c in cases {
            for liquid in [c.liquid, LiquidModel::Sloshing] {
                let key = (c.tank.name(), liquid == LiquidModel::Rigid);
                if let std::collections::hash_map::Entry::Vacant(e) = models.entry(key) {
                    let cfg = config(common, c.tank, liquid, c.speed);
                    e.insert(
                        Model::with_inputs(
                            cfg,
                            Inputs {
                                fill: c.fill,
                                ..Inputs::default()
                            },
                        )
                        .map_err(|e| e.to_string())?,
                    );
                }
            }
        }
        Ok(Self { models })
    }

    /// The model of a case, at rest.
    fn model(&self, common: &Common, c: &Case, liquid: LiquidModel) -> Result<Model, String> {
        let mut m = self.models[&(c.tank.name(), liquid == LiquidModel::Rigid)].clone();
        m.set_config(config(common, c.tank, liquid, c.speed))
            .map_err(|e| e.to_string())?;
        m.set_inputs(Inputs {
            fill: c.fill,
            ..Inputs::default()
        })
        .map_err(|e| e.to_string())?;
        m.reset();
        Ok(m)
    }
}

/// The dynamic threshold of a case on the chosen vehicle: the one place that knows the vehicles.
pub fn threshold_of(common: &Common, bases: &Bases, c: &Case) -> Result<DynamicThreshold, String> {
    let maneuver = Maneuver {
        frequency: c.frequency,
        ramp_time: common.ramp_time,
        ..Maneuver::new(common.maneuver, 1.0)
    };
    match common.vehicle {
        VehicleKind::SingleUnit => {
            let mut v =
                SingleUnit::new(bases.model(common, c, c.liquid)?).map_err(|e| e.to_string())?;
            dynamic_threshold(&mut v, &maneuver, &common.settings).map_err(|e| e.to_string())
        }
        VehicleKind::TractorSemitrailer => {
            let cfg = ArticulatedConfig {
                tank: c.tank.section(),
                liquid: c.liquid,
                speed: c.speed,
                steering_ratio: common.steering_ratio,
                pendulum_source: common.source,
                slosh_damping_ratio: common.damping,
                vehicle: common.articulated(),
                ..ArticulatedConfig::default()
            };
            let inputs = articulated::Inputs {
                fills: common.compartment_fills.unwrap_or([c.fill; N_COMPARTMENTS]),
                ..articulated::Inputs::default()
            };
            let model = articulated::Model::with_inputs(cfg, inputs).map_err(|e| e.to_string())?;
            let mut v = Articulated::new(model).map_err(|e| e.to_string())?;
            dynamic_threshold(&mut v, &maneuver, &common.settings).map_err(|e| e.to_string())
        }
    }
}

/// The warning limits of docs/limits.md the cases break (speed, tank, vehicle), each once on stderr.
fn warn_limits(common: &Common, list: &[Case]) {
    let mut warned = tanker_slosh::params::WarnOnce::default();
    for c in list {
        let breaches = match common.vehicle {
            VehicleKind::SingleUnit => config(common, c.tank, c.liquid, c.speed).warnings(),
            VehicleKind::TractorSemitrailer => ArticulatedConfig {
                tank: c.tank.section(),
                speed: c.speed,
                vehicle: common.articulated(),
                ..ArticulatedConfig::default()
            }
            .warnings(),
        };
        for b in breaches {
            if warned.first(b.limit) {
                eprintln!("tanker: warning: {b}");
            }
        }
    }
}

/// The row of a case (errors go into its status and message).
pub fn row_of(common: &Common, bases: &Bases, c: &Case) -> Row {
    let sloshing = bases.model(common, c, LiquidModel::Sloshing);
    let slosh_frequency = sloshing
        .as_ref()
        .map(|m| m.pendulum().frequency_hz())
        .unwrap_or(f64::NAN);
    let extrapolated = c.liquid == LiquidModel::Sloshing
        && sloshing.as_ref().is_ok_and(|m| m.pendulum().extrapolated);
    let r = threshold_of(common, bases, c);
    let ok = r.as_ref().ok();
    Row {
        vehicle: common.vehicle.name(),
        maneuver: common.maneuver.name(),
        tank: c.tank.name(),
        fill: c.fill,
        speed: c.speed,
        frequency: c.frequency,
        liquid: liquid_name(c.liquid),
        steering_ratio: common.steering_ratio,
        slosh_frequency,
        extrapolated,
        critical_steer: ok.map(|t| t.critical_steer),
        road_wheel_angle: ok.map(|t| t.critical_steer / common.steering_ratio),
        threshold_g: ok.map(|t| t.threshold_g),
        axle: ok.map(|t| t.axle),
        lift_time: ok.map(|t| t.lift_time),
        static_threshold_g: ok.map(|t| t.static_threshold_g),
        static_steer: ok.and_then(|t| t.static_steer),
        dynamic_factor: ok.map(|t| t.dynamic_factor),
        rearward_amplification: ok.and_then(|t| t.rearward_amplification),
        runs: ok.map(|t| t.runs),
        valid: ok.map(|t| t.valid),
        invalid_time: ok.and_then(|t| t.validity_lost).map(|l| l.time),
        invalid_limit: ok.and_then(|t| t.validity_lost).map(|l| l.limit),
        invalid_value: ok.and_then(|t| t.validity_lost).map(|l| l.value),
        invalid_bound: ok.and_then(|t| t.validity_lost).map(|l| l.bound),
        status: if ok.is_some() { "ok" } else { "error" },
        message: r.err().unwrap_or_default(),
    }
}

/// Runs every case in parallel; rows in the order of `cases`; `tick` after each case.
pub fn sweep(
    common: &Common,
    cases: &[Case],
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<Row>, String> {
    let bases = Bases::new(common, cases)?;
    Ok(cases
        .par_iter()
        .map(|c| {
            let r = row_of(common, &bases, c);
            tick();
            r
        })
        .collect())
}

/// The full factorial of the lists, tank-major, then fill, speed, frequency, cargo.
pub fn cases(
    tanks: &[TankPreset],
    fills: &[f64],
    speeds: &[f64],
    frequencies: &[f64],
    liquids: &[LiquidModel],
) -> Vec<Case> {
    let mut out = Vec::new();
    for &tank in tanks {
        for &fill in fills {
            for &speed in speeds {
                for &frequency in frequencies {
                    for &liquid in liquids {
                        out.push(Case {
                            tank,
                            fill,
                            speed,
                            frequency,
                            liquid,
                        });
                    }
                }
            }
        }
    }
    out
}

/// Exits quietly when standard output is a closed pipe (`tanker rollover ... | head`).
fn quiet_on_broken_pipe(e: std::io::Error) -> String {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    format!("write failed: {e}")
}

fn write_csv(rows: &[Row], w: impl Write) -> Result<(), String> {
    let mut out = csv::Writer::from_writer(w);
    for r in rows {
        out.serialize(r).map_err(|e| match e.into_kind() {
            csv::ErrorKind::Io(io) => quiet_on_broken_pipe(io),
            other => format!("{other:?}"),
        })?;
    }
    out.flush().map_err(quiet_on_broken_pipe)
}

fn write_table(rows: &[Row], out: Option<&Path>, json: bool) -> Result<(), String> {
    match out {
        Some(p) => {
            let ext = p
                .extension()
                .and_then(|e| e.to_str())
                .unwrap_or("")
                .to_ascii_lowercase();
            let f = std::fs::File::create(p)
                .map_err(|e| format!("cannot write {}: {e}", p.display()))?;
            match ext.as_str() {
                "csv" => write_csv(rows, std::io::BufWriter::new(f)),
                "json" => {
                    let text = serde_json::to_string_pretty(rows).map_err(|e| e.to_string())?;
                    let mut w = std::io::BufWriter::new(f);
                    writeln!(w, "{text}")
                        .and_then(|_| w.flush())
                        .map_err(|e| format!("cannot write {}: {e}", p.display()))
                }
                _ => Err(format!(
                    "{}: unsupported table type (expected .csv or .json)",
                    p.display()
                )),
            }
        }
        None if json => {
            let text = serde_json::to_string_pretty(rows).map_err(|e| e.to_string())?;
            let mut w = std::io::stdout().lock();
            writeln!(w, "{text}")
                .and_then(|_| w.flush())
                .map_err(quiet_on_broken_pipe)
        }
        None => write_csv(rows, std::io::stdout().lock()),
    }
}

/// The JSON object of one case.
fn case_json(row: &Row) -> serde_json::Value {
    serde_json::to_value(row).expect("row serializes")
}

fn print_text(row: &Row) -> Result<(), String> {
    let f = |v: Option<f64>, d: usize| v.map_or("-".to_string(), |x| format!("{x:.d$}"));
    let mut s = String::new();
    let freq = if ManeuverKind::parse(row.maneuver).is_some_and(|k| k.uses_frequency()) {
        format!(" at {} Hz", Num(row.frequency))
    } else {
        String::new()
    };
    s.push_str(&format!(
        "dynamic rollover threshold (docs/model.md section 9): {} truck, {}{freq}, {} m/s, {} at fill {} (volume), {} cargo\n",
        row.vehicle,
        row.maneuver,
        Num(row.speed),
        row.tank,
        Num(row.fill),
        row.liquid
    ));
    s.push_str(&format!(
        "  critical steer          {} rad steering wheel ({} rad road wheel, ratio {})\n",
        f(row.critical_steer, 5),
        f(row.road_wheel_angle, 5),
        Num(row.steering_ratio)
    ));
    s.push_str(&format!(
        "  threshold               {} g (peak |a_y| up to the lift)\n",
        f(row.threshold_g, 4)
    ));
    s.push_str(&format!(
        "  wheel lift              axle {} at t = {} s\n",
        row.axle.map_or("-".into(), |a| a.to_string()),
        f(row.lift_time, 4)
    ));
    if row.vehicle == VehicleKind::SingleUnit.name() {
        s.push_str(&format!(
            "  static threshold        {} g (steady turn with LTR = 1, steer {} rad)\n",
            f(row.static_threshold_g, 4),
            f(row.static_steer, 4)
        ));
    } else {
        s.push_str(&format!(
            "  static threshold        {} g (section 3's quasi-static first lift-off)\n",
            f(row.static_threshold_g, 4)
        ));
    }
    s.push_str(&match (row.valid, row.invalid_time, row.invalid_limit) {
        (Some(false), Some(t), Some(what)) => format!(
            "  validity                INVALID before the lift: {what} = {} above {} from t = {t:.4} s (docs/limits.md)\n",
            f(row.invalid_value.map(f64::abs), 4),
            row.invalid_bound.map_or("-".to_string(), |b| Num(b).to_string())
        ),
        (Some(true), _, _) => "  validity                valid up to the lift\n".into(),
        _ => "  validity                -\n".into(),
    });
    s.push_str(&format!(
        "  dynamic factor          {}\n",
        f(row.dynamic_factor, 4)
    ));
    s.push_str(&format!(
        "  rearward amplification  {}\n",
        match row.rearward_amplification {
            Some(v) => format!("{v:.4}"),
            None if row.vehicle == VehicleKind::SingleUnit.name() =>
                "none (a single unit has no trailer)".into(),
            None => "none (lane changes only)".into(),
        }
    ));
    // Rigid cargo does not slosh: its row keeps the liquid's frequency for reference (CSV, JSON),
    // the text printed for a person does not.
    if row.liquid != liquid_name(LiquidModel::Rigid) {
        s.push_str(&format!(
            "  slosh frequency         {:.4} Hz\n",
            row.slosh_frequency
        ));
    }
    let mut w = std::io::stdout().lock();
    w.write_all(s.as_bytes())
        .and_then(|_| w.flush())
        .map_err(quiet_on_broken_pipe)
}

/// One case through the wheel lift: section 9's first-lift threshold of section 5's model (the
/// usual row, and the first guess), then the criterion's threshold on the wheel-lift model and the
/// end state of its critical run.
fn through_lift_case(
    common: &Common,
    c: &Case,
    lift: LiftConfig,
    criterion: Criterion,
    args: &RolloverArgs,
) -> Result<(), String> {
    let bases = Bases::new(common, std::slice::from_ref(c))?;
    let row = row_of(common, &bases, c);
    warn_extrapolated(std::slice::from_ref(&row));
    let guess = row
        .critical_steer
        .or(row.static_steer)
        .filter(|g| g.is_finite() && *g > 0.0)
        .unwrap_or(1.0);
    let base = LiftModel::new(config(common, c.tank, c.liquid, c.speed), lift, c.fill)
        .map_err(|e| e.to_string())?;
    crate::lift::print_cornering_stiffness(&base);
    let maneuver = Maneuver {
        frequency: c.frequency,
        ramp_time: common.ramp_time,
        ..Maneuver::new(common.maneuver, guess)
    };
    let th = through_lift::critical_steer(
        &base,
        &maneuver,
        criterion,
        common.settings.output_step,
        common.settings.rel_tol.max(1e-4),
        20.0,
    )
    .map_err(|e| e.to_string())?;
    let r = &th.run;
    let detail = serde_json::json!({
        "criterion": criterion.name(),
        "contact": lift.contact.name(),
        "tyres": lift.tyres.name(),
        "road_friction": lift.road_friction,
        "critical_steer": th.critical_steer,
        "safe_steer": th.safe_steer,
        "largest_steer": th.largest_steer,
        "threshold_g": th.critical_steer.map(|_| r.peak_a_y_g),
        "time": r.time,
        "end_state": r.end_state.name(),
        "max_lift_height": r.max_lift_height,
        "lifts": r.lifts,
        "landings": r.landings,
        "impact_energy_loss": r.impact_energy_loss,
        "runs": th.runs,
    });
    if args.json {
        let mut v = case_json(&row);
        v["end_state"] = serde_json::json!(r.end_state.name());
        v["through_lift"] = detail;
        let text = serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?;
        let mut w = std::io::stdout().lock();
        return writeln!(w, "{text}")
            .and_then(|_| w.flush())
            .map_err(quiet_on_broken_pipe);
    }
    if row.status == "ok" {
        print_text(&row)?;
    }
    let what = match criterion {
        Criterion::FirstLift => "first wheel lift",
        Criterion::TwoInch => "all wheels of one side 50.8 mm off the road",
        Criterion::Tip => "roll-over",
    };
    let mut s = format!(
        "through the lift (docs/model.md 11.3): contact {}, tyres {}, road friction {}; criterion {} ({what})\n",
        lift.contact.name(),
        lift.tyres.name(),
        Num(lift.road_friction),
        criterion.name()
    );
    match th.critical_steer {
        Some(a) => s.push_str(&format!(
            "  critical steer          {a:.5} rad steering wheel (largest safe {:.5})\n  threshold               {:.4} g (peak |a_y| up to the event at t = {:.2} s)\n",
            th.safe_steer,
            r.peak_a_y_g,
            r.time.unwrap_or(f64::NAN)
        )),
        None => s.push_str(&format!(
            "  critical steer          none up to {:.5} rad (20 times the first guess)\n",
            th.largest_steer
        )),
    }
    s.push_str(&format!(
        "  end state               {} ({} lift(s), {} landing(s), largest lift {:.4} m, impact loss {:.1} J)\n",
        r.end_state.name(),
        r.lifts,
        r.landings,
        r.max_lift_height,
        r.impact_energy_loss
    ));
    let mut w = std::io::stdout().lock();
    w.write_all(s.as_bytes())
        .and_then(|_| w.flush())
        .map_err(quiet_on_broken_pipe)
}

/// One warning on standard error for the sloshing cases whose eq (39) fit is extrapolated.
fn warn_extrapolated(rows: &[Row]) {
    let n = rows.iter().filter(|r| r.extrapolated).count();
    if n > 0 {
        eprintln!(
            "tanker: warning: {n} sloshing case(s) lie outside the fitted box of eq (39) (fill height 0.4-0.9, \
             a/b 1-2); the fit is extrapolated (--source modal is exact at any fill)"
        );
    }
}

pub fn run(args: &RolloverArgs) -> Result<(), String> {
    let lift = args.lift.config()?;
    let criterion = Criterion::from_name(&args.criterion).ok_or_else(|| {
        format!(
            "--criterion {}: expected first-lift, two-inch or tip",
            args.criterion
        )
    })?;
    if criterion != Criterion::FirstLift && lift.contact != Contact::Unilateral {
        return Err(format!(
            "--criterion {}: needs --contact unilateral (with bilateral contact no wheel leaves the road)",
            args.criterion
        ));
    }
    let through_lift = criterion != Criterion::FirstLift || !crate::lift::is_section_5(&lift);
    let named = args
        .vehicle
        .as_deref()
        .map(VehicleKind::parse)
        .transpose()?;
    let preset = parse_preset(&args.preset)?;
    let own = match &args.vehicle_file {
        Some(p) => Some(crate::vehicle_file::load(
            p,
            named,
            VehicleKind::SingleUnit,
            preset,
        )?),
        None => None,
    };
    let vehicle = own
        .map(|o| o.kind())
        .or(named)
        .unwrap_or(VehicleKind::SingleUnit);
    let maneuver = ManeuverKind::parse(&args.maneuver)
        .filter(|k| ManeuverKind::ROLLOVER.contains(k))
        .ok_or_else(|| {
            format!(
                "unknown maneuver '{}' (expected {})",
                args.maneuver,
                ManeuverKind::names(&ManeuverKind::ROLLOVER)
            )
        })?;
    positive(args.steering_ratio).map_err(|e| format!("--steering-ratio: {e}"))?;
    positive(args.ramp_time).map_err(|e| format!("--ramp-time: {e}"))?;
    if !(args.damping.is_finite() && args.damping >= 0.0) {
        return Err(format!(
            "--damping: {} must be finite and >= 0",
            args.damping
        ));
    }
    let settings = ThresholdSettings {
        output_step: args.dt,
        rel_tol: args.rel_tol,
        ..ThresholdSettings::default()
    };
    settings.validate().map_err(|e| {
        format!(
            "--{}",
            e.to_string().replace("output_step", "dt").replace('_', "-")
        )
    })?;
    let compartment_fills =
        match &args.compartment_fills {
            None => None,
            Some(_) if vehicle != VehicleKind::TractorSemitrailer => return Err(
                "--compartment-fills needs --vehicle tractor-semitrailer (the single unit has one \
                 tank: use --fill)"
                    .into(),
            ),
            Some(_) if args.fills.is_some() => {
                return Err("--compartment-fills and --fills exclude each other".into())
            }
            Some(s) => {
                let v = parse_values("compartment-fills", s, fraction)?;
                let arr: [f64; N_COMPARTMENTS] = v.as_slice().try_into().map_err(|_| {
                    format!(
                    "--compartment-fills: expected {N_COMPARTMENTS} values (front to rear), got {}",
                    v.len()
                )
                })?;
                Some(arr)
            }
        };
    let common = Common {
        vehicle,
        preset,
        maneuver,
        steering_ratio: args.steering_ratio,
        ramp_time: args.ramp_time,
        source: parse_source(&args.source)?,
        damping: args.damping,
        settings,
        compartment_fills,
        own,
    };
    let tanks: Vec<TankPreset> = match &args.tanks {
        Some(t) => t
            .split(',')
            .filter(|s| !s.trim().is_empty())
            .map(parse_tank)
            .collect::<Result<_, _>>()?,
        None => vec![parse_tank(&args.tank)?],
    };
    if tanks.is_empty() {
        return Err("--tanks: no tanks given".into());
    }
    let fills = match (&args.fills, compartment_fills) {
        (Some(s), _) => parse_values("fills", s, fraction)?,
        // The row's fill: the tank's overall volume fraction (compartments weighted by length).
        (None, Some(f)) => {
            let len = common.articulated().roll.compartment_lengths();
            let total: f64 = len.iter().sum();
            vec![(0..N_COMPARTMENTS).map(|i| f[i] * len[i]).sum::<f64>() / total]
        }
        (None, None) => parse_values("fill", &args.fill.to_string(), fraction)?,
    };
    let speeds = match &args.speeds {
        Some(s) => parse_values("speeds", s, positive)?,
        None => parse_values("speed", &args.speed.to_string(), positive)?,
    };
    let frequencies = match &args.frequencies {
        Some(s) => parse_values("frequencies", s, positive)?,
        None => parse_values("frequency", &args.frequency.to_string(), positive)?,
    };
    let liquids: Vec<LiquidModel> = args
        .liquid
        .split(',')
        .map(parse_liquid)
        .collect::<Result<_, _>>()?;
    let list = cases(&tanks, &fills, &speeds, &frequencies, &liquids);
    warn_limits(&common, &list);
    let is_sweep = list.len() > 1 || args.out.is_some() || args.plot.is_some();
    if through_lift {
        if vehicle != VehicleKind::SingleUnit {
            crate::lift::refuse_articulated(&lift)?;
            return Err("--criterion two-inch and tip are built for the single unit only so far (docs/model.md 11.3)".into());
        }
        if is_sweep {
            return Err("--criterion other than first-lift and the wheel-lift options take one case so far (no sweep, --out or --plot)".into());
        }
        return through_lift_case(&common, &list[0], lift, criterion, args);
    }
    if !is_sweep {
        let bases = Bases::new(&common, &list)?;
        let row = row_of(&common, &bases, &list[0]);
        warn_extrapolated(std::slice::from_ref(&row));
        if row.status != "ok" {
            return Err(row.message);
        }
        return if args.json {
            let text = serde_json::to_string_pretty(&case_json(&row)).map_err(|e| e.to_string())?;
            let mut w = std::io::stdout().lock();
            writeln!(w, "{text}")
                .and_then(|_| w.flush())
                .map_err(quiet_on_broken_pipe)
        } else {
            print_text(&row)
        };
    }
    let bar = if std::io::stderr().is_terminal() {
        let b = ProgressBar::new(list.len() as u64);
        b.set_style(
            ProgressStyle::with_template(
                "{spinner} rollover [{bar:40}] {pos}/{len} {elapsed} eta {eta}",
            )
            .map_err(|e| e.to_string())?
            .progress_chars("=> "),
        );
        b
    } else {
        ProgressBar::hidden()
    };
    let tick = || bar.inc(1);
    let rows = sweep(&common, &list, &tick)?;
    bar.finish_and_clear();
    if let Some(dir) = &args.plot {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        crate::report::figures::rollover_figures(&rows, dir)?;
    }
    if args.out.is_some() || args.plot.is_none() {
        write_table(&rows, args.out.as_deref(), args.json)?;
    }
    warn_extrapolated(&rows);
    let failed: Vec<&Row> = rows.iter().filter(|r| r.status != "ok").collect();
    if let Some(first) = failed.first() {
        return Err(format!(
            "{} of {} cases failed (first: {} fill {} at {} m/s, {} Hz, {}: {})",
            failed.len(),
            rows.len(),
            first.tank,
            Num(first.fill),
            Num(first.speed),
            Num(first.frequency),
            first.liquid,
            first.message
        ));
    }
    Ok(())
}
