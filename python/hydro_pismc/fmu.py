"""Open an FMI 2.0 Co-Simulation FMU with fmpy and talk to it by variable name.

    from hydro_pismc.fmu import Fmu

    with Fmu("dist/HydraulicManipulator.fmu") as plant:
        plant.initialize({"payload": 10.0, "theta0[2]": -1.5708})
        plant.set({"u[1]": 0.5})
        plant.step(1e-4)
        theta = plant.get("theta[1]", "theta[2]", "theta[3]")

Names map to value references through the FMU's own modelDescription.xml; every fmpy call that
returns fmi2Error raises ``fmpy.fmi1.FMICallException`` (fmpy's behaviour, kept as is). The tests
and the closed-loop co-simulation use this module.
"""

from __future__ import annotations

import ctypes
import shutil
import tempfile
import weakref
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path

import fmpy
from fmpy.fmi2 import FMU2Model, FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

from . import model_description as mdx

# (instance name, status, category, message): what a Python logger receives.
Logger = Callable[[str, int, str, str], None]

STATUS = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")


def printf_without_arguments(fmt: str) -> str:
    """The text a C logger prints for ``printf(fmt)`` with no variadic arguments.

    The FMUs of this project pass every message as a format with each ``%`` doubled (FMI 2.0
    §2.1.5 gives the logger printf semantics), so the only directive is ``%%``. A single ``%``
    followed by anything else would be a directive that reads a missing argument: it is kept
    verbatim here instead of being interpreted.
    """
    out = []
    i = 0
    while i < len(fmt):
        if fmt.startswith("%%", i):
            out.append("%")
            i += 2
        else:
            out.append(fmt[i])
            i += 1
    return "".join(out)


def extract(fmu_path: str | Path, into: str | Path | None = None) -> Path:
    """Unzip an .fmu (into a new temporary directory unless ``into`` is given)."""
    return Path(fmpy.extract(str(fmu_path), unzipdir=None if into is None else str(into)))


