"""Call-sequence matrix: every exported FMI function in every reachable state, through the C ABI.

For each FMU, each state of ``STATES`` and each probe (the 34 functions, plus Set of a fixed
parameter of each type the model has), a fresh instance is driven into the state, the probe is
called with valid arguments, and the answer is compared with ``table.expected``:

- the status (fmi2OK where the standard allows the call, fmi2Error where it does not or the FMU
  does not support the function);
- an error is logged, and says why ("illegal call sequence", "not supported", or the variable);
- a refused call changes nothing: the serialized FMU state is the same bytes afterwards, and the
  instance is still in its state;
- a successful call leads to the standard's next state.

The instance's state is identified from outside, from how it answers three harmless calls
(GetReal, GetRealStatus, SetReal of an input with its own value), using the same table.
Two extra checks: every instance function with a NULL component, and with a live component of
the other FMU (both must return fmi2Error and touch nothing).

Run as ``python -m conformance.matrix --json out.json FMU...`` (the pytest runs it in a
subprocess, so a crash is a failure, not a lost test session).
"""

from __future__ import annotations

import argparse
import ctypes
import json
import sys
from ctypes import c_char_p, c_double, c_int, c_size_t, c_void_p
from dataclasses import dataclass, field

from . import table as T
from .capi import CO_SIMULATION_FUNCTIONS as FUNCTIONS
from .capi import ERROR, LAST_SUCCESSFUL_TIME, OK, TERMINATED, WARNING, Library, doubles, ints, uints

H = 1e-4

# Per model: which variables the probes use, and how to drive an instance into the error state.
PROFILES = {
    "HydraulicManipulator": {
        "out_real": "theta[1]",
        "in_real": "u[1]",
        "in_value": 0.25,
        # A spool gain so large that a 10 V command's valve flow overflows: the step's
        # right-hand side is not finite, the step fails (the instance enters the error state).
        "error_setup": {"Kv": 1e300, "payload": 10.0, "theta0[2]": -1.5708, "theta0[3]": 0.7854},
        "error_inputs": {"u[1]": 10.0, "u[2]": 10.0, "u[3]": 10.0},
        "error_h": 0.05,
    },
    "PismcController": {
        "out_real": "u[1]",
        "in_real": "theta_m[1]",
        "in_value": 0.01,
        # Finite but absurd measurements: the PISMC command overflows to non-finite.
        "error_setup": {},
        "error_inputs": {f"{b}[{j}]": 1e300 for b in ("theta_m", "omega_m", "alpha_m") for j in (1, 2, 3)},
        "error_h": H,
    },
}


def profile(lib: Library) -> dict:
    p = dict(PROFILES[lib.model_identifier])
    for api in ("Integer", "Boolean"):
        outs = lib.variables(api, "output")
        anyv = [v for v in lib.variables(api) if v.causality in ("parameter", "calculatedParameter", "output")]
        p[f"get_{api}"] = (outs or anyv or [None])[0]
        ins = lib.variables(api, "input")
        p[f"in_{api}"] = ins[0] if ins else None
    # A fixed parameter (initial exact) of each type, for the rows "Set of a fixed parameter".
    for api in ("Real", "Integer", "Boolean"):
        fixed = [v for v in lib.variables(api, "parameter") if v.variability == "fixed"]
        p[f"fixed_{api}"] = fixed[0] if fixed else None
    return p


@dataclass
class Case:
    lib: Library
    prof: dict
    inst: object
    base: str  # the standard state the instance is in
    time: float = 0.0
    resources: dict = field(default_factory=dict)


class Broken(Exception):
    """The driver could not reach the state (itself a failure)."""


def _error_texts(inst, since: int) -> list[str]:
    return [r.text for r in inst.log[since:] if r.status == ERROR]


def _expect(inst, function, status, *args):
    got = inst.call(function, *args)
    if got != status:
        raise Broken(f"driver: {function} returned {got}, expected {status}: {_error_texts(inst, 0)[-1:]}")


# -- driving an instance into a state ----------------------------------------------------------


