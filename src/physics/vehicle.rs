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

use nalgebra::{SVector, Vector4};
use std::ops::{Add, Div, Mul, Sub};

use crate::dual::{Dual, Scalar};

use crate::integrate::StepStats;
use crate::lifecycle::{End, Finished, InputChange, Lifecycle, Vehicle};
use crate::params::PendulumSource;
use crate::params::{self as limits, Breach};
use crate::params::{
    check_finite, check_fraction, LiquidModel, Mode, ModelConfig, ParamError, SolverSettings,
};
use crate::pendulum::{ModalTable, PendulumParams};
use crate::{Error, G};
use std::sync::Arc;

/// The general (reference) assembly of the equations, the linearised check and the dense solve
/// on a general M and f: what the tests compare the fast right-hand side with; not part of the
/// documented API.
#[doc(hidden)]
pub mod reference;
#[doc(hidden)]
pub use reference::solve_structured;

/// The single unit through the wheel lift (docs/model.md section 11.2).
pub mod lift;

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

/// Inputs held constant over a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    /// Steer input [rad]; road-wheel angle = steer / steering_ratio (vehicle mode).
    pub steer: f64,
    /// Prescribed lateral acceleration of the tank [m/s^2] (roll_plane and tank modes).
    pub a_y: f64,
    /// Liquid volume fraction [-], 0..1.
    pub fill: f64,
}

impl Default for Inputs {
    fn default() -> Self {
        Self {
            steer: 0.0,
            a_y: 0.0,
            fill: 0.6,
        }
    }
}

impl Inputs {
    /// Validates the inputs (finite; fill in [0, 1]).
    #[inline]
    pub fn validate(&self) -> Result<(), ParamError> {
        check_finite("steer", self.steer)?;
        check_finite("a_y", self.a_y)?;
        check_fraction("fill", self.fill)?;
        Ok(())
    }
}

pub use super::outputs::Outputs;
use super::outputs::{N_OUTPUTS, OUTPUTS};

/// Mass and geometry data of the bodies at one fill (derived, never stored in a snapshot).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Bodies {
    m_s: f64,
    h_s: f64,
    m_f: f64,
    h1: f64,
    m_p: f64,
    a_p: f64,
    b_p: f64,
    /// Tank centre above the roll axis B = h_s + b.
    bc: f64,
    m_total: f64,
    iz: f64,
    c_th: f64,
    /// Sums over the bodies that do not slosh (s and f): m_s + m_f, m_s h_s + m_f h1 and
    /// m_s h_s^2 + m_f h1^2 (the lean right-hand side needs only these).
    m_sf: f64,
    mh_sf: f64,
    mh2_sf: f64,
    /// 2 / track width, the LTR's factor, and the fill's slosh frequency [Hz] (an output): both
    /// quotients of parameters, computed once per fill instead of once per step.
    two_over_track: f64,
    slosh_frequency_hz: f64,
    /// Parameters' products that each evaluation would otherwise compute again: m_total V and
    /// m_p V, with V the speed in vehicle mode and 0 otherwise.
    m_total_v: f64,
    m_p_v: f64,
    /// 1 / V in vehicle mode (0 otherwise: no tyre forces there).
    inv_speed: f64,
}

/// What the outputs need from one evaluation of [`Model::accelerations`] besides the accelerations:
/// sin and cos of the roll and pendulum angles, and the lateral acceleration of the roll axis
/// without its V beta' part; and what the accelerations need besides the steer ([`SteerFree`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct StageKinematics<T = f64> {
    s: T,
    c: T,
    st: T,
    ct: T,
    base: T,
    /// The ball's rotated position and theta-derivative (Y, Z, Y_theta, Z_theta: [`Ball`]'s py,
    /// pz, pyt, pzt) and the known part of its lateral acceleration ([`Ball::a_y0`]), which the
    /// equations computed and the outputs need again.
    ball: [T; 4],
    pay0: T,
    solve: SteerFree<T>,
}

/// The part of one evaluation that does not depend on the steer. The steer enters the equations
/// linearly, through the front tyre force only: M a = f + delta b with b = df/d delta.
/// [`Equations::assemble`] factors M ([`lu_factor`]); [`Equations::finish`] solves with the
/// factors for any steer ([`lu_solve`]: no trigonometry, no division).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct SteerFree<T = f64> {
    /// The LU factors of M ([`lu_factor`]).
    lu: Factors<T>,
    /// The right-hand side at road-wheel angle 0, and its derivative by the road-wheel angle.
    f: [T; 4],
    b: [T; 4],
}

/// The pendulum ball p: its position in the tank frame (y, z) from the roll axis and its
/// theta-derivatives, and the same rotated by phi into the yaw frame (Y, Z).
struct Ball<T> {
    y: T,
    z: T,
    yth: T,
    zth: T,
    py: T,
    pz: T,
    pyt: T,
    pzt: T,
}

/// The scalars the equations of motion are written over (`f64`, [`Dual`]): a [`Scalar`] that
/// `f64` constants also combine with from the left.
pub trait Real: Scalar + Default
where
    f64: Add<Self, Output = Self>
        + Sub<Self, Output = Self>
        + Mul<Self, Output = Self>
        + Div<Self, Output = Self>,
{
}
impl Real for f64 {}
impl Real for Dual {}

impl<T: Real> StageKinematics<T>
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    /// The kinematics of the angles' sines and cosines and the roll axis's lateral acceleration;
    /// the ball's part and the solve are filled in by [`Equations::assemble`].
    #[inline(always)]
    fn at(s: T, c: T, st: T, ct: T, base: T) -> Self {
        let zero = T::cst(0.0);
        Self {
            s,
            c,
            st,
            ct,
            base,
            ball: [zero; 4],
            pay0: zero,
            solve: SteerFree::default(),
        }
    }

    /// Keeps the ball's part: its rotated kinematics `b` (of [`StageKinematics::ball`]) and the
    /// known part of its lateral acceleration at the rates `phid`, `thd` and w2 = phid^2 + r^2,
    /// which it returns.
    #[inline(always)]
    fn keep_ball(&mut self, b: &Ball<T>, bd: &Bodies, phid: T, thd: T, w2: T) -> T {
        let pay0 = b.a_y0(self, bd.bc, phid, thd, w2);
        (self.ball, self.pay0) = ([b.py, b.pz, b.pyt, b.pzt], pay0);
        pay0
    }

    /// With the ball's part kept at the rates `phid`, `thd` and `r`, as [`Equations::assemble`]
    /// keeps it (for the tests that build kinematics from chosen values).
    #[cfg(test)]
    fn with_ball(mut self, bd: &Bodies, phid: T, thd: T, r: T) -> Self {
        let b = self.ball(bd);
        self.keep_ball(&b, bd, phid, thd, phid * phid + r * r);
        self
    }

    #[inline(always)]
    fn ball(&self, bd: &Bodies) -> Ball<T> {
        let (s, c) = (self.s, self.c);
        let (y, z) = (bd.a_p * self.st, bd.bc - bd.b_p * self.ct);
        let (yth, zth) = (bd.a_p * self.ct, bd.b_p * self.st);
        Ball {
            y,
            z,
            yth,
            zth,
            py: y * c - z * s,
            pz: y * s + z * c,
            pyt: yth * c - zth * s,
            pzt: yth * s + zth * c,
        }
    }
}

