//! Driving the single unit (docs/model.md section 5; the appendix, "Time integration"): setting its
//! inputs, restricting a state to its mode, stepping with the steer held or a function of time,
//! and the right-hand side and accelerations the integrator calls.

use nalgebra::Vector4;

use super::equations::Equations;
use super::kinematics::StageKinematics;
use super::state::{xdot_of, State};
use super::{Inputs, Model};
use crate::integrate::StepStats;
use crate::lifecycle::{End, Vehicle};
use crate::params::{check_finite, ParamError};
use crate::Error;

impl Model {
    /// Sets the inputs; recomputes the fill-dependent parameters only when the fill changed.
    /// On error (an input out of its limits, or one that would make an output non-finite) nothing
    /// changes.
    #[inline]
    pub fn set_inputs(&mut self, inputs: Inputs) -> Result<(), Error> {
        self.set_inputs_from(&inputs)
    }

    /// [`Model::set_inputs`] from a reference: for a caller that has just written one field of its
    /// inputs, which a by-value copy would read back in wide loads that cannot be forwarded from
    /// that narrow store, and wait (docs/benchmarks.md). The three values are read here, in the
    /// caller, one at a time, and passed on in registers.
    #[inline(always)]
    pub fn set_inputs_from(&mut self, inputs: &Inputs) -> Result<(), Error> {
        self.set_input_values(inputs.steer, inputs.a_y, inputs.fill)
    }

    /// [`Model::set_inputs`] of the values steer, a_y and fill ([`Lifecycle::change_inputs`]).
    ///
    /// [`Lifecycle::change_inputs`]: crate::lifecycle::Lifecycle::change_inputs
    fn set_input_values(&mut self, steer: f64, a_y: f64, fill: f64) -> Result<(), Error> {
        self.change_inputs(Inputs { steer, a_y, fill })
    }

    /// Zeroes in `x` the states the mode (or a missing slosh DOF) does not have: with them zero, the
    /// equations of motion give them derivative 0, so they stay zero.
    #[inline]
    pub fn restrict(&self, x: &mut State) {
        self.eq.restrict(x)
    }

    /// Advances the model by `dt` [s] with inputs held constant. On error the state is unchanged.
    pub fn step(&mut self, dt: f64) -> Result<StepStats, Error> {
        let steer = self.inputs.steer;
        // The road-wheel angle once per call, not once per stage (the same quotient).
        let delta = self.eq.motion().road_wheel_angle(steer);
        let t_end = self.step_end(dt)?;
        self.advance(t_end, move |_| steer, move |_| delta)
    }

    /// Advances the model by `dt` [s] with the steer input a function of the absolute time,
    /// `steer(t)` [rad], evaluated at every stage of the integrator (no hold: the result does not
    /// depend on how a run is cut into calls, to the solver's tolerance); the other inputs are held.
    /// Afterwards `inputs().steer` is `steer(time())`. On error the state is unchanged.
    pub fn step_steered(
        &mut self,
        dt: f64,
        steer: impl Fn(f64) -> f64,
    ) -> Result<StepStats, Error> {
        let s0 = steer(self.time);
        check_finite("steer", s0)?;
        let (old_steer, old_k) = (self.inputs.steer, self.k_first);
        if s0 != self.inputs.steer {
            self.inputs.steer = s0;
            self.k_first = None;
        }
        // (The quotient of `Equations::road_wheel_angle`, which would borrow the model here.)
        let ratio = self.eq.config.steering_ratio;
        self.step_end(dt)
            .and_then(|t_end| self.advance(t_end, &steer, |t| steer(t) / ratio))
            .inspect_err(|_| {
                // Nothing of a failed call remains.
                (self.inputs.steer, self.k_first) = (old_steer, old_k);
            })
    }

