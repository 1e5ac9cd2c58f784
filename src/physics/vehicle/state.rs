//! The state of the single unit (docs/model.md section 5, "State and inputs"): the state vector
//! x = [beta, r, phi, phi', theta, theta'], its indices and names, dx/dt from the accelerations,
//! and the snapshot that continues a simulation bit for bit.

use nalgebra::{SVector, Vector4};

use super::Inputs;

/// State vector [beta, r, phi, phi', theta, theta'] in rad and rad/s.
pub type State = SVector<f64, 6>;

/// Indices into [`State`].
pub mod idx {
    pub const BETA: usize = 0;
    pub const R: usize = 1;
    pub const PHI: usize = 2;
    pub const PHI_DOT: usize = 3;
    pub const THETA: usize = 4;
    pub const THETA_DOT: usize = 5;
}

/// Names of the state components, as the interfaces spell them.
pub const STATE_NAMES: [&str; 6] = [
    "sideslip",
    "yaw_rate",
    "roll_angle",
    "roll_rate",
    "pendulum_angle",
    "pendulum_rate",
];

/// dx/dt from the state and the accelerations [beta', r', phi'', theta''].
#[inline(always)]
pub(crate) fn xdot_of(x: &State, acc: &Vector4<f64>) -> State {
    State::from([
        acc[0],
        acc[1],
        x[idx::PHI_DOT],
        acc[2],
        x[idx::THETA_DOT],
        acc[3],
    ])
}

/// The part of a model that changes during a simulation: enough to continue bit-for-bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelState {
    pub time: f64,
    pub x: [f64; 6],
    pub h_next: f64,
    pub inputs: Inputs,
}
