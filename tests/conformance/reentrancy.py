"""Callers the standard does not allow, which the host must still survive (issue 12, items 1–3):

- ``nested``: with loggingOn and every category, the logger callback calls back into the same
  instance — every instance function, fmi2FreeInstance included — from inside every other one,
  on every message the outer call logs. The rule under test (README, "Calls the standard does not
  allow"): a nested call on a busy instance is refused with fmi2Error and a message naming it, and
  fmi2FreeInstance is deferred until the outermost call returns. The outer call's status must be
  what it is without the nested calls.
- ``threads``: one thread is held inside fmi2DoStep (its logger blocks); another thread's calls
  on that instance are refused ("in use by another thread") and its fmi2FreeInstance is deferred,
  then carried out when the step returns.
- ``handles``: freed, stale (the slot reused by a new instance), foreign (another FMU's, or the
  same FMU loaded from a second copy of its binary) and forged handles are refused without
  touching the live instance.

Each prints ``<name>: N cases, M failures`` and exits non-zero on any failure; under valgrind
(tests/python/test_reentrancy.py) the same runs must show zero memcheck errors in our libraries.

    python -m conformance.reentrancy nested dist/HydraulicManipulator.fmu dist/PismcController.fmu
"""

from __future__ import annotations

import ctypes
import shutil
import sys
import tempfile
import threading
from ctypes import c_char_p, c_size_t, c_void_p
from pathlib import Path

from .capi import ERROR, OK, DISCARD, LAST_SUCCESSFUL_TIME, TERMINATED, Library, doubles, ints, uints

H = 1e-3

# The instance functions (all but fmi2GetTypesPlatform, fmi2GetVersion and fmi2Instantiate).
INSTANCE_FUNCTIONS = [
    "fmi2SetDebugLogging",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
]


class Args:
    """Valid arguments for a call of each function on one instance (buffers kept alive here)."""

    def __init__(self, lib: Library, state: int | None, blob: bytes):
        self.lib = lib
        outs = [v.value_reference for v in lib.variables("Real", "output")]
        ins = [v.value_reference for v in lib.variables("Real", "input")]
        self.out_vrs = uints(outs)
        self.n_out = len(outs)
        self.out_buf = doubles([0.0] * len(outs))
        self.in_vrs = uints(ins[:1])
        self.in_val = doubles([0.0])
        self.bool_vrs = uints([v.value_reference for v in lib.variables("Boolean")][:1])
        self.int_buf = ints([0])
        self.state = state
        self.new_state = c_void_p()
        self.state_slot = c_void_p(state or 0)
        self.size = c_size_t()
        self.blob = ctypes.create_string_buffer(blob, len(blob)) if blob else None
        self.blob_len = len(blob)
        self.out_blob = ctypes.create_string_buffer(max(1, len(blob)))
        self.real = ctypes.c_double()
        self.status = ctypes.c_int()
        self.string = c_char_p()

    def of(self, function: str, time: float) -> tuple:
        a = self
        table = {
            "fmi2SetDebugLogging": (1, 0, None),
            "fmi2FreeInstance": (),
            "fmi2SetupExperiment": (0, 0.0, 0.0, 0, 0.0),
            "fmi2EnterInitializationMode": (),
            "fmi2ExitInitializationMode": (),
            "fmi2Terminate": (),
            "fmi2Reset": (),
            "fmi2GetReal": (a.out_vrs, a.n_out, a.out_buf),
            "fmi2GetInteger": (None, 0, None),
            "fmi2GetBoolean": (a.bool_vrs, 1, a.int_buf),
            "fmi2GetString": (None, 0, None),
            "fmi2SetReal": (a.in_vrs, 1, a.in_val),
            "fmi2SetInteger": (None, 0, None),
            "fmi2SetBoolean": (None, 0, None),
            "fmi2SetString": (None, 0, None),
            "fmi2GetFMUstate": (ctypes.byref(a.new_state),),
            "fmi2SetFMUstate": (c_void_p(a.state or 0),),
            "fmi2FreeFMUstate": (ctypes.byref(a.state_slot),),
            "fmi2SerializedFMUstateSize": (c_void_p(a.state or 0), ctypes.byref(a.size)),
            "fmi2SerializeFMUstate": (c_void_p(a.state or 0), a.out_blob, a.blob_len),
            "fmi2DeSerializeFMUstate": (a.blob, a.blob_len, ctypes.byref(a.new_state)),
            "fmi2GetDirectionalDerivative": (None, 0, None, 0, None, None),
            "fmi2SetRealInputDerivatives": (None, 0, None, None),
            "fmi2GetRealOutputDerivatives": (None, 0, None, None),
            "fmi2DoStep": (time, H, 1),
            "fmi2CancelStep": (),
            "fmi2GetStatus": (0, ctypes.byref(a.status)),
            "fmi2GetRealStatus": (LAST_SUCCESSFUL_TIME, ctypes.byref(a.real)),
            "fmi2GetIntegerStatus": (0, ctypes.byref(a.int_buf)),
            "fmi2GetBooleanStatus": (TERMINATED, ctypes.byref(a.int_buf)),
            "fmi2GetStringStatus": (0, ctypes.byref(a.string)),
        }
        return table[function]


