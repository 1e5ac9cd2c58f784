//! One FMU instance: the model core plus the FMI bookkeeping (state, logging, flags). Every method
//! returns the status of the call; the exported functions in `api` wrap them (state table, one
//! escalation rule, `catch_unwind`). Nothing here allocates on the success path of `do_step`.

use std::ffi::{c_char, CString};
use std::fmt::{self, Write};

use super::model_exchange::MeCache;
use super::serialize::{self, Saved};
use super::states::State;
use super::types::{worst, Fmi2CallbackFunctions, Fmi2Status};
use super::variables::{variable, Causality, EnumType, Slot, Variability, Variable, VARIABLES};
use crate::params::{ModelConfig, ParamError, WarnOnce};
use crate::pendulum::{FIT_ASPECT_RANGE, FIT_FILL_RANGE};
use crate::vehicle::{Inputs, Model, Outputs};

/// Index of a log category in `variables::LOG_CATEGORIES`.
pub const CAT_ERROR: usize = 0;
pub const CAT_WARNING: usize = 1;
pub const CAT_EVENTS: usize = 2;
const CATEGORY_CSTR: [&[u8]; 3] = [b"logStatusError\0", b"logStatusWarning\0", b"logEvents\0"];

/// Tag of a live instance (guards against foreign or freed component pointers, best effort).
pub const INSTANCE_TAG: u64 = 0x544b_534c_494e_5354;

/// Relative tolerance of the check currentCommunicationPoint == time.
pub const TIME_TOLERANCE: f64 = 1e-9;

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

/// "name = value, ..." of the values an fmi2Set* call assigns, formatted only when an error
/// message needs it (every value reference was checked before).
struct Assignments<'a, T> {
    vrs: &'a [u32],
    vals: &'a [T],
}

impl<T: fmt::Display> fmt::Display for Assignments<'_, T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, (r, x)) in self.vrs.iter().zip(self.vals).enumerate() {
            let name = variable(*r).map_or("?", |v| v.name);
            write!(f, "{}{name} = {x}", if i == 0 { "" } else { ", " })?;
        }
        Ok(())
    }
}

/// Calls the host's logger with format "%s" and the text as the variadic argument.
///
/// # Safety
/// `name` must be a NUL-terminated string valid for the call, `cb` the host's callbacks.
pub unsafe fn emit(
    cb: &Fmi2CallbackFunctions,
    name: *const c_char,
    status: Fmi2Status,
    cat: usize,
    args: fmt::Arguments,
) {
    let Some(logger) = cb.logger else { return };
    let mut m = MsgBuf::new();
    let _ = m.write_fmt(args);
    let cat = CATEGORY_CSTR[cat].as_ptr() as *const c_char;
    // SAFETY: the host gave this logger in fmi2Instantiate; all strings are NUL-terminated and live
    // for the call (the caller vouches for `name`); "%s" consumes exactly the one variadic char*.
    unsafe {
        logger(
            cb.component_environment,
            name,
            status,
            cat,
            c"%s".as_ptr(),
            m.as_ptr(),
        )
    }
}

/// An instance of the FMU.
pub struct Instance {
    pub tag: u64,
    name: CString,
    callbacks: Fmi2CallbackFunctions,
    logging_on: bool,
    categories: [bool; 3],
    pub state: State,
    /// Instantiated as fmi2ModelExchange (else fmi2CoSimulation).
    pub model_exchange: bool,
    pub(super) model: Model,
    /// The outputs at the model's time, state and inputs; recomputed lazily after a change of
    /// inputs or parameters (`outputs_stale`), eagerly after a step (wheel-lift events need them).
    pub(super) outputs: Outputs,
    pub(super) outputs_stale: bool,
    pub(super) stop_on_wheel_lift: bool,
    /// `wheel_lift` as last decided: after each step (Co-Simulation), at events (Model Exchange).
    pub(super) lifted: bool,
    warned_extrapolated: bool,
    /// The limits of docs/limits.md already warned about (each once).
    warned: WarnOnce,
    /// A configuration warning was logged by the current call.
    warned_config: bool,
    pub(super) terminate_requested: bool,
    /// Model Exchange: `valid` as of the last event (a discrete output changes only at events).
    pub(super) held_valid: bool,
    /// Model Exchange: the host's time and continuous states and what was computed from them.
    pub(super) me: MeCache,
    /// FNV-1a 128 of the GUID: stamps serialized states.
    fingerprint: u128,
}

