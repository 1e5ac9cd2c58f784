//! The FMI 2.0 state machines of Co-Simulation (FMI 2.0.4 section 4.2.4) and Model Exchange (section
//! 3.2.3) and the one table of which call is allowed in which state (as Reference-FMUs'
//! `MASK_fmi2*`, plus the error state). `fmi2DoStep` runs to completion, so the states
//! *slaveStepInProgress* and *slaveStepCanceled* are never entered and have no bit here. The two
//! interfaces share instantiated, initialization mode, terminated, error and fatal; *stepComplete*
//! and *stepFailed* belong to Co-Simulation, *eventMode* and *continuousTimeMode* to Model Exchange.

/// State of one instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u16)]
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
    /// Model Exchange: after fmi2ExitInitializationMode and fmi2EnterEventMode.
    EventMode = 128,
    /// Model Exchange: after fmi2EnterContinuousTimeMode.
    ContinuousTimeMode = 256,
}

impl State {
    pub const fn bit(self) -> u16 {
        self as u16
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
            State::EventMode => "eventMode",
            State::ContinuousTimeMode => "continuousTimeMode",
        }
    }
    /// The one-byte code of a state an FMU state (fmi2GetFMUstate) can hold and restore: the bit
    /// for the Co-Simulation and shared states, 32 and 64 for the two Model Exchange states (the bits
    /// of error and fatal, which are never saved).
    pub const fn code(self) -> u8 {
        match self {
            State::EventMode => 32,
            State::ContinuousTimeMode => 64,
            s => s as u16 as u8,
        }
    }
    /// The state of a [`State::code`].
    pub const fn from_code(b: u8) -> Option<State> {
        match b {
            1 => Some(State::Instantiated),
            2 => Some(State::InitializationMode),
            4 => Some(State::StepComplete),
            8 => Some(State::StepFailed),
            16 => Some(State::Terminated),
            32 => Some(State::EventMode),
            64 => Some(State::ContinuousTimeMode),
            _ => None,
        }
    }
    /// Whether the state belongs to one interface only (`Some(true)`: Model Exchange).
    pub const fn model_exchange(self) -> Option<bool> {
        match self {
            State::StepComplete | State::StepFailed => Some(false),
            State::EventMode | State::ContinuousTimeMode => Some(true),
            _ => None,
        }
    }
}

const I: u16 = State::Instantiated.bit();
const N: u16 = State::InitializationMode.bit();
const C: u16 = State::StepComplete.bit();
const F: u16 = State::StepFailed.bit();
const T: u16 = State::Terminated.bit();
const E: u16 = State::Error.bit();
const M: u16 = State::EventMode.bit();
const K: u16 = State::ContinuousTimeMode.bit();
const NONE: u16 = 0;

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
    // Model Exchange only.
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

/// One row of the table: the C name, the allowed states (Co-Simulation and Model Exchange states in
/// one mask) and the interface the call belongs to (`None`: both).
pub struct Rule {
    pub name: &'static str,
    pub allowed: u16,
    /// `Some(true)`: Model Exchange only; `Some(false)`: Co-Simulation only.
    pub model_exchange: Option<bool>,
}

/// A call of both interfaces.
const fn both(name: &'static str, allowed: u16) -> Rule {
    Rule {
        name,
        allowed,
        model_exchange: None,
    }
}
/// A call of Co-Simulation only.
const fn cs(name: &'static str, allowed: u16) -> Rule {
    Rule {
        name,
        allowed,
        model_exchange: Some(false),
    }
}
/// A call of Model Exchange only.
const fn me(name: &'static str, allowed: u16) -> Rule {
    Rule {
        name,
        allowed,
        model_exchange: Some(true),
    }
}

/// THE table: which call is allowed in which state.
pub const fn rule(call: Call) -> Rule {
    use Call::*;
    match call {
        SetDebugLogging => both("fmi2SetDebugLogging", I | N | M | K | C | F | T | E),
        SetupExperiment => both("fmi2SetupExperiment", I),
        EnterInitializationMode => both("fmi2EnterInitializationMode", I),
        ExitInitializationMode => both("fmi2ExitInitializationMode", N),
        Terminate => both("fmi2Terminate", M | K | C | F),
        Reset => both("fmi2Reset", I | N | M | K | C | F | T | E),
        GetReal => both("fmi2GetReal", N | M | K | C | F | T | E),
        GetInteger => both("fmi2GetInteger", N | M | K | C | F | T | E),
        GetBoolean => both("fmi2GetBoolean", N | M | K | C | F | T | E),
        GetString => both("fmi2GetString", N | M | K | C | F | T | E),
        SetReal => both("fmi2SetReal", I | N | M | K | C),
        SetInteger => both("fmi2SetInteger", I | N | M | C),
        SetBoolean => both("fmi2SetBoolean", I | N | M | C),
        SetString => both("fmi2SetString", I | N | M | C),
        // An FMU state is only taken in a non-erroneous state (FMI 2.0.4 section 2.1.3).
        GetFmuState => both("fmi2GetFMUstate", I | N | M | K | C | F | T),
        SetFmuState => both("fmi2SetFMUstate", I | N | M | K | C | F | T | E),
        FreeFmuState => both("fmi2FreeFMUstate", I | N | M | K | C | F | T | E),
        SerializedFmuStateSize => both("fmi2SerializedFMUstateSize", I | N | M | K | C | F | T | E),
        SerializeFmuState => both("fmi2SerializeFMUstate", I | N | M | K | C | F | T | E),
        DeSerializeFmuState => both("fmi2DeSerializeFMUstate", I | N | M | K | C | F | T | E),
        GetDirectionalDerivative => both("fmi2GetDirectionalDerivative", N | M | K | C | F | T | E),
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
        EnterEventMode => me("fmi2EnterEventMode", M | K),
        NewDiscreteStates => me("fmi2NewDiscreteStates", M),
        EnterContinuousTimeMode => me("fmi2EnterContinuousTimeMode", M),
        CompletedIntegratorStep => me("fmi2CompletedIntegratorStep", K),
        SetTime => me("fmi2SetTime", M | K),
        SetContinuousStates => me("fmi2SetContinuousStates", K),
        GetDerivatives => me("fmi2GetDerivatives", M | K | T | E),
        GetEventIndicators => me("fmi2GetEventIndicators", N | M | K | T | E),
        GetContinuousStates => me("fmi2GetContinuousStates", N | M | K | T | E),
        GetNominalsOfContinuousStates => me("fmi2GetNominalsOfContinuousStates", I | M | K | T | E),
    }
}

/// Whether `call` is allowed in `state`.
pub const fn allowed(call: Call, state: State) -> bool {
    rule(call).allowed & state.bit() != 0
}

/// Whether `call` belongs to the interface an instance was instantiated for.
pub const fn of_interface(call: Call, model_exchange: bool) -> bool {
    match rule(call).model_exchange {
        Some(me) => me == model_exchange,
        None => true,
    }
}
