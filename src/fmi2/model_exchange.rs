//! The exported Model Exchange functions of FMI 2.0 (chapter 3) over the version-neutral
//! `crate::fmu::model_exchange`: the host integrates the equations of motion of docs/model.md
//! section 5 (single unit) or 8.3 (tractor-semitrailer) itself, with the 24 continuous states and
//! the ten event indicators (wheel lift, 1 -+ LTR_i per axle group; the pendulum bound per compartment) of `crate::fmu::structure`. The allowed calls are those of the one table in
//! [`super::states`].

#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)]

use super::api::call;
use super::states::{Call, State as FmiState};
use super::types::*;
use crate::fmu::ffi::{slice, slice_mut};
use crate::fmu::instance::Status;

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: Fmi2Component) -> Fmi2Status {
    call(c, Call::EnterEventMode, |inst| {
        inst.state = FmiState::EventMode;
        Status::Ok
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: Fmi2Component,
    event_info: *mut Fmi2EventInfo,
) -> Fmi2Status {
    call(c, Call::NewDiscreteStates, |inst| {
        const F: &str = "fmi2NewDiscreteStates";
        if event_info.is_null() {
            return inst.null_arg(F, "fmi2eventInfo");
        }
        match inst.update_discrete_states(F) {
            Ok(u) => {
                *event_info = Fmi2EventInfo {
                    new_discrete_states_needed: FMI2_FALSE,
                    terminate_simulation: u.terminate_simulation as Fmi2Boolean,
                    nominals_of_continuous_states_changed: FMI2_FALSE,
                    values_of_continuous_states_changed: FMI2_FALSE,
                    next_event_time_defined: FMI2_FALSE,
                    next_event_time: 0.0,
                };
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Fmi2Component) -> Fmi2Status {
    call(c, Call::EnterContinuousTimeMode, |inst| {
        inst.state = FmiState::ContinuousTimeMode;
        Status::Ok
    })
}

/// Step events where a discrete output without an indicator would change (TankerSlosh: `sliding`
/// with magic_formula tyres; LiquidLoad: `valid`, a pendulum past its bound); terminateSimulation
/// once a stop was requested.
#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: Fmi2Component,
    _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
    enter_event_mode: *mut Fmi2Boolean,
    terminate_simulation: *mut Fmi2Boolean,
) -> Fmi2Status {
    call(c, Call::CompletedIntegratorStep, |inst| {
        inst.completed_integrator_step(
            "fmi2CompletedIntegratorStep",
            enter_event_mode,
            terminate_simulation,
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: Fmi2Component, time: Fmi2Real) -> Fmi2Status {
    call(c, Call::SetTime, |inst| inst.set_time("fmi2SetTime", time))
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
                Some(v) => inst.$method(stringify!($fn), v),
                None => inst.null_arg(stringify!($fn), $arg),
            })
        }
    };
    ($fn:ident, $call:ident, $method:ident, $arg:literal, $p:ident : *mut) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fn(c: Fmi2Component, $p: *mut Fmi2Real, n: usize) -> Fmi2Status {
            call(c, Call::$call, |inst| match slice_mut($p, n) {
                Some(v) => inst.$method(stringify!($fn), v),
                None => inst.null_arg(stringify!($fn), $arg),
            })
        }
    };
}

vector!(fmi2SetContinuousStates, SetContinuousStates, set_continuous_states, "x", x: *const);
vector!(fmi2GetDerivatives, GetDerivatives, get_derivatives, "derivatives", derivatives: *mut);
vector!(fmi2GetEventIndicators, GetEventIndicators, get_event_indicators, "eventIndicators", event_indicators: *mut);
vector!(fmi2GetContinuousStates, GetContinuousStates, get_continuous_states, "x", x: *mut);
vector!(fmi2GetNominalsOfContinuousStates, GetNominalsOfContinuousStates, get_nominals, "x_nominal", x_nominal: *mut);
