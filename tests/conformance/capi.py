"""The FMI 2.0 C API of a packaged FMU, loaded directly with ctypes (no importer in between).

Every one of the 44 functions of the FMI 2.0 API (common, co-simulation, model exchange: every
FMU exports all of them) gets its exact C signature. Pointer arguments are declared ``c_void_p`` so a harness can pass NULL, a buffer, or
a ``byref`` freely; it is the harness's job to pass buffers at least as large as their counts
(a larger count than the buffer would make any C library read out of bounds).

    lib = Library.open("dist/HydraulicManipulator.fmu")      # extracts once, dlopen()s the .so
    inst = lib.instantiate("a")                              # an Instance, with its own log
    inst.call("fmi2SetupExperiment", 0, 0.0, 0.0, 0, 0.0)    # -> status int

The library is never dlclose()d: valgrind can then name our frames in its leak report, and a
stale function pointer can never be called.
"""

from __future__ import annotations

import ctypes
import itertools
import shutil
import sys
import tempfile
import zipfile
from ctypes import c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p
from dataclasses import dataclass, field
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "python"))

from hydro_pismc import model_description as mdx  # noqa: E402

OK, WARNING, DISCARD, ERROR, FATAL, PENDING = range(6)
STATUS_NAMES = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")
MODEL_EXCHANGE, CO_SIMULATION = 0, 1
# fmi2StatusKind
DO_STEP_STATUS, PENDING_STATUS, LAST_SUCCESSFUL_TIME, TERMINATED = range(4)

P = c_void_p  # every pointer argument
_LIBC = ctypes.CDLL(None)
COMPONENT = c_void_p

LOGGER = ctypes.CFUNCTYPE(None, c_void_p, c_char_p, c_int, c_char_p, c_char_p)
ALLOCATE = ctypes.CFUNCTYPE(c_void_p, c_size_t, c_size_t)
FREE = ctypes.CFUNCTYPE(None, c_void_p)
STEP_FINISHED = ctypes.CFUNCTYPE(None, c_void_p, c_int)


class CallbackFunctions(ctypes.Structure):
    _fields_ = [
        ("logger", LOGGER),
        ("allocateMemory", ALLOCATE),
        ("freeMemory", FREE),
        ("stepFinished", STEP_FINISHED),
        ("componentEnvironment", c_void_p),
    ]


# name -> (restype, argtypes): the FMI 2.0 headers (fmi2FunctionTypes.h), in the standard's order.
SIGNATURES: dict[str, tuple] = {
    # common
    "fmi2GetTypesPlatform": (c_char_p, []),
    "fmi2GetVersion": (c_char_p, []),
    "fmi2SetDebugLogging": (c_int, [COMPONENT, c_int, c_size_t, P]),
    "fmi2Instantiate": (c_void_p, [c_char_p, c_int, c_char_p, c_char_p, P, c_int, c_int]),
    "fmi2FreeInstance": (None, [COMPONENT]),
    "fmi2SetupExperiment": (c_int, [COMPONENT, c_int, c_double, c_double, c_int, c_double]),
    "fmi2EnterInitializationMode": (c_int, [COMPONENT]),
    "fmi2ExitInitializationMode": (c_int, [COMPONENT]),
    "fmi2Terminate": (c_int, [COMPONENT]),
    "fmi2Reset": (c_int, [COMPONENT]),
    "fmi2GetReal": (c_int, [COMPONENT, P, c_size_t, P]),
    "fmi2GetInteger": (c_int, [COMPONENT, P, c_size_t, P]),
    "fmi2GetBoolean": (c_int, [COMPONENT, P, c_size_t, P]),
    "fmi2GetString": (c_int, [COMPONENT, P, c_size_t, P]),
    "fmi2SetReal": (c_int, [COMPONENT, P, c_size_t, P]),
    "fmi2SetInteger": (c_int, [COMPONENT, P, c_size_t, P]),
    "fmi2SetBoolean": (c_int, [COMPONENT, P, c_size_t, P]),
    "fmi2SetString": (c_int, [COMPONENT, P, c_size_t, P]),
    "fmi2GetFMUstate": (c_int, [COMPONENT, P]),
    "fmi2SetFMUstate": (c_int, [COMPONENT, c_void_p]),
    "fmi2FreeFMUstate": (c_int, [COMPONENT, P]),
    "fmi2SerializedFMUstateSize": (c_int, [COMPONENT, c_void_p, P]),
    "fmi2SerializeFMUstate": (c_int, [COMPONENT, c_void_p, P, c_size_t]),
    "fmi2DeSerializeFMUstate": (c_int, [COMPONENT, P, c_size_t, P]),
    "fmi2GetDirectionalDerivative": (c_int, [COMPONENT, P, c_size_t, P, c_size_t, P, P]),
    # co-simulation
    "fmi2SetRealInputDerivatives": (c_int, [COMPONENT, P, c_size_t, P, P]),
    "fmi2GetRealOutputDerivatives": (c_int, [COMPONENT, P, c_size_t, P, P]),
    "fmi2DoStep": (c_int, [COMPONENT, c_double, c_double, c_int]),
    "fmi2CancelStep": (c_int, [COMPONENT]),
    "fmi2GetStatus": (c_int, [COMPONENT, c_int, P]),
    "fmi2GetRealStatus": (c_int, [COMPONENT, c_int, P]),
    "fmi2GetIntegerStatus": (c_int, [COMPONENT, c_int, P]),
    "fmi2GetBooleanStatus": (c_int, [COMPONENT, c_int, P]),
    "fmi2GetStringStatus": (c_int, [COMPONENT, c_int, P]),
    # model exchange
    "fmi2EnterEventMode": (c_int, [COMPONENT]),
    "fmi2NewDiscreteStates": (c_int, [COMPONENT, P]),
    "fmi2EnterContinuousTimeMode": (c_int, [COMPONENT]),
    "fmi2CompletedIntegratorStep": (c_int, [COMPONENT, c_int, P, P]),
    "fmi2SetTime": (c_int, [COMPONENT, c_double]),
    "fmi2SetContinuousStates": (c_int, [COMPONENT, P, c_size_t]),
    "fmi2GetDerivatives": (c_int, [COMPONENT, P, c_size_t]),
    "fmi2GetEventIndicators": (c_int, [COMPONENT, P, c_size_t]),
    "fmi2GetContinuousStates": (c_int, [COMPONENT, P, c_size_t]),
    "fmi2GetNominalsOfContinuousStates": (c_int, [COMPONENT, P, c_size_t]),
}
FUNCTIONS = tuple(SIGNATURES)
assert len(FUNCTIONS) == 44
# The common and co-simulation functions: what a Co-Simulation instance answers (the call
# matrix's rows; tests/python/test_model_exchange_matrix.py covers a Model Exchange instance).
CO_SIMULATION_FUNCTIONS = FUNCTIONS[:34]
MODEL_EXCHANGE_FUNCTIONS = FUNCTIONS[34:]


