//! The model behind an FMU instance: the single-unit truck (docs/model.md section 5) or the tractor
//! tank-semitrailer (docs/model.md section 8), chosen by the fixed parameter `vehicle`, behind one
//! type with the methods the instance needs (configuration and inputs with rollback, step, outputs
//! by the table's index, state get/set, time). No equations live here: both models are the core's.
//!
//! The FMU's configuration is the single unit's [`ModelConfig`] plus `vehicle`,
//! `compartment_fills` and `preset`; its inputs are the single unit's plus `fill_1`..`fill_4`.
//! `preset` (`paper`, `typical`: docs/model.md sections 3, 5 and 8.10) gives the single unit's
//! `vehicle.*` parameters their defaults, which an explicitly set `vehicle.*` parameter overrides
//! ([`FmuConfig::set_preset`]). For the tractor-semitrailer the configuration maps onto
//! [`ArticulatedConfig`] (the preset's semitrailer, `ArticulatedParams::preset`) in
//! [`articulated_config`]: mode, liquid, pendulum_source, tank (or the custom axes), liquid_density,
//! slosh_damping_ratio, speed, steering_ratio and solver apply; `tank_length` and the truck's
//! `vehicle.*` parameters apply to the single unit only (the semitrailer's tank is the preset's,
//! 12 m in four compartments).
//!
//! The wheel-lift options `contact`, `tyres`, `road_friction` and `tyres_per_side.*` (docs/model.md
//! section 11; [`FmuConfig::lift`]) choose, for the single unit, the core's [`LiftModel`] (form (b),
//! the rigid-contact hybrid) in place of section 5's [`vehicle::Model`] when they differ from
//! section 5's (bilateral contact, linear tyres); with their defaults nothing changes. Model
//! Exchange takes the wheel-lift model with bilateral contact only (`tyres = magic_formula`: no
//! lift, no new state, section 5's six states; [`Plant::set_me_state`]). The
//! tractor-semitrailer has no wheel-lift model yet: [`FmuConfig::validate`] refuses the options
//! for it, by name, rather than ignore them (a host asking for the run through the lift would
//! otherwise read section 8's bilateral numbers as if they were that).
//!
//! The outputs table [`OUTPUTS`] lists the single unit's outputs (in their order, so that their
//! value references keep their meaning) and then the tractor-semitrailer's per-body, per-axle and
//! per-compartment ones; each row reads one value from either model and says in its description
//! what it reads for the other vehicle.
//!
//! One idea a file:
//! - `config`: the FMU's configuration ([`FmuConfig`]): the choice of vehicle and of fills, the
//!   `vehicle.*`, `tractor.*` and `semitrailer.*` parameter rows, the preset, validation, and its
//!   map onto the tractor-semitrailer's [`ArticulatedConfig`];
//! - `ignored`: the parameters the chosen vehicle (or linear tyres) does not use, for the message
//!   that names them;
//! - `inputs`: the FMU's inputs ([`FmuInputs`]);
//! - `outputs`: the outputs table [`OUTPUTS`] and the outputs of either model;
//! - `plant_state`: time, state and inputs of either model ([`PlantState`]), saved and restored
//!   bit for bit;
//! - `model_exchange`: the host's continuous states onto either model, their derivatives, the
//!   event indicators and the single unit's directional derivatives.
//!
//! This file holds [`Plant`] itself: its construction, configuration and input changes with
//! rollback, the step and the reads of its outputs.
//!
//! [`ModelConfig`]: crate::params::ModelConfig
//! [`ArticulatedConfig`]: crate::articulated::ArticulatedConfig

mod config;
mod ignored;
mod inputs;
mod model_exchange;
#[macro_use]
mod outputs;
mod plant_state;

pub use config::{
    articulated_config, ArticulatedField, CompartmentFills, FmuConfig, TruckField, VehicleKind,
    ARTICULATED_FIELDS, N_ARTICULATED_FIELDS, TRUCK_FIELDS,
};
pub use ignored::Ignored;
pub use inputs::FmuInputs;
pub use model_exchange::{MeState, NO_ME_LIFT};
pub use outputs::{
    ArticulatedView, LiftView, OutputRow, Outputs, PlantOutputs, N_OUTPUTS, N_UNIT_OUTPUTS,
    N_VEHICLE_OUTPUTS, OUTPUTS, SLIDING,
};
pub use plant_state::{LiftRecord, PlantState};

