//! `tanker simulate`: runs one maneuver through the model core and writes the FMU outputs as CSV.

use std::io::Write;

use crate::vehicle_file::OwnVehicle;
use tanker_slosh::articulated::ArticulatedParams;
use tanker_slosh::maneuver::{self, InputTable, Maneuver, ManeuverKind};
use tanker_slosh::outputs::OUTPUTS;
use tanker_slosh::params::{Num, Preset, WarnOnce};
use tanker_slosh::{
    Inputs, LiquidModel, Mode, Model, ModelConfig, PendulumSource, TankPreset, TankSection,
};

#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    /// single-unit (the paper's truck, section 5) | tractor-semitrailer (section 8); default:
    /// single-unit, or the kind of --vehicle-file's keys.
    #[arg(long)]
    pub vehicle: Option<String>,
    /// Your own vehicle: a .toml or .json file overriding the preset's values (keys: the single
    /// unit's TruckParams or the tractor-semitrailer's SemitrailerParams field names, README "Your
    /// own vehicle"); its keys decide the vehicle unless --vehicle names it.
    #[arg(long, value_name = "FILE")]
    pub vehicle_file: Option<std::path::PathBuf>,
    /// Parameter preset of the vehicle: paper (the paper's Table 3 truck and Table 2
    /// tractor-semitrailer, docs/model.md section 8.7). Or typical: published class data composed by a
    /// rule fixed in advance (docs/model.md section 8.10).
    #[arg(long, default_value = "paper")]
    pub preset: String,
    /// Tractor-semitrailer: volume fraction of each compartment, front to rear (e.g.
    /// 0.8,0,0.8,0.5); without it every compartment takes --fill.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub fills: Option<Vec<f64>>,
    /// vehicle | roll_plane | tank (default: vehicle; tank for the forced maneuver).
    #[arg(long)]
    pub mode: Option<String>,
    #[command(flatten)]
    pub tank: TankArgs,
    /// circle | serpentine | step | forced | file (the inputs from --input), or a section 9 steer
    /// manoeuvre (ramp-steer, step-steer, lane-change at 0.5 Hz, double-lane-change, fishhook)
    /// with --steer as its amplitude.
    #[arg(long, default_value = "circle")]
    pub maneuver: String,
    /// With --maneuver file: a CSV file with a header naming the columns `time` [s] and `steer`
    /// [rad] and/or `a_y` [m/s^2] (a `name [unit]` header is accepted), one sample per row; the
    /// inputs are interpolated linearly and held after the last row. The tractor-semitrailer also
    /// takes its fills by column: `fill` (every compartment) and/or `fill_1`..`fill_4`.
    #[arg(long)]
    pub input: Option<std::path::PathBuf>,
    /// Write the units in the CSV header, as `name [unit]` (e.g. `roll_angle [rad]`).
    #[arg(long)]
    pub units: bool,
    /// Steer frequency of the lane changes (lane-change, double-lane-change, fishhook) [Hz].
    #[arg(long, default_value_t = tanker_slosh::maneuver::LANE_CHANGE_FREQUENCY, allow_negative_numbers = true)]
    pub frequency: f64,
    /// Steer amplitude [rad] (vehicle mode); road-wheel angle = steer / steering ratio, so with the
    /// default ratio 20 it is a steering-wheel angle (the paper's 0.1 rad circle).
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    pub steer: f64,
    /// Lateral-acceleration amplitude [m/s^2] for circle/serpentine/step in roll_plane and tank modes.
    #[arg(long, default_value_t = 0.2 * 9.81, allow_negative_numbers = true)]
    pub accel: f64,
    /// Steering ratio: road-wheel angle = steer / ratio (default 20, a truck's, as the paper presets;
    /// 1 makes --steer a road-wheel angle, the FMU's default).
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    pub steering_ratio: f64,
    /// Forward speed [m/s].
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    pub speed: f64,
    /// sloshing | rigid (rigid: the ordinary truck, liquid fixed at its static centroid).
    #[arg(long, default_value = "sloshing")]
    pub liquid: String,
    /// Pendulum parameters: paper (eq 39 fit) | modal (finite-element sloshing modes).
    #[arg(long, default_value = "paper")]
    pub source: String,
    /// Slosh damping ratio zeta [-].
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub damping: f64,
    /// Tank length [m] (default 5.3 m for the single unit, the vehicle's tank_length for the
    /// tractor-semitrailer: 12 m in the paper preset).
    #[arg(long, allow_negative_numbers = true)]
    pub tank_length: Option<f64>,
    /// Liquid density [kg/m^3] (default 1000, or the --vehicle-file's tractor-semitrailer
    /// liquid_density).
    #[arg(long, allow_negative_numbers = true)]
    pub density: Option<f64>,
    /// Simulated time [s].
    #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
    pub duration: f64,
    /// Output interval [s] (inputs are held constant over each interval).
    #[arg(long, default_value_t = 0.01, allow_negative_numbers = true)]
    pub dt: f64,
    /// Integrator relative tolerance (the tractor-semitrailer then steps with the adaptive pair
    /// instead of its default exponential stepper, docs/model.md section 8.8).
    #[arg(long, allow_negative_numbers = true)]
    pub tolerance: Option<f64>,
    /// Largest internal integrator step [s].
    #[arg(long, allow_negative_numbers = true)]
    pub max_step: Option<f64>,
    /// Output CSV file (default: standard output).
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
    #[command(flatten)]
    pub lift: crate::lift::LiftArgs,
    /// With --contact unilateral or --tyres magic-formula: also write an SVG of the roll angles,
    /// the lift height per axle and the LTR against time.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<std::path::PathBuf>,
}