def uints(values) -> ctypes.Array:
    values = list(values)
    return (c_uint * max(1, len(values)))(*values)


def doubles(values) -> ctypes.Array:
    values = list(values)
    return (c_double * max(1, len(values)))(*values)


def ints(values) -> ctypes.Array:
    values = list(values)
    return (c_int * max(1, len(values)))(*values)


@dataclass
class LogRecord:
    status: int
    category: str
    text: str


class Library:
    """One FMU's shared library, loaded once per process."""

    _open: dict[Path, Library] = {}
    _keep: list = []  # extracted directories live as long as the process

    def __init__(self, directory: Path):
        self.directory = directory
        self.md = mdx.parse(directory / "modelDescription.xml")
        self.model_identifier = self.md.model_identifier
        self.guid = self.md.guid
        self.so_path = directory / "binaries" / "linux64" / f"{self.model_identifier}.so"
        self.dll = ctypes.CDLL(str(self.so_path))
        self.f = {}
        for name, (res, args) in SIGNATURES.items():
            fn = getattr(self.dll, name)
            fn.restype = res
            fn.argtypes = args
            self.f[name] = fn
        # One logger callback for every instance of this library; the componentEnvironment
        # (an integer id) says whose log a message belongs to.
        self.logs: dict[int, list[LogRecord]] = {}
        self._ids = itertools.count(1)
        self._logger = LOGGER(self._log)
        # The FMUs declare canNotUseMemoryManagementFunctions="true"; still, pass the real ones.
        self._alloc = ctypes.cast(_LIBC.calloc, ALLOCATE)
        self._free = ctypes.cast(_LIBC.free, FREE)
        self._step_finished = STEP_FINISHED(lambda env, status: None)
        self.unlogged = 0  # messages for an environment nobody registered
        # env -> a function called with each record, inside the logger callback (the re-entrancy
        # harness calls back into the FMU from there).
        self.hooks: dict[int, object] = {}

    @classmethod
    def open(cls, fmu: str | Path) -> Library:
        """An .fmu (extracted into a private directory) or an extracted directory."""
        fmu = Path(fmu).resolve()
        if fmu in cls._open:
            return cls._open[fmu]
        if fmu.is_dir():
            directory = fmu
        else:
            if not fmu.is_file():
                raise FileNotFoundError(f"{fmu} does not exist: package the FMUs first")
            tmp = Path(tempfile.mkdtemp(prefix="conformance_"))
            cls._keep.append(tmp)
            with zipfile.ZipFile(fmu) as z:
                z.extractall(tmp)
            directory = tmp
        lib = cls(directory)
        cls._open[fmu] = lib
        return lib

    @classmethod
    def cleanup(cls) -> None:
        for d in cls._keep:
            shutil.rmtree(d, ignore_errors=True)

    def _log(self, env, name, status, category, message):
        records = self.logs.get(env or 0)
        if records is None:
            self.unlogged += 1
            return
        record = LogRecord(int(status), (category or b"").decode("utf-8", "replace"), (message or b"").decode("utf-8", "replace"))
        records.append(record)
        hook = self.hooks.get(env or 0)
        if hook is not None:
            hook(record)

    def callbacks(self, env: int, *, logger: bool = True) -> CallbackFunctions:
        cb = CallbackFunctions()
        if logger:
            cb.logger = self._logger
        cb.allocateMemory = self._alloc
        cb.freeMemory = self._free
        cb.stepFinished = self._step_finished
        cb.componentEnvironment = env
        return cb

    def instantiate(self, name: str = "instance", *, logging_on: bool = False, guid: str | None = None,
                    kind: int = CO_SIMULATION) -> Instance:
        env = next(self._ids)
        self.logs[env] = []
        cb = self.callbacks(env)
        c = self.f["fmi2Instantiate"](
            name.encode(),
            kind,
            (self.guid if guid is None else guid).encode(),
            self.directory.as_uri().encode(),
            ctypes.byref(cb),
            0,
            1 if logging_on else 0,
        )
        inst = Instance(self, c, env, cb)
        if not c:
            inst.alive = False
        return inst

    # -- metadata ------------------------------------------------------------------------------

    def vr(self, name: str) -> int:
        return self.md.variable(name).value_reference

    def variables(self, api_type: str | None = None, causality: str | None = None):
        return [
            v
            for v in self.md.variables
            if (api_type is None or v.api_type == api_type) and (causality is None or v.causality == causality)
        ]