impl<T: Real> Ball<T>
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    /// The known part of the ball's lateral acceleration (all but the unknown second
    /// derivatives), with w2 = phi'^2 + r^2; its rotated second theta-derivative is -(Y + B sin phi).
    #[inline(always)]
    fn a_y0(&self, k: &StageKinematics<T>, bc: f64, phid: T, thd: T, w2: T) -> T {
        k.base - (self.py + bc * k.s) * (thd * thd) - 2.0 * self.pzt * thd * phid - self.py * w2
    }
}

/// What the outputs need of one evaluation (generic: values or dual numbers): accelerations,
/// body accelerations and positions (s, f, p), lateral acceleration.
struct StageTerms<T> {
    acc: [T; 4],
    body_acc: [(T, T); 3],
    body_pos: [(T, T); 3],
    a_y: T,
}

/// The outputs with a derivative: slosh_force, slosh_force_vertical, slosh_moment,
/// lateral_acceleration, load_transfer_ratio.
pub const DIFFERENTIABLE_OUTPUTS: [&str; 5] = [
    "slosh_force",
    "slosh_force_vertical",
    "slosh_moment",
    "lateral_acceleration",
    "load_transfer_ratio",
];

/// Everything one evaluation yields: the state derivative and what the outputs need.
#[derive(Debug, Clone, Copy)]
pub struct Evaluation {
    /// dx/dt.
    pub xdot: State,
    /// [beta', r', phi'', theta''].
    pub acc: Vector4<f64>,
    /// Lateral and vertical accelerations (a_Y, a_Z) of the bodies s, f, p [m/s^2].
    pub body_acc: [(f64, f64); 3],
    /// Positions (Y, Z) of the bodies s, f, p in the yaw frame from the roll axis [m].
    pub body_pos: [(f64, f64); 3],
    /// Lateral acceleration of the reference point [m/s^2].
    pub a_y: f64,
}

/// The single unit's part of its [`Model`] ([`Vehicle`]): the configuration and what is derived
/// from it and the fill (the modal table, the pendulum, the bodies); the equations of motion and
/// the outputs are written over it.
#[derive(Debug, Clone)]
pub struct Unit {
    config: ModelConfig,
    /// Modal pendulum parameters over fill (only with `PendulumSource::Modal`), built once.
    modal: Option<Arc<ModalTable>>,
    pendulum: PendulumParams,
    bodies: Bodies,
}

/// What the evaluation of the kept first stage left ([`Vehicle::Kept`]): its kinematics, in slot
/// `cur` of `kins`. A step writes its last stage's into the other slot and makes that the
/// current one on success: written once, never copied, and a failed step leaves the kept ones as
/// they were.
#[derive(Debug, Clone, Default)]
pub struct UnitKept {
    kins: [StageKinematics; 2],
    cur: bool,
}

impl UnitKept {
    /// The kinematics kept with the first stage.
    #[inline(always)]
    fn kin(&self) -> &StageKinematics {
        &self.kins[usize::from(self.cur)]
    }
}

/// The fill-dependent data a change of fill replaced ([`Vehicle::Derived`]), put back on a
/// refusal.
#[derive(Debug)]
pub struct Refilled {
    pendulum: PendulumParams,
    bodies: Bodies,
}

/// The dynamic tank-vehicle model: configuration, current inputs, time and state; the one
/// [`Lifecycle`] over the single unit's equations ([`Unit`]). Its kept outputs are the ones that
/// need an evaluation ([`DIFFERENTIABLE_OUTPUTS`]) at `time` and `x` with the current inputs; with
/// the state, the steer and the fill they give every output, which [`Model::outputs`] assembles
/// when asked.
pub type Model = Lifecycle<Unit>;

/// The part of a model that changes during a simulation: enough to continue bit-for-bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelState {
    pub time: f64,
    pub x: [f64; 6],
    pub h_next: f64,
    pub inputs: Inputs,
}

