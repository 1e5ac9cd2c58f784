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

use std::cell::Cell;
use std::ffi::{c_char, CStr};
use std::fmt::{self, Write};
use std::ops::{Deref, DerefMut};

use super::liquid_load::Element;
use super::plant::{
    FmuConfig, FmuInputs as Inputs, MeState, Plant, PlantOutputs as Outputs, OUTPUTS,
};
use super::serialize::{self, FmiState, Phase, Saved};
use super::variables::{
    variable, Causality, EnumType, Slot, Type, Variability, Variable, VARIABLES,
};
use crate::params::{Num, ParamError, WarnOnce};
use crate::pendulum::{FIT_ASPECT_RANGE, FIT_FILL_RANGE};

/// The model behind an instance: the single unit or the tractor-semitrailer (`super::plant`).
pub type FmuModel = Plant;

/// The model identifier of an instance's model.
fn model_name(liquid_load: bool) -> &'static str {
    if liquid_load {
        super::liquid_load::MODEL_IDENTIFIER
    } else {
        super::xml::MODEL_IDENTIFIER
    }
}

/// Index of a log category in `variables::LOG_CATEGORIES`.
pub const CAT_ERROR: usize = 0;
pub const CAT_WARNING: usize = 1;
pub const CAT_EVENTS: usize = 2;
/// The categories as C strings, in the same order.
pub const CATEGORY_CSTR: [&[u8]; 3] = [b"logStatusError\0", b"logStatusWarning\0", b"logEvents\0"];

/// Relative tolerance of the check currentCommunicationPoint == time.
pub const TIME_TOLERANCE: f64 = 1e-9;

/// The status of a call, as both FMI versions define it (same codes 0..4), best to worst.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// The one escalation rule: of two statuses the worse one wins.
pub fn worst(a: Status, b: Status) -> Status {
    a.max(b)
}

/// How a face hands a message to its host.
pub trait Logger {
    /// Calls the host's logger (if any) with the text, under log category `cat`.
    fn emit(&self, status: Status, cat: usize, args: fmt::Arguments);
}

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

/// A message formatted on the stack (truncated at 1023 bytes), so that logging never allocates.
pub struct MsgBuf {
    buf: [u8; 1024],
    len: usize,
}

impl MsgBuf {
    pub fn new() -> Self {
        Self {
            buf: [0; 1024],
            len: 0,
        }
    }
    /// The text as a NUL-terminated C string.
    pub fn as_ptr(&mut self) -> *const c_char {
        let n = self.len.min(self.buf.len() - 1);
        self.buf[n] = 0;
        self.buf.as_ptr() as *const c_char
    }
    pub fn as_str(&self) -> &str {
        std::str::from_utf8(&self.buf[..self.len]).unwrap_or("")
    }
}

impl Default for MsgBuf {
    fn default() -> Self {
        Self::new()
    }
}

impl Write for MsgBuf {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        for &b in s.as_bytes() {
            if self.len >= self.buf.len() - 1 {
                break;
            }
            // An interior NUL would cut the C string short.
            self.buf[self.len] = if b == 0 { b'?' } else { b };
            self.len += 1;
        }
        Ok(())
    }
}

/// "name = value, ..." of the values a set call assigns, formatted only when an error message
/// needs it (every value reference was checked before).
pub(crate) struct Assignments<'a, T> {
    table: &'static [Variable],
    vrs: &'a [u32],
    vals: &'a [T],
}

impl<'a, T> Assignments<'a, T> {
    /// The assignments of `vrs` to `vals`, named from `table`.
    pub(crate) fn of(table: &'static [Variable], vrs: &'a [u32], vals: &'a [T]) -> Self {
        Self { table, vrs, vals }
    }
}

