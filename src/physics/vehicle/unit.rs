//! The single unit as a [`Vehicle`] of the one lifecycle (docs/model.md section 5; the appendix,
//! "One lifecycle"): its configuration and what is derived from it and the fill, the kinematics
//! kept with the first stage, the fill-dependent data a refused change of fill puts back, and the
//! [`Model`] over it.

use nalgebra::Vector4;
use std::sync::Arc;

use super::bodies::{modal_table_for, pendulum_for, Bodies};
use super::equations::Equations;
use super::kinematics::StageKinematics;
use super::state::{idx, xdot_of, ModelState, State, STATE_NAMES};
use super::Inputs;
use crate::lifecycle::{Finished, InputChange, Lifecycle, Vehicle};
use crate::params::{Mode, ModelConfig, ParamError, SolverSettings};
use crate::pendulum::{ModalTable, PendulumParams};
use crate::Error;

/// The single unit's part of its [`Model`] ([`Vehicle`]): the configuration and what is derived
/// from it and the fill (the modal table, the pendulum, the bodies); the equations of motion and
/// the outputs are written over it.
#[derive(Debug, Clone)]
pub struct Unit {
    pub(super) config: ModelConfig,
    /// Modal pendulum parameters over fill (only with `PendulumSource::Modal`), built once.
    modal: Option<Arc<ModalTable>>,
    pub(super) pendulum: PendulumParams,
    pub(super) bodies: Bodies,
}

/// What the evaluation of the kept first stage left ([`Vehicle::Kept`]): its kinematics, in slot
/// `cur` of `kins`. A step writes its last stage's into the other slot and makes that the
/// current one on success: written once, never copied, and a failed step leaves the kept ones as
/// they were.
#[derive(Debug, Clone, Default)]
pub struct UnitKept {
    pub(super) kins: [StageKinematics; 2],
    pub(super) cur: bool,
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
///
/// [`DIFFERENTIABLE_OUTPUTS`]: super::DIFFERENTIABLE_OUTPUTS
pub type Model = Lifecycle<Unit>;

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

impl Unit {
    /// The equations of motion of this unit, borrowed apart from the kept kinematics.
    #[inline(always)]
    pub(super) fn motion(&self) -> Equations<'_> {
        Equations {
            config: &self.config,
            bodies: &self.bodies,
            pendulum: &self.pendulum,
        }
    }

    /// The accelerations [beta', r', phi'', theta''] at `x` with `inputs` and the kinematics the
    /// outputs need.
    #[inline(always)]
    pub(super) fn accelerations_and_kinematics(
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
}