class Fmu:
    """One instance of a Co-Simulation FMU (or, with ``model_exchange=True``, a Model Exchange
    one: ``hydro_pismc.model_exchange`` integrates it), addressed by variable name.

    ``fmu`` is an .fmu file (extracted into a private temporary directory, removed on close) or
    an already extracted directory (shared: several instances then load the same binary).

    ``logger`` receives every message the FMU sends, as ``(instance, status, category, text)``.
    With ``format_messages`` (the default) the text is what a C logger would print: the FMU's
    printf format with no arguments, ``%%`` read as ``%``. With ``format_messages=False`` the raw
    format string arrives. Without a logger, messages go to fmpy's default printer. (fmpy's own
    C formatting proxy, ``fmpy.logging.addLoggerProxy``, keeps a single process-wide logger, so it
    cannot serve per-instance loggers; this class formats in Python instead.)
    """

    def __init__(
        self,
        fmu: str | Path,
        *,
        instance_name: str = "instance",
        logger: Logger | None = None,
        logging_on: bool = False,
        format_messages: bool = True,
        guid: str | None = None,
        fmi_call_logger: Callable[[str], None] | None = None,
        model_exchange: bool = False,
    ) -> None:
        fmu = Path(fmu)
        self.model_exchange = model_exchange
        self._tempdir: Path | None = None
        if fmu.is_dir():
            self.directory = fmu
        else:
            self._tempdir = Path(tempfile.mkdtemp(prefix="hydro_pismc_fmu_"))
            # Removed on close(), or at the latest when the interpreter exits.
            self._finalizer = weakref.finalize(self, shutil.rmtree, self._tempdir, True)
            self.directory = extract(fmu, self._tempdir)
        self.md = mdx.parse(self.directory / "modelDescription.xml")
        self.instance_name = instance_name
        self.time = float(self.md.default_experiment.get("startTime", 0.0))
        self._closed = False
        self.slave = (FMU2Model if model_exchange else FMU2Slave)(
            guid=self.md.guid if guid is None else guid,
            unzipDirectory=str(self.directory),
            modelIdentifier=self.md.model_identifier,
            instanceName=instance_name,
            fmiCallLogger=fmi_call_logger,
        )
        callbacks = None
        if logger is not None:

            def c_logger(_env, name, status, category, message):
                text = (message or b"").decode("utf-8", "replace")
                if format_messages:
                    text = printf_without_arguments(text)
                logger(
                    (name or b"").decode("utf-8", "replace"),
                    int(status),
                    (category or b"").decode("utf-8", "replace"),
                    text,
                )

            callbacks = fmi2CallbackFunctions()
            callbacks.logger = fmi2CallbackLoggerTYPE(c_logger)
            # canNotUseMemoryManagementFunctions="true": the FMUs never call these.
            callbacks.allocateMemory = fmpy.fmi2.fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
            callbacks.freeMemory = fmpy.fmi2.fmi2CallbackFreeMemoryTYPE(fmpy.free)
            self._callbacks = callbacks  # keep the ctypes callbacks alive
        try:
            self.slave.instantiate(callbacks=callbacks, loggingOn=logging_on)
        except BaseException:
            self.slave.freeLibrary()
            self._cleanup_dir()
            self._closed = True
            raise

    # -- names ----------------------------------------------------------------------------------

    def variable(self, name: str) -> mdx.Variable:
        return self.md.variable(name)

    def vr(self, name: str) -> int:
        return self.md.variable(name).value_reference

    def names(self, causality: str | None = None) -> list[str]:
        return [v.name for v in self.md.variables if causality is None or v.causality == causality]

    # -- values ---------------------------------------------------------------------------------

    def set(self, values: Mapping[str, float | int | bool] | None = None, **kwargs) -> None:
        """Set variables by name, one fmi2SetXXX call per type (in a single call each)."""
        items = dict(values or {})
        items.update(kwargs)
        groups: dict[str, tuple[list[int], list]] = {}
        for name, value in items.items():
            v = self.md.variable(name)
            vrs, vals = groups.setdefault(v.api_type, ([], []))
            vrs.append(v.value_reference)
            vals.append(value)
        for api, (vrs, vals) in groups.items():
            if api == "Real":
                self.slave.setReal(vrs, [float(x) for x in vals])
            elif api == "Integer":
                self.slave.setInteger(vrs, [int(x) for x in vals])
            elif api == "Boolean":
                self.slave.setBoolean(vrs, [bool(x) for x in vals])
            else:
                self.slave.setString(vrs, [str(x) for x in vals])

    def get(self, *names: str) -> list:
        """Values of the named variables, in order (one fmi2GetXXX call per type)."""
        out: list = [None] * len(names)
        groups: dict[str, list[tuple[int, int]]] = {}
        for i, name in enumerate(names):
            v = self.md.variable(name)
            groups.setdefault(v.api_type, []).append((i, v.value_reference))
        for api, members in groups.items():
            vrs = [vr for _, vr in members]
            if api == "Real":
                got = self.slave.getReal(vrs)
            elif api == "Integer":
                got = self.slave.getInteger(vrs)
            elif api == "Boolean":
                got = [bool(b) for b in self.slave.getBoolean(vrs)]
            else:
                got = self.slave.getString(vrs)
            for (i, _), value in zip(members, got):
                out[i] = value
        return out

    def get1(self, name: str):
        return self.get(name)[0]

    def get_dict(self, names: Iterable[str]) -> dict:
        names = list(names)
        return dict(zip(names, self.get(*names)))

    # -- life cycle -----------------------------------------------------------------------------

    def initialize(
        self,
        start_values: Mapping[str, float] | None = None,
        *,
        start_time: float = 0.0,
        stop_time: float | None = None,
        tolerance: float | None = None,
    ) -> None:
        """setupExperiment, the start values (set in Instantiated), enter and exit initialization."""
        self.slave.setupExperiment(tolerance=tolerance, startTime=start_time, stopTime=stop_time)
        if start_values:
            self.set(start_values)
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()
        self.time = start_time
        if self.model_exchange:
            self.event_iteration()
            self.slave.enterContinuousTimeMode()

    def event_iteration(self) -> None:
        """Model Exchange, in event mode: fmi2NewDiscreteStates until the FMU needs no more."""
        while self.slave.newDiscreteStates()[0]:
            pass

    def step(self, h: float, t: float | None = None) -> None:
        """One doStep from ``t`` (default: the time this wrapper tracks) over ``h``."""
        t = self.time if t is None else t
        self.slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        self.time = t + h

    def set_debug_logging(self, on: bool, categories: Iterable[str] = ()) -> None:
        self.slave.setDebugLogging(on, list(categories))

    # -- FMU state ------------------------------------------------------------------------------

    def get_state(self):
        return self.slave.getFMUstate()

    def set_state(self, state) -> None:
        self.slave.setFMUstate(state)

    def free_state(self, state) -> None:
        self.slave.freeFMUstate(state)

    def serialize(self) -> bytes:
        """The instance's complete state as the FMU's portable byte format."""
        state = self.slave.getFMUstate()
        try:
            return self.slave.serializeFMUstate(state)
        finally:
            self.slave.freeFMUstate(state)

    def deserialize(self, blob: bytes) -> None:
        """Restore a state from ``serialize``'s bytes (raises if the FMU refuses them)."""
        state = ctypes.c_void_p()
        try:
            self.slave.deSerializeFMUstate(blob, state)
            self.slave.setFMUstate(state)
        finally:
            if state.value:
                self.slave.freeFMUstate(state)

    # -- teardown -------------------------------------------------------------------------------

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        try:
            self.slave.freeInstance()  # also unloads the library
        finally:
            self._cleanup_dir()

    def _cleanup_dir(self) -> None:
        if self._tempdir is not None:
            self._finalizer()
            self._tempdir = None

    def __enter__(self) -> Fmu:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
