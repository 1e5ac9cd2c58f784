//! The exported Model Exchange functions of FMI 3.0 (chapter 3) over the version-neutral
//! `crate::fmu::model_exchange`: the host integrates the equations of motion of docs/model.md
//! section 5 (single unit) or 8.3 (tractor-semitrailer) itself, with the 24 continuous states and
//! the ten event indicators (wheel lift, 1 -+ LTR_i per axle group; the pendulum bound per compartment) of `crate::fmu::structure`; and fmi3GetDirectionalDerivative for both
//! interfaces (`crate::fmu::directional`). The state machine: fmi3ExitInitializationMode enters
//! Event Mode, fmi3EnterContinuousTimeMode and fmi3EnterEventMode switch between the two; the
//! allowed calls are those of the one table in [`super::states`]. No time events; step events
//! (`needsCompletedIntegratorStep = true`) where `sliding` changes with magic_formula tyres.

#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)]
#![allow(clippy::too_many_arguments)]

use super::api::{call, put};
use super::states::{Call, State};
use super::types::*;
use crate::fmu::directional::DirectionalArgs;
use crate::fmu::ffi::{slice, slice_mut};
use crate::fmu::instance::Status;

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(c: Fmi3Instance) -> Fmi3Status {
    call(c, Call::EnterEventMode, "fmi3EnterEventMode", |inst| {
        inst.state = State::EventMode;
        Status::Ok
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: Fmi3Instance) -> Fmi3Status {
    call(
        c,
        Call::EnterContinuousTimeMode,
        "fmi3EnterContinuousTimeMode",
        |inst| {
            inst.state = State::ContinuousTimeMode;
            Status::Ok
        },
    )
}

/// The event iteration (`crate::fmu::model_exchange`): no discrete state needs another
/// iteration, the states and their nominals do not change, no time event is scheduled;
/// terminateSimulation once `stop_on_wheel_lift` saw a lift. NULL output arguments are skipped.
#[no_mangle]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    c: Fmi3Instance,
    discrete_states_need_update: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    nominals_changed: *mut Fmi3Boolean,
    values_changed: *mut Fmi3Boolean,
    next_event_time_defined: *mut Fmi3Boolean,
    next_event_time: *mut Fmi3Float64,
) -> Fmi3Status {
    const F: &str = "fmi3UpdateDiscreteStates";
    call(c, Call::UpdateDiscreteStates, F, |inst| {
        match inst.update_discrete_states(F) {
            Ok(u) => {
                put(discrete_states_need_update, FMI3_FALSE);
                put(terminate_simulation, u.terminate_simulation as Fmi3Boolean);
                put(nominals_changed, FMI3_FALSE);
                put(values_changed, FMI3_FALSE);
                put(next_event_time_defined, FMI3_FALSE);
                put(next_event_time, 0.0);
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

/// TankerSlosh: Event Mode when `sliding` would change (magic_formula tyres). LiquidLoad: Event
/// Mode when `valid` would change or a pendulum is past its bound. Both: terminateSimulation once
/// a stop was requested.
#[no_mangle]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    c: Fmi3Instance,
    _no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
    enter_event_mode: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
) -> Fmi3Status {
    const F: &str = "fmi3CompletedIntegratorStep";
    call(c, Call::CompletedIntegratorStep, F, |inst| {
        inst.completed_integrator_step(F, enter_event_mode, terminate_simulation)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetTime(c: Fmi3Instance, time: Fmi3Float64) -> Fmi3Status {
    const F: &str = "fmi3SetTime";
    call(c, Call::SetTime, F, |inst| inst.set_time(F, time))
}

/// The functions that pass a vector of states, derivatives or indicators.
macro_rules! vector {
    ($fn:ident, $call:ident, $method:ident, $arg:literal, $p:ident : *const) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fn(
            c: Fmi3Instance,
            $p: *const Fmi3Float64,
            n: usize,
        ) -> Fmi3Status {
            const F: &str = stringify!($fn);
            call(c, Call::$call, F, |inst| match slice($p, n) {
                Some(v) => inst.$method(F, v),
                None => inst.null_arg(F, $arg),
            })
        }
    };
    ($fn:ident, $call:ident, $method:ident, $arg:literal, $p:ident : *mut) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fn(
            c: Fmi3Instance,
            $p: *mut Fmi3Float64,
            n: usize,
        ) -> Fmi3Status {
            const F: &str = stringify!($fn);
            call(c, Call::$call, F, |inst| match slice_mut($p, n) {
                Some(v) => inst.$method(F, v),
                None => inst.null_arg(F, $arg),
            })
        }
    };
}

vector!(fmi3SetContinuousStates, SetContinuousStates, set_continuous_states, "continuousStates", x: *const);
vector!(fmi3GetContinuousStateDerivatives, GetContinuousStateDerivatives, get_derivatives, "derivatives", derivatives: *mut);
vector!(fmi3GetEventIndicators, GetEventIndicators, get_event_indicators, "eventIndicators", event_indicators: *mut);
vector!(fmi3GetContinuousStates, GetContinuousStates, get_continuous_states, "continuousStates", x: *mut);
vector!(fmi3GetNominalsOfContinuousStates, GetNominalsOfContinuousStates, get_nominals, "nominals", nominals: *mut);

/// The two counts, fixed by the structure (no structural parameters).
macro_rules! count {
    ($fn:ident, $call:ident, $n:ident, $arg:literal) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fn(c: Fmi3Instance, n: *mut usize) -> Fmi3Status {
            const F: &str = stringify!($fn);
            call(c, Call::$call, F, |inst| {
                if n.is_null() {
                    return inst.null_arg(F, $arg);
                }
                *n = inst.$n();
                Status::Ok
            })
        }
    };
}

count!(
    fmi3GetNumberOfContinuousStates,
    GetNumberOfContinuousStates,
    n_states,
    "nContinuousStates"
);
count!(
    fmi3GetNumberOfEventIndicators,
    GetNumberOfEventIndicators,
    n_event_indicators,
    "nEventIndicators"
);

/// sensitivity = J seed for the unknowns (state derivatives, Real outputs) and the knowns
/// (continuous states, inputs); every variable is a scalar, so nSeed = nKnowns and
/// nSensitivity = nUnknowns.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    c: Fmi3Instance,
    unknowns: *const Fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const Fmi3ValueReference,
    n_knowns: usize,
    seed: *const Fmi3Float64,
    n_seed: usize,
    sensitivity: *mut Fmi3Float64,
    n_sensitivity: usize,
) -> Fmi3Status {
    const F: &str = "fmi3GetDirectionalDerivative";
    call(c, Call::GetDirectionalDerivative, F, |inst| {
        for (what, n, want, of) in [
            ("nSeed", n_seed, n_knowns, "nKnowns"),
            ("nSensitivity", n_sensitivity, n_unknowns, "nUnknowns"),
        ] {
            if n != want {
                return inst.error(format_args!(
                    "{F}: {what} = {n} is invalid: must equal {of} = {want} (every variable is a scalar)"
                ));
            }
        }
        let Some(unknowns) = slice(unknowns, n_unknowns) else {
            return inst.null_arg(F, "unknowns");
        };
        let Some(knowns) = slice(knowns, n_knowns) else {
            return inst.null_arg(F, "knowns");
        };
        let Some(seed) = slice(seed, n_seed) else {
            return inst.null_arg(F, "seed");
        };
        let Some(out) = slice_mut(sensitivity, n_sensitivity) else {
            return inst.null_arg(F, "sensitivity");
        };
        let names = DirectionalArgs {
            fname: F,
            unknowns: "unknowns",
            knowns: "knowns",
        };
        inst.directional_derivative(&names, unknowns, knowns, seed, out)
    })
}
