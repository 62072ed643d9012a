"""Shared fixtures for the FMU tests.

The tests exercise the packaged FMU, dist/HydraulicManipulator.fmu (``bash scripts/test.sh``
builds it first; override with HYDRO_PISMC_PLANT_FMU=path). ``hydro_pismc`` is the package
installed into .venv by ``bash scripts/setup.sh`` (``pip install -e .``: this checkout's python/).
"""

from __future__ import annotations

import math
import os
import struct
from pathlib import Path

import pytest

import hydro_pismc
from hydro_pismc.fmu import Fmu, extract

REPO = Path(__file__).resolve().parents[2]
# An editable install points at one checkout: a venv made for another would test that one's code.
if Path(hydro_pismc.__file__).resolve().parent != REPO / "python" / "hydro_pismc":
    raise ImportError(f"hydro_pismc is imported from {Path(hydro_pismc.__file__).parent}, not this checkout's "
                      f"{REPO / 'python'}: run bash scripts/setup.sh (pip install -e .) with this checkout's .venv")

PLANT_FMU = Path(os.environ.get("HYDRO_PISMC_PLANT_FMU", REPO / "dist" / "HydraulicManipulator.fmu"))

# A pose and payload where nothing is structurally zero: every joint loaded, off the axes.
LOADED = {"payload": 10.0, "theta0[1]": 0.0, "theta0[2]": math.radians(-90.0), "theta0[3]": math.radians(45.0)}

OUTPUTS = [f"{b}[{i}]" for b in ("theta_m", "omega_m", "alpha_m", "theta", "omega", "p_L", "tau") for i in (1, 2, 3)]
BOOL_OUTPUTS = [f"{b}[{i}]" for b in ("limit_excursion", "pressure_saturated") for i in (1, 2, 3)]
INPUTS = ["u[1]", "u[2]", "u[3]"]


def bits(values) -> list[str]:
    """Exact representation of floats (for bit-identical comparisons with readable diffs)."""
    return [struct.pack("<d", float(v)).hex() for v in values]


def u_of(k: int, h: float = 1e-4) -> list[float]:
    """A varying test input: the command held over step k."""
    t = k * h
    return [0.8 * math.sin(2 * math.pi * 1.3 * t), 0.6 * math.sin(2 * math.pi * 0.7 * t + 0.5), -0.5 * math.cos(2 * math.pi * 2.1 * t)]


def run_steps(plant: Fmu, k0: int, n: int, h: float = 1e-4) -> list[list[float]]:
    """Steps k0 .. k0+n-1 with u_of(k); returns the outputs after each step."""
    rows = []
    for k in range(k0, k0 + n):
        plant.set(dict(zip(INPUTS, u_of(k, h))))
        plant.step(h, k * h)
        rows.append(plant.get(*OUTPUTS, *BOOL_OUTPUTS))
    return rows


@pytest.fixture(scope="session")
def plant_fmu() -> Path:
    if not PLANT_FMU.is_file():
        pytest.fail(f"{PLANT_FMU} does not exist: run `.venv/bin/hydro-pismc package` (or bash scripts/test.sh) first")
    return PLANT_FMU


@pytest.fixture(scope="session")
def plant_dir(plant_fmu, tmp_path_factory) -> Path:
    """The FMU extracted once; instances made from it share one loaded binary."""
    return extract(plant_fmu, tmp_path_factory.mktemp("plant_fmu"))


class Messages(list):
    """A logger that records (instance, status, category, text)."""

    def __call__(self, name, status, category, text):
        self.append((name, status, category, text))

    def texts(self, category=None, status=None):
        return [t for (_, s, c, t) in self if (category is None or c == category) and (status is None or s == status)]


@pytest.fixture
def make_plant(plant_dir):
    """Factory: make_plant(start_values=None, initialize=True, **Fmu kwargs) -> (Fmu, Messages)."""
    made = []

    def factory(start_values=None, initialize=True, stop_time=None, **kwargs):
        messages = kwargs.pop("logger", None) or Messages()
        plant = Fmu(plant_dir, logger=messages, **kwargs)
        made.append(plant)
        if initialize:
            plant.initialize(start_values, stop_time=stop_time)
        return plant, messages

    yield factory
    for p in made:
        p.close()
