"""Conformance: extreme parameter values (tests/conformance/extremes.py). Every settable Real
parameter of both FMUs, alone, at each extreme value its rules accept: initialization and steps
answer in bounded time (a call still running after 3 s is a hang) and never crash. This scan
found the controller's initialization looping forever on a non-finite nominal model
(e.g. Dm = 1e200; fixed in src/control/certificate.rs)."""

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


@pytest.mark.parametrize("fmu", [PLANT, CONTROLLER], ids=lambda p: p.stem)
def test_every_extreme_parameter_answers_in_bounded_time(fmu, tmp_path):
    results = extremes.run(fmu, str(tmp_path / "extremes.jsonl"), deadline=3.0)
    assert len(results) == len(extremes.cases(extremes.Library.open(fmu)))
    bad = [r for r in results if r["result"] == "hang" or r["result"].startswith("crash")]
    assert not bad, bad