fn default_model() -> Model {
    Model::with_inputs(ModelConfig::default(), Inputs::default())
        .expect("the core's defaults are valid")
}

impl Instance {
    pub fn new(
        name: CString,
        callbacks: Fmi2CallbackFunctions,
        logging_on: bool,
        guid: &str,
        model_exchange: bool,
    ) -> Self {
        let model = default_model();
        let outputs = model.outputs();
        let me = MeCache::of(&model);
        let mut inst = Self {
            tag: INSTANCE_TAG,
            name,
            callbacks,
            logging_on,
            categories: [true; 3],
            state: State::Instantiated,
            model_exchange,
            me,
            model,
            outputs,
            outputs_stale: false,
            stop_on_wheel_lift: false,
            lifted: false,
            warned_extrapolated: false,
            warned: WarnOnce::default(),
            warned_config: false,
            terminate_requested: false,
            held_valid: true,
            fingerprint: super::xml::fnv1a_128(guid.as_bytes()),
        };
        inst.lifted = inst.outputs.wheel_lift;
        inst
    }

    pub fn model(&self) -> &Model {
        &self.model
    }

    fn enabled(&self, cat: usize) -> bool {
        self.logging_on && self.categories[cat]
    }

    /// Logs through the host. Errors and fatal errors always (under the first of `cats`); warnings
    /// (status fmi2Warning or fmi2Discard) listed under `logStatusWarning` always too, under the first
    /// of `cats` the host enabled, else `logStatusWarning`, so that a user sees them whatever the
    /// debug setting; other messages when debug logging is on for one of `cats`.
    pub fn log(&self, status: Fmi2Status, cats: &[usize], args: fmt::Arguments) {
        let always = status.severity() >= Fmi2Status::Error.severity();
        let warning =
            status.severity() >= Fmi2Status::Warning.severity() && cats.contains(&CAT_WARNING);
        let enabled = cats.iter().find(|c| self.enabled(**c));
        let cat = if always {
            cats.first()
        } else if warning {
            enabled.or(Some(&CAT_WARNING))
        } else {
            enabled
        };
        if let Some(&cat) = cat {
            // SAFETY: `name` is the instance's own CString.
            unsafe { emit(&self.callbacks, self.name.as_ptr(), status, cat, args) };
        }
    }

    /// Logs an error and returns fmi2Error.
    pub fn error(&self, args: fmt::Arguments) -> Fmi2Status {
        self.log(Fmi2Status::Error, &[CAT_ERROR], args);
        Fmi2Status::Error
    }

    // ---- logging control ------------------------------------------------------------------------

    /// The index of a log category name, or fmi2Error naming it.
    pub fn category_index(&self, name: &[u8]) -> Result<usize, Fmi2Status> {
        match super::variables::LOG_CATEGORIES.iter().position(|(n, _)| n.as_bytes() == name) {
            Some(i) => Ok(i),
            None => Err(self.error(format_args!(
                "fmi2SetDebugLogging: category = \"{}\" is invalid: must be one of logStatusError, logStatusWarning, logEvents",
                String::from_utf8_lossy(name)
            ))),
        }
    }

    /// Switches debug logging; `categories` None means all of them. Switching on with a list
    /// enables only the listed categories (FMI 2.0: "only debug messages according to the
    /// categories argument shall be printed"); switching off with a list disables those.
    pub fn set_debug_logging(&mut self, on: bool, categories: Option<[bool; 3]>) -> Fmi2Status {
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
        Fmi2Status::Ok
    }

    // ---- life cycle -----------------------------------------------------------------------------

