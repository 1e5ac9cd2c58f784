//! The wheel-lift options of the command line (docs/model.md section 11): `--contact`, `--tyres`,
//! `--road-friction` and `--tyres-per-side` on `simulate` and `rollover`, the single unit's run
//! through the lift, and `tanker tilt` (the tilt-table test).

use std::io::Write;

use serde::Serialize;
use tanker_slosh::maneuver::{InputTable, Maneuver};
use tanker_slosh::quasi_static::{Method, Scenario, SemitrailerParams};
use tanker_slosh::rollover::through_lift::EndState;
use tanker_slosh::rollover::tilt_table::{semitrailer_tilt_table, tilt_table, TiltTable};
use tanker_slosh::tyre::{Tyres, TyresPerSide};
use tanker_slosh::vehicle::lift::{
    Contact, Drive, LiftConfig, LiftModel, LiftOutputs, Phase, LIFT_OUTPUTS,
};
use tanker_slosh::{LiquidModel, ModelConfig, TankPreset};

use crate::simulate::{parse_preset, time_text, TankArgs};
use crate::vehicle_file::OwnVehicle;

/// The options of MODEL.md section 11.
#[derive(clap::Args, Debug, Clone)]
pub struct LiftArgs {
    /// bilateral (default: the ground pulls on a lifted tyre, section 5's model) | unilateral
    /// (tyres that cannot pull: once a side is unloaded the unit pivots about its outer contact,
    /// docs/model.md 11.2; single unit only for now).
    #[arg(long, default_value = "bilateral")]
    pub contact: String,
    /// linear (default: C alpha per axle) | magic-formula (the 315/80 R22.5 truck tyre with load
    /// sensitivity and a friction limit, docs/model.md 11.1).
    #[arg(long, default_value = "linear")]
    pub tyres: String,
    /// Road friction lambda_mu of the Magic Formula, in (0, 2] (1: the tyre data's dry road; about
    /// 0.3-0.5 wet or icy).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub road_friction: f64,
    /// Tyres per side: of the single unit's front and rear axle (default 1,2: singles, duals; 1
    /// to 4 each), or of the tractor-semitrailer's three axle groups (default 1,4,4: the 3-S2's
    /// steer singles and two tandems of duals; 1 to 12 each).
    #[arg(long, value_delimiter = ',')]
    pub tyres_per_side: Option<Vec<u32>>,
}

impl LiftArgs {
    /// `--contact` and `--tyres`, parsed (an unknown name refused with the choices).
    fn contact_and_tyres(&self) -> Result<(Contact, Tyres), String> {
        let contact = Contact::from_name(&self.contact).ok_or_else(|| {
            format!(
                "--contact {}: expected {}",
                self.contact,
                Contact::names_text()
            )
        })?;
        let tyres = Tyres::from_name(&self.tyres)
            .ok_or_else(|| format!("--tyres {}: expected linear or magic-formula", self.tyres))?;
        Ok((contact, tyres))
    }

    /// The single unit's options, validated (refused by name with their limits).
    pub fn config(&self) -> Result<LiftConfig, String> {
        let (contact, tyres) = self.contact_and_tyres()?;
        let tyres_per_side = match self.tyres_per_side.as_deref() {
            None => TyresPerSide::default(),
            Some(&[front, rear]) => TyresPerSide { front, rear },
            Some(v) => {
                return Err(format!(
                    "--tyres-per-side takes 2 values (front,rear) for the single unit, got {}",
                    v.len()
                ))
            }
        };
        let lift = LiftConfig {
            contact,
            tyres,
            road_friction: self.road_friction,
            tyres_per_side,
        };
        lift.validate().map_err(|e| e.to_string())?;
        Ok(lift)
    }
}

/// Whether the options differ from section 5's model (bilateral contact, linear tyres).
pub fn is_section_5(lift: &LiftConfig) -> bool {
    lift.contact == Contact::Bilateral && lift.tyres == Tyres::Linear
}