/// The tank and its fill, shared by the subcommands that take one.
#[derive(clap::Args, Debug)]
pub struct TankArgs {
    /// Paper tank T1..T5 (default T3), or custom (--a/--b, default T3's axes); --a/--b override it.
    #[arg(long, default_value = "T3")]
    pub tank: String,
    /// Tank horizontal semi-axis a [m] (with --b).
    #[arg(long, requires = "b", allow_negative_numbers = true)]
    pub a: Option<f64>,
    /// Tank vertical semi-axis b [m] (with --a).
    #[arg(long, requires = "a", allow_negative_numbers = true)]
    pub b: Option<f64>,
    /// Liquid volume fraction, 0..1.
    #[arg(long, default_value_t = 0.6, allow_negative_numbers = true)]
    pub fill: f64,
}

impl TankArgs {
    /// The tank section from --tank or --a/--b.
    pub fn section(&self) -> Result<TankSection, String> {
        match (self.a, self.b) {
            (Some(a), Some(b)) => TankSection::new(a, b).map_err(|e| e.to_string()),
            _ if self.tank.eq_ignore_ascii_case("custom") => Ok(TankPreset::T3.section()),
            _ => TankPreset::parse(&self.tank)
                .map(TankPreset::section)
                .ok_or_else(|| {
                    format!(
                        "unknown tank '{}' (expected T1, T2, T3, T4, T5 or custom)",
                        self.tank
                    )
                }),
        }
    }
}

/// Parses a parameter preset name (`paper` or `typical`).
pub fn parse_preset(s: &str) -> Result<Preset, String> {
    Preset::parse(s).map_err(|e| format!("--preset: {e}"))
}

/// Parses a pendulum source name: `paper` or `modal`.
pub fn parse_source(s: &str) -> Result<PendulumSource, String> {
    PendulumSource::parse(s)
        .ok_or_else(|| format!("unknown source '{s}' (expected paper or modal)"))
}

/// Parses a mode name as the interfaces spell it.
pub fn parse_mode(s: &str) -> Result<Mode, String> {
    Mode::ALL
        .into_iter()
        .find(|m| m.name() == s)
        .ok_or_else(|| format!("unknown mode '{s}' (expected vehicle, roll_plane or tank)"))
}

