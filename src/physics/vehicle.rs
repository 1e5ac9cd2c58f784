//! Yaw-roll-slosh model of the single-unit tank truck (docs/model.md section 5; paper eqs 41-47, with the
//! errata of docs/model.md section 6 applied) and its two reduced modes `roll_plane` and `tank`.
//!
//! State x = [beta, r, phi, phi', theta, theta'] (sideslip, yaw rate, roll, roll rate, pendulum angle
//! and rate). The equations of motion are written M(q) [beta', r', phi'', theta'']^T = f(x, delta, V)
//! and solved densely: the full M, f and the steer column b = df/d delta are assembled as plain
//! arrays (`Equations::system`), M is factored by Gaussian elimination (`lu_factor`) and the
//! factors are solved with f + delta b (`lu_solve`); equal to a general LU of
//! [`Model::equations`] (tests/core.rs). Rolling bodies: sprung mass m_s at (0, h_s), fixed liquid
//! m_f at (0, h_s + h_f) and the ball m_p at (a_p sin theta, h_s + b - b_p cos theta) in the rolling
//! tank frame measured from the roll axis; the unsprung mass only translates.
//!
//! The parts, each in its own module:
//! - `state`: the state vector, its indices and names, dx/dt, the snapshot;
//! - `inputs`: the inputs and their validation;
//! - `bodies`: the pendulum and the bodies derived from the configuration and the fill;
//! - `kinematics`: the angles' sines and cosines and the ball's kinematics of one evaluation;
//! - `equations`: the equations of motion M a = f + delta b;
//! - `lu`: the solve of M a = f (elimination without pivoting);
//! - `terms`: the outputs that need an evaluation (forces, moment, lateral acceleration, LTR);
//! - `readout`: the outputs assembled, the finite-output check and the validity limits;
//! - `unit`: the single unit as a vehicle of the one lifecycle, and the [`Model`] over it;
//! - `stepping`: setting inputs, stepping, the right-hand side;
//! - `derivatives`: directional derivatives and the fill sensitivity;
//! - `steady_state`: the closed-form linear steady state.

/// The general (reference) assembly of the equations, the linearised check and the dense solve
/// on a general M and f: what the tests compare the fast right-hand side with; not part of the
/// documented API.
#[doc(hidden)]
pub mod reference;
#[doc(hidden)]
pub use reference::solve_structured;

/// The single unit through the wheel lift (docs/model.md section 11.2).
pub mod lift;

mod bodies;
mod derivatives;
mod equations;
mod inputs;
mod kinematics;
mod lu;
mod readout;
mod state;
mod steady_state;
mod stepping;
mod terms;
mod unit;

pub use super::outputs::Outputs;
pub use equations::Real;
pub use inputs::Inputs;
pub use readout::wheel_lifts;
pub use state::{idx, ModelState, State, STATE_NAMES};
pub use terms::{Evaluation, DIFFERENTIABLE_OUTPUTS};
pub use unit::{Model, Refilled, Unit, UnitKept};

pub(crate) use lu::{lu_factor, lu_solve};
pub(crate) use state::xdot_of;