/// The refusal of the options for the tractor-semitrailer where it has neither (`tanker
/// rollover`, `tanker tilt`).
pub fn refuse_articulated(lift: &LiftConfig) -> Result<(), String> {
    if is_section_5(lift) {
        Ok(())
    } else {
        Err("--contact unilateral and --tyres magic-formula are built for the single unit only so far (docs/model.md 11.2); the tractor-semitrailer takes --tyres magic-formula in `tanker simulate` only (docs/model.md 11.4) and keeps section 8's bilateral contact".into())
    }
}

impl LiftArgs {
    /// The tractor-semitrailer's tyres of these options (docs/model.md 11.4): bilateral contact
    /// only, `--tyres-per-side` with three values (default 1,4,4), refused by name with limits.
    pub fn axle_tyres(&self) -> Result<tanker_slosh::articulated::AxleTyres, String> {
        let (contact, tyres) = self.contact_and_tyres()?;
        if contact != Contact::Bilateral {
            return Err("--contact unilateral is built for the single unit only so far (docs/model.md 11.2); the tractor-semitrailer keeps section 8's bilateral contact".into());
        }
        let d = tanker_slosh::articulated::AxleTyres::default();
        let tyres_per_side = match self.tyres_per_side.as_deref() {
            None => d.tyres_per_side,
            Some(&[a, b, c]) => [a, b, c],
            Some(v) => {
                return Err(format!(
                    "--tyres-per-side takes 3 values (axle groups 1, 2, 3) for the tractor-semitrailer, got {}",
                    v.len()
                ))
            }
        };
        let t = tanker_slosh::articulated::AxleTyres {
            tyres,
            road_friction: self.road_friction,
            tyres_per_side,
        };
        t.validate().map_err(|e| e.to_string())?;
        Ok(t)
    }
}

/// Prints (stderr) the Magic Formula's implied cornering stiffness per axle next to the preset's
/// linear one.
pub fn print_cornering_stiffness(m: &LiftModel) {
    if m.lift_config().tyres != Tyres::MagicFormula {
        return;
    }
    let tr = &m.model().config().truck;
    let k = m.implied_cornering_stiffness();
    eprintln!(
        "tanker: magic-formula tyres at the static axle loads: cornering stiffness front {:.0} N/rad, rear {:.0} N/rad (the linear tyres': {:.0} and {:.0})",
        k[0], k[1], tr.front_cornering_stiffness, tr.rear_cornering_stiffness
    );
}

