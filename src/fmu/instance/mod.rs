//! The version-neutral FMU instance: the model core plus the bookkeeping every FMI face needs
//! (logging switches, flags, the held discrete outputs, Model Exchange's host states). It sets
//! and gets the variable table's slots with the bad-input rules (a refused value gives an error
//! naming the variable, the value and the limit, and nothing changes), commits parameter and input
//! changes as one with rollback, saves and restores FMU states and steps the model. No equations
//! live here (docs/model.md sections 2-8 through `Model`).
//!
//! A face (`crate::fmi2`, `crate::fmi3`) brings what differs between the standards through
//! [`Face`]: its state machine, its logger, its function prefix and type names. The face keeps its
//! calling convention, its status type and its state table; every method here returns [`Status`].
//!
//! The instance owns its model as one value of one type ([`FmuModel`]); everything it asks of the
//! model goes through the table's slots and a few methods, so that another vehicle model can take
//! its place behind the same variables.
//!
//! One idea a file:
//! - `logging`: the status of a call, the log categories, the host's logger, messages formatted on
//!   the stack ([`MsgBuf`]) and the debug-logging switches;
//! - `life_cycle`: the experiment's settings, the end of initialization, reset;
//! - `rows`: the row a value reference names and whether it may be set now;
//! - `get`: the values of the variable table's slots, by type family;
//! - `set`: setting them, parameters and inputs committed as one change with rollback;
//! - `warnings`: the warnings of docs/limits.md and of the pendulum fit, each once;
//! - `step`: one Co-Simulation communication step;
//! - `saved_state`: FMU states saved, restored, serialized and checked.
//!
//! This file holds the types the parts share: [`Face`], [`Extra`], [`MeCache`], [`Instance`] and
//! [`Core`] with its construction.

mod get;
mod life_cycle;
mod logging;
mod rows;
mod saved_state;
mod set;
mod step;
mod warnings;

pub use logging::{
    worst, Logger, MsgBuf, Status, CATEGORY_CSTR, CAT_ERROR, CAT_EVENTS, CAT_WARNING,
};
pub(crate) use set::Assignments;
pub use step::TIME_TOLERANCE;

use std::cell::Cell;
use std::ops::{Deref, DerefMut};

// The sibling modules the parts name by `super::` (as when they were one file).
use super::{ffi, liquid_load, plant, serialize, structure, variables, xml};

use super::liquid_load::Element;
use super::plant::{FmuConfig, FmuInputs as Inputs, MeState, Plant};
use super::serialize::FmiState;
use super::variables::{Type, Variable, VARIABLES};
use crate::params::WarnOnce;

/// The model behind an instance: the single unit or the tractor-semitrailer (`super::plant`).
pub type FmuModel = Plant;

/// What differs between the FMI versions as far as the instance is concerned.
pub trait Face {
    /// The state machine of the standard.
    type State: FmiState;
    type Logger: Logger;
    /// "fmi2" or "fmi3": the prefix of function, status and constant names in messages.
    const PREFIX: &'static str;
    /// Tag of a live instance of this face (guards against foreign or freed instance pointers,
    /// best effort).
    const TAG: u64;
    /// Warnings about values and validity are logged whatever the debug setting (FMI 2.0 face);
    /// otherwise only when their category is on.
    const WARNINGS_ALWAYS: bool;
    /// The Float64 variables this standard lists beyond the shared table (FMI 3.0: the
    /// independent variable and the event indicators), with their value references, ascending.
    const EXTRA: &'static [(u32, Extra)];
    /// How the host learns that the FMU asks to terminate ("fmi2Terminated").
    const TERMINATED: &'static str;
    /// The standard's spelling of an FMU state in function names ("FMUstate", "FMUState").
    const FMU_STATE: &'static str;
    /// The standard's spelling of "deserialize" in function names ("DeSerialize", "Deserialize").
    const DESERIALIZE: &'static str;
    /// The instantiation function of each interface (`true`: Model Exchange), for messages.
    fn interface(model_exchange: bool) -> &'static str;
    /// The Get/Set function family that serves a row's type ("Real", "Float64").
    fn family(ty: Type) -> &'static str;
    /// The name of a row's type in this standard ("Real", "Float64").
    fn element(ty: Type) -> &'static str;
}

/// A variable a face lists beyond the shared table (read-only, Real).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Extra {
    /// The independent variable `time`.
    Time,
    /// Event indicator `i` of Model Exchange (`crate::fmu::structure`): 1 - LTR, 1 + LTR.
    EventIndicator(usize),
}

impl Extra {
    pub const fn name(self) -> &'static str {
        match self {
            Extra::Time => "time",
            Extra::EventIndicator(_) => "an event indicator",
        }
    }
}

/// The face's extra variable of a value reference.
pub(crate) fn extra<F: Face>(vr: u32) -> Option<Extra> {
    F::EXTRA.iter().find(|(r, _)| *r == vr).map(|(_, e)| *e)
}

