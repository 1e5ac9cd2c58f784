//! One FMI 3.0 instance: the model core plus the FMI bookkeeping (state, logging, flags). Every
//! method returns the status of the call; the exported functions in `api` wrap them (state table,
//! one escalation rule, `catch_unwind`). The rules for values are those of the FMI 2.0 face: a bad
//! value is refused with fmi3Error and a message naming the variable, the value and the limit, and
//! nothing changes. Nothing here allocates on the success path of `do_step`.

use std::ffi::{c_char, CString};
use std::fmt::{self, Write};

use super::states::State;
use super::types::{worst, Fmi3InstanceEnvironment, Fmi3LogMessageCallback, Fmi3Status};
use super::xml::TIME_VR;
use crate::fmu::serialize::{self, Saved as SavedOf};
use crate::fmu::variables::{
    variable, Causality, EnumType, Slot, Type, Variability, Variable, LOG_CATEGORIES, VARIABLES,
};
use crate::params::{ModelConfig, ParamError};
use crate::pendulum::{FIT_ASPECT_RANGE, FIT_FILL_RANGE};
use crate::vehicle::{Inputs, Model, Outputs};

/// An FMU state of this face.
pub type Saved = SavedOf<State>;

/// Index of a log category in `variables::LOG_CATEGORIES`.
pub const CAT_ERROR: usize = 0;
pub const CAT_WARNING: usize = 1;
pub const CAT_EVENTS: usize = 2;
const CATEGORY_CSTR: [&[u8]; 3] = [b"logStatusError\0", b"logStatusWarning\0", b"logEvents\0"];

/// Tag of a live instance (guards against foreign or freed instance pointers, best effort).
pub const INSTANCE_TAG: u64 = 0x544b_534c_4933_5354;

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

/// The host's logger and its environment, as given to fmi3Instantiate*.
#[derive(Clone, Copy)]
pub struct Logger {
    pub callback: Option<Fmi3LogMessageCallback>,
    pub environment: Fmi3InstanceEnvironment,
}

impl Logger {
    /// Calls the host's logger with the formatted text.
    pub fn emit(&self, status: Fmi3Status, cat: usize, args: fmt::Arguments) {
        let Some(log) = self.callback else { return };
        let mut m = MsgBuf::new();
        let _ = m.write_fmt(args);
        let cat = CATEGORY_CSTR[cat].as_ptr() as *const c_char;
        // SAFETY: the host gave this callback in fmi3Instantiate*; both strings are NUL-terminated
        // and live for the call.
        unsafe { log(self.environment, status, cat, m.as_ptr()) }
    }
}

/// "name = value, ..." of the values an fmi3Set* call assigns, formatted only when an error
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

/// The fmi3Get/Set function family that serves a row of the table (FMI 3.0: Real is Float64,
/// Enumeration is Int64).
pub const fn family(ty: Type) -> &'static str {
    match ty {
        Type::Real => "Float64",
        Type::Integer => "Int32",
        Type::Enumeration(_) => "Int64",
        Type::Boolean => "Boolean",
    }
}

/// An instance of the FMU.
pub struct Instance {
    pub tag: u64,
    /// Kept for the host's inspection (FMI 3.0 messages carry no instance name).
    pub name: CString,
    logger: Logger,
    logging_on: bool,
    categories: [bool; 3],
    pub state: State,
    model: Model,
    /// The outputs at the model's time, state and inputs; recomputed lazily after a change of
    /// inputs or parameters (`outputs_stale`), eagerly after a step (wheel-lift events need them).
    outputs: Outputs,
    outputs_stale: bool,
    stop_on_wheel_lift: bool,
    lifted: bool,
    warned_extrapolated: bool,
    terminate_requested: bool,
    /// FNV-1a 128 of the instantiation token: stamps serialized states.
    fingerprint: u128,
}

fn default_model() -> Model {
    Model::with_inputs(ModelConfig::default(), Inputs::default())
        .expect("the core's defaults are valid")
}

