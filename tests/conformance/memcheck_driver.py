"""What runs under valgrind (see memcheck.py): instantiate/free cycles of both FMUs with work in
between. The shared libraries stay loaded (ctypes, never dlclose()d), so valgrind names their
frames in its report.

    python -m conformance.memcheck_driver cycles 10000 dist/HydraulicManipulator.fmu dist/PismcController.fmu
"""

from __future__ import annotations

import ctypes
import sys
from ctypes import c_size_t, c_void_p

from .capi import ERROR, OK, Library, doubles, uints

H = 1e-4


def must(status, what):
    if status != OK:
        raise SystemExit(f"{what} returned {status}")


def cycle(lib: Library, k: int, full: bool) -> None:
    inst = lib.instantiate(f"cycle{k}", logging_on=(k % 7 == 0))
    f, c = lib.f, inst.handle
    if k % 5 == 0:
        cats = (ctypes.c_char_p * 2)(b"logEvents", b"logCalls")
        must(f["fmi2SetDebugLogging"](c, 1, 2, cats), "fmi2SetDebugLogging")
    must(f["fmi2SetupExperiment"](c, 0, 0.0, 0.0, 1, 10.0), "fmi2SetupExperiment")
    inputs = [v.value_reference for v in lib.variables("Real", "input")][:3]
    outputs = [v.value_reference for v in lib.variables("Real", "output")]
    # a refused call (its error message is built, logged and freed)
    if f["fmi2SetReal"](c, uints([inputs[0]]), 1, doubles([float("nan")])) != ERROR:
        raise SystemExit("a NaN input was accepted")
    state = c_void_p()
    if full:
        must(f["fmi2EnterInitializationMode"](c), "enter")
        must(f["fmi2ExitInitializationMode"](c), "exit")
        for n in range(3):
            must(f["fmi2SetReal"](c, uints(inputs), len(inputs), doubles([0.1 * n] * len(inputs))), "fmi2SetReal")
            must(f["fmi2DoStep"](c, n * H, H, 1), "fmi2DoStep")
        out = doubles([0.0] * len(outputs))
        must(f["fmi2GetReal"](c, uints(outputs), len(outputs), out), "fmi2GetReal")
        bools = [v.value_reference for v in lib.variables("Boolean")]
        if bools:
            must(f["fmi2GetBoolean"](c, uints(bools), len(bools), (ctypes.c_int * len(bools))()), "fmi2GetBoolean")
    must(f["fmi2GetFMUstate"](c, ctypes.byref(state)), "fmi2GetFMUstate")
    must(f["fmi2GetFMUstate"](c, ctypes.byref(state)), "fmi2GetFMUstate (overwrite)")
    size = c_size_t()
    must(f["fmi2SerializedFMUstateSize"](c, state, ctypes.byref(size)), "size")
    buf = ctypes.create_string_buffer(size.value)
    must(f["fmi2SerializeFMUstate"](c, state, buf, size.value), "serialize")
    copy = c_void_p()
    must(f["fmi2DeSerializeFMUstate"](c, buf, size.value, ctypes.byref(copy)), "deserialize")
    must(f["fmi2SetFMUstate"](c, copy), "fmi2SetFMUstate")
    # a damaged blob is refused
    buf[size.value // 2] = bytes([buf.raw[size.value // 2] ^ 1])
    junk = c_void_p()
    if f["fmi2DeSerializeFMUstate"](c, buf, size.value, ctypes.byref(junk)) != ERROR:
        raise SystemExit("a damaged blob was accepted")
    must(f["fmi2FreeFMUstate"](c, ctypes.byref(copy)), "free state")
    if k % 3:
        must(f["fmi2FreeFMUstate"](c, ctypes.byref(state)), "free state")
    # else: left for fmi2FreeInstance to free
    if full and k % 4 == 0:
        must(f["fmi2Terminate"](c), "terminate")
        must(f["fmi2Reset"](c), "reset")
    inst.free()


def cycles(n: int, fmus: list[str]) -> None:
    libs = [Library.open(p) for p in fmus]
    for k in range(n):
        for lib in libs:
            # The plant initializes and steps every cycle; the controller (whose initialization
            # designs the controller, ~0.5 ms natively) every tenth.
            full = lib.model_identifier != "PismcController" or k % 10 == 0
            cycle(lib, k, full)
    print(f"{n} cycles of {len(libs)} FMUs done")


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[0] == "cycles":
        cycles(int(argv[1]), argv[2:])
        return 0
    raise SystemExit(f"unknown mode {argv[0]}")


if __name__ == "__main__":
    raise SystemExit(main())
