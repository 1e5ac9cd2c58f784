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
