"""The FMI 3.0 conformance call matrix of the plant's twin (dist/fmi3/HydraulicManipulator.fmu):
every FMI 3.0 function, with valid arguments, in every state an instance of either interface
reaches (Co-Simulation: Instantiated, InitializationMode, StepMode, Terminated; Model Exchange:
Instantiated, InitializationMode, EventMode, ContinuousTimeMode, Terminated), on a fresh
instance each, through the raw C ABI. The expected statuses are written here from the FMI 3.0
standard's state tables (the Reference FMUs' masks), independently of the Rust table: fmi3OK
where the state allows the call, fmi3Error with a logged message where it does not, fmi3Error for
what the FMU declares it does not provide (clocks, Configuration Mode, fmi3EnterStepMode without
Event Mode, output derivatives, per-element dependencies, fmi3EvaluateDiscreteStates). Where
FMI 3.0 allows more than FMI 2.0 and the layer keeps FMI 2.0's rule (a set in Terminated, state
derivatives in InitializationMode), the row says so.
"""

from __future__ import annotations

import ctypes
import os
import zipfile
import xml.etree.ElementTree as ET
from ctypes import byref, c_bool, c_char_p, c_double, c_int, c_size_t, c_uint32, c_void_p

import pytest

from conftest import REPO

PLANT3 = REPO / "dist" / "fmi3" / "HydraulicManipulator.fmu"
OK, ERROR = 0, 3
LOG = ctypes.CFUNCTYPE(None, c_void_p, c_int, c_char_p, c_char_p)

CS_STATES = ("Instantiated", "InitializationMode", "StepMode", "Terminated")
ME_STATES = ("Instantiated", "InitializationMode", "EventMode", "ContinuousTimeMode", "Terminated")
ANY = set(CS_STATES) | set(ME_STATES)
NOT_INSTANTIATED = ANY - {"Instantiated"}

# Where the standard allows each call (FMI 3.0 §3.2.4 / §4.2.4); None: not provided here.
ALLOWED = {
    "GetFloat64": NOT_INSTANTIATED,
    "GetBoolean": NOT_INSTANTIATED,
    # u: a continuous input. FMI 3.0 also allows Terminated; the layer keeps FMI 2.0's rule.
    "SetFloat64 input": {"Instantiated", "InitializationMode", "StepMode", "EventMode", "ContinuousTimeMode"},
    # payload: a tunable parameter, not settable in ContinuousTimeMode.
    "SetFloat64 tunable": {"Instantiated", "InitializationMode", "StepMode", "EventMode"},
    "GetDirectionalDerivative": {"InitializationMode", "StepMode", "EventMode", "ContinuousTimeMode", "Terminated"},
    "GetAdjointDerivative": {"InitializationMode", "StepMode", "EventMode", "ContinuousTimeMode", "Terminated"},
    "GetFMUState": ANY,
    "SetDebugLogging": ANY,
    "GetNumberOfEventIndicators": ANY,
    "GetNumberOfContinuousStates": ANY,
    "EnterInitializationMode": {"Instantiated"},
    "ExitInitializationMode": {"InitializationMode"},
    "EnterEventMode": {"EventMode", "ContinuousTimeMode"},  # StepMode only with eventModeUsed
    "Terminate": {"StepMode", "EventMode", "ContinuousTimeMode"},
    "Reset": ANY,
    "DoStep": {"StepMode"},
    "UpdateDiscreteStates": {"EventMode"},
    "EnterContinuousTimeMode": {"EventMode"},
    "CompletedIntegratorStep": {"ContinuousTimeMode"},
    "SetTime": {"EventMode", "ContinuousTimeMode"},
    "SetContinuousStates": {"ContinuousTimeMode"},
    # FMI 3.0 also allows InitializationMode; the layer keeps FMI 2.0's rule.
    "GetContinuousStateDerivatives": {"EventMode", "ContinuousTimeMode", "Terminated"},
    "GetEventIndicators": {"InitializationMode", "EventMode", "ContinuousTimeMode", "Terminated"},
    "GetContinuousStates": {"InitializationMode", "EventMode", "ContinuousTimeMode", "Terminated"},
    "GetNominalsOfContinuousStates": {"Instantiated", "InitializationMode", "EventMode", "ContinuousTimeMode", "Terminated"},
    "EnterStepMode": None,
    "GetOutputDerivatives": None,
    "EnterConfigurationMode": None,
    "ExitConfigurationMode": None,
    "EvaluateDiscreteStates": None,
    "GetClock": None,
    "GetIntervalDecimal": None,
    "GetNumberOfVariableDependencies": None,
    "ActivateModelPartition": None,
}


