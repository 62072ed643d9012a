"""Co-simulate the PismcController and HydraulicManipulator FMUs with fmpy (MODEL.md §8).

Library use::

    from hydro_pismc.cosim import Scenario, run, metrics
    result = run("dist/HydraulicManipulator.fmu", "dist/PismcController.fmu",
                 Scenario(law="pismc_continuous", payload=10.0))
    print(metrics(result))

The command line of one run is ``hydro-pismc cosim`` (hydro_pismc.apps.cosim).

The time grid is exact (t_k = k·h, never accumulated). The default master is Gauss–Seidel,
controller first: at t_k the controller's inputs are set from the plant's outputs, the controller
steps (its u is the command for [t_k, t_k + h]), u goes to the plant, the plant steps. ``jacobi``
steps both on the outputs of t_k and then exchanges, which adds one sample of delay.

A third unit, an environment FMU (``run(..., environment_fmu=...)``, e.g. the ContactWall FMU of
``hydro-pismc contact build``), is wired by name: every input of the environment from the plant's
output of that name (``p_tip[i]``, ``v_tip[i]``), every environment output that names a plant input
into it (``f_tip[i]``). Gauss–Seidel then goes environment, controller, plant: at t_k the
environment samples the plant's outputs of t_k and steps, its force goes to the plant, then the
plant's outputs of t_k are read for the controller (``alpha_m`` depends directly on ``f_tip``, so
it is read after f_k is set), the controller steps, and the plant steps with u_k and f_k.
``jacobi`` steps all three on the outputs of t_k and then exchanges. Without an environment the
loop is the two-unit one, call for call.
"""

from __future__ import annotations

import csv
import ctypes
import sys
import time as wallclock
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy.fmi2 import fmi2Real, fmi2ValueReference

from .fmu import Fmu

LAWS = {"pismc_continuous": 1, "pismc_sign": 2, "ijc": 3}
JOINTS = (1, 2, 3)
STATE = [f"{b}[{i}]" for b in ("theta_m", "omega_m", "alpha_m") for i in JOINTS]


@dataclass
class Scenario:
    """One closed-loop run."""

    law: str = "pismc_continuous"
    payload: float = 0.0
    h: float = 1e-4
    t_end: float = 4.0
    master: str = "gauss-seidel"
    #: Extra start values by variable name, e.g. {"beta_e": 5e8} for the plant.
    plant: dict = field(default_factory=dict)
    controller: dict = field(default_factory=dict)
    #: Tunable parameters changed during the run: (t, "plant" or "controller", {name: value}),
    #: set in stepComplete at the communication point t, before the outputs of t are read
    #: (e.g. (1.0, "plant", {"payload": 10.0}): a grasp at t = 1 s).
    changes: tuple = ()
    #: A short tag for names and labels when ``changes`` is not empty.
    tag: str = ""
    #: Start values of the environment FMU (run's ``environment_fmu``), by name.
    environment: dict = field(default_factory=dict)

    @property
    def name(self) -> str:
        return f"{self.law}_{self.payload:g}kg" + (f"_{self.tag}" if self.tag else "")


@dataclass
class Result:
    scenario: Scenario
    t: np.ndarray  # (n,) sample times t_k
    theta: np.ndarray  # (n, 3) link angle at t_k, rad
    theta_d: np.ndarray  # (n, 3) desired link angle at t_k, rad
    error: np.ndarray  # (n, 3) θ − θd at t_k, rad
    u: np.ndarray  # (n, 3) command held over [t_k, t_k + h], V
    sigma: np.ndarray  # (n, 3) sliding variable at t_k, V
    p_l: np.ndarray  # (n, 3) load pressure at t_k, Pa
    u_max: float
    wall_time_s: float
    fmu_time_s: float  # of wall_time_s, spent inside FMU calls
    #: With an environment FMU only (else None): the plant's p_tip, v_tip at t_k, (n, 3), m, m/s.
    p_tip: np.ndarray | None = None
    v_tip: np.ndarray | None = None
    #: Every output of the environment after its step from t_k (what it holds over
    #: [t_k, t_k + h]), by name, (n,) each; e.g. f_tip[1..3], penetration, f_normal.
    environment: dict | None = None


