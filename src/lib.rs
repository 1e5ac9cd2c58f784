//! tanker-slosh: rollover physics of partially filled tank vehicles.
//!
//! Models from Zheng et al., *Adv. Mech. Eng.* 2017, 9(6), as read by `MODEL.md`.
//! SI units everywhere (m, kg, s, rad, N); ISO 8855 axes (x forward, y left, z up).

/// Gravitational acceleration [m/s^2].
pub const G: f64 = 9.81;
/// Density of water [kg/m^3].
pub const WATER_DENSITY: f64 = 1000.0;

pub mod modal;
pub mod quasi_static;
pub mod tank;
pub mod trig;
pub mod capi;
pub mod integrate;
pub mod maneuver;
pub mod params;
pub mod pendulum;
pub mod studies;
pub mod vehicle;
pub mod fmi2;

pub use params::{LiquidModel, Mode, ModelConfig, ParamError, PendulumSource, SolverSettings, TruckParams};
pub use pendulum::PendulumParams;
pub use tank::{CentroidMethod, TankPreset, TankSection};
pub use vehicle::{Inputs, Model, ModelState, Outputs};

/// The C header as cbindgen generates it from `src/capi.rs` now (compared with the checked-in
/// `include/tanker_slosh.h` by a test).
#[doc(hidden)]
pub const GENERATED_C_HEADER: &str = include_str!(concat!(env!("OUT_DIR"), "/tanker_slosh.h"));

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
