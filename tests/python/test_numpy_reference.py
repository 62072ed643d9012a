"""The independent numpy implementation (hydro_pismc.apps.numpy_reference, written from MODEL.md) against
MODEL.md's numbers and against the FMU closed loop (issue 5).

Tolerance. Both compute the same equations in IEEE doubles in a different order, so they differ by
rounding: measured ≤ 5e-15 of each joint's |θ| range and ≤ 1.5e-14 V on u over 0.5 s (the FMU's
inertia solve multiplies by reciprocals, the numpy one solves directly). The loop is
robust by design, so a real modelling difference shows up small: a 1e-6 relative change of β_e, Kt
or m3 in the plant moves θ by 3.7e-10 … 1.2e-9 (relative, the most sensitive joint) and u by
6e-9 … 8e-8 V. The bounds, 1e-12 relative on θ and 1e-11 V on u, sit ≥ 200× above the rounding
and ≥ 300× below a 1e-6 parameter error. (A 1e-6 relative bound on θ would miss parameter errors of
a few percent.)
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hydro_pismc.apps import numpy_reference as nr
from hydro_pismc.cosim import Scenario, run
from test_closed_loop import fmus  # noqa: F401  (fixture)

THETA_REL = 1e-12
U_ABS = 1e-11


@pytest.mark.parametrize(
    "theta_deg, mp, diag, m23, g",
    [
        ((0, 0, 0), 0, (0.4925, 1.8941, 0.0895), 0.2346, (0, 0, 0)),
        ((0, -90, 0), 10, (9.7096, 9.3746, 1.9653), 3.9805, (0, 120.083, 45.783)),
        ((0, -90, 45), 10, (7.5528, 8.1942, 1.9653), 3.3902, (0, 106.673, 32.374)),
        ((0, -90, 45), 0, (2.1056, 1.8091, 0.0895), 0.1921, (0, 34.271, 2.331)),
    ],
)
def test_arm_matches_the_model_test_vectors(theta_deg, mp, diag, m23, g):
    M, c, gv = nr.arm_terms(nr.PLANT_DEFAULTS, mp, np.radians(theta_deg), np.zeros(3))
    assert np.diag(M) == pytest.approx(diag, abs=6e-5)
    assert M[1, 2] == pytest.approx(m23, abs=6e-5) and M[2, 1] == M[1, 2]
    assert gv == pytest.approx(g, abs=6e-4)
    assert np.all(c == 0.0)


def test_design_matches_model_section_7():
    d = nr.design(nr.PLANT_DEFAULTS, nr._with_overrides(nr.CONTROLLER_DEFAULTS, {}))
    assert d.B3 == pytest.approx(np.array([[10166.6, 0, 0], [0, 28510.6, -46801.5], [0, -46801.5, 114498.7]]), abs=0.06)
    assert d.alpha == pytest.approx(3.216, abs=6e-4)
    assert d.beta_s == pytest.approx(0.4577, abs=6e-5)
    assert d.gamma_min == pytest.approx([41.90, 39.64, 5.642], abs=6e-3)
    assert 1 / d.C[:, 2::3].diagonal() == pytest.approx([1 / 9.836e-5, 1 / 1.0660e-4, 1 / 2.6545e-5], rel=1e-4)
    eig = np.sort(np.linalg.eigvals(d.A + d.B @ d.K).real)
    assert eig == pytest.approx(sorted([-10, -15, -20] * 3), abs=1e-6)


@pytest.mark.parametrize("law, payload", [("pismc_continuous", 10.0), ("pismc_sign", 0.0), ("ijc", 10.0)])
def test_numpy_closed_loop_matches_the_fmus(fmus, law, payload):
    plant, ctrl = fmus
    sc = Scenario(law=law, payload=payload, t_end=0.5)
    a = run(plant, ctrl, sc)
    b = nr.run(sc)
    scale = np.abs(a.theta).max(axis=0)
    rel = np.abs(a.theta - b.theta).max(axis=0) / scale
    du = np.abs(a.u - b.u).max(axis=0)
    print(f"{law}, {payload:g} kg: theta rel {rel}, u abs {du}")
    assert np.all(rel <= THETA_REL), rel
    assert np.all(du <= U_ABS), du
    assert np.abs(a.p_l - b.p_l).max() <= 1e-9 * np.abs(a.p_l).max()
    assert np.array_equal(a.t, b.t)


def test_numpy_reference_sees_a_parameter_error(fmus):
    """The bounds are tight enough: a 1e-6 relative change of beta_e in the numpy plant fails them."""
    plant, ctrl = fmus
    a = run(plant, ctrl, Scenario(payload=10.0, t_end=0.5))
    b = nr.run(Scenario(payload=10.0, t_end=0.5, plant={"beta_e": 6.9e8 * (1 + 1e-6)}))
    rel = np.abs(a.theta - b.theta).max(axis=0) / np.abs(a.theta).max(axis=0)
    assert rel.max() > 100 * THETA_REL
    assert math.isfinite(rel.max())


def test_the_fmus_declared_starts_are_the_numpy_reference_s_reading_of_model_md():
    """The §5–§7 defaults are declared once for the FMUs (src/fmus/plant_parameters.rs and the
    controller's interface.rs); the numpy reference took its own from MODEL.md. Both XMLs must
    carry exactly those numbers, the plant's parameters in both FMUs."""
    from pathlib import Path

    from hydro_pismc.model_description import parse

    repo = Path(__file__).resolve().parents[2]
    plant = parse(repo / "modelDescription" / "HydraulicManipulator.xml")
    ctrl = parse(repo / "modelDescription" / "PismcController.xml")
    for md in (plant, ctrl):
        physical = [v.name for v in md.variables if v.name in nr.PLANT_DEFAULTS]
        assert sorted(physical) == sorted(nr.PLANT_DEFAULTS), md.model_identifier
        for name, value in nr.PLANT_DEFAULTS.items():
            assert float(md.variable(name).start) == value, (md.model_identifier, name)
    for name, value in nr.CONTROLLER_DEFAULTS.items():
        values = value if isinstance(value, tuple) else (value,)
        names = [f"{name}[{i + 1}]" for i in range(len(values))] if isinstance(value, tuple) else [name]
        for n, v in zip(names, values):
            start = ctrl.variable(n).start
            got = (start == "true") if isinstance(v, bool) else float(start)
            assert got == v, n