class _Arrays:
    """Preallocated ctypes buffers for one fmi2Get/SetReal call on a fixed reference list."""

    def __init__(self, fmu: Fmu, names: list[str]):
        n = len(names)
        self.n = n
        self.vr = (fmi2ValueReference * n)(*[fmu.vr(x) for x in names])
        self.value = (fmi2Real * n)()

    def values(self) -> np.ndarray:
        return np.ctypeslib.as_array(self.value).copy()


def _progress(k: int, n: int, started: float) -> None:
    done = (k + 1) / n
    elapsed = wallclock.perf_counter() - started
    eta = elapsed / done - elapsed
    print(f"\r  {done:6.1%}  {elapsed:6.1f} s elapsed, {eta:5.1f} s left", end="", file=sys.stderr)
    if k + 1 == n:
        print(file=sys.stderr)


def _check(scenario: Scenario) -> None:
    if scenario.law not in LAWS:
        raise ValueError(f"law must be one of {sorted(LAWS)}, not {scenario.law!r}")
    if scenario.master not in ("gauss-seidel", "jacobi"):
        raise ValueError("master must be 'gauss-seidel' or 'jacobi'")


def _exchange(plant: Fmu, ctrl: Fmu) -> tuple[_Arrays, _Arrays, _Arrays, _Arrays]:
    """The controller–plant buffers: the plant's logged outputs (the state first: the
    controller's inputs), the controller's inputs and outputs (u first: the plant's input) and
    the plant's input."""
    plant_out = _Arrays(plant, STATE + [f"theta[{i}]" for i in JOINTS] + [f"p_L[{i}]" for i in JOINTS])
    ctrl_in = _Arrays(ctrl, STATE)
    ctrl_out = _Arrays(ctrl, [f"{b}[{i}]" for b in ("u", "sigma", "theta_d", "e") for i in JOINTS])
    plant_in = _Arrays(plant, [f"u[{i}]" for i in JOINTS])
    return plant_out, ctrl_in, ctrl_out, plant_in


def _changes(scenario: Scenario, h: float, units: dict[str, Fmu]) -> dict[int, list]:
    """The scenario's tunable changes by step index."""
    changes: dict[int, list] = {}
    for t_change, unit, values in scenario.changes:
        if unit not in units:
            raise ValueError(f"a change names one of {sorted(units)}, not {unit!r}")
        changes.setdefault(int(round(t_change / h)), []).append((units[unit], values))
    return changes


def _result(scenario: Scenario, log_plant: np.ndarray, log_ctrl: np.ndarray, **more) -> Result:
    """The run's Result from the logged blocks of `_exchange`'s plant outputs and controller
    outputs (their column order), plus what the caller adds."""
    return Result(
        scenario=scenario,
        t=np.arange(len(log_plant)) * scenario.h,
        theta=log_plant[:, 9:12],
        p_l=log_plant[:, 12:15],
        u=log_ctrl[:, 0:3],
        sigma=log_ctrl[:, 3:6],
        theta_d=log_ctrl[:, 6:9],
        error=log_ctrl[:, 9:12],
        **more,
    )


