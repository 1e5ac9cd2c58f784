//! The FMI 2.0 Co-Simulation state machine and the one table of which call is allowed in which state
//! (FMI 2.0.4 section 4.2.4, as Reference-FMUs' `MASK_fmi2*`). `fmi2DoStep` runs to completion, so
//! the states *slaveStepInProgress* and *slaveStepCanceled* are never entered and have no bit here.

/// State of one instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum State {
    Instantiated = 1,
    InitializationMode = 2,
    StepComplete = 4,
    /// After `fmi2DoStep` returned fmi2Discard (wheel lift with `stop_on_wheel_lift`).
    StepFailed = 8,
    Terminated = 16,
    /// After any function returned fmi2Error: only inquiry, fmi2SetFMUstate, fmi2Reset and
    /// fmi2FreeInstance help.
    Error = 32,
    /// After fmi2Fatal (a caught panic): only fmi2FreeInstance.
    Fatal = 64,
}

impl State {
    pub const fn bit(self) -> u8 {
        self as u8
    }
    pub const fn name(self) -> &'static str {
        match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::StepComplete => "stepComplete",
            State::StepFailed => "stepFailed",
            State::Terminated => "terminated",
            State::Error => "error",
            State::Fatal => "fatal",
        }
    }
    /// The states an FMU state (fmi2GetFMUstate) can hold and restore.
    pub const fn from_bit(b: u8) -> Option<State> {
        match b {
            1 => Some(State::Instantiated),
            2 => Some(State::InitializationMode),
            4 => Some(State::StepComplete),
            8 => Some(State::StepFailed),
            16 => Some(State::Terminated),
            _ => None,
        }
    }
}

const I: u8 = State::Instantiated.bit();
const N: u8 = State::InitializationMode.bit();
const C: u8 = State::StepComplete.bit();
const F: u8 = State::StepFailed.bit();
const T: u8 = State::Terminated.bit();
const E: u8 = State::Error.bit();
const NONE: u8 = 0;

/// Every instance function of FMI 2.0 (fmi2GetTypesPlatform, fmi2GetVersion and fmi2Instantiate
/// need no instance and are always allowed).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    // Model Exchange only: never allowed in this Co-Simulation FMU.
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
}

/// One row of the table: the C name, the allowed states and whether the call belongs to Model Exchange.
pub struct Rule {
    pub name: &'static str,
    pub allowed: u8,
    pub model_exchange_only: bool,
}

const fn cs(name: &'static str, allowed: u8) -> Rule {
    Rule {
        name,
        allowed,
        model_exchange_only: false,
    }
}
const fn me(name: &'static str) -> Rule {
    Rule {
        name,
        allowed: NONE,
        model_exchange_only: true,
    }
}

/// THE table: which call is allowed in which state.
pub const fn rule(call: Call) -> Rule {
    use Call::*;
    match call {
        SetDebugLogging => cs("fmi2SetDebugLogging", I | N | C | F | T | E),
        SetupExperiment => cs("fmi2SetupExperiment", I),
        EnterInitializationMode => cs("fmi2EnterInitializationMode", I),
        ExitInitializationMode => cs("fmi2ExitInitializationMode", N),
        Terminate => cs("fmi2Terminate", C | F),
        Reset => cs("fmi2Reset", I | N | C | F | T | E),
        GetReal => cs("fmi2GetReal", N | C | F | T | E),
        GetInteger => cs("fmi2GetInteger", N | C | F | T | E),
        GetBoolean => cs("fmi2GetBoolean", N | C | F | T | E),
        GetString => cs("fmi2GetString", N | C | F | T | E),
        SetReal => cs("fmi2SetReal", I | N | C),
        SetInteger => cs("fmi2SetInteger", I | N | C),
        SetBoolean => cs("fmi2SetBoolean", I | N | C),
        SetString => cs("fmi2SetString", I | N | C),
        // An FMU state is only taken in a non-erroneous state (FMI 2.0.4 section 2.1.3).
        GetFmuState => cs("fmi2GetFMUstate", I | N | C | F | T),
        SetFmuState => cs("fmi2SetFMUstate", I | N | C | F | T | E),
        FreeFmuState => cs("fmi2FreeFMUstate", I | N | C | F | T | E),
        SerializedFmuStateSize => cs("fmi2SerializedFMUstateSize", I | N | C | F | T | E),
        SerializeFmuState => cs("fmi2SerializeFMUstate", I | N | C | F | T | E),
        DeSerializeFmuState => cs("fmi2DeSerializeFMUstate", I | N | C | F | T | E),
        GetDirectionalDerivative => cs("fmi2GetDirectionalDerivative", N | C | F | T | E),
        SetRealInputDerivatives => cs("fmi2SetRealInputDerivatives", I | N | C),
        GetRealOutputDerivatives => cs("fmi2GetRealOutputDerivatives", C | F | T | E),
        DoStep => cs("fmi2DoStep", C),
        // Only after fmi2DoStep returned fmi2Pending, which never happens here.
        CancelStep => cs("fmi2CancelStep", NONE),
        GetStatus => cs("fmi2GetStatus", C | F | T),
        GetRealStatus => cs("fmi2GetRealStatus", C | F | T),
        GetIntegerStatus => cs("fmi2GetIntegerStatus", C | F | T),
        GetBooleanStatus => cs("fmi2GetBooleanStatus", C | F | T),
        GetStringStatus => cs("fmi2GetStringStatus", C | F | T),
        EnterEventMode => me("fmi2EnterEventMode"),
        NewDiscreteStates => me("fmi2NewDiscreteStates"),
        EnterContinuousTimeMode => me("fmi2EnterContinuousTimeMode"),
        CompletedIntegratorStep => me("fmi2CompletedIntegratorStep"),
        SetTime => me("fmi2SetTime"),
        SetContinuousStates => me("fmi2SetContinuousStates"),
        GetDerivatives => me("fmi2GetDerivatives"),
        GetEventIndicators => me("fmi2GetEventIndicators"),
        GetContinuousStates => me("fmi2GetContinuousStates"),
        GetNominalsOfContinuousStates => me("fmi2GetNominalsOfContinuousStates"),
    }
}

/// Whether `call` is allowed in `state`.
pub const fn allowed(call: Call, state: State) -> bool {
    rule(call).allowed & state.bit() != 0
}
