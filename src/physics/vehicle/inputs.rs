//! The inputs of the single unit (docs/model.md section 5, "State and inputs"): the steer, the
//! prescribed lateral acceleration and the fill, held constant over a step, and their validation.

use crate::params::{check_finite, check_fraction, ParamError};

/// Inputs held constant over a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    /// Steer input [rad]; road-wheel angle = steer / steering_ratio (vehicle mode).
    pub steer: f64,
    /// Prescribed lateral acceleration of the tank [m/s^2] (roll_plane and tank modes).
    pub a_y: f64,
    /// Liquid volume fraction [-], 0..1.
    pub fill: f64,
}

impl Default for Inputs {
    fn default() -> Self {
        Self {
            steer: 0.0,
            a_y: 0.0,
            fill: 0.6,
        }
    }
}

impl Inputs {
    /// Validates the inputs (finite; fill in [0, 1]).
    #[inline]
    pub fn validate(&self) -> Result<(), ParamError> {
        check_finite("steer", self.steer)?;
        check_finite("a_y", self.a_y)?;
        check_fraction("fill", self.fill)?;
        Ok(())
    }
}