impl Instance {
    pub fn new(name: CString, logger: Logger, logging_on: bool, token: &str) -> Self {
        let model = default_model();
        let outputs = model.outputs();
        let lifted = outputs.wheel_lift;
        Self {
            tag: INSTANCE_TAG,
            name,
            logger,
            logging_on,
            categories: [true; 3],
            state: State::Instantiated,
            model,
            outputs,
            outputs_stale: false,
            stop_on_wheel_lift: false,
            lifted,
            warned_extrapolated: false,
            terminate_requested: false,
            fingerprint: crate::fmu::xml::fnv1a_128(token.as_bytes()),
        }
    }

    pub fn model(&self) -> &Model {
        &self.model
    }

    fn enabled(&self, cat: usize) -> bool {
        self.logging_on && self.categories[cat]
    }

    /// Logs through the host. Errors and fatal errors always; other messages when debug logging is
    /// on for one of `cats`.
    pub fn log(&self, status: Fmi3Status, cats: &[usize], args: fmt::Arguments) {
        let always = status >= Fmi3Status::Error;
        let cat = if always {
            cats.first()
        } else {
            cats.iter().find(|c| self.enabled(**c))
        };
        if let Some(&cat) = cat {
            self.logger.emit(status, cat, args);
        }
    }

    /// Logs an error and returns fmi3Error.
    pub fn error(&self, args: fmt::Arguments) -> Fmi3Status {
        self.log(Fmi3Status::Error, &[CAT_ERROR], args);
        Fmi3Status::Error
    }

    // ---- logging control ------------------------------------------------------------------------

    /// The index of a log category name, or fmi3Error naming it.
    pub fn category_index(&self, name: &[u8]) -> Result<usize, Fmi3Status> {
        match LOG_CATEGORIES.iter().position(|(n, _)| n.as_bytes() == name) {
            Some(i) => Ok(i),
            None => Err(self.error(format_args!(
                "fmi3SetDebugLogging: category = \"{}\" is invalid: must be one of logStatusError, logStatusWarning, logEvents",
                String::from_utf8_lossy(name)
            ))),
        }
    }

    /// Switches debug logging; `categories` None means all of them (FMI 3.0: nCategories = 0).
    pub fn set_debug_logging(&mut self, on: bool, categories: Option<[bool; 3]>) -> Fmi3Status {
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
        Fmi3Status::Ok
    }

    // ---- life cycle -----------------------------------------------------------------------------

    /// fmi3EnterInitializationMode: the experiment's settings (FMI 2.0's fmi2SetupExperiment).
    pub fn enter_initialization_mode(
        &mut self,
        tol: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Fmi3Status {
        const F: &str = "fmi3EnterInitializationMode";
        if !start.is_finite() {
            return self.error(format_args!(
                "{F}: startTime = {start} is invalid: must be finite"
            ));
        }
        if let Some(tol) = tol {
            if !(tol.is_finite() && tol > 0.0) {
                return self.error(format_args!("{F}: tolerance = {tol} is invalid: must be finite and > 0 (or toleranceDefined = fmi3False)"));
            }
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return self.error(format_args!(
                    "{F}: stopTime = {stop} is invalid: must be finite and >= startTime = {start}"
                ));
            }
        }
        let mut s = self.model.snapshot();
        s.time = start;
        let mut m = self.model.clone();
        if let Err(e) = m.set_state(&s) {
            return self.error(format_args!("{F}: {e}"));
        }
        self.model = m;
        if let Some(t) = tol {
            self.log(
                Fmi3Status::Ok,
                &[CAT_EVENTS],
                format_args!(
                    "{F}: tolerance = {t} ignored: the internal solver uses solver.tolerance = {}",
                    self.model.config().solver.tolerance
                ),
            );
        }
        self.state = State::InitializationMode;
        Fmi3Status::Ok
    }

    /// fmi3ExitInitializationMode: Co-Simulation without Event Mode goes straight to Step Mode.
    pub fn exit_initialization_mode(&mut self) -> Fmi3Status {
        self.state = State::StepMode;
        Fmi3Status::Ok
    }

    pub fn terminate(&mut self) -> Fmi3Status {
        self.state = State::Terminated;
        Fmi3Status::Ok
    }

    /// Back to the just-instantiated state: time 0, start values. Logging settings are kept.
    pub fn reset(&mut self) -> Fmi3Status {
        self.model = default_model();
        self.outputs = self.model.outputs();
        self.outputs_stale = false;
        self.stop_on_wheel_lift = false;
        self.lifted = self.outputs.wheel_lift;
        self.warned_extrapolated = false;
        self.terminate_requested = false;
        self.state = State::Instantiated;
        Fmi3Status::Ok
    }