impl Vehicle for Unit {
    type Config = ModelConfig;
    type Inputs = Inputs;
    type State = State;
    type Kept = UnitKept;
    type Outputs = [f64; 5];
    type Derived = Refilled;
    /// The slot of the step's last stage's kinematics, and the steer at the step's end.
    type Pending = (bool, f64);
    type Snapshot = ModelState;
    const STATE_NAMES: &'static [&'static str] = &STATE_NAMES;
    const INTERNAL_STEP: Option<&'static str> = Some("solver.max_step");

    fn validate_config(config: &ModelConfig) -> Result<(), ParamError> {
        config.validate()
    }

    fn new(config: ModelConfig, inputs: &Inputs) -> Result<Self, Error> {
        let modal = modal_table_for(&config, None);
        let pendulum = pendulum_for(&config, modal.as_deref(), inputs.fill)?;
        let bodies = Bodies::new(&config, &pendulum);
        Ok(Self {
            config,
            modal,
            pendulum,
            bodies,
        })
    }

    fn configure(&mut self, config: ModelConfig, inputs: &Inputs) -> Result<(), Error> {
        let modal = modal_table_for(&config, self.modal.as_ref());
        let pendulum = pendulum_for(&config, modal.as_deref(), inputs.fill)?;
        self.modal = modal;
        self.bodies = Bodies::new(&config, &pendulum);
        self.pendulum = pendulum;
        self.config = config;
        Ok(())
    }

    fn config(&self) -> &ModelConfig {
        &self.config
    }

    fn solver_settings(config: &ModelConfig) -> &SolverSettings {
        &config.solver
    }

    #[inline(always)]
    fn internal_step(&self) -> f64 {
        self.config.solver.max_step
    }

    #[inline(always)]
    fn validate_inputs(inputs: &Inputs) -> Result<(), ParamError> {
        inputs.validate()
    }

    #[inline(always)]
    fn input_change(old: &Inputs, new: &Inputs) -> InputChange {
        let [steer_same, a_y_same, fill_same] = [
            (new.steer, old.steer),
            (new.a_y, old.a_y),
            (new.fill, old.fill),
        ]
        .map(|(a, b)| a.to_bits() == b.to_bits());
        if steer_same && a_y_same && fill_same {
            InputChange::Same
        } else if fill_same && a_y_same {
            InputChange::Finish
        } else {
            InputChange::Evaluate
        }
    }

    fn refill(&mut self, old: &Inputs, new: &Inputs) -> Result<Option<Self::Derived>, Error> {
        if new.fill == old.fill {
            return Ok(None);
        }
        let pendulum = pendulum_for(&self.config, self.modal.as_deref(), new.fill)?;
        let saved = Refilled {
            pendulum: self.pendulum,
            bodies: self.bodies,
        };
        self.bodies = Bodies::new(&self.config, &pendulum);
        self.pendulum = pendulum;
        Ok(Some(saved))
    }

    fn unfill(&mut self, saved: Refilled) {
        (self.pendulum, self.bodies) = (saved.pendulum, saved.bodies);
    }

    /// Zeroes in `x` the states the mode (or a missing slosh DOF) does not have.
    #[inline]
    fn restrict(&self, x: &mut State) {
        if self.config.mode != Mode::Vehicle {
            x[idx::BETA] = 0.0;
            x[idx::R] = 0.0;
        }
        if self.config.mode == Mode::Tank {
            x[idx::PHI] = 0.0;
            x[idx::PHI_DOT] = 0.0;
        }
        if !self.pendulum.has_slosh() {
            x[idx::THETA] = 0.0;
            x[idx::THETA_DOT] = 0.0;
        }
    }

    fn first_stage(&self, x: &State, inputs: &Inputs, kept: &mut UnitKept) -> State {
        let (acc, kin) = self.accelerations_and_kinematics(x, inputs);
        kept.kins[usize::from(kept.cur)] = kin;
        xdot_of(x, &acc)
    }

    #[inline(always)]
    fn forget(_: &mut UnitKept) {
        // The kinematics are meaningless while the first stage is not kept: nothing to drop.
    }

    fn outputs(
        &self,
        x: &State,
        inputs: &Inputs,
        k: &State,
        kept: &mut UnitKept,
    ) -> Result<[f64; 5], Error> {
        let terms = self.terms_from(x, k, kept.kin(), inputs.a_y);
        self.check_outputs(x, &terms, inputs.steer)?;
        Ok(terms)
    }

    /// Only the steer changed at a kept first stage: the same state and kinematics, the
    /// accelerations finished with the new steer (the bits a fresh evaluation gives), and the
    /// outputs' terms from them, checked finite.
    #[inline(always)]
    fn finish(&self, x: &State, inputs: &Inputs, kept: &UnitKept) -> Option<Finished<Unit>> {
        let eq = self.motion();
        let acc = eq.finish(&kept.kin().solve, eq.road_wheel_angle(inputs.steer));
        let k = xdot_of(x, &Vector4::from(acc));
        let terms = self.terms_from(x, &k, kept.kin(), inputs.a_y);
        Some(
            self.check_outputs(x, &terms, inputs.steer)
                .map(|()| (k, terms)),
        )
    }

    #[inline(always)]
    fn keep(kept: &mut UnitKept, inputs: &mut Inputs, (cur, steer): (bool, f64)) {
        kept.cur = cur;
        inputs.steer = steer;
    }

    fn snapshot(time: f64, x: &State, h_next: f64, inputs: &Inputs) -> ModelState {
        let mut xs = [0.0; 6];
        xs.copy_from_slice(x.as_slice());
        ModelState {
            time,
            x: xs,
            h_next,
            inputs: *inputs,
        }
    }

    fn unpack(s: &ModelState) -> (f64, &[f64], f64, Inputs) {
        (s.time, &s.x, s.h_next, s.inputs)
    }
}

impl Model {
    pub fn pendulum(&self) -> &PendulumParams {
        &self.eq.pendulum
    }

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

    /// The accelerations and positions of the bodies s, f, p and the lateral acceleration, from the
    /// accelerations and kinematics of one evaluation at the current state (what
    /// [`Model::evaluate`] gives from the general body kinematics, to rounding).
    #[cfg(test)]
    fn stage_evaluation(&self, acc: &Vector4<f64>, k: &StageKinematics) -> Evaluation {
        let mut x = [0.0; 6];
        x.copy_from_slice(self.x.as_slice());
        let t = self
            .eq
            .stage_terms(&x, &[acc[0], acc[1], acc[2], acc[3]], k, self.inputs.a_y);
        Evaluation {
            xdot: xdot_of(&self.x, acc),
            acc: *acc,
            body_acc: t.body_acc,
            body_pos: t.body_pos,
            a_y: t.a_y,
        }
    }

    /// The accelerations [beta', r', phi'', theta''] at `x` with the current inputs: the equations
    /// of [`Model::equations`] assembled with the closed-form sums over the two bodies that do not
    /// slosh (`Equations::system`), then solved as [`solve_structured`] does (tests/core.rs keeps
    /// it equal to a general LU solve of [`Model::equations`]). Not finite when M is singular.
    #[inline(always)]
    pub fn accelerations(&self, x: &State) -> Vector4<f64> {
        self.accelerations_and_kinematics(x).0
    }

    /// [`Model::accelerations`] and the kinematics the outputs need.
    #[inline(always)]
    fn accelerations_and_kinematics(&self, x: &State) -> (Vector4<f64>, StageKinematics) {
        self.eq.accelerations_and_kinematics(x, &self.inputs)
    }