impl<T: fmt::Display> fmt::Display for Assignments<'_, T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, (r, x)) in self.vrs.iter().zip(self.vals).enumerate() {
            let name = self.table.get(*r as usize).map_or("?", |v| v.name);
            write!(f, "{}{name} = {x}", if i == 0 { "" } else { ", " })?;
        }
        Ok(())
    }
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

    fn enabled(&self, cat: usize) -> bool {
        self.logging_on && self.categories[cat]
    }

    /// Logs through the host. Errors and fatal errors always (under the first of `cats`); warnings
    /// (status Warning or Discard) listed under `logStatusWarning`, when the face logs them always,
    /// under the first of `cats` the host enabled, else `logStatusWarning`, so that a user sees them
    /// whatever the debug setting; other messages when debug logging is on for one of `cats`.
    pub fn log(&self, status: Status, cats: &[usize], args: fmt::Arguments) {
        let always = status >= Status::Error;
        let warning =
            F::WARNINGS_ALWAYS && status >= Status::Warning && cats.contains(&CAT_WARNING);
        let enabled = cats.iter().find(|c| self.enabled(**c));
        let cat = if always {
            cats.first()
        } else if warning {
            enabled.or(Some(&CAT_WARNING))
        } else {
            enabled
        };
        if let Some(&cat) = cat {
            self.logger.emit(status, cat, args);
        }
    }

    /// Logs an error and returns Error.
    pub fn error(&self, args: fmt::Arguments) -> Status {
        self.log(Status::Error, &[CAT_ERROR], args);
        Status::Error
    }

    /// Logs an error and returns Error for a value reference refused before anything changed: an
    /// unknown one, one of another type, or a variable not settable now (an output, a calculated
    /// parameter, `time`, an event indicator, a fixed parameter after initialization). Unlike
    /// [`Core::error`] the face then leaves the instance in its state (README, FMU section):
    /// the model is exactly as before the call, so nothing needs restoring.
    pub fn refuse(&self, args: fmt::Arguments) -> Status {
        self.refused_only.set(true);
        self.error(args)
    }

    /// Error: a pointer argument is NULL.
    pub fn null_arg(&self, fname: &str, arg: &str) -> Status {
        self.error(format_args!(
            "{fname}: {arg} = NULL is invalid: must point to the values"
        ))
    }

    // ---- logging control ------------------------------------------------------------------------

    /// The index of a log category name, or an error naming it.
    pub fn category_index(&self, name: &[u8]) -> Result<usize, Status> {
        match super::variables::LOG_CATEGORIES.iter().position(|(n, _)| n.as_bytes() == name) {
            Some(i) => Ok(i),
            None => Err(self.error(format_args!(
                "{}SetDebugLogging: category = \"{}\" is invalid: must be one of logStatusError, logStatusWarning, logEvents",
                F::PREFIX,
                String::from_utf8_lossy(name)
            ))),
        }
    }

    /// fmiSetDebugLogging with the host's array of category names (NULL with n = 0: all).
    ///
    /// # Safety
    /// `categories` is NULL or points to `n` pointers, each NULL or a NUL-terminated string.
    pub unsafe fn set_debug_logging_c(
        &mut self,
        fname: &str,
        on: bool,
        n: usize,
        categories: *const *const c_char,
    ) -> Status {
        let Some(cats) = super::ffi::slice(categories, n) else {
            return self.null_arg(fname, "categories");
        };
        let mut wanted = [false; 3];
        for p in cats {
            if p.is_null() {
                return self.null_arg(fname, "categories[i]");
            }
            match self.category_index(CStr::from_ptr(*p).to_bytes()) {
                Ok(i) => wanted[i] = true,
                Err(s) => return s,
            }
        }
        self.set_debug_logging(on, (!cats.is_empty()).then_some(wanted))
    }

    /// Switches debug logging; `categories` None means all of them. Switching on with a list
    /// enables only the listed categories; switching off with a list disables those.
    pub fn set_debug_logging(&mut self, on: bool, categories: Option<[bool; 3]>) -> Status {
        self.logging_on = on;
        match categories {
            None => self.categories = [on; 3],
            Some(w) if on => self.categories = w,
            Some(w) => {
                for (c, w) in self.categories.iter_mut().zip(w) {
                    if w {
                        *c = on;
                    }
                }
            }
        }
        Status::Ok
    }

    // ---- life cycle -----------------------------------------------------------------------------

    /// The experiment's settings (fmi2SetupExperiment, fmi3EnterInitializationMode): the start
    /// time is taken, the tolerance noted as ignored.
    pub fn experiment(
        &mut self,
        fname: &str,
        tol: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        if !start.is_finite() {
            return self.error(format_args!(
                "{fname}: startTime = {start} is invalid: must be finite"
            ));
        }
        if let Some(tol) = tol {
            if !(tol.is_finite() && tol > 0.0) {
                return self.error(format_args!("{fname}: tolerance = {tol} is invalid: must be finite and > 0 (or toleranceDefined = {}False)", F::PREFIX));
            }
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return self.error(format_args!("{fname}: stopTime = {stop} is invalid: must be finite and >= startTime = {start}"));
            }
        }
        // `set_time` changes nothing on error.
        let set = match self.element.as_deref_mut() {
            Some(e) => e.set_time(start),
            None => self.model.set_time(start),
        };
        if let Err(e) = set {
            return self.error(format_args!("{fname}: {e}"));
        }
        self.me = self.me_of_model();
        if let Some(t) = tol {
            self.log(
                Status::Ok,
                &[CAT_EVENTS],
                format_args!(
                    "{fname}: tolerance = {t} ignored: the internal solver uses solver.tolerance = {}",
                    self.model.config().solver.tolerance
                ),
            );
        }
        Status::Ok
    }

    /// The end of initialization, where the configuration is final: the parameters set that the
    /// chosen vehicle does not use are named ignored, once, at logEvents. Model Exchange:
    /// `wheel_lift` decided at the initial state.
    pub fn exit_initialization(&mut self) {
        if self.element.is_none() && self.model.config().ignored().any() {
            self.log_ignored();
        }
        if self.model_exchange {
            self.me = self.me_of_model();
            self.lifted = self.model.outputs().wheel_lift;
        }
    }

    /// The message of the parameters the chosen vehicle ignores.
    #[cold]
    #[inline(never)]
    fn log_ignored(&self) {
        self.log(
            Status::Ok,
            &[CAT_EVENTS],
            format_args!(
                "{}ExitInitializationMode: {}",
                F::PREFIX,
                self.model.config().ignored()
            ),
        );
    }

    /// Back to the just-instantiated state: time 0, start values. Logging settings are kept.
    pub fn reset(&mut self) -> Status {
        self.model = default_model();
        if let Some(e) = self.element.as_deref_mut() {
            *e = Element::start();
        }
        self.stop_on_wheel_lift = false;
        self.lifted = self.model.outputs().wheel_lift;
        self.warned_extrapolated = false;
        self.warned_lift = false;
        self.warned = WarnOnce::default();
        self.terminate_requested = false;
        self.held_valid = true;
        self.held_sliding = false;
        self.me = self.me_of_model();
        self.state = F::State::INSTANTIATED;
        Status::Ok
    }

    // ---- values ---------------------------------------------------------------------------------

    /// The row of `vr` if it exists and is served by the family `fam` (`F::family`).
    #[inline]
    pub(crate) fn row(&self, fname: &str, fam: &str, vr: u32) -> Result<&'static Variable, Status> {
        // The per-step case (a row of the table in the family asked for) without the refusals'
        // formatting; everything else, by the rules below.
        if extra::<F>(vr).is_none() {
            if let Some(v) = self.table().get(vr as usize) {
                let f = F::family(v.ty);
                // Same literal first (no memcmp on the per-step path), then by content.
                if std::ptr::eq(f, fam) || f == fam {
                    return Ok(v);
                }
            }
        }
        self.row_refused(fname, fam, vr)
    }

    /// [`Core::row`]'s refusals (and the rows it did not take on its fast path).
    #[cold]
    #[inline(never)]
    fn row_refused(&self, fname: &str, fam: &str, vr: u32) -> Result<&'static Variable, Status> {
        // LiquidLoad has no event indicators: of the face's extra variables only `time`.
        let load = self.element.is_some();
        if let Some(e) = extra::<F>(vr).filter(|e| !load || *e == Extra::Time) {
            return Err(self.refuse(format_args!(
                "{fname}: value reference = {vr} ({}) is invalid: the variable is a {}, use {}Get{}",
                e.name(),
                F::element(Type::Real),
                F::PREFIX,
                F::family(Type::Real)
            )));
        }
        let table = self.table();
        let Some(v) = table.get(vr as usize) else {
            let extras: String = F::EXTRA
                .iter()
                .filter(|(_, e)| !load || *e == Extra::Time)
                .map(|(r, e)| format!(" or {r} ({})", e.name()))
                .collect();
            return Err(self.refuse(format_args!(
                "{fname}: value reference = {vr} is invalid: must be < {}{extras} (unknown variable)",
                table.len()
            )));
        };
        let f = F::family(v.ty);
        // Same literal first (no memcmp on the per-step path), then by content.
        if !(std::ptr::eq(f, fam) || f == fam) {
            return Err(self.refuse(format_args!(
                "{fname}: value reference = {vr} ({}) is invalid: the variable is a {}, use {}Get/Set{f}",
                v.name,
                F::element(v.ty),
                F::PREFIX
            )));
        }
        Ok(v)
    }

    /// Whether `v` may be set now: inputs always; parameters before the end of initialization;
    /// tunable parameters also in Step Mode and Event Mode, no parameter in Continuous-Time Mode;
    /// outputs and derivatives never.
    #[inline]
    pub(crate) fn settable(&self, fname: &str, v: &Variable) -> Result<(), Status> {
        // Inputs always (the per-step case).
        if v.causality == Causality::Input {
            Ok(())
        } else {
            self.settable_by_phase(fname, v)
        }
    }

    /// [`Core::settable`] for every causality.
    #[cold]
    #[inline(never)]
    fn settable_by_phase(&self, fname: &str, v: &Variable) -> Result<(), Status> {
        let phase = self.state.phase();
        match (v.causality, v.variability) {
            (Causality::Output | Causality::Local | Causality::CalculatedParameter, _) => Err(self.refuse(format_args!(
                "{fname}: {} is invalid to set: it is {}",
                v.name,
                match v.slot {
                    Slot::Derivative(_) => "a state derivative",
                    Slot::State(_) => "a continuous state (set with the continuous states of Model Exchange)",
                    Slot::Payload(_) => "a calculated parameter",
                    _ => "an output",
                }
            ))),
            (Causality::Parameter, _) if phase == Phase::ContinuousTime => Err(self.refuse(format_args!(
                "{fname}: {} is invalid to set in state {}: parameters change only in event mode",
                v.name,
                self.state.name()
            ))),
            (Causality::Parameter, Variability::Fixed) if phase != Phase::Setup => {
                Err(self.refuse(format_args!(
                    "{fname}: {} is invalid to set in state {}: it is a fixed parameter, settable only before {}ExitInitializationMode",
                    v.name,
                    self.state.name(),
                    F::PREFIX
                )))
            }
            _ => Ok(()),
        }
    }

    /// The host's continuous states (Model Exchange) or the model's (Co-Simulation).
    pub(crate) fn me_states(&self) -> MeState {
        if self.model_exchange {
            self.me.x
        } else {
            self.model.me_state()
        }
    }

    /// The outputs at the host's time and states (Model Exchange: synced first). A failed sync is
    /// an error already logged; the outputs are then those of the last good state.
    pub fn outputs(&mut self) -> Outputs {
        let _ = self.me_sync("outputs");
        self.model.outputs()
    }

    /// The Real values of `vrs`.
    pub fn get_real(&mut self, fname: &str, vrs: &[u32], out: &mut [f64]) -> Status {
        if self.element.is_some() {
            return self.load_get_real(fname, vrs, out);
        }
        if let Err(s) = self.me_sync(fname) {
            return s;
        }
        for (r, o) in vrs.iter().zip(out.iter_mut()) {
            *o = match variable(*r) {
                // Outputs first: what a master reads every step (an output row is always a Real).
                Some(Variable {
                    slot: Slot::Output(i),
                    ..
                }) if !(self.model_exchange && *i == super::structure::SIDESLIP_OUTPUT) => {
                    self.model.output(*i)
                }
                // A state derivative: the model holds the current states (Model Exchange: synced
                // above).
                Some(Variable {
                    slot: Slot::Derivative(i),
                    ..
                }) => self.model.me_derivative()[*i],
                // A continuous state that is no output (Model Exchange: the host's, synced above).
                Some(Variable {
                    slot: Slot::State(i),
                    ..
                }) => self.model.me_state()[*i],
                _ => match self.get_real_other(fname, *r) {
                    Ok(v) => v,
                    Err(s) => return s,
                },
            };
        }
        Status::Ok
    }

    /// The Real value of row `r` that is no output, derivative or state of the model, and the
    /// sideslip in Model Exchange (out of line: what a master reads every step is above).
    #[inline(never)]
    fn get_real_other(&mut self, fname: &str, r: u32) -> Result<f64, Status> {
        Ok(match variable(r) {
            Some(Variable {
                slot: Slot::Output(i),
                ..
            }) => {
                if self.model_exchange
                    && *i == super::structure::SIDESLIP_OUTPUT
                    && self.model.config().mode == crate::params::Mode::Vehicle
                {
                    // The sideslip, a state of mode vehicle, reads the host's value: the model
                    // holds the tractor-semitrailer's v_1 = beta V, whose quotient by V may
                    // differ in the last bit. (In the other modes it is no state of the model
                    // and reads 0, as the derivatives and dependencies declare.)
                    self.me.x[super::structure::SIDESLIP]
                } else {
                    self.model.output(*i)
                }
            }
            _ => match extra::<F>(r) {
                Some(Extra::EventIndicator(i)) => self.model.event_indicators()[i],
                Some(_) if self.model_exchange => self.me.time,
                Some(_) => self.model.time(),
                None => {
                    let v = self.row(fname, F::family(Type::Real), r)?;
                    match v.slot {
                        Slot::Param(get, _) => get(self.model.config()),
                        Slot::Input(get, _) => get(&self.model.inputs()),
                        _ => f64::NAN,
                    }
                }
            },
        })
    }

    /// The Integer (Enumeration) values of `vrs`.
    pub fn get_integer<T: From<i32>>(&mut self, fname: &str, vrs: &[u32], out: &mut [T]) -> Status {
        self.get_integer_of(
            fname,
            F::family(Type::Enumeration(EnumType::Mode)),
            vrs,
            out,
        )
    }

    /// The Integer values of `vrs` in a face whose Integer and Enumeration families differ
    /// (FMI 3.0's Int32).
    pub fn get_int32<T: From<i32>>(&mut self, fname: &str, vrs: &[u32], out: &mut [T]) -> Status {
        self.get_integer_of(fname, F::family(Type::Integer), vrs, out)
    }

    fn get_integer_of<T: From<i32>>(
        &mut self,
        fname: &str,
        fam: &str,
        vrs: &[u32],
        out: &mut [T],
    ) -> Status {
        if self.element.is_some() {
            return self.load_get_integer(fname, fam, vrs, out);
        }
        for (r, o) in vrs.iter().zip(out.iter_mut()) {
            let v = match self.row(fname, fam, *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            let c = self.model.config();
            *o = T::from(match v.slot {
                Slot::Mode => c.mode.code(),
                Slot::PendulumSource => c.pendulum_source.code(),
                Slot::Liquid => c.liquid.code(),
                Slot::Tank => super::variables::tank_code(c.tank_preset),
                Slot::Vehicle => c.vehicle.code(),
                Slot::CompartmentFills => c.compartment_fills.code(),
                Slot::Preset => c.preset.code(),
                Slot::Contact => c.lift.contact.code(),
                Slot::Tyres => c.lift.tyres.code(),
                Slot::TyresPerSide(k) => super::variables::tyres_per_side(c, k) as i32,
                _ => 0,
            });
        }
        Status::Ok
    }

    /// The Boolean values of `vrs`.
    pub fn get_boolean<T: From<bool>>(
        &mut self,
        fname: &str,
        vrs: &[u32],
        out: &mut [T],
    ) -> Status {
        if self.element.is_some() {
            return self.load_get_boolean(fname, F::family(Type::Boolean), vrs, out);
        }
        if let Err(s) = self.me_sync(fname) {
            return s;
        }
        let outputs = self.model.outputs();
        for (r, o) in vrs.iter().zip(out.iter_mut()) {
            let v = match self.row(fname, F::family(Type::Boolean), *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            *o = T::from(match v.slot {
                // Model Exchange: the discrete outputs change only at events.
                Slot::BoolOutput(i) if self.model_exchange => match OUTPUTS[i].name {
                    "wheel_lift" => self.lifted,
                    "valid" => self.held_valid,
                    "sliding" => self.held_sliding,
                    // rolled_over: false (bilateral contact never pivots).
                    _ => outputs.value(i) != 0.0,
                },
                Slot::BoolOutput(i) => outputs.value(i) != 0.0,
                Slot::StopOnWheelLift => self.stop_on_wheel_lift,
                _ => false,
            });
        }
        Status::Ok
    }

    /// A type family without variables (String; in FMI 3.0 also Float32, Int8, ..., Binary): any
    /// value reference is refused with the variable's own family named.
    pub fn no_variables(&self, fname: &str, fam: &str, vrs: &[u32]) -> Status {
        match vrs.first() {
            None => Status::Ok,
            Some(r) => match self.row(fname, fam, *r) {
                Ok(_) => Status::Ok,
                Err(s) => s,
            },
        }
    }

    /// Sets Real parameters and inputs as one change.
    pub fn set_real(&mut self, fname: &str, vrs: &[u32], vals: &[f64]) -> Status {
        if self.element.is_some() {
            return self.load_set_real(fname, vrs, vals);
        }
        let mut inp = self.model.inputs();
        // Inputs only, all finite (what a master sets every step): an input is settable in every
        // state, so nothing else is checked here; anything else takes the general path below.
        let inputs_only = vrs.iter().zip(vals).all(|(r, x)| match variable(*r) {
            Some(Variable {
                slot: Slot::Input(_, set),
                causality: Causality::Input,
                ..
            }) if x.is_finite() => {
                set(&mut inp, *x);
                true
            }
            _ => false,
        });
        if inputs_only {
            let result = self.model.set_inputs(&inp);
            return self.committed(fname, result, false, &Assignments::of(VARIABLES, vrs, vals));
        }
        self.set_real_general(fname, vrs, vals)
    }

    /// [`Core::set_real`] of anything but finite inputs alone: every row checked, parameters
    /// and inputs as one change (out of line: a master's every step sets inputs only).
    #[inline(never)]
    fn set_real_general(&mut self, fname: &str, vrs: &[u32], vals: &[f64]) -> Status {
        // The configuration is copied only when a parameter is set (a master sets inputs every step).
        let mut cfg: Option<FmuConfig> = None;
        let mut inp = self.model.inputs();
        for (r, x) in vrs.iter().zip(vals.iter()) {
            match extra::<F>(*r) {
                Some(Extra::Time) => return self.refuse(format_args!("{fname}: time is invalid to set: it is the independent variable (advanced by {}DoStep or set by {}SetTime)", F::PREFIX, F::PREFIX)),
                Some(e @ Extra::EventIndicator(_)) => return self.refuse(format_args!("{fname}: value reference = {r} is invalid to set: it is {}, calculated from the states", e.name())),
                None => {}
            }
            let v = match self.row(fname, F::family(Type::Real), *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = self.settable(fname, v) {
                return s;
            }
            if !x.is_finite() {
                return self.error(format_args!(
                    "{fname}: {}",
                    ParamError::new(v.name, *x, "must be finite")
                ));
            }
            match v.slot {
                Slot::Param(_, set) => set(cfg.get_or_insert_with(|| *self.model.config()), *x),
                Slot::Input(_, set) => set(&mut inp, *x),
                _ => {}
            }
        }
        self.commit(fname, cfg, inp, &Assignments::of(VARIABLES, vrs, vals))
    }

    /// Sets Enumeration parameters as one change (a code outside i32 is no item either).
    pub fn set_integer<T: Copy + Into<i64> + fmt::Display>(
        &mut self,
        fname: &str,
        vrs: &[u32],
        vals: &[T],
    ) -> Status {
        self.set_integer_of(
            fname,
            F::family(Type::Enumeration(EnumType::Mode)),
            vrs,
            vals,
        )
    }

    /// Sets Integer parameters in a face whose Integer and Enumeration families differ (FMI
    /// 3.0's Int32).
    pub fn set_int32<T: Copy + Into<i64> + fmt::Display>(
        &mut self,
        fname: &str,
        vrs: &[u32],
        vals: &[T],
    ) -> Status {
        self.set_integer_of(fname, F::family(Type::Integer), vrs, vals)
    }

    fn set_integer_of<T: Copy + Into<i64> + fmt::Display>(
        &mut self,
        fname: &str,
        fam: &str,
        vrs: &[u32],
        vals: &[T],
    ) -> Status {
        if self.element.is_some() {
            return self.load_set_integer(fname, fam, vrs, vals);
        }
        let mut cfg = *self.model.config();
        for (r, x) in vrs.iter().zip(vals.iter()) {
            let v = match self.row(fname, fam, *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = self.settable(fname, v) {
                return s;
            }
            let bad = |t: EnumType, this: &Self| {
                let mut allowed = MsgBuf::new();
                for (i, it) in t.items().enumerate() {
                    let sep = if i > 0 { ", " } else { "" };
                    let _ = write!(allowed, "{sep}{} ({})", it.value, it.name);
                }
                this.error(format_args!(
                    "{fname}: {} = {x} is invalid: must be one of {}",
                    v.name,
                    allowed.as_str()
                ))
            };
            let code = i32::try_from((*x).into()).unwrap_or(i32::MIN);
            match v.slot {
                Slot::Mode => match crate::Mode::from_code(code) {
                    Some(m) => cfg.mode = m,
                    None => return bad(EnumType::Mode, self),
                },
                Slot::PendulumSource => match crate::PendulumSource::from_code(code) {
                    Some(s) => cfg.pendulum_source = s,
                    None => return bad(EnumType::PendulumSource, self),
                },
                Slot::Liquid => match crate::LiquidModel::from_code(code) {
                    Some(l) => cfg.liquid = l,
                    None => return bad(EnumType::Liquid, self),
                },
                Slot::Tank => match super::variables::tank_of_code(code) {
                    Some(t) => cfg.tank_preset = t,
                    None => return bad(EnumType::Tank, self),
                },
                Slot::Vehicle => match super::plant::VehicleKind::from_code(code) {
                    Some(k) => cfg.vehicle = k,
                    None => return bad(EnumType::Vehicle, self),
                },
                Slot::CompartmentFills => match super::plant::CompartmentFills::from_code(code) {
                    Some(f) => cfg.compartment_fills = f,
                    None => return bad(EnumType::CompartmentFills, self),
                },
                Slot::Preset => match crate::params::Preset::from_code(code) {
                    Some(p) => cfg.set_preset(p),
                    None => return bad(EnumType::Preset, self),
                },
                Slot::Contact => match crate::vehicle::lift::Contact::from_code(code) {
                    Some(c) => cfg.lift.contact = c,
                    None => return bad(EnumType::Contact, self),
                },
                Slot::Tyres => match crate::tyre::Tyres::from_code(code) {
                    Some(t) => cfg.lift.tyres = t,
                    None => return bad(EnumType::Tyres, self),
                },
                Slot::TyresPerSide(k) => match u32::try_from(code) {
                    Ok(n @ 1..=4) if k == 0 => cfg.lift.tyres_per_side.front = n,
                    Ok(n @ 1..=4) => cfg.lift.tyres_per_side.rear = n,
                    _ => {
                        return self.error(format_args!(
                            "{fname}: {} = {x} is invalid: must be 1 (singles) to 4 tyres per side",
                            v.name
                        ))
                    }
                },
                _ => {}
            }
        }
        let inp = self.model.inputs();
        self.commit(
            fname,
            Some(cfg),
            inp,
            &Assignments::of(VARIABLES, vrs, vals),
        )
    }

    /// Sets Boolean parameters: 0 is false, anything else true.
    pub fn set_boolean<T: Copy + Into<i64> + fmt::Display>(
        &mut self,
        fname: &str,
        vrs: &[u32],
        vals: &[T],
    ) -> Status {
        if self.element.is_some() {
            return self.load_set_boolean(fname, F::family(Type::Boolean), vrs, vals);
        }
        let mut stop = self.stop_on_wheel_lift;
        for (r, x) in vrs.iter().zip(vals.iter()) {
            let v = match self.row(fname, F::family(Type::Boolean), *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = self.settable(fname, v) {
                return s;
            }
            if let Slot::StopOnWheelLift = v.slot {
                stop = (*x).into() != 0;
            }
        }
        self.stop_on_wheel_lift = stop;
        Status::Ok
    }

    /// Validates and applies a new configuration and inputs at once; nothing changes on error.
    fn commit(
        &mut self,
        fname: &str,
        cfg: Option<FmuConfig>,
        inp: Inputs,
        what: &dyn fmt::Display,
    ) -> Status {
        // (Inputs alone: `set_inputs` validates them first and refuses with the same message.)
        if let Some(cfg) = &cfg {
            if let Err(e) = cfg.validate() {
                return self.error(format_args!("{fname}: {e}"));
            }
            if self.model_exchange && cfg.lift.contact != crate::vehicle::lift::Contact::Bilateral {
                return self.refuse_lift_in_me(fname, cfg);
            }
            if let Err(e) = inp.validate() {
                return self.error(format_args!("{fname}: {e}"));
            }
        }
        let config_changed = cfg.is_some();
        let result = match cfg {
            None => self.model.set_inputs(&inp),
            Some(cfg) => self.model.set_config_and_inputs(cfg, inp),
        };
        self.committed(fname, result, config_changed, what)
    }

    /// Model Exchange's refusal of unilateral contact, naming the parameter (magic_formula tyres
    /// with bilateral contact are continuous and run in Model Exchange).
    #[cold]
    #[inline(never)]
    fn refuse_lift_in_me(&self, fname: &str, cfg: &FmuConfig) -> Status {
        self.error(format_args!(
            "{fname}: contact = {} is invalid in Model Exchange: {}; instantiate the FMU for Co-Simulation",
            cfg.lift.contact.name(),
            super::plant::NO_ME_LIFT
        ))
    }

    /// The status of a change the model took (`result`), with the warnings it calls for. The core
    /// refuses a change that would make an output non-finite and keeps its state, so this only
    /// forwards and names the call and the value in the message. (The logging is out of line: what
    /// a master's every input change runs is a few tests.)
    #[inline]
    fn committed(
        &mut self,
        fname: &str,
        result: Result<(), crate::Error>,
        config_changed: bool,
        what: &dyn fmt::Display,
    ) -> Status {
        match result {
            Ok(()) => {
                self.me.derivatives = None;
                let status = self.warn_extrapolated(fname);
                let warned_config = self.warn_limits(fname, config_changed);
                if warned_config {
                    worst(status, Status::Warning)
                } else {
                    status
                }
            }
            Err(e) => self.refused(fname, e, what),
        }
    }

    /// The error status and message of a change the model refused.
    #[cold]
    #[inline(never)]
    pub(crate) fn refused(
        &mut self,
        fname: &str,
        e: crate::Error,
        what: &dyn fmt::Display,
    ) -> Status {
        match e {
            e @ crate::Error::NonFiniteOutput { .. } => {
                self.error(format_args!("{fname}: {what}: {e}"))
            }
            e => self.error(format_args!("{fname}: {e}")),
        }
    }

    /// Warns once per limit of docs/limits.md that the configuration (when it changed) or the inputs
    /// break. Returns whether a configuration warning was logged (the call then returns Warning); an
    /// input warning is logged only (a host's signal passing a limit is not a failed call: the output
    /// `valid` and the log tell it).
    #[inline]
    fn warn_limits(&mut self, fname: &str, config_changed: bool) -> bool {
        let warned_config = config_changed && self.warn_config_limits(fname);
        let u = self.model.inputs();
        if let Some(b) = self.model.config().input_warning(u.steer, u.a_y) {
            if self.warned.first(b.limit) {
                self.log_warning(fname, &b);
            }
        }
        warned_config
    }

    /// The configuration's part of [`Core::warn_limits`].
    #[cold]
    #[inline(never)]
    fn warn_config_limits(&mut self, fname: &str) -> bool {
        let mut warned_config = false;
        for b in self.model.config().warnings() {
            if self.warned.first(b.limit) {
                warned_config = true;
                self.log_warning(fname, &b);
            }
        }
        warned_config
    }

    /// Logs a limit's warning.
    #[cold]
    #[inline(never)]
    fn log_warning(&self, fname: &str, b: &dyn fmt::Display) {
        self.log(
            Status::Warning,
            &[CAT_WARNING],
            format_args!("{fname}: {b}"),
        );
    }

    /// Warns once when the pendulum fit is extrapolated.
    #[inline]
    fn warn_extrapolated(&mut self, fname: &str) -> Status {
        if self.warned_extrapolated || !self.model.fitted_pendulum().2.extrapolated {
            return Status::Ok;
        }
        self.warned_extrapolated = true;
        self.log_extrapolated(fname);
        Status::Warning
    }

    /// The message of [`Core::warn_extrapolated`].
    #[cold]
    #[inline(never)]
    fn log_extrapolated(&self, fname: &str) {
        let (name, fill, p) = self.model.fitted_pendulum();
        self.log(
            Status::Warning,
            &[CAT_WARNING],
            format_args!(
                "{fname}: {name} = {fill} (fill height {:.3}) with a/b = {:.3} lies outside the fitted box of eq (39) \
                 (fill height {}-{}, a/b {}-{}): the pendulum parameters are extrapolated",
                p.level.height_fraction,
                p.section.aspect_ratio(),
                FIT_FILL_RANGE.0,
                FIT_FILL_RANGE.1,
                FIT_ASPECT_RANGE.0,
                FIT_ASPECT_RANGE.1
            ),
        );
    }

    // ---- stepping -------------------------------------------------------------------------------

    /// One communication step to completion. Discard when `stop_on_wheel_lift` ends the
    /// simulation (then [`Core::terminate_requested`] is true); the state is the last good one on
    /// error.
    pub fn do_step(&mut self, fname: &str, t: f64, h: f64) -> Status {
        let now = self.last_successful_time();
        if !(h.is_finite() && h > 0.0) {
            return self.error(format_args!(
                "{fname}: communicationStepSize = {h} is invalid: must be finite and > 0"
            ));
        }
        if !(t.is_finite() && (t - now).abs() <= TIME_TOLERANCE * now.abs().max(1.0)) {
            return self.error(format_args!(
                "{fname}: currentCommunicationPoint = {} is invalid: must equal the current time {} s (within {TIME_TOLERANCE:e} relative)", Num(t), Num(now)
            ));
        }
        let stepped = match self.element.as_deref_mut() {
            Some(e) => e.step(h),
            None => self.model.step(h),
        };
        match stepped {
            Ok(_) if self.element.is_some() => {
                let e = self
                    .element
                    .as_deref()
                    .expect("a LiquidLoad instance")
                    .model();
                let (time, invalid) = (e.time(), e.outputs().invalid);
                if let Some(b) = invalid {
                    self.warn_invalid(fname, time, b);
                }
                return Status::Ok;
            }
            Ok(_) => {}
            Err(e @ crate::Error::PendulumBound { .. }) => {
                // A physical bound: the simulation ends here, as with stop_on_wheel_lift.
                self.terminate_requested = true;
                self.log(
                    Status::Discard,
                    &[CAT_EVENTS, CAT_WARNING],
                    format_args!(
                        "{fname}: {e} (this step returns {}Discard and {} is true)",
                        F::PREFIX,
                        F::TERMINATED
                    ),
                );
                return Status::Discard;
            }
            Err(crate::Error::Param(e))
                if e.name == "unit_roll" && self.model.lift_model().is_some() =>
            {
                // The wheel-lift model's unit lies on its side: the end of its run, as a
                // physical bound is (the model stays at its last state, rolled_over true).
                self.terminate_requested = true;
                self.log(
                    Status::Discard,
                    &[CAT_EVENTS, CAT_WARNING],
                    format_args!(
                        "{fname}: step from t = {} s: {e} (this step returns {}Discard and {} is true)",
                        Num(now),
                        F::PREFIX,
                        F::TERMINATED
                    ),
                );
                return Status::Discard;
            }
            Err(e @ crate::Error::NonFiniteOutput { .. }) => {
                return self.error(format_args!(
                    "{fname}: step from t = {} s with h = {} s failed (the state overflows): {e}",
                    Num(now),
                    Num(h)
                ));
            }
            Err(e) => {
                return self.error(format_args!(
                    "{fname}: step from t = {} s with h = {} s failed: {e}",
                    Num(now),
                    Num(h)
                ))
            }
        }
        let (lift, ltr, invalid) = self.model.step_report();
        let time = self.model.time();
        let mut status = Status::Ok;
        if lift && !self.lifted {
            self.log(
                Status::Warning,
                &[CAT_EVENTS, CAT_WARNING],
                format_args!(
                    "{fname}: wheel lift at t = {} s: load_transfer_ratio = {} (abs >= 1)",
                    Num(time),
                    Num(ltr)
                ),
            );
            status = worst(status, Status::Warning);
        }
        self.lifted = lift;
        if let Some(b) = invalid {
            self.warn_invalid(fname, time, b);
        }
        self.warn_lift_invalid(fname, time);
        if lift && self.stop_on_wheel_lift {
            self.terminate_requested = true;
            self.log(
                Status::Discard,
                &[CAT_EVENTS, CAT_WARNING],
                format_args!(
                    "{fname}: stop_on_wheel_lift = true: a wheel lifted at t = {t} s (load_transfer_ratio = {}): \
                     the simulation ends here (this step returns {}Discard and {} is true; \
                     the results stop at t = {t} s)",
                    Num(ltr),
                    F::PREFIX,
                    F::TERMINATED,
                    t = Num(time)
                ),
            );
            status = worst(status, Status::Discard);
        }
        status
    }

    /// The warning, once, that the wheel-lift model (when it is the one in use) left its range of
    /// validity at `time` [s], with its reason (output valid = false): after a step
    /// (Co-Simulation), at an event (Model Exchange).
    #[inline]
    pub(crate) fn warn_lift_invalid(&mut self, fname: &str, time: f64) {
        if let Some((Some(reason), _)) = self.model.lift_report() {
            if !self.warned_lift {
                self.warned_lift = true;
                self.log(
                    Status::Warning,
                    &[CAT_WARNING],
                    format_args!(
                        "{fname}: t = {} s: the wheel-lift model leaves its range of validity (output valid = false): {reason}",
                        Num(time)
                    ),
                );
            }
        }
    }

    /// The warning, once per limit, that the model left its range of validity at `time` [s]
    /// with the breach `b` (output `valid` = false).
    pub(crate) fn warn_invalid(&mut self, fname: &str, time: f64, b: crate::params::Breach) {
        if self.warned.first(b.limit) {
            self.log(
                Status::Warning,
                &[CAT_WARNING],
                format_args!(
                    "{fname}: t = {} s: the model leaves its range of validity (output valid = false): {b}; \
                     results from here on are not physical",
                    Num(time)
                ),
            );
        }
    }

    pub fn last_successful_time(&self) -> f64 {
        self.element
            .as_deref()
            .map_or_else(|| self.model.time(), Element::time)
    }

    pub fn terminate_requested(&self) -> bool {
        self.terminate_requested
    }

    // ---- FMU states -----------------------------------------------------------------------------

    pub fn save(&self) -> Saved<F::State> {
        let mut model = self.model.snapshot();
        if self.model_exchange {
            // The host's time and states, even when nothing was computed from them yet (all of
            // them, the ones the vehicle does not use too, so that they come back bit for bit).
            model.time = self.me.time;
            model.x = self.me.x;
        }
        Saved {
            state: self.state,
            config: *self.model.config(),
            model,
            stop_on_wheel_lift: self.stop_on_wheel_lift,
            lifted: self.lifted,
            warned_extrapolated: self.warned_extrapolated,
            terminate_requested: self.terminate_requested,
            held_valid: self.held_valid,
            held_sliding: self.held_sliding,
            me_states: self.model_exchange,
            element: self.element.is_some().then(|| self.load_save()),
        }
    }

    /// The model a saved state describes, built from scratch (so that restoring does not depend on
    /// what the instance did before).
    fn model_of(s: &Saved<F::State>) -> Result<FmuModel, crate::Error> {
        if s.me_states {
            let mut p = Plant::new(s.config, s.model.inputs)?;
            p.set_me_state(s.model.time, &s.model.x)?;
            Ok(p)
        } else {
            Plant::restored(s.config, &s.model)
        }
    }

    /// Refuses a saved state of the other interface (Event Mode in a Co-Simulation instance, ...).
    fn same_interface(&self, fname: &str, s: &Saved<F::State>) -> Result<(), Status> {
        match s.state.model_exchange() {
            Some(me) if me != self.model_exchange => Err(self.error(format_args!(
                "{fname}: the FMU state is in state {} of {}, but this instance was instantiated as {}",
                s.state.name(),
                if me { "Model Exchange" } else { "Co-Simulation" },
                F::interface(self.model_exchange)
            ))),
            _ => Ok(()),
        }
    }

    /// Restores a saved state exactly; nothing changes on error.
    pub fn restore(&mut self, fname: &str, s: &Saved<F::State>) -> Status {
        if let Err(st) = self.same_interface(fname, s) {
            return st;
        }
        if s.element.is_some() != self.element.is_some() {
            return self.error(format_args!(
                "{fname}: the FMU state is one of {}, but this instance is one of {}",
                model_name(s.element.is_some()),
                model_name(self.element.is_some())
            ));
        }
        if let Some(e) = &s.element {
            let st = self.load_restore(fname, e, s.me_states);
            if st == Status::Ok {
                self.terminate_requested = s.terminate_requested;
                self.state = s.state;
            }
            return st;
        }
        let m = match Self::model_of(s) {
            Ok(m) => m,
            Err(e) => return self.error(format_args!("{fname}: {e}")),
        };
        self.model = m;
        self.stop_on_wheel_lift = s.stop_on_wheel_lift;
        self.lifted = s.lifted;
        self.warned_extrapolated = s.warned_extrapolated;
        self.terminate_requested = s.terminate_requested;
        self.held_valid = s.held_valid;
        self.held_sliding = s.held_sliding;
        self.me = if s.me_states {
            // The model holds these states (restricted to its mode): bit for bit what was saved.
            MeCache {
                time: s.model.time,
                x: s.model.x,
                synced: true,
                derivatives: None,
            }
        } else {
            MeCache::of(&self.model)
        };
        self.state = s.state;
        Status::Ok
    }

    /// The length of this instance's serialized FMU states (TankerSlosh's [`serialize::LEN`],
    /// LiquidLoad's own).
    pub fn serialized_len(&self) -> usize {
        if self.element.is_some() {
            super::liquid_load::instance::LOAD_LEN
        } else {
            serialize::LEN
        }
    }

    /// Writes `s` into `out` ([`Core::serialized_len`] bytes).
    pub fn serialize(&self, s: &Saved<F::State>, out: &mut [u8]) {
        match &s.element {
            Some(e) => super::liquid_load::instance::encode(s, e, self.fingerprint, out),
            None => serialize::encode(
                s,
                self.fingerprint,
                (&mut out[..serialize::LEN])
                    .try_into()
                    .expect("serialize::LEN bytes"),
            ),
        }
    }

    /// A serialized state made by this FMU, checked as far as restoring it would.
    pub fn deserialize(&self, fname: &str, bytes: &[u8]) -> Result<Saved<F::State>, Status> {
        if self.element.is_some() {
            let s = super::liquid_load::instance::decode(bytes, self.fingerprint, self.save())
                .map_err(|e| self.error(format_args!("{fname}: {e}")))?;
            self.same_interface(fname, &s)?;
            let e = s.element.as_ref().expect("decoded with the element");
            return match Element::restored(e) {
                Ok(_) => Ok(s),
                Err(e) => Err(self.error(format_args!(
                    "{fname}: serialized state holds an invalid value: {e}"
                ))),
            };
        }
        let s = serialize::decode(bytes, self.fingerprint)
            .map_err(|e| self.error(format_args!("{fname}: {e}")))?;
        self.same_interface(fname, &s)?;
        // A step-size proposal the integrator would refuse at once (it needs h > 1e-14 max(1, |t|))
        // would leave an instance that can never step again.
        let (h, floor) = (s.model.h_next, 1e-14 * s.model.time.abs().max(1.0));
        if h != 0.0 && h.is_finite() && h <= floor {
            return Err(self.error(format_args!("{fname}: serialized state solver.h_next = {h:e} is invalid: must be 0 or > {floor:e} s (1e-14 max(1, |time|))")));
        }
        match Self::model_of(&s) {
            Ok(_) => Ok(s),
            Err(e @ crate::Error::NonFiniteOutput { .. }) => {
                Err(self.error(format_args!("{fname}: serialized state: {e}")))
            }
            Err(e) => Err(self.error(format_args!(
                "{fname}: serialized state holds an invalid value: {e}"
            ))),
        }
    }
}
