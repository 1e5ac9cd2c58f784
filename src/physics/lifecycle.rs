//! One model lifecycle for the dynamic vehicles (docs/model.md, appendix, "One lifecycle"): the
//! state, the integrator's kept first stage and what its evaluation left, the outputs kept with
//! them, the changes of configuration, inputs and state with their rollback, the snapshot, the
//! reset and the frame of a step, written once over [`Vehicle`], the per-vehicle part (the
//! equations, their outputs and the data derived from configuration and inputs), which the single
//! unit ([`crate::vehicle::Unit`]) and the tractor-semitrailer
//! ([`crate::articulated::Semitrailer`]) implement. [`crate::vehicle::Model`] and
//! [`crate::articulated::Model`] are this lifecycle over them.
//!
//! The rules every change keeps: the inputs and the configuration are validated before anything
//! changes; every change computes the outputs and is refused when one of them is not finite
//! (`Error::NonFiniteOutput`: the finite-output rule is checked, never proved), and a refused
//! change leaves the model as it was, bit for bit; the integrator's first stage f(time, x) with
//! the current inputs is kept with the state (a change of state, inputs or configuration drops it
//! and what its evaluation left, and computes it again); an input change that the kept evaluation
//! can finish (the steer) is finished from it, with the bits a fresh evaluation gives.

use std::fmt::Debug;

use crate::integrate::{Integrator, MAX_STEPS};
use crate::params::{check_finite, check_positive, ParamError, SolverSettings};
use crate::Error;

/// A state vector of fixed size (`nalgebra::SVector<f64, N>`).
pub trait StateVector: Copy + Debug + PartialEq {
    /// The state at rest.
    fn zeros() -> Self;
    /// The components in order.
    fn as_slice(&self) -> &[f64];
    /// The state of components `x` (as many as the state has).
    fn from_slice(x: &[f64]) -> Self;
}

impl<const N: usize> StateVector for nalgebra::SVector<f64, N> {
    #[inline(always)]
    fn zeros() -> Self {
        nalgebra::SVector::<f64, N>::zeros()
    }
    #[inline(always)]
    fn as_slice(&self) -> &[f64] {
        nalgebra::Matrix::as_slice(self)
    }
    #[inline(always)]
    fn from_slice(x: &[f64]) -> Self {
        nalgebra::SVector::<f64, N>::from_column_slice(x)
    }
}

/// What an input change asks of the kept evaluation ([`Vehicle::input_change`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputChange {
    /// The same values, bit for bit: state, first stage and outputs stay valid.
    Same,
    /// Only inputs that the kept evaluation finishes ([`Vehicle::finish`]: the steer) changed.
    Finish,
    /// A new evaluation (and perhaps new derived data, [`Vehicle::refill`]) is needed.
    Evaluate,
}

