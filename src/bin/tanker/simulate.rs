//! `tanker simulate`: runs one maneuver through the model core and writes the FMU outputs as CSV.

use std::io::Write;

use tanker_slosh::maneuver::{self, Maneuver, ManeuverKind};
use tanker_slosh::{
    Inputs, LiquidModel, Mode, Model, ModelConfig, Outputs, PendulumSource, TankPreset, TankSection,
};

#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    /// single-unit (the paper's truck, section 5) | tractor-semitrailer (section 8).
    #[arg(long, default_value = "single-unit")]
    pub vehicle: String,
    /// Tractor-semitrailer: volume fraction of each compartment, front to rear (e.g.
    /// 0.8,0,0.8,0.5); without it every compartment takes --fill.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub fills: Option<Vec<f64>>,
    /// vehicle | roll_plane | tank (default: vehicle; tank for the forced maneuver).
    #[arg(long)]
    pub mode: Option<String>,
    #[command(flatten)]
    pub tank: TankArgs,
    /// circle | serpentine | step | forced, or a section 9 steer manoeuvre (ramp-steer, step-steer,
    /// lane-change at 0.5 Hz, double-lane-change, fishhook) with --steer as its amplitude.
    #[arg(long, default_value = "circle")]
    pub maneuver: String,
    /// Steer amplitude [rad] (vehicle mode); road-wheel angle = steer / steering ratio.
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    pub steer: f64,
    /// Lateral-acceleration amplitude [m/s^2] for circle/serpentine/step in roll_plane and tank modes.
    #[arg(long, default_value_t = 0.2 * 9.81, allow_negative_numbers = true)]
    pub accel: f64,
    /// Steering ratio: road-wheel angle = steer / ratio (the paper presets use 20).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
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
    /// Tank length [m] (default 5.3 m for the single unit, the vehicle's 12 m for the
    /// tractor-semitrailer).
    #[arg(long, allow_negative_numbers = true)]
    pub tank_length: Option<f64>,
    /// Liquid density [kg/m^3].
    #[arg(long, default_value_t = 1000.0, allow_negative_numbers = true)]
    pub density: f64,
    /// Simulated time [s].
    #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
    pub duration: f64,
    /// Output interval [s] (inputs are held constant over each interval).
    #[arg(long, default_value_t = 0.01, allow_negative_numbers = true)]
    pub dt: f64,
    /// Integrator relative tolerance.
    #[arg(long, allow_negative_numbers = true)]
    pub tolerance: Option<f64>,
    /// Largest internal integrator step [s].
    #[arg(long, allow_negative_numbers = true)]
    pub max_step: Option<f64>,
    /// Output CSV file (default: standard output).
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
}

/// The tank and its fill, shared by the subcommands that take one.
#[derive(clap::Args, Debug)]
pub struct TankArgs {
    /// Paper tank T1..T5 (default T3); overridden by --a/--b.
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
            _ => TankPreset::parse(&self.tank)
                .map(TankPreset::section)
                .ok_or_else(|| {
                    format!(
                        "unknown tank '{}' (expected T1, T2, T3, T4 or T5)",
                        self.tank
                    )
                }),
        }
    }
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