/// `tanker simulate` with the wheel-lift options: the single unit's [`LiftModel`] through the
/// manoeuvre (its signal evaluated at every integrator stage) or the --input table, the columns of
/// [`LIFT_OUTPUTS`] as CSV; lifts, landings and the end state on stderr.
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    config: ModelConfig,
    lift: LiftConfig,
    fill: f64,
    man: Option<Maneuver>,
    table: Option<InputTable>,
    duration: f64,
    dt: f64,
    units: bool,
    mut w: impl Write,
    plot: Option<&std::path::Path>,
) -> Result<(), String> {
    if !(dt.is_finite() && dt > 0.0 && duration.is_finite() && duration > 0.0) {
        return Err(format!(
            "--dt {dt} and --duration {duration} must be finite and > 0"
        ));
    }
    let mut m = LiftModel::new(config, lift, fill).map_err(|e| e.to_string())?;
    print_cornering_stiffness(&m);
    let mode = config.mode;
    let drive = |t: f64| {
        let (steer, a_y) = crate::simulate::signal_at(table.as_ref(), man.as_ref(), mode, t);
        Drive {
            steer: steer.unwrap_or(0.0),
            a_y: a_y.unwrap_or(0.0),
            tilt: 0.0,
        }
    };
    let mut header = String::from(if units { "time [s]" } else { "time" });
    for spec in &LIFT_OUTPUTS {
        header.push(',');
        header.push_str(spec.name);
        if units {
            header.push_str(&format!(" [{}]", spec.unit));
        }
    }
    writeln!(w, "{header}").map_err(crate::write_error)?;
    let d0 = drive(0.0);
    m.set_state(0.0, [0.0; 8], Phase::Contact, d0)
        .map_err(|e| e.to_string())?;
    let n = (duration / dt).round().max(1.0) as usize;
    let (mut lifts, mut landings, mut slid, mut tipped_at) = (0, 0, false, None);
    let mut lift_max = 0.0f64;
    let mut line = String::new();
    let mut status = Ok(());
    let mut series: Vec<LiftOutputs> = Vec::new();
    for k in 0..=n {
        let o = m.outputs();
        if plot.is_some() {
            series.push(o);
        }
        line.clear();
        line.push_str(&time_text(o.time));
        for spec in &LIFT_OUTPUTS {
            line.push(',');
            line.push_str(&(spec.value)(&o).to_string());
        }
        writeln!(w, "{line}").map_err(crate::write_error)?;
        slid |= o.sliding;
        lift_max = lift_max.max(o.lift_height[0]);
        if m.lifts() > lifts {
            lifts = m.lifts();
            let (lifted, on) = if m.phase() == Phase::Pivot(1) {
                ("left", "right")
            } else {
                ("right", "left")
            };
            eprintln!(
                "tanker: t = {} s: the {lifted} wheels lift (the unit pivots on its {on} tyres)",
                time_text(o.time)
            );
        }
        if m.landings() > landings {
            landings = m.landings();
            eprintln!(
                "tanker: t = {} s: the lifted wheels land again (impact loss so far {:.1} J)",
                time_text(o.time),
                m.impact_energy_loss()
            );
        }
        if o.rolled_over {
            tipped_at = Some(o.time);
            eprintln!(
                "tanker: t = {} s: the unit has rolled over (its centre of gravity is past the outer contact line); the run ends here",
                time_text(o.time)
            );
            break;
        }
        if k == n {
            break;
        }
        let h = if k + 1 < n { dt } else { duration - o.time };
        if h <= 0.0 {
            break;
        }
        if let Err(e) = m.step_driven(h, drive) {
            status = Err(e.to_string());
            break;
        }
    }
    w.flush().map_err(crate::write_error)?;
    if let Some(path) = plot {
        plot_run(path, &series)?;
    }
    let end = if tipped_at.is_some() {
        EndState::Tipped
    } else if slid {
        EndState::Slid
    } else {
        EndState::Recovered
    };
    eprintln!(
        "tanker: {} lift(s), {} landing(s), largest lift height {:.4} m, impact loss {:.1} J; end state: {}",
        lifts,
        landings,
        lift_max,
        m.impact_energy_loss(),
        end.name()
    );
    status
}

/// The figure of a run through the lift: roll angles, lift height per axle (with the two-inch
/// line) and LTR (with +-1) against time.
fn plot_run(path: &std::path::Path, series: &[LiftOutputs]) -> Result<(), String> {
    let t: Vec<f64> = series.iter().map(|o| o.time).collect();
    let panels = run_panels(&t, series, "");
    crate::report::plot::figure(path, "Through the wheel lift", (3, 1), (800, 280), &panels)
}