@dataclass
class Instance:
    """A component handle this process got from fmi2Instantiate, and its log."""

    lib: Library
    handle: int | None
    env: int
    callbacks: CallbackFunctions
    alive: bool = True
    states: list = field(default_factory=list)  # FMU states handed out and not freed

    @property
    def log(self) -> list[LogRecord]:
        return self.lib.logs[self.env]

    def call(self, function: str, *args):
        """Calls ``function(component, *args)``; the component is this instance's handle."""
        if not self.alive:
            raise RuntimeError(f"{function} on a freed instance")
        return self.lib.f[function](self.handle, *args)

    def ok(self, function: str, *args) -> None:
        status = self.call(function, *args)
        if status != OK:
            last = self.log[-1].text if self.log else "(nothing logged)"
            raise AssertionError(f"{function} returned {STATUS_NAMES[status]}: {last}")

    # -- conveniences --------------------------------------------------------------------------

    def initialize(self, reals: dict[str, float] | None = None, *, start: float = 0.0, stop: float | None = None) -> None:
        self.ok("fmi2SetupExperiment", 0, 0.0, start, 0 if stop is None else 1, 0.0 if stop is None else stop)
        if reals:
            self.set_reals(reals)
        self.ok("fmi2EnterInitializationMode")
        self.ok("fmi2ExitInitializationMode")

    def set_reals(self, values: dict[str, float]) -> int:
        vrs = [self.lib.vr(n) for n in values]
        return self.call("fmi2SetReal", uints(vrs), len(vrs), doubles(values.values()))

    def get_reals(self, names) -> tuple[int, list[float]]:
        vrs = [self.lib.vr(n) for n in names]
        out = doubles([0.0] * len(vrs))
        status = self.call("fmi2GetReal", uints(vrs), len(vrs), out)
        return status, list(out[: len(vrs)])

    def get_booleans(self, names) -> tuple[int, list[bool]]:
        vrs = [self.lib.vr(n) for n in names]
        out = ints([0] * len(vrs))
        status = self.call("fmi2GetBoolean", uints(vrs), len(vrs), out)
        return status, [bool(x) for x in out[: len(vrs)]]

    def get_state(self) -> int:
        s = c_void_p()
        self.ok("fmi2GetFMUstate", ctypes.byref(s))
        self.states.append(s.value)
        return s.value

    def free_state(self, s: int) -> None:
        p = c_void_p(s)
        self.ok("fmi2FreeFMUstate", ctypes.byref(p))
        self.states.remove(s)

    def serialize_state(self, s: int) -> bytes:
        size = c_size_t()
        self.ok("fmi2SerializedFMUstateSize", c_void_p(s), ctypes.byref(size))
        buf = ctypes.create_string_buffer(size.value)
        self.ok("fmi2SerializeFMUstate", c_void_p(s), buf, size.value)
        return buf.raw

    def serialize(self) -> bytes:
        s = self.get_state()
        try:
            return self.serialize_state(s)
        finally:
            self.free_state(s)

    def deserialize(self, blob: bytes) -> int:
        """DeSerialize into a new FMU state (returns the status; the state is kept on success)."""
        s = c_void_p()
        buf = ctypes.create_string_buffer(blob, len(blob))
        status = self.call("fmi2DeSerializeFMUstate", buf, len(blob), ctypes.byref(s))
        if status == OK:
            self.states.append(s.value)
        return status, s.value

    def free(self) -> None:
        if self.alive:
            self.lib.f["fmi2FreeInstance"](self.handle)
            self.alive = False
            self.states.clear()
        self.lib.logs.pop(self.env, None)


def errors(records: list[LogRecord]) -> list[str]:
    return [r.text for r in records if r.status == ERROR]