use crate::articulated;
use crate::pendulum::PendulumParams;
use crate::vehicle;
use crate::vehicle::lift::{Drive, LiftModel, Phase};
use crate::Error;

use super::structure::N_UNIT_STATES;

/// Number of continuous states a [`PlantState`] holds (the articulated model's 24; the single unit
/// uses the first 6).
pub const NX: usize = articulated::equations::NX;

/// The model in use. One per instance, held in place (never moved on the per-step path), so the
/// size difference of the variants costs nothing and a box would only add an indirection.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
enum Inner {
    SingleUnit(vehicle::Model),
    TractorSemitrailer(articulated::Model),
    /// The single unit with the wheel-lift options (docs/model.md section 11).
    SingleUnitLift(LiftModel),
}

/// The model behind an instance (see the module doc).
#[derive(Debug, Clone)]
pub struct Plant {
    config: FmuConfig,
    inputs: FmuInputs,
    inner: Inner,
}

/// The wheel-lift model of the FMU's configuration at rest, in contact, with its inputs.
fn lift_model(config: &FmuConfig, inputs: &FmuInputs) -> Result<LiftModel, Error> {
    let mut m = LiftModel::new(config.model, config.lift, inputs.unit.fill)?;
    m.set_state(0.0, [0.0; 8], Phase::Contact, drive_of(&inputs.unit))?;
    Ok(m)
}

/// The wheel-lift model's drive of the FMU's inputs (level road).
fn drive_of(u: &vehicle::Inputs) -> Drive {
    Drive {
        steer: u.steer,
        a_y: u.a_y,
        tilt: 0.0,
    }
}

/// Sets the wheel-lift model's fill and drive from the inputs (validated first); on error
/// nothing changes.
fn set_lift_inputs(m: &mut LiftModel, u: &vehicle::Inputs) -> Result<(), Error> {
    u.validate()?;
    let before = m.clone();
    m.set_fill(u.fill)
        .and_then(|()| m.set_drive(drive_of(u)))
        .inspect_err(|_| *m = before)
}

impl Plant {
    /// A model at time 0, at rest.
    pub fn new(config: FmuConfig, inputs: FmuInputs) -> Result<Self, Error> {
        inputs.validate()?;
        let inner = match config.vehicle {
            VehicleKind::SingleUnit if config.uses_lift_model() => {
                Inner::SingleUnitLift(lift_model(&config, &inputs)?)
            }
            VehicleKind::SingleUnit => {
                Inner::SingleUnit(vehicle::Model::with_inputs(config.model, inputs.unit)?)
            }
            VehicleKind::TractorSemitrailer => {
                Inner::TractorSemitrailer(articulated::Model::with_inputs(
                    articulated_config(&config),
                    inputs.articulated(config.compartment_fills),
                )?)
            }
        };
        Ok(Self {
            config,
            inputs,
            inner,
        })
    }

    /// A model in the state `s` under `config`, built from scratch.
    pub fn restored(config: FmuConfig, s: &PlantState) -> Result<Self, Error> {
        let mut p = Self::new(config, s.inputs)?;
        p.set_plant_state(s)?;
        Ok(p)
    }

    pub fn config(&self) -> &FmuConfig {
        &self.config
    }
    pub fn inputs(&self) -> FmuInputs {
        self.inputs
    }
    pub fn vehicle(&self) -> VehicleKind {
        self.config.vehicle
    }
    pub fn time(&self) -> f64 {
        match &self.inner {
            Inner::SingleUnit(m) => m.time(),
            Inner::TractorSemitrailer(m) => m.time(),
            Inner::SingleUnitLift(m) => m.time(),
        }
    }

    /// The single unit's wheel-lift model, when it is the one in use.
    pub fn lift_model(&self) -> Option<&LiftModel> {
        match &self.inner {
            Inner::SingleUnitLift(m) => Some(m),
            _ => None,
        }
    }