/// The three panels of a run through the lift (`t`: the samples' times), their titles after
/// `prefix`: roll angles (phi, psi and their sum), lift height per axle with the two-inch line,
/// and the unclipped LTR with +-1, against time.
pub fn run_panels<'a>(
    t: &'a [f64],
    series: &[LiftOutputs],
    prefix: &str,
) -> [crate::report::plot::Panel<'a>; 3] {
    use crate::report::plot::{Line, Panel, EXTRA_COLORS};
    let col = |f: &dyn Fn(&LiftOutputs) -> f64| series.iter().map(f).collect::<Vec<f64>>();
    [
        Panel::new(format!("{prefix}Roll"), "time [s]", "roll [deg]")
            .line(Line::new(
                "body against the road (phi + psi)",
                t,
                col(&|o| (o.roll_angle + o.unit_roll).to_degrees()),
                EXTRA_COLORS[0],
            ))
            .line(Line::new(
                "suspension (phi)",
                t,
                col(&|o| o.roll_angle.to_degrees()),
                EXTRA_COLORS[2],
            ))
            .line(
                Line::new(
                    "unit about its outer tyres (psi)",
                    t,
                    col(&|o| o.unit_roll.to_degrees()),
                    EXTRA_COLORS[1],
                )
                .dashed(),
            ),
        Panel::new(
            format!("{prefix}Lift height (two-inch line)"),
            "time [s]",
            "lift height [m]",
        )
        .line(Line::new(
            "axle 1",
            t,
            col(&|o| o.lift_height[0]),
            EXTRA_COLORS[0],
        ))
        .line(Line::new("axle 2", t, col(&|o| o.lift_height[1]), EXTRA_COLORS[1]).dashed())
        .reference(tanker_slosh::rollover::through_lift::TWO_INCH),
        Panel::new(
            format!("{prefix}Load-transfer ratio (unclipped)"),
            "time [s]",
            "LTR [-]",
        )
        .line(Line::new(
            "LTR",
            t,
            col(&|o| o.load_transfer_ratio),
            EXTRA_COLORS[0],
        ))
        .reference(1.0),
    ]
}

#[derive(clap::Args, Debug)]
pub struct TiltArgs {
    /// single-unit (default: the wheel-lift model on a tilted table, exact trigonometry) |
    /// tractor-semitrailer (section 3's quasi-static roll-plane model on the tilted table, linear
    /// in the roll angles).
    #[arg(long)]
    pub vehicle: Option<String>,
    /// Your own vehicle: a .toml or .json file overriding the preset's values (single-unit or
    /// tractor-semitrailer keys, as `tanker threshold --vehicle-file` takes them).
    #[arg(long, value_name = "FILE")]
    pub vehicle_file: Option<std::path::PathBuf>,
    /// Parameter preset: paper | typical.
    #[arg(long, default_value = "paper")]
    pub preset: String,
    #[command(flatten)]
    pub tank: TankArgs,
    /// Tractor-semitrailer: per-compartment volume fills, front to rear (e.g. 0.8,0,0.8,0.5),
    /// instead of every compartment at --fill.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub fills: Option<Vec<f64>>,
    /// sloshing | rigid (tractor-semitrailer: section 3's quasi-static | ordinary method).
    #[arg(long, default_value = "sloshing")]
    pub liquid: String,
    /// Slosh damping ratio zeta [-] (the liquid settles on the slowly tilted table with some;
    /// default 0.1). Single unit only: section 3's model is at rest.
    #[arg(long, allow_negative_numbers = true)]
    pub damping: Option<f64>,
    /// Tilt rate of the table [deg/s] (slow: the test is quasi-static; default 0.25). Single unit
    /// only: section 3's model is at rest.
    #[arg(long, allow_negative_numbers = true)]
    pub rate: Option<f64>,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
    /// Instead of one case: the tilt-table result over fills 0.1-0.9 (sloshing and rigid liquid)
    /// against the steady-turn threshold of section 9 and the rigid vehicle's T / (2 h), as SVG
    /// (single unit).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<std::path::PathBuf>,
}

/// `tanker tilt`'s default tilt rate [deg/s].
pub const TILT_RATE_DEG: f64 = 0.25;

/// `tanker tilt`'s default slosh damping ratio [-].
pub const TILT_DAMPING: f64 = 0.1;

/// One cargo's curves of [`tilt_panel`], per fill: tan(tilt angle), the steady-turn threshold
/// [g], the rigid vehicle's T / (2 h), and whether the ramp left the model's range before the lift.
pub struct TiltSeries {
    pub liquid: LiquidModel,
    pub tan: Vec<f64>,
    pub steady: Vec<f64>,
    pub rigid: Vec<f64>,
    pub invalid: Vec<bool>,
}