    /// The integration of [`Model::step`] and [`Model::step_steered`] to `t_end` (checked by
    /// [`Lifecycle::step_end`]), with the outputs at the end computed and checked: `steer(t)`
    /// must equal the current steer input at the current time (the cached first stage was
    /// computed with it), and `delta(t)` the road-wheel angle of `steer(t)`
    /// ([`Equations::road_wheel_angle`]). Changes nothing of the model but the spare slot of the
    /// kept kinematics before the end is accepted ([`Lifecycle::accept`]).
    ///
    /// [`Lifecycle::step_end`]: crate::lifecycle::Lifecycle::step_end
    /// [`Lifecycle::accept`]: crate::lifecycle::Lifecycle::accept
    #[inline(always)]
    fn advance(
        &mut self,
        t_end: f64,
        steer: impl Fn(f64) -> f64,
        delta: impl Fn(f64) -> f64,
    ) -> Result<StepStats, Error> {
        let mut t = self.time;
        let mut x = self.x;
        let mut solver = self.solver;
        // (Copied in 16-byte lanes, the pairs the integrator reads: a copy of the whole Option
        // moves 16-byte chunks that start at its tag, so that each pair of the state would span
        // two of them and could not be forwarded.)
        let mut k = self.k_first.map(crate::integrate::in_lanes);
        // The last evaluation of a successful call is its last stage, f(t_end, x_end)
        // (`Integrator::advance_marked`): its kinematics are written straight into the spare
        // slot, which becomes the kept one on success (the equations are borrowed apart from the
        // slots: `Equations`).
        let spare = !self.kept.cur;
        let eq = self.eq.motion();
        let (a_y, slot) = (self.inputs.a_y, &mut self.kept.kins[usize::from(spare)]);
        let delta_at = &delta;
        // (The derivative leaves the closure, a call, in 16-byte lanes: `in_lanes`.)
        // (`move`: the closure holds the references themselves, not references to them.)
        let rhs = move |ts: f64, x: &State, last: bool| {
            let xa = [x[0], x[1], x[2], x[3], x[4], x[5]];
            // Two arms, so that the other stages do not build the kinematics at all.
            let a = if last {
                let (a, kin) = eq.accelerations_of(xa, delta_at(ts), a_y);
                *slot = kin;
                a
            } else {
                eq.accelerations_of(xa, delta_at(ts), a_y).0
            };
            crate::integrate::in_lanes(xdot_of(x, &Vector4::new(a[0], a[1], a[2], a[3])))
        };
        let stats = solver.advance_marked(rhs, &mut t, &mut x, t_end, &mut k)?;
        let s_end = steer(t);
        if !s_end.is_finite() {
            return Err(ParamError::new("steer", s_end, "must be finite").into());
        }
        // A state that overflows an output (huge inputs) is a failed step: nothing changes. The
        // outputs come from the last stage, f(t_end, x_end), which the integrator always leaves.
        // (Read where the last stage wrote them.)
        let terms = self.eq.terms_at(
            &x,
            k.as_ref(),
            &self.kept.kins[usize::from(spare)],
            &self.inputs,
        );
        self.eq.check_outputs(&x, &terms, s_end)?;
        let end = End {
            solver,
            time: t,
            x,
            k_first: k,
            outputs: terms,
            pending: (spare, s_end),
        };
        self.accept(end);
        Ok(stats)
    }

    /// Road-wheel angle delta [rad] for the current steer input.
    pub fn road_wheel_angle(&self) -> f64 {
        self.eq.motion().road_wheel_angle(self.inputs.steer)
    }

    /// dx/dt at state `x` with the current inputs: what the integrator needs and nothing else
    /// (bit-for-bit `evaluate(x).xdot`).
    #[inline]
    pub fn rhs(&self, x: &State) -> State {
        xdot_of(x, &self.accelerations(x))
    }

    /// The accelerations [beta', r', phi'', theta''] at `x` with the current inputs: the equations
    /// of [`Model::equations`] assembled with the closed-form sums over the two bodies that do not
    /// slosh (`Equations::system`), then solved as [`solve_structured`] does (tests/core.rs keeps
    /// it equal to a general LU solve of [`Model::equations`]). Not finite when M is singular.
    ///
    /// [`solve_structured`]: super::solve_structured
    #[inline(always)]
    pub fn accelerations(&self, x: &State) -> Vector4<f64> {
        self.accelerations_and_kinematics(x).0
    }

    /// [`Model::accelerations`] and the kinematics the outputs need.
    #[inline(always)]
    pub(super) fn accelerations_and_kinematics(
        &self,
        x: &State,
    ) -> (Vector4<f64>, StageKinematics) {
        self.eq.accelerations_and_kinematics(x, &self.inputs)
    }

    /// The equations of motion of this model, borrowed apart from its state.
    #[inline(always)]
    pub(super) fn motion(&self) -> Equations<'_> {
        self.eq.motion()
    }
}
