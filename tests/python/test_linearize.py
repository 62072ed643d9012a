"""`hydro-pismc linearize`: the plant's linearization from its directional derivatives, against
MODEL.md's figures (§5 modes) and §7.1's nominal model (numpy_reference's independent reading)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hydro_pismc.apps import linearize as lin


@pytest.mark.parametrize("theta, mode", [((0.0, -90.0, 0.0), 35.5), ((90.0, -90.0, 45.0), 38.1)])
def test_the_shoulder_mode_is_model_md_s(plant_fmu, theta, mode):
    # §5: "the shoulder's coupled hydraulic mode at 10 kg is 35.5 rad/s at [0, -90°, 0] and 38.1
    # rad/s at the goal pose" (moduli of a complex pair).
    r = lin.linearize(plant_fmu, 10.0, theta)
    moduli = np.abs(r["eigenvalues"][np.abs(r["eigenvalues"].imag) > 1.0])
    assert np.min(np.abs(moduli - mode)) < 0.05, moduli


@pytest.mark.parametrize("payload, theta", [(10.0, (90.0, -90.0, 45.0)), (0.0, (-60.0, -45.0, 90.0)),
                                            (5.0, (30.0, -120.0, 60.0))])
def test_at_rest_the_plant_is_the_nominal_model_up_to_the_named_terms(plant_fmu, payload, theta):
    r = lin.linearize(plant_fmu, payload, theta)
    assert r["A_vs_nominal_plus_secant_term"] <= 1e-12
    assert r["B_vs_nominal_times_kq_ratio"] <= 1e-12
    # The terms are not negligible: the relation is what closes the gap.
    assert r["A_vs_nominal"] > 1e-3 and r["B_vs_nominal"] > 1e-3


def test_at_the_nominal_load_pressure_b_is_the_nominal_b(plant_fmu):
    r = lin.linearize(plant_fmu, 10.0, (90.0, -90.0, 45.0), p_l_ratio=0.4)
    assert r["B_vs_nominal"] <= 1e-12


def test_the_command_prints_and_writes_the_matrices(plant_fmu, tmp_path, capsys):
    out = tmp_path / "lin.json"
    assert lin.main(["--fmu", str(plant_fmu), "--payload", "10", "--theta", "90", "-90", "45", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    for head in ("A = d(der x)/dx", "B = ", "C = ", "D = ", "eigenvalues of A"):
        assert head in text
    data = json.loads(out.read_text())
    assert np.array(data["A"]).shape == (9, 9) and np.array(data["D"]).shape == (len(data["outputs"]), 9)
