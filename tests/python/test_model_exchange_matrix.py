"""The Model Exchange call matrix: every exported FMI 2.0 function in every reachable state of a
Model Exchange instance, through the C ABI (ctypes), against the state machine of FMI 2.0 §3.2.3
written here from the standard (as the Reference FMUs' masks have it, fmi2Functions.c), not from
src/fmi/state_machine.rs.

A call the table allows returns fmi2OK; any other returns fmi2Error with a logged reason and
changes nothing (the serialized FMU state is the same bytes). The Co-Simulation-only functions
are refused in every state of a Model Exchange instance.
"""

from __future__ import annotations

import ctypes
import sys
from ctypes import c_char_p, c_double, c_int, c_size_t, c_void_p
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from conformance.capi import ERROR, FUNCTIONS, MODEL_EXCHANGE, OK, Library, doubles, ints, uints  # noqa: E402

from conftest import LOADED  # noqa: E402

INST, INIT, EVENT, CONT, TERM = "instantiated", "initializationMode", "eventMode", "continuousTimeMode", "terminated"
STATES = (INST, INIT, EVENT, CONT, TERM)
ANY = set(STATES)
GET = {INIT, EVENT, CONT, TERM}
ALLOWED = {
    "fmi2SetDebugLogging": ANY, "fmi2FreeInstance": ANY, "fmi2Reset": ANY,
    "fmi2SetupExperiment": {INST}, "fmi2EnterInitializationMode": {INST}, "fmi2ExitInitializationMode": {INIT},
    "fmi2Terminate": {EVENT, CONT},
    "fmi2GetReal": GET, "fmi2GetInteger": GET, "fmi2GetBoolean": GET,
    "fmi2SetReal": {INST, INIT, EVENT, CONT},
    "fmi2GetFMUstate": ANY, "fmi2SetFMUstate": ANY, "fmi2FreeFMUstate": ANY, "fmi2SerializedFMUstateSize": ANY,
    "fmi2SerializeFMUstate": ANY, "fmi2DeSerializeFMUstate": ANY,
    "fmi2GetDirectionalDerivative": GET,
    "fmi2EnterEventMode": {EVENT, CONT}, "fmi2NewDiscreteStates": {EVENT}, "fmi2EnterContinuousTimeMode": {EVENT},
    "fmi2CompletedIntegratorStep": {CONT}, "fmi2SetTime": {EVENT, CONT}, "fmi2SetContinuousStates": {CONT},
    "fmi2GetEventIndicators": {INIT, EVENT, CONT, TERM}, "fmi2GetContinuousStates": {INIT, EVENT, CONT, TERM},
    "fmi2GetDerivatives": {EVENT, CONT, TERM}, "fmi2GetNominalsOfContinuousStates": {INST, EVENT, CONT, TERM},
}
# No String variable (any reference is unknown), a Boolean output that is not settable: these
# two are probed with no values (n = 0), where the table alone decides.
ALLOWED["fmi2GetString"] = GET
ALLOWED["fmi2SetString"] = {INST, INIT, EVENT}
ALLOWED["fmi2SetInteger"] = {INST, INIT, EVENT}
ALLOWED["fmi2SetBoolean"] = {INST, INIT, EVENT}
CO_SIMULATION_ONLY = ("fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep", "fmi2CancelStep",
                      "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus",
                      "fmi2GetStringStatus")
NO_COMPONENT = ("fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate")
NX, NZ = 9, 15


@pytest.fixture(scope="module")
def lib(plant_fmu):
    return Library.open(plant_fmu)


def instance_in(lib: Library, state: str):
    inst = lib.instantiate("me", kind=MODEL_EXCHANGE)
    assert inst.alive, "fmi2Instantiate(fmi2ModelExchange) returned NULL"
    if state == INST:
        return inst
    inst.ok("fmi2SetupExperiment", 0, 0.0, 0.0, 0, 0.0)
    inst.set_reals(LOADED)
    inst.ok("fmi2EnterInitializationMode")
    if state == INIT:
        return inst
    inst.ok("fmi2ExitInitializationMode")
    if state == EVENT:
        return inst
    if state == CONT:
        inst.ok("fmi2EnterContinuousTimeMode")
        return inst
    inst.ok("fmi2Terminate")
    return inst


