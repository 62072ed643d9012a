"""The FMI 2.0 co-simulation state machine, written once from the standard (FMI 2.0.4, §4.2.4,
"State Machine of Calling Sequence from Master to Slave", the table of which function may be
called in which state), and what this project's FMUs answer in each cell.

It is written from the standard, not from src/fmi/state_machine.rs: the conformance matrix
compares the FMU against this table, so a disagreement shows up as a failing cell.

States of the standard: startAndEnd, instantiated, initializationMode, stepComplete,
stepInProgress, stepFailed, stepCanceled, terminated, error, fatal. Ours is synchronous (never
fmi2Pending: no stepInProgress or stepCanceled) and never returns fmi2Fatal. It enters stepFailed
when it discards a step (a step it declines before changing anything); the matrix does not drive
instances there (the identifying calls cannot tell it from terminated), the randomised misuse
harness follows the transition and checks the table's stepFailed column, and
tests/python/test_reliability.py checks recovery from it.
"""

from __future__ import annotations

START_END = "startAndEnd"
INSTANTIATED = "instantiated"
INIT = "initializationMode"
STEP_COMPLETE = "stepComplete"
STEP_IN_PROGRESS = "stepInProgress"
STEP_FAILED = "stepFailed"
STEP_CANCELED = "stepCanceled"
TERMINATED = "terminated"
ERROR = "error"
FATAL = "fatal"

ALL = (START_END, INSTANTIATED, INIT, STEP_COMPLETE, STEP_IN_PROGRESS, STEP_FAILED, STEP_CANCELED, TERMINATED, ERROR, FATAL)
# The states this FMU can be driven into.
REACHABLE = (INSTANTIATED, INIT, STEP_COMPLETE, TERMINATED, ERROR)

_ANY_INSTANCE = {INSTANTIATED, INIT, STEP_COMPLETE, STEP_IN_PROGRESS, STEP_FAILED, STEP_CANCELED, TERMINATED, ERROR}
_FREE = _ANY_INSTANCE - {STEP_IN_PROGRESS}  # fmi2FreeInstance, fmi2Reset and the FMU-state row
# fmi2GetXXX: initializationMode (note 2), stepComplete, stepFailed (8), stepCanceled (7),
# terminated, error (7): "always, but the values are for debugging only" in the noted columns.
_GET = {INIT, STEP_COMPLETE, STEP_FAILED, STEP_CANCELED, TERMINATED, ERROR}
# fmi2SetXXX: instantiated (1), initializationMode (3), stepComplete (6); the notes restrict which
# variables (see SETTABLE below).
_SET = {INSTANTIATED, INIT, STEP_COMPLETE}
_STATUS = {STEP_COMPLETE, STEP_IN_PROGRESS, STEP_FAILED, TERMINATED}

# function -> states in which the standard allows the call.
ALLOWED: dict[str, frozenset] = {
    "fmi2GetTypesPlatform": frozenset(ALL),
    "fmi2GetVersion": frozenset(ALL),
    "fmi2SetDebugLogging": frozenset(_ANY_INSTANCE),
    "fmi2Instantiate": frozenset({START_END}),
    "fmi2FreeInstance": frozenset(_FREE),
    "fmi2SetupExperiment": frozenset({INSTANTIATED}),
    "fmi2EnterInitializationMode": frozenset({INSTANTIATED}),
    "fmi2ExitInitializationMode": frozenset({INIT}),
    "fmi2Terminate": frozenset({STEP_COMPLETE, STEP_FAILED}),
    "fmi2Reset": frozenset(_FREE),
    "fmi2GetReal": frozenset(_GET),
    "fmi2GetInteger": frozenset(_GET),
    "fmi2GetBoolean": frozenset(_GET),
    "fmi2GetString": frozenset(_GET),
    "fmi2SetReal": frozenset(_SET),
    "fmi2SetInteger": frozenset(_SET),
    "fmi2SetBoolean": frozenset(_SET),
    "fmi2SetString": frozenset(_SET),
    "fmi2GetFMUstate": frozenset(_FREE),
    "fmi2SetFMUstate": frozenset(_FREE),
    "fmi2FreeFMUstate": frozenset(_FREE),
    "fmi2SerializedFMUstateSize": frozenset(_FREE),
    "fmi2SerializeFMUstate": frozenset(_FREE),
    "fmi2DeSerializeFMUstate": frozenset(_FREE),
    "fmi2GetDirectionalDerivative": frozenset(_GET),
    "fmi2SetRealInputDerivatives": frozenset({INSTANTIATED, INIT, STEP_COMPLETE}),
    "fmi2GetRealOutputDerivatives": frozenset({STEP_COMPLETE, STEP_FAILED, STEP_CANCELED, TERMINATED, ERROR}),
    "fmi2DoStep": frozenset({STEP_COMPLETE}),
    "fmi2CancelStep": frozenset({STEP_IN_PROGRESS}),
    "fmi2GetStatus": frozenset(_STATUS),
    "fmi2GetRealStatus": frozenset(_STATUS),
    "fmi2GetIntegerStatus": frozenset(_STATUS),
    "fmi2GetBooleanStatus": frozenset(_STATUS),
    "fmi2GetStringStatus": frozenset(_STATUS),
}