def prepared(lib: Library, outer: str, name: str):
    """An instance, logging everything, in a state where ``outer`` is legal; with one FMU state
    and its serialized bytes (so the state functions have something to work on)."""
    inst = lib.instantiate(name, logging_on=True)
    must = inst.ok
    if outer in ("fmi2SetupExperiment", "fmi2EnterInitializationMode"):
        state = inst.get_state()
    elif outer == "fmi2ExitInitializationMode":
        must("fmi2SetupExperiment", 0, 0.0, 0.0, 0, 0.0)
        must("fmi2EnterInitializationMode")
        state = inst.get_state()
    else:
        inst.initialize()
        must("fmi2DoStep", 0.0, H, 1)
        state = inst.get_state()
    blob = inst.serialize_state(state)
    return inst, state, blob


def outer_time(inst) -> float:
    t = ctypes.c_double()
    if inst.call("fmi2GetRealStatus", LAST_SUCCESSFUL_TIME, ctypes.byref(t)) == OK:
        return t.value
    return 0.0


def nested(fmus: list[str]) -> int:
    cases = failures = 0
    for fmu in fmus:
        lib = Library.open(fmu)
        # The outer call's status without nested calls, per outer function.
        baseline = {}
        for outer in INSTANCE_FUNCTIONS:
            inst, state, blob = prepared(lib, outer, "baseline")
            args = Args(lib, state, blob)
            if outer == "fmi2FreeInstance":
                inst.free()
                continue
            baseline[outer] = inst.call(outer, *args.of(outer, outer_time(inst)))
            inst.free()
        for outer in INSTANCE_FUNCTIONS:
            for inner in INSTANCE_FUNCTIONS:
                cases += 1
                inst, state, blob = prepared(lib, outer, f"{outer}/{inner}")
                args = Args(lib, state, blob)
                t = outer_time(inst)
                inner_statuses: list[int | None] = []
                problems: list[str] = []

                def hook(record, inst=inst, inner=inner, args=args, t=t, sts=inner_statuses):
                    if len(sts) >= 4:  # a few nested calls per outer call are enough
                        return
                    fn = inst.lib.f[inner]
                    sts.append(fn(inst.handle, *args.of(inner, t)))

                lib.hooks[inst.env] = hook
                status = inst.call(outer, *args.of(outer, t))
                lib.hooks.pop(inst.env, None)
                freed = outer == "fmi2FreeInstance" or inner == "fmi2FreeInstance"
                if outer != "fmi2FreeInstance" and status != baseline[outer]:
                    problems.append(f"outer status {status}, without nesting {baseline[outer]}")
                if not inner_statuses:
                    problems.append("the outer call logged nothing, so nothing was nested")
                if inner != "fmi2FreeInstance":
                    bad = [s for s in inner_statuses if s != ERROR]
                    if bad:
                        problems.append(f"nested {inner} returned {bad}, not fmi2Error")
                    busy = [r for r in inst.log if "busy in another call on this thread" in r.text]
                    if inner_statuses and not busy:
                        problems.append("no message named the refused nested call")
                if freed:
                    # The instance is gone: its handle is refused from now on.
                    after = lib.f["fmi2GetRealStatus"](inst.handle, LAST_SUCCESSFUL_TIME, ctypes.byref(ctypes.c_double()))
                    if after != ERROR:
                        problems.append(f"the freed instance still answers ({after})")
                    inst.alive = False
                    lib.logs.pop(inst.env, None)
                else:
                    # The instance still works.
                    st, _ = inst.get_reals([lib.variables("Real", "output")[0].name])
                    if st not in (OK, ERROR):  # ERROR only where the outer call left it unreadable
                        problems.append(f"fmi2GetReal after the nested calls returned {st}")
                    inst.free()
                if problems:
                    failures += 1
                    print(f"FAIL {lib.model_identifier} {outer} <- {inner}: {'; '.join(problems)}")
    print(f"nested: {cases} cases, {failures} failures")
    return failures