class Plant:
    def __init__(self, directory):
        so = os.path.join(directory, "binaries", "x86_64-linux", "HydraulicManipulator.so")
        self.lib = ctypes.CDLL(so)
        root = ET.parse(os.path.join(directory, "modelDescription.xml")).getroot()
        self.token = root.get("instantiationToken").encode()
        self.messages = []
        self.log = LOG(lambda env, status, cat, msg: self.messages.append((status, msg.decode())))
        lib = self.lib
        lib.fmi3InstantiateCoSimulation.restype = c_void_p
        lib.fmi3InstantiateCoSimulation.argtypes = [c_char_p, c_char_p, c_char_p, c_bool, c_bool, c_bool, c_bool,
                                                    c_void_p, c_size_t, c_void_p, LOG, c_void_p]
        lib.fmi3InstantiateModelExchange.restype = c_void_p
        lib.fmi3InstantiateModelExchange.argtypes = [c_char_p, c_char_p, c_char_p, c_bool, c_bool, c_void_p, LOG]
        lib.fmi3FreeInstance.argtypes = [c_void_p]
        lib.fmi3FreeInstance.restype = None
        lib.fmi3EnterInitializationMode.argtypes = [c_void_p, c_bool, c_double, c_double, c_bool, c_double]
        lib.fmi3DoStep.argtypes = [c_void_p, c_double, c_double, c_bool] + [c_void_p] * 4
        lib.fmi3SetTime.argtypes = [c_void_p, c_double]
        lib.fmi3ActivateModelPartition.argtypes = [c_void_p, c_uint32, c_double]
        lib.fmi3GetNumberOfVariableDependencies.argtypes = [c_void_p, c_uint32, c_void_p]
        P = c_void_p
        sig = {
            "GetFloat64": [P, P, c_size_t, P, c_size_t], "GetBoolean": [P, P, c_size_t, P, c_size_t],
            "SetFloat64": [P, P, c_size_t, P, c_size_t],
            "GetDirectionalDerivative": [P, P, c_size_t, P, c_size_t, P, c_size_t, P, c_size_t],
            "GetAdjointDerivative": [P, P, c_size_t, P, c_size_t, P, c_size_t, P, c_size_t],
            "GetFMUState": [P, P], "SetDebugLogging": [P, c_bool, c_size_t, P],
            "GetNumberOfEventIndicators": [P, P], "GetNumberOfContinuousStates": [P, P],
            "UpdateDiscreteStates": [P] * 7, "CompletedIntegratorStep": [P, c_bool, P, P],
            "SetContinuousStates": [P, P, c_size_t], "GetContinuousStateDerivatives": [P, P, c_size_t],
            "GetEventIndicators": [P, P, c_size_t], "GetContinuousStates": [P, P, c_size_t],
            "GetNominalsOfContinuousStates": [P, P, c_size_t],
            "GetOutputDerivatives": [P, P, c_size_t, P, P, c_size_t], "GetClock": [P, P, c_size_t, P],
            "GetIntervalDecimal": [P, P, c_size_t, P, P],
        }
        for name, types in sig.items():
            getattr(lib, f"fmi3{name}").argtypes = types
        for name in ("ExitInitializationMode", "EnterEventMode", "Terminate", "Reset", "EnterContinuousTimeMode",
                     "EnterStepMode", "EnterConfigurationMode", "ExitConfigurationMode", "EvaluateDiscreteStates"):
            getattr(lib, f"fmi3{name}").argtypes = [c_void_p]

    def new(self, interface: str, state: str):
        if interface == "CS":
            c = self.lib.fmi3InstantiateCoSimulation(b"m", self.token, b"", False, False, False, False, None, 0,
                                                     None, self.log, None)
        else:
            c = self.lib.fmi3InstantiateModelExchange(b"m", self.token, b"", False, False, None, self.log)
        assert c
        steps = {
            "Instantiated": [],
            "InitializationMode": ["init"],
            "StepMode": ["init", "exit"],
            "EventMode": ["init", "exit"],
            "ContinuousTimeMode": ["init", "exit", "ct"],
            "Terminated": ["init", "exit", "terminate"],
        }[state]
        for s in steps:
            status = {
                "init": lambda: self.lib.fmi3EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0),
                "exit": lambda: self.lib.fmi3ExitInitializationMode(c),
                "ct": lambda: self.lib.fmi3EnterContinuousTimeMode(c),
                "terminate": lambda: self.lib.fmi3Terminate(c),
            }[s]()
            assert status == OK, (interface, state, s, self.messages[-1:])
        return c


