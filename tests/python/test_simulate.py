"""Open-loop runs through fmpy: simulate_fmu with an input signal, and the committed reference CSV."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import REPO

from hydro_pismc.apps import reference

CSV = REPO / "tests" / "data" / "hydraulic_manipulator_open_loop.csv"

# The committed CSV is matched to RTOL times each column's largest magnitude over the run.
# Measured with scripts/measure_reference_tolerance.py: debug and release builds of the same source
# give identical bits, and perturbing the input amplitudes by a relative 1e-15 moves the run by at
# most 2.6e-14 of the column scale (alpha_m; 1.2e-15 on theta): the run amplifies rounding only
# mildly, so rounding-level changes (compiler, a reordered sum) stay about 4000x below RTOL. A
# relative 1e-6 change of the payload moves the run by 1.0e-6 (caught 10^4-fold), and the
# integrator's own discretisation error (max_step vs max_step/16) is 1.25e-9 on alpha_m, so a
# change of the integration scheme or its step is caught as well.
RTOL = 1e-10


def test_simulate_fmu_open_loop_with_input(plant_fmu):
    from fmpy import simulate_fmu

    t = np.linspace(0.0, 1.0, 1001)
    signal = np.zeros(t.size, dtype=[("time", float), ("u[1]", float), ("u[2]", float), ("u[3]", float)])
    signal["time"] = t
    signal["u[1]"] = 2.0 * np.sin(2 * np.pi * 2.0 * t)
    signal["u[2]"] = 1.0
    signal["u[3]"] = -1.0
    outputs = ["theta[1]", "theta[2]", "theta[3]", "p_L[1]", "p_L[2]", "p_L[3]", "omega[1]", "u[1]"]
    start = {"payload": 5.0, "theta0[2]": math.radians(-60.0), "theta0[3]": math.radians(30.0)}
    res = simulate_fmu(
        str(plant_fmu),
        start_time=0.0,
        stop_time=1.0,
        output_interval=1e-3,
        start_values=start,
        input=signal,
        output=outputs,
        validate=True,
    )
    assert len(res) == 1001
    assert res["time"][-1] == pytest.approx(1.0)
    for name in outputs:
        assert np.all(np.isfinite(res[name])), name
    # It starts where asked, at rest, and moves under the input.
    assert res["theta[2]"][0] == pytest.approx(math.radians(-60.0), abs=1e-15)
    assert res["theta[3]"][0] == pytest.approx(math.radians(30.0), abs=1e-15)
    assert res["omega[1]"][0] == 0.0
    for i in (1, 2, 3):
        assert np.ptp(res[f"theta[{i}]"]) > math.radians(1.0), i
    # The waist follows the sine command: its speed changes sign.
    assert res["omega[1]"].max() > 0.05 and res["omega[1]"].min() < -0.05
    # The input reached the FMU: fmpy records, at t_k+1, the u the FMU held over [t_k, t_k+1].
    assert np.allclose(res["u[1]"][1:], signal["u[1]"][:-1], atol=1e-12)


def test_simulate_fmu_default_experiment_runs(plant_fmu):
    """Defaults only (DefaultExperiment: 0..4 s, step 1e-4): upright arm, no load, u = 0 stays put."""
    from fmpy import simulate_fmu

    res = simulate_fmu(str(plant_fmu), output_interval=1e-2, output=["theta[1]", "theta[2]", "theta[3]"])
    assert res["time"][-1] == pytest.approx(4.0)
    for i in (1, 2, 3):
        assert np.all(res[f"theta[{i}]"] == 0.0)


def test_open_loop_matches_committed_reference_csv(plant_dir):
    assert CSV.is_file(), f"{CSV} missing: bash scripts/generate_reference.sh"
    ref = reference.read_csv(CSV)
    got = reference.plant_open_loop(plant_dir, record_every=reference.CSV_EVERY)
    assert set(ref) == {"time", *reference.INPUTS, *reference.PLANT_SIGNALS}
    assert len(ref["time"]) == len(got["time"]) == 401
    np.testing.assert_array_equal(ref["time"], got["time"])
    for name in reference.INPUTS:
        np.testing.assert_array_equal(ref[name], got[name], err_msg=name)
    worst = {}
    for name in reference.PLANT_SIGNALS:
        scale = np.max(np.abs(ref[name]))
        assert scale > 0, name
        worst[name] = float(np.max(np.abs(got[name] - ref[name])) / scale)
    bad = {k: v for k, v in worst.items() if not v <= RTOL}
    assert not bad, f"deviation / column scale above {RTOL}: {bad}"


def test_reference_run_moves_and_sags():
    """The committed run itself is meaningful: every joint moves, the shoulder sinks."""
    ref = reference.read_csv(CSV)
    for i in (1, 2, 3):
        assert np.ptp(ref[f"theta[{i}]"]) > math.radians(5.0)
    assert ref["theta[2]"][-1] < math.radians(-120.0)
    assert np.all(np.abs(ref["p_L[2]"]) < 21e6)