    /// The equations of motion of this model, borrowed apart from its state.
    #[inline(always)]
    fn motion(&self) -> Equations<'_> {
        self.eq.motion()
    }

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

    /// Exact directional derivatives at state `x` (restricted to the mode) with the current inputs,
    /// along the tangent (`dx`, `d_steer`, `d_a_y`): of dx/dt and of [`DIFFERENTIABLE_OUTPUTS`].
    /// Forward-mode automatic differentiation ([`Dual`]) of the code that [`Model::rhs`] and the
    /// outputs run; the states a mode does not have get tangent 0, as they are zero for it.
    pub fn directional_derivative(
        &self,
        x: &State,
        dx: &State,
        d_steer: f64,
        d_a_y: f64,
    ) -> (State, [f64; 5]) {
        let (mut xr, mut dr) = (*x, *dx);
        self.restrict(&mut xr);
        self.restrict(&mut dr);
        let xd: [Dual; 6] = std::array::from_fn(|i| Dual::new(xr[i], dr[i]));
        let a_y = Dual::new(self.inputs.a_y, d_a_y);
        let eq = self.motion();
        let delta = eq.road_wheel_angle(Dual::new(self.inputs.steer, d_steer));
        let (acc, kin) = eq.accelerations_of(xd, delta, a_y);
        let o = self.eq.output_terms(&xd, &acc, &kin, a_y);
        let xdot = [
            acc[0],
            acc[1],
            xd[idx::PHI_DOT],
            acc[2],
            xd[idx::THETA_DOT],
            acc[3],
        ];
        (State::from(xdot.map(|v| v.d)), o.map(|v| v.d))
    }

    /// d/d fill of dx/dt, of [`DIFFERENTIABLE_OUTPUTS`] and of the slosh frequency [Hz] at state
    /// `x`: the fill enters through
    /// the pendulum parameters (tank geometry, eq (39) or the modal table), so this one is a
    /// fourth-order central difference with step 1e-3 (second order, one-sided, within 2e-3 of an
    /// empty or full tank), not automatic differentiation.
    pub fn fill_sensitivity(&self, x: &State) -> Result<(State, [f64; 5], f64), Error> {
        let eval = |fill: f64| -> Result<(State, [f64; 5], f64), Error> {
            let mut m = self.clone();
            m.set_inputs(Inputs {
                fill,
                ..self.inputs
            })?;
            let mut xr = *x;
            m.restrict(&mut xr);
            let xa = [xr[0], xr[1], xr[2], xr[3], xr[4], xr[5]];
            let eq = m.motion();
            let delta = eq.road_wheel_angle(m.inputs.steer);
            let (acc, kin) = eq.accelerations_of(xa, delta, m.inputs.a_y);
            let o = m.eq.output_terms(&xa, &acc, &kin, m.inputs.a_y);
            Ok((
                xdot_of(&xr, &Vector4::new(acc[0], acc[1], acc[2], acc[3])),
                o,
                m.eq.pendulum.frequency_hz(),
            ))
        };
        let f = self.inputs.fill;
        let h = 1e-3;
        let comb = |w: &[(f64, f64)], scale: f64| -> Result<(State, [f64; 5], f64), Error> {
            let (mut d, mut o, mut fr) = (State::zeros(), [0.0; 5], 0.0);
            for (df, wk) in w {
                let (dk, ok, fk) = eval(f + df * h)?;
                d += dk * *wk;
                for (a, b) in o.iter_mut().zip(ok) {
                    *a += wk * b;
                }
                fr += wk * fk;
            }
            Ok((d / scale, o.map(|v| v / scale), fr / scale))
        };
        if f - 2.0 * h >= 0.0 && f + 2.0 * h <= 1.0 {
            comb(
                &[(-2.0, 1.0), (-1.0, -8.0), (1.0, 8.0), (2.0, -1.0)],
                12.0 * h,
            )
        } else if f + 2.0 * h <= 1.0 {
            comb(&[(0.0, -3.0), (1.0, 4.0), (2.0, -1.0)], 2.0 * h)
        } else {
            comb(&[(0.0, 3.0), (-1.0, -4.0), (-2.0, 1.0)], 2.0 * h)
        }
    }

    /// Closed-form steady state of the linearised vehicle equations at the current steer:
    /// (beta, r, phi, theta).
    pub fn linear_steady_state(&self) -> [f64; 4] {
        let bd = &self.eq.bodies;
        let tr = &self.eq.config.truck;
        let v = self.eq.config.speed;
        let (lf, lr) = (tr.front_axle_distance, tr.rear_axle_distance);
        let (cf, cr) = (tr.front_cornering_stiffness, tr.rear_cornering_stiffness);
        let delta = self.road_wheel_angle();
        // Lateral and yaw balance: F_f + F_r = m V r, l_f F_f = l_r F_r.
        let l = lf + lr;
        let k_us = bd.m_total / l * (lr / cf - lf / cr);
        let r = v * delta / (l + k_us * v * v);
        let f_f = bd.m_total * v * r * lr / l;
        let beta = delta - lf * r / v - f_f / cf;
        let sm = bd.m_s * bd.h_s + bd.m_f * bd.h1 + bd.m_p * (bd.bc - bd.b_p);
        let ay = v * r;
        let (mp, ap, bp) = (bd.m_p, bd.a_p, bd.b_p);
        let (phi, theta) = if mp > 0.0 {
            let phi = (sm * ay + mp * ap * ap * ay / bp)
                / (tr.roll_stiffness - G * sm - mp * G * ap * ap / bp);
            (phi, -ap * (ay + G * phi) / (G * bp))
        } else {
            (sm * ay / (tr.roll_stiffness - G * sm), 0.0)
        };
        [beta, r, phi, theta]
    }
}

