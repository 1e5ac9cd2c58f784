//! Model Exchange (FMI 2.0 chapter 3): the host integrates the equations of motion of
//! docs/model.md section 5 itself. It sets the time and the six continuous states of
//! [`super::structure`], reads their derivatives (the core's right-hand side, nothing else) and the
//! two event indicators 1 - LTR and 1 + LTR, whose zeros are the wheel lift of docs/model.md
//! section 5 (abs(LTR) = 1). `wheel_lift` changes only at events (fmi2NewDiscreteStates); with
//! `stop_on_wheel_lift` that event asks the host to terminate. The allowed calls are those of the
//! one table in [`super::states`].

#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)]

use super::api::{call, slice, slice_mut};
use super::instance::{Instance, CAT_EVENTS};
use super::states::{Call, State as FmiState};
use super::structure::{N_EVENT_INDICATORS, N_STATES};
use super::types::*;
use crate::vehicle::{Model, ModelState, State};

/// The host's time and continuous states, and what was computed from them.
#[derive(Debug, Clone, Copy)]
pub struct MeCache {
    pub time: f64,
    pub x: State,
    /// The core model holds `time` and `x` (its outputs and first stage belong to them).
    pub synced: bool,
    /// dx/dt at `x` with the current inputs and parameters, once computed.
    pub derivatives: Option<State>,
}

impl MeCache {
    /// The time and state of `model`.
    pub fn of(model: &Model) -> Self {
        Self {
            time: model.time(),
            x: *model.state(),
            synced: true,
            derivatives: None,
        }
    }

    /// After a change of inputs or parameters: the derivatives must be computed again.
    pub fn invalidate(&mut self) {
        self.derivatives = None;
    }
}

impl Instance {
    /// Model Exchange: brings the core model to the host's time and states (once per change), so
    /// that outputs and event indicators belong to them. Co-Simulation: nothing to do.
    pub(super) fn me_sync(&mut self, fname: &str) -> Result<(), Fmi2Status> {
        if !self.model_exchange || self.me.synced {
            return Ok(());
        }
        let mut x = [0.0; N_STATES];
        x.copy_from_slice(self.me.x.as_slice());
        let s = ModelState {
            time: self.me.time,
            x,
            h_next: 0.0,
            inputs: self.model.inputs(),
        };
        if let Err(e) = self.model.set_state(&s) {
            return Err(self.error(format_args!(
                "{fname}: at t = {} s with the continuous states {x:?}: {e}",
                s.time
            )));
        }
        self.outputs = self.model.outputs();
        self.outputs_stale = false;
        self.me.synced = true;
        self.me.derivatives = Some(self.model.derivative());
        Ok(())
    }

    fn check_n(&self, fname: &str, what: &str, n: usize, want: usize) -> Result<(), Fmi2Status> {
        if n == want {
            Ok(())
        } else {
            Err(self.error(format_args!(
                "{fname}: {what} = {n} is invalid: must be {want}"
            )))
        }
    }

    pub fn set_time(&mut self, t: f64) -> Fmi2Status {
        if !t.is_finite() {
            return self.error(format_args!(
                "fmi2SetTime: time = {t} is invalid: must be finite"
            ));
        }
        // The equations are autonomous: the time changes neither outputs nor derivatives.
        self.me.time = t;
        if self.me.synced {
            self.me.synced = self.model.time() == t;
        }
        Fmi2Status::Ok
    }