/// The tilt table against the steady-turn threshold over fill (`tanker tilt --plot` and the
/// report's study 13): one colour per cargo, the steady turn dashed, the rigid vehicle's T / (2 h)
/// once (the same centre of gravity for both cargoes), open circles where the ramp left the
/// model's range of validity before the lift.
pub fn tilt_panel<'a>(
    title: impl Into<String>,
    fills: &'a [f64],
    series: &[TiltSeries],
) -> crate::report::plot::Panel<'a> {
    use crate::report::plot::{Line, Panel, EXTRA_COLORS, ORDINARY_COLOR};
    let mut panel = Panel::new(title, "fill (volume fraction)", "tan(tilt angle) | a_y / g");
    let mut marks = Vec::new();
    for s in series {
        let color = if s.liquid == LiquidModel::Sloshing {
            EXTRA_COLORS[0]
        } else {
            ORDINARY_COLOR
        };
        let name = s.liquid.name();
        panel = panel
            .line(Line::new(
                format!("tilt table, {name}"),
                fills,
                s.tan.clone(),
                color,
            ))
            .line(
                Line::new(
                    format!("steady turn (section 9), {name}"),
                    fills,
                    s.steady.clone(),
                    color,
                )
                .dashed(),
            );
        if s.liquid == LiquidModel::Sloshing {
            panel = panel.line(
                Line::new(
                    "rigid vehicle T/(2h)",
                    fills,
                    s.rigid.clone(),
                    EXTRA_COLORS[2],
                )
                .dashed(),
            );
        }
        marks.extend(
            fills
                .iter()
                .zip(&s.tan)
                .zip(&s.invalid)
                .filter(|(_, bad)| **bad)
                .map(|((f, t), _)| (*f, *t)),
        );
    }
    if marks.is_empty() {
        panel
    } else {
        panel.marks(marks, "left the model's range before the lift")
    }
}

/// The tilt table of `config` (its truck, tank, liquid and slosh damping) at volume fill `fill`
/// and tilt rate `rate` [rad/s], beside the same truck's steady-turn threshold [g] (section 9, in
/// `config`'s mode, vehicle by default): one point of `tanker tilt --plot` and one row of the
/// report's study 13.
pub fn tilt_beside_steady_turn(
    config: ModelConfig,
    fill: f64,
    rate: f64,
) -> Result<(TiltTable, f64), tanker_slosh::Error> {
    let t = tilt_table(config, fill, rate)?;
    let model = tanker_slosh::Model::with_inputs(
        config,
        tanker_slosh::Inputs {
            fill,
            ..tanker_slosh::Inputs::default()
        },
    )?;
    let steady = tanker_slosh::rollover::dynamic::steady_state_threshold(&model)?;
    Ok((t, steady.g()))
}

/// The figure of `tanker tilt --plot`: [`tilt_panel`] for both cargoes, against the steady-turn
/// threshold [g] of the same truck in vehicle mode at the default speed (section 9).
fn tilt_plot(path: &std::path::Path, base: ModelConfig, rate: f64) -> Result<(), String> {
    use crate::report::plot::figure;
    let fills: Vec<f64> = (1..=9).map(|i| f64::from(i) / 10.0).collect();
    let mut series = Vec::new();
    for liquid in [LiquidModel::Sloshing, LiquidModel::Rigid] {
        let mut s = TiltSeries {
            liquid,
            tan: Vec::new(),
            steady: Vec::new(),
            rigid: Vec::new(),
            invalid: Vec::new(),
        };
        for &fill in &fills {
            let config = ModelConfig { liquid, ..base };
            let (t, steady) =
                tilt_beside_steady_turn(config, fill, rate).map_err(|e| e.to_string())?;
            s.tan.push(t.tan_tilt());
            s.rigid.push(t.rigid_t_over_2h);
            s.invalid.push(t.left_validity.is_some());
            s.steady.push(steady);
            eprintln!(
                "tanker: {} fill {fill:.1}: tan(tilt) {:.4}, steady-turn threshold {:.4} g, rigid vehicle T/(2h) {:.4}{}",
                liquid.name(),
                t.tan_tilt(),
                steady,
                t.rigid_t_over_2h,
                t.left_validity
                    .map(|(a, why)| format!(" (left the model's range at {:.2} deg: {why})", a.to_degrees()))
                    .unwrap_or_default()
            );
        }
        series.push(s);
    }
    let panel = tilt_panel(
        "Tilt table against the steady-turn threshold",
        &fills,
        &series,
    );
    figure(path, "tanker tilt", (1, 1), (800, 480), &[panel])
}