def drive(lib: Library, prof: dict, state: str) -> Case:
    """A fresh instance in ``state`` (one of STATES)."""
    base, refused = STATES[state]
    inst = lib.instantiate(f"matrix_{state.replace(' ', '_')}")
    if not inst.alive:
        raise Broken("fmi2Instantiate returned NULL")
    case = Case(lib, prof, inst, base)
    if base == T.INSTANTIATED:
        pass
    elif base == T.INIT:
        _expect(inst, "fmi2SetupExperiment", OK, 0, 0.0, 0.0, 0, 0.0)
        _expect(inst, "fmi2EnterInitializationMode", OK)
    elif base in (T.STEP_COMPLETE, T.TERMINATED):
        inst.initialize()
        inst.set_reals({prof["in_real"]: prof["in_value"]})
        _expect(inst, "fmi2DoStep", OK, 0.0, H, 1)
        case.time = H
        if base == T.TERMINATED:
            _expect(inst, "fmi2Terminate", OK)
    elif base == T.ERROR:
        inst.initialize(prof["error_setup"])
        for k in range(100):
            inst.set_reals(prof["error_inputs"])
            h = prof["error_h"]
            if inst.call("fmi2DoStep", case.time, h, 1) not in (OK, WARNING):
                break
            case.time += h
        else:
            raise Broken("the error recipe did not make doStep fail")
    if refused:
        before = len(inst.log)
        if base == T.INSTANTIATED:
            fixed = prof["fixed_Real"]
            status = inst.call("fmi2SetReal", uints([fixed.value_reference]), 1, doubles([float("nan")]))
        elif base == T.INIT:
            status = inst.set_reals({prof["in_real"]: float("inf")})
        else:  # a communication point that is not the instance's time
            status = inst.call("fmi2DoStep", case.time + 1.0, H, 1)
        if status != ERROR or not _error_texts(inst, before):
            raise Broken(f"the refused call was not refused (status {status})")
    return case


# state label -> (standard state, after a refused call?)
STATES = {s: (s, False) for s in T.REACHABLE}
STATES.update({f"{s} after a refused call": (s, True) for s in T.REACHABLE})


# -- identifying the state from outside ---------------------------------------------------------

_SIGNATURE_CALLS = ("fmi2GetReal", "fmi2GetRealStatus", "fmi2SetReal")
_SIGNATURES = {s: tuple(T.allowed(f, s) for f in _SIGNATURE_CALLS) for s in T.REACHABLE}
assert len(set(_SIGNATURES.values())) == len(T.REACHABLE), "the identifying calls must tell every state apart"


def identify(case: Case, call=None) -> str:
    """Which reachable state the instance answers like (or "unknown"). ``call(function, *args)``
    makes the calls (default: straight to the instance)."""
    inst, prof = case.inst, case.prof
    call = call or inst.call
    vr = uints([case.lib.vr(prof["in_real"])])
    observed = []
    value = doubles([0.0])
    for function in _SIGNATURE_CALLS:
        before = len(inst.log)
        if function == "fmi2GetReal":
            status = call(function, vr, 1, value)
        elif function == "fmi2GetRealStatus":
            out = c_double()
            status = call(function, LAST_SUCCESSFUL_TIME, ctypes.byref(out))
        else:
            if not observed[0]:
                # Cannot read the input's value: set its start value (only in instantiated).
                value = doubles([0.0])
            status = call(function, vr, 1, value)
        texts = _error_texts(inst, before)
        if status == OK:
            observed.append(True)
        elif status == ERROR and any("illegal call sequence" in t for t in texts):
            observed.append(False)
        elif status == ERROR and texts:
            # Allowed here, but it could not answer (e.g. in initialization mode the outputs
            # cannot be computed from the parameters set so far): not a state refusal.
            observed.append(True)
        else:
            return "unknown"
    for s, sig in _SIGNATURES.items():
        if sig == tuple(observed):
            return s
    return "unknown"


# -- the probes -----------------------------------------------------------------------------------


def probes(prof: dict) -> list[str]:
    rows = list(FUNCTIONS)
    for api in ("Real", "Integer", "Boolean"):
        if prof[f"fixed_{api}"] is not None:
            rows.append(f"fmi2Set{api} (fixed parameter)")
    return rows


def prepare(case: Case, probe: str) -> None:
    """Resources a probe needs, made with the FMU-state functions (allowed in every state)."""
    inst = case.inst
    if probe in ("fmi2SetFMUstate", "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate"):
        case.resources["state"] = inst.get_state()
        if probe == "fmi2SerializeFMUstate":
            size = c_size_t()
            _expect(inst, "fmi2SerializedFMUstateSize", OK, c_void_p(case.resources["state"]), ctypes.byref(size))
            case.resources["size"] = size.value
    if probe == "fmi2DeSerializeFMUstate":
        case.resources["blob"] = inst.serialize()