/// The manoeuvre of --maneuver (None: `file`), the one list of both vehicles.
fn parse_maneuver(s: &str) -> Result<Option<ManeuverKind>, String> {
    if s == "file" {
        return Ok(None);
    }
    ManeuverKind::parse(s).map(Some).ok_or_else(|| {
        format!(
            "unknown maneuver '{s}' (expected {} or file)",
            ManeuverKind::names(&ManeuverKind::ALL)
        )
    })
}

/// The --input table of `--maneuver file` (both vehicles).
fn input_table(args: &SimulateArgs, file: bool) -> Result<Option<InputFile>, String> {
    match (&args.input, file) {
        (Some(p), true) => Ok(Some(read_input(p)?)),
        (None, true) => {
            Err("--maneuver file needs --input FILE.csv (columns time, steer and/or a_y)".into())
        }
        (Some(_), false) => Err("--input FILE needs --maneuver file".into()),
        (None, false) => Ok(None),
    }
}

/// The manoeuvre with its amplitude and --frequency.
fn maneuver_of(args: &SimulateArgs, kind: ManeuverKind, mode: Mode) -> Maneuver {
    let amplitude = if mode == Mode::Vehicle {
        args.steer
    } else {
        args.accel
    };
    Maneuver {
        frequency: args.frequency,
        ..Maneuver::new(kind, amplitude)
    }
}

