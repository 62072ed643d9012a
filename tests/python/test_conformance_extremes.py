"""Conformance: extreme parameter values (tests/conformance/extremes.py). Every settable Real
parameter, alone, at each extreme value its rules accept: initialization and steps answer in
bounded time and never crash. The plant over the whole table; the controller over the values
it survives, plus the case that used to hang (a non-finite nominal model made the certificate's SVD spin)."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from conformance import extremes  # noqa: E402
from conformance.child import CONTROLLER, PLANT, TESTS, require_fmus  # noqa: E402


@pytest.fixture(autouse=True)
def _child_env(monkeypatch):
    require_fmus()
    monkeypatch.chdir(TESTS)
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(TESTS), str(TESTS.parent / "python")]))


def bad(results):
    return [r for r in results if r["result"] == "hang" or r["result"].startswith("crash")]


def test_plant_survives_every_extreme_parameter(tmp_path):
    results = extremes.run(PLANT, str(tmp_path / "plant.jsonl"), deadline=3.0)
    assert len(results) == len(extremes.cases(extremes.Library.open(PLANT)))
    assert not bad(results), bad(results)


def test_controller_survives_moderately_extreme_parameters(tmp_path):
    results = extremes.run(CONTROLLER, str(tmp_path / "ctl.jsonl"), values=[1e-30, 1e30, -1e30], deadline=3.0)
    assert not bad(results), bad(results)


def test_controller_initialization_returns_for_a_huge_motor_displacement(tmp_path):
    results = extremes.run(CONTROLLER, str(tmp_path / "hang.jsonl"), values=[1e200], names=["Dm"], deadline=3.0)
    assert not bad(results), bad(results)
