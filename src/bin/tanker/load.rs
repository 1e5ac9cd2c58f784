//! `tanker load`: the load element of docs/model.md section 10 driven by a recorded motion (a CSV of
//! the tank's specific force, angular velocity and acceleration in the tank frame), writing the
//! liquid's wrench and the pendulums' states as CSV; with `--longitudinal-slosh` the surge of
//! docs/model.md section 13 (braking and accelerating, `--baffles`) and its columns.

use std::io::Write;
use std::path::{Path, PathBuf};

use tanker_slosh::liquid::{
    LiquidLoad, LoadConfig, LoadInputs, LoadMode, LoadOutputs, FILL_NAMES, KINEMATIC_INPUTS,
    MAX_COMPARTMENTS, WRENCH_OUTPUTS,
};
use tanker_slosh::{Num, TankPreset, G};

use crate::simulate::{parse_source, time_text};

#[derive(clap::Args, Debug)]
#[command(after_long_help = INPUT_HELP)]
pub struct LoadArgs {
    /// The motion: a CSV with a `time` column [s] and the kinematic inputs named as the FMU's
    /// (specific_force_x/_y/_z [m/s2], angular_velocity_x/_y/_z [rad/s],
    /// angular_acceleration_x/_y/_z [rad/s2], in the tank frame T at the point O), optionally
    /// `fill` or fill_1..fill_4 [1]. A missing column is 0, except specific_force_z: 9.81 (at
    /// rest). `name [unit]` headers are accepted and their unit checked (see --help).
    #[arg(long)]
    pub input: PathBuf,
    /// Output CSV file (default: standard output; with --json and no --out only the summary).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// increment (the wrench minus that of the rigid payload the host carries: 0 at rest) | full
    /// (the whole liquid's wrench, weight included).
    #[arg(long, default_value = "increment")]
    pub load_mode: String,
    /// 1 (one tank) or 4 (the semitrailer's compartments, volumes 2:1:1:2, front to rear).
    #[arg(long, default_value_t = 1)]
    pub compartments: usize,
    /// Paper tank T1..T5.
    #[arg(long, default_value = "T3")]
    pub tank: String,
    /// Length of the whole tank [m] (default 5.3 m for one compartment, the semitrailer's 12 m for
    /// four).
    #[arg(long, allow_negative_numbers = true)]
    pub tank_length: Option<f64>,
    /// Liquid density [kg/m^3].
    #[arg(long, default_value_t = 1000.0, allow_negative_numbers = true)]
    pub density: f64,
    /// Liquid volume fraction of every compartment, 0..1 (a `fill` / `fill_k` column overrides it).
    #[arg(long, allow_negative_numbers = true, conflicts_with = "fills")]
    pub fill: Option<f64>,
    /// Volume fraction of each compartment, front to rear (as many values as --compartments).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub fills: Option<Vec<f64>>,
    /// The point O where the motion is given, relative to the tank reference point R (the lowest
    /// point of the cross-section at the tank's middle), in T: x,y,z [m].
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub origin: Option<Vec<f64>>,
    /// Pendulum parameters: paper (eq 39 fit) | modal (finite-element sloshing modes).
    #[arg(long, default_value = "paper")]
    pub pendulum_source: String,
    /// Slosh damping ratio zeta [-].
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub slosh_damping_ratio: f64,
    /// Longitudinal slosh (docs/model.md section 13): one surge spring-mass per bay, driven by
    /// specific_force_x, in the wrench; adds the columns surge_frequency_k [Hz] and
    /// surge_displacement_k [m]. Off: the liquid moves with the tank along x.
    #[arg(long)]
    pub longitudinal_slosh: bool,
    /// Solid transverse baffles per compartment, equally spaced, 0..7 (b + 1 bays, each with its
    /// own surge; orifices are not modelled). Needs --longitudinal-slosh.
    #[arg(long, default_value_t = 0, requires = "longitudinal_slosh")]
    pub baffles: usize,
    /// Damping ratio of the surge spring-masses [-]. Needs --longitudinal-slosh.
    #[arg(
        long,
        default_value_t = 0.0,
        allow_negative_numbers = true,
        requires = "longitudinal_slosh"
    )]
    pub longitudinal_damping_ratio: f64,
    /// Write the units in the CSV header, as `name [unit]` (e.g. `force_y [N]`).
    #[arg(long)]
    pub units: bool,
    /// Print a summary as JSON (peak absolute values, final values, the liquid's mass).
    #[arg(long)]
    pub json: bool,
}

