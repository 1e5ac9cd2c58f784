//! tanker-slosh: rollover physics of partially filled tank vehicles.
//!
//! Models from Zheng et al., *Adv. Mech. Eng.* 2017, 9(6), as the project reads them in
//! `docs/model.md`. SI units everywhere (m, kg, s, rad, N); ISO 8855 axes (x forward, y left, z up).
//!
//! The crate has one core and three faces in the library, arrows pointing toward the physics:
//! - [`physics`]: the model core (no FMI, no C, no command line);
//! - [`fmi2`]: the FMI 2.0 face (`TankerSlosh.fmu`);
//! - [`fmi3`]: the FMI 3.0 face (`TankerSlosh3.fmu`);
//! - [`fmu`]: what both FMI faces share (the variable table, FMU states, XML helpers);
//! - [`capi`]: the C face (`include/tanker_slosh.h`).
//!
//! The command line (`src/bin/tanker/`) is one more face; only it uses clap, plotters, indicatif,
//! rayon and csv (behind the default `cli` feature), so none of them reaches the FMU's binary.

// Numerical kernels index several arrays with one index, and tests such as `!(x > 0.0)` refuse
// NaN in the same comparison: both are deliberate.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

/// Gravitational acceleration [m/s^2].
pub const G: f64 = 9.81;
/// Density of water [kg/m^3].
pub const WATER_DENSITY: f64 = 1000.0;

pub mod capi;
pub mod fmi2;
pub mod fmi3;
pub mod fmu;
pub mod physics;

// The core's modules under their short names: the public API of the physics.
pub use physics::articulated;
pub use physics::rollover::quasi_static;
pub use physics::{
    dual, error, integrate, lifecycle, liquid, maneuver, modal, outputs, params, pendulum,
    rollover, tank, trig, typical, tyre, vehicle,
};

pub use error::Error;
pub use params::{
    LiquidModel, Mode, ModelConfig, Num, ParamError, PendulumSource, SolverSettings, TruckParams,
};
pub use pendulum::PendulumParams;
pub use tank::{CentroidMethod, TankPreset, TankSection};
pub use vehicle::{Inputs, Model, ModelState, Outputs};

/// The C header as cbindgen generates it from `src/capi/mod.rs` now (compared with the checked-in
/// `include/tanker_slosh.h` by a test).
#[doc(hidden)]
pub const GENERATED_C_HEADER: &str = include_str!(concat!(env!("OUT_DIR"), "/tanker_slosh.h"));
