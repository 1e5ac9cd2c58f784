//! `tanker simulate`: runs one maneuver through the model core and writes the FMU outputs as CSV.

use std::io::Write;

use tanker_slosh::maneuver::{self, Maneuver, ManeuverKind};
use tanker_slosh::{
    Inputs, LiquidModel, Mode, Model, ModelConfig, Outputs, PendulumSource, TankPreset, TankSection,
};

#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    /// vehicle | roll_plane | tank (default: vehicle; tank for the forced maneuver).
    #[arg(long)]
    pub mode: Option<String>,
    #[command(flatten)]
    pub tank: TankArgs,
    /// circle | serpentine | step | forced.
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
    /// Tank length [m].
    #[arg(long, default_value_t = 5.3, allow_negative_numbers = true)]
    pub tank_length: f64,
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
        tank_length: args.tank_length,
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
