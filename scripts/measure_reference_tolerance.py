"""Measures what the reference-CSV tolerance (tests/python/test_simulate.py, RTOL) must allow and
must catch, on the plant's open-loop reference run (hydro_pismc.apps.reference.OPEN_LOOP):

- rounding-level changes: a debug vs a release build of the same source, and a relative 1e-15
  perturbation of the input amplitudes;
- real changes: a relative 1e-6 change of the payload, and the integrator's own error
  (integrator.max_step = 1e-4 vs 1e-4 / 16).

Each figure is max |a - b| over the run divided by the signal's largest magnitude, worst signal.

    .venv/bin/python scripts/measure_reference_tolerance.py
(packages a debug and a release FMU into a temporary directory first)
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from hydro_pismc.apps import reference as r

REPO = Path(__file__).resolve().parents[1]


def deviation(a, b):
    d = {n: float(np.max(np.abs(a[n] - b[n])) / np.max(np.abs(a[n]))) for n in r.PLANT_SIGNALS}
    worst = max(d, key=d.get)
    return worst, d[worst], max(d[f"theta[{i}]"] for i in (1, 2, 3))


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        fmus = {}
        for profile in ("release", "debug"):
            out = Path(tmp) / profile
            subprocess.run(
                [sys.executable, "-m", "hydro_pismc.apps.package", "--profile", profile, "--out", str(out),
                 "--only", "HydraulicManipulator"],
                cwd=REPO, check=True,
            )
            fmus[profile] = out / "HydraulicManipulator.fmu"
        rel = fmus["release"]
        base = r.plant_open_loop(rel, record_every=r.CSV_EVERY)
        cases = {"debug vs release build": r.plant_open_loop(fmus["debug"], record_every=r.CSV_EVERY)}
        cfg = dict(r.OPEN_LOOP, amplitude_V=tuple(a * (1 + 1e-15) for a in r.OPEN_LOOP["amplitude_V"]))
        cases["input amplitude x (1 + 1e-15)"] = r.plant_open_loop(rel, cfg, record_every=r.CSV_EVERY)
        cfg = dict(r.OPEN_LOOP, payload=r.OPEN_LOOP["payload"] * (1 - 1e-6))
        cases["payload x (1 - 1e-6)"] = r.plant_open_loop(rel, cfg, record_every=r.CSV_EVERY)
        original = r.plant_start_values
        r.plant_start_values = lambda cfg=r.OPEN_LOOP: {**original(cfg), "integrator.max_step": 1e-4 / 16}
        cases["integrator.max_step / 16"] = r.plant_open_loop(rel, record_every=r.CSV_EVERY)
        r.plant_start_values = original
        for what, other in cases.items():
            worst, value, theta = deviation(base, other)
            print(f"{what:32s} worst {worst:12s} {value:.2e}   (theta: {theta:.2e})")


if __name__ == "__main__":
    main()
