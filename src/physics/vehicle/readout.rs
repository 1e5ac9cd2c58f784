//! Reading the single unit's outputs (docs/model.md section 5, "Outputs"; docs/limits.md): the
//! [`Outputs`] assembled from the state and the kept terms, one output read where it is kept, the
//! check that refuses a non-finite output (the appendix, "Finite outputs"), and the first validity
//! limit the state breaks.

use super::state::{idx, State, STATE_NAMES};
use super::terms::DIFFERENTIABLE_OUTPUTS;
use super::unit::Unit;
use super::{Model, Outputs};
use crate::outputs::{N_OUTPUTS, OUTPUTS};
use crate::params::{self as limits, Breach, Mode};
use crate::Error;

impl Model {
    /// The outputs at the current time and state, assembled from the state and the kept terms (no
    /// evaluation here).
    #[inline]
    pub fn outputs(&self) -> Outputs {
        self.eq
            .outputs_of(&self.x, &self.outputs, self.inputs.steer)
    }

    /// The load-transfer ratio and the first validity limit the current state breaks: the
    /// [`Outputs`] `load_transfer_ratio` and `invalid`, without assembling the rest (what a step's
    /// end reports).
    #[inline]
    pub fn lift_and_validity(&self) -> (f64, Option<Breach>) {
        let ltr = self.outputs[4];
        (ltr, self.eq.validity(&self.x, self.inputs.steer, ltr))
    }

    /// Output `i` of [`Outputs::values`] at the current time and state (NaN past the end): a state
    /// or a term read where it is kept, any other output from the assembled outputs.
    #[inline(always)]
    pub fn output(&self, i: usize) -> f64 {
        match OUTPUT_SOURCES.get(i) {
            Some(OutputSource::State(j)) => self.x[*j],
            Some(OutputSource::Term(j)) => self.outputs[*j],
            Some(OutputSource::Assembled) => self.assembled_output(i),
            None => f64::NAN,
        }
    }

    /// Output `i` from the assembled outputs (out of line: the rows a master reads every step are
    /// states and terms).
    #[inline(never)]
    fn assembled_output(&self, i: usize) -> f64 {
        self.outputs().value(i)
    }
}

impl Unit {
    /// The outputs at state `x` from its `terms` ([`DIFFERENTIABLE_OUTPUTS`]) with the current inputs
    /// but the steer `steer` [rad].
    #[inline(always)]
    fn outputs_of(&self, x: &State, terms: &[f64; 5], steer: f64) -> Outputs {
        let [fy, fz, mom, a_y, ltr] = *terms;
        let invalid = self.validity(x, steer, ltr);
        Outputs {
            roll_angle: x[idx::PHI],
            pendulum_angle: x[idx::THETA],
            slosh_force: fy,
            slosh_force_vertical: fz,
            slosh_moment: mom,
            lateral_acceleration: a_y,
            yaw_rate: x[idx::R],
            sideslip: x[idx::BETA],
            roll_rate: x[idx::PHI_DOT],
            pendulum_rate: x[idx::THETA_DOT],
            load_transfer_ratio: ltr,
            wheel_lift: wheel_lifts(ltr),
            slosh_frequency: self.bodies.slosh_frequency_hz,
            valid: invalid.is_none(),
            invalid,
        }
    }

    /// Refuses (with the first non-finite output, in the table's order) a state `x` and `terms`
    /// that would make an output non-finite. The Real outputs are the six states, the five terms
    /// and the slosh frequency: one multiply-add chain over those (v * 0 is 0 for every finite v
    /// and NaN otherwise), the outputs assembled and searched only when one is not finite.
    #[inline(always)]
    pub(super) fn check_outputs(
        &self,
        x: &State,
        terms: &[f64; 5],
        steer: f64,
    ) -> Result<(), Error> {
        let probe = x
            .iter()
            .chain(terms)
            .fold(self.bodies.slosh_frequency_hz * 0.0, |a, v| a + v * 0.0);
        if probe == 0.0 {
            return Ok(());
        }
        match self.outputs_of(x, terms, steer).first_non_finite() {
            Some((output, value)) => Err(Error::NonFiniteOutput { output, value }),
            None => Ok(()),
        }
    }

    /// The first validity limit of docs/limits.md the model breaks at the current state (wheel
    /// lift, roll, pendulum, then the axles' slip angles), None inside its range of validity.
    #[inline]
    fn validity(&self, x: &State, steer: f64, ltr: f64) -> Option<Breach> {
        if wheel_lifts(ltr) {
            return Some(Breach {
                limit: &limits::WHEEL_LIFT,
                value: ltr,
            });
        }
        let breach = limits::ROLL_ANGLE
            .check(x[idx::PHI])
            .or_else(|| limits::PENDULUM_ANGLE.check(x[idx::THETA]));
        if breach.is_some() || self.config.mode != Mode::Vehicle {
            return breach;
        }
        let tr = &self.config.truck;
        let (beta, r_v) = (x[idx::BETA], x[idx::R] / self.config.speed);
        let front = steer / self.config.steering_ratio - beta - tr.front_axle_distance * r_v;
        let rear = -beta + tr.rear_axle_distance * r_v;
        limits::TYRE_SLIP
            .check(front)
            .or_else(|| limits::TYRE_SLIP.check(rear))
    }
}

/// Whether a wheel lifts at the load-transfer ratio `ltr`: |LTR| at or past the validity limit
/// [`limits::WHEEL_LIFT`] (1).
#[inline]
pub fn wheel_lifts(ltr: f64) -> bool {
    ltr.abs() >= limits::WHEEL_LIFT.value
}

/// Where [`Model::output`] finds an output: a state component, one of the kept terms
/// ([`DIFFERENTIABLE_OUTPUTS`]), or only in the assembled [`Outputs`].
#[derive(Clone, Copy)]
enum OutputSource {
    State(usize),
    Term(usize),
    Assembled,
}

/// The source of every output, in the order of [`OUTPUTS`], found by name at compile time.
const OUTPUT_SOURCES: [OutputSource; N_OUTPUTS] = {
    const fn same(a: &str, b: &str) -> bool {
        let (a, b) = (a.as_bytes(), b.as_bytes());
        if a.len() != b.len() {
            return false;
        }
        let mut i = 0;
        while i < a.len() {
            if a[i] != b[i] {
                return false;
            }
            i += 1;
        }
        true
    }
    let mut sources = [OutputSource::Assembled; N_OUTPUTS];
    let mut i = 0;
    while i < N_OUTPUTS {
        let name = OUTPUTS[i].name;
        let mut j = 0;
        while j < STATE_NAMES.len() {
            if same(name, STATE_NAMES[j]) {
                sources[i] = OutputSource::State(j);
            }
            j += 1;
        }
        j = 0;
        while j < DIFFERENTIABLE_OUTPUTS.len() {
            if same(name, DIFFERENTIABLE_OUTPUTS[j]) {
                sources[i] = OutputSource::Term(j);
            }
            j += 1;
        }
        i += 1;
    }
    sources
};
