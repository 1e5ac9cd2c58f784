//! `tanker pendulum`: trammel-pendulum parameters of a tank at one fill, or a table of both sources.

use tanker_slosh::modal::{ellipse_modes, ModalOptions};
use tanker_slosh::tank::height_fraction;
use tanker_slosh::{LiquidModel, PendulumParams, PendulumSource, TankPreset};

use crate::simulate::{parse_source, TankArgs};

#[derive(clap::Args, Debug)]
pub struct PendulumArgs {
    #[command(flatten)]
    pub tank: TankArgs,
    /// paper (eq 39 fit) | modal (finite-element sloshing modes).
    #[arg(long, default_value = "paper")]
    pub source: String,
    /// Tank length [m].
    #[arg(long, default_value_t = 5.3, allow_negative_numbers = true)]
    pub tank_length: f64,
    /// Liquid density [kg/m^3].
    #[arg(long, default_value_t = 1000.0, allow_negative_numbers = true)]
    pub density: f64,
    /// Print b_p/b and m_p/m for T1-T5 over volume fills 0.1-0.9 from both sources.
    #[arg(long)]
    pub table: bool,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &PendulumArgs) -> Result<(), String> {
    if args.table {
        return table(args.json);
    }
    let source = parse_source(&args.source)?;
    let section = args.tank.section()?;
    let p = PendulumParams::new(
        section,
        args.tank_length,
        args.density,
        args.tank.fill,
        source,
        LiquidModel::Sloshing,
    )
    .map_err(|e| e.to_string())?;
    let mesh = if source == PendulumSource::Modal && p.has_slosh() {
        let m = ellipse_modes(
            section.a,
            section.b,
            p.level.height_fraction,
            &ModalOptions::default(),
        )
        .map_err(|e| e.to_string())?
        .mesh;
        serde_json::json!({"nodes": m.nodes, "elements": m.elements, "surface_nodes": m.surface_nodes, "order": m.order})
    } else {
        serde_json::Value::Null
    };
    if args.json {
        let v = serde_json::json!({
            "a": section.a, "b": section.b, "fill": args.tank.fill, "height_fraction": p.level.height_fraction,
            "mass": p.mass, "pendulum_mass": p.pendulum_mass, "fixed_mass": p.fixed_mass,
            "a_p": p.a_p, "b_p": p.b_p, "h_f": p.h_f, "frequency_hz": p.frequency_hz(),
            "source": source.name(), "extrapolated": p.extrapolated, "mesh": mesh,
        });
        println!("{v}");
        return Ok(());
    }
    println!(
        "tank a = {:.4} m, b = {:.4} m (a/b {:.3}), volume fill {}, height fill {:.4}",
        section.a,
        section.b,
        section.aspect_ratio(),
        args.tank.fill,
        p.level.height_fraction
    );
    println!("source            {}", source.name());
    println!("liquid mass m     {:.2} kg", p.mass);
    println!(
        "pendulum mass m_p {:.2} kg ({:.4} m)",
        p.pendulum_mass,
        p.pendulum_mass / p.mass.max(f64::MIN_POSITIVE)
    );
    println!("fixed mass m_f    {:.2} kg", p.fixed_mass);
    println!("a_p               {:.5} m", p.a_p);
    println!("b_p               {:.5} m", p.b_p);
    println!("h_f               {:.5} m above the tank bottom", p.h_f);
    println!("frequency         {:.5} Hz", p.frequency_hz());
    if !mesh.is_null() {
        println!("mesh              {mesh}");
    }
    if p.extrapolated {
        eprintln!("tanker: warning: outside the fitted box of eq (39) (height fill 0.4-0.9, a/b 1-2); prefer --source modal");
    }
    Ok(())
}

fn table(json: bool) -> Result<(), String> {
    let fills: Vec<f64> = (1..=9).map(|i| i as f64 / 10.0).collect();
    let mut rows = Vec::new();
    for tank in TankPreset::ALL {
        let sec = tank.section();
        for &fill in &fills {
            let mut r = serde_json::json!({"tank": tank.name(), "fill": fill, "height_fraction": height_fraction(fill)});
            for source in PendulumSource::ALL {
                let p = PendulumParams::new(sec, 5.3, 1000.0, fill, source, LiquidModel::Sloshing)
                    .map_err(|e| e.to_string())?;
                r[format!("{}_bp_b", source.name())] = (p.b_p / sec.b).into();
                r[format!("{}_mp_m", source.name())] = (p.pendulum_mass / p.mass).into();
            }
            rows.push(r);
        }
    }
    if json {
        println!("{}", serde_json::Value::Array(rows));
        return Ok(());
    }
    println!("tank  fill(vol)  fill(height)  b_p/b paper  b_p/b modal  m_p/m paper  m_p/m modal");
    for r in &rows {
        println!(
            "{:4}  {:9.2}  {:12.4}  {:11.4}  {:11.4}  {:11.4}  {:11.4}",
            r["tank"].as_str().unwrap_or(""),
            r["fill"].as_f64().unwrap_or(f64::NAN),
            r["height_fraction"].as_f64().unwrap_or(f64::NAN),
            r["paper_bp_b"].as_f64().unwrap_or(f64::NAN),
            r["modal_bp_b"].as_f64().unwrap_or(f64::NAN),
            r["paper_mp_m"].as_f64().unwrap_or(f64::NAN),
            r["modal_mp_m"].as_f64().unwrap_or(f64::NAN),
        );
    }
    println!("(paper: eq 39 fit, valid for height fill 0.4-0.9 and a/b 1-2; modal: FE sloshing, default mesh)");
    Ok(())
}