impl Unit {
    /// The equations of motion of this unit, borrowed apart from the kept kinematics.
    #[inline(always)]
    fn motion(&self) -> Equations<'_> {
        Equations {
            config: &self.config,
            bodies: &self.bodies,
            pendulum: &self.pendulum,
        }
    }

    /// The accelerations [beta', r', phi'', theta''] at `x` with `inputs` and the kinematics the
    /// outputs need.
    #[inline(always)]
    fn accelerations_and_kinematics(
        &self,
        x: &State,
        inputs: &Inputs,
    ) -> (Vector4<f64>, StageKinematics) {
        let eq = self.motion();
        let (a, kin) = eq.accelerations_of(
            [x[0], x[1], x[2], x[3], x[4], x[5]],
            eq.road_wheel_angle(inputs.steer),
            inputs.a_y,
        );
        (Vector4::new(a[0], a[1], a[2], a[3]), kin)
    }

    /// [`DIFFERENTIABLE_OUTPUTS`] at state `x` with `inputs`, from its first stage `k_first` (and
    /// that stage's kinematics `kin`) when known, else from a fresh evaluation. (Out of line, as
    /// a step's end calls it: inlined there it costs the 1 ms step 28 instructions more.)
    #[inline(never)]
    fn terms_at(
        &self,
        x: &State,
        k_first: Option<&State>,
        kin: &StageKinematics,
        inputs: &Inputs,
    ) -> [f64; 5] {
        match k_first {
            Some(k) => self.terms_from(x, k, kin, inputs.a_y),
            None => {
                let xa = [x[0], x[1], x[2], x[3], x[4], x[5]];
                let (acc, kin) = self.accelerations_and_kinematics(x, inputs);
                self.output_terms(&xa, &[acc[0], acc[1], acc[2], acc[3]], &kin, inputs.a_y)
            }
        }
    }

    /// [`DIFFERENTIABLE_OUTPUTS`] at state `x` from its first stage `k` = f(x) and that stage's
    /// kinematics `kin`: after a step (or `prime`) the integrator's last stage is f(time, x) with
    /// these inputs, and its accelerations and kinematics are exactly what a fresh evaluation
    /// would compute (used where they are, without a copy).
    #[inline(always)]
    fn terms_from(&self, x: &State, k: &State, kin: &StageKinematics, a_y: f64) -> [f64; 5] {
        let xa = [x[0], x[1], x[2], x[3], x[4], x[5]];
        self.output_terms(&xa, &[k[0], k[1], k[3], k[5]], kin, a_y)
    }

    /// [`Model::stage_evaluation`] at state `x` over any [`Real`].
    #[inline(always)]
    fn stage_terms<T: Real>(
        &self,
        x: &[T; 6],
        acc: &[T; 4],
        k: &StageKinematics<T>,
        a_y_in: T,
    ) -> StageTerms<T>
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let bd = &self.bodies;
        let v = if self.config.mode == Mode::Vehicle {
            self.config.speed
        } else {
            0.0
        };
        let (r, phid) = (x[idx::R], x[idx::PHI_DOT]);
        let (betad, phidd, thdd) = (acc[0], acc[2], acc[3]);
        let w2 = phid * phid + r * r;
        // s and f sit on the tank axis: rotated (0, h), no theta dependence.
        let axis = |h: f64| {
            let (y, z) = (-h * k.s, h * k.c);
            (
                (
                    v * betad - z * phidd + k.base - y * w2,
                    y * phidd - z * phid * phid,
                ),
                (y, z),
            )
        };
        let (acc_s, pos_s) = axis(bd.h_s);
        let (acc_f, pos_f) = axis(bd.h1);
        // The ball's kinematics as the evaluation computed them.
        let ([py, pz, pyt, pzt], pay0) = (k.ball, k.pay0);
        let (phid2, thd) = (phid * phid, x[idx::THETA_DOT]);
        let thd2 = thd * thd;
        let paz0 = (bd.bc * k.c - pz) * thd2 + 2.0 * pyt * thd * phid - pz * phid2;
        let acc_p = (
            v * betad + pyt * thdd - pz * phidd + pay0,
            pzt * thdd + py * phidd + paz0,
        );
        let a_y = if self.config.mode == Mode::Vehicle {
            v * (betad + r)
        } else {
            a_y_in
        };
        StageTerms {
            acc: *acc,
            body_acc: [acc_s, acc_f, acc_p],
            body_pos: [pos_s, pos_f, (py, pz)],
            a_y,
        }
    }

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
    fn check_outputs(&self, x: &State, terms: &[f64; 5], steer: f64) -> Result<(), Error> {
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

    /// [`DIFFERENTIABLE_OUTPUTS`] at state `x` from the accelerations and kinematics of one
    /// evaluation there, over any [`Real`]: the liquid's forces on the tank and its moment about the
    /// tank's lowest point, the lateral acceleration, and the LTR from the roll moment balance of
    /// the whole vehicle about the ground (docs/model.md section 5).
    #[inline(always)]
    fn output_terms<T: Real>(
        &self,
        x: &[T; 6],
        acc: &[T; 4],
        kin: &StageKinematics<T>,
        a_y_in: T,
    ) -> [T; 5]
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let ev = self.stage_terms(x, acc, kin, a_y_in);
        let (s, c) = (kin.s, kin.c);
        let bd = &self.bodies;
        let tr = &self.config.truck;
        let masses = [bd.m_s, bd.m_f, bd.m_p];
        let (y_bot, z_bot) = (-bd.h_s * s, bd.h_s * c);
        let zero = T::cst(0.0);
        let (mut fy, mut fz, mut mom) = (zero, zero, zero);
        for i in 1..3 {
            let fyi = -masses[i] * ev.body_acc[i].0;
            let fzi = -masses[i] * (ev.body_acc[i].1 + G);
            fy = fy + fyi;
            fz = fz + fzi;
            mom = mom + ((ev.body_pos[i].0 - y_bot) * fzi - (ev.body_pos[i].1 - z_bot) * fyi);
        }
        let mut dfz = fmul(tr.unsprung_mass, tr.unsprung_cg_height) * ev.a_y
            - (tr.roll_inertia * ev.acc[2] - tr.roll_yaw_inertia * ev.acc[1]);
        for i in 0..3 {
            let (ay, az) = ev.body_acc[i];
            let (yy, zz) = ev.body_pos[i];
            dfz = dfz + masses[i] * ((tr.roll_axis_height + zz) * ay - yy * (G + az));
        }
        let ltr = bd.two_over_track * dfz / self.vertical_load(&ev.body_acc);
        [fy, fz, mom, ev.a_y, ltr]
    }

    /// The sum of the vertical wheel loads, the LTR's denominator in [`Unit::output_terms`]:
    /// m_u G + sum over s, f, p of m_i (G + a_Z,i), from the bodies' accelerations (a_Y, a_Z).
    #[inline(always)]
    fn vertical_load<T: Real>(&self, body_acc: &[(T, T); 3]) -> T
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let bd = &self.bodies;
        let masses = [bd.m_s, bd.m_f, bd.m_p];
        let mut sum_fz = T::cst(fmul(self.config.truck.unsprung_mass, G));
        for i in 0..3 {
            sum_fz = sum_fz + masses[i] * (G + body_acc[i].1);
        }
        sum_fz
    }
}

/// The equations of motion of a [`Model`] (its configuration, bodies and pendulum), borrowed apart
/// from its state and kept kinematics, so that a step can write its last stage's kinematics into
/// the model while the equations are borrowed.
#[derive(Clone, Copy)]
struct Equations<'a> {
    config: &'a ModelConfig,
    bodies: &'a Bodies,
    pendulum: &'a PendulumParams,
}