const INPUT_HELP: &str = "\
Input: one row per sample; blank lines and lines starting with # are skipped. Each row's inputs \
are held until the next row's time (sample and hold, as a co-simulation master does); the output \
has one row per input row: the outputs at that time with that row's inputs (they feed through). \
Columns other than the ones below are ignored (named on stderr).

Units in `name [unit]` headers (no unit: SI):
  time                      s | ms
  specific_force_*          m/s2 (m/s^2) | g (times 9.81 m/s2, the project's g)
  angular_velocity_*        rad/s | deg/s
  angular_acceleration_*    rad/s2 (rad/s^2) | deg/s2 (deg/s^2)
  fill, fill_1..fill_4      1 (-, empty) | %
Any other unit is refused with the column's name.

Example:
  time [s],specific_force_y [m/s2],specific_force_z [m/s2]
  0,0,9.81
  0.01,2.0,9.81";

/// Units accepted for a column, with their factor to SI.
fn units_of(name: &str) -> &'static [(&'static str, f64)] {
    const DEG: f64 = std::f64::consts::PI / 180.0;
    if name == "time" {
        &[("s", 1.0), ("ms", 1e-3)]
    } else if name.starts_with("specific_force_") {
        &[("m/s2", 1.0), ("m/s^2", 1.0), ("g", G)]
    } else if name.starts_with("angular_velocity_") {
        &[("rad/s", 1.0), ("deg/s", DEG)]
    } else if name.starts_with("angular_acceleration_") {
        &[
            ("rad/s2", 1.0),
            ("rad/s^2", 1.0),
            ("deg/s2", DEG),
            ("deg/s^2", DEG),
        ]
    } else {
        &[("1", 1.0), ("-", 1.0), ("", 1.0), ("%", 0.01)]
    }
}

/// What a known input column feeds.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Target {
    Time,
    Kinematic(usize),
    /// `fill` (every compartment).
    FillAll,
    Fill(usize),
}

/// One column the element reads: where it is, what it feeds and its factor to SI.
struct Column {
    index: usize,
    name: String,
    target: Target,
    factor: f64,
}

/// The motion file: per row its line number, time and inputs.
struct Motion {
    rows: Vec<(usize, f64, LoadInputs)>,
}