/// The per-vehicle part of a model: its configuration, the data derived from the configuration
/// and the inputs (bodies, pendulum parameters, a stepper's matrices), its equations and outputs.
/// [`Lifecycle`] does the rest. A new input is a field of [`Vehicle::Inputs`] with its check in
/// [`Vehicle::validate_inputs`] and its comparison in [`Vehicle::input_change`] (and in
/// [`Vehicle::refill`] when derived data depend on it); a new configuration field is a field of
/// [`Vehicle::Config`] with its check in its `validate` and its use in [`Vehicle::configure`].
pub trait Vehicle: Sized + Clone + Debug {
    type Config: Copy + Debug;
    type Inputs: Copy + Debug + Default;
    type State: StateVector;
    /// What the evaluation of the kept first stage left beside it (the kinematics, the steer-free
    /// assembly, the outputs' state-only part): meaningless while the first stage is not kept.
    type Kept: Clone + Debug + Default;
    /// The outputs kept with the state (all finite).
    type Outputs: Copy + Debug + Default;
    /// The data an input change may rebuild ([`Vehicle::refill`]), put back on a refusal.
    type Derived;
    /// What a step leaves for the kept evaluation beside its outputs ([`Vehicle::keep`]).
    type Pending;
    /// What [`Lifecycle::snapshot`] gives and [`Lifecycle::set_state`] takes.
    type Snapshot;
    /// The state's components as the interfaces name them.
    const STATE_NAMES: &'static [&'static str];
    /// How the refusal of a too long step names the internal step (`Lifecycle::step_end`);
    /// None: by its length.
    const INTERNAL_STEP: Option<&'static str>;

    /// Validates a configuration (every parameter, by name).
    fn validate_config(config: &Self::Config) -> Result<(), ParamError>;
    /// The derived data of a validated configuration at the (validated) inputs.
    fn new(config: Self::Config, inputs: &Self::Inputs) -> Result<Self, Error>;
    /// Replaces the configuration (validated) at the current inputs: the derived data built
    /// again (a modal table reused for the same tank, a stepper's matrices marked stale). May
    /// leave `self` changed on error (the lifecycle puts a copy back).
    fn configure(&mut self, config: Self::Config, inputs: &Self::Inputs) -> Result<(), Error>;
    fn config(&self) -> &Self::Config;
    fn solver_settings(config: &Self::Config) -> &SolverSettings;
    /// The longest internal step of a call (a call may take [`MAX_STEPS`] of them).
    fn internal_step(&self) -> f64;

    /// Validates inputs (finite; fills in [0, 1]; by name).
    fn validate_inputs(inputs: &Self::Inputs) -> Result<(), ParamError>;
    /// What the change of the inputs from `old` to `new` asks of the kept evaluation.
    fn input_change(old: &Self::Inputs, new: &Self::Inputs) -> InputChange;
    /// Rebuilds the data derived from the inputs when the change from `old` to `new` changes them
    /// (a fill): what it replaced, for [`Vehicle::unfill`]. On error nothing changes.
    fn refill(
        &mut self,
        old: &Self::Inputs,
        new: &Self::Inputs,
    ) -> Result<Option<Self::Derived>, Error>;
    /// Puts back what [`Vehicle::refill`] replaced.
    fn unfill(&mut self, saved: Self::Derived);

    /// Zeroes in `x` the states the mode (or a missing degree of freedom) does not have: with
    /// them zero the equations give them derivative 0, so they stay zero.
    fn restrict(&self, x: &mut Self::State);

    /// f(x) with `inputs`, the integrator's first stage, leaving in `kept` what the outputs and a
    /// later [`Vehicle::finish`] need of the evaluation.
    fn first_stage(
        &self,
        x: &Self::State,
        inputs: &Self::Inputs,
        kept: &mut Self::Kept,
    ) -> Self::State;
    /// Forgets what [`Vehicle::first_stage`] left (the first stage is dropped).
    fn forget(kept: &mut Self::Kept);
    /// The outputs at `x` with `inputs` from the first stage `k` = f(x) and what its evaluation
    /// left in `kept`, refused with the first non-finite one; on success `kept` keeps their
    /// state-only part too. On error `kept` is unchanged.
    fn outputs(
        &self,
        x: &Self::State,
        inputs: &Self::Inputs,
        k: &Self::State,
        kept: &mut Self::Kept,
    ) -> Result<Self::Outputs, Error>;
    /// The first stage and the outputs at the kept state `x` with the new `inputs`, finished from
    /// the kept evaluation ([`InputChange::Finish`]), refused with the first non-finite output;
    /// None when `kept` cannot finish them (then a new evaluation is made).
    fn finish(
        &self,
        x: &Self::State,
        inputs: &Self::Inputs,
        kept: &Self::Kept,
    ) -> Option<Finished<Self>>;
    /// Keeps what an accepted step left (`End::pending`): in `kept`, and in the inputs it
    /// changed (a steer that followed a function of time).
    fn keep(kept: &mut Self::Kept, inputs: &mut Self::Inputs, pending: Self::Pending);

    /// The snapshot of time, state, the integrator's proposed step and inputs.
    fn snapshot(time: f64, x: &Self::State, h_next: f64, inputs: &Self::Inputs) -> Self::Snapshot;
    /// Time, state, proposed step and inputs of a snapshot.
    fn unpack(s: &Self::Snapshot) -> (f64, &[f64], f64, Self::Inputs);
}