impl Equations<'_> {
    /// The road-wheel angle delta = steer / steering_ratio [rad] of the steer input `steer` [rad]
    /// (what [`Equations::finish`] takes: a caller that holds the steer over several evaluations
    /// divides once).
    #[inline(always)]
    fn road_wheel_angle<T: Real>(&self, steer: T) -> T
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        steer / self.config.steering_ratio
    }

    /// [`Model::accelerations_and_kinematics`] over any [`Real`], with the road-wheel angle
    /// `delta` ([`Equations::road_wheel_angle`]) and the input a_y given (the fill enters through
    /// the bodies): `f64` for simulation, [`Dual`] for directional derivatives of the same code.
    /// [`Equations::assemble`], then [`Equations::finish`].
    #[inline(always)]
    fn accelerations_of<T: Real>(&self, x: [T; 6], delta: T, a_y: T) -> ([T; 4], StageKinematics<T>)
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let kin = self.assemble(x, a_y);
        (self.finish(&kin.solve, delta), kin)
    }

    /// Everything of one evaluation at `x` that does not depend on the steer: the kinematics and
    /// the equations of [`Equations::system`], with M's LU factors ([`lu_factor`]).
    #[inline(always)]
    fn assemble<T: Real>(&self, x: [T; 6], a_y: T) -> StageKinematics<T>
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let (mut kin, m, f, b) = self.system(x, a_y);
        kin.solve = SteerFree {
            lu: lu_factor(m),
            f,
            b,
        };
        kin
    }

    /// The equations of motion at `x` as [`Model::equations`] writes them, M [beta', r', phi'',
    /// theta''] = f + delta b: the full 4x4 M, the right-hand side f at road-wheel angle 0 and
    /// b = df/d delta (the steer enters through the front tyre force only), with the closed-form
    /// sums over the two bodies that do not slosh; and the kinematics the outputs need (the
    /// solve not yet filled in). A new term of the equations is one entry here.
    #[inline(always)]
    #[allow(clippy::type_complexity)]
    fn system<T: Real>(
        &self,
        x: [T; 6],
        a_y: T,
    ) -> (StageKinematics<T>, [[T; 4]; 4], [T; 4], [T; 4])
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let bd = &self.bodies;
        let cfg = &self.config;
        let tr = &cfg.truck;
        let vehicle = cfg.mode == Mode::Vehicle;
        let v = if vehicle { cfg.speed } else { 0.0 };
        let (beta, r, phi, phid, th, thd) = (x[0], x[1], x[2], x[3], x[4], x[5]);
        let ((s, c), (st, ct)) = T::sin_cos_pair(phi, th);
        let base = if vehicle { r * v } else { a_y };
        let mut kin = StageKinematics::at(s, c, st, ct, base);
        let ball = kin.ball(bd);
        let (y, z, yth, zth) = (ball.y, ball.z, ball.yth, ball.zth);
        let (py, pz, pyt) = (ball.py, ball.pz, ball.pyt);
        let (phid2, thd2, r2) = (phid * phid, thd * thd, r * r);
        let w2 = phid2 + r2;
        // Rotation-invariant products of the ball's tank-frame kinematics: p . p_theta and
        // p x p_theta.
        let q = y * yth + z * zth;
        let cross = y * zth - z * yth;
        let pay0 = kin.keep_ball(&ball, bd, phid, thd, w2);
        let mp = bd.m_p;
        // Sums over the bodies; s and f sit on the tank axis (y = 0, no theta dependence).
        let (mh, mh2) = (bd.mh_sf, bd.mh2_sf);
        let sum_mz = mh * c + mp * pz;
        let sum_my2 = mh2 * s * s + mp * py * py;
        let sum_mr2 = mh2 + mp * (y * y + z * z);
        let sum_may0 = bd.m_sf * base + mh * s * w2 + mp * pay0;
        let pyd = pyt * thd - pz * phid;
        let yaw_extra = r * (2.0 * phid * mh2 * s * c - v * beta * mh * s)
            + mp * py * r * (2.0 * pyd + v * beta);
        // pz a_Y0 - py (a_Z0 + G) of the ball, and p_theta . (a_0 + G) in closed form.
        let p_moment = base * pz - thd2 * y * bd.bc - 2.0 * thd * phid * q - r2 * py * pz - py * G;
        let p_slosh =
            base * pyt + thd2 * (bd.bc * zth - q) - phid2 * q - r2 * py * pyt + ball.pzt * G;
        let roll_f = mh * (c * base + s * G) + mh2 * s * c * r2 + mp * p_moment;
        // The tyre forces at road-wheel angle 0: F_f = C_f (delta - beta - l_f r / V) is
        // ff + C_f delta, and F_r = C_r (-beta + l_r r / V) (their rows are identity rows outside
        // vehicle mode, where 1 / V is kept as 0).
        let (lf, lr, c_f) = (
            tr.front_axle_distance,
            tr.rear_axle_distance,
            tr.front_cornering_stiffness,
        );
        let r_v = r * bd.inv_speed;
        let ff = c_f * (-beta - lf * r_v);
        let fr = tr.rear_cornering_stiffness * (-beta + lr * r_v);
        let (zero, one) = (T::cst(0.0), T::cst(1.0));
        let ixz = T::cst(-tr.roll_yaw_inertia);
        // M [beta', r', phi'', theta''] = f + delta b. Rows: lateral, yaw, roll, slosh; each
        // entry written once (zeros as zeros). (The products of parameters: kept in `Bodies`.)
        let mut m = [
            [T::cst(bd.m_total_v), zero, -sum_mz, mp * pyt],
            [zero, bd.iz + sum_my2, ixz, zero],
            [-v * sum_mz, ixz, tr.roll_inertia + sum_mr2, mp * cross],
            [
                bd.m_p_v * pyt,
                zero,
                mp * cross,
                mp * (yth * yth + zth * zth),
            ],
        ];
        let mut f = [
            ff + fr - tr.unsprung_mass * base - sum_may0,
            lf * ff - lr * fr - yaw_extra,
            -tr.roll_stiffness * phi - tr.roll_damping * phid + roll_f,
            -bd.c_th * thd - mp * p_slosh,
        ];
        let mut b = [T::cst(c_f), T::cst(fmul(lf, c_f)), zero, zero];
        // Accelerations a mode (or a missing slosh DOF) does not have: identity rows and columns
        // with zero right-hand sides.
        let active = [
            vehicle,
            vehicle,
            cfg.mode != Mode::Tank,
            self.pendulum.has_slosh(),
        ];
        for i in 0..4 {
            if !active[i] {
                for j in 0..4 {
                    (m[i][j], m[j][i]) = (zero, zero);
                }
                (m[i][i], f[i], b[i]) = (one, zero, zero);
            }
        }
        (kin, m, f, b)
    }

    /// The accelerations [beta', r', phi'', theta''] from the steer-free part `a` of an evaluation
    /// and the road-wheel angle `delta` [rad] ([`Equations::road_wheel_angle`]): M's factors solved
    /// with f + delta b. The same operations whether `a` was assembled just now or kept from the
    /// last stage of a step, so a steer change at a kept state needs no new evaluation and gives
    /// the same bits as one.
    #[inline(always)]
    fn finish<T: Real>(&self, a: &SteerFree<T>, delta: T) -> [T; 4]
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        lu_solve(&a.lu, std::array::from_fn(|i| a.f[i] + delta * a.b[i]))
    }
}