/// The tilt-table result.
#[derive(Debug, Serialize)]
struct TiltResult {
    vehicle: &'static str,
    fill: f64,
    liquid: &'static str,
    /// The table's angle where all wheels of one side have lifted [deg] and its tangent.
    tilt_angle_deg: f64,
    tan_tilt: f64,
    /// The axles whose wheels lifted there (the single unit lifts both together).
    axle: Vec<usize>,
    /// The suspension roll there [rad].
    roll_angle: f64,
    /// The rigid vehicle's T / (2 h) at rest, for comparison (h: centre-of-gravity height).
    rigid_t_over_2h: f64,
    cg_height: f64,
    /// False when the ramp left the wheel-lift model's range of validity before the lift (the
    /// angle is then an estimate): where [deg] and why.
    valid: bool,
    invalid_at_deg: Option<f64>,
    invalid_reason: Option<&'static str>,
}

/// `tanker tilt`: the tilt-table test (SAE J2180, ISO 16333, UN ECE R111): the single unit at rest
/// on a plane tilted at --rate until all wheels of one side have lifted (unilateral contact,
/// docs/model.md 11.2), or the tractor-semitrailer through section 3's quasi-static model
/// ([`tilt_semitrailer`]); prints the angle and its tangent.
pub fn tilt(args: &TiltArgs) -> Result<(), String> {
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
        Some(OwnVehicle::SingleUnit(t)) => t,
        Some(OwnVehicle::TractorSemitrailer(v)) => return tilt_semitrailer(args, v.roll),
        None if named == Some(crate::rollover::VehicleKind::TractorSemitrailer) => {
            return tilt_semitrailer(
                args,
                tanker_slosh::articulated::ArticulatedParams::preset(preset).roll,
            )
        }
        None => preset.truck(),
    };
    if args.fills.is_some() {
        return Err("--fills (one fill per compartment) needs --vehicle tractor-semitrailer: the single unit's tank has one fill (--fill)".into());
    }
    let rate_deg = args.rate.unwrap_or(TILT_RATE_DEG);
    if !(rate_deg.is_finite() && rate_deg > 0.0 && rate_deg <= 5.0) {
        return Err(format!(
            "--rate {rate_deg}: must lie in (0, 5] deg/s (the test is quasi-static)"
        ));
    }
    let liquid = LiquidModel::from_name(&args.liquid).ok_or_else(|| {
        format!(
            "unknown liquid model '{}' (expected {})",
            args.liquid,
            LiquidModel::names_text()
        )
    })?;
    let section = args.tank.section()?;
    let rate = rate_deg.to_radians();
    let base = ModelConfig {
        tank: section,
        slosh_damping_ratio: args.damping.unwrap_or(TILT_DAMPING),
        truck,
        ..ModelConfig::default()
    };
    if let Some(path) = &args.plot {
        return tilt_plot(path, base, rate);
    }
    let t = tilt_table(ModelConfig { liquid, ..base }, args.tank.fill, rate)
        .map_err(|e| e.to_string())?;
    let (angle, roll, h) = (t.angle, t.roll_angle, t.cg_height);
    let ratio = t.rigid_t_over_2h;
    let r = TiltResult {
        vehicle: "single-unit",
        fill: args.tank.fill,
        liquid: liquid.name(),
        tilt_angle_deg: angle.to_degrees(),
        tan_tilt: angle.tan(),
        axle: vec![1, 2],
        roll_angle: roll,
        rigid_t_over_2h: ratio,
        cg_height: h,
        valid: t.left_validity.is_none(),
        invalid_at_deg: t.left_validity.map(|(a, _)| a.to_degrees()),
        invalid_reason: t.left_validity.map(|(_, w)| w),
    };
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&r).map_err(|e| e.to_string())?
        );
    } else {
        println!(
            "tilt table ({} liquid, fill {}): all wheels of one side (axles 1 and 2) lift at {:.3} deg, tan = {:.4} (= {:.4} g of lateral acceleration quasi-statically)",
            r.liquid, r.fill, r.tilt_angle_deg, r.tan_tilt, r.tan_tilt
        );
        println!(
            "suspension roll there {:.4} rad; the rigid vehicle's T/(2h) = {:.4} (h = {:.3} m)",
            r.roll_angle, r.rigid_t_over_2h, r.cg_height
        );
        if let (Some(at), Some(why)) = (r.invalid_at_deg, r.invalid_reason) {
            println!(
                "warning: the model leaves its range of validity at {at:.3} deg, before the lift ({why}): the angle is an estimate"
            );
        }
    }
    Ok(())
}

