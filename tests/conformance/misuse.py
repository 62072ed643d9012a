"""Randomised misuse: long random sequences of FMI calls with random and hostile arguments,
straight into the shared libraries of both FMUs (ctypes, no importer in between).

Hostile but defined: NULL pointers, zero and huge counts (always with a buffer at least as large
as the count, or NULL: a count larger than its buffer would make any C library read out of
bounds), unknown and wrong-type value references, NaN/Inf/denormal/huge values, negative, zero,
non-finite and enormous step sizes, mismatched communication points, stop times, random bytes,
damaged and foreign blobs as serialized states, FMU-state pointers of other instances and freed
ones, random category names and strings with printf directives. Component handles are only NULL
or live ones this process got from fmi2Instantiate of the same library (any other pointer is
undefined behaviour for every C API).

A shadow of every instance (its state in the standard's state machine, its time, its FMU states)
is the oracle. Checked on every call:

- the process survives (the parent runs this in a subprocess: exit by a signal is a crash);
- only fmi2OK, fmi2Warning or fmi2Error come back;
- every fmi2Error on a live instance logs an error message; every message is a safe printf
  format (each % doubled);
- a call the standard's table forbids in the shadow state is refused (fmi2Error);
- an FMU-state pointer the instance did not hand out (or freed) is never accepted; a blob that
  is damaged (bit flip, truncation, extension, random bytes, another FMU's) is never accepted;
- fmi2Instantiate returns NULL exactly when its arguments are invalid;
- values that fmi2GetReal returns with fmi2OK are finite;
- no call takes longer than HANG_S (the harness never asks for more than 10^4 RK4 sub-steps);
- sampled: a refused call leaves the serialized state byte-identical.

After a call the table allows but the FMU refused (a bad argument, or a failed computation), the
shadow re-identifies the state from outside (``matrix.identify``).

    python -m conformance.misuse --calls 100000 --seed 1 --json out/misuse.json FMU FMU
"""

from __future__ import annotations

import argparse
import ctypes
import json
import math
import os
import random
import struct
import sys
import threading
import time
import zlib
from collections import Counter, deque
from ctypes import c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p
from dataclasses import dataclass, field

from . import table as T
from .capi import DISCARD, ERROR, LAST_SUCCESSFUL_TIME, OK, WARNING, Library, doubles, ints, uints
from .matrix import Case, identify, profile

MAX_COUNT = 1 << 20  # the FMUs refuse larger counts before reading
BIG = MAX_COUNT + 1
HANG_S = 10.0
HANG_EXIT = 70
MAX_SUBSTEPS = 1e4  # the harness itself avoids steps that would take longer (legitimately)
POOL = 5  # live instances per library

INT_MIN, INT_MAX = -(2**31), 2**31 - 1
SPECIAL = [
    float("nan"),
    float("inf"),
    float("-inf"),
    0.0,
    -0.0,
    5e-324,
    -5e-324,
    1e-300,
    1.7976931348623157e308,
    -1.7976931348623157e308,
    1e300,
    -1e300,
    1e9,
    -1e9,
]
STEPS = [1e-4, 1e-4, 1e-3, 1e-6, 3.3e-5, 5e-324, 1e-300, 1e9, 1e300, 0.0, -0.0, -1e-4, float("nan"), float("inf"), float("-inf")]
# --avoid-known-hangs keeps the controller's Real values within 1e-6 <= |x| <= 1e6 and forges no
# valid-checksum controller blobs. It steered around a defect this harness found (the controller's
# initialization looped forever on a non-finite nominal model, e.g. Dm = 1e200; fixed in
# src/control/certificate.rs) and is kept for bisecting such a defect, should one come back.
KNOWN_HANGS = {"PismcController": "initialization on a non-finite nominal model (fixed)"}
CATEGORIES = [b"logStatusError", b"logStatusWarning", b"logEvents", b"logCalls"]


@dataclass
class Snap:
    """What the shadow knows about an FMU state (or a blob): None fields are unknown."""

    state: str | None
    time: float | None
    max_step: float | None


@dataclass
class Shadow:
    lib: Library
    inst: object
    prof: dict
    state: str | None = T.INSTANTIATED
    time: float | None = 0.0
    max_step: float | None = 1e-4
    live: dict = field(default_factory=dict)  # FMU-state pointer -> Snap
    freed: list = field(default_factory=list)

    def snap(self) -> Snap:
        return Snap(self.state, self.time, self.max_step)


class Failure(Exception):
    pass