/// Reads and checks the motion file; every error names the file, the line and the column.
fn read_motion(path: &Path, base: &LoadInputs, compartments: usize) -> Result<Motion, String> {
    let file = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: cannot read: {e}"))?;
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (hl, head) = lines.next().ok_or_else(|| format!("{file}: empty file"))?;
    let mut cols: Vec<Column> = Vec::new();
    let mut ignored = Vec::new();
    for (index, raw) in head.split(',').enumerate() {
        let cell = raw.trim().trim_matches('"').trim();
        let (name, unit) = match cell.split_once('[') {
            Some((n, rest)) => {
                let u = rest.strip_suffix(']').ok_or_else(|| {
                    format!(
                        "{file}, line {hl}, column {}: '{cell}' has no closing ]",
                        index + 1
                    )
                })?;
                (n.trim().to_ascii_lowercase(), Some(u.trim().to_string()))
            }
            None => (cell.to_ascii_lowercase(), None),
        };
        let target = if name == "time" {
            Target::Time
        } else if let Some(i) = KINEMATIC_INPUTS.iter().position(|n| *n == name) {
            Target::Kinematic(i)
        } else if name == "fill" {
            Target::FillAll
        } else if let Some(k) = FILL_NAMES.iter().position(|n| *n == name) {
            if k >= compartments {
                return Err(format!(
                    "{file}, line {hl}, column {name}: the element has {compartments} \
                     compartment(s) (--compartments 4 for fill_2..fill_4)"
                ));
            }
            Target::Fill(k)
        } else {
            ignored.push(cell.to_string());
            continue;
        };
        if cols.iter().any(|c| c.name == name) {
            return Err(format!("{file}, line {hl}: column {name} appears twice"));
        }
        let factor = match &unit {
            None => 1.0,
            Some(u) => {
                let accepted = units_of(&name);
                accepted
                    .iter()
                    .find(|(a, _)| a.eq_ignore_ascii_case(u))
                    .map(|(_, f)| *f)
                    .ok_or_else(|| {
                        let list: Vec<String> = accepted
                            .iter()
                            .filter(|(a, _)| !a.is_empty())
                            .map(|(a, _)| format!("[{a}]"))
                            .collect();
                        format!(
                            "{file}, line {hl}, column {name}: unit [{u}] is not accepted \
                             (expected {})",
                            list.join(", ")
                        )
                    })?
            }
        };
        cols.push(Column {
            index,
            name,
            target,
            factor,
        });
    }
    if !cols.iter().any(|c| c.target == Target::Time) {
        return Err(format!(
            "{file}, line {hl}: the header must name a time column (found: {})",
            head.trim()
        ));
    }
    if !ignored.is_empty() {
        eprintln!(
            "tanker: warning: {file}: ignoring column(s) the load element does not read: {}",
            ignored.join(", ")
        );
    }
    let mut rows: Vec<(usize, f64, LoadInputs)> = Vec::new();
    for (ln, l) in lines {
        let cells: Vec<&str> = l.split(',').map(|c| c.trim().trim_matches('"')).collect();
        let mut u = *base;
        let mut time = f64::NAN;
        // `fill` first, so that a fill_k column overrides it whatever the column order.
        let mut fill_k = Vec::new();
        for c in &cols {
            let s = cells.get(c.index).copied().unwrap_or("");
            if s.is_empty() {
                return Err(format!("{file}, line {ln}, column {}: no value", c.name));
            }
            let v = s
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    format!(
                        "{file}, line {ln}, column {}: '{s}' is not a finite number",
                        c.name
                    )
                })?
                * c.factor;
            let fill_ok = || {
                if (0.0..=1.0).contains(&v) {
                    Ok(v)
                } else {
                    Err(format!(
                        "{file}, line {ln}, column {}: {} = {v} is invalid: must lie in [0, 1]",
                        c.name, c.name
                    ))
                }
            };
            match c.target {
                Target::Time => time = v,
                Target::Kinematic(i) => {
                    let mut k = u.kinematics();
                    k[i] = v;
                    u = LoadInputs::from_kinematics(k, u.fills);
                }
                Target::FillAll => u.fills = [fill_ok()?; MAX_COMPARTMENTS],
                Target::Fill(k) => fill_k.push((k, fill_ok()?)),
            }
        }
        for (k, v) in fill_k {
            u.fills[k] = v;
        }
        if let Some((pl, pt, _)) = rows.last() {
            if !(time > *pt) {
                return Err(format!(
                    "{file}, line {ln}, column time: {time} s does not follow {pt} s of line {pl} \
                     (time must increase strictly)"
                ));
            }
        }
        rows.push((ln, time, u));
    }
    if rows.is_empty() {
        return Err(format!("{file}: no data rows after the header"));
    }
    Ok(Motion { rows })
}