    #[inline]
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Fmi2Status {
        const F: &str = "fmi2SetContinuousStates";
        if let Err(s) = self.check_n(F, "nx", x.len(), N_STATES) {
            return s;
        }
        if let Some((i, v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return self.error(format_args!(
                "{F}: x[{i}] ({}) = {v} is invalid: must be finite",
                crate::vehicle::STATE_NAMES[i]
            ));
        }
        self.me.x = State::from_column_slice(x);
        self.me.synced = false;
        self.me.derivatives = None;
        Fmi2Status::Ok
    }

    /// dx/dt at the host's states: one evaluation of the core's right-hand side per new state
    /// (the states a mode does not have are zero for it and get derivative 0).
    #[inline]
    pub fn get_derivatives(&mut self, out: &mut [f64]) -> Fmi2Status {
        const F: &str = "fmi2GetDerivatives";
        if let Err(s) = self.check_n(F, "nx", out.len(), N_STATES) {
            return s;
        }
        let d = match self.me.derivatives {
            Some(d) => d,
            None => {
                let d = if self.me.synced {
                    self.model.derivative()
                } else {
                    let mut x = self.me.x;
                    self.model.restrict(&mut x);
                    self.model.rhs(&x)
                };
                if let Some((i, v)) = d.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                    return self.error(format_args!(
                        "{F}: der({}) = {v} at t = {} s: the equations of motion are singular or overflow at these states",
                        crate::vehicle::STATE_NAMES[i],
                        self.me.time
                    ));
                }
                self.me.derivatives = Some(d);
                d
            }
        };
        out.copy_from_slice(d.as_slice());
        Fmi2Status::Ok
    }

    /// [1 - LTR, 1 + LTR]: a zero of either is abs(LTR) = 1, the onset of wheel lift.
    pub fn get_event_indicators(&mut self, out: &mut [f64]) -> Fmi2Status {
        const F: &str = "fmi2GetEventIndicators";
        if let Err(s) = self.check_n(F, "ni", out.len(), N_EVENT_INDICATORS) {
            return s;
        }
        if let Err(s) = self.me_sync(F) {
            return s;
        }
        self.refresh_outputs();
        let ltr = self.outputs.load_transfer_ratio;
        out.copy_from_slice(&[1.0 - ltr, 1.0 + ltr]);
        Fmi2Status::Ok
    }

    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> Fmi2Status {
        if let Err(s) = self.check_n("fmi2GetContinuousStates", "nx", out.len(), N_STATES) {
            return s;
        }
        out.copy_from_slice(self.me.x.as_slice());
        Fmi2Status::Ok
    }

    /// Angles and rates of a rolling, sloshing truck are of order 0.1 to 1 (rad, rad/s).
    pub fn get_nominals(&mut self, out: &mut [f64]) -> Fmi2Status {
        if let Err(s) = self.check_n(
            "fmi2GetNominalsOfContinuousStates",
            "nx",
            out.len(),
            N_STATES,
        ) {
            return s;
        }
        out.fill(1.0);
        Fmi2Status::Ok
    }

    /// The event iteration: `wheel_lift` takes the value abs(LTR) >= 1 of the current states; a lift
    /// with `stop_on_wheel_lift` asks the host to terminate. No discrete state needs another
    /// iteration and no time event is scheduled.
    pub fn new_discrete_states(&mut self, info: &mut Fmi2EventInfo) -> Fmi2Status {
        const F: &str = "fmi2NewDiscreteStates";
        if let Err(s) = self.me_sync(F) {
            return s;
        }
        self.refresh_outputs();
        let lift = self.outputs.wheel_lift;
        if lift != self.lifted {
            self.log(
                Fmi2Status::Ok,
                &[CAT_EVENTS],
                format_args!(
                    "{F}: wheel_lift = {lift} at t = {} s: load_transfer_ratio = {}",
                    self.me.time, self.outputs.load_transfer_ratio
                ),
            );
        }
        self.lifted = lift;
        // Model Exchange: `valid` is a discrete output too, so it changes only here.
        self.held_valid = self.outputs.valid;
        if lift && self.stop_on_wheel_lift && !self.terminate_requested {
            self.terminate_requested = true;
            self.log(
                Fmi2Status::Ok,
                &[CAT_EVENTS],
                format_args!(
                    "{F}: stop_on_wheel_lift: terminateSimulation at t = {} s",
                    self.me.time
                ),
            );
        }
        *info = Fmi2EventInfo {
            new_discrete_states_needed: FMI2_FALSE,
            terminate_simulation: self.terminate_requested as Fmi2Boolean,
            nominals_of_continuous_states_changed: FMI2_FALSE,
            values_of_continuous_states_changed: FMI2_FALSE,
            next_event_time_defined: FMI2_FALSE,
            next_event_time: 0.0,
        };
        Fmi2Status::Ok
    }
}

