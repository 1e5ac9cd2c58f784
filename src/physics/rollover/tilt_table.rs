//! The tilt-table test (docs/model.md section 11.3; SAE J2180, ISO 16333, UN ECE R111): the single
//! unit at rest in roll_plane mode on a plane tilted slowly about its x axis, with unilateral
//! contact, until all wheels of one side have lifted. One implementation for every face
//! (`tanker tilt`, the C ABI's `tanker_tilt`).

use crate::params::ParamError;
use crate::vehicle::lift::{Contact, Drive, LiftConfig, LiftModel};
use crate::{Error, Mode, ModelConfig};

/// Largest tilt the table reaches [rad] (80 deg): no lift by then is an error.
pub const MAX_TILT: f64 = 80.0 * std::f64::consts::PI / 180.0;

/// Largest tilt rate [rad/s] (5 deg/s: the test is quasi-static).
pub const MAX_RATE: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// Output step of the tilt ramp [s] (the lift is found at the first step that ends lifted).
pub const TILT_STEP: f64 = 0.01;

/// The tilt-table result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltTable {
    /// The table's angle at the end of the first step with all wheels of one side lifted [rad].
    pub angle: f64,
    /// The suspension roll there [rad].
    pub roll_angle: f64,
    /// The height of the whole vehicle's centre of gravity at rest above the road [m].
    pub cg_height: f64,
    /// The rigid vehicle's T / (2 h) at rest (h: `cg_height`), for comparison [-].
    pub rigid_t_over_2h: f64,
    /// Where the ramp first left the wheel-lift model's range of validity, if it did before the
    /// lift: the table's angle then [rad] and why (the model's `invalid`, e.g. the pendulum or the
    /// suspension roll past its limit).
    pub left_validity: Option<(f64, &'static str)>,
}

impl TiltTable {
    /// tan(angle): the lateral acceleration in g that the table stands for quasi-statically.
    pub fn tan_tilt(&self) -> f64 {
        self.angle.tan()
    }
}

/// The tilt-table test of the single unit `config` (its mode is set to roll_plane; its truck,
/// tank, liquid and slosh damping are used) at volume fill `fill`, the table tilted at `rate`
/// [rad/s] from level: the angle where all wheels of one side have lifted (the single unit lifts
/// both axles together). Refuses a rate outside (0, [`MAX_RATE`]] and a table that reaches
/// [`MAX_TILT`] without a lift.
pub fn tilt_table(config: ModelConfig, fill: f64, rate: f64) -> Result<TiltTable, Error> {
    if !(rate > 0.0 && rate <= MAX_RATE) {
        return Err(ParamError::new(
            "tilt rate",
            rate,
            format!("must lie in (0, {MAX_RATE}] rad/s (5 deg/s: the test is quasi-static)"),
        )
        .into());
    }
    let config = ModelConfig {
        mode: Mode::RollPlane,
        ..config
    };
    let lift = LiftConfig {
        contact: Contact::Unilateral,
        ..LiftConfig::default()
    };
    let mut m = LiftModel::new(config, lift, fill)?;
    let (h, _, _) = m.rest_properties();
    let limit = MAX_TILT / rate;
    let mut left_validity = None;
    while m.lifts() == 0 {
        if m.time() > limit {
            return Err(ParamError::new(
                "tilt angle",
                MAX_TILT,
                "reached without a lift (the vehicle does not lift on the table)",
            )
            .into());
        }
        m.step_driven(TILT_STEP, |t| Drive {
            tilt: rate * t,
            ..Drive::default()
        })?;
        if left_validity.is_none() && m.lifts() == 0 {
            left_validity = m.outputs().invalid.map(|why| (m.drive().tilt, why));
        }
    }
    Ok(TiltTable {
        angle: m.drive().tilt,
        roll_angle: m.state()[crate::vehicle::idx::PHI],
        cg_height: h,
        rigid_t_over_2h: config.truck.track_width / (2.0 * h),
        left_validity,
    })
}