/// The output columns: (name, unit); the surge's with `surge`.
fn output_columns(compartments: usize, surge: bool) -> Vec<(String, &'static str)> {
    let mut v: Vec<(String, &'static str)> = WRENCH_OUTPUTS
        .iter()
        .map(|n| {
            (
                n.to_string(),
                if n.starts_with("force") { "N" } else { "N.m" },
            )
        })
        .collect();
    for (stem, unit) in [
        ("pendulum_angle", "rad"),
        ("pendulum_rate", "rad/s"),
        ("slosh_frequency", "Hz"),
        ("surge_frequency", "Hz"),
        ("surge_displacement", "m"),
    ] {
        if stem.starts_with("surge") && !surge {
            continue;
        }
        for k in 1..=compartments {
            v.push((format!("{stem}_{k}"), unit));
        }
    }
    v
}

fn parse_mode(s: &str) -> Result<LoadMode, String> {
    LoadMode::from_name(s).ok_or_else(|| {
        format!(
            "unknown load mode '{s}' (expected {})",
            LoadMode::names_text()
        )
    })
}

/// The element's configuration and the base inputs (fills) from the arguments.
fn config_of(args: &LoadArgs) -> Result<(LoadConfig, LoadInputs), String> {
    let base = match args.compartments {
        1 => LoadConfig::default(),
        4 => LoadConfig::semitrailer(),
        n => return Err(format!("--compartments {n}: expected 1 or 4")),
    };
    let tank = TankPreset::parse(&args.tank).ok_or_else(|| {
        format!(
            "unknown tank '{}' (expected T1, T2, T3, T4 or T5)",
            args.tank
        )
    })?;
    let origin = match &args.origin {
        None => [0.0; 3],
        Some(v) if v.len() == 3 => [v[0], v[1], v[2]],
        Some(v) => {
            return Err(format!(
                "--origin takes 3 values x,y,z [m], got {}",
                v.len()
            ))
        }
    };
    let config = LoadConfig {
        load_mode: parse_mode(&args.load_mode)?,
        origin,
        tank_preset: Some(tank),
        tank: tank.section(),
        tank_length: args.tank_length.unwrap_or(base.tank_length),
        liquid_density: args.density,
        pendulum_source: parse_source(&args.pendulum_source)?,
        slosh_damping_ratio: args.slosh_damping_ratio,
        longitudinal_slosh: args.longitudinal_slosh,
        baffles_per_compartment: args.baffles,
        longitudinal_damping_ratio: args.longitudinal_damping_ratio,
        ..base
    };
    config.validate().map_err(|e| e.to_string())?;
    let mut inputs = LoadInputs::default();
    if let Some(f) = args.fill {
        inputs.fills = [f; MAX_COMPARTMENTS];
    }
    if let Some(v) = &args.fills {
        if v.len() != args.compartments {
            return Err(format!(
                "--fills takes one value per compartment ({}), got {}",
                args.compartments,
                v.len()
            ));
        }
        inputs.fills[..v.len()].copy_from_slice(v);
    }
    for k in 0..args.compartments {
        let name = if args.fills.is_some() {
            "--fills"
        } else {
            "--fill"
        };
        let f = inputs.fills[k];
        if !(0.0..=1.0).contains(&f) {
            return Err(format!(
                "{name}: {} = {f} is invalid: must lie in [0, 1]",
                FILL_NAMES[k]
            ));
        }
    }
    Ok((config, inputs))
}

pub fn run(args: &LoadArgs) -> Result<(), String> {
    let (config, base) = config_of(args)?;
    let n = config.compartments;
    let motion = read_motion(&args.input, &base, n)?;
    let file = args.input.display();
    let first = motion.rows[0];
    let mut e = LiquidLoad::new(config, first.2)
        .map_err(|err| format!("{file}, line {}: {err}", first.0))?;
    let columns = output_columns(n, config.longitudinal_slosh);

    let mut sink: Option<std::io::BufWriter<Box<dyn Write>>> = match (&args.out, args.json) {
        (Some(p), _) => Some(std::io::BufWriter::new(Box::new(
            std::fs::File::create(p).map_err(|e| format!("cannot write {}: {e}", p.display()))?,
        ))),
        (None, false) => Some(std::io::BufWriter::new(Box::new(std::io::stdout().lock()))),
        (None, true) => None,
    };
    if let Some(w) = sink.as_mut() {
        let mut header = String::from(if args.units { "time [s]" } else { "time" });
        for (name, unit) in &columns {
            header.push(',');
            header.push_str(name);
            if args.units {
                header.push_str(&format!(" [{unit}]"));
            }
        }
        header.push_str(if args.units { ",valid [1]" } else { ",valid" });
        writeln!(w, "{header}").map_err(crate::write_error)?;
    }
    let mut peak = vec![(0.0f64, first.1); columns.len()];
    let mut last = LoadOutputs::default();
    let mut line = String::with_capacity(400);
    let mut warned = tanker_slosh::params::WarnOnce::default();
    // The first loss of validity: when, and the breach.
    let mut invalid: Option<(f64, tanker_slosh::params::Breach)> = None;
    let mut end = motion.rows[motion.rows.len() - 1].1;
    for (i, &(ln, t, u)) in motion.rows.iter().enumerate() {
        e.set_inputs(u)
            .map_err(|err| format!("{file}, line {ln}: {err}"))?;
        let o = e.outputs();
        if let Some(b) = o.invalid {
            invalid.get_or_insert((t, b));
            if warned.first(b.limit) {
                eprintln!("tanker: warning: t = {} s: the element leaves its range of validity (valid = 0 while past the limit): {b}", time_text(t));
            }
        }
        line.clear();
        line.push_str(&time_text(t));
        for (j, (name, _)) in columns.iter().enumerate() {
            let v = o.get(name).expect("an output name");
            if v.abs() > peak[j].0 {
                peak[j] = (v.abs(), t);
            }
            line.push(',');
            line.push_str(&v.to_string());
        }
        line.push_str(if o.valid() { ",1" } else { ",0" });
        if let Some(w) = sink.as_mut() {
            writeln!(w, "{line}").map_err(crate::write_error)?;
        }
        last = *o;
        if let Some(&(_, next, _)) = motion.rows.get(i + 1) {
            match e.step(next - t) {
                Ok(_) => {}
                Err(err @ tanker_slosh::Error::PendulumBound { .. }) => {
                    // A physical bound: the table ends at the last state (as the FMU's Discard).
                    eprintln!("tanker: warning: {file}, line {ln}: {err}; the table ends there");
                    end = t;
                    break;
                }
                Err(err) => {
                    return Err(format!(
                        "{file}, line {ln}: the step from t = {} s to {} s failed: {err}",
                        Num(t),
                        Num(next)
                    ))
                }
            }
        }
    }
    if let Some(w) = sink.as_mut() {
        w.flush().map_err(crate::write_error)?;
    }
    if args.json {
        let mut s = serde_json::Map::new();
        s.insert("input".into(), args.input.display().to_string().into());
        s.insert(
            "out".into(),
            args.out
                .as_ref()
                .map_or(serde_json::Value::Null, |p| p.display().to_string().into()),
        );
        s.insert("rows".into(), motion.rows.len().into());
        s.insert("start_time".into(), first.1.into());
        s.insert("end_time".into(), end.into());
        s.insert("load_mode".into(), config.load_mode.name().into());
        s.insert("compartments".into(), n.into());
        s.insert("tank".into(), args.tank.to_ascii_uppercase().into());
        s.insert(
            "longitudinal_slosh".into(),
            config.longitudinal_slosh.into(),
        );
        if config.longitudinal_slosh {
            s.insert(
                "baffles_per_compartment".into(),
                config.baffles_per_compartment.into(),
            );
        }
        let masses: Vec<f64> = (0..n).map(|k| e.payload(k).mass).collect();
        s.insert("liquid_mass".into(), masses.iter().sum::<f64>().into());
        s.insert("liquid_masses".into(), masses.into());
        let mut fin = serde_json::Map::new();
        for (j, (name, _)) in columns.iter().enumerate() {
            s.insert(format!("peak_abs_{name}"), peak[j].0.into());
            s.insert(format!("peak_time_{name}"), peak[j].1.into());
            fin.insert(name.clone(), last.get(name).expect("an output name").into());
        }
        fin.insert("valid".into(), last.valid().into());
        s.insert("final".into(), fin.into());
        // Whether, when and why validity was lost (docs/limits.md), as `tanker rollover` says it.
        s.insert("valid".into(), invalid.is_none().into());
        let (when, limit, value) = match invalid {
            Some((t, b)) => (t.into(), b.limit.what.into(), b.value.into()),
            None => Default::default(),
        };
        s.insert("invalid_time".into(), when);
        s.insert("invalid_limit".into(), limit);
        s.insert("invalid_value".into(), value);
        println!("{}", serde_json::Value::Object(s));
    }
    Ok(())
}
