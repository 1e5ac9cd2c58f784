//! The FMU's inputs ([`FmuInputs`]): the single unit's (`steer`, `a_y`, `fill`; docs/model.md
//! section 5) plus `fill_1`..`fill_4`, one per compartment of the tractor-semitrailer
//! (docs/model.md section 8.9), validated with errors that name the variable (docs/limits.md).

use std::ops::{Deref, DerefMut};

use super::config::CompartmentFills;
use crate::articulated;
use crate::params::{check_fraction, ParamError};
use crate::quasi_static::N_COMPARTMENTS;
use crate::vehicle;

/// The FMU's inputs: the single unit's plus one fill per compartment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FmuInputs {
    pub unit: vehicle::Inputs,
    /// `fill_1`..`fill_4`, front to rear [-].
    pub fills: [f64; N_COMPARTMENTS],
}

impl Default for FmuInputs {
    /// The single unit's defaults; every `fill_k` starts at `fill`'s start.
    fn default() -> Self {
        let unit = vehicle::Inputs::default();
        Self {
            unit,
            fills: [unit.fill; N_COMPARTMENTS],
        }
    }
}

impl Deref for FmuInputs {
    type Target = vehicle::Inputs;
    fn deref(&self) -> &vehicle::Inputs {
        &self.unit
    }
}

impl DerefMut for FmuInputs {
    fn deref_mut(&mut self) -> &mut vehicle::Inputs {
        &mut self.unit
    }
}

impl FmuInputs {
    /// Validates every input, `fill_1`..`fill_4` included whether or not the vehicle reads them
    /// (an error names the variable, the value and the limit).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.unit.validate()?;
        for (k, f) in self.fills.iter().enumerate() {
            check_fraction(articulated::model::FILL_NAMES[k], *f)?;
        }
        Ok(())
    }

    /// The articulated model's inputs under `fills`.
    pub fn articulated(&self, fills: CompartmentFills) -> articulated::Inputs {
        articulated::Inputs {
            steer: self.unit.steer,
            a_y: self.unit.a_y,
            fills: match fills {
                CompartmentFills::Common => [self.unit.fill; N_COMPARTMENTS],
                CompartmentFills::Individual => self.fills,
            },
        }
    }
}