fn null_arg(inst: &Instance, fname: &str, arg: &str) -> Fmi2Status {
    inst.error(format_args!(
        "{fname}: {arg} = NULL is invalid: must point to the values"
    ))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: Fmi2Component) -> Fmi2Status {
    call(c, Call::EnterEventMode, |inst| {
        inst.state = FmiState::EventMode;
        Fmi2Status::Ok
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: Fmi2Component,
    event_info: *mut Fmi2EventInfo,
) -> Fmi2Status {
    call(c, Call::NewDiscreteStates, |inst| {
        if event_info.is_null() {
            return null_arg(inst, "fmi2NewDiscreteStates", "fmi2eventInfo");
        }
        inst.new_discrete_states(&mut *event_info)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Fmi2Component) -> Fmi2Status {
    call(c, Call::EnterContinuousTimeMode, |inst| {
        inst.state = FmiState::ContinuousTimeMode;
        Fmi2Status::Ok
    })
}

/// No step events: never asks for event mode; terminateSimulation once a stop was requested.
#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: Fmi2Component,
    _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
    enter_event_mode: *mut Fmi2Boolean,
    terminate_simulation: *mut Fmi2Boolean,
) -> Fmi2Status {
    call(c, Call::CompletedIntegratorStep, |inst| {
        const F: &str = "fmi2CompletedIntegratorStep";
        if enter_event_mode.is_null() {
            return null_arg(inst, F, "enterEventMode");
        }
        if terminate_simulation.is_null() {
            return null_arg(inst, F, "terminateSimulation");
        }
        *enter_event_mode = FMI2_FALSE;
        *terminate_simulation = inst.terminate_requested as Fmi2Boolean;
        Fmi2Status::Ok
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: Fmi2Component, time: Fmi2Real) -> Fmi2Status {
    call(c, Call::SetTime, |inst| inst.set_time(time))
}

/// The four functions that pass a vector of states, derivatives or indicators.
macro_rules! vector {
    ($fn:ident, $call:ident, $method:ident, $arg:literal, $p:ident : *const) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fn(
            c: Fmi2Component,
            $p: *const Fmi2Real,
            n: usize,
        ) -> Fmi2Status {
            call(c, Call::$call, |inst| match slice($p, n) {
                Some(v) => inst.$method(v),
                None => null_arg(inst, stringify!($fn), $arg),
            })
        }
    };
    ($fn:ident, $call:ident, $method:ident, $arg:literal, $p:ident : *mut) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fn(c: Fmi2Component, $p: *mut Fmi2Real, n: usize) -> Fmi2Status {
            call(c, Call::$call, |inst| match slice_mut($p, n) {
                Some(v) => inst.$method(v),
                None => null_arg(inst, stringify!($fn), $arg),
            })
        }
    };
}

vector!(fmi2SetContinuousStates, SetContinuousStates, set_continuous_states, "x", x: *const);
vector!(fmi2GetDerivatives, GetDerivatives, get_derivatives, "derivatives", derivatives: *mut);
vector!(fmi2GetEventIndicators, GetEventIndicators, get_event_indicators, "eventIndicators", event_indicators: *mut);
vector!(fmi2GetContinuousStates, GetContinuousStates, get_continuous_states, "x", x: *mut);
vector!(fmi2GetNominalsOfContinuousStates, GetNominalsOfContinuousStates, get_nominals, "x_nominal", x_nominal: *mut);