/// M's factors from Gaussian elimination without pivoting and without a division on the way: at
/// step k row i becomes p_k row i - m_ik row k (p_k the pivot), so that the only divisions, the
/// pivots' reciprocals, are independent of each other and come last (a shorter chain of waits
/// than dividing at each step). Holds the multipliers m_ik below the diagonal, the pivots on it,
/// U's rows divided by their pivots above it, and the reciprocals 1 / p_k. Without pivoting: the
/// single unit's M is S diag(V, 1, 1, 1) with S symmetric positive definite (docs/model.md
/// section 5, "Solving M a = f"), whose elimination needs none. Not finite when a pivot is zero.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Factors<T> {
    lu: [[T; 4]; 4],
    inv: [T; 4],
}

/// The [`Factors`] of `m`.
#[inline(always)]
pub(crate) fn lu_factor<T: Real>(mut m: [[T; 4]; 4]) -> Factors<T>
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    for k in 0..4 {
        let p = m[k][k];
        for i in k + 1..4 {
            let l = m[i][k];
            for j in k + 1..4 {
                m[i][j] = p * m[i][j] - l * m[k][j];
            }
        }
    }
    let inv: [T; 4] = std::array::from_fn(|k| 1.0 / m[k][k]);
    for k in 0..4 {
        for j in k + 1..4 {
            m[k][j] = m[k][j] * inv[k];
        }
    }
    Factors { lu: m, inv }
}

/// Solves m x = r from the [`Factors`] of m: the elimination's operations on r, then back
/// substitution.
#[inline(always)]
pub(crate) fn lu_solve<T: Real>(f: &Factors<T>, mut r: [T; 4]) -> [T; 4]
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    let lu = &f.lu;
    for k in 0..4 {
        for i in k + 1..4 {
            r[i] = lu[k][k] * r[i] - lu[i][k] * r[k];
        }
    }
    for i in (0..4).rev() {
        r[i] = r[i] * f.inv[i];
        for j in i + 1..4 {
            r[i] = r[i] - lu[i][j] * r[j];
        }
    }
    r
}

/// Whether a wheel lifts at the load-transfer ratio `ltr`: |LTR| at or past the validity limit
/// [`limits::WHEEL_LIFT`] (1).
#[inline]
pub fn wheel_lifts(ltr: f64) -> bool {
    ltr.abs() >= limits::WHEEL_LIFT.value
}

/// a b of two `f64` in the generic code (where the bound `f64: Mul<T>` would otherwise shadow
/// `f64: Mul<f64>` in type inference).
#[inline(always)]
fn fmul(a: f64, b: f64) -> f64 {
    a * b
}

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

/// Names of the state components, as the interfaces spell them.
pub const STATE_NAMES: [&str; 6] = [
    "sideslip",
    "yaw_rate",
    "roll_angle",
    "roll_rate",
    "pendulum_angle",
    "pendulum_rate",
];

/// The modal table for `config` (None for the paper source); reuses `old` for the same tank section.
fn modal_table_for(config: &ModelConfig, old: Option<&Arc<ModalTable>>) -> Option<Arc<ModalTable>> {
    if config.pendulum_source != PendulumSource::Modal || config.liquid == LiquidModel::Rigid {
        return None;
    }
    match old {
        Some(t) if t.section == config.section() => Some(t.clone()),
        _ => Some(Arc::new(ModalTable::new(config.section()))),
    }
}

fn pendulum_for(
    config: &ModelConfig,
    modal: Option<&ModalTable>,
    fill: f64,
) -> Result<PendulumParams, ParamError> {
    if let Some(table) = modal {
        return PendulumParams::from_table(
            table,
            config.tank_length,
            config.liquid_density,
            fill,
            config.liquid,
        );
    }
    PendulumParams::new(
        config.section(),
        config.tank_length,
        config.liquid_density,
        fill,
        config.pendulum_source,
        config.liquid,
    )
}

