"""The run does not depend on how it is cut into communication steps beyond the integrator's error.

The input is piecewise constant, changing every P = 4e-4 s; every cutting below lands on those
change points. Deviations are max |a - b| over the run divided by the signal's largest magnitude.

Measured with the release build (4 s, payload 10 kg, theta0 = [0, -90, 45] deg):
- h = 1e-4 vs h = 4e-4 (4 RK4 sub-steps of 1e-4 each: the same sub-steps up to rounding of
  h / n and of t): 2.1e-14 (alpha_m; 7.5e-15 on theta). Bound: 1e-12, rounding only.
- h = 1e-4 vs an irregular cut of every P into 0.1, 0.3, 0.05, 0.4, 0.15 P (sub-steps of
  4e-5 ... 8e-5 s: different RK4 grids): 1.1e-9 (alpha_m; 2e-12 on theta, 3.8e-10 on p_L). That is
  the integrator's discretisation error: the h = 1e-4 run itself is 1.45e-9 away from a run at
  max_step / 16. Bound: 5e-9, and at most twice the h = 1e-4 run's own distance to max_step / 16
  (measured in the test, so the bound follows the integrator rather than a frozen number).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import LOADED, OUTPUTS

from hydro_pismc.fmu import Fmu

P = 4e-4
T_END = 4.0
N_PERIODS = round(T_END / P)
IRREGULAR = [0.1, 0.3, 0.05, 0.4, 0.15]


def u_period(j: int) -> list[float]:
    t = j * P
    return [0.8 * math.sin(2 * math.pi * 1.3 * t), 0.6 * math.sin(2 * math.pi * 0.7 * t + 0.5), -0.5 * math.cos(2 * math.pi * 2.1 * t)]


def run(plant_dir, fractions: list[float], max_step: float | None = None) -> np.ndarray:
    """Outputs at the end of every input period; each period cut into ``fractions`` of P."""
    start = dict(LOADED)
    if max_step is not None:
        start["integrator.max_step"] = max_step
    assert abs(sum(fractions) - 1.0) < 1e-12
    rows = []
    with Fmu(plant_dir, logger=lambda *a: None) as plant:
        plant.initialize(start, stop_time=T_END)
        t = 0.0
        for j in range(N_PERIODS):
            plant.set(dict(zip(("u[1]", "u[2]", "u[3]"), u_period(j))))
            acc = 0.0
            for i, f in enumerate(fractions):
                acc += f
                t_next = (j + 1) * P if i == len(fractions) - 1 else j * P + acc * P
                plant.step(t_next - t, t)
                t = t_next
            rows.append(plant.get(*OUTPUTS))
    return np.array(rows)


def deviation(a: np.ndarray, b: np.ndarray) -> dict[str, float]:
    scale = np.max(np.abs(a), axis=0)
    return dict(zip(OUTPUTS, np.max(np.abs(a - b), axis=0) / scale))


@pytest.fixture(scope="module")
def fine(plant_dir):
    return run(plant_dir, [0.25] * 4)  # h = 1e-4


def test_commensurate_cut_differs_only_by_rounding(plant_dir, fine):
    coarse = run(plant_dir, [1.0])  # h = 4e-4: 4 sub-steps of 1e-4
    d = deviation(fine, coarse)
    worst = max(d, key=d.get)
    print(f"h=1e-4 vs h=4e-4: worst {worst} {d[worst]:.3e}")
    assert d[worst] <= 1e-12, d


def test_irregular_cut_differs_by_the_integrator_error(plant_dir, fine):
    irregular = run(plant_dir, IRREGULAR)
    accurate = run(plant_dir, [1.0], max_step=1e-4 / 16)
    d = deviation(fine, irregular)
    own = deviation(fine, accurate)
    worst = max(d, key=d.get)
    print(f"h=1e-4 vs irregular: worst {worst} {d[worst]:.3e}; h=1e-4 vs max_step/16: {max(own.values()):.3e}")
    assert d[worst] <= 5e-9, d
    assert d[worst] <= 2 * max(own.values()), (d, own)
    # The integrator itself meets the accuracy target (1e-6 against 1/16 of the step).
    assert max(own.values()) <= 1e-6
