//! The core's one error type: every failure of the physics (a value outside its limits, an
//! integrator that cannot advance) is a variant of [`Error`], so the faces map it to their own status
//! codes by its kind.

use super::integrate;
use super::params::ParamError;

/// Any error of the model core.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A parameter or input outside its limits.
    Param(ParamError),
    /// The integrator could not advance.
    Integration(integrate::IntegrationError),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Param(e) => e.fmt(f),
            Error::Integration(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for Error {}

impl From<ParamError> for Error {
    fn from(e: ParamError) -> Self {
        Error::Param(e)
    }
}

impl From<integrate::IntegrationError> for Error {
    fn from(e: integrate::IntegrationError) -> Self {
        Error::Integration(e)
    }
}