def probe(inst, function: str) -> int:
    """``function`` with valid arguments (refused or not, the call itself is well formed)."""
    lib = inst.lib
    u1, th1 = lib.vr("u[1]"), lib.vr("theta_m[1]")
    x = (c_double * NX)()
    args = {
        "fmi2SetDebugLogging": (1, 0, None),
        "fmi2SetupExperiment": (0, 0.0, 0.0, 0, 0.0),
        "fmi2GetReal": (uints([th1]), 1, doubles([0.0])),
        "fmi2GetInteger": (None, 0, None),
        "fmi2GetBoolean": (uints([lib.vr("limit_excursion[1]")]), 1, ints([0])),
        "fmi2GetString": (None, 0, None),
        "fmi2SetReal": (uints([u1]), 1, doubles([0.25])),
        "fmi2SetInteger": (None, 0, None),
        "fmi2SetBoolean": (None, 0, None),
        "fmi2SetString": (None, 0, None),
        "fmi2GetDirectionalDerivative": (uints([lib.vr("alpha_m[2]")]), 1, uints([lib.vr("p_L[2]")]), 1,
                                         doubles([1.0]), doubles([0.0])),
        "fmi2NewDiscreteStates": (ctypes.create_string_buffer(64),),  # room for an fmi2EventInfo
        "fmi2CompletedIntegratorStep": (1, ctypes.byref(c_int()), ctypes.byref(c_int())),
        "fmi2SetTime": (0.0,),
        "fmi2GetEventIndicators": ((c_double * NZ)(), NZ),
        "fmi2GetDerivatives": ((c_double * NX)(), NX),
        "fmi2GetNominalsOfContinuousStates": ((c_double * NX)(), NX),
        "fmi2SetRealInputDerivatives": (uints([u1]), 1, ints([1]), doubles([0.0])),
        "fmi2GetRealOutputDerivatives": (uints([th1]), 1, ints([1]), doubles([0.0])),
        "fmi2DoStep": (0.0, 1e-4, 1),
        "fmi2GetStatus": (0, ctypes.byref(c_int())),
        "fmi2GetRealStatus": (2, ctypes.byref(c_double())),
        "fmi2GetIntegerStatus": (0, ctypes.byref(c_int())),
        "fmi2GetBooleanStatus": (3, ctypes.byref(c_int())),
        "fmi2GetStringStatus": (1, ctypes.byref(c_char_p())),
    }
    if function == "fmi2SetContinuousStates":
        # The instance's own states (read when allowed; zeros are a valid state too).
        inst.call("fmi2GetContinuousStates", x, NX)
        return inst.call(function, x, NX)
    if function == "fmi2GetContinuousStates":
        return inst.call(function, x, NX)
    if function in ("fmi2GetFMUstate",):
        s = c_void_p()
        status = inst.call(function, ctypes.byref(s))
        if status == OK:
            inst.states.append(s.value)
        return status
    if function in ("fmi2SetFMUstate", "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
                    "fmi2DeSerializeFMUstate"):
        s = inst.get_state()
        if function == "fmi2SetFMUstate":
            return inst.call(function, c_void_p(s))
        if function == "fmi2FreeFMUstate":
            status = inst.call(function, ctypes.byref(c_void_p(s)))
            inst.states.remove(s)
            return status
        size = c_size_t()
        status = inst.call("fmi2SerializedFMUstateSize", c_void_p(s), ctypes.byref(size))
        if function == "fmi2SerializedFMUstateSize":
            return status
        buf = ctypes.create_string_buffer(size.value)
        status = inst.call("fmi2SerializeFMUstate", c_void_p(s), buf, size.value)
        if function == "fmi2SerializeFMUstate":
            return status
        out = c_void_p()
        status = inst.call(function, buf, size.value, ctypes.byref(out))
        if status == OK:
            inst.states.append(out.value)
        return status
    return inst.call(function, *args.get(function, ()))


CASES = [(f, s) for f in FUNCTIONS if f not in NO_COMPONENT + ("fmi2FreeInstance",) for s in STATES]


@pytest.mark.parametrize("function, state", CASES)
def test_model_exchange_call_matrix(lib, function, state):
    inst = instance_in(lib, state)
    try:
        before = inst.serialize()
        mark = len(inst.log)
        status = probe(inst, function)
        allowed = function not in CO_SIMULATION_ONLY and state in ALLOWED[function]
        if allowed:
            last = inst.log[-1].text if len(inst.log) > mark else ""
            assert status == OK, f"{function} in {state}: status {status}, {last}"
        else:
            assert status == ERROR, f"{function} in {state} must be refused, returned {status}"
            errors = [r.text for r in inst.log[mark:] if r.status == ERROR]
            assert errors and any("illegal call sequence" in t for t in errors), errors
            assert inst.serialize() == before, f"refused {function} changed the instance"
    finally:
        inst.lib.f["fmi2FreeInstance"](inst.handle)


def test_the_model_exchange_transitions(lib):
    """§3.2.3's transitions, seen through what each state then allows."""
    inst = instance_in(lib, INIT)
    inst.ok("fmi2ExitInitializationMode")  # -> eventMode: NewDiscreteStates allowed
    inst.ok("fmi2NewDiscreteStates", ctypes.create_string_buffer(64))
    inst.ok("fmi2EnterContinuousTimeMode")  # -> continuousTimeMode
    assert inst.call("fmi2NewDiscreteStates", ctypes.create_string_buffer(64)) == ERROR
    inst.ok("fmi2CompletedIntegratorStep", 1, ctypes.byref(c_int()), ctypes.byref(c_int()))
    inst.ok("fmi2EnterEventMode")  # -> eventMode
    inst.ok("fmi2NewDiscreteStates", ctypes.create_string_buffer(64))
    inst.ok("fmi2Terminate")  # -> terminated
    assert inst.call("fmi2SetTime", c_double(0.0)) == ERROR
    inst.ok("fmi2Reset")  # -> instantiated
    inst.ok("fmi2SetupExperiment", 0, 0.0, 0.0, 0, 0.0)
    inst.lib.f["fmi2FreeInstance"](inst.handle)
