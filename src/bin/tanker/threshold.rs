//! `tanker threshold`: quasi-static rollover thresholds of the tractor tank-semitrailer [g]
//! (MODEL.md section 3) over volume fills 0, 0.1, ..., 1.

use std::path::{Path, PathBuf};

use serde_json::{json, Map, Value};
use tanker_slosh::quasi_static::{
    threshold_table, Method, PathEnd, Scenario, SemitrailerParams, Threshold, ThresholdTable,
    TABLE_FILLS,
};
use tanker_slosh::{CentroidMethod, TankPreset};

#[derive(clap::Args, Debug)]
pub struct ThresholdArgs {
    /// Only this tank (T1..T5; default: all).
    #[arg(long)]
    pub tank: Option<String>,
    /// Only this method: ordinary | quasi-static | improved (default: all).
    #[arg(long)]
    pub method: Option<String>,
    /// Vehicle parameter overrides, a .toml or .json file (keys: the SemitrailerParams field names).
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// Free-surface centroid: exact | eq8 (the paper's eq 8).
    #[arg(long, default_value = "exact")]
    pub centroid: String,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

/// Reads a vehicle file; unknown keys and bad values are rejected by name.
pub fn load_vehicle(path: &Path) -> Result<SemitrailerParams, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let params: SemitrailerParams = match ext.as_str() {
        "toml" => toml::from_str(&text).map_err(|e| {
            let line = e
                .span()
                .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
            match line {
                Some(l) => format!("{}: line {l}: {}", path.display(), e.message()),
                None => format!("{}: {}", path.display(), e.message()),
            }
        })?,
        "json" => serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?,
        _ => {
            return Err(format!(
                "{}: unsupported vehicle file type (expected .toml or .json)",
                path.display()
            ))
        }
    };
    params
        .validate()
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(params)
}

fn parse_centroid(s: &str) -> Result<CentroidMethod, String> {
    match s {
        "exact" => Ok(CentroidMethod::Exact),
        "eq8" => Ok(CentroidMethod::PaperEq8),
        _ => Err(format!("unknown centroid '{s}' (expected exact or eq8)")),
    }
}

fn flags(t: &Threshold) -> String {
    let mut s = String::new();
    if t.peaked {
        s.push('^');
    }
    if t.end != PathEnd::BothLifted {
        s.push('~');
    }
    if t.warnings.large_roll {
        s.push('r');
    }
    if t.warnings.y_cap_active {
        s.push('c');
    }
    if t.warnings.amplification_clamped {
        s.push('b');
    }
    s
}

fn end_name(e: PathEnd) -> &'static str {
    match e {
        PathEnd::BothLifted => "both_lifted",
        PathEnd::RollLimit => "roll_limit",
        PathEnd::AccelerationVanished => "acceleration_vanished",
        PathEnd::RollReturned => "roll_returned",
        PathEnd::SolveFailed => "solve_failed",
    }
}

