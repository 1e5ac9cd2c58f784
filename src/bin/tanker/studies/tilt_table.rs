//! The report's study 13: the tilt table (docs/model.md section 11.3), the single unit's and the
//! tractor-semitrailer's. The module's conventions are the parent's ([`super`]).

use super::*;

/// Study 13's volume fills.
pub const TILT_FILLS: [f64; 9] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9];
/// Study 13's tilt rate [deg/s] and slosh damping ratio: `tanker tilt`'s defaults.
pub use crate::lift::{TILT_DAMPING, TILT_RATE_DEG};

/// One fill and cargo of study 13.
#[derive(Debug, Clone, Serialize)]
pub struct TiltRow {
    pub volume_fill: f64,
    pub liquid: &'static str,
    /// The table's angle where all wheels of one side have lifted [deg] and its tangent.
    pub angle_deg: f64,
    pub tan_tilt: f64,
    /// The same truck's steady-turn threshold (section 9, vehicle mode, the default speed) [g].
    pub steady_turn_g: f64,
    /// The rigid vehicle's T / (2 h).
    pub rigid_t_over_2h: f64,
    /// Where the ramp left the wheel-lift model's range before the lift: the table's angle [deg]
    /// and why (None: valid throughout).
    pub invalid_at_deg: Option<f64>,
    pub invalid_reason: Option<&'static str>,
}

/// One fill and cargo of study 13's tractor-semitrailer (section 3's model on the tilted table).
#[derive(Debug, Clone, Serialize)]
pub struct SemitrailerTiltRow {
    pub volume_fill: f64,
    pub liquid: &'static str,
    /// The table's angle where the vehicle rolls over [deg] and its tangent.
    pub angle_deg: f64,
    pub tan_tilt: f64,
    /// Section 3's steady-turn threshold of the same loading [g].
    pub section3_g: f64,
    /// The axle that lifts first and the table's angle then [deg].
    pub first_lift_axle: Option<usize>,
    pub first_lift_angle_deg: Option<f64>,
    /// The axles lifted at the roll-over, in lifting order.
    pub lifted: Vec<usize>,
    /// What limits the answer (section 3's warnings, parameter limits); empty: nothing.
    pub warnings: Vec<String>,
}

/// Study 13: the tilt-table test (SAE J2180, ISO 16333, UN ECE R111; docs/model.md section 11.3)
/// of the paper's single unit, tank T3, over fill for sloshing and rigid cargo, against its
/// steady-turn threshold and the rigid vehicle's T / (2 h): `tanker tilt --plot`'s data; and the
/// paper's tractor-semitrailer at the same fills through section 3's model on the tilted table
/// (`tanker tilt --vehicle tractor-semitrailer`).
#[derive(Debug, Clone, Serialize)]
pub struct TiltStudy {
    pub tank: &'static str,
    pub rate_deg_s: f64,
    pub slosh_damping_ratio: f64,
    pub rows: Vec<TiltRow>,
    pub semitrailer: Vec<SemitrailerTiltRow>,
}

impl TiltStudy {
    pub fn row(&self, fill: f64, liquid: &str) -> &TiltRow {
        self.rows
            .iter()
            .find(|r| (r.volume_fill - fill).abs() < 1e-9 && r.liquid == liquid)
            .expect("study 13 row")
    }

    pub fn semitrailer_row(&self, fill: f64, liquid: &str) -> &SemitrailerTiltRow {
        self.semitrailer
            .iter()
            .find(|r| (r.volume_fill - fill).abs() < 1e-9 && r.liquid == liquid)
            .expect("study 13 tractor-semitrailer row")
    }
}

/// Runs study 13 (one `tick` per row).
pub fn tilt_study(tick: Tick) -> Result<TiltStudy, Error> {
    let cases: Vec<(LiquidModel, f64)> = [LiquidModel::Sloshing, LiquidModel::Rigid]
        .into_iter()
        .flat_map(|l| TILT_FILLS.map(|f| (l, f)))
        .collect();
    let rows = cases
        .par_iter()
        .map(|&(liquid, fill)| -> Result<TiltRow, Error> {
            let config = ModelConfig {
                tank: TankPreset::T3.section(),
                liquid,
                slosh_damping_ratio: TILT_DAMPING,
                ..ModelConfig::default()
            };
            let (t, steady_turn_g) =
                crate::lift::tilt_beside_steady_turn(config, fill, TILT_RATE_DEG.to_radians())?;
            tick();
            Ok(TiltRow {
                volume_fill: fill,
                liquid: liquid.name(),
                angle_deg: t.angle.to_degrees(),
                tan_tilt: t.tan_tilt(),
                steady_turn_g,
                rigid_t_over_2h: t.rigid_t_over_2h,
                invalid_at_deg: t.left_validity.map(|(a, _)| a.to_degrees()),
                invalid_reason: t.left_validity.map(|(_, w)| w),
            })
        })
        .collect::<Result<Vec<_>, Error>>()?;
    let semitrailer = cases
        .iter()
        .map(|&(liquid, fill)| -> Result<SemitrailerTiltRow, Error> {
            let sc = tanker_slosh::quasi_static::Scenario::new(
                SemitrailerParams::default(),
                TankPreset::T3,
                fill,
                crate::lift::semitrailer_method(liquid),
            );
            let t = tanker_slosh::rollover::tilt_table::semitrailer_tilt_table(&sc)?;
            Ok(SemitrailerTiltRow {
                volume_fill: fill,
                liquid: liquid.name(),
                angle_deg: t.angle.to_degrees(),
                tan_tilt: t.tan_tilt(),
                section3_g: t.steady_turn,
                first_lift_axle: t.first_lift.map(|(a, _)| a),
                first_lift_angle_deg: t.first_lift.map(|(_, th)| th.to_degrees()),
                lifted: t.lifted_axles(),
                warnings: t.validity(),
            })
        })
        .collect::<Result<Vec<_>, Error>>()?;
    Ok(TiltStudy {
        tank: TankPreset::T3.name(),
        rate_deg_s: TILT_RATE_DEG,
        slosh_damping_ratio: TILT_DAMPING,
        rows,
        semitrailer,
    })
}
