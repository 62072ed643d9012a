//! The FMI 2.0 state machines of Co-Simulation (§4.2.4) and Model Exchange (§3.2.3): which call
//! each state allows, in one table. Every exported function asks [`allowed`] before it does
//! anything. The two interfaces share the states before and after the run; in between a
//! Co-Simulation instance is in StepComplete or StepFailed, a Model Exchange one in EventMode or
//! ContinuousTimeMode, so one table serves both: an instance never reaches the other's states.

use serde::{Deserialize, Serialize};

/// The instance's state. `StepInProgress` and `StepCanceled` never occur: doStep is synchronous.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FmiState {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    /// Entered when a computation failed (the results can no longer be trusted). Argument and
    /// call-sequence errors do not enter it: they are refused before anything changes.
    Error,
    /// Model Exchange: discrete states are updated (fmi2NewDiscreteStates), inputs and tunable
    /// parameters may change.
    EventMode,
    /// Model Exchange: the host's integrator sets time and continuous states and reads
    /// derivatives and event indicators; only continuous inputs may change.
    ContinuousTimeMode,
}

impl FmiState {
    /// A state only a Model Exchange instance enters (or only a Co-Simulation one: `Some(false)`).
    pub fn model_exchange(self) -> Option<bool> {
        match self {
            FmiState::EventMode | FmiState::ContinuousTimeMode => Some(true),
            FmiState::StepComplete | FmiState::StepFailed => Some(false),
            _ => None,
        }
    }
}

/// Every instance-level function of the FMI 2.0 common, co-simulation and model-exchange API.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get,
    /// fmi2SetReal.
    Set,
    /// fmi2SetInteger, fmi2SetBoolean, fmi2SetString: not in ContinuousTimeMode, where only
    /// continuous (Real) inputs change.
    SetDiscrete,
    FmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetEventIndicators,
    GetContinuousStates,
    GetDerivatives,
    GetNominalsOfContinuousStates,
}

impl Call {
    pub const ALL: [Call; 27] = [
        Call::SetDebugLogging,
        Call::FreeInstance,
        Call::SetupExperiment,
        Call::EnterInitializationMode,
        Call::ExitInitializationMode,
        Call::Terminate,
        Call::Reset,
        Call::Get,
        Call::Set,
        Call::SetDiscrete,
        Call::FmuState,
        Call::GetDirectionalDerivative,
        Call::SetRealInputDerivatives,
        Call::GetRealOutputDerivatives,
        Call::DoStep,
        Call::CancelStep,
        Call::GetStatus,
        Call::EnterEventMode,
        Call::NewDiscreteStates,
        Call::EnterContinuousTimeMode,
        Call::CompletedIntegratorStep,
        Call::SetTime,
        Call::SetContinuousStates,
        Call::GetEventIndicators,
        Call::GetContinuousStates,
        Call::GetDerivatives,
        Call::GetNominalsOfContinuousStates,
    ];
}

impl Call {
    /// `Some(true)`: a Model Exchange function, `Some(false)`: a Co-Simulation one (each refused
    /// on an instance of the other interface, whatever its state), `None`: common to both.
    pub fn model_exchange(self) -> Option<bool> {
        match self {
            Call::EnterEventMode
            | Call::NewDiscreteStates
            | Call::EnterContinuousTimeMode
            | Call::CompletedIntegratorStep
            | Call::SetTime
            | Call::SetContinuousStates
            | Call::GetEventIndicators
            | Call::GetContinuousStates
            | Call::GetDerivatives
            | Call::GetNominalsOfContinuousStates => Some(true),
            Call::SetRealInputDerivatives
            | Call::GetRealOutputDerivatives
            | Call::DoStep
            | Call::CancelStep
            | Call::GetStatus => Some(false),
            _ => None,
        }
    }
}

/// The table. Rows follow the standard's §4.2.4 and §3.2.3 (and the Reference FMUs' masks).
pub fn allowed(call: Call, state: FmiState) -> bool {
    use FmiState::*;
    match call {
        Call::SetDebugLogging | Call::FreeInstance | Call::Reset | Call::FmuState => true,
        Call::SetupExperiment | Call::EnterInitializationMode => state == Instantiated,
        Call::ExitInitializationMode => state == InitializationMode,
        Call::Terminate => matches!(
            state,
            StepComplete | StepFailed | EventMode | ContinuousTimeMode
        ),
        Call::Get | Call::GetDirectionalDerivative => state != Instantiated,
        Call::Set => matches!(
            state,
            Instantiated | InitializationMode | StepComplete | EventMode | ContinuousTimeMode
        ),
        Call::SetDiscrete => matches!(
            state,
            Instantiated | InitializationMode | StepComplete | EventMode
        ),
        Call::SetRealInputDerivatives => {
            matches!(state, Instantiated | InitializationMode | StepComplete)
        }
        Call::GetRealOutputDerivatives => {
            matches!(state, StepComplete | StepFailed | Terminated | Error)
        }
        Call::DoStep => state == StepComplete,
        // Only legal in StepInProgress, which a synchronous FMU never enters.
        Call::CancelStep => false,
        Call::GetStatus => matches!(state, StepComplete | StepFailed | Terminated),
        Call::EnterEventMode | Call::SetTime => matches!(state, EventMode | ContinuousTimeMode),
        Call::NewDiscreteStates | Call::EnterContinuousTimeMode => state == EventMode,
        Call::CompletedIntegratorStep | Call::SetContinuousStates => state == ContinuousTimeMode,
        Call::GetEventIndicators | Call::GetContinuousStates => matches!(
            state,
            InitializationMode | EventMode | ContinuousTimeMode | Terminated
        ),
        Call::GetDerivatives => matches!(state, EventMode | ContinuousTimeMode | Terminated),
        Call::GetNominalsOfContinuousStates => matches!(
            state,
            Instantiated | EventMode | ContinuousTimeMode | Terminated
        ),
    }
}