/// Section 3's method standing for `liquid` on the tractor-semitrailer's tilt table: the ordinary
/// truck for a rigid liquid, the quasi-static method for a sloshing one (the improved method's
/// amplification is a turn's, docs/model.md 11.3).
pub fn semitrailer_method(liquid: LiquidModel) -> Method {
    match liquid {
        LiquidModel::Rigid => Method::Ordinary,
        _ => Method::QuasiStatic,
    }
}

/// The tractor-semitrailer's tilt-table result (section 3's quasi-static model).
#[derive(Debug, Serialize)]
struct SemitrailerTiltResult {
    vehicle: &'static str,
    /// What computed it: section 3's quasi-static roll-plane model, linear in the roll angles.
    model: &'static str,
    tank: &'static str,
    /// Volume fills of the four compartments, front to rear.
    fills: [f64; 4],
    liquid: &'static str,
    /// Section 3's method standing for the liquid (quasi-static | ordinary).
    method: &'static str,
    /// The table's angle where the vehicle tips (axles 2 and 3 both lifted, or an earlier peak)
    /// [deg] and its tangent.
    tilt_angle_deg: f64,
    tan_tilt: f64,
    /// The axles lifted there, in the order they lifted.
    axle: Vec<usize>,
    /// The axle that lifts first and the table's angle then [deg].
    first_lift_axle: Option<usize>,
    first_lift_angle_deg: Option<f64>,
    /// The axle whose lift completed axles 2 and 3 at the tilt angle (null when a_y peaked
    /// earlier or they never both lifted).
    last_lift_axle: Option<usize>,
    /// True when section 3's a_y peaked before axles 2 and 3 had both lifted (the tip is there).
    peaked: bool,
    /// Roll angles relative to the table there: th_s1..th_s3, th_u1..th_u3 [rad].
    roll: [f64; 6],
    /// Section 3's steady-turn threshold of the same vehicle and loading (level road) [g].
    steady_turn_threshold: f64,
    /// The rigid vehicle's T / (2 h), for comparison, and h [m].
    rigid_t_over_2h: f64,
    cg_height: f64,
    /// False when something in `warnings` limits the answer (the angle is then an estimate).
    valid: bool,
    warnings: Vec<String>,
}