class Harness:
    def __init__(self, libs: list[Library], seed: int, trace: bool = False, avoid_known_hangs: bool = False):
        self.avoid_known_hangs = avoid_known_hangs
        self.libs = libs
        self.rng = random.Random(seed)
        self.seed = seed
        self.trace = trace
        self.pool: dict[str, list[Shadow]] = {lib.model_identifier: [] for lib in libs}
        self.profiles = {lib.model_identifier: profile(lib) for lib in libs}
        self.blobs: list[tuple[str, bytes, Snap | None]] = []  # (model, bytes, known snapshot or None)
        self.valid_blobs: dict[bytes, tuple] = {}  # serialized bytes -> (model, Snap)
        self.extended_from = None  # (length, Snap) of the valid blob an extended one was made from
        self.all_states: list[int] = []  # every FMU-state pointer ever handed out (live or not)
        self.calls = 0
        self.by_function: Counter = Counter()
        self.by_status: Counter = Counter()
        self.failures: list[str] = []
        self.checks: Counter = Counter()
        self.slowest = (0.0, "")
        self.recent: deque = deque(maxlen=40)
        self.current = None
        self.current_env = 0
        self.history: dict[int, deque] = {}
        self.histories: list[dict] = []
        self.started = time.perf_counter()
        self.elapsed = 0.0
        # Preallocated buffers for huge counts (at least as large as any count passed).
        self.big_uint = (c_uint * BIG)()
        self.big_double = (c_double * BIG)()
        self.big_int = (c_int * BIG)()
        self.big_bytes = ctypes.create_string_buffer(BIG)
        self.max_step_vr = {lib.model_identifier: (lib.vr("integrator.max_step") if "integrator.max_step" in lib.md.by_name else None) for lib in libs}
        for lib in libs:
            lib.unlogged = 0

    # -- bookkeeping -----------------------------------------------------------------------------

    def fail(self, what: str) -> None:
        self.failures.append(f"call {self.calls}: {what}")
        if len(self.histories) < 5 and self.current_env:
            # the failing instance's own recent calls, with full arguments and statuses
            self.histories.append({"failure": self.failures[-1], "calls": list(self.history.get(self.current_env, []))})
        if len(self.failures) <= 20:
            print(f"FAIL (seed {self.seed}) call {self.calls}: {what}", file=sys.stderr)
            for line in list(self.recent)[-8:]:
                print(f"    {line}", file=sys.stderr)

    def invoke(self, lib: Library, function: str, *args, label: str = ""):
        self.calls += 1
        self.by_function[function] += 1
        env = self._env_of(args[0]) if args and function != "fmi2Instantiate" else 0
        desc = f"{lib.model_identifier}#{env}.{function}({label})"
        self.current_env = env
        self.recent.append(desc)
        if self.trace:
            print(f"[{self.calls}] {desc}", file=sys.stderr, flush=True)
        t0 = time.perf_counter()
        self.current = (t0, desc)
        result = lib.f[function](*args)
        self.current = None
        dt = time.perf_counter() - t0
        if dt > self.slowest[0]:
            self.slowest = (dt, desc)
        if dt > HANG_S:
            self.fail(f"{desc} took {dt:.1f} s")
        if env:
            self.history.setdefault(env, deque(maxlen=300)).append(f"[{self.calls}] {desc} -> {result}")
        if function not in ("fmi2Instantiate", "fmi2FreeInstance", "fmi2GetTypesPlatform", "fmi2GetVersion"):
            self.by_status[result] += 1
            if result not in (OK, WARNING, DISCARD, ERROR):
                self.fail(f"{desc} returned status {result}")
        return result

    def _env_of(self, handle) -> int:
        for pool in self.pool.values():
            for sh in pool:
                if sh.inst.handle == handle:
                    return sh.inst.env
        return 0

    def new_messages(self, sh: Shadow, mark: int) -> list:
        recs = sh.inst.log[mark:]
        for r in recs:
            stripped = r.text.replace("%%", "")
            if "%" in stripped:
                self.fail(f"message is not a safe printf format: {r.text[:120]!r}")
        return recs

    # -- random arguments ------------------------------------------------------------------------

    def real(self, v=None) -> float:
        r = self.rng.random()
        if r < 0.35:
            return self.rng.choice(SPECIAL)
        if r < 0.5 and v is not None and v.start not in (None, ""):
            try:
                return float(v.start)
            except ValueError:
                pass
        if r < 0.8:
            return self.rng.uniform(-2, 2)
        return self.rng.uniform(-1, 1) * 10 ** self.rng.randint(-12, 12)

    def integer(self) -> int:
        return self.rng.choice([1, 2, 3, 1, 0, 4, -1, INT_MIN, INT_MAX, self.rng.randint(INT_MIN, INT_MAX)])

    def boolean(self) -> int:
        return self.rng.choice([0, 1, 0, 1, 2, -1, INT_MAX, INT_MIN])

    def vr(self, lib: Library, api: str) -> int:
        r = self.rng.random()
        if r < 0.75:
            vs = lib.variables(api)
            if vs:
                return self.rng.choice(vs).value_reference
        if r < 0.85:
            return self.rng.choice(lib.md.variables).value_reference
        return self.rng.choice([0, 2**32 - 1, 2**31, self.rng.randrange(2**32), self.rng.randrange(1000)])

    def count(self) -> int:
        r = self.rng.random()
        if r < 0.001:
            return BIG
        if r < 0.0012:
            return MAX_COUNT
        if r < 0.1:
            return 0
        if r < 0.6:
            return 1
        return self.rng.randint(2, 12)

    def vr_array(self, lib, api, n):
        """(pointer, description) for n value references: NULL, or a buffer of >= n entries."""
        if self.rng.random() < 0.05:
            return None, "NULL"
        if n >= MAX_COUNT:
            for i in range(0, 64):
                self.big_uint[i] = self.vr(lib, api)
            return self.big_uint, f"big[{n}]"
        vals = [self.vr(lib, api) for _ in range(n)]
        if n >= 2 and self.rng.random() < 0.1:
            vals[-1] = vals[0]  # a duplicate reference
        return uints(vals), str(vals)

    def value_array(self, api, n, lib=None, vrs=None):
        if self.rng.random() < 0.05:
            return None, "NULL"
        if n >= MAX_COUNT:
            return {"Real": self.big_double, "Integer": self.big_int, "Boolean": self.big_int, "String": None}[api], "big"
        if api == "Real":
            vals = [self.real() for _ in range(n)]
            return doubles(vals), str(vals)
        if api == "Integer":
            vals = [self.integer() for _ in range(n)]
            return ints(vals), str(vals)
        if api == "Boolean":
            vals = [self.boolean() for _ in range(n)]
            return ints(vals), str(vals)
        vals = [self.rng.choice([b"x", None, b"%s%n", b""]) for _ in range(n)]
        return (c_char_p * max(1, n))(*vals), str(vals)

    def out_array(self, api, n):
        if self.rng.random() < 0.05:
            return None
        if n >= MAX_COUNT:
            return {"Real": self.big_double, "Integer": self.big_int, "Boolean": self.big_int, "String": None}[api]
        if api == "Real":
            return (c_double * max(1, n))()
        if api == "String":
            return (c_char_p * max(1, n))()
        return (c_int * max(1, n))()

    def state_ptr(self, sh: Shadow):
        """An FMU-state pointer: one of this instance's, another's, a freed one, or NULL."""
        r = self.rng.random()
        if r < 0.6 and sh.live:
            return self.rng.choice(list(sh.live))
        if r < 0.85 and self.all_states:
            return self.rng.choice(self.all_states)
        if r < 0.9 and sh.freed:
            return self.rng.choice(sh.freed)
        return None

    def blob(self, sh: Shadow):
        """(bytes, known Snap or None, may_be_valid): a serialized state to offer."""
        model = sh.lib.model_identifier
        own = [b for b in self.blobs if b[0] == model]
        foreign = [b for b in self.blobs if b[0] != model]
        r = self.rng.random()
        if r < 0.35 and own:
            _, data, snap = self.rng.choice(own)
            return data, snap, True
        if r < 0.45 and foreign:
            return self.rng.choice(foreign)[1], None, False
        if r < 0.55:
            return bytes(self.rng.randrange(256) for _ in range(self.rng.choice([1, 8, 40, 200, 2000]))), None, False
        if not own:
            return b"HPFMUST\0" + bytes(30), None, False
        _, original, original_snap = self.rng.choice(own)
        data = bytearray(original)
        kind = self.rng.randrange(5)
        if kind == 0:  # one bit flipped
            i = self.rng.randrange(len(data))
            data[i] ^= 1 << self.rng.randrange(8)
            return bytes(data), None, False
        if kind == 1:  # truncated
            return bytes(data[: self.rng.randrange(len(data))]), None, False
        if kind == 2:  # extended (cut back to its own length it is the valid blob again)
            self.extended_from = (len(data), original_snap)
            return bytes(data) + bytes(self.rng.randrange(256) for _ in range(self.rng.randint(1, 9))), None, False
        if kind == 3:  # an older (or other) format version, checksum recomputed
            version = struct.unpack_from("<I", data, 8)[0]
            struct.pack_into("<I", data, 8, self.rng.choice([version - 1, version + 1, 0, 2**32 - 1]) % 2**32)
            return _recrc(bytes(data)), None, False
        if self.avoid_known_hangs and model in KNOWN_HANGS:
            return _recrc(bytes(data[:-5]) + bytes([data[-5] ^ 0xFF]) + bytes(data[-4:])), None, True
        # payload bytes changed and the checksum recomputed: may decode to another valid state
        for _ in range(self.rng.randint(1, 4)):
            i = self.rng.randrange(40, len(data) - 4) if len(data) > 44 else 0
            data[i] = self.rng.randrange(256)
        return _recrc(bytes(data)), None, True

    # -- the instance pool ----------------------------------------------------------------------

    def instantiate(self, lib: Library, hostile: bool) -> None:
        model = lib.model_identifier
        env = next(lib._ids)
        lib.logs[env] = []
        name, guid, kind, cb, logging_on = b"fuzz", lib.guid.encode(), 1, lib.callbacks(env), self.rng.choice([0, 1, 0, 2])
        valid = True
        label = "valid"
        if hostile:
            what = self.rng.randrange(7)
            if what == 0:
                name, valid = self.rng.choice([None, b""]), False
            elif what == 1:
                name = self.rng.choice([b"%s%n%x", b"\xff\xfe", b"x" * 5000])
            elif what == 2:
                guid, valid = self.rng.choice([None, b"", b"{00000000-0000-0000-0000-000000000000}", lib.guid.encode()[:-1]]), False
            elif what == 3:
                kind, valid = self.rng.choice([0, 2, -1, 7]), False
            elif what == 4:
                cb, valid = None, False
            elif what == 5:
                cb, valid = lib.callbacks(env, logger=False), False
            else:
                other = [x for x in self.libs if x is not lib]
                if other:
                    guid, valid = other[0].guid.encode(), False
            label = f"hostile {what}"
        handle = self.invoke(
            lib,
            "fmi2Instantiate",
            name,
            kind,
            guid,
            self.rng.choice([lib.directory.as_uri().encode(), None, b"garbage"]),
            None if cb is None else ctypes.byref(cb),
            self.rng.choice([0, 1]),
            logging_on,
            label=label,
        )
        if kind == 0 and lib.md.model_exchange is not None and name and guid == lib.guid.encode() and cb is not None:
            # fmi2ModelExchange, offered by this FMU: valid if nothing else is hostile. The shadow
            # models Co-Simulation only (test_model_exchange.py covers Model Exchange), so the
            # instance is freed at once.
            valid = what not in (0, 2, 4, 5, 6) if hostile else True
            if handle:
                self.invoke(lib, "fmi2FreeInstance", handle)
                lib.logs.pop(env, None)
                if not valid:
                    self.fail(f"fmi2Instantiate({label}) returned a component")
                return
        if bool(handle) != valid:
            self.fail(f"fmi2Instantiate({label}) returned {'a component' if handle else 'NULL'}")
        if not handle:
            lib.logs.pop(env, None)
            return
        from .capi import Instance

        inst = Instance(lib, handle, env, cb)
        sh = Shadow(lib, inst, self.profiles[model])
        pool = self.pool[model]
        if len(pool) >= POOL:
            self.free(pool[0])
        pool.append(sh)

    def free(self, sh: Shadow) -> None:
        self.invoke(sh.lib, "fmi2FreeInstance", sh.inst.handle)
        sh.inst.alive = False
        sh.lib.logs.pop(sh.inst.env, None)
        self.history.pop(sh.inst.env, None)
        self.pool[sh.lib.model_identifier].remove(sh)

    # -- one random call --------------------------------------------------------------------------

    FUNCTIONS = {
        # function: weight
        "fmi2DoStep": 14,
        "fmi2SetReal": 10,
        "fmi2GetReal": 6,
        "fmi2SetInteger": 3,
        "fmi2GetInteger": 2,
        "fmi2SetBoolean": 3,
        "fmi2GetBoolean": 2,
        "fmi2GetString": 1,
        "fmi2SetString": 1,
        "fmi2SetupExperiment": 3,
        "fmi2EnterInitializationMode": 4,
        "fmi2ExitInitializationMode": 4,
        "fmi2Terminate": 1,
        "fmi2Reset": 1.5,
        "fmi2SetDebugLogging": 1.5,
        "fmi2GetFMUstate": 3,
        "fmi2SetFMUstate": 3,
        "fmi2FreeFMUstate": 2,
        "fmi2SerializedFMUstateSize": 2,
        "fmi2SerializeFMUstate": 3,
        "fmi2DeSerializeFMUstate": 4,
        "fmi2GetDirectionalDerivative": 0.5,
        "fmi2SetRealInputDerivatives": 0.5,
        "fmi2GetRealOutputDerivatives": 0.5,
        "fmi2CancelStep": 0.3,
        "fmi2GetStatus": 0.3,
        "fmi2GetRealStatus": 1,
        "fmi2GetIntegerStatus": 0.3,
        "fmi2GetBooleanStatus": 0.5,
        "fmi2GetStringStatus": 0.3,
        "fmi2GetTypesPlatform": 0.2,
        "fmi2GetVersion": 0.2,
        "fmi2FreeInstance": 0.4,
        "fmi2Instantiate": 0.6,
        "(NULL component)": 0.5,
    }

    def step(self) -> None:
        lib = self.rng.choice(self.libs)
        pool = self.pool[lib.model_identifier]
        if not pool:
            self.instantiate(lib, hostile=False)
            return
        names = list(self.FUNCTIONS)
        function = self.rng.choices(names, weights=[self.FUNCTIONS[n] for n in names])[0]
        if function == "fmi2Instantiate":
            self.instantiate(lib, hostile=self.rng.random() < 0.5)
            return
        if function in ("fmi2GetTypesPlatform", "fmi2GetVersion"):
            got = self.invoke(lib, function)
            if got != {"fmi2GetTypesPlatform": b"default", "fmi2GetVersion": b"2.0"}[function]:
                self.fail(f"{function} returned {got!r}")
            return
        if function == "(NULL component)":
            fn = self.rng.choice([f for f in T.ALLOWED if f not in T.NO_INSTANCE])
            from .matrix import _null_args

            got = self.invoke(lib, fn, None, *_null_args(fn), label="NULL")
            if fn != "fmi2FreeInstance" and got != ERROR:
                self.fail(f"{fn}(NULL) returned {got}")
            return
        sh = self.rng.choice(pool)
        if function == "fmi2FreeInstance":
            self.free(sh)
            return
        self.call_on(sh, function)

    def call_on(self, sh: Shadow, function: str) -> None:
        lib, inst, c = sh.lib, sh.inst, sh.inst.handle
        rng = self.rng
        state = sh.state
        table_refuses = state is not None and not T.allowed(function, state)
        check_unchanged = table_refuses and rng.random() < 0.03
        if check_unchanged:
            before = self.fingerprint(sh)
        mark = len(inst.log)
        post = None  # what to do with the shadow on OK
        label = ""
        if function == "fmi2DoStep":
            t = sh.time if sh.time is not None else 0.0
            r = rng.random()
            if r < 0.12:
                t = rng.choice([t + 1.0, t - 1e-3, -t - 1.0, float("nan"), float("inf"), t * (1 + 1e-12) + 1e-15, 1e300])
            h = rng.choice(STEPS) if rng.random() < 0.3 else rng.choice([1e-4, 1e-3, 5e-4, 1e-4])
            msvr = self.max_step_vr[lib.model_identifier]
            if msvr is not None and math.isfinite(h) and h > 0:
                if sh.max_step is None:  # learn it (e.g. after restoring a state of unknown content)
                    v = c_double()
                    if self.invoke(lib, "fmi2GetReal", c, uints([msvr]), 1, ctypes.byref(v), label="max_step") == OK:
                        sh.max_step = v.value
                    del inst.log[mark:]
                ms = sh.max_step
                if ms is None or (h / ms > MAX_SUBSTEPS and h / ms <= 1e8):
                    h = 1e-4 if ms is None or 1e-4 / ms <= MAX_SUBSTEPS else ms
            label = f"t={t!r}, h={h!r}"
            status = self.invoke(lib, function, c, t, h, rng.choice([0, 1]), label=label)

            def post():
                sh.time = t + h

        elif function in ("fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString"):
            api = function[7:]
            n = self.count()
            vrs, dv = self.vr_array(lib, api, n)
            vals, dvals = self.value_array(api, n)
            if self.avoid_known_hangs and api == "Real" and lib.model_identifier in KNOWN_HANGS and vals is not None and n < MAX_COUNT:
                for i in range(n):
                    x = vals[i]
                    if math.isfinite(x) and (abs(x) > 1e6 or 0 < abs(x) < 1e-6):
                        vals[i] = math.copysign(1.0, x)
                dvals = str(list(vals[:n]))
            label = f"n={n}, vr={dv}, v={dvals}" if n < 64 else f"n={n}"
            status = self.invoke(lib, function, c, vrs, n, vals, label=label)
            if status == OK and api == "Real" and self.max_step_vr[lib.model_identifier] is not None and vrs is not None and n < MAX_COUNT:
                msvr = self.max_step_vr[lib.model_identifier]
                for i in range(n):
                    if vrs[i] == msvr:
                        sh.max_step = vals[i]
        elif function in ("fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString"):
            api = function[7:]
            n = self.count()
            vrs, dv = self.vr_array(lib, api, n)
            out = self.out_array(api, n)
            label = f"n={n}, vr={dv}" if n < 64 else f"n={n}"
            status = self.invoke(lib, function, c, vrs, n, out, label=label)
            if status == OK and api == "Real" and out is not None and 0 < n < MAX_COUNT:
                bad = [out[i] for i in range(n) if not math.isfinite(out[i])]
                if bad:
                    self.fail(f"fmi2GetReal returned OK with non-finite values {bad} for {dv}")
        elif function == "fmi2SetupExperiment":
            start = rng.choice([0.0, 0.0, 1.0, -5.0, float("nan"), float("inf"), 1e300, rng.uniform(-10, 10)])
            stop_defined = rng.choice([0, 0, 1, 2])
            stop = rng.choice([start + 1.0, start + 1e-3, start - 1.0, float("nan"), float("inf"), 0.0])
            label = f"start={start}, stop={stop if stop_defined else None}"
            status = self.invoke(lib, function, c, rng.choice([0, 1]), rng.choice([1e-6, -1.0, float("nan")]), start, stop_defined, stop, label=label)

            def post():
                sh.time = start

        elif function in ("fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2CancelStep"):
            status = self.invoke(lib, function, c)
            if function == "fmi2Reset":

                def post():
                    sh.time, sh.max_step = 0.0, 1e-4

            if function == "fmi2ExitInitializationMode":
                post = None  # time stays the start time
        elif function == "fmi2SetDebugLogging":
            n = rng.choice([0, 0, 1, 2, 4, 7])
            if rng.random() < 0.001:
                n = BIG
                cats = None
            else:
                pool = CATEGORIES + [b"logAll", b"", None, b"%s%n%x%%", b"\xff\x00", b"x" * 3000, bytes(rng.randrange(1, 256) for _ in range(20))]
                cats = (c_char_p * max(1, n))(*[rng.choice(pool) for _ in range(n)]) if rng.random() > 0.03 else None
            status = self.invoke(lib, function, c, rng.choice([0, 1, 2]), n, cats, label=f"n={n}")
        elif function == "fmi2GetFMUstate":
            slot_value = rng.choice([None, None, self.state_ptr(sh)])
            slot = c_void_p(slot_value)
            use_null_slot = rng.random() < 0.05
            status = self.invoke(lib, function, c, None if use_null_slot else ctypes.byref(slot), label=f"slot={'NULL' if use_null_slot else slot_value}")
            if status == OK:
                if use_null_slot:
                    self.fail("fmi2GetFMUstate(NULL) accepted")
                elif slot_value is not None and slot_value not in sh.live:
                    self.fail("fmi2GetFMUstate overwrote a state this instance does not own")
                else:
                    sh.live[slot.value] = sh.snap()
                    self.all_states.append(slot.value)
        elif function == "fmi2SetFMUstate":
            ptr = self.state_ptr(sh)
            status = self.invoke(lib, function, c, c_void_p(ptr), label=f"state={ptr}")
            if status == OK:
                if ptr not in sh.live:
                    self.fail(f"fmi2SetFMUstate accepted a state it does not own ({ptr})")
                else:
                    snap = sh.live[ptr]

                    def post():
                        sh.state, sh.time, sh.max_step = snap.state, snap.time, snap.max_step

        elif function == "fmi2FreeFMUstate":
            ptr = self.state_ptr(sh)
            slot = c_void_p(ptr)
            use_null_slot = rng.random() < 0.05
            status = self.invoke(lib, function, c, None if use_null_slot else ctypes.byref(slot), label=f"state={ptr}")
            if status == OK:
                if use_null_slot or (ptr is not None and ptr not in sh.live):
                    self.fail(f"fmi2FreeFMUstate accepted {ptr} (slot {'NULL' if use_null_slot else 'valid'})")
                elif ptr is not None:
                    del sh.live[ptr]
                    sh.freed.append(ptr)
                    if slot.value is not None:
                        self.fail("fmi2FreeFMUstate did not set the state to NULL")
        elif function == "fmi2SerializedFMUstateSize":
            ptr = self.state_ptr(sh)
            size = c_size_t(0)
            null = rng.random() < 0.05
            status = self.invoke(lib, function, c, c_void_p(ptr), None if null else ctypes.byref(size), label=f"state={ptr}")
            if status == OK and (null or ptr not in sh.live):
                self.fail(f"fmi2SerializedFMUstateSize accepted state {ptr} / NULL size")
        elif function == "fmi2SerializeFMUstate":
            ptr = self.state_ptr(sh)
            r = rng.random()
            if r < 0.7:
                n = rng.choice([2000, 4000, 600, 100, 0])
            elif r < 0.72:
                n = BIG
            else:
                n = rng.randrange(0, 3000)
            buf = self.big_bytes if n >= MAX_COUNT else (ctypes.create_string_buffer(max(1, n)) if rng.random() > 0.05 else None)
            status = self.invoke(lib, function, c, c_void_p(ptr), buf, n, label=f"state={ptr}, size={n}")
            if status == OK:
                if ptr not in sh.live or buf is None:
                    self.fail(f"fmi2SerializeFMUstate accepted state {ptr}, buffer {buf is not None}")
                else:
                    # the length is in the header: magic 8, version 4, guid 2+g, payload 8+p, crc 4
                    raw = bytes(buf.raw[: min(n, 65536)])
                    g = struct.unpack_from("<H", raw, 12)[0]
                    p = struct.unpack_from("<Q", raw, 14 + g)[0]
                    total = 14 + g + 8 + p + 4
                    blob = raw[:total]
                    if blob[:8] != b"HPFMUST\0" or zlib.crc32(blob[:-4]) != struct.unpack("<I", blob[-4:])[0]:
                        self.fail("fmi2SerializeFMUstate wrote an inconsistent blob")
                    else:
                        entry = (lib.model_identifier, blob, sh.live[ptr])
                        if len(self.blobs) < 200:
                            self.blobs.append(entry)
                        else:
                            old = self.blobs[rng.randrange(200)]
                            self.valid_blobs.pop(old[1], None)
                            self.blobs[self.blobs.index(old)] = entry
                        self.valid_blobs[blob] = (lib.model_identifier, sh.live[ptr])
        elif function == "fmi2DeSerializeFMUstate":
            self.extended_from = None
            data, snap, may_be_valid = self.blob(sh)
            r = rng.random()
            size = len(data)
            if r < 0.05:
                size = rng.randrange(len(data) + 1) if data else 0
            elif r < 0.06:
                size = BIG
            if size >= MAX_COUNT:
                buf = self.big_bytes
            else:
                buf = ctypes.create_string_buffer(data, max(size, len(data), 1)) if rng.random() > 0.03 else None
            slot_value = rng.choice([None, None, self.state_ptr(sh)])
            slot = c_void_p(slot_value)
            use_null_slot = rng.random() < 0.03
            status = self.invoke(lib, function, c, buf, size, None if use_null_slot else ctypes.byref(slot), label=f"{len(data)} bytes, size={size}, known={snap is not None}")
            if status == OK:
                # What the FMU was shown: the first `size` bytes (e.g. an extended blob cut back
                # to its original length is a valid blob again).
                shown = data[:size] if buf is not None and size < MAX_COUNT and size <= len(data) else None
                known = self.valid_blobs.get(shown) if shown is not None else None
                if known is not None and known[0] == lib.model_identifier:
                    snap, may_be_valid, intact = known[1], True, True
                elif self.extended_from is not None and shown is not None and len(shown) == self.extended_from[0]:
                    snap, may_be_valid, intact = self.extended_from[1], True, True
                else:
                    intact = shown == data
                if use_null_slot or (slot_value is not None and slot_value not in sh.live):
                    self.fail("fmi2DeSerializeFMUstate wrote into a state it does not own / a NULL slot")
                elif not (may_be_valid and intact):
                    self.fail(f"fmi2DeSerializeFMUstate accepted a damaged blob ({len(data)} bytes, size {size})")
                else:
                    sh.live[slot.value] = snap if snap is not None else Snap(None, None, None)
                    self.all_states.append(slot.value)
                    self.checks["damaged blobs that decoded to a valid state"] += snap is None
        elif function in ("fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives"):
            n = self.count() if rng.random() < 0.5 else 0
            vrs, _ = self.vr_array(lib, "Real", n)
            if function == "fmi2GetDirectionalDerivative":
                seed = self.out_array("Real", n)
                status = self.invoke(lib, function, c, vrs, n, vrs, n, seed, self.out_array("Real", n))
                # A provider answers when every reference is both an unknown and a known (a
                # continuous state: an output that is a state) and the seeds are finite.
                states = {v.value_reference for v in lib.md.states()}
                valid = n == 0 or (vrs is not None and seed is not None and n < MAX_COUNT
                                   and all(vrs[i] in states for i in range(n))
                                   and all(math.isfinite(seed[i]) for i in range(n)))
                if status == OK and not (T.unsupported(function, lib.md.co_simulation) is False and valid):
                    self.fail(f"{function} returned OK for a call it must refuse (n = {n})")
            else:
                order = self.out_array("Integer", n)
                status = self.invoke(lib, function, c, vrs, n, order, self.out_array("Real", n))
                if status == OK:
                    self.fail(f"{function} (unsupported) returned OK")
        elif function in ("fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus", "fmi2GetStringStatus"):
            kind = rng.choice([0, 1, 2, 3, 2, 3, -1, 99])
            out = {"fmi2GetRealStatus": c_double(), "fmi2GetStringStatus": c_char_p()}.get(function, c_int())
            null = rng.random() < 0.05
            status = self.invoke(lib, function, c, kind, None if null else ctypes.byref(out), label=f"kind={kind}")
            if status == OK and function == "fmi2GetRealStatus" and sh.time is not None and out.value != sh.time:
                self.fail(f"fmi2GetRealStatus(lastSuccessfulTime) = {out.value}, shadow {sh.time}")
        else:
            raise KeyError(function)

        msgs = self.new_messages(sh, mark)
        errors = [m for m in msgs if m.status == ERROR]
        if status == ERROR and not errors:
            self.fail(f"{function}({label}) returned fmi2Error without logging why")
        if status == DISCARD and not any(m.status == DISCARD for m in msgs):
            self.fail(f"{function}({label}) returned fmi2Discard without logging why")
        del inst.log[:]  # keep memory bounded
        if table_refuses:
            self.checks["calls the table forbids"] += 1
            if status != ERROR:
                self.fail(f"{function} returned {status} in state {state}: the table forbids it")
            elif any("illegal call sequence" in m.text for m in errors):
                # (a bad argument may be reported first: either reason is an fmi2Error)
                self.checks["... refused naming the call sequence"] += 1
            if check_unchanged:
                self.checks["refused calls checked byte-identical"] += 1
                if self.fingerprint(sh) != before:
                    self.fail(f"a refused {function} changed the instance")
            return
        if status == DISCARD and function == "fmi2DoStep":
            # The standard's transition: a discarded step leaves the slave in stepFailed.
            sh.state = T.STEP_FAILED if state == T.STEP_COMPLETE else None
            self.checks["steps discarded (stepFailed)"] += 1
            return
        if status in (OK, WARNING):
            if state is not None and function in T.NEXT_STATE:
                sh.state = T.NEXT_STATE[function]
            if post is not None:
                post()
            if function == "fmi2SetFMUstate" and sh.state is None:
                self.resync(sh)
        elif status == ERROR and function in ("fmi2DoStep", "fmi2ExitInitializationMode", "fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2Terminate", "fmi2Reset", "fmi2EnterInitializationMode") or state is None:
            # Allowed, but refused: a bad argument (nothing changed) or a failed computation
            # (error state). Ask the instance.
            self.resync(sh)

    def fingerprint(self, sh: Shadow) -> bytes | None:
        lib, c = sh.lib, sh.inst.handle
        s = c_void_p()
        self.invoke(lib, "fmi2GetFMUstate", c, ctypes.byref(s), label="fingerprint")
        size = c_size_t()
        self.invoke(lib, "fmi2SerializedFMUstateSize", c, s, ctypes.byref(size), label="fingerprint")
        buf = ctypes.create_string_buffer(size.value)
        self.invoke(lib, "fmi2SerializeFMUstate", c, s, buf, size.value, label="fingerprint")
        self.invoke(lib, "fmi2FreeFMUstate", c, ctypes.byref(s), label="fingerprint")
        del sh.inst.log[:]
        return buf.raw

    def resync(self, sh: Shadow) -> None:
        self.checks["states re-identified"] += 1
        case = Case(sh.lib, sh.prof, sh.inst, sh.state or "unknown")
        state = identify(case, lambda f, *a: self.invoke(sh.lib, f, sh.inst.handle, *a, label="resync"))
        if state == T.TERMINATED:
            # The identifying calls answer alike in stepFailed and terminated; fmi2Terminate
            # tells them apart (refused in terminated, allowed in stepFailed, which it leaves
            # for terminated), so afterwards the instance is in terminated either way.
            self.invoke(sh.lib, "fmi2Terminate", sh.inst.handle, label="resync")
        if state == "unknown" and self.trace:
            print(f"    unidentified: {[r.text for r in sh.inst.log[-3:]]}", file=sys.stderr)
        sh.state = None if state == "unknown" else state
        if sh.state in (T.STEP_COMPLETE, T.TERMINATED):
            t = c_double()
            self.invoke(sh.lib, "fmi2GetRealStatus", sh.inst.handle, LAST_SUCCESSFUL_TIME, ctypes.byref(t), label="resync")
            sh.time = t.value
        elif sh.state == T.ERROR:
            sh.time = None
        del sh.inst.log[:]
        if state == "unknown":
            self.checks["states not identified"] += 1

    def watchdog(self, json_path: str | None) -> None:
        """A call still running after HANG_S is a hang: report it and exit with HANG_EXIT."""

        def watch():
            while True:
                time.sleep(0.5)
                cur = self.current
                if cur is not None and time.perf_counter() - cur[0] > HANG_S:
                    msg = f"hang: {cur[1]} still running after {HANG_S:.0f} s (call {self.calls}, seed {self.seed})"
                    print(msg, file=sys.stderr, flush=True)
                    if json_path:
                        self.elapsed = time.perf_counter() - self.started
                        s = self.summary()
                        s["failures"] += 1
                        s["failure_list"].append(msg)
                        s["hang"] = msg
                        s["failure_histories"] = [{"failure": msg, "calls": list(self.history.get(self.current_env, []))}]
                        with open(json_path, "w") as f:
                            json.dump(s, f, indent=1)
                    os._exit(HANG_EXIT)

        threading.Thread(target=watch, daemon=True).start()

    def run(self, calls: int, progress: int = 0) -> None:
        started = self.started = time.perf_counter()
        while self.calls < calls:
            self.step()
            if progress and self.calls // progress != (self.calls - 1) // progress:
                print(f"  {self.calls} calls, {len(self.failures)} failures, {time.perf_counter() - started:.0f} s", file=sys.stderr, flush=True)
        self.elapsed = time.perf_counter() - started
        for pool in self.pool.values():
            for sh in list(pool):
                self.free(sh)

    def summary(self) -> dict:
        return {
            "seed": self.seed,
            "calls": self.calls,
            "failures": len(self.failures),
            "failure_list": self.failures[:50],
            "failure_histories": self.histories,
            "elapsed_s": round(self.elapsed, 2),
            "by_function": dict(self.by_function.most_common()),
            "by_status": {({0: "OK", 1: "Warning", 3: "Error"}.get(k, str(k))): v for k, v in self.by_status.items()},
            "checks": dict(self.checks),
            "slowest_call": {"seconds": round(self.slowest[0], 4), "call": self.slowest[1]},
        }


def _recrc(blob: bytes) -> bytes:
    body = blob[:-4]
    return body + struct.pack("<I", zlib.crc32(body))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("fmus", nargs="+")
    ap.add_argument("--calls", type=int, default=100_000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json")
    ap.add_argument("--trace", action="store_true", help="print every call to stderr (to find the last call before a crash)")
    ap.add_argument("--progress", type=int, default=0)
    ap.add_argument(
        "--avoid-known-hangs",
        action="store_true",
        help="keep the controller's Real values within 1e-6 <= |x| <= 1e6 (see KNOWN_HANGS)",
    )
    args = ap.parse_args(argv)
    import faulthandler

    faulthandler.enable()
    h = Harness([Library.open(p) for p in args.fmus], args.seed, trace=args.trace, avoid_known_hangs=args.avoid_known_hangs)
    h.watchdog(args.json)
    h.run(args.calls, args.progress)
    s = h.summary()
    print(f"seed {s['seed']}: {s['calls']} calls in {s['elapsed_s']} s, {s['failures']} failures; statuses {s['by_status']}; checks {s['checks']}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(s, f, indent=1)
    return 1 if h.failures else 0


if __name__ == "__main__":
    raise SystemExit(main())
