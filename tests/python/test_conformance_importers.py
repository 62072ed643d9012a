"""Conformance, importers: fmpy validates both FMUs clean (API and CLI) and runs each one alone
with its own driver. (libcosimpy: test_libcosimpy.py; the Rust `fmi` crate:
tests/importer_fmi_crate.rs in cargo test; fmpy in closed loop: test_closed_loop.py.)"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from conformance.child import FMUS, require_fmus  # noqa: E402


@pytest.mark.parametrize("fmu", FMUS, ids=lambda p: p.stem)
def test_fmpy_validation_is_clean(fmu):
    require_fmus()
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(fmu)) == []
    proc = subprocess.run([sys.executable, "-m", "fmpy.cli", "validate", str(fmu)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


@pytest.mark.parametrize("fmu", FMUS, ids=lambda p: p.stem)
def test_fmpy_simulate_fmu_runs_each_fmu(fmu):
    require_fmus()
    from fmpy import read_model_description, simulate_fmu

    md = read_model_description(str(fmu))
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    result = simulate_fmu(str(fmu), stop_time=0.05, output_interval=1e-3, step_size=1e-4, output=outputs, validate=True)
    assert len(result) >= 50
    assert all(math.isfinite(float(result[name][-1])) for name in outputs)