    pub fn setup_experiment(
        &mut self,
        tol: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Fmi2Status {
        if !start.is_finite() {
            return self.error(format_args!(
                "fmi2SetupExperiment: startTime = {start} is invalid: must be finite"
            ));
        }
        if let Some(tol) = tol {
            if !(tol.is_finite() && tol > 0.0) {
                return self.error(format_args!("fmi2SetupExperiment: tolerance = {tol} is invalid: must be finite and > 0 (or toleranceDefined = fmi2False)"));
            }
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return self.error(format_args!("fmi2SetupExperiment: stopTime = {stop} is invalid: must be finite and >= startTime = {start}"));
            }
        }
        let mut s = self.model.snapshot();
        s.time = start;
        let mut m = self.model.clone();
        if let Err(e) = m.set_state(&s) {
            return self.error(format_args!("fmi2SetupExperiment: {e}"));
        }
        self.model = m;
        self.me = MeCache::of(&self.model);
        if let Some(t) = tol {
            self.log(
                Fmi2Status::Ok,
                &[CAT_EVENTS],
                format_args!(
                    "fmi2SetupExperiment: tolerance = {t} ignored: the internal solver uses solver.tolerance = {}",
                    self.model.config().solver.tolerance
                ),
            );
        }
        Fmi2Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Fmi2Status {
        self.state = State::InitializationMode;
        Fmi2Status::Ok
    }

    pub fn exit_initialization_mode(&mut self) -> Fmi2Status {
        if self.model_exchange {
            // Model Exchange starts in event mode with wheel_lift decided at the initial state.
            self.me = MeCache::of(&self.model);
            self.refresh_outputs();
            self.lifted = self.outputs.wheel_lift;
            self.state = State::EventMode;
        } else {
            self.state = State::StepComplete;
        }
        Fmi2Status::Ok
    }

    pub fn terminate(&mut self) -> Fmi2Status {
        self.state = State::Terminated;
        Fmi2Status::Ok
    }

    /// Back to the just-instantiated state: time 0, start values. Logging settings are kept.
    pub fn reset(&mut self) -> Fmi2Status {
        self.model = default_model();
        self.outputs = self.model.outputs();
        self.outputs_stale = false;
        self.stop_on_wheel_lift = false;
        self.lifted = self.outputs.wheel_lift;
        self.warned_extrapolated = false;
        self.warned = WarnOnce::default();
        self.terminate_requested = false;
        self.me = MeCache::of(&self.model);
        self.state = State::Instantiated;
        Fmi2Status::Ok
    }

    // ---- values ---------------------------------------------------------------------------------

    /// The row of `vr` if it exists and is served by `family` ("Real", "Integer", "Boolean", "String").
    fn row(&self, fname: &str, family: &str, vr: u32) -> Result<&'static Variable, Fmi2Status> {
        let Some(v) = variable(vr) else {
            return Err(self.error(format_args!(
                "{fname}: value reference = {vr} is invalid: must be < {} (unknown variable)",
                VARIABLES.len()
            )));
        };
        let f = v.ty.family();
        // Same literal first (no memcmp on the per-step path), then by content.
        if !(std::ptr::eq(f, family) || f == family) {
            return Err(self.error(format_args!(
                "{fname}: value reference = {vr} ({}) is invalid: the variable is a {}, use fmi2Get/Set{}",
                v.name,
                v.ty.element(),
                v.ty.family()
            )));
        }
        Ok(v)
    }

    /// Whether `v` may be set now (FMI 2.0 sections 3.2.3 and 4.2.4: inputs always; parameters before
    /// the end of initialization; tunable parameters also in step mode and event mode, not in
    /// continuous-time mode; outputs and derivatives never).
    fn settable(&self, fname: &str, v: &Variable) -> Result<(), Fmi2Status> {
        match (v.causality, v.variability) {
            (Causality::Output | Causality::Local, _) => Err(self.error(format_args!(
                "{fname}: {} is invalid to set: it is {}",
                v.name,
                if v.causality == Causality::Output { "an output" } else { "a state derivative" }
            ))),
            (Causality::Parameter, _) if self.state == State::ContinuousTimeMode => Err(self.error(format_args!(
                "{fname}: {} is invalid to set in state continuousTimeMode: parameters change only in event mode",
                v.name
            ))),
            (Causality::Parameter, Variability::Fixed)
                if !matches!(self.state, State::Instantiated | State::InitializationMode) =>
            {
                Err(self.error(format_args!(
                    "{fname}: {} is invalid to set in state {}: it is a fixed parameter, settable only before fmi2ExitInitializationMode",
                    v.name,
                    self.state.name()
                )))
            }
            _ => Ok(()),
        }
    }

    fn real_value(&self, v: &Variable) -> f64 {
        match v.slot {
            Slot::Param(get, _) => get(self.model.config()),
            Slot::Input(get, _) => get(&self.model.inputs()),
            Slot::Output(i) => self.outputs.value(i),
            Slot::Derivative(i) => self.me.derivatives.map_or(f64::NAN, |d| d[i]),
            _ => f64::NAN,
        }
    }

