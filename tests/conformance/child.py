"""Run a conformance module in a child process, so that a crash of an FMU is a failure of the
check, not the end of the test session."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

TESTS = Path(__file__).resolve().parents[1]
REPO = TESTS.parent
PLANT = REPO / "dist" / "HydraulicManipulator.fmu"
CONTROLLER = REPO / "dist" / "PismcController.fmu"
FMUS = (PLANT, CONTROLLER)
PASS_THROUGH = (REPO / "dist" / "PassThroughPlant.fmu", REPO / "dist" / "PassThroughController.fmu")


@dataclass
class Outcome:
    returncode: int
    stdout: str
    stderr: str

    @property
    def crashed(self) -> bool:
        return self.returncode < 0

    def describe(self) -> str:
        if self.returncode < 0:
            return f"killed by signal {signal.Signals(-self.returncode).name}"
        return f"exit {self.returncode}"


def run_module(module: str, *args, timeout: float = 600, python: str | None = None, env: dict | None = None) -> Outcome:
    full_env = dict(os.environ)
    full_env["PYTHONPATH"] = os.pathsep.join([str(TESTS), str(REPO / "python"), full_env.get("PYTHONPATH", "")])
    full_env.update(env or {})
    proc = subprocess.run(
        [python or sys.executable, "-m", module, *map(str, args)],
        capture_output=True,
        text=True,
        timeout=timeout,
        cwd=TESTS,
        env=full_env,
    )
    return Outcome(proc.returncode, proc.stdout, proc.stderr)


def require_fmus() -> None:
    missing = [str(p) for p in FMUS if not p.is_file()]
    if missing:
        raise FileNotFoundError(f"{missing} missing: run `.venv/bin/hydro-pismc package` (or bash scripts/test.sh) first")
