"""Callers the standard does not allow (issue 12, items 1–3): nested calls from the logger
callback, a second thread on a busy instance, freed/stale/foreign/forged handles. Each driver of
tests/conformance/reentrancy.py runs in a child process (a crash fails the check instead of
ending the session), natively and under valgrind memcheck: zero errors in our libraries."""

from __future__ import annotations

import json
import re
import shutil
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from conformance import memcheck  # noqa: E402
from conformance.child import FMUS, require_fmus, run_module  # noqa: E402
from conformance.reentrancy import INSTANCE_FUNCTIONS  # noqa: E402


def counts(stdout: str, name: str) -> tuple[int, int]:
    m = re.search(rf"^{name}: (\d+) cases, (\d+) failures$", stdout, re.M)
    assert m, stdout[-2000:]
    return int(m.group(1)), int(m.group(2))


@pytest.mark.parametrize("what", ["nested", "threads", "handles"])
def test_driver_natively(what):
    require_fmus()
    out = run_module("conformance.reentrancy", what, *FMUS, timeout=600)
    assert not out.crashed, (out.describe(), out.stderr[-3000:])
    cases, failures = counts(out.stdout, what)
    assert failures == 0, out.stdout[-4000:]
    assert out.returncode == 0, out.stderr[-2000:]
    if what == "nested":
        # Every instance function nested inside every one, for both FMUs.
        assert cases == 2 * len(INSTANCE_FUNCTIONS) ** 2


@pytest.mark.parametrize("what", ["nested", "threads", "handles"])
def test_driver_under_valgrind(what, tmp_path):
    require_fmus()
    if shutil.which("valgrind") is None:
        pytest.fail("valgrind is not installed (apt-get install valgrind; .ci/run installs it)")
    r = memcheck.run_under_valgrind(what, ["-m", "conformance.reentrancy", what, *map(str, FMUS)], tmp_path, timeout=1800)
    print(f"{what}: {r['seconds']} s; " + "; ".join(r["summary_lines"]))
    assert r["exit_code"] == 0, (r["stdout_tail"], r["stderr_tail"])
    assert r["ours_errors"] == [], json.dumps(r["ours_errors"][:5], indent=1)
    assert r["ours_definitely_lost_bytes"] == 0
    cases, failures = counts(r["stdout_tail"], what)
    assert cases > 0 and failures == 0