/// `tanker tilt --vehicle tractor-semitrailer`: [`semitrailer_tilt_table`] of `vehicle` with the
/// tank preset, fills and liquid of `args` (sloshing: section 3's quasi-static method; rigid: the
/// ordinary truck); text or JSON.
fn tilt_semitrailer(args: &TiltArgs, vehicle: SemitrailerParams) -> Result<(), String> {
    for (given, name) in [
        (args.rate.is_some(), "--rate"),
        (args.damping.is_some(), "--damping"),
        (args.plot.is_some(), "--plot"),
    ] {
        if given {
            return Err(format!("{name}: the tractor-semitrailer's tilt table is section 3's quasi-static model at rest (docs/model.md 11.3), with no tilt rate, slosh damping or plot; {name} is the single unit's"));
        }
    }
    if args.tank.a.is_some() || args.tank.tank.eq_ignore_ascii_case("custom") {
        return Err("--tank custom / --a --b: section 3's model takes the paper's tanks T1..T5 (docs/model.md section 3)".into());
    }
    let tank = TankPreset::parse(&args.tank.tank).ok_or_else(|| {
        format!(
            "unknown tank '{}' (expected T1, T2, T3, T4 or T5)",
            args.tank.tank
        )
    })?;
    let liquid = LiquidModel::from_name(&args.liquid).ok_or_else(|| {
        format!(
            "unknown liquid model '{}' (expected {})",
            args.liquid,
            LiquidModel::names_text()
        )
    })?;
    let method = semitrailer_method(liquid);
    let fills = crate::simulate::compartment_fills(&args.fills, args.tank.fill)?;
    if let Some(f) = fills.iter().find(|f| !(0.0..=1.0).contains(*f)) {
        let name = if args.fills.is_some() {
            "--fills"
        } else {
            "--fill"
        };
        return Err(format!("{name} {f}: a volume fill must lie in [0, 1]"));
    }
    let scenario = Scenario {
        fills,
        ..Scenario::new(vehicle, tank, fills[0], method)
    };
    let t = semitrailer_tilt_table(&scenario).map_err(|e| e.to_string())?;
    let warnings = t.validity();
    let r = SemitrailerTiltResult {
        vehicle: "tractor-semitrailer",
        model: "section 3 quasi-static roll plane, linear in the roll angles",
        tank: tank.name(),
        fills,
        liquid: liquid.name(),
        method: method.name(),
        tilt_angle_deg: t.angle.to_degrees(),
        tan_tilt: t.tan_tilt(),
        axle: t.lifted_axles(),
        first_lift_axle: t.first_lift.map(|(a, _)| a),
        first_lift_angle_deg: t.first_lift.map(|(_, th)| th.to_degrees()),
        last_lift_axle: t.last_lift_axle(),
        peaked: t.threshold.peaked,
        roll: t.threshold.at.roll,
        steady_turn_threshold: t.steady_turn,
        rigid_t_over_2h: t.rigid_t_over_2h,
        cg_height: t.cg_height,
        valid: warnings.is_empty(),
        warnings,
    };
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&r).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    let which = if r.axle.len() == 1 { "axle" } else { "axles" };
    let axles = r
        .axle
        .iter()
        .map(|a| a.to_string())
        .collect::<Vec<_>>()
        .join(", ");
    let how = if r.peaked {
        format!("rolls over at a peak of section 3's a_y, {which} {axles} lifted, before axles 2 and 3 have both lifted,")
    } else if r.last_lift_axle.is_some() {
        format!("rolls over (section 3's end point: axles 2 and 3 lifted; lifted: {axles})")
    } else {
        format!("reaches the largest a_y of section 3's path (lifted: {axles})")
    };
    println!(
        "tilt table of the tractor-semitrailer ({} liquid: section 3's {} method; {}, fills {:?}): it {how} at {:.3} deg, tan = {:.4}",
        r.liquid, r.method, r.tank, r.fills, r.tilt_angle_deg, r.tan_tilt
    );
    if let (Some(a), Some(th)) = (r.first_lift_axle, r.first_lift_angle_deg) {
        let last = r
            .last_lift_axle
            .map(|l| format!(", axle {l} last"))
            .unwrap_or_default();
        println!("axle {a} lifts first, at {th:.3} deg{last}");
    }
    println!(
        "section 3's steady-turn threshold of the same loading: {:.4} g; the rigid vehicle's T/(2h) = {:.4} (h = {:.3} m); trailer roll there {:.4} rad",
        r.steady_turn_threshold, r.rigid_t_over_2h, r.cg_height, r.roll[2]
    );
    println!("section 3's model is linear in the roll angles (small-angle): the angle is its quasi-static answer, not the exact trigonometry of the single unit's tilt table");
    for w in &r.warnings {
        println!("warning: {w}: the angle is an estimate");
    }
    Ok(())
}