def call_probe(case: Case, probe: str):
    """Calls the probe with valid arguments; returns (status, detail)."""
    inst, lib, prof = case.inst, case.lib, case.prof
    f = lib.f
    if probe == "fmi2GetTypesPlatform":
        return f[probe](), None
    if probe == "fmi2GetVersion":
        return f[probe](), None
    if probe == "fmi2Instantiate":
        other = lib.instantiate("matrix_second")
        ok = other.alive
        other.free()
        return ok, None
    if probe == "fmi2FreeInstance":
        inst.free()
        return None, None
    c = inst.handle
    if probe == "fmi2SetDebugLogging":
        cats = (c_char_p * 2)(b"logEvents", b"logStatusWarning")
        return f[probe](c, 1, 2, cats), None
    if probe == "fmi2SetupExperiment":
        return f[probe](c, 0, 0.0, 0.0, 0, 0.0), None
    if probe in ("fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2CancelStep"):
        return f[probe](c), None
    if probe == "fmi2GetReal":
        return f[probe](c, uints([lib.vr(prof["out_real"])]), 1, doubles([0.0])), None
    if probe in ("fmi2GetInteger", "fmi2GetBoolean"):
        v = prof["get_" + probe[7:]]
        if v is None:
            return f[probe](c, None, 0, None), "n = 0"
        return f[probe](c, uints([v.value_reference]), 1, ints([0])), v.name
    if probe == "fmi2GetString":
        return f[probe](c, None, 0, None), "n = 0 (no String variables)"
    if probe == "fmi2SetReal":
        return f[probe](c, uints([lib.vr(prof["in_real"])]), 1, doubles([prof["in_value"]])), prof["in_real"]
    if probe in ("fmi2SetInteger", "fmi2SetBoolean"):
        v = prof["in_" + probe[7:]]
        if v is None:
            return f[probe](c, None, 0, None), "n = 0 (no input of this type)"
        return f[probe](c, uints([v.value_reference]), 1, ints([0])), v.name
    if probe == "fmi2SetString":
        return f[probe](c, None, 0, None), "n = 0 (no String variables)"
    if probe.endswith("(fixed parameter)"):
        api = probe[7:].split()[0]
        v = prof[f"fixed_{api}"]
        value = float(v.start) if api == "Real" else int(float(v.start)) if api == "Integer" else int(v.start == "true")
        buf = doubles([value]) if api == "Real" else ints([value])
        return f[f"fmi2Set{api}"](c, uints([v.value_reference]), 1, buf), v.name
    if probe == "fmi2GetFMUstate":
        s = c_void_p()
        status = f[probe](c, ctypes.byref(s))
        if status == OK:
            inst.states.append(s.value)
        return status, None
    if probe == "fmi2SetFMUstate":
        return f[probe](c, c_void_p(case.resources["state"])), None
    if probe == "fmi2FreeFMUstate":
        s = c_void_p(case.resources["state"])
        status = f[probe](c, ctypes.byref(s))
        if status == OK:
            inst.states.remove(case.resources["state"])
        return status, None
    if probe == "fmi2SerializedFMUstateSize":
        size = c_size_t()
        return f[probe](c, c_void_p(case.resources["state"]), ctypes.byref(size)), None
    if probe == "fmi2SerializeFMUstate":
        n = case.resources["size"]
        buf = ctypes.create_string_buffer(n)
        return f[probe](c, c_void_p(case.resources["state"]), buf, n), None
    if probe == "fmi2DeSerializeFMUstate":
        blob = case.resources["blob"]
        s = c_void_p()
        status = f[probe](c, ctypes.create_string_buffer(blob, len(blob)), len(blob), ctypes.byref(s))
        if status == OK:
            inst.states.append(s.value)
        return status, None
    if probe == "fmi2GetDirectionalDerivative":
        unknown, known = uints([lib.vr(prof["out_real"])]), uints([lib.vr(prof["in_real"])])
        return f[probe](c, unknown, 1, known, 1, doubles([1.0]), doubles([0.0])), None
    if probe == "fmi2SetRealInputDerivatives":
        return f[probe](c, uints([lib.vr(prof["in_real"])]), 1, ints([1]), doubles([0.0])), None
    if probe == "fmi2GetRealOutputDerivatives":
        return f[probe](c, uints([lib.vr(prof["out_real"])]), 1, ints([1]), doubles([0.0])), None
    if probe == "fmi2DoStep":
        return f[probe](c, case.time, H, 1), None
    if probe == "fmi2GetStatus":
        out = c_int(-1)
        return f[probe](c, 0, ctypes.byref(out)), None  # fmi2DoStepStatus
    if probe == "fmi2GetRealStatus":
        out = c_double()
        return f[probe](c, LAST_SUCCESSFUL_TIME, ctypes.byref(out)), None
    if probe == "fmi2GetIntegerStatus":
        out = c_int()
        return f[probe](c, 0, ctypes.byref(out)), None
    if probe == "fmi2GetBooleanStatus":
        out = c_int(-1)
        return f[probe](c, TERMINATED, ctypes.byref(out)), None
    if probe == "fmi2GetStringStatus":
        out = c_char_p()
        return f[probe](c, 1, ctypes.byref(out)), None  # fmi2PendingStatus
    raise KeyError(probe)