impl Bodies {
    fn new(config: &ModelConfig, p: &PendulumParams) -> Self {
        let tr = &config.truck;
        let h_s = tr.sprung_cg_height;
        let (m_p, a_p, b_p) = if config.liquid == LiquidModel::Rigid {
            (0.0, 0.0, 0.0)
        } else {
            (p.pendulum_mass, p.a_p, p.b_p)
        };
        let liquid = p.fixed_mass + m_p;
        let m_total = tr.sprung_mass + tr.unsprung_mass + liquid;
        let c_th = p.damping_coefficient(config.slosh_damping_ratio);
        let vehicle = config.mode == Mode::Vehicle;
        let v = if vehicle { config.speed } else { 0.0 };
        let two_over_track = 2.0 / tr.track_width;
        Self {
            m_s: tr.sprung_mass,
            h_s,
            m_f: p.fixed_mass,
            h1: h_s + p.h_f,
            m_p,
            a_p,
            b_p,
            bc: h_s + p.section.b,
            m_total,
            iz: tr.yaw_inertia + liquid * config.tank_length * config.tank_length / 12.0,
            c_th,
            m_sf: tr.sprung_mass + p.fixed_mass,
            mh_sf: tr.sprung_mass * h_s + p.fixed_mass * (h_s + p.h_f),
            mh2_sf: tr.sprung_mass * h_s * h_s + p.fixed_mass * (h_s + p.h_f) * (h_s + p.h_f),
            two_over_track,
            slosh_frequency_hz: p.frequency_hz(),
            m_total_v: m_total * v,
            m_p_v: m_p * v,
            inv_speed: if vehicle { 1.0 / config.speed } else { 0.0 },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The outputs' body accelerations and positions, built from the kinematics of the lean
    /// evaluation, equal those of the general body kinematics of [`Model::evaluate`].
    #[test]
    fn stage_evaluation_equals_general_kinematics() {
        let mut bits = crate::physics::xorshift(12345);
        let mut rnd = move || (bits() % 2_000_001) as f64 / 1_000_000.0 - 1.0;
        for mode in Mode::ALL {
            for fill in [0.0, 0.3, 0.7, 1.0] {
                let cfg = ModelConfig {
                    mode,
                    ..ModelConfig::default()
                };
                let mut m = Model::with_inputs(
                    cfg,
                    Inputs {
                        steer: 0.05,
                        a_y: 2.0,
                        fill,
                    },
                )
                .unwrap();
                for _ in 0..200 {
                    let x: [f64; 6] =
                        std::array::from_fn(|i| rnd() * if i == 4 { 3.0 } else { 0.5 });
                    let s = ModelState {
                        time: 0.0,
                        x,
                        h_next: 0.0,
                        inputs: m.inputs(),
                    };
                    m.set_state(&s).unwrap();
                    let x = *m.state();
                    let general = m.evaluate(&x);
                    let (acc, kin) = m.accelerations_and_kinematics(&x);
                    let lean = m.stage_evaluation(&acc, &kin);
                    assert_eq!(lean.acc, general.acc);
                    assert_eq!(lean.xdot, general.xdot);
                    assert_eq!(lean.a_y, general.a_y);
                    for i in 0..3 {
                        let (a, b) = (lean.body_acc[i], general.body_acc[i]);
                        let scale = 1.0 + b.0.abs().max(b.1.abs());
                        assert!(
                            (a.0 - b.0).abs() <= 1e-13 * scale
                                && (a.1 - b.1).abs() <= 1e-13 * scale,
                            "{mode:?} {i}: {a:?} {b:?}"
                        );
                        let (p, q) = (lean.body_pos[i], general.body_pos[i]);
                        assert!(
                            (p.0 - q.0).abs() <= 1e-15 && (p.1 - q.1).abs() <= 1e-15,
                            "{mode:?} {i}: {p:?} {q:?}"
                        );
                    }
                }
            }
        }
    }

    /// The premise of the elimination without pivoting ([`lu_factor`], docs/model.md section 5,
    /// "Solving M a = f"): the M that [`Equations::system`] assembles is S diag(V, 1, 1, 1) with S
    /// symmetric positive definite (with 1 for V outside vehicle mode, where that column is an
    /// identity column), in every mode, sloshing and rigid, at random states up to large angles.
    /// A term that breaks this calls for a solve with pivoting.
    #[test]
    fn mass_matrix_is_a_column_scaled_symmetric_positive_definite_matrix() {
        use nalgebra::Matrix4;
        let mut bits = crate::physics::xorshift(4242);
        let mut rnd = move || (bits() % 2_000_001) as f64 / 1_000_000.0 - 1.0;
        for mode in Mode::ALL {
            for liquid in [LiquidModel::Sloshing, LiquidModel::Rigid] {
                for fill in [0.0, 0.3, 0.7, 1.0] {
                    let cfg = ModelConfig {
                        mode,
                        liquid,
                        ..ModelConfig::default()
                    };
                    let m = Model::with_inputs(
                        cfg,
                        Inputs {
                            fill,
                            ..Inputs::default()
                        },
                    )
                    .unwrap();
                    let v = if mode == Mode::Vehicle {
                        cfg.speed
                    } else {
                        1.0
                    };
                    for _ in 0..200 {
                        let x: [f64; 6] =
                            std::array::from_fn(|i| rnd() * if i == 4 { 3.0 } else { 0.5 });
                        let (_, mm, _, _) = m.motion().system(x, 2.0);
                        let s = Matrix4::from_fn(|i, j| mm[i][j] / if j == 0 { v } else { 1.0 });
                        let scale = s.abs().max();
                        assert!(
                            (s - s.transpose()).abs().max() <= 1e-15 * scale,
                            "{mode:?} {liquid:?} fill {fill}: {s}"
                        );
                        assert!(
                            s.cholesky().is_some(),
                            "{mode:?} {liquid:?} fill {fill}: {s}"
                        );
                    }
                }
            }
        }
    }

    /// Where the vertical wheel loads sum to zero the LTR is not finite, though every other
    /// quantity is small: what the model's finite-output check (every change computes the terms
    /// and refuses a non-finite one) must catch without any bound.
    #[test]
    fn ltr_is_not_finite_where_the_vertical_loads_vanish() {
        let mut cfg = ModelConfig::default();
        (cfg.truck.unsprung_mass, cfg.truck.sprung_cg_height) = (0.0, 1.0);
        let m = Model::with_inputs(
            cfg,
            Inputs {
                fill: 0.0,
                ..Inputs::default()
            },
        )
        .unwrap();
        let (bd, phi) = (&m.eq.bodies, std::f64::consts::FRAC_PI_2);
        assert_eq!((bd.m_f, bd.m_p, bd.h_s), (0.0, 0.0, 1.0));
        let (s, c) = phi.sin_cos();
        assert_eq!(s, 1.0);
        let kin = StageKinematics::at(s, c, 0.0, 1.0, 0.0).with_ball(bd, 0.0, 0.0, 0.0);
        // Roll acceleration G about the roll axis at a roll of 90 degrees: the sprung mass falls
        // freely (a_Z = -G), and it is the only mass on the wheels.
        let acc = [0.0, 0.0, G, 0.0];
        let terms =
            m.eq.output_terms(&[0.0, 0.0, phi, 0.0, 0.0, 0.0], &acc, &kin, 0.0);
        assert!(!terms[4].is_finite(), "{terms:?}");
        let bad = Model::new(ModelConfig::default()).unwrap();
        let before = bad.snapshot();
        let err = bad
            .eq
            .check_outputs(&State::zeros(), &terms, 0.0)
            .unwrap_err();
        assert!(err.to_string().contains("load_transfer_ratio"), "{err}");
        assert_eq!(bad.snapshot(), before);
        // The same with a small roll acceleration is finite.
        let acc = [0.0, 0.0, 0.5 * G, 0.0];
        let terms =
            m.eq.output_terms(&[0.0, 0.0, phi, 0.0, 0.0, 0.0], &acc, &kin, 0.0);
        assert!(terms.iter().all(|t| t.is_finite()), "{terms:?}");
    }
}