# Functions that do not take a component (answered the same in every state).
NO_INSTANCE = ("fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate")

# What these FMUs do not support, per their modelDescription.xml capability flags
# (canInterpolateInputs, maxOutputDerivativeOrder = 0; providesDirectionalDerivative where it is
# "false") and their synchronous doStep (no pending step to cancel). In a state the table allows
# they return fmi2Error with a "not supported" message.
UNSUPPORTED = frozenset(
    {
        "fmi2SetRealInputDerivatives",
        "fmi2GetRealOutputDerivatives",
        "fmi2CancelStep",
    }
)


def unsupported(function: str, co_simulation: dict[str, str] | None = None) -> bool:
    """Not supported by an FMU with these <CoSimulation> capability attributes."""
    if function == "fmi2GetDirectionalDerivative":
        return (co_simulation or {}).get("providesDirectionalDerivative", "false") != "true"
    return function in UNSUPPORTED

# Status queries whose kind the slave cannot answer (§2.1.3: "fmi2Discard is returned"): the
# probes ask fmi2GetStatus(fmi2DoStepStatus) and fmi2GetStringStatus(fmi2PendingStatus) of a
# synchronous FMU, and fmi2GetIntegerStatus, for which FMI 2.0 defines no kind at all.
DISCARDED = frozenset({"fmi2GetStatus", "fmi2GetIntegerStatus", "fmi2GetStringStatus"})

# The state a successful call leads to (FMI 2.0 §4.2.4 transitions); absent: unchanged.
NEXT_STATE = {
    "fmi2EnterInitializationMode": INIT,
    "fmi2ExitInitializationMode": STEP_COMPLETE,
    "fmi2Terminate": TERMINATED,
    "fmi2Reset": INSTANTIATED,
    "fmi2DoStep": STEP_COMPLETE,
}


def allowed(function: str, state: str) -> bool:
    return state in ALLOWED[function]


def settable(causality: str, variability: str, initial: str | None, state: str) -> bool:
    """FMI 2.0 §4.2.4 notes 1, 3, 6 (with §2.2.7's defaults): may fmi2SetXXX write this variable?

    1 (instantiated): variability != constant and initial exact or approx — inputs too (they
      carry a start value the master may overwrite before initialization).
    3 (initializationMode): variability != constant and initial exact, or an input.
    6 (stepComplete): an input, or a tunable parameter.
    """
    if state == INSTANTIATED:
        return variability != "constant" and (causality == "input" or initial in ("exact", "approx"))
    if state == INIT:
        return variability != "constant" and (causality == "input" or initial == "exact")
    if state == STEP_COMPLETE:
        return causality == "input" or (causality == "parameter" and variability == "tunable")
    return False


def expected(function: str, state: str, co_simulation: dict[str, str] | None = None) -> tuple[int, str]:
    """(status, reason) this project's FMUs must answer for a valid call in ``state``.

    reason: "ok", "sequence" (refused by the state machine: fmi2Error and an "illegal call
    sequence" message), "unsupported" (fmi2Error, "not supported") or "discard" (fmi2Discard, a
    status kind the slave cannot answer).
    """
    if not allowed(function, state):
        return 3, "sequence"
    if unsupported(function, co_simulation):
        return 3, "unsupported"
    if function in DISCARDED:
        return 2, "discard"
    return 0, "ok"