def expectation(case: Case, probe: str) -> tuple[object, str]:
    """(expected status, reason) for ``probe`` in the case's state, from the table."""
    if probe == "fmi2GetTypesPlatform":
        return b"default", "ok"
    if probe == "fmi2GetVersion":
        return b"2.0", "ok"
    if probe == "fmi2Instantiate":
        return True, "ok"  # canBeInstantiatedOnlyOncePerProcess="false": another instance, any time
    if probe == "fmi2FreeInstance":
        return None, "ok"
    if probe.endswith("(fixed parameter)"):
        api = probe[7:].split()[0]
        function = f"fmi2Set{api}"
        if not T.allowed(function, case.base):
            return ERROR, "sequence"
        v = case.prof[f"fixed_{api}"]
        if not T.settable(v.causality, v.variability, v.initial, case.base):
            return ERROR, "variable:" + v.name
        return OK, "ok"
    return T.expected(probe, case.base, case.lib.md.co_simulation)


def run_case(lib: Library, prof: dict, state: str, probe: str) -> dict:
    result = {"fmu": lib.model_identifier, "state": state, "function": probe}
    try:
        case = drive(lib, prof, state)
    except Broken as e:
        result.update(ok=False, why=str(e))
        return result
    inst = case.inst
    try:
        before_blob = inst.serialize()
        prepare(case, probe)
        mark = len(inst.log)
        want, reason = expectation(case, probe)
        got, detail = call_probe(case, probe)
        result.update(expected=want if not isinstance(want, bytes) else want.decode(), got=got if not isinstance(got, bytes) else got.decode(), reason=reason)
        problems = []
        if got != want:
            problems.append(f"status {got!r}, expected {want!r}")
        if probe in T.NO_INSTANCE or probe == "fmi2FreeInstance":
            pass
        elif got == ERROR:
            texts = _error_texts(inst, mark)
            if not texts:
                problems.append("fmi2Error without a logged message")
            elif reason == "sequence" and not any("illegal call sequence" in t for t in texts):
                problems.append(f"refused, but not for the call sequence: {texts}")
            elif reason == "unsupported" and not any("not supported" in t for t in texts):
                problems.append(f"refused, but not as unsupported: {texts}")
            elif reason.startswith("variable:") and not any(reason[9:] in t for t in texts):
                problems.append(f"refusal does not name {reason[9:]}: {texts}")
            if inst.serialize() != before_blob:
                problems.append("a refused call changed the instance")
            now = identify(case)
            if now != case.base:
                problems.append(f"after the refused call the instance answers like {now}, not {case.base}")
        elif got == OK:
            after = T.NEXT_STATE.get(probe, case.base)
            now = identify(case)
            if now != after:
                problems.append(f"after the call the instance answers like {now}, expected {after}")
        if detail:
            result["detail"] = detail
        result["ok"] = not problems
        if problems:
            result["why"] = "; ".join(problems)
    finally:
        for s in list(inst.states):
            if inst.alive:
                inst.free_state(s)
        inst.free()
    return result


# -- NULL and foreign components ---------------------------------------------------------------


INSTANCE_FUNCTIONS = [f for f in FUNCTIONS if f not in T.NO_INSTANCE]