    /// Why the wheel-lift model is outside its validity, if it is the one in use and is (its
    /// reasons are the model's own, not all rows of docs/limits.md), and whether it has rolled
    /// over.
    pub fn lift_report(&self) -> Option<(Option<&'static str>, bool)> {
        match &self.inner {
            Inner::SingleUnitLift(m) => {
                let o = m.outputs();
                Some((o.invalid, o.rolled_over))
            }
            _ => None,
        }
    }

    /// The single unit, when it is the one in use.
    pub fn single_unit(&self) -> Option<&vehicle::Model> {
        match &self.inner {
            Inner::SingleUnit(m) => Some(m),
            Inner::TractorSemitrailer(_) | Inner::SingleUnitLift(_) => None,
        }
    }

    /// The articulated model, when it is the one in use.
    pub fn articulated(&self) -> Option<&articulated::Model> {
        match &self.inner {
            Inner::TractorSemitrailer(m) => Some(m),
            Inner::SingleUnit(_) | Inner::SingleUnitLift(_) => None,
        }
    }

    /// Sets the inputs; on error nothing changes. Every input is checked as by
    /// [`FmuInputs::validate`]; when `fill_1`..`fill_4` are the kept ones (checked when they were
    /// set: what a master's steer change is), the single unit's own [`vehicle::Model::set_inputs`]
    /// does that check, with the same names in the same order.
    pub fn set_inputs(&mut self, inputs: &FmuInputs) -> Result<(), Error> {
        let single = matches!(self.inner, Inner::SingleUnit(_));
        // (Compared one value at a time: arrays of their bits were built 8 bytes at a time and
        // compared in 16-byte loads, which cannot be forwarded from such stores and wait.)
        let fills_changed =
            (inputs.fills.iter().zip(&self.inputs.fills)).any(|(a, b)| a.to_bits() != b.to_bits());
        if fills_changed || !single {
            inputs.validate()?;
        }
        match &mut self.inner {
            Inner::SingleUnit(m) => m.set_inputs_from(&inputs.unit)?,
            Inner::TractorSemitrailer(m) => {
                m.set_inputs(inputs.articulated(self.config.compartment_fills))?
            }
            Inner::SingleUnitLift(m) => set_lift_inputs(m, &inputs.unit)?,
        }
        self.inputs = *inputs;
        Ok(())
    }

    /// Sets configuration and inputs as one change (a new `vehicle` builds the other model at the
    /// current time, at rest); on error nothing changes.
    pub fn set_config_and_inputs(
        &mut self,
        config: FmuConfig,
        inputs: FmuInputs,
    ) -> Result<(), Error> {
        inputs.validate()?;
        if config.vehicle != self.config.vehicle {
            let mut p = Self::new(config, inputs)?;
            p.set_time(self.time())?;
            *self = p;
            return Ok(());
        }
        if config.uses_lift_model() != self.config.uses_lift_model()
            || (config.uses_lift_model() && config != self.config)
        {
            // Another model, or the wheel-lift model under a new configuration: built anew and
            // put in the current state (the other model's state when it changes: at rest in
            // contact for the wheel-lift model, which starts from section 5's six states).
            let mut s = self.snapshot();
            s.inputs = inputs;
            if !config.uses_lift_model() || !self.config.uses_lift_model() {
                s.x[N_UNIT_STATES..].fill(0.0);
                s.lift = LiftRecord::default();
            }
            let p = Self::restored(config, &s)?;
            *self = p;
            return Ok(());
        }
        match &mut self.inner {
            Inner::SingleUnit(m) => m.set_config_and_inputs(config.model, inputs.unit)?,
            Inner::SingleUnitLift(m) => set_lift_inputs(m, &inputs.unit)?,
            Inner::TractorSemitrailer(m) => {
                let before = m.clone();
                m.set_config(articulated_config(&config))
                    .and_then(|()| m.set_inputs(inputs.articulated(config.compartment_fills)))
                    .inspect_err(|_| *m = before)?
            }
        }
        self.config = config;
        self.inputs = inputs;
        Ok(())
    }

    /// Moves the model to time `t`, state and inputs kept; on error nothing changes.
    pub fn set_time(&mut self, t: f64) -> Result<(), Error> {
        let mut s = self.snapshot();
        s.time = t;
        self.set_plant_state(&s)
    }

