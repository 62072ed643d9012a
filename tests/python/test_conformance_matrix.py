"""Conformance: every exported FMI function in every reachable state of both FMUs, compared with
the FMI 2.0 state-machine table of tests/conformance/table.py (run in a child process: a crash
fails the test instead of ending the session)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from conformance import table  # noqa: E402
from conformance.capi import CO_SIMULATION_FUNCTIONS as FUNCTIONS  # noqa: E402
from conformance.child import FMUS, PASS_THROUGH, require_fmus, run_module  # noqa: E402


def test_call_sequence_matrix(tmp_path):
    require_fmus()
    out = tmp_path / "matrix.json"
    r = run_module("conformance.matrix", *FMUS, "--json", out, timeout=300)
    assert not r.crashed, f"the matrix run crashed ({r.describe()}): {r.stderr[-3000:]}"
    cases = json.loads(out.read_text())
    failed = [c for c in cases if not c["ok"]]
    assert not failed, "\n".join(f"{c['fmu']} | {c['state']} | {c['function']}: {c.get('why')}" for c in failed[:40])
    assert r.returncode == 0, r.stderr[-3000:]
    # Every function in every reachable state (and the 'after a refused call' variants), both FMUs.
    for fmu in ("HydraulicManipulator", "PismcController"):
        seen = {(c["state"], c["function"]) for c in cases if c["fmu"] == fmu}
        for state in table.REACHABLE:
            for variant in (state, f"{state} after a refused call"):
                missing = [f for f in FUNCTIONS if (variant, f) not in seen]
                assert not missing, (fmu, variant, missing)
    assert len(cases) >= 2 * 10 * 34


def test_table_covers_the_whole_api():
    assert set(table.ALLOWED) == set(FUNCTIONS) and len(FUNCTIONS) == 34


def test_every_fmu_of_the_family_refuses_the_others_components(tmp_path):
    """All four FMUs in one process, each called with the others' live components: the
    pass-through pair has the real FMUs' variables, so only the per-model handle marker can tell
    their instances apart."""
    require_fmus()
    out = tmp_path / "foreign.json"
    r = run_module("conformance.matrix", *FMUS, *PASS_THROUGH, "--foreign-only", "--json", out, timeout=300)
    assert not r.crashed, f"the run crashed ({r.describe()}): {r.stderr[-3000:]}"
    cases = json.loads(out.read_text())
    failed = [c for c in cases if not c["ok"]]
    assert not failed, "\n".join(f"{c['fmu']} | {c['state']} | {c['function']}: {c['got']}" for c in failed[:40])
    assert {c["fmu"] for c in cases} == {"HydraulicManipulator", "PismcController", "PassThroughPlant",
                                        "PassThroughController"}
    assert len(cases) >= 4 * 3 * 20