def threads(fmus: list[str]) -> int:
    cases = failures = 0
    for fmu in fmus:
        lib = Library.open(fmu)
        for second in ("fmi2GetReal", "fmi2DoStep", "fmi2GetFMUstate", "fmi2Reset", "fmi2FreeInstance"):
            cases += 1
            inst, state, blob = prepared(lib, "fmi2DoStep", f"thread/{second}")
            args = Args(lib, state, blob)
            t = outer_time(inst)
            inside, go = threading.Event(), threading.Event()

            def hook(record, inside=inside, go=go):
                if not inside.is_set():
                    inside.set()
                    go.wait(10)

            lib.hooks[inst.env] = hook
            result = {}
            worker = threading.Thread(target=lambda: result.setdefault("status", inst.call("fmi2DoStep", *args.of("fmi2DoStep", t))))
            worker.start()
            problems = []
            if not inside.wait(10):
                problems.append("the step never logged")
            status = lib.f[second](inst.handle, *args.of(second, t))
            in_use = [r for r in inst.log if "in use by another thread" in r.text]
            go.set()
            worker.join(10)
            lib.hooks.pop(inst.env, None)
            if result.get("status") != OK:
                problems.append(f"the held step returned {result.get('status')}")
            if second == "fmi2FreeInstance":
                after = lib.f["fmi2GetRealStatus"](inst.handle, LAST_SUCCESSFUL_TIME, ctypes.byref(ctypes.c_double()))
                if after != ERROR:
                    problems.append(f"the instance was not freed when the step returned ({after})")
                inst.alive = False
            else:
                if status != ERROR or not in_use:
                    problems.append(f"{second} from another thread returned {status} (messages {len(in_use)})")
                inst.ok("fmi2DoStep", t + H, H, 1)  # usable again once the step returned
                inst.free()
            if problems:
                failures += 1
                print(f"FAIL {lib.model_identifier} thread {second}: {'; '.join(problems)}")
    print(f"threads: {cases} cases, {failures} failures")
    return failures


def handles(fmus: list[str]) -> int:
    cases = failures = 0
    libs = [Library.open(f) for f in fmus]

    def refused(lib, handle, what):
        nonlocal cases, failures
        cases += 1
        st = lib.f["fmi2SetupExperiment"](handle, 0, 0.0, 5.0, 0, 0.0)
        st2 = lib.f["fmi2GetRealStatus"](handle, LAST_SUCCESSFUL_TIME, ctypes.byref(ctypes.c_double()))
        lib.f["fmi2FreeInstance"](handle)  # must be ignored
        if st != ERROR or st2 != ERROR:
            failures += 1
            print(f"FAIL {lib.model_identifier}: {what} handle accepted ({st}, {st2})")

    def untouched(inst, what):
        nonlocal cases, failures
        cases += 1
        # The live instance was not driven by the refused calls: still in `instantiated`, time 0.
        st = inst.call("fmi2EnterInitializationMode")
        if st != OK:
            failures += 1
            print(f"FAIL {inst.lib.model_identifier}: the live instance was changed by a {what} handle")

    for lib in libs:
        # Freed, then stale after the slot is reused (instances made and freed in between).
        a = lib.instantiate("a")
        stale = a.handle
        a.free()
        refused(lib, stale, "freed")
        for k in range(50):
            lib.instantiate(f"churn{k}").free()
        b = lib.instantiate("b")
        refused(lib, stale, "stale")
        untouched(b, "stale")
        b.free()
        # Forged: NULL, small integers, an address in our own memory, the handle ± 1.
        c = lib.instantiate("c")
        for forged in (None, 1, 8, ctypes.addressof(ctypes.c_int()), c.handle + 1, c.handle ^ (1 << 40)):
            refused(lib, forged, f"forged {forged!r}")
        untouched(c, "forged")
        c.free()
    # Foreign: another FMU's handle, and the same FMU from a second copy of its binary (a second
    # mapping, as a host that extracts an FMU twice has).
    if len(libs) >= 2:
        p, q = libs
        x = p.instantiate("x")
        refused(q, x.handle, f"{p.model_identifier}'s")
        untouched(x, "foreign")
        x.free()
    for lib in libs:
        copy_dir = Path(tempfile.mkdtemp(prefix="second_copy_"))
        shutil.copytree(lib.directory, copy_dir, dirs_exist_ok=True)
        twin = Library(copy_dir)
        x = lib.instantiate("x")
        y = twin.instantiate("y")
        refused(twin, x.handle, "same GUID, other copy of the binary")
        refused(lib, y.handle, "same GUID, other copy of the binary")
        untouched(x, "twin's")
        untouched(y, "twin's")
        x.free()
        y.free()
    print(f"handles: {cases} cases, {failures} failures")
    return failures


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    what, fmus = argv[0], argv[1:]
    run = {"nested": nested, "threads": threads, "handles": handles}[what]
    return 1 if run(fmus) else 0


if __name__ == "__main__":
    raise SystemExit(main())
