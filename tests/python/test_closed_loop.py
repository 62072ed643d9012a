"""The paper's study through fmpy: PismcController against HydraulicManipulator (issue #3).

Bounds are the issue's acceptance criteria; MODEL.md §8 gives what a faithful implementation
reaches (e.g. PISMC continuous 0.026 / 0.17 / 0.35 deg at 0 kg), so each bound has a margin of at
least ~40 % over the expected value and fails if the controller is broken (a wrong K, C, Ω or
switching law moves these by far more).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from conftest import REPO
from hydro_pismc.cosim import Scenario, metrics, run
from hydro_pismc.fmu import Fmu

CONTROLLER_FMU = Path(os.environ.get("HYDRO_PISMC_CONTROLLER_FMU", REPO / "dist" / "PismcController.fmu"))


@pytest.fixture(scope="module")
def fmus(plant_fmu):
    if not CONTROLLER_FMU.is_file():
        pytest.fail(f"{CONTROLLER_FMU} does not exist: package the FMUs first")
    return plant_fmu, CONTROLLER_FMU


@pytest.fixture(scope="module")
def study(fmus):
    plant, ctrl = fmus
    runs = {}
    for law, payload in [("pismc_continuous", 0.0), ("pismc_continuous", 10.0), ("pismc_sign", 10.0), ("ijc", 0.0), ("ijc", 10.0)]:
        runs[(law, payload)] = metrics(run(plant, ctrl, Scenario(law=law, payload=payload)))
    return runs


@pytest.mark.parametrize("payload", [0.0, 10.0])
def test_pismc_continuous_tracks_within_half_a_degree(study, payload):
    m = study[("pismc_continuous", payload)]
    assert max(m["max_error_deg"]) <= 0.5, m
    assert max(m["final_error_deg"]) <= 0.01, m


@pytest.mark.parametrize("payload", [0.0, 10.0])
def test_ijc_is_at_least_five_times_worse_on_every_joint(study, payload):
    p, i = study[("pismc_continuous", payload)], study[("ijc", payload)]
    for j in range(3):
        assert i["max_error_deg"][j] >= 5 * p["max_error_deg"][j], (j + 1, i, p)


def test_pismc_is_insensitive_to_payload(study):
    e0, e10 = study[("pismc_continuous", 0.0)], study[("pismc_continuous", 10.0)]
    for j in range(3):
        assert e10["max_error_deg"][j] <= 1.5 * e0["max_error_deg"][j], (j + 1, e0, e10)


def test_sign_law_chatters_continuous_law_does_not(study):
    s, c = study[("pismc_sign", 10.0)], study[("pismc_continuous", 10.0)]
    for j in range(3):
        assert s["tv_u_per_s"][j] >= 100 * c["tv_u_per_s"][j], (j + 1, s, c)
    assert max(s["max_error_deg"]) <= 1.0, s


def test_certificate_is_published_as_calculated_parameters(fmus):
    _, ctrl = fmus
    with Fmu(ctrl) as c:
        c.initialize()
        alpha, beta, *g = c.get("alpha", "beta_s", "gamma_min[1]", "gamma_min[2]", "gamma_min[3]")
        eff = c.get("gamma_effective[1]", "gamma_effective[2]", "gamma_effective[3]")
        assert abs(alpha - 3.216) / 3.216 < 0.01
        assert abs(beta - 0.4577) / 0.4577 < 0.01
        for got, want in zip(g, [41.90, 39.64, 5.642]):
            assert abs(got - want) / want < 0.01
        assert eff == pytest.approx([1.1 * x for x in g], rel=1e-12)
        assert c.get1("gamma_certified") is True


@pytest.mark.parametrize(
    "name, value",
    [("poles[2]", 0.5), ("poles[1]", 0.0)],
)
def test_impossible_designs_are_refused_at_initialization_naming_the_parameter(fmus, name, value):
    _, ctrl = fmus
    messages = []
    with Fmu(ctrl, logger=lambda *m: messages.append(m)) as c:
        c.slave.setupExperiment(startTime=0.0)
        c.set({name: value})
        c.slave.enterInitializationMode()
        with pytest.raises(Exception):
            c.slave.exitInitializationMode()
        assert any(name in text for *_, text in messages), messages


def test_gamma_below_the_bounds_is_accepted_with_a_warning(fmus):
    _, ctrl = fmus
    messages = []
    with Fmu(ctrl, logger=lambda *m: messages.append(m), logging_on=True) as c:
        c.initialize({"gamma_from_certificate": False, "gamma[1]": 1.0, "gamma[2]": 1.0, "gamma[3]": 1.0})
        assert c.get1("gamma_certified") is False
        assert any(status == 1 and "certificate" in text for _, status, _, text in messages), messages


def test_negative_gamma_and_u_max_and_nonpositive_delta0_are_refused(fmus):
    # delta0 is tunable, so its "> 0" is checked when it is set, not only at the design.
    _, ctrl = fmus
    with Fmu(ctrl) as c:
        for name, value in (("gamma[1]", -1.0), ("u_max", -1.0), ("delta0[3]", 0.0), ("delta0[1]", -1.0)):
            with pytest.raises(Exception):
                c.set({name: value})