pub fn run(args: &SimulateArgs) -> Result<(), String> {
    let preset = parse_preset(&args.preset)?;
    let named = args
        .vehicle
        .as_deref()
        .map(crate::rollover::VehicleKind::parse)
        .transpose()?;
    let own = match &args.vehicle_file {
        Some(p) => Some(crate::vehicle_file::load(
            p,
            named,
            crate::rollover::VehicleKind::SingleUnit,
            preset,
        )?),
        None => None,
    };
    let truck = match own {
        Some(OwnVehicle::TractorSemitrailer(v)) => {
            return run_articulated(args, v, args.lift.axle_tyres()?);
        }
        Some(OwnVehicle::SingleUnit(t)) => t,
        None if named == Some(crate::rollover::VehicleKind::TractorSemitrailer) => {
            let tyres = args.lift.axle_tyres()?;
            return run_articulated(args, ArticulatedParams::preset(preset), tyres);
        }
        None => preset.truck(),
    };
    let lift = args.lift.config()?;
    if args.fills.is_some() {
        return Err("--fills needs --vehicle tractor-semitrailer (the single unit has one tank: use --fill)".into());
    }
    let kind = parse_maneuver(&args.maneuver)?;
    let table = match input_table(args, kind.is_none())? {
        Some(f) if !f.fills.is_empty() => {
            return Err(format!(
                "--input {}: fill columns ({}) drive the tractor-semitrailer's compartments; the single unit's fill is --fill",
                args.input.as_ref().map_or(String::new(), |p| p.display().to_string()),
                f.fills.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>().join(", ")
            ))
        }
        Some(f) => Some(f.table),
        None => None,
    };
    let mode = match &args.mode {
        Some(m) => parse_mode(m)?,
        None if kind == Some(ManeuverKind::Forced) => Mode::Tank,
        None => match &table {
            Some(t) if t.steer.is_none() => Mode::RollPlane,
            _ => Mode::Vehicle,
        },
    };
    if let Some(t) = &table {
        let (has, need) = match mode {
            Mode::Vehicle => (t.steer.is_some(), "steer"),
            Mode::RollPlane | Mode::Tank => (t.a_y.is_some(), "a_y"),
        };
        if !has {
            return Err(format!(
                "--input {}: mode {} is driven by {need}, and the file has no {need} column",
                args.input
                    .as_ref()
                    .map_or(String::new(), |p| p.display().to_string()),
                mode.name()
            ));
        }
    }
    let liquid = LiquidModel::from_name(&args.liquid).ok_or_else(|| {
        format!(
            "unknown liquid model '{}' (expected {})",
            args.liquid,
            LiquidModel::names_text()
        )
    })?;
    let pendulum_source = parse_source(&args.source)?;
    let mut config = ModelConfig {
        mode,
        pendulum_source,
        tank: args.tank.section()?,
        tank_length: args.tank_length.unwrap_or(5.3),
        liquid_density: args.density.unwrap_or(tanker_slosh::WATER_DENSITY),
        liquid,
        slosh_damping_ratio: args.damping,
        speed: args.speed,
        steering_ratio: args.steering_ratio,
        truck,
        ..ModelConfig::default()
    };
    if let Some(t) = args.tolerance {
        config.solver.tolerance = t;
    }
    if let Some(h) = args.max_step {
        config.solver.max_step = h;
    }
    let inputs = Inputs {
        fill: args.tank.fill,
        ..Inputs::default()
    };
    let mut model = Model::with_inputs(config, inputs).map_err(|e| e.to_string())?;
    let man = kind.map(|k| maneuver_of(args, k, mode));
    if let Some(m) = &man {
        m.check_mode(mode).map_err(|e| e.to_string())?;
    }
    if args.plot.is_some() && crate::lift::is_section_5(&lift) {
        return Err("--plot needs --contact unilateral or --tyres magic-formula (the wheel-lift model's run)".into());
    }
    if !crate::lift::is_section_5(&lift) {
        let sink: Box<dyn Write> = match &args.out {
            Some(p) => Box::new(
                std::fs::File::create(p)
                    .map_err(|e| format!("cannot write {}: {e}", p.display()))?,
            ),
            None => Box::new(std::io::stdout().lock()),
        };
        return crate::lift::simulate(
            config,
            lift,
            args.tank.fill,
            man,
            table,
            args.duration,
            args.dt,
            args.units,
            std::io::BufWriter::new(sink),
            args.plot.as_deref(),
        );
    }
    if model.pendulum().extrapolated {
        eprintln!(
            "tanker: warning: fill height {:.3} / a/b {:.3} lies outside the fitted box of eq (39) \
             (fill 0.4-0.9, a/b 1-2); the fit is extrapolated",
            model.pendulum().level.height_fraction,
            config.section().aspect_ratio()
        );
    }
    let mut warned = WarnOnce::default();
    for b in config.warnings() {
        warned.first(b.limit);
        eprintln!("tanker: warning: {b}");
    }
    if let Some(t) = &table {
        if t.end() < args.duration {
            eprintln!(
                "tanker: warning: --input ends at t = {} s, before --duration {} s: its last values are held",
                Num(t.end()),
                Num(args.duration)
            );
        }
    }

    let sink: Box<dyn Write> = match &args.out {
        Some(p) => Box::new(
            std::fs::File::create(p).map_err(|e| format!("cannot write {}: {e}", p.display()))?,
        ),
        None => Box::new(std::io::stdout().lock()),
    };
    let mut w = std::io::BufWriter::new(sink);
    let mut io_err: Option<std::io::Error> = None;
    let mut header = String::from(if args.units { "time [s]" } else { "time" });
    for spec in &OUTPUTS {
        header.push(',');
        header.push_str(spec.name);
        if args.units {
            header.push_str(&format!(" [{}]", spec.csv_unit()));
        }
    }
    writeln!(w, "{header}").map_err(crate::write_error)?;
    let mut line = String::with_capacity(400);
    let mut lift = Lifts::default();
    // The input-limit warnings (road-wheel angle, prescribed a_y) come from the signal, once each.
    let mut input_warned = warned;
    let signal = |t: f64| {
        let (steer, a_y) = signal_at(table.as_ref(), man.as_ref(), mode, t);
        if let Some(b) = config.input_warning(steer.unwrap_or(0.0), a_y.unwrap_or(0.0)) {
            if input_warned.first(b.limit) {
                eprintln!("tanker: warning: t = {} s: {b}", time_text(t));
            }
        }
        (steer, a_y)
    };
    let result = maneuver::drive(&mut model, args.duration, args.dt, signal, |t, out| {
        lift.observe(t, out);
        if let Some(b) = out.invalid {
            if warned.first(b.limit) {
                eprintln!("tanker: warning: t = {} s: the model leaves its range of validity (valid = 0 while past the limit): {b}", time_text(t));
            }
        }
        if io_err.is_some() {
            return;
        }
        line.clear();
        line.push_str(&time_text(t));
        for v in out.values() {
            line.push(',');
            line.push_str(&v.to_string());
        }
        if let Err(e) = writeln!(w, "{line}") {
            io_err = Some(e);
        }
    });
    lift.report();
    result.map_err(|e| e.to_string())?;
    if let Some(e) = io_err {
        return Err(crate::write_error(e));
    }
    w.flush().map_err(crate::write_error)
}

