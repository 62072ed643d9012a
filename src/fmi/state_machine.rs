//! The FMI 2.0 Co-Simulation state machine (§4.2.4): which call each state allows, in one table.
//! Every exported function asks [`allowed`] before it does anything.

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
}

/// Every instance-level function of the FMI 2.0 common and co-simulation API.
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
    Set,
    FmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

impl Call {
    pub const ALL: [Call; 16] = [
        Call::SetDebugLogging,
        Call::FreeInstance,
        Call::SetupExperiment,
        Call::EnterInitializationMode,
        Call::ExitInitializationMode,
        Call::Terminate,
        Call::Reset,
        Call::Get,
        Call::Set,
        Call::FmuState,
        Call::GetDirectionalDerivative,
        Call::SetRealInputDerivatives,
        Call::GetRealOutputDerivatives,
        Call::DoStep,
        Call::CancelStep,
        Call::GetStatus,
    ];
}

/// The table. Rows follow the standard's §4.2.4 (and the Reference FMUs' masks).
pub fn allowed(call: Call, state: FmiState) -> bool {
    use FmiState::*;
    match call {
        Call::SetDebugLogging | Call::FreeInstance | Call::Reset | Call::FmuState => true,
        Call::SetupExperiment | Call::EnterInitializationMode => state == Instantiated,
        Call::ExitInitializationMode => state == InitializationMode,
        Call::Terminate => matches!(state, StepComplete | StepFailed),
        Call::Get | Call::GetDirectionalDerivative => state != Instantiated,
        Call::Set | Call::SetRealInputDerivatives => {
            matches!(state, Instantiated | InitializationMode | StepComplete)
        }
        Call::GetRealOutputDerivatives => {
            matches!(state, StepComplete | StepFailed | Terminated | Error)
        }
        Call::DoStep => state == StepComplete,
        // Only legal in StepInProgress, which a synchronous FMU never enters.
        Call::CancelStep => false,
        Call::GetStatus => matches!(state, StepComplete | StepFailed | Terminated),
    }
}
