//! Rollover thresholds (docs/model.md section 3): the quasi-static and improved quasi-static
//! roll-plane methods of the tractor tank-semitrailer.
//!
//! - [`semitrailer`]: the vehicle's parameters and the load bookkeeping of eq (9);
//! - [`amplification`]: the improved method's amplification coefficients (eqs 16-22);
//! - [`quasi_static`]: scenarios, thresholds, residuals and the threshold table;
//! - `path` (private): the equilibrium path tracer behind them.

pub mod amplification;
mod path;
pub mod quasi_static;
pub mod semitrailer;