/// The (steer, a_y) inputs at time `t` [s]: the --input table's, else the manoeuvre's signal as
/// the steer (vehicle mode) or a_y (roll_plane and tank modes).
pub fn signal_at(
    table: Option<&InputTable>,
    man: Option<&Maneuver>,
    mode: Mode,
    t: f64,
) -> (Option<f64>, Option<f64>) {
    match (table, man) {
        (Some(tab), _) => tab.at(t),
        (None, Some(m)) => {
            let v = m.value(t);
            if mode == Mode::Vehicle {
                (Some(v), None)
            } else {
                (None, Some(v))
            }
        }
        (None, None) => (None, None),
    }
}

/// A time for the CSV and messages: rounded to 1e-9 s, so that 0.01 steps print 59.99, not
/// 59.989999999996634.
pub fn time_text(t: f64) -> String {
    let r = (t * 1e9).round() / 1e9;
    format!("{}", if r == 0.0 { 0.0 } else { r })
}

/// Wheel-lift events of a run, reported on stderr (time, side, LTR) and summed up at the end.
#[derive(Default)]
struct Lifts {
    lifted: bool,
    events: usize,
    rows: usize,
    total: usize,
    first: Option<f64>,
    peak: f64,
}

/// Wheel-lift events printed one by one; later ones only counted.
const LIFTS_PRINTED: usize = 10;

impl Lifts {
    fn observe(&mut self, t: f64, o: &tanker_slosh::Outputs) {
        self.total += 1;
        if o.wheel_lift {
            self.rows += 1;
            self.peak = self.peak.max(o.load_transfer_ratio.abs());
            if !self.lifted {
                self.events += 1;
                self.first.get_or_insert(t);
                if self.events <= LIFTS_PRINTED {
                    // LTR > 0 loads the right wheels: the left ones lift.
                    let side = if o.load_transfer_ratio > 0.0 {
                        "left"
                    } else {
                        "right"
                    };
                    eprintln!(
                        "tanker: warning: wheel lift at t = {} s: {side} wheels, axles 1 and 2 together \
                         (single-unit roll plane), LTR = {:.4}",
                        time_text(t),
                        o.load_transfer_ratio
                    );
                }
            }
        }
        self.lifted = o.wheel_lift;
    }

    fn report(&self) {
        if let Some(t) = self.first {
            eprintln!(
                "tanker: warning: {} wheel-lift event(s), first at t = {} s; wheel_lift = 1 in {} of {} rows \
                 (peak |LTR| {:.3}): the model keeps the wheels on the ground, so rows with valid = 0 are not physical",
                self.events,
                time_text(t),
                self.rows,
                self.total,
                self.peak
            );
        }
    }
}

/// A `--input` file: steer and/or a_y, and the fill columns (`fill`, `fill_1`..`fill_4`), each
/// interpolated as the steer is.
struct InputFile {
    table: InputTable,
    fills: Vec<(String, InputTable)>,
}

impl InputFile {
    /// The compartment fills at `t` over `base` (a `fill` column sets all four, `fill_k` one).
    fn fills_at(&self, t: f64, base: [f64; 4]) -> [f64; 4] {
        let mut f = base;
        for (name, tab) in &self.fills {
            let v = tab.at(t).0.unwrap_or(0.0);
            match name
                .strip_prefix("fill_")
                .and_then(|k| k.parse::<usize>().ok())
            {
                Some(k) => f[k - 1] = v,
                None => f = [v; 4],
            }
        }
        f
    }
}