def run(
    plant_fmu: str | Path,
    controller_fmu: str | Path,
    scenario: Scenario,
    *,
    environment_fmu: str | Path | None = None,
    progress: bool = False,
) -> Result:
    """Run the closed loop of ``scenario``; FMU paths may be .fmu files or extracted folders.

    With ``environment_fmu`` a third unit joins the loop, wired by name (module docstring)."""
    if environment_fmu is not None:
        return _run_with_environment(plant_fmu, controller_fmu, environment_fmu, scenario, progress=progress)
    if _fmi_version(plant_fmu).startswith("3.") or _fmi_version(controller_fmu).startswith("3."):
        return _run_fmi3(plant_fmu, controller_fmu, scenario)
    _check(scenario)
    h = scenario.h
    n = int(round(scenario.t_end / h))
    with Fmu(plant_fmu, instance_name="plant") as plant, Fmu(
        controller_fmu, instance_name="controller"
    ) as ctrl:
        plant.initialize({"payload": scenario.payload, **scenario.plant})
        ctrl.initialize({"law": LAWS[scenario.law], **scenario.controller})
        u_max = ctrl.get1("u_max")

        plant_out, ctrl_in, ctrl_out, plant_in = _exchange(plant, ctrl)
        ps, cs = plant.slave, ctrl.slave
        pc, cc = ps.component, cs.component
        changes = _changes(scenario, h, {"plant": plant, "controller": ctrl})

        # NaN-filled (every page touched) before the clock starts, as the native runner does:
        # the kernel's first-touch page faults are then in neither side's loop time.
        log_plant = np.full((n, plant_out.n), np.nan)
        log_ctrl = np.full((n, ctrl_out.n), np.nan)
        fmu_time = 0.0
        started = wallclock.perf_counter()
        tick = max(1, n // 20)
        clock = wallclock.perf_counter
        for k in range(n):
            t = k * h
            c0 = clock()
            for unit, values in changes.get(k, ()):
                unit.set(values)
            ps.fmi2GetReal(pc, plant_out.vr, plant_out.n, plant_out.value)
            ctypes.memmove(ctrl_in.value, plant_out.value, ctypes.sizeof(ctrl_in.value))
            if scenario.master == "jacobi":
                # Both step on the outputs of t_k: the plant still holds u_{k-1}.
                cs.fmi2SetReal(cc, ctrl_in.vr, ctrl_in.n, ctrl_in.value)
                cs.fmi2DoStep(cc, t, h, 1)
                ps.fmi2DoStep(pc, t, h, 1)
                cs.fmi2GetReal(cc, ctrl_out.vr, ctrl_out.n, ctrl_out.value)
                ctypes.memmove(plant_in.value, ctrl_out.value, ctypes.sizeof(plant_in.value))
                ps.fmi2SetReal(pc, plant_in.vr, plant_in.n, plant_in.value)
            else:
                cs.fmi2SetReal(cc, ctrl_in.vr, ctrl_in.n, ctrl_in.value)
                cs.fmi2DoStep(cc, t, h, 1)
                cs.fmi2GetReal(cc, ctrl_out.vr, ctrl_out.n, ctrl_out.value)
                ctypes.memmove(plant_in.value, ctrl_out.value, ctypes.sizeof(plant_in.value))
                ps.fmi2SetReal(pc, plant_in.vr, plant_in.n, plant_in.value)
                ps.fmi2DoStep(pc, t, h, 1)
            fmu_time += clock() - c0
            log_plant[k] = plant_out.value
            log_ctrl[k] = ctrl_out.value
            if progress and (k % tick == tick - 1 or k == n - 1):
                _progress(k, n, started)
        wall = wallclock.perf_counter() - started

    return _result(scenario, log_plant, log_ctrl, u_max=u_max, wall_time_s=wall, fmu_time_s=fmu_time)


def _fmi_version(fmu: str | Path) -> str:
    from fmpy import read_model_description

    return read_model_description(str(fmu)).fmiVersion


class _Unit3:
    """One FMI 3.0 twin (dist/fmi3/*.fmu) under fmpy's FMU3Slave, addressed by the FMI 2.0 names
    (``theta0[2]``, ``payload``): an element is set by writing its whole array (the rest from the
    XML's start values before initialization, from the instance after)."""

    def __init__(self, fmu: str | Path, name: str, tmp: str):
        from fmpy import extract, read_model_description
        from fmpy.fmi3 import FMU3Slave

        self.md = read_model_description(str(fmu))
        if not self.md.fmiVersion.startswith("3."):
            raise ValueError(f"{fmu}: an FMI 3.0 run needs both FMUs' FMI 3.0 twins")
        d = extract(str(fmu), unzipdir=str(Path(tmp) / name))
        self.slave = FMU3Slave(guid=self.md.guid, unzipDirectory=d,
                               modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.slave.instantiate()
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.initialized = False

    def size(self, name: str) -> int:
        shape = self.vars[name].shape
        return int(np.prod(shape)) if shape else 1

    def arrays(self, names: list[str]) -> tuple:
        """(vr array, count, value buffer, values) for one fmi3Get/SetFloat64 on whole arrays."""
        from fmpy.fmi3 import fmi3Float64, fmi3ValueReference

        vrs = [self.vars[n].valueReference for n in names]
        n = sum(self.size(x) for x in names)
        return (fmi3ValueReference * len(vrs))(*vrs), len(vrs), (fmi3Float64 * n)(), n

    def _current(self, v) -> list:
        n = self.size(v.name)
        if self.initialized:
            get = {"Float64": self.slave.getFloat64, "Int32": self.slave.getInt32,
                   "Boolean": self.slave.getBoolean}[v.type]
            return list(get([v.valueReference], n))
        start = (v.start or "").split()
        convert = {"Float64": float, "Int32": int, "Boolean": lambda x: x == "true"}[v.type]
        return [convert(x) for x in start] if len(start) == n else [convert("0")] * n

    def set(self, values: dict) -> None:
        by_var: dict[str, dict[int, object]] = {}
        for name, value in values.items():
            base, _, index = name.partition("[")
            k = int(index.rstrip("]")) - 1 if index else 0
            by_var.setdefault(base if index else name, {})[k] = value
        for name, elements in by_var.items():
            v = self.vars[name]
            current = self._current(v)
            for k, value in elements.items():
                current[k] = value
            if v.type == "Float64":
                self.slave.setFloat64([v.valueReference], [float(x) for x in current])
            elif v.type == "Int32":
                self.slave.setInt32([v.valueReference], [int(x) for x in current])
            else:
                self.slave.setBoolean([v.valueReference], [bool(x) for x in current])

    def initialize(self, start_values: dict) -> None:
        self.set(start_values)
        self.slave.enterInitializationMode(startTime=0.0)
        self.slave.exitInitializationMode()
        self.initialized = True


def _run_fmi3(plant_fmu: str | Path, controller_fmu: str | Path, scenario: Scenario) -> Result:
    """``run`` on the FMI 3.0 twins: the same masters, call for call (one fmi3Get/SetFloat64 on
    whole arrays where FMI 2.0 has one fmi2Get/SetReal on their elements)."""
    import tempfile

    _check(scenario)
    h = scenario.h
    n = int(round(scenario.t_end / h))
    with tempfile.TemporaryDirectory(prefix="cosim_fmi3_") as tmp:
        plant, ctrl = _Unit3(plant_fmu, "plant", tmp), _Unit3(controller_fmu, "controller", tmp)
        try:
            plant.initialize({"payload": scenario.payload, **scenario.plant})
            ctrl.initialize({"law": LAWS[scenario.law], **scenario.controller})
            u_max = ctrl.slave.getFloat64([ctrl.vars["u_max"].valueReference])[0]
            state = ["theta_m", "omega_m", "alpha_m"]
            p_out = plant.arrays(state + ["theta", "p_L"])
            c_in = ctrl.arrays(state)
            c_out = ctrl.arrays(["u", "sigma", "theta_d", "e"])
            p_in = plant.arrays(["u"])
            ps, cs = plant.slave, ctrl.slave
            pc, cc = ps.component, cs.component
            changes = _changes(scenario, h, {"plant": plant, "controller": ctrl})
            flags = (ctypes.c_bool(), ctypes.c_bool(), ctypes.c_bool(), ctypes.c_double())
            refs = [ctypes.byref(x) for x in flags]
            log_plant = np.full((n, p_out[3]), np.nan)
            log_ctrl = np.full((n, c_out[3]), np.nan)
            started = wallclock.perf_counter()
            for k in range(n):
                t = k * h
                for unit, values in changes.get(k, ()):
                    unit.set(values)
                ps.fmi3GetFloat64(pc, *p_out)
                ctypes.memmove(c_in[2], p_out[2], ctypes.sizeof(c_in[2]))
                if scenario.master == "jacobi":
                    cs.fmi3SetFloat64(cc, *c_in)
                    cs.fmi3DoStep(cc, t, h, True, *refs)
                    ps.fmi3DoStep(pc, t, h, True, *refs)
                    cs.fmi3GetFloat64(cc, *c_out)
                    ctypes.memmove(p_in[2], c_out[2], ctypes.sizeof(p_in[2]))
                    ps.fmi3SetFloat64(pc, *p_in)
                else:
                    cs.fmi3SetFloat64(cc, *c_in)
                    cs.fmi3DoStep(cc, t, h, True, *refs)
                    cs.fmi3GetFloat64(cc, *c_out)
                    ctypes.memmove(p_in[2], c_out[2], ctypes.sizeof(p_in[2]))
                    ps.fmi3SetFloat64(pc, *p_in)
                    ps.fmi3DoStep(pc, t, h, True, *refs)
                log_plant[k] = p_out[2]
                log_ctrl[k] = c_out[2]
            wall = wallclock.perf_counter() - started
        finally:
            for unit in (plant, ctrl):
                unit.slave.terminate()
                unit.slave.freeInstance()
    return _result(scenario, log_plant, log_ctrl, u_max=u_max, wall_time_s=wall, fmu_time_s=wall)


def _run_with_environment(
    plant_fmu: str | Path,
    controller_fmu: str | Path,
    environment_fmu: str | Path,
    scenario: Scenario,
    *,
    progress: bool = False,
) -> Result:
    """run() with a third unit (module docstring): the same loop, the environment first."""
    _check(scenario)
    h = scenario.h
    n = int(round(scenario.t_end / h))
    with Fmu(plant_fmu, instance_name="plant") as plant, Fmu(
        controller_fmu, instance_name="controller"
    ) as ctrl, Fmu(environment_fmu, instance_name="environment") as env:
        plant.initialize({"payload": scenario.payload, **scenario.plant})
        ctrl.initialize({"law": LAWS[scenario.law], **scenario.controller})
        env.initialize(dict(scenario.environment))
        u_max = ctrl.get1("u_max")

        # The wiring, by name: environment inputs from the plant's outputs, environment outputs
        # that are plant inputs into the plant.
        plant_outputs, plant_inputs = set(plant.names("output")), set(plant.names("input"))
        env_in_names = env.names("input")
        missing = [x for x in env_in_names if x not in plant_outputs]
        if missing:
            raise ValueError(f"environment inputs without a plant output of that name: {missing}")
        env_out_names = env.names("output")
        to_plant = [x for x in env_out_names if x in plant_inputs]
        if not to_plant:
            raise ValueError("the environment has no output that names a plant input")
        tip = [f"{b}[{i}]" for b in ("p_tip", "v_tip") for i in JOINTS]
        plant_env = _Arrays(plant, env_in_names)
        env_in = _Arrays(env, env_in_names)
        # The plant's inputs first in the environment's output block, so one memmove passes them.
        env_out = _Arrays(env, to_plant + [x for x in env_out_names if x not in to_plant])
        plant_f = _Arrays(plant, to_plant)
        plant_tip = _Arrays(plant, tip)

        plant_out, ctrl_in, ctrl_out, plant_in = _exchange(plant, ctrl)
        ps, cs, es = plant.slave, ctrl.slave, env.slave
        pc, cc, ec = ps.component, cs.component, es.component
        changes = _changes(scenario, h, {"plant": plant, "controller": ctrl, "environment": env})

        log_plant = np.full((n, plant_out.n), np.nan)
        log_ctrl = np.full((n, ctrl_out.n), np.nan)
        log_tip = np.full((n, plant_tip.n), np.nan)
        log_env = np.full((n, env_out.n), np.nan)
        fmu_time = 0.0
        started = wallclock.perf_counter()
        tick = max(1, n // 20)
        clock = wallclock.perf_counter
        jacobi = scenario.master == "jacobi"
        for k in range(n):
            t = k * h
            c0 = clock()
            for unit, values in changes.get(k, ()):
                unit.set(values)
            ps.fmi2GetReal(pc, plant_env.vr, plant_env.n, plant_env.value)
            ctypes.memmove(env_in.value, plant_env.value, ctypes.sizeof(env_in.value))
            es.fmi2SetReal(ec, env_in.vr, env_in.n, env_in.value)
            es.fmi2DoStep(ec, t, h, 1)
            if not jacobi:
                # f_k reaches the plant before its outputs of t_k are read (alpha_m depends on it).
                es.fmi2GetReal(ec, env_out.vr, env_out.n, env_out.value)
                ctypes.memmove(plant_f.value, env_out.value, ctypes.sizeof(plant_f.value))
                ps.fmi2SetReal(pc, plant_f.vr, plant_f.n, plant_f.value)
            ps.fmi2GetReal(pc, plant_out.vr, plant_out.n, plant_out.value)
            ps.fmi2GetReal(pc, plant_tip.vr, plant_tip.n, plant_tip.value)
            ctypes.memmove(ctrl_in.value, plant_out.value, ctypes.sizeof(ctrl_in.value))
            cs.fmi2SetReal(cc, ctrl_in.vr, ctrl_in.n, ctrl_in.value)
            cs.fmi2DoStep(cc, t, h, 1)
            if jacobi:
                # All three step on the outputs of t_k: the plant still holds u_{k-1}, f_{k-1}.
                ps.fmi2DoStep(pc, t, h, 1)
                es.fmi2GetReal(ec, env_out.vr, env_out.n, env_out.value)
                ctypes.memmove(plant_f.value, env_out.value, ctypes.sizeof(plant_f.value))
                ps.fmi2SetReal(pc, plant_f.vr, plant_f.n, plant_f.value)
                cs.fmi2GetReal(cc, ctrl_out.vr, ctrl_out.n, ctrl_out.value)
                ctypes.memmove(plant_in.value, ctrl_out.value, ctypes.sizeof(plant_in.value))
                ps.fmi2SetReal(pc, plant_in.vr, plant_in.n, plant_in.value)
            else:
                cs.fmi2GetReal(cc, ctrl_out.vr, ctrl_out.n, ctrl_out.value)
                ctypes.memmove(plant_in.value, ctrl_out.value, ctypes.sizeof(plant_in.value))
                ps.fmi2SetReal(pc, plant_in.vr, plant_in.n, plant_in.value)
                ps.fmi2DoStep(pc, t, h, 1)
            fmu_time += clock() - c0
            log_plant[k] = plant_out.value
            log_ctrl[k] = ctrl_out.value
            log_tip[k] = plant_tip.value
            log_env[k] = env_out.value
            if progress and (k % tick == tick - 1 or k == n - 1):
                _progress(k, n, started)
        wall = wallclock.perf_counter() - started
        env_names = to_plant + [x for x in env_out_names if x not in to_plant]

    return _result(
        scenario,
        log_plant,
        log_ctrl,
        u_max=u_max,
        wall_time_s=wall,
        fmu_time_s=fmu_time,
        p_tip=log_tip[:, 0:3],
        v_tip=log_tip[:, 3:6],
        environment={name: log_env[:, j] for j, name in enumerate(env_names)},
    )


def contact_metrics(r: Result) -> dict:
    """Contact figures of a run with the ContactWall environment (its outputs ``penetration`` and
    ``f_normal``): first contact time (s, None without contact), max penetration (m), peak normal
    force (N), and per joint the max |θ − θd| (deg) before and after the first contact."""
    if r.environment is None or "penetration" not in r.environment or "f_normal" not in r.environment:
        raise ValueError("contact_metrics needs a run with an environment that outputs penetration and f_normal")
    pen, f = r.environment["penetration"], r.environment["f_normal"]
    inside = np.flatnonzero(pen > 0.0)
    err = np.degrees(np.abs(r.error))
    first = int(inside[0]) if inside.size else None
    return {
        "first_contact_s": None if first is None else float(r.t[first]),
        "max_penetration_m": float(max(pen.max(), 0.0)),
        "peak_force_n": float(f.max()),
        "final_force_n": float(f[-1]),
        "max_error_before_contact_deg": (err if first is None else err[:first]).max(axis=0).tolist(),
        "max_error_after_contact_deg": [float("nan")] * 3 if first is None else err[first:].max(axis=0).tolist(),
    }


def metrics(r: Result) -> dict:
    """Per joint: max, RMS and final |θ − θd| (deg), total variation of u per second (V/s),
    and the time the command sat at the valve limit (s)."""
    err = np.degrees(np.abs(r.error))
    t_f = r.scenario.t_end
    at_limit = np.abs(r.u) >= r.u_max * (1 - 1e-12)
    return {
        "max_error_deg": err.max(axis=0).tolist(),
        "rms_error_deg": np.sqrt((err**2).mean(axis=0)).tolist(),
        "final_error_deg": err[-1].tolist(),
        "tv_u_per_s": (np.abs(np.diff(r.u, axis=0)).sum(axis=0) / t_f).tolist(),
        "time_at_limit_s": (at_limit.sum(axis=0) * r.scenario.h).tolist(),
    }


def write_csv(r: Result, path: str | Path) -> None:
    """One row per sample: t, θ, θd, e (deg), u, σ (V), p_L (bar); with an environment also
    p_tip (m), v_tip (m/s) and the environment's outputs (by their names)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    header = ["t"]
    for base in ("theta_deg", "theta_d_deg", "e_deg", "u_V", "sigma_V", "p_L_bar"):
        header += [f"{base}[{i}]" for i in JOINTS]
    data = np.column_stack(
        [
            r.t,
            np.degrees(r.theta),
            np.degrees(r.theta_d),
            np.degrees(r.error),
            r.u,
            r.sigma,
            r.p_l * 1e-5,
        ]
    )
    if r.environment is not None:
        header += [f"{b}[{i}]" for b in ("p_tip", "v_tip") for i in JOINTS] + list(r.environment)
        data = np.column_stack([data, r.p_tip, r.v_tip, *r.environment.values()])
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(data.tolist())