    // ---- values ---------------------------------------------------------------------------------

    /// The row of `vr` if it exists and is served by `fam` ("Float64", "Int64", "Boolean", ...).
    fn row(&self, fname: &str, fam: &str, vr: u32) -> Result<&'static Variable, Fmi3Status> {
        if vr == TIME_VR {
            return Err(self.error(format_args!("{fname}: value reference = {vr} (time) is invalid: the variable is a Float64, use fmi3GetFloat64")));
        }
        let Some(v) = variable(vr) else {
            return Err(
                self.error(format_args!("{fname}: value reference = {vr} is invalid: must be < {} or {TIME_VR} (time) (unknown variable)", VARIABLES.len()))
            );
        };
        let f = family(v.ty);
        if !(std::ptr::eq(f, fam) || f == fam) {
            let element = match v.ty {
                Type::Real => "Float64",
                Type::Integer => "Int32",
                t => t.element(),
            };
            return Err(self.error(format_args!("{fname}: value reference = {vr} ({}) is invalid: the variable is a {element}, use fmi3Get/Set{f}", v.name)));
        }
        Ok(v)
    }

    /// FMI 3.0 passes the number of values separately: for scalars it must equal the number of
    /// value references.
    pub fn check_counts(&self, fname: &str, nvr: usize, nvalues: usize) -> Result<(), Fmi3Status> {
        if nvr == nvalues {
            Ok(())
        } else {
            Err(self.error(format_args!("{fname}: nValues = {nvalues} is invalid: must equal nValueReferences = {nvr} (every variable is a scalar)")))
        }
    }

    /// Whether `v` may be set now (FMI 3.0: inputs in every mode that allows a set; parameters
    /// before the end of initialization; tunable parameters also in Step Mode and Event Mode;
    /// outputs never).
    fn settable(&self, fname: &str, v: &Variable) -> Result<(), Fmi3Status> {
        match (v.causality, v.variability) {
            (Causality::Output, _) => Err(self.error(format_args!("{fname}: {} is invalid to set: it is an output", v.name))),
            (Causality::Parameter, Variability::Fixed) if !matches!(self.state, State::Instantiated | State::InitializationMode) => {
                Err(self.error(format_args!(
                    "{fname}: {} is invalid to set in {}: it is a fixed parameter, settable only before fmi3ExitInitializationMode",
                    v.name,
                    self.state.name()
                )))
            }
            (Causality::Parameter, Variability::Tunable) if self.state == State::ContinuousTimeMode => Err(self.error(format_args!(
                "{fname}: {} is invalid to set in {}: it is a tunable parameter, settable in Event Mode",
                v.name,
                self.state.name()
            ))),
            _ => Ok(()),
        }
    }

    fn real_value(&self, v: &Variable) -> f64 {
        match v.slot {
            Slot::Param(get, _) => get(self.model.config()),
            Slot::Input(get, _) => get(&self.model.inputs()),
            Slot::Output(i) => self.outputs.value(i),
            // der(x) of the continuous states at the current state and inputs.
            Slot::Derivative(i) => self.model.rhs(self.model.state())[i],
            _ => f64::NAN,
        }
    }

    /// Recomputes the outputs if an input or parameter changed since they were computed.
    #[inline]
    fn refresh_outputs(&mut self) {
        if self.outputs_stale {
            self.outputs = self.model.outputs();
            self.outputs_stale = false;
        }
    }

    pub fn get_float64(&mut self, vrs: &[u32], out: &mut [f64]) -> Fmi3Status {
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
            if *r == TIME_VR {
                *o = self.model.time();
                continue;
            }
            match self.row("fmi3GetFloat64", "Float64", *r) {
                Ok(v) => *o = self.real_value(v),
                Err(s) => return s,
            }
        }
        Fmi3Status::Ok
    }

    pub fn get_int64(&mut self, vrs: &[u32], out: &mut [i64]) -> Fmi3Status {
        for (r, o) in vrs.iter().zip(out.iter_mut()) {
            let v = match self.row("fmi3GetInt64", "Int64", *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            *o = match v.slot {
                Slot::Mode => self.model.config().mode.code() as i64,
                Slot::PendulumSource => self.model.config().pendulum_source.code() as i64,
                Slot::Liquid => self.model.config().liquid.code() as i64,
                Slot::Tank => {
                    crate::fmu::variables::tank_code(self.model.config().tank_preset) as i64
                }
                _ => 0,
            };
        }
        Fmi3Status::Ok
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [u8]) -> Fmi3Status {
        self.refresh_outputs();
        for (r, o) in vrs.iter().zip(out.iter_mut()) {
            let v = match self.row("fmi3GetBoolean", "Boolean", *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            *o = match v.slot {
                Slot::BoolOutput(i) => (self.outputs.value(i) != 0.0) as u8,
                Slot::StopOnWheelLift => self.stop_on_wheel_lift as u8,
                _ => 0,
            };
        }
        Fmi3Status::Ok
    }

    /// A type family without variables (Float32, Int8..UInt64 but Int64, String, Binary): any value
    /// reference is refused with the row's own family named.
    pub fn no_variables(&mut self, fname: &str, fam: &str, vrs: &[u32]) -> Fmi3Status {
        match vrs.first() {
            None => Fmi3Status::Ok,
            Some(r) => match self.row(fname, fam, *r) {
                Ok(_) => Fmi3Status::Ok,
                Err(s) => s,
            },
        }
    }

    pub fn set_float64(&mut self, vrs: &[u32], vals: &[f64]) -> Fmi3Status {
        const F: &str = "fmi3SetFloat64";
        // The configuration is copied only when a parameter is set (a master sets inputs every step).
        let mut cfg: Option<ModelConfig> = None;
        let mut inp = self.model.inputs();
        for (r, x) in vrs.iter().zip(vals.iter()) {
            if *r == TIME_VR {
                return self.error(format_args!("{F}: time is invalid to set: it is the independent variable (advanced by fmi3DoStep)"));
            }
            let v = match self.row(F, "Float64", *r) {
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

    pub fn set_int64(&mut self, vrs: &[u32], vals: &[i64]) -> Fmi3Status {
        const F: &str = "fmi3SetInt64";
        let mut cfg = *self.model.config();
        for (r, x) in vrs.iter().zip(vals.iter()) {
            let v = match self.row(F, "Int64", *r) {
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
            // A code outside i32 is no item either.
            let code = i32::try_from(*x).unwrap_or(i32::MIN);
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
                Slot::Tank => match crate::fmu::variables::tank_of_code(code) {
                    Some(t) => cfg.tank_preset = t,
                    None => return bad(EnumType::Tank, self),
                },
                _ => {}
            }
        }
        let inp = self.model.inputs();
        self.commit(F, Some(cfg), inp, &Assignments { vrs, vals })
    }

    /// fmi3Boolean values: 0 is false, anything else true.
    pub fn set_boolean(&mut self, vrs: &[u32], vals: &[u8]) -> Fmi3Status {
        const F: &str = "fmi3SetBoolean";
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
        Fmi3Status::Ok
    }

    /// Validates and applies a new configuration and inputs at once; nothing changes on error.
    fn commit(
        &mut self,
        fname: &str,
        cfg: Option<ModelConfig>,
        inp: Inputs,
        what: &dyn fmt::Display,
    ) -> Fmi3Status {
        if let Some(cfg) = &cfg {
            if let Err(e) = cfg.validate() {
                return self.error(format_args!("{fname}: {e}"));
            }
        }
        if let Err(e) = inp.validate() {
            return self.error(format_args!("{fname}: {e}"));
        }
        // The core refuses a change that would make an output non-finite and keeps its state.
        let result = match cfg {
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
                self.outputs_stale = true;
                self.warn_extrapolated(fname)
            }
            Err(e @ crate::Error::NonFiniteOutput { .. }) => {
                self.error(format_args!("{fname}: {what}: {e}"))
            }
            Err(e) => self.error(format_args!("{fname}: {e}")),
        }
    }

    /// Warns once when the pendulum fit is extrapolated.
    fn warn_extrapolated(&mut self, fname: &str) -> Fmi3Status {
        let p = self.model.pendulum();
        if p.extrapolated && !self.warned_extrapolated {
            self.warned_extrapolated = true;
            self.log(
                Fmi3Status::Warning,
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
            return Fmi3Status::Warning;
        }
        Fmi3Status::Ok
    }

    // ---- stepping -------------------------------------------------------------------------------

    /// fmi3DoStep to completion (no early return). Returns the status and whether the FMU asks to
    /// terminate; the state is the last good one on error.
    pub fn do_step(&mut self, t: f64, h: f64) -> (Fmi3Status, bool) {
        const F: &str = "fmi3DoStep";
        let now = self.model.time();
        if !(h.is_finite() && h > 0.0) {
            return (
                self.error(format_args!(
                    "{F}: communicationStepSize = {h} is invalid: must be finite and > 0"
                )),
                false,
            );
        }
        if !(t.is_finite() && (t - now).abs() <= TIME_TOLERANCE * now.abs().max(1.0)) {
            return (
                self.error(format_args!(
                    "{F}: currentCommunicationPoint = {t} is invalid: must equal the current time {now} s (within {TIME_TOLERANCE:e} relative)"
                )),
                false,
            );
        }
        match self.model.step(h) {
            Ok(_) => {}
            Err(e @ crate::Error::NonFiniteOutput { .. }) => {
                return (self.error(format_args!("{F}: step from t = {now} s with h = {h} s failed (the state overflows): {e}")), false);
            }
            Err(e) => {
                return (
                    self.error(format_args!(
                        "{F}: step from t = {now} s with h = {h} s failed: {e}"
                    )),
                    false,
                )
            }
        }
        self.outputs = self.model.outputs();
        self.outputs_stale = false;
        let mut status = Fmi3Status::Ok;
        let lift = self.outputs.wheel_lift;
        if lift && !self.lifted {
            self.log(
                Fmi3Status::Warning,
                &[CAT_EVENTS, CAT_WARNING],
                format_args!(
                    "{F}: wheel lift at t = {} s: load_transfer_ratio = {} (abs >= 1)",
                    self.model.time(),
                    self.outputs.load_transfer_ratio
                ),
            );
            status = worst(status, Fmi3Status::Warning);
        }
        self.lifted = lift;
        if lift && self.stop_on_wheel_lift {
            self.terminate_requested = true;
            self.state = State::StepDiscarded;
            self.log(
                Fmi3Status::Discard,
                &[CAT_EVENTS, CAT_WARNING],
                format_args!(
                    "{F}: stop_on_wheel_lift: stopping at t = {} s (terminateSimulation = true)",
                    self.model.time()
                ),
            );
            status = worst(status, Fmi3Status::Discard);
        }
        (status, self.terminate_requested)
    }

    pub fn last_successful_time(&self) -> f64 {
        self.model.time()
    }

    pub fn terminate_requested(&self) -> bool {
        self.terminate_requested
    }

    // ---- FMU states -----------------------------------------------------------------------------

    pub fn save(&self) -> Saved {
        Saved {
            state: self.state,
            config: *self.model.config(),
            model: self.model.snapshot(),
            stop_on_wheel_lift: self.stop_on_wheel_lift,
            lifted: self.lifted,
            warned_extrapolated: self.warned_extrapolated,
            terminate_requested: self.terminate_requested,
        }
    }

    /// The model a saved state describes, built from scratch.
    fn model_of(s: &Saved) -> Result<Model, crate::Error> {
        let mut m = Model::with_inputs(s.config, s.model.inputs)?;
        m.set_state(&s.model)?;
        Ok(m)
    }

    /// Restores a saved state exactly; nothing changes on error.
    pub fn restore(&mut self, fname: &str, s: &Saved) -> Fmi3Status {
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
        self.state = s.state;
        Fmi3Status::Ok
    }

    pub fn serialize(&self, s: &Saved, out: &mut [u8; serialize::LEN]) {
        serialize::encode(s, self.fingerprint, out)
    }

    pub fn deserialize(&self, bytes: &[u8]) -> Result<Saved, Fmi3Status> {
        const F: &str = "fmi3DeserializeFMUState";
        let s: Saved = serialize::decode(bytes, self.fingerprint)
            .map_err(|e| self.error(format_args!("{F}: {e}")))?;
        // A step-size proposal the integrator would refuse at once would leave an instance that can
        // never step again.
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
        self.refresh_outputs();
        &self.outputs
    }
}
