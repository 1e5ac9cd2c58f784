//! Rollover thresholds (docs/model.md sections 3 and 9): the quasi-static and improved
//! quasi-static roll-plane methods of the tractor tank-semitrailer, and the dynamic thresholds in
//! steer manoeuvres.
//!
//! - [`semitrailer`]: the vehicle's parameters and the load bookkeeping of eq (9);
//! - [`amplification`]: the improved method's amplification coefficients (eqs 16-22);
//! - [`quasi_static`]: scenarios, thresholds, residuals and the threshold table;
//! - `path` (private): the equilibrium path tracer behind them;
//! - [`articulated`]: the tractor tank-semitrailer of section 8 as a dynamic vehicle;
//! - [`dynamic`]: bisection on the steer amplitude of a manoeuvre until a wheel lifts (section 9);
//! - [`through_lift`]: the same through the lift, by the first-lift, two-inch and tip criteria,
//!   with the end state (section 11.3);
//! - [`tilt_table`]: the tilt-table test of the single unit (section 11.3).

pub mod amplification;
pub mod articulated;
pub mod dynamic;
mod path;
pub mod quasi_static;
pub mod semitrailer;
pub mod through_lift;
pub mod tilt_table;
