"""Instructions per closed-loop step, per plant doStep and per controller doStep, counted by
callgrind (valgrind): counts that this machine's timing noise does not move.

Runs ``examples/step_instructions.rs`` (the MODEL.md §8 closed loop through the FMI layer,
in-process) for two numbers of steps and divides the differences by the difference in steps,
which cancels start-up and initialization; then the native runner over the packaged FMUs (the
same loop through the C ABI and the `fmi` crate, what an importer pays) for two run lengths. Needs valgrind (``apt install valgrind``).

    hydro-pismc instructions [--steps 2000 6000]
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from . import CARGO_TARGET
from . import REPO as ROOT

EXAMPLE = "step_instructions"
WRAPPERS = {"plant doStep": "plant_do_step", "controller doStep": "controller_do_step"}


def build() -> Path:
    subprocess.run(["cargo", "build", "--release", "--quiet", "--example", EXAMPLE], cwd=ROOT, check=True)
    target = CARGO_TARGET
    return target / "release" / "examples" / EXAMPLE


def counts(binary: Path, steps: int) -> dict[str, int]:
    """Total instructions of one run and the inclusive count of each wrapper."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "callgrind.out"
        subprocess.run(
            ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", str(binary), str(steps)],
            check=True,
            capture_output=True,
        )
        text = subprocess.run(
            ["callgrind_annotate", "--inclusive=yes", str(out)], check=True, capture_output=True, text=True
        ).stdout
    got: dict[str, int] = {}
    for line in text.splitlines():
        m = re.match(r"^\s*([\d,]+)\s+(?:\([^)]*\)\s+)?(.*)$", line)
        if not m:
            continue
        n, what = int(m.group(1).replace(",", "")), m.group(2)
        if what.startswith("PROGRAM TOTALS"):
            got["closed-loop step"] = n
        for label, fn in WRAPPERS.items():
            # The wrapper's entries ("file:step_instructions::fn", one per file its inlined code
            # comes from, the largest being the whole inclusive cost), not a call line.
            name = what.split(" [", 1)[0]
            if name.endswith(f":{EXAMPLE}::{fn}") and not what.startswith("=>"):
                got[label] = max(got.get(label, 0), n)
    missing = {"closed-loop step", *WRAPPERS} - set(got)
    if missing:
        raise RuntimeError(f"callgrind_annotate output lacks {sorted(missing)}")
    return got


def per_step(steps: tuple[int, int]) -> dict[str, float]:
    binary = build()
    a, b = (counts(binary, n) for n in steps)
    return {k: (b[k] - a[k]) / (steps[1] - steps[0]) for k in a}


def native_runner_per_step(t_ends: tuple[float, float] = (0.3, 0.5), h: float = 1e-4) -> float:
    """Instructions per closed-loop step of the native runner over the packaged FMUs (dist/):
    the same loop through the C ABI and the `fmi` crate, as an importer pays it (the difference
    of two run lengths cancels unzipping and initialization). Both runs' traces are above glibc's
    mmap threshold, so their zeroed allocation costs the same (a 0.1 s trace is memset by
    calloc, which flattered a 0.1/0.3 s difference by about 67 per step)."""
    subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "hydro_pismc_runner"], cwd=ROOT, check=True)
    runner = CARGO_TARGET / "release" / "hydro-pismc-run"
    totals = []
    for t_end in t_ends:
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "callgrind.out"
            proc = subprocess.run(
                ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", str(runner), "--payload", "10",
                 "--t-end", str(t_end)], cwd=ROOT, check=True, capture_output=True, text=True)
        m = re.search(r"Collected : (\d+)", proc.stderr)
        if not m:
            raise RuntimeError("callgrind printed no total")
        totals.append(int(m.group(1)))
    return (totals[1] - totals[0]) / (round(t_ends[1] / h) - round(t_ends[0] / h))


# The figure issue 18 sets a goal for, and the goal.
NATIVE = "closed-loop step, native runner over the C ABI"
NATIVE_GOAL = 4000


def figures(steps: tuple[int, int] = (2000, 6000)) -> dict[str, float]:
    """Every count: in-process (closed-loop step, plant doStep, controller doStep) and `NATIVE`."""
    counts = per_step(steps)
    counts[NATIVE] = native_runner_per_step()
    return counts


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, nargs=2, default=(2000, 6000), metavar=("N1", "N2"))
    ap.add_argument("--json", type=Path, help="also write the figures here")
    args = ap.parse_args(argv)
    if shutil.which("valgrind") is None:
        print("valgrind not found: apt install valgrind", file=sys.stderr)
        return 2
    counts = figures(tuple(args.steps))
    for k, v in counts.items():
        print(f"{k:>48}: {v:8.1f} instructions")
    if args.json:
        args.json.write_text(json.dumps(counts, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
