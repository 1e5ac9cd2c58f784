//! The model core: the physics of partially filled tank vehicles, and nothing else.
//!
//! This module knows nothing of FMI, C or the command line; the faces (`crate::fmi2`,
//! `crate::capi`, the `tanker` binary) import it, never the other way round. Equations and their
//! departures from the printed paper are told in `docs/model.md`; each module names its sections.
//!
//! - [`params`]: parameter structs with defaults and the one place that names each limit;
//! - [`tank`]: elliptic cross-section, fill conversions, level and tilted-surface centroids (section 2);
//! - [`pendulum`]: the trammel pendulum and its eq (39) fit (section 4);
//! - [`modal`]: linear potential sloshing by finite elements, the `modal` pendulum source (section 4);
//! - [`outputs`]: the outputs table (name, unit, description, accessor) every face reads;
//! - [`vehicle`]: the single-unit yaw-roll-slosh truck and its three modes (section 5);
//! - [`liquid`]: the liquid alone as a load element for the host's own vehicle (section 10);
//! - [`articulated`]: the tractor tank-semitrailer in motion, yaw-roll-slosh (section 8);
//! - [`rollover`]: roll-plane rollover thresholds of the tractor tank-semitrailer (section 3);
//! - [`lifecycle`]: the one model lifecycle (state, kept first stage, rollback, outputs, snapshot)
//!   over each vehicle's equations (appendix, "One lifecycle");
//! - [`integrate`]: embedded Runge-Kutta pairs with error control, no allocation per step;
//! - [`maneuver`]: open-loop input signals of the paper's tests;
//! - [`trig`]: sin/cos kernels for the right-hand side;
//! - [`tyre`]: the Magic Formula truck tyre that saturates (section 11.1);
//! - [`dual`]: forward-mode dual numbers, the scalar the right-hand side is generic over;
//! - [`error`]: the core's one error type;
//! - [`coded`]: interface codes and names of the enumerations;
//! - [`typical`]: the `typical` preset's published numbers and the rule that composes them (section 8.10).

#[macro_use]
pub mod coded;
pub mod articulated;
pub mod dual;
pub mod error;
pub mod integrate;
pub mod lifecycle;
pub mod liquid;
pub mod maneuver;
pub mod modal;
pub mod outputs;
pub mod params;
pub mod pendulum;
pub mod rollover;
pub mod tank;
pub mod trig;
pub mod typical;
pub mod tyre;
pub mod vehicle;

/// The unit tests' pseudo-random numbers: Marsaglia's xorshift64 from `seed` (not 0), each call the
/// next 64-bit state (repeatable, no dependency).
#[cfg(test)]
pub(crate) fn xorshift(mut seed: u64) -> impl FnMut() -> u64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    }
}