def _calls(lib):
    """Each call with valid arguments: name -> f(instance) -> status."""
    vr = lambda *v: (c_uint32 * len(v))(*v)  # noqa: E731
    f = lambda n: (c_double * n)()  # noqa: E731
    b, d, n = c_bool(), c_double(), c_size_t()
    flags = [ctypes.cast(byref(x), c_void_p) for x in (b, b, b, d)]
    six = [byref(b)] * 5 + [byref(d)]
    cats = (c_char_p * 1)(b"logEvents")
    x0 = (c_double * 9)(0.0, -1.5707963, 0.785398, 0, 0, 0, 0, 0, 0)
    return {
        "GetFloat64": lambda c: lib.fmi3GetFloat64(c, vr(11), 1, f(3), 3),
        "GetBoolean": lambda c: lib.fmi3GetBoolean(c, vr(401), 1, (c_bool * 3)(), 3),
        "SetFloat64 input": lambda c: lib.fmi3SetFloat64(c, vr(1), 1, f(3), 3),
        "SetFloat64 tunable": lambda c: lib.fmi3SetFloat64(c, vr(100), 1, (c_double * 1)(5.0), 1),
        "GetDirectionalDerivative": lambda c: lib.fmi3GetDirectionalDerivative(
            c, vr(17), 1, vr(1), 1, (c_double * 3)(1, 0, 0), 3, f(3), 3),
        "GetAdjointDerivative": lambda c: lib.fmi3GetAdjointDerivative(
            c, vr(17), 1, vr(1), 1, (c_double * 3)(1, 0, 0), 3, f(3), 3),
        "GetFMUState": lambda c: lib.fmi3GetFMUState(c, byref(c_void_p())),
        "SetDebugLogging": lambda c: lib.fmi3SetDebugLogging(c, True, 1, cats),
        "GetNumberOfEventIndicators": lambda c: lib.fmi3GetNumberOfEventIndicators(c, byref(n)),
        "GetNumberOfContinuousStates": lambda c: lib.fmi3GetNumberOfContinuousStates(c, byref(n)),
        "EnterInitializationMode": lambda c: lib.fmi3EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0),
        "ExitInitializationMode": lambda c: lib.fmi3ExitInitializationMode(c),
        "EnterEventMode": lambda c: lib.fmi3EnterEventMode(c),
        "Terminate": lambda c: lib.fmi3Terminate(c),
        "Reset": lambda c: lib.fmi3Reset(c),
        "DoStep": lambda c: lib.fmi3DoStep(c, 0.0, 1e-4, True, *flags),
        "UpdateDiscreteStates": lambda c: lib.fmi3UpdateDiscreteStates(c, *six),
        "EnterContinuousTimeMode": lambda c: lib.fmi3EnterContinuousTimeMode(c),
        "CompletedIntegratorStep": lambda c: lib.fmi3CompletedIntegratorStep(c, True, byref(b), byref(b)),
        "SetTime": lambda c: lib.fmi3SetTime(c, 0.0),
        "SetContinuousStates": lambda c: lib.fmi3SetContinuousStates(c, x0, 9),
        "GetContinuousStateDerivatives": lambda c: lib.fmi3GetContinuousStateDerivatives(c, f(9), 9),
        "GetEventIndicators": lambda c: lib.fmi3GetEventIndicators(c, f(15), 15),
        "GetContinuousStates": lambda c: lib.fmi3GetContinuousStates(c, f(9), 9),
        "GetNominalsOfContinuousStates": lambda c: lib.fmi3GetNominalsOfContinuousStates(c, f(9), 9),
        "EnterStepMode": lambda c: lib.fmi3EnterStepMode(c),
        "GetOutputDerivatives": lambda c: lib.fmi3GetOutputDerivatives(c, vr(11), 1, (c_int * 1)(1), f(3), 3),
        "EnterConfigurationMode": lambda c: lib.fmi3EnterConfigurationMode(c),
        "ExitConfigurationMode": lambda c: lib.fmi3ExitConfigurationMode(c),
        "EvaluateDiscreteStates": lambda c: lib.fmi3EvaluateDiscreteStates(c),
        "GetClock": lambda c: lib.fmi3GetClock(c, vr(11), 1, (c_bool * 1)()),
        "GetIntervalDecimal": lambda c: lib.fmi3GetIntervalDecimal(c, vr(11), 1, f(1), (c_int * 1)()),
        "GetNumberOfVariableDependencies": lambda c: lib.fmi3GetNumberOfVariableDependencies(c, 11, byref(n)),
        "ActivateModelPartition": lambda c: lib.fmi3ActivateModelPartition(c, 11, 0.0),
    }


@pytest.fixture(scope="module")
def plant(tmp_path_factory):
    if not PLANT3.is_file():
        pytest.fail(f"{PLANT3} does not exist: run `hydro-pismc package --fmi3` first")
    d = tmp_path_factory.mktemp("plant3")
    zipfile.ZipFile(PLANT3).extractall(d)
    return Plant(str(d))


def test_every_function_in_every_state_answers_as_the_standard_s_table(plant):
    calls = _calls(plant.lib)
    assert set(calls) == set(ALLOWED)
    wrong, cases = [], 0
    for interface, states in (("CS", CS_STATES), ("ME", ME_STATES)):
        for state in states:
            for name, call in calls.items():
                c = plant.new(interface, state)
                before = len(plant.messages)
                status = call(c)
                allowed = ALLOWED[name]
                expected = OK if allowed is not None and state in allowed else ERROR
                if name == "DoStep" and interface == "ME":
                    expected = ERROR  # a Model Exchange instance is never in Step Mode
                if status != expected:
                    wrong.append(f"{interface} {state} fmi3{name}: {status}, expected {expected} "
                                 f"{plant.messages[before:][-1:]}")
                elif status == ERROR and not any(s == ERROR for s, _ in plant.messages[before:]):
                    wrong.append(f"{interface} {state} fmi3{name}: fmi3Error without a logged message")
                plant.lib.fmi3FreeInstance(c)
                cases += 1
    assert not wrong, "\n".join(wrong)
    print(f"\n{cases} (interface, state, function) cases as the FMI 3.0 table says, every refusal logged")