pub fn run(args: &SimulateArgs) -> Result<(), String> {
    match args.vehicle.as_str() {
        "single-unit" => {
            if args.fills.is_some() {
                return Err("--fills needs --vehicle tractor-semitrailer (the single unit has one tank: use --fill)".into());
            }
        }
        "tractor-semitrailer" => return run_articulated(args),
        other => {
            return Err(format!(
                "unknown vehicle '{other}' (expected single-unit or tractor-semitrailer)"
            ))
        }
    }
    let kind = ManeuverKind::parse(&args.maneuver).ok_or_else(|| {
        format!(
            "unknown maneuver '{}' (expected {})",
            args.maneuver,
            ManeuverKind::names(&ManeuverKind::ALL)
        )
    })?;
    let mode = match &args.mode {
        Some(m) => parse_mode(m)?,
        None if kind == ManeuverKind::Forced => Mode::Tank,
        None => Mode::Vehicle,
    };
    let liquid = match args.liquid.as_str() {
        "sloshing" => LiquidModel::Sloshing,
        "rigid" => LiquidModel::Rigid,
        other => {
            return Err(format!(
                "unknown liquid model '{other}' (expected sloshing or rigid)"
            ))
        }
    };
    let pendulum_source = parse_source(&args.source)?;
    let mut config = ModelConfig {
        mode,
        pendulum_source,
        tank: args.tank.section()?,
        tank_length: args.tank_length.unwrap_or(5.3),
        liquid_density: args.density,
        liquid,
        slosh_damping_ratio: args.damping,
        speed: args.speed,
        steering_ratio: args.steering_ratio,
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
    let amplitude = if mode == Mode::Vehicle {
        args.steer
    } else {
        args.accel
    };
    let man = Maneuver::new(kind, amplitude);
    man.check_mode(mode).map_err(|e| e.to_string())?;
    if model.pendulum().extrapolated {
        eprintln!(
            "tanker: warning: fill height {:.3} / a/b {:.3} lies outside the fitted box of eq (39) \
             (fill 0.4-0.9, a/b 1-2); the fit is extrapolated",
            model.pendulum().level.height_fraction,
            config.tank.aspect_ratio()
        );
    }

    let sink: Box<dyn Write> = match &args.out {
        Some(p) => Box::new(
            std::fs::File::create(p).map_err(|e| format!("cannot write {}: {e}", p.display()))?,
        ),
        None => Box::new(std::io::stdout().lock()),
    };
    let mut w = std::io::BufWriter::new(sink);
    let mut io_err: Option<std::io::Error> = None;
    let mut header = String::from("time");
    for n in Outputs::NAMES {
        header.push(',');
        header.push_str(n);
    }
    writeln!(w, "{header}").map_err(|e| e.to_string())?;
    let mut line = String::with_capacity(400);
    maneuver::run(&mut model, &man, args.duration, args.dt, |t, out| {
        if io_err.is_some() {
            return;
        }
        line.clear();
        line.push_str(&t.to_string());
        for v in out.values() {
            line.push(',');
            line.push_str(&v.to_string());
        }
        if let Err(e) = writeln!(w, "{line}") {
            io_err = Some(e);
        }
    })
    .map_err(|e| e.to_string())?;
    if let Some(e) = io_err {
        return Err(format!("write failed: {e}"));
    }
    w.flush().map_err(|e| e.to_string())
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
/// maneuver's signal as steer (vehicle mode) or a_y (roll_plane and tank modes) held over each
/// output interval, writing the articulated outputs as CSV.
fn run_articulated(args: &SimulateArgs) -> Result<(), String> {
    use tanker_slosh::articulated::{
        ArticulatedConfig, Inputs as AInputs, Model as AModel, Outputs as AOutputs,
    };
    let kind = ManeuverKind::parse(&args.maneuver).ok_or_else(|| {
        format!(
            "unknown maneuver '{}' (expected circle, serpentine, step or forced)",
            args.maneuver
        )
    })?;
    let mode = match &args.mode {
        Some(m) => parse_mode(m)?,
        None if kind == ManeuverKind::Forced => Mode::Tank,
        None => Mode::Vehicle,
    };
    let mut config = ArticulatedConfig {
        mode,
        tank: args.tank.section()?,
        liquid: parse_liquid(&args.liquid)?,
        pendulum_source: parse_source(&args.source)?,
        slosh_damping_ratio: args.damping,
        speed: args.speed,
        steering_ratio: args.steering_ratio,
        ..ArticulatedConfig::default()
    };
    config.vehicle.roll.liquid_density = args.density;
    if let Some(l) = args.tank_length {
        config.vehicle.roll.tank_length = l;
    }
    if let Some(t) = args.tolerance {
        config.solver.tolerance = t;
    }
    if let Some(h) = args.max_step {
        config.solver.max_step = h;
    }
    let fills = compartment_fills(&args.fills, args.tank.fill)?;
    let mut model = AModel::with_inputs(
        config,
        AInputs {
            fills,
            ..AInputs::default()
        },
    )
    .map_err(|e| e.to_string())?;
    let amplitude = if mode == Mode::Vehicle {
        args.steer
    } else {
        args.accel
    };
    let man = Maneuver::new(kind, amplitude);
    man.check_mode(mode).map_err(|e| e.to_string())?;
    if !(args.dt.is_finite() && args.dt > 0.0) {
        return Err(format!(
            "dt = {} is invalid: must be finite and > 0",
            args.dt
        ));
    }
    if !(args.duration.is_finite() && args.duration > 0.0) {
        return Err(format!(
            "duration = {} is invalid: must be finite and > 0",
            args.duration
        ));
    }
    let sink: Box<dyn Write> = match &args.out {
        Some(p) => Box::new(
            std::fs::File::create(p).map_err(|e| format!("cannot write {}: {e}", p.display()))?,
        ),
        None => Box::new(std::io::stdout().lock()),
    };
    let mut w = std::io::BufWriter::new(sink);
    let mut header = String::from("time");
    for n in AOutputs::NAMES {
        header.push(',');
        header.push_str(n);
    }
    writeln!(w, "{header}").map_err(|e| e.to_string())?;
    let n = (args.duration / args.dt).round() as usize;
    let mut line = String::with_capacity(600);
    for k in 0..=n {
        let t = model.time();
        let mut u = model.inputs();
        let v = man.value(t);
        if mode == Mode::Vehicle {
            u.steer = v;
        } else {
            u.a_y = v;
        }
        model.set_inputs(u).map_err(|e| e.to_string())?;
        let out = model.outputs();
        if let Some((name, x)) = out.first_non_finite() {
            return Err(format!("output {name} = {x} at t = {t} s is not finite"));
        }
        line.clear();
        line.push_str(&t.to_string());
        for x in out.values() {
            line.push(',');
            line.push_str(&x.to_string());
        }
        writeln!(w, "{line}").map_err(|e| e.to_string())?;
        if k < n {
            model
                .step(args.dt)
                .map_err(|e| format!("at t = {t} s: {e}"))?;
        }
    }
    w.flush().map_err(|e| e.to_string())
}
