"""Conformance: valgrind memcheck of both FMUs (tests/conformance/memcheck.py). 10^4
instantiate/free cycles of both FMUs with work in between, and a closed-loop run of
hydro-pismc cosim (1 s here, h = 1e-4; the long run does the full 4 s), both on the real
Python binary: zero bytes definitely lost and zero memcheck errors attributable to our .so."""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from conformance import memcheck  # noqa: E402
from conformance.child import require_fmus  # noqa: E402

CYCLES = 10_000
COSIM_SECONDS = 1.0


def test_memcheck_cycles_and_closed_loop(tmp_path):
    require_fmus()
    if shutil.which("valgrind") is None:
        pytest.fail("valgrind is not installed (apt-get install valgrind; .ci/run installs it)")
    results = memcheck.run(CYCLES, COSIM_SECONDS, tmp_path)
    for r in results:
        print(f"{r['label']}: {r['seconds']} s, exit {r['exit_code']}; " + "; ".join(r["summary_lines"]))
    for r in results:
        assert r["exit_code"] == 0, (r["label"], r["stderr_tail"], r["stdout_tail"])
        assert r["ours_definitely_lost_bytes"] == 0, json.dumps(r["ours_errors"][:5], indent=1)
        assert r["ours_errors"] == [], json.dumps(r["ours_errors"][:5], indent=1)
    # The runs did what they claim.
    assert f"{CYCLES} cycles of 2 FMUs done" in results[0]["stdout_tail"]
    assert "max_error_deg" in results[1]["stdout_tail"]