    /// Recomputes the outputs if an input or parameter changed since they were computed.
    #[inline]
    pub(super) fn refresh_outputs(&mut self) {
        if self.outputs_stale {
            self.outputs = self.model.outputs();
            self.outputs_stale = false;
        }
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Fmi2Status {
        if let Err(s) = self.me_sync("fmi2GetReal") {
            return s;
        }
        self.refresh_outputs();
        for (r, o) in vrs.iter().zip(out.iter_mut()) {
            // Outputs first: what a master reads every step (an output row is always a Real).
            if let Some(Variable {
                slot: Slot::Output(i),
                ..
            }) = variable(*r)
            {
                *o = self.outputs.value(*i);
                continue;
            }
            // A state derivative: the model holds the current states (Model Exchange: synced above).
            if let Some(Variable {
                slot: Slot::Derivative(i),
                ..
            }) = variable(*r)
            {
                *o = self.model.derivative()[*i];
                continue;
            }
            match self.row("fmi2GetReal", "Real", *r) {
                Ok(v) => *o = self.real_value(v),
                Err(s) => return s,
            }
        }
        Fmi2Status::Ok
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Fmi2Status {
        for (r, o) in vrs.iter().zip(out.iter_mut()) {
            let v = match self.row("fmi2GetInteger", "Integer", *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            *o = match v.slot {
                Slot::Mode => self.model.config().mode.code(),
                Slot::PendulumSource => self.model.config().pendulum_source.code(),
                Slot::Liquid => self.model.config().liquid.code(),
                Slot::Tank => super::variables::tank_code(self.model.config().tank_preset),
                _ => 0,
            };
        }
        Fmi2Status::Ok
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> Fmi2Status {
        if let Err(s) = self.me_sync("fmi2GetBoolean") {
            return s;
        }
        self.refresh_outputs();
        for (r, o) in vrs.iter().zip(out.iter_mut()) {
            let v = match self.row("fmi2GetBoolean", "Boolean", *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            *o = match v.slot {
                // Model Exchange: wheel_lift changes only at events (fmi2NewDiscreteStates).
                Slot::BoolOutput(i) if self.model_exchange => {
                    if crate::outputs::OUTPUTS[i].name == "wheel_lift" {
                        self.lifted as i32
                    } else {
                        self.held_valid as i32
                    }
                }
                Slot::BoolOutput(i) => (self.outputs.value(i) != 0.0) as i32,
                Slot::StopOnWheelLift => self.stop_on_wheel_lift as i32,
                _ => 0,
            };
        }
        Fmi2Status::Ok
    }

    /// There are no String variables: any value reference is refused.
    pub fn get_or_set_string(&mut self, fname: &str, vrs: &[u32]) -> Fmi2Status {
        match vrs.first() {
            None => Fmi2Status::Ok,
            Some(r) => match self.row(fname, "String", *r) {
                Ok(_) => Fmi2Status::Ok,
                Err(s) => s,
            },
        }
    }

    pub fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> Fmi2Status {
        const F: &str = "fmi2SetReal";
        // The configuration is copied only when a parameter is set (a master sets inputs every step).
        let mut cfg: Option<ModelConfig> = None;
        let mut inp = self.model.inputs();
        for (r, x) in vrs.iter().zip(vals.iter()) {
            let v = match self.row(F, "Real", *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = self.settable(F, v) {
                return s;
            }
            if !x.is_finite() {
                return self.error(format_args!(
                    "{F}: {}",
                    ParamError::new(v.name, *x, "must be finite")
                ));
            }
            match v.slot {
                Slot::Param(_, set) => set(cfg.get_or_insert_with(|| *self.model.config()), *x),
                Slot::Input(_, set) => set(&mut inp, *x),
                _ => {}
            }
        }
        self.commit(F, cfg, inp, &Assignments { vrs, vals })
    }

    pub fn set_integer(&mut self, vrs: &[u32], vals: &[i32]) -> Fmi2Status {
        const F: &str = "fmi2SetInteger";
        let mut cfg = *self.model.config();
        for (r, x) in vrs.iter().zip(vals.iter()) {
            let v = match self.row(F, "Integer", *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = self.settable(F, v) {
                return s;
            }
            let bad = |t: EnumType, this: &Self| {
                let mut allowed = MsgBuf::new();
                for (i, it) in t.items().enumerate() {
                    let _ = write!(
                        allowed,
                        "{}{} ({})",
                        if i > 0 { ", " } else { "" },
                        it.value,
                        it.name
                    );
                }
                this.error(format_args!(
                    "{F}: {} = {x} is invalid: must be one of {}",
                    v.name,
                    allowed.as_str()
                ))
            };
            match v.slot {
                Slot::Mode => match crate::Mode::from_code(*x) {
                    Some(m) => cfg.mode = m,
                    None => return bad(EnumType::Mode, self),
                },
                Slot::PendulumSource => match crate::PendulumSource::from_code(*x) {
                    Some(s) => cfg.pendulum_source = s,
                    None => return bad(EnumType::PendulumSource, self),
                },
                Slot::Liquid => match crate::LiquidModel::from_code(*x) {
                    Some(l) => cfg.liquid = l,
                    None => return bad(EnumType::Liquid, self),
                },
                Slot::Tank => match super::variables::tank_of_code(*x) {
                    Some(t) => cfg.tank_preset = t,
                    None => return bad(EnumType::Tank, self),
                },
                _ => {}
            }
        }
        let inp = self.model.inputs();
        self.commit(F, Some(cfg), inp, &Assignments { vrs, vals })
    }

    /// fmi2Boolean values: 0 is false, anything else true.
    pub fn set_boolean(&mut self, vrs: &[u32], vals: &[i32]) -> Fmi2Status {
        const F: &str = "fmi2SetBoolean";
        let mut stop = self.stop_on_wheel_lift;
        for (r, x) in vrs.iter().zip(vals.iter()) {
            let v = match self.row(F, "Boolean", *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = self.settable(F, v) {
                return s;
            }
            if let Slot::StopOnWheelLift = v.slot {
                stop = *x != 0;
            }
        }
        self.stop_on_wheel_lift = stop;
        Fmi2Status::Ok
    }

    /// Validates and applies a new configuration and inputs at once; nothing changes on error.
    fn commit(
        &mut self,
        fname: &str,
        cfg: Option<ModelConfig>,
        inp: Inputs,
        what: &dyn fmt::Display,
    ) -> Fmi2Status {
        if let Some(cfg) = &cfg {
            if let Err(e) = cfg.validate() {
                return self.error(format_args!("{fname}: {e}"));
            }
        }
        if let Err(e) = inp.validate() {
            return self.error(format_args!("{fname}: {e}"));
        }
        // The core refuses a change that would make an output non-finite and keeps its state, so
        // this face only forwards and names the call and the value in the message.
        let config_changed = cfg.is_some();
        let result = match cfg {
            // Inputs only (every communication step of a master): `set_inputs` changes nothing on
            // error, so no copy of the model is needed.
            None => self.model.set_inputs(inp),
            Some(cfg) => {
                let mut m = self.model.clone();
                let r = m.set_config(cfg).and_then(|()| m.set_inputs(inp));
                if r.is_ok() {
                    self.model = m;
                }
                r
            }
        };
        match result {
            Ok(()) => {
                let status = self.after_change(fname);
                self.warn_limits(fname, config_changed);
                if config_changed && self.warned_config {
                    self.warned_config = false;
                    return worst(status, Fmi2Status::Warning);
                }
                status
            }
            Err(e @ crate::Error::NonFiniteOutput { .. }) => {
                self.error(format_args!("{fname}: {what}: {e}"))
            }
            Err(e) => self.error(format_args!("{fname}: {e}")),
        }
    }

    /// Marks the outputs for recomputation and warns once when the pendulum fit is extrapolated.
    fn after_change(&mut self, fname: &str) -> Fmi2Status {
        self.outputs_stale = true;
        self.me.invalidate();
        self.warn_extrapolated(fname)
    }

    /// Warns once per limit of docs/limits.md that the configuration (when it changed) or the inputs
    /// break. A configuration warning makes the call return fmi2Warning (`warned_config`); an input
    /// warning is logged only (a host's signal passing a limit is not a failed call: the output
    /// `valid` and the log tell it).
    fn warn_limits(&mut self, fname: &str, config_changed: bool) {
        if config_changed {
            for b in self.model.config().warnings() {
                if self.warned.first(b.limit) {
                    self.warned_config = true;
                    self.log(
                        Fmi2Status::Warning,
                        &[CAT_WARNING],
                        format_args!("{fname}: {b}"),
                    );
                }
            }
        }
        let u = self.model.inputs();
        if let Some(b) = self.model.config().input_warning(u.steer, u.a_y) {
            if self.warned.first(b.limit) {
                self.log(
                    Fmi2Status::Warning,
                    &[CAT_WARNING],
                    format_args!("{fname}: {b}"),
                );
            }
        }
    }

    /// Warns once when the pendulum fit is extrapolated.
    fn warn_extrapolated(&mut self, fname: &str) -> Fmi2Status {
        let p = self.model.pendulum();
        if p.extrapolated && !self.warned_extrapolated {
            self.warned_extrapolated = true;
            self.log(
                Fmi2Status::Warning,
                &[CAT_WARNING],
                format_args!(
                    "{fname}: fill = {} (fill height {:.3}) with a/b = {:.3} lies outside the fitted box of eq (39) \
                     (fill height {}-{}, a/b {}-{}): the pendulum parameters are extrapolated",
                    self.model.inputs().fill,
                    p.level.height_fraction,
                    p.section.aspect_ratio(),
                    FIT_FILL_RANGE.0,
                    FIT_FILL_RANGE.1,
                    FIT_ASPECT_RANGE.0,
                    FIT_ASPECT_RANGE.1
                ),
            );
            return Fmi2Status::Warning;
        }
        Fmi2Status::Ok
    }

    // ---- stepping -------------------------------------------------------------------------------

    pub fn do_step(&mut self, t: f64, h: f64) -> Fmi2Status {
        const F: &str = "fmi2DoStep";
        let now = self.model.time();
        if !(h.is_finite() && h > 0.0) {
            return self.error(format_args!(
                "{F}: communicationStepSize = {h} is invalid: must be finite and > 0"
            ));
        }
        if !(t.is_finite() && (t - now).abs() <= TIME_TOLERANCE * now.abs().max(1.0)) {
            return self.error(format_args!(
                "{F}: currentCommunicationPoint = {t} is invalid: must equal the current time {now} s (within {TIME_TOLERANCE:e} relative)"
            ));
        }
        match self.model.step(h) {
            Ok(_) => {}
            Err(e @ crate::Error::NonFiniteOutput { .. }) => {
                return self.error(format_args!(
                    "{F}: step from t = {now} s with h = {h} s failed (the state overflows): {e}"
                ));
            }
            Err(e) => {
                return self.error(format_args!(
                    "{F}: step from t = {now} s with h = {h} s failed: {e}"
                ))
            }
        }
        self.outputs = self.model.outputs();
        self.outputs_stale = false;
        let mut status = Fmi2Status::Ok;
        let lift = self.outputs.wheel_lift;
        if lift && !self.lifted {
            self.log(
                Fmi2Status::Warning,
                &[CAT_EVENTS, CAT_WARNING],
                format_args!(
                    "{F}: wheel lift at t = {} s: load_transfer_ratio = {} (abs >= 1)",
                    self.model.time(),
                    self.outputs.load_transfer_ratio
                ),
            );
            status = worst(status, Fmi2Status::Warning);
        }
        self.lifted = lift;
        if let Some(b) = self.outputs.invalid {
            if self.warned.first(b.limit) {
                self.log(
                    Fmi2Status::Warning,
                    &[CAT_WARNING],
                    format_args!(
                        "{F}: t = {} s: the model leaves its range of validity (output valid = false): {b}; \
                         results from here on are not physical",
                        self.model.time()
                    ),
                );
            }
        }
        if lift && self.stop_on_wheel_lift {
            self.terminate_requested = true;
            self.state = State::StepFailed;
            self.log(
                Fmi2Status::Discard,
                &[CAT_EVENTS, CAT_WARNING],
                format_args!(
                    "{F}: stop_on_wheel_lift = true: a wheel lifted at t = {} s (load_transfer_ratio = {}): \
                     the simulation ends here (this step returns fmi2Discard and fmi2Terminated is true; \
                     the results stop at t = {} s)",
                    self.model.time(),
                    self.outputs.load_transfer_ratio,
                    self.model.time()
                ),
            );
            status = worst(status, Fmi2Status::Discard);
        }
        status
    }

    /// fmi2GetRealStatus etc. for a kind this FMU does not provide.
    pub fn status_unavailable(&self, fname: &str, kind: i32) -> Fmi2Status {
        self.log(
            Fmi2Status::Discard,
            &[CAT_WARNING],
            format_args!(
                "{fname}: status kind = {kind} is not available: fmi2DoStep never returns fmi2Pending \
                 (fmi2LastSuccessfulTime is a Real, fmi2Terminated a Boolean status)"
            ),
        );
        Fmi2Status::Discard
    }

    pub fn last_successful_time(&self) -> f64 {
        self.model.time()
    }

    pub fn terminate_requested(&self) -> bool {
        self.terminate_requested
    }

    // ---- FMU states -----------------------------------------------------------------------------

    pub fn save(&self) -> Saved {
        let mut model = self.model.snapshot();
        if self.model_exchange {
            // The host's time and states, even when nothing was computed from them yet.
            model.time = self.me.time;
            model.x.copy_from_slice(self.me.x.as_slice());
        }
        Saved {
            state: self.state,
            config: *self.model.config(),
            model,
            stop_on_wheel_lift: self.stop_on_wheel_lift,
            lifted: self.lifted,
            warned_extrapolated: self.warned_extrapolated,
            terminate_requested: self.terminate_requested,
        }
    }

    /// The model a saved state describes, built from scratch (so that restoring does not depend on
    /// what the instance did before).
    fn model_of(s: &Saved) -> Result<Model, crate::Error> {
        let mut m = Model::with_inputs(s.config, s.model.inputs)?;
        m.set_state(&s.model)?;
        Ok(m)
    }

    /// Restores a saved state exactly; nothing changes on error.
    /// Refuses a saved state of the other interface (eventMode in a Co-Simulation instance, ...).
    fn same_interface(&self, fname: &str, s: &Saved) -> Result<(), Fmi2Status> {
        match s.state.model_exchange() {
            Some(me) if me != self.model_exchange => Err(self.error(format_args!(
                "{fname}: the FMU state is in state {} of {}, but this instance was instantiated as {}",
                s.state.name(),
                if me { "Model Exchange" } else { "Co-Simulation" },
                if self.model_exchange { "fmi2ModelExchange" } else { "fmi2CoSimulation" }
            ))),
            _ => Ok(()),
        }
    }

    pub fn restore(&mut self, fname: &str, s: &Saved) -> Fmi2Status {
        if let Err(st) = self.same_interface(fname, s) {
            return st;
        }
        let m = match Self::model_of(s) {
            Ok(m) => m,
            Err(e) => return self.error(format_args!("{fname}: {e}")),
        };
        self.model = m;
        self.outputs = self.model.outputs();
        self.outputs_stale = false;
        self.stop_on_wheel_lift = s.stop_on_wheel_lift;
        self.lifted = s.lifted;
        self.warned_extrapolated = s.warned_extrapolated;
        self.terminate_requested = s.terminate_requested;
        self.me = MeCache::of(&self.model);
        self.state = s.state;
        Fmi2Status::Ok
    }

    pub fn serialize(&self, s: &Saved, out: &mut [u8; serialize::LEN]) {
        serialize::encode(s, self.fingerprint, out)
    }

    pub fn deserialize(&self, bytes: &[u8]) -> Result<Saved, Fmi2Status> {
        const F: &str = "fmi2DeSerializeFMUstate";
        let s = serialize::decode(bytes, self.fingerprint)
            .map_err(|e| self.error(format_args!("{F}: {e}")))?;
        self.same_interface(F, &s)?;
        // A step-size proposal the integrator would refuse at once (it needs h > 1e-14 max(1, |t|))
        // would leave an instance that can never step again.
        let (h, floor) = (s.model.h_next, 1e-14 * s.model.time.abs().max(1.0));
        if h != 0.0 && h.is_finite() && h <= floor {
            return Err(self.error(format_args!("{F}: serialized state solver.h_next = {h:e} is invalid: must be 0 or > {floor:e} s (1e-14 max(1, |time|))")));
        }
        match Self::model_of(&s) {
            Ok(_) => Ok(s),
            Err(e @ crate::Error::NonFiniteOutput { .. }) => {
                Err(self.error(format_args!("{F}: serialized state: {e}")))
            }
            Err(e) => Err(self.error(format_args!(
                "{F}: serialized state holds an invalid value: {e}"
            ))),
        }
    }

    pub fn outputs(&mut self) -> &Outputs {
        let _ = self.me_sync("outputs");
        self.refresh_outputs();
        &self.outputs
    }
}