pub fn run(args: &ThresholdArgs) -> Result<(), String> {
    let tanks: Vec<TankPreset> = match &args.tank {
        Some(t) => vec![TankPreset::parse(t)
            .ok_or_else(|| format!("unknown tank '{t}' (expected T1, T2, T3, T4 or T5)"))?],
        None => TankPreset::ALL.to_vec(),
    };
    let methods: Vec<Method> = match &args.method {
        Some(m) => vec![Method::parse(m).ok_or_else(|| {
            format!("unknown method '{m}' (expected ordinary, quasi-static or improved)")
        })?],
        None => Method::ALL.to_vec(),
    };
    let centroid = parse_centroid(&args.centroid)?;
    let vehicle = match &args.vehicle {
        Some(p) => load_vehicle(p)?,
        None => SemitrailerParams::default(),
    };
    let table = threshold_table(&vehicle, centroid).map_err(|e| e.to_string())?;
    let rigid: Vec<Vec<f64>> = tanks
        .iter()
        .map(|&t| {
            TABLE_FILLS
                .iter()
                .map(|&f| {
                    Scenario::new(vehicle, t, f, Method::Ordinary)
                        .rigid_threshold()
                        .map_err(|e| e.to_string())
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<_, _>>()?;
    if args.json {
        print_json(&table, &tanks, &methods, &rigid, centroid);
    } else {
        print_text(&table, &tanks, &methods, &rigid, centroid);
    }
    Ok(())
}

fn per_tank(tanks: &[TankPreset], f: impl Fn(TankPreset) -> Value) -> Value {
    let mut m = Map::new();
    for &t in tanks {
        m.insert(t.name().to_string(), f(t));
    }
    Value::Object(m)
}

fn print_json(
    table: &ThresholdTable,
    tanks: &[TankPreset],
    methods: &[Method],
    rigid: &[Vec<f64>],
    c: CentroidMethod,
) {
    let mut thresholds = Map::new();
    let mut sequences = Map::new();
    let mut details = Map::new();
    for &m in methods {
        thresholds.insert(
            m.name().into(),
            per_tank(tanks, |t| json!(table.thresholds(m, t).to_vec())),
        );
        sequences.insert(
            m.name().into(),
            per_tank(tanks, |t| {
                Value::Array(
                    (0..TABLE_FILLS.len())
                        .map(|k| {
                            Value::Array(
                                table
                                    .get(m, t, k)
                                    .lift_sequence
                                    .iter()
                                    .map(|e| {
                                        json!({"axle": e.axle, "a_y": e.a_y, "th_s3": e.th_s3,
                                               "event": if e.lift { "lift" } else { "land" }})
                                    })
                                    .collect(),
                            )
                        })
                        .collect(),
                )
            }),
        );
        details.insert(
            m.name().into(),
            per_tank(tanks, |t| {
                Value::Array(
                    (0..TABLE_FILLS.len())
                        .map(|k| {
                            let r = table.get(m, t, k);
                            json!({
                                "peaked": r.peaked,
                                "end": end_name(r.end),
                                "a_y_both_lifted": r.a_y_both_lifted,
                                "trailer_roll_reversals": r.trailer_roll_reversals,
                                "roll": r.at.roll,
                                "warnings": r.warnings.messages(),
                            })
                        })
                        .collect(),
                )
            }),
        );
    }
    let out = json!({
        "units": "g",
        "fill_measure": "volume fraction",
        "centroid": match c { CentroidMethod::Exact => "exact", CentroidMethod::PaperEq8 => "eq8" },
        "fills": TABLE_FILLS.to_vec(),
        "methods": thresholds,
        "lift_sequence": sequences,
        "details": details,
        "rigid_limit": per_tank(tanks, |t| {
            let k = tanks.iter().position(|x| *x == t).unwrap();
            json!(rigid[k])
        }),
    });
    println!("{}", serde_json::to_string_pretty(&out).expect("json"));
}

fn print_text(
    table: &ThresholdTable,
    tanks: &[TankPreset],
    methods: &[Method],
    rigid: &[Vec<f64>],
    c: CentroidMethod,
) {
    println!(
        "Rollover thresholds [g] of the tractor tank-semitrailer (MODEL.md section 3), centroid {}",
        match c {
            CentroidMethod::Exact => "exact",
            CentroidMethod::PaperEq8 => "eq (8)",
        }
    );
    println!("fill = volume fraction of every compartment");
    for &m in methods {
        println!();
        println!("{}:", m.name());
        let mut head = format!("{:>5}", "fill");
        for t in tanks {
            head.push_str(&format!("  {:>11}", t.name()));
        }
        println!("{head}");
        for (k, f) in TABLE_FILLS.iter().enumerate() {
            let mut line = format!("{f:>5.1}");
            for &t in tanks {
                let r = table.get(m, t, k);
                line.push_str(&format!("  {:>7.4} {:<3}", r.a_y, flags(r)));
            }
            println!("{line}");
        }
    }
    println!();
    println!("rigid vehicle T/(2h):");
    for (k, f) in TABLE_FILLS.iter().enumerate() {
        let mut line = format!("{f:>5.1}");
        for i in 0..tanks.len() {
            line.push_str(&format!("  {:>7.4}    ", rigid[i][k]));
        }
        println!("{line}");
    }
    println!();
    println!("flags: ^ a_y peaked before axles 2 and 3 had both lifted (threshold = the peak);");
    println!("       ~ axles 2 and 3 never both lifted (threshold = largest a_y on the path);");
    println!(
        "       r roll angle > 0.2 rad at the threshold; c lateral shift capped at (a/b) b_cg;"
    );
    println!(
        "       b amplification coefficients clamped to their fitted box / tapered above D = 0.8."
    );
}
