"""The plant as a Model Exchange FMU: the host integrates it (fmpy's CVode, BDF with its error
control on the FMU's nominals), and the closed loop with the controller sampling it.

    from hydro_pismc.model_exchange import MePlant

    with MePlant("dist/HydraulicManipulator.fmu", {"payload": 10.0}) as plant:
        plant.set({"u[1]": 0.5})      # held until the next set: the solver restarts there
        plant.advance(1e-4)           # integrate to t = 1e-4 s, locating state events
        theta = plant.get("theta[1]")
        A = plant.jacobian(["der(p_L[1])"], ["p_L[1]"])   # fmi2GetDirectionalDerivative

A state event (an event indicator changing sign: a Table 1 limit, the valve's pressure clamp)
stops the solver there; the FMU updates its discrete outputs in event mode and the solver
restarts. A new input value restarts the solver too (the right-hand side jumps).
"""

from __future__ import annotations

import time as wallclock
from collections.abc import Mapping
from pathlib import Path

import numpy as np
from fmpy.fmi2 import fmi2Real, fmi2ValueReference
from fmpy.sundials import CVodeSolver

from .fmu import Fmu, Logger


class _NoInput:
    """fmpy's CVode asks its input to apply itself at root-function calls: inputs here are held."""

    def apply(self, *_args, **_kwargs) -> None:
        pass


class MePlant(Fmu):
    """One Model Exchange instance, integrated between the times the caller names."""

    def __init__(
        self,
        fmu: str | Path,
        start_values: Mapping[str, float] | None = None,
        *,
        start_time: float = 0.0,
        relative_tolerance: float = 1e-10,
        instance_name: str = "plant_me",
        logger: Logger | None = None,
    ) -> None:
        super().__init__(fmu, instance_name=instance_name, logger=logger or (lambda *a: None), model_exchange=True)
        self.nx = self.md.number_of_continuous_states
        self.nz = self.md.number_of_event_indicators
        self.initialize(start_values, start_time=start_time, tolerance=relative_tolerance)
        s = self.slave
        self.events = 0
        self.solver = CVodeSolver(
            nx=self.nx,
            nz=self.nz,
            get_x=s.getContinuousStates,
            set_x=s.setContinuousStates,
            get_dx=s.getDerivatives,
            get_z=s.getEventIndicators,
            get_nominals=s.getNominalsOfContinuousStates,
            set_time=s.setTime,
            input=_NoInput(),
            startTime=start_time,
            relativeTolerance=relative_tolerance,
            maxNumSteps=100_000,
        )

    def set(self, values=None, **kwargs) -> None:
        super().set(values, **kwargs)
        if hasattr(self, "solver"):
            self.solver.reset(self.time)

    def advance(self, t_next: float) -> None:
        """Integrate from the instance's time to ``t_next`` with the inputs held."""
        s = self.slave
        while self.time < t_next:
            event, _roots, t = self.solver.step(self.time, t_next)
            self.time = t
            s.setTime(t)
            if event:
                self.events += 1
                s.enterEventMode()
                self.event_iteration()
                s.enterContinuousTimeMode()
                self.solver.reset(t)
            else:
                s.completedIntegratorStep()

    def derivatives(self) -> np.ndarray:
        dx = (fmi2Real * self.nx)()
        self.slave.getDerivatives(dx, self.nx)
        return np.array(dx)

    def states(self) -> np.ndarray:
        x = (fmi2Real * self.nx)()
        self.slave.getContinuousStates(x, self.nx)
        return np.array(x)

    def set_states(self, x) -> None:
        self.slave.setContinuousStates((fmi2Real * self.nx)(*x), self.nx)

    def event_indicators(self) -> np.ndarray:
        z = (fmi2Real * self.nz)()
        self.slave.getEventIndicators(z, self.nz)
        return np.array(z)

    def jacobian(self, unknowns: list[str], knowns: list[str]) -> np.ndarray:
        """∂unknowns/∂knowns, one fmi2GetDirectionalDerivative per known (a unit seed each)."""
        vu = (fmi2ValueReference * len(unknowns))(*[self.vr(n) for n in unknowns])
        vk = (fmi2ValueReference * 1)()
        seed = (fmi2Real * 1)(1.0)
        out = (fmi2Real * len(unknowns))()
        columns = []
        for name in knowns:
            vk[0] = self.vr(name)
            self.slave.fmi2GetDirectionalDerivative(self.slave.component, vu, len(unknowns), vk, 1, seed, out)
            columns.append(list(out))
        return np.array(columns).T


def run(plant_fmu, controller_fmu, scenario, *, relative_tolerance: float = 1e-10, progress: bool = False):
    """The closed loop of ``scenario`` with the plant as Model Exchange: at each sample t_k the
    controller reads the plant's state and steps, and its u_k, held, drives the plant's
    integration to t_k + h (controller first, the Gauss–Seidel order of ``cosim.run``)."""
    from .cosim import LAWS, STATE, _changes, _check, _exchange, _progress, _result

    _check(scenario)
    if scenario.master != "gauss-seidel":
        raise ValueError("the Model Exchange plant runs with the Gauss-Seidel master only")
    h = scenario.h
    n = int(round(scenario.t_end / h))
    with MePlant(plant_fmu, {"payload": scenario.payload, **scenario.plant},
                 relative_tolerance=relative_tolerance) as plant, Fmu(
        controller_fmu, instance_name="controller"
    ) as ctrl:
        ctrl.initialize({"law": LAWS[scenario.law], **scenario.controller})
        u_max = ctrl.get1("u_max")
        plant_out, ctrl_in, ctrl_out, plant_in = _exchange(plant, ctrl)
        ps, cs = plant.slave, ctrl.slave
        pc, cc = ps.component, cs.component
        changes = _changes(scenario, h, {"plant": plant, "controller": ctrl})
        log_plant = np.full((n, plant_out.n), np.nan)
        log_ctrl = np.full((n, ctrl_out.n), np.nan)
        started = wallclock.perf_counter()
        tick = max(1, n // 20)
        for k in range(n):
            t = k * h
            for unit, values in changes.get(k, ()):
                if unit is plant:
                    # A tunable parameter changes at an event (FMI 2.0 §3.2.3).
                    ps.enterEventMode()
                    super(MePlant, plant).set(values)
                    plant.event_iteration()
                    ps.enterContinuousTimeMode()
                    plant.solver.reset(plant.time)
                else:
                    unit.set(values)
            ps.fmi2GetReal(pc, plant_out.vr, plant_out.n, plant_out.value)
            np.ctypeslib.as_array(ctrl_in.value)[:] = np.ctypeslib.as_array(plant_out.value)[: len(STATE)]
            cs.fmi2SetReal(cc, ctrl_in.vr, ctrl_in.n, ctrl_in.value)
            cs.fmi2DoStep(cc, t, h, 1)
            cs.fmi2GetReal(cc, ctrl_out.vr, ctrl_out.n, ctrl_out.value)
            np.ctypeslib.as_array(plant_in.value)[:] = np.ctypeslib.as_array(ctrl_out.value)[:3]
            ps.fmi2SetReal(pc, plant_in.vr, plant_in.n, plant_in.value)
            plant.solver.reset(plant.time)
            plant.advance((k + 1) * h)
            log_plant[k] = plant_out.value
            log_ctrl[k] = ctrl_out.value
            if progress and (k % tick == tick - 1 or k == n - 1):
                _progress(k, n, started)
        wall = wallclock.perf_counter() - started
        events = plant.events
    return _result(scenario, log_plant, log_ctrl, u_max=u_max, wall_time_s=wall, fmu_time_s=wall), events
