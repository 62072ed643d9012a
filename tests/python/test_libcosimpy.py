"""A second importer: libcosimpy (OSP libcosim, via FMI Library) loads both FMUs and runs the
closed loop (issue #3).

libcosim's fixed-step master steps all units together and then exchanges values (Jacobi), so the
plant always sees the command of the previous sample: one sample of delay. The bound is therefore
looser than the Gauss–Seidel one (1° instead of 0.5°), and the run is compared with this project's
own Jacobi master through fmpy, which models the same delay. `law` is an Integer (libcosim
ignores Enumeration variables), so libcosim can choose it; `compensate_delay` removes the delay's
effect (issue #17).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hydro_pismc.cosim import Scenario, metrics, run  # noqa: E402
from hydro_pismc.apps.masters import libcosim_run  # noqa: E402
from test_closed_loop import fmus  # noqa: E402,F401  (fixture)

H_NS = 100_000  # 1e-4 s
STEPS = 40_000  # 4 s


def libcosim_closed_loop(plant_fmu, controller_fmu, payload: float) -> tuple[np.ndarray, np.ndarray]:
    """Max and final |e| per joint (deg) of a libcosim run (hydro_pismc.apps.masters.libcosim_run)."""
    r = libcosim_run(plant_fmu, controller_fmu, payload=payload, h_ns=H_NS, steps=STEPS)
    assert r["end_time_ns"] == STEPS * H_NS
    return np.array(r["max_error_deg"]), np.array(r["final_error_deg"])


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


# Issue #17's figures for the continuous law under Gauss–Seidel (no delay), MODEL.md §8: max |e|
# (deg) and TV(u) (V/s) per joint. Under a Jacobi master with compensate_delay the issue asks for
# max |e| within 1.5x and TV(u) within 3x of these. Without compensation the waist at 10 kg is 11x
# off (0.19 deg) and chatters (7.5e3 V/s), so these bounds fail for a controller that does not
# compensate.
GAUSS_SEIDEL = {10.0: ([0.0173, 0.189, 0.350], [1.82, 2.55, 1.05]),
                0.0: ([0.0262, 0.167, 0.354], [84.9, 819, 423])}


@pytest.mark.parametrize("payload", [0.0, 10.0])
def test_compensate_delay_restores_the_gauss_seidel_accuracy_in_libcosim(fmus, payload):
    plant, ctrl = fmus
    extra = {"compensate_delay": True, "prediction_payload": payload}
    m = libcosim_run(plant, ctrl, "pismc_continuous", payload, extra)
    own = metrics(run(plant, ctrl, Scenario(payload=payload, master="jacobi", controller=extra)))
    err_gs, tv_gs = GAUSS_SEIDEL[payload]
    print(f"libcosim, compensated, {payload:g} kg: {m}; own Jacobi {own['max_error_deg']}, {own['tv_u_per_s']}")
    for got in (m, own):
        assert np.all(np.array(got["max_error_deg"]) <= 1.5 * np.array(err_gs)), got["max_error_deg"]
        assert np.all(np.array(got["tv_u_per_s"]) <= 3.0 * np.array(tv_gs)), got["tv_u_per_s"]
    assert m["max_error_deg"] == pytest.approx(own["max_error_deg"], rel=0.05)


def test_libcosim_sets_the_law(fmus):
    """law = 3 through libcosim's integer initial value: IJC's gravity sag (MODEL.md §8, 10 kg:
    15.6 / 34 / 85 deg over the whole move), the same as this project's Jacobi master gives."""
    plant, ctrl = fmus
    m = libcosim_run(plant, ctrl, "ijc", 10.0, steps=10_000)
    own = metrics(run(plant, ctrl, Scenario(law="ijc", payload=10.0, master="jacobi", t_end=1.0)))
    print(f"libcosim, IJC, 10 kg, 1 s: {m['max_error_deg']}; own Jacobi {own['max_error_deg']}")
    assert np.all(np.array(m["max_error_deg"]) > 2.0), m  # PISMC stays under 0.4 deg
    assert m["max_error_deg"] == pytest.approx(own["max_error_deg"], rel=0.02)
