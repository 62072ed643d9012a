"""Conformance: binary hygiene of both packaged FMUs (exports, dependencies, glibc version)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from conformance.child import FMUS, require_fmus  # noqa: E402
from conformance.hygiene import inspect_fmu  # noqa: E402


@pytest.mark.parametrize("fmu", FMUS, ids=lambda p: p.stem)
def test_binary_hygiene(fmu):
    require_fmus()
    r = inspect_fmu(fmu)
    print(f"{fmu.name}: {r['export_count']} exports, NEEDED {r['needed']}, newest GLIBC_{r['newest_glibc']} ({r['newest_glibc_symbols']})")
    assert r["unexpected_exports"] == [], "only fmi2* may leave an FMU (see fmus/exports.map)"
    assert r["missing_exports"] == []
    assert r["export_count"] == 44
    assert r["unexpected_needed"] == [], r["needed"]
    assert r["newest_glibc"] is not None
    # Recorded in out/conformance.md; the linux64 binary is built against glibc 2.17 (issue 13).
    major, minor = map(int, r["newest_glibc"].split(".")[:2])
    assert (major, minor) <= (2, 17), r