def _null_args(function: str):
    """Arguments after the component for a call whose component is invalid."""
    sig = {
        "fmi2SetDebugLogging": (1, 0, None),
        "fmi2SetupExperiment": (0, 0.0, 0.0, 0, 0.0),
        "fmi2DoStep": (0.0, H, 1),
        "fmi2SetFMUstate": (None,),
        "fmi2SerializedFMUstateSize": (None, ctypes.byref(c_size_t())),
        "fmi2SerializeFMUstate": (None, None, 0),
        "fmi2DeSerializeFMUstate": (None, 0, ctypes.byref(c_void_p())),
        "fmi2GetFMUstate": (ctypes.byref(c_void_p()),),
        "fmi2FreeFMUstate": (ctypes.byref(c_void_p()),),
        "fmi2GetDirectionalDerivative": (None, 0, None, 0, None, None),
        "fmi2SetRealInputDerivatives": (None, 0, None, None),
        "fmi2GetRealOutputDerivatives": (None, 0, None, None),
        "fmi2GetStatus": (0, ctypes.byref(c_int())),
        "fmi2GetRealStatus": (LAST_SUCCESSFUL_TIME, ctypes.byref(c_double())),
        "fmi2GetIntegerStatus": (0, ctypes.byref(c_int())),
        "fmi2GetBooleanStatus": (TERMINATED, ctypes.byref(c_int())),
        "fmi2GetStringStatus": (1, ctypes.byref(c_char_p())),
    }
    if function in sig:
        return sig[function]
    if function.startswith(("fmi2Get", "fmi2Set")) and function[7:] in ("Real", "Integer", "Boolean", "String"):
        return (uints([1]), 1, doubles([0.0]) if function.endswith("Real") else ints([0]) if not function.endswith("String") else (c_char_p * 1)())
    return ()  # Enter/Exit/Terminate/Reset/CancelStep/FreeInstance


def null_handles(lib: Library) -> list[dict]:
    out = []
    for function in INSTANCE_FUNCTIONS:
        got = lib.f[function](None, *_null_args(function))
        want = None if function == "fmi2FreeInstance" else ERROR
        out.append({"fmu": lib.model_identifier, "state": "NULL component", "function": function, "expected": want, "got": got, "ok": got == want})
    return out


def foreign_handles(lib: Library, other: Library) -> list[dict]:
    """``lib``'s functions called with a live, initialized component of ``other``: refused
    (the handle's mark is per library), and the other instance is untouched and still works."""
    out = []
    victim = other.instantiate("victim")
    victim.initialize()
    before = victim.serialize()
    for function in INSTANCE_FUNCTIONS:
        got = lib.f[function](victim.handle, *_null_args(function))
        want = None if function == "fmi2FreeInstance" else ERROR
        out.append({"fmu": lib.model_identifier, "state": f"component of {other.model_identifier}", "function": function, "expected": want, "got": got, "ok": got == want})
    untouched = victim.serialize() == before and not victim.log and victim.call("fmi2DoStep", 0.0, H, 1) == OK
    out.append({"fmu": lib.model_identifier, "state": f"component of {other.model_identifier}", "function": "(the other instance afterwards)", "expected": "unchanged, steps", "got": "unchanged, steps" if untouched else "changed", "ok": untouched})
    victim.free()
    return out


def run(fmus: list[str], foreign_only: bool = False) -> list[dict]:
    libs = [Library.open(p) for p in fmus]
    if foreign_only:
        return [r for lib in libs for other in libs if other is not lib for r in foreign_handles(lib, other)]
    results = []
    for lib in libs:
        prof = profile(lib)
        for state in STATES:
            for probe in probes(prof):
                results.append(run_case(lib, prof, state, probe))
        results += null_handles(lib)
        for other in libs:
            if other is not lib:
                results += foreign_handles(lib, other)
    return results


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("fmus", nargs="+")
    ap.add_argument("--json", help="write every case here")
    ap.add_argument("--foreign-only", action="store_true",
                    help="only each FMU's functions on the other FMUs' live components")
    args = ap.parse_args(argv)
    results = run(args.fmus, foreign_only=args.foreign_only)
    failed = [r for r in results if not r["ok"]]
    for r in failed:
        print(f"FAIL {r['fmu']} | {r['state']} | {r['function']}: {r.get('why', r)}", file=sys.stderr)
    print(f"{len(results)} cases, {len(failed)} failed")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1, default=str)
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