/// Model Exchange: the host's time and continuous states, and what was computed from them.
#[derive(Debug, Clone, Copy)]
pub struct MeCache {
    pub time: f64,
    /// The continuous states in the order of `super::structure::STATE_NAMES`.
    pub x: MeState,
    /// The model holds `time` and `x` (its outputs and first stage belong to them).
    pub synced: bool,
    /// dx/dt at `x` with the current inputs and parameters, once computed.
    pub derivatives: Option<MeState>,
}

impl MeCache {
    /// The time and state of `model`.
    pub fn of(model: &FmuModel) -> Self {
        Self {
            time: model.time(),
            x: model.me_state(),
            synced: true,
            derivatives: None,
        }
    }
}

/// What an instance pointer of the face `F` points to: the tag the exported functions check, then
/// the instance.
pub struct Instance<F: Face> {
    pub tag: u64,
    core: Core<F>,
}

impl<F: Face> Instance<F> {
    pub fn wrap(core: Core<F>) -> Self {
        Self { tag: F::TAG, core }
    }
    pub fn core(&mut self) -> &mut Core<F> {
        &mut self.core
    }
}

impl<F: Face> Deref for Instance<F> {
    type Target = Core<F>;
    fn deref(&self) -> &Core<F> {
        &self.core
    }
}

impl<F: Face> DerefMut for Instance<F> {
    fn deref_mut(&mut self) -> &mut Core<F> {
        &mut self.core
    }
}

/// One instance of the FMU, for the face `F`.
pub struct Core<F: Face> {
    logger: F::Logger,
    logging_on: bool,
    categories: [bool; 3],
    /// The state of the face's state machine.
    pub state: F::State,
    /// Instantiated for Model Exchange (else Co-Simulation).
    pub model_exchange: bool,
    pub(crate) model: FmuModel,
    pub(crate) stop_on_wheel_lift: bool,
    /// `wheel_lift` as last decided: after each step (Co-Simulation), at events (Model Exchange).
    pub(crate) lifted: bool,
    warned_extrapolated: bool,
    /// The wheel-lift model's loss of validity was logged (once).
    warned_lift: bool,
    /// The limits of docs/limits.md already warned about (each once).
    warned: WarnOnce,
    pub(crate) terminate_requested: bool,
    /// Model Exchange: `valid` as of the last event (a discrete output changes only at events).
    pub(crate) held_valid: bool,
    /// Model Exchange: `sliding` as of the last event (magic_formula tyres: a step event is asked
    /// for when the host's states would change it).
    pub(crate) held_sliding: bool,
    /// Model Exchange: the host's time and continuous states and what was computed from them.
    pub(crate) me: MeCache,
    /// FNV-1a 128 of the GUID or instantiation token: stamps serialized states.
    fingerprint: u128,
    /// LiquidLoad (docs/model.md section 10): the element that serves this instance in place of
    /// `model` (`super::liquid_load`); None for TankerSlosh.
    pub(crate) element: Option<Box<Element>>,
    /// Set by [`Core::refuse`]: the call's error was a value reference refused before anything
    /// changed (unknown, of another type, or not settable now), which leaves the instance in its
    /// state instead of the error state. The face clears it before each call.
    pub(crate) refused_only: Cell<bool>,
}

fn default_model() -> FmuModel {
    Plant::new(FmuConfig::default(), Inputs::default()).expect("the core's defaults are valid")
}

impl<F: Face> Core<F> {
    /// A fresh instance at the start values; `token` is the GUID or instantiation token, which
    /// chose the model (`liquid_load`: LiquidLoad, else TankerSlosh).
    pub fn new(
        logger: F::Logger,
        logging_on: bool,
        token: &str,
        model_exchange: bool,
        liquid_load: bool,
    ) -> Self {
        let model = default_model();
        let element = liquid_load.then(|| Box::new(Element::start()));
        let me = element
            .as_deref()
            .map_or_else(|| MeCache::of(&model), MeCache::of_element);
        let lifted = model.outputs().wheel_lift;
        Self {
            logger,
            logging_on,
            categories: [true; 3],
            state: F::State::INSTANTIATED,
            model_exchange,
            me,
            model,
            stop_on_wheel_lift: false,
            lifted,
            warned_extrapolated: false,
            warned_lift: false,
            warned: WarnOnce::default(),
            terminate_requested: false,
            held_valid: true,
            held_sliding: false,
            fingerprint: super::xml::fnv1a_128(token.as_bytes()),
            element,
            refused_only: Cell::new(false),
        }
    }

    /// The variable table of the instance's model.
    pub fn table(&self) -> &'static [Variable] {
        if self.element.is_some() {
            super::liquid_load::variables::VARIABLES
        } else {
            VARIABLES
        }
    }

    /// The time and states of the instance's model, as Model Exchange's host states.
    fn me_of_model(&self) -> MeCache {
        self.element
            .as_deref()
            .map_or_else(|| MeCache::of(&self.model), MeCache::of_element)
    }

    pub fn model(&self) -> &FmuModel {
        &self.model
    }

    pub fn logger(&self) -> &F::Logger {
        &self.logger
    }
}