    /// Advances by `dt` with the inputs held; on error nothing changes.
    pub fn step(&mut self, dt: f64) -> Result<(), Error> {
        match &mut self.inner {
            Inner::SingleUnit(m) => m.step(dt).map(|_| ()),
            Inner::TractorSemitrailer(m) => m.step(dt).map(|_| ()),
            Inner::SingleUnitLift(m) => m.step(dt),
        }
    }

    /// Output `i` of [`OUTPUTS`]; for the single unit's own rows, read in place (what a master
    /// reads every step), without assembling the outputs (inlined with the single unit's read:
    /// fmi2GetReal then reads a value without a call).
    #[inline(always)]
    pub fn output(&self, i: usize) -> f64 {
        match &self.inner {
            Inner::SingleUnit(m) if i < N_UNIT_OUTPUTS => m.output(i),
            _ => self.assembled_output(i),
        }
    }

    /// Output `i` from the assembled outputs (out of line, so that the single unit's read above
    /// stays small enough to inline).
    #[inline(never)]
    fn assembled_output(&self, i: usize) -> f64 {
        self.outputs().value(i)
    }

    /// Whether a wheel lifted, the load-transfer ratio, and the first limit of docs/limits.md
    /// broken (the single unit's): the fields of [`Plant::outputs`] a step's end reports, without
    /// assembling the rest.
    #[inline]
    pub fn step_report(&self) -> (bool, f64, Option<crate::params::Breach>) {
        match &self.inner {
            Inner::SingleUnit(m) => {
                let (ltr, invalid) = m.lift_and_validity();
                (vehicle::wheel_lifts(ltr), ltr, invalid)
            }
            Inner::TractorSemitrailer(m) => {
                let o = m.outputs();
                (o.wheel_lift, o.load_transfer_ratio, o.invalid)
            }
            Inner::SingleUnitLift(m) => {
                let ltr = m.evaluation().ltr();
                let lifted = m.phase() != Phase::Contact || vehicle::wheel_lifts(ltr);
                (lifted, ltr, None)
            }
        }
    }

    /// The outputs at the current time and state.
    #[inline]
    pub fn outputs(&self) -> PlantOutputs {
        match &self.inner {
            Inner::SingleUnit(m) => {
                let o = m.outputs();
                PlantOutputs {
                    wheel_lift: o.wheel_lift,
                    load_transfer_ratio: o.load_transfer_ratio,
                    valid: o.valid,
                    invalid: o.invalid,
                    model: Outputs::SingleUnit(o),
                }
            }
            Inner::TractorSemitrailer(m) => {
                let v = ArticulatedView::of(m);
                PlantOutputs {
                    wheel_lift: v.outputs.wheel_lift,
                    load_transfer_ratio: v.outputs.load_transfer_ratio,
                    valid: v.outputs.valid,
                    invalid: v.outputs.invalid,
                    model: Outputs::TractorSemitrailer(v),
                }
            }
            Inner::SingleUnitLift(m) => {
                let v = LiftView::of(m);
                PlantOutputs {
                    wheel_lift: v.unit.wheel_lift,
                    load_transfer_ratio: v.unit.load_transfer_ratio,
                    valid: v.unit.valid,
                    invalid: None,
                    model: Outputs::SingleUnitLift(v),
                }
            }
        }
    }

    /// The pendulum whose fit is extrapolated, if any (else the single unit's or the front
    /// compartment's), with the input that sets its fill and that fill, for the instance's warning.
    pub fn fitted_pendulum(&self) -> (&'static str, f64, &PendulumParams) {
        match &self.inner {
            Inner::SingleUnit(m) => ("fill", self.inputs.fill, m.pendulum()),
            Inner::SingleUnitLift(m) => ("fill", self.inputs.fill, m.model().pendulum()),
            Inner::TractorSemitrailer(m) => {
                let cs = &m.bodies().compartments;
                let c = cs.iter().position(|c| c.pendulum.extrapolated).unwrap_or(0);
                let name = match self.config.compartment_fills {
                    CompartmentFills::Common => "fill",
                    CompartmentFills::Individual => articulated::model::FILL_NAMES[c],
                };
                (name, m.inputs().fills[c], &cs[c].pendulum)
            }
        }
    }
}