/// Reads a `--input` CSV: a header naming `time` and `steer` and/or `a_y` (units in brackets
/// allowed), and optionally the fills, then one sample per row.
fn read_input(path: &std::path::Path) -> Result<InputFile, String> {
    let name = path.display();
    let text =
        std::fs::read_to_string(path).map_err(|e| format!("--input {name}: cannot read: {e}"))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
    let (_, head) = lines
        .next()
        .ok_or_else(|| format!("--input {name}: empty file"))?;
    let cols: Vec<String> = head
        .split(',')
        .map(|c| {
            c.split('[')
                .next()
                .unwrap_or("")
                .trim()
                .trim_matches('"')
                .to_ascii_lowercase()
        })
        .collect();
    let find = |n: &str| cols.iter().position(|c| c == n);
    let it = find("time").ok_or_else(|| {
        format!(
            "--input {name}: the header must name a time column (found: {})",
            head.trim()
        )
    })?;
    let (is, ia) = (find("steer"), find("a_y"));
    // `fill` first, so that `fill_k` columns override it.
    let fill_cols: Vec<(String, usize)> = ["fill", "fill_1", "fill_2", "fill_3", "fill_4"]
        .into_iter()
        .filter_map(|n| find(n).map(|i| (n.to_string(), i)))
        .collect();
    if is.is_none() && ia.is_none() && fill_cols.is_empty() {
        return Err(format!(
            "--input {name}: the header must name a steer and/or an a_y column, or fill columns (found: {})",
            head.trim()
        ));
    }
    let (mut time, mut steer, mut a_y) = (Vec::new(), Vec::new(), Vec::new());
    let mut fill_vals: Vec<Vec<f64>> = vec![Vec::new(); fill_cols.len()];
    for (ln, l) in lines {
        let cells: Vec<&str> = l.split(',').map(str::trim).collect();
        let cell = |i: usize, what: &str| -> Result<f64, String> {
            let c = cells
                .get(i)
                .ok_or_else(|| format!("--input {name}, line {}: no {what} value", ln + 1))?;
            c.parse::<f64>().map_err(|_| {
                format!(
                    "--input {name}, line {}: {what} = '{c}' is not a number",
                    ln + 1
                )
            })
        };
        time.push(cell(it, "time")?);
        if let Some(i) = is {
            steer.push(cell(i, "steer")?);
        }
        if let Some(i) = ia {
            a_y.push(cell(i, "a_y")?);
        }
        for (k, (n, i)) in fill_cols.iter().enumerate() {
            let v = cell(*i, n)?;
            if !(0.0..=1.0).contains(&v) {
                return Err(format!(
                    "--input {name}, line {}: {n} = {} is invalid: must lie in [0, 1]",
                    ln + 1,
                    Num(v)
                ));
            }
            fill_vals[k].push(v);
        }
    }
    let fills = fill_cols
        .iter()
        .zip(fill_vals)
        .map(|((n, _), v)| {
            InputTable::new(time.clone(), Some(v), None)
                .map(|t| (n.clone(), t))
                .map_err(|e| format!("--input {name}: {n}: {e}"))
        })
        .collect::<Result<_, _>>()?;
    let table = InputTable::new(time, is.map(|_| steer), ia.map(|_| a_y))
        .map_err(|e| format!("--input {name}: {e}"))?;
    Ok(InputFile { table, fills })
}

/// The liquid model from --liquid.
fn parse_liquid(s: &str) -> Result<LiquidModel, String> {
    match s {
        "sloshing" => Ok(LiquidModel::Sloshing),
        "rigid" => Ok(LiquidModel::Rigid),
        other => Err(format!(
            "unknown liquid model '{other}' (expected sloshing or rigid)"
        )),
    }
}

