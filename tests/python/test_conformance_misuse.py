"""Conformance: randomised misuse of both FMUs' C API (tests/conformance/misuse.py) for at least
10^5 calls, in a child process: a crash (exit by a signal), a hang or any broken invariant fails.

CI and the long run (bash scripts/conformance.sh --long, 10^7 calls) run it without
--avoid-known-hangs (kept in misuse.py for bisecting the controller hang it found, now fixed)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from conformance.child import FMUS, require_fmus, run_module  # noqa: E402

CALLS = 120_000


def test_random_misuse_survives(tmp_path):
    require_fmus()
    out = tmp_path / "misuse.json"
    r = run_module("conformance.misuse", *FMUS, "--calls", CALLS, "--seed", 20260612, "--json", out, timeout=900)
    assert not r.crashed, f"the FMU crashed the process ({r.describe()}): {r.stderr[-3000:]}"
    summary = json.loads(out.read_text())
    print(json.dumps({k: summary[k] for k in ("calls", "failures", "elapsed_s", "by_status", "checks")}, indent=1))
    assert summary["failures"] == 0, json.dumps(summary["failure_list"][:10] + summary["failure_histories"][:1], indent=1)
    assert r.returncode == 0, r.stderr[-3000:]
    assert summary["calls"] >= 100_000
    # The run reached every function and both outcomes, and exercised the oracle.
    assert len(summary["by_function"]) >= 34
    assert summary["by_status"].get("OK", 0) > 10_000 and summary["by_status"].get("Error", 0) > 10_000
    assert summary["checks"]["calls the table forbids"] > 1000
    assert summary["checks"]["refused calls checked byte-identical"] > 100