/// The first stage and the outputs of an input change finished from the kept evaluation
/// ([`Vehicle::finish`]), or the refusal.
pub type Finished<V> = Result<(<V as Vehicle>::State, <V as Vehicle>::Outputs), Error>;

/// A dynamic model: a [`Vehicle`] with its inputs, time, state, integrator, the kept first stage
/// f(time, x), what its evaluation left, and the outputs there.
#[derive(Debug, Clone)]
pub struct Lifecycle<V: Vehicle> {
    pub(crate) eq: V,
    pub(crate) inputs: V::Inputs,
    pub(crate) time: f64,
    pub(crate) x: V::State,
    pub(crate) solver: Integrator,
    /// f(time, x) with the current inputs, when known (the integrator's first stage).
    pub(crate) k_first: Option<V::State>,
    /// What the evaluation of `k_first` left (meaningless while it is None).
    pub(crate) kept: V::Kept,
    /// The outputs at `time` and `x` with the current inputs: all finite, since every change of
    /// inputs, configuration or state computes them and is refused when one of them is not.
    pub(crate) outputs: V::Outputs,
}

/// The end of a step that its vehicle has integrated and whose outputs it has computed and
/// checked: what [`Lifecycle::accept`] keeps. Nothing of the model changes before that.
pub(crate) struct End<V: Vehicle> {
    pub solver: Integrator,
    pub time: f64,
    pub x: V::State,
    pub k_first: Option<V::State>,
    pub outputs: V::Outputs,
    pub pending: V::Pending,
}

impl<V: Vehicle> Lifecycle<V> {
    /// A model at time 0, at rest, with default inputs.
    pub fn new(config: V::Config) -> Result<Self, Error> {
        Self::with_inputs(config, V::Inputs::default())
    }

    /// A model at time 0, at rest, with the given inputs.
    pub fn with_inputs(config: V::Config, inputs: V::Inputs) -> Result<Self, Error> {
        V::validate_config(&config)?;
        V::validate_inputs(&inputs)?;
        let eq = V::new(config, &inputs)?;
        let s = V::solver_settings(&config);
        let solver = Integrator::new(s.method, s.tolerance, s.tolerance * 1e-2, s.max_step);
        let mut model = Self {
            eq,
            inputs,
            time: 0.0,
            x: V::State::zeros(),
            solver,
            k_first: None,
            kept: V::Kept::default(),
            outputs: V::Outputs::default(),
        };
        model.refresh_outputs()?;
        Ok(model)
    }

    pub fn config(&self) -> &V::Config {
        self.eq.config()
    }
    pub fn inputs(&self) -> V::Inputs {
        self.inputs
    }
    pub fn time(&self) -> f64 {
        self.time
    }
    pub fn state(&self) -> &V::State {
        &self.x
    }

    /// Computes the integrator's first stage f(time, x) for the current inputs now, if it is not
    /// known: the next step then reuses it, and the outputs need no new evaluation.
    pub fn prime(&mut self) {
        if self.k_first.is_none() {
            let k = self.eq.first_stage(&self.x, &self.inputs, &mut self.kept);
            self.k_first = Some(k);
        }
    }

    /// dx/dt at the current time, state and inputs (the integrator's first stage, computed once
    /// and kept with the state).
    pub fn derivative(&mut self) -> V::State {
        self.prime();
        match self.k_first {
            Some(k) => k,
            None => unreachable!("primed above"),
        }
    }