/// The compartment fills from --fills (four values) or --fill (every compartment).
pub fn compartment_fills(fills: &Option<Vec<f64>>, fill: f64) -> Result<[f64; 4], String> {
    match fills {
        None => Ok([fill; 4]),
        Some(v) if v.len() == 4 => Ok([v[0], v[1], v[2], v[3]]),
        Some(v) => Err(format!(
            "--fills takes 4 values (one per compartment, front to rear), got {}",
            v.len()
        )),
    }
}

/// `tanker simulate --vehicle tractor-semitrailer`: the articulated model of section 8, with the
/// maneuver's signal (or the --input file's) as steer (vehicle mode) or a_y (roll_plane and tank
/// modes) and the file's fills held over each output interval, writing the FMU's columns of
/// section 8's model (`fmu::plant::N_VEHICLE_OUTPUTS`: not the single unit's wheel-lift rows) and the
/// steer applied as CSV.
fn run_articulated(
    args: &SimulateArgs,
    vehicle: ArticulatedParams,
    tyres: tanker_slosh::articulated::AxleTyres,
) -> Result<(), String> {
    use tanker_slosh::articulated::{ArticulatedConfig, Inputs as AInputs, Model as AModel};
    use tanker_slosh::fmu::plant::{ArticulatedView, N_VEHICLE_OUTPUTS, OUTPUTS};
    // The FMU's rows of section 8's model (the wheel-lift rows are the single unit's).
    let fmu_outputs = &OUTPUTS[..N_VEHICLE_OUTPUTS];
    let kind = parse_maneuver(&args.maneuver)?;
    let table = input_table(args, kind.is_none())?;
    let mode = match &args.mode {
        Some(m) => parse_mode(m)?,
        None if kind == Some(ManeuverKind::Forced) => Mode::Tank,
        None => match &table {
            Some(t) if t.table.steer.is_none() && t.table.a_y.is_some() => Mode::RollPlane,
            _ => Mode::Vehicle,
        },
    };
    let mut config = ArticulatedConfig {
        mode,
        tank: args.tank.section()?,
        liquid: parse_liquid(&args.liquid)?,
        pendulum_source: parse_source(&args.source)?,
        slosh_damping_ratio: args.damping,
        speed: args.speed,
        steering_ratio: args.steering_ratio,
        vehicle,
        tyres,
        ..ArticulatedConfig::default()
    };
    if let Some(d) = args.density {
        config.vehicle.roll.liquid_density = d;
    }
    if let Some(l) = args.tank_length {
        config.vehicle.roll.tank_length = l;
    }
    if let Some(t) = args.tolerance {
        // A tolerance asks for error control: the adaptive pair (docs/model.md section 8.8).
        config.solver.tolerance = t;
        config.stepper = tanker_slosh::articulated::Stepper::Adaptive;
    }
    if let Some(h) = args.max_step {
        config.solver.max_step = h;
    }
    let base_fills = compartment_fills(&args.fills, args.tank.fill)?;
    let fills_at = |t: f64| match &table {
        Some(f) => f.fills_at(t, base_fills),
        None => base_fills,
    };
    let mut model = AModel::with_inputs(
        config,
        AInputs {
            fills: fills_at(0.0),
            ..AInputs::default()
        },
    )
    .map_err(|e| e.to_string())?;
    let man = kind.map(|k| maneuver_of(args, k, mode));
    if let Some(m) = &man {
        m.check_mode(mode).map_err(|e| e.to_string())?;
    }
    if !(args.dt.is_finite() && args.dt > 0.0) {
        return Err(format!(
            "dt = {} is invalid: must be finite and > 0",
            Num(args.dt)
        ));
    }
    if !(args.duration.is_finite() && args.duration > 0.0) {
        return Err(format!(
            "duration = {} is invalid: must be finite and > 0",
            Num(args.duration)
        ));
    }
    let mut warned = WarnOnce::default();
    for b in config.warnings() {
        warned.first(b.limit);
        eprintln!("tanker: warning: {b}");
    }
    let sink: Box<dyn Write> = match &args.out {
        Some(p) => Box::new(
            std::fs::File::create(p).map_err(|e| format!("cannot write {}: {e}", p.display()))?,
        ),
        None => Box::new(std::io::stdout().lock()),
    };
    let mut w = std::io::BufWriter::new(sink);
    let mut header = String::from(if args.units { "time [s]" } else { "time" });
    for r in fmu_outputs {
        header.push(',');
        header.push_str(r.name);
        if args.units {
            header.push_str(&format!(" [{}]", r.unit.unwrap_or("1")));
        }
    }
    header.push_str(if args.units { ",steer [rad]" } else { ",steer" });
    writeln!(w, "{header}").map_err(crate::write_error)?;
    let n = (args.duration / args.dt).round() as usize;
    let mut line = String::with_capacity(800);
    let mut lifted = false;
    let mut slid = false;
    if tyres.tyres == tanker_slosh::tyre::Tyres::MagicFormula {
        let k = model.bodies().implied_cornering_stiffness();
        let c = config.vehicle.yaw.cornering_stiffness;
        eprintln!(
            "tanker: magic-formula tyres at the static axle loads: cornering stiffness {:.0}, {:.0}, {:.0} N/rad (axle groups 1-3; the linear tyres': {:.0}, {:.0}, {:.0})",
            k[0], k[1], k[2], c[0], c[1], c[2]
        );
    }
    for k in 0..=n {
        let t = model.time();
        let mut u = model.inputs();
        let (steer, a_y) = match (&table, &man) {
            (Some(f), _) => f.table.at(t),
            (None, Some(m)) => {
                let v = m.value(t);
                if mode == Mode::Vehicle {
                    (Some(v), None)
                } else {
                    (None, Some(v))
                }
            }
            (None, None) => (None, None),
        };
        if mode == Mode::Vehicle {
            u.steer = steer.unwrap_or(0.0);
        } else {
            u.a_y = a_y.unwrap_or(0.0);
        }
        u.fills = fills_at(t);
        if let Some(b) = config.input_warning(u.steer, u.a_y) {
            if warned.first(b.limit) {
                eprintln!("tanker: warning: t = {} s: {b}", time_text(t));
            }
        }
        model
            .set_inputs(u)
            .map_err(|e| format!("at t = {} s: {e}", time_text(t)))?;
        let view = ArticulatedView::of(&model);
        if let Some((name, x)) = view.outputs.first_non_finite() {
            return Err(format!(
                "output {name} = {x} at t = {} s is not finite",
                time_text(t)
            ));
        }
        if view.outputs.wheel_lift && !lifted {
            eprintln!(
                "tanker: warning: wheel lift at t = {} s (LTR = {:.4}): the model keeps the wheels on the ground, so rows with valid = 0 are not physical",
                time_text(t),
                view.outputs.load_transfer_ratio
            );
        }
        lifted = view.outputs.wheel_lift;
        let sliding = model.sliding();
        if sliding && !slid {
            eprintln!(
                "tanker: t = {} s: an axle group reaches its tyres' friction limit (sliding; docs/model.md 11.4)",
                time_text(t)
            );
        }
        slid = sliding;
        line.clear();
        line.push_str(&time_text(t));
        for r in fmu_outputs {
            line.push(',');
            line.push_str(&(r.tractor_semitrailer)(&view).to_string());
        }
        line.push(',');
        line.push_str(&u.steer.to_string());
        writeln!(w, "{line}").map_err(crate::write_error)?;
        if let Some(b) = view.outputs.invalid {
            if warned.first(b.limit) {
                eprintln!("tanker: warning: t = {} s: the model leaves its range of validity (valid = 0 while past the limit): {b}", time_text(t));
            }
        }
        if k < n {
            match model.step(args.dt) {
                Ok(_) => {}
                Err(e @ tanker_slosh::Error::PendulumBound { .. }) => {
                    // A physical bound: the table ends at the last state (as the FMU's Discard).
                    eprintln!("tanker: warning: {e}; the table ends there");
                    break;
                }
                Err(e) => return Err(format!("at t = {} s: {e}", time_text(t))),
            }
        }
    }
    w.flush().map_err(crate::write_error)
}
