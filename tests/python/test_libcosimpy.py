"""A second importer: libcosimpy (OSP libcosim, via FMI Library) loads both FMUs and runs the
closed loop (issue #3).

libcosim's fixed-step master steps all units together and then exchanges values (Jacobi), so the
plant always sees the command of the previous sample: one sample of delay. The bound is therefore
looser than the Gauss–Seidel one (1° instead of 0.5°), and the run is compared with this project's
own Jacobi master through fmpy, which models the same delay. libcosim ignores Enumeration
variables ("FMI 2.0 Enumeration variable type not supported"), so `law` keeps its default,
the continuous PISMC.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from libcosimpy.CosimExecution import CosimExecution  # noqa: E402
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level  # noqa: E402
from libcosimpy.CosimObserver import CosimObserver  # noqa: E402
from libcosimpy.CosimSlave import CosimLocalSlave  # noqa: E402

from hydro_pismc.cosim import Scenario, metrics, run  # noqa: E402
from test_closed_loop import fmus  # noqa: E402,F401  (fixture)

H_NS = 100_000  # 1e-4 s
STEPS = 40_000  # 4 s


def libcosim_closed_loop(plant_fmu, controller_fmu, payload: float) -> np.ndarray:
    """Max |e| per joint (deg) of a libcosim run."""
    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_step_size(step_size=H_NS)
    p = ex.add_local_slave(CosimLocalSlave(fmu_path=str(plant_fmu), instance_name="plant"))
    c = ex.add_local_slave(CosimLocalSlave(fmu_path=str(controller_fmu), instance_name="controller"))
    pv = {v.name.decode(): v.reference for v in ex.slave_variables(p)}
    cv = {v.name.decode(): v.reference for v in ex.slave_variables(c)}
    for base in ("theta_m", "omega_m", "alpha_m"):
        for j in (1, 2, 3):
            ex.connect_real_variables(p, pv[f"{base}[{j}]"], c, cv[f"{base}[{j}]"])
    for j in (1, 2, 3):
        ex.connect_real_variables(c, cv[f"u[{j}]"], p, pv[f"u[{j}]"])
    ex.real_initial_value(p, pv["payload"], payload)
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    e_vr = [cv[f"e[{j}]"] for j in (1, 2, 3)]
    worst = np.zeros(3)
    final = None
    for _ in range(STEPS):
        assert ex.step(1), "libcosim step failed"
        final = np.degrees(np.abs(observer.last_real_values(c, e_vr)))
        worst = np.maximum(worst, final)
    assert ex.status().current_time == STEPS * H_NS
    return worst, final


@pytest.mark.parametrize("payload", [0.0, 10.0])
def test_libcosim_runs_the_closed_loop(fmus, payload):
    plant, ctrl = fmus
    worst, final = libcosim_closed_loop(plant, ctrl, payload)
    print(f"libcosim, {payload:g} kg: max |e| = {worst} deg, final {final} deg")
    assert np.all(worst <= 1.0), worst
    assert np.all(final <= 0.01), final
    # The same delay through this project's Jacobi master: the two importers agree. At 0 kg the
    # delayed continuous law chatters (MODEL.md §8) and its ripple is sensitive to the start-up
    # exchange, so only the 10 kg maxima are compared.
    if payload == 10.0:
        own = metrics(run(plant, ctrl, Scenario(payload=payload, master="jacobi")))["max_error_deg"]
        assert worst == pytest.approx(own, rel=0.1), (worst, own)
    assert math.isfinite(sum(worst))