    /// Drops the first stage and what its evaluation left (after a change of state, inputs or
    /// configuration).
    fn forget_first_stage(&mut self) {
        self.k_first = None;
        V::forget(&mut self.kept);
    }

    /// Zeroes the states the mode (or a missing degree of freedom) does not have.
    fn enforce_mode(&mut self) {
        let mut x = self.x;
        self.eq.restrict(&mut x);
        self.x = x;
    }

    /// Evaluates the first stage f(time, x) if it is not known and the outputs from it; refuses
    /// (with the first non-finite output) when any output is not finite. Every change of inputs,
    /// configuration or state goes through here, so a face never sees a non-finite output.
    fn refresh_outputs(&mut self) -> Result<(), Error> {
        let k = self.derivative();
        self.outputs = self.eq.outputs(&self.x, &self.inputs, &k, &mut self.kept)?;
        Ok(())
    }

    /// Back to time 0, at rest; keeps configuration and inputs.
    pub fn reset(&mut self) {
        self.time = 0.0;
        self.x = V::State::zeros();
        self.solver.restart();
        self.forget_first_stage();
        // At rest with a configuration and inputs that were accepted at rest: finite.
        let _ = self.refresh_outputs();
    }

    /// Replaces the configuration (tunable parameters); the state is kept (the states the new
    /// mode does not have are zeroed). On error (a value out of its limits, or one that would make
    /// an output non-finite) nothing changes.
    pub fn set_config(&mut self, config: V::Config) -> Result<(), Error> {
        V::validate_config(&config)?;
        let before = self.clone();
        self.apply_config(config).inspect_err(|_| *self = before)
    }

    /// [`Lifecycle::set_config`] and then the inputs as one change with one copy of the model to
    /// put back: on any error nothing changes.
    pub fn set_config_and_inputs(
        &mut self,
        config: V::Config,
        inputs: V::Inputs,
    ) -> Result<(), Error> {
        V::validate_config(&config)?;
        let before = self.clone();
        self.apply_config(config)
            .and_then(|()| self.change_inputs(inputs))
            .inspect_err(|_| *self = before)
    }

    /// The work of [`Lifecycle::set_config`] on a validated configuration, without the copy to
    /// put back on error.
    fn apply_config(&mut self, config: V::Config) -> Result<(), Error> {
        self.eq.configure(config, &self.inputs)?;
        let s = V::solver_settings(&config);
        self.solver.method = s.method;
        self.solver.rtol = s.tolerance;
        self.solver.atol = s.tolerance * 1e-2;
        self.solver.max_step = s.max_step;
        self.forget_first_stage();
        self.enforce_mode();
        self.refresh_outputs()
    }

    /// Sets the inputs; rebuilds the data derived from them only when they change
    /// ([`Vehicle::refill`]), finishes the kept evaluation when only the steer changed
    /// ([`Vehicle::finish`]). On error (an input out of its limits, or one that would make an
    /// output non-finite) nothing changes.
    #[inline(always)]
    pub(crate) fn change_inputs(&mut self, inputs: V::Inputs) -> Result<(), Error> {
        V::validate_inputs(&inputs)?;
        match V::input_change(&self.inputs, &inputs) {
            InputChange::Same => return Ok(()),
            InputChange::Finish if self.k_first.is_some() => {
                if let Some(finished) = self.eq.finish(&self.x, &inputs, &self.kept) {
                    let (k, outputs) = finished?;
                    (self.inputs, self.k_first, self.outputs) = (inputs, Some(k), outputs);
                    return Ok(());
                }
            }
            _ => {}
        }
        self.reevaluate(inputs)
    }

    /// [`Lifecycle::change_inputs`] that needs a new evaluation (out of line: the rare path).
    #[inline(never)]
    fn reevaluate(&mut self, inputs: V::Inputs) -> Result<(), Error> {
        // What this call may change, to put back on error; the derived data only when they
        // change.
        let saved = (self.inputs, self.x, self.k_first, self.kept.clone());
        let derived = self.eq.refill(&self.inputs, &inputs)?;
        self.forget_first_stage();
        self.inputs = inputs;
        self.enforce_mode();
        self.refresh_outputs().inspect_err(|_| {
            (self.inputs, self.x, self.k_first, self.kept) = saved;
            if let Some(d) = derived {
                self.eq.unfill(d);
            }
        })
    }

    /// Sets time, state, the integrator's proposed step and inputs (initial conditions,
    /// restoring a snapshot; the states a mode does not have are zeroed). Validated: finite
    /// values, and finite outputs at that state; on error nothing changes. A snapshot restores
    /// the model bit for bit: the steps that follow give the same results as after it was taken.
    pub fn set_state(&mut self, s: &V::Snapshot) -> Result<(), Error> {
        let (time, x, h_next, inputs) = V::unpack(s);
        check_finite("time", time)?;
        for (i, v) in x.iter().enumerate() {
            check_finite(V::STATE_NAMES[i], *v)?;
        }
        if !(h_next.is_finite() && h_next >= 0.0) {
            return Err(ParamError::new("solver.h_next", h_next, "must be finite and >= 0").into());
        }
        let before = self.clone();
        self.change_inputs(inputs)?;
        self.time = time;
        self.x = V::State::from_slice(x);
        self.solver.h_next = h_next;
        self.forget_first_stage();
        self.enforce_mode();
        self.refresh_outputs().inspect_err(|_| *self = before)
    }

    /// The current time, state, proposed step and inputs: what continues the run bit for bit.
    pub fn snapshot(&self) -> V::Snapshot {
        V::snapshot(self.time, &self.x, self.solver.h_next, &self.inputs)
    }

    /// The end time of a step of `dt` [s] from the current time, after the checks every step
    /// makes: `dt` positive, at most [`MAX_STEPS`] internal steps ([`Vehicle::internal_step`]),
    /// and long enough to advance the time.
    #[inline(always)]
    pub(crate) fn step_end(&self, dt: f64) -> Result<f64, Error> {
        check_positive("step size", dt)?;
        let internal = self.eq.internal_step();
        let longest = MAX_STEPS as f64 * internal;
        if dt > longest {
            return Err(step_too_long(dt, longest, internal, V::INTERNAL_STEP));
        }
        let t_end = self.time + dt;
        if t_end <= self.time {
            return Err(ParamError::new("step size", dt, "too small to advance the time").into());
        }
        Ok(t_end)
    }

    /// Keeps the end of an accepted step. A vehicle's step is [`Lifecycle::step_end`], then its
    /// integration to that end, which computes and checks the outputs there and changes nothing
    /// of the model (but its own stepper caches) until it has an [`End`], which it gives to this
    /// as its last act: on error nothing changes. (Called so by each vehicle's step rather than
    /// through a closure: a closure is compiled with the target features of the function it is
    /// written in, and the tractor-semitrailer's step is compiled for AVX; and an `End` returned
    /// to the caller would be stored and copied again, 25 instructions per step.)
    #[inline(always)]
    pub(crate) fn accept(&mut self, end: End<V>) {
        self.solver = end.solver;
        self.time = end.time;
        self.x = end.x;
        self.k_first = end.k_first;
        self.outputs = end.outputs;
        V::keep(&mut self.kept, &mut self.inputs, end.pending);
    }
}

/// The refusal of a step longer than [`MAX_STEPS`] internal steps (out of line: cold).
#[cold]
#[inline(never)]
fn step_too_long(dt: f64, longest: f64, internal: f64, name: Option<&str>) -> Error {
    let internal = match name {
        Some(n) => n.to_string(),
        None => format!("{internal} s"),
    };
    ParamError::new(
        "step size",
        dt,
        format!("must be <= {longest} s ({MAX_STEPS} internal steps of {internal})"),
    )
    .into()
}
