"""The native batch runner (runner/, target/release/hydro-pismc-run) against the fmpy closed loop
(issue 5): the same binaries under the same call pattern give the same bits, so the CSVs hold the
same values, bit for bit, under the same header, and the metrics are equal."""

from __future__ import annotations

import csv
import json
import os
import subprocess

import numpy as np
import pytest
from conftest import REPO

from hydro_pismc.cosim import Scenario, metrics, run, write_csv
from test_closed_loop import fmus  # noqa: F401  (fixture)

# Where cargo puts it: CARGO_TARGET_DIR (relative to the repository) if set, else target/.
RUNNER = REPO / os.environ.get("CARGO_TARGET_DIR", "target") / "release" / "hydro-pismc-run"


@pytest.fixture(scope="session")
def runner():
    """The release binary, built if needed (a no-op when it is up to date)."""
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "hydro_pismc_runner"], cwd=REPO, check=True)
    assert RUNNER.is_file()
    return RUNNER


def read_csv(path):
    """The header's names and the values: the runner writes Rust's shortest round-trip digits and
    cosim.write_csv Python's repr, the same numbers in forms that can differ (1e-5, 1e-05)."""
    with open(path, newline="") as f:
        header = next(csv.reader(f))
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def native(runner, plant, ctrl, *args, check=True):
    return subprocess.run([str(runner), "--plant", str(plant), "--controller", str(ctrl), *args],
                          capture_output=True, text=True, check=check)


@pytest.mark.parametrize(
    "scenario",
    [
        Scenario(law="pismc_sign", payload=10.0, t_end=0.5, plant={"beta_e": 5.5e8}, controller={"gamma_margin": 1.5}),
        Scenario(law="pismc_continuous", payload=3.0, h=2e-4, t_end=0.5, master="jacobi", controller={"delta0[2]": 1.0}),
    ],
    ids=["sign_10kg_mismatch", "continuous_jacobi_h2e-4"],
)
def test_csv_and_metrics_match_the_fmpy_loop(fmus, runner, tmp_path, scenario):
    plant, ctrl = fmus
    ref = run(plant, ctrl, scenario)
    write_csv(ref, tmp_path / "fmpy.csv")
    args = ["--law", scenario.law, "--payload", repr(scenario.payload), "--h", repr(scenario.h),
            "--t-end", repr(scenario.t_end), "--master", scenario.master, "--json", "--csv", str(tmp_path / "native.csv")]
    args += [x for k, v in scenario.plant.items() for x in ("--set-plant", f"{k}={v!r}")]
    args += [x for k, v in scenario.controller.items() for x in ("--set-controller", f"{k}={v!r}")]
    out = json.loads(native(runner, plant, ctrl, *args).stdout)
    header, x = read_csv(tmp_path / "fmpy.csv")
    native_header, y = read_csv(tmp_path / "native.csv")
    assert native_header == header
    assert x.shape == y.shape == (len(ref.t), 19)
    if not np.array_equal(x.view(np.int64), y.view(np.int64)):  # the same bits, -0.0 and NaN too
        pytest.fail(f"CSVs differ: max |diff| {np.abs(x - y).max()}, {np.sum(x.view(np.int64) != y.view(np.int64))} values")
    want = metrics(ref)
    for key, values in want.items():
        assert out[key] == pytest.approx(values, rel=1e-12, abs=1e-15), key
    assert out["steps"] == len(ref.t)


def test_batch_mode_records_failures_and_goes_on(fmus, runner):
    plant, ctrl = fmus
    lines = "\n".join([
        "--law ijc --payload 0 --t-end 0.1",
        "--set-plant no_such_parameter=1 --t-end 0.1",
        "--set-plant Jm=-1 --t-end 0.1",
        "--law pismc_continuous --payload 10 --t-end 0.1",
    ]) + "\n"
    proc = subprocess.run([str(runner), "--batch", "--plant", str(plant), "--controller", str(ctrl)],
                          input=lines, capture_output=True, text=True, check=True)
    rows = [json.loads(line) for line in proc.stdout.splitlines()]
    assert [r["ok"] for r in rows] == [True, False, False, True]
    assert "no_such_parameter" in rows[1]["error"]
    assert "Jm" in rows[2]["error"]
    ref = metrics(run(plant, ctrl, Scenario(law="pismc_continuous", payload=10.0, t_end=0.1)))
    assert rows[3]["max_error_deg"] == pytest.approx(ref["max_error_deg"], rel=1e-12)


def test_batch_mode_reuses_the_controller_design_with_the_same_bits(fmus, runner):
    """A batch run whose controller settings an earlier run had starts from that controller's
    state after initialization (fmi2SetFMUstate) instead of designing again, and the trace's
    buffers of the run before; every metric must equal, digit for digit, a fresh process's run of
    the same line (single mode designs afresh)."""
    plant, ctrl = fmus
    a = "--law pismc_continuous --payload 10 --t-end 0.3"
    b = "--law pismc_continuous --payload 2 --t-end 0.3 --set-plant beta_e=9e8"
    c = "--law ijc --payload 3 --t-end 0.5 --set-plant Jm=0.06"  # longer, then shorter traces
    d = "--law pismc_continuous --payload 4 --t-end 0.4 --set-controller gamma_margin=1.5"
    lines = [a, c, b, d, a, c, d]
    proc = subprocess.run([str(runner), "--batch", "--plant", str(plant), "--controller", str(ctrl)],
                          input="\n".join(lines) + "\n", capture_output=True, text=True, check=True)
    rows = [json.loads(line) for line in proc.stdout.splitlines()]
    assert all(r["ok"] for r in rows), rows
    # a, c and d design; b shares a's settings (the plant's differ); then a, c, d again
    assert [r["controller_reused"] for r in rows] == [False, False, True, False, True, True, True]
    fresh = {line: json.loads(native(runner, plant, ctrl, *line.split(), "--json").stdout) for line in set(lines)}
    for line, row in zip(lines, rows):
        for key in ("max_error_deg", "rms_error_deg", "final_error_deg", "tv_u_per_s", "time_at_limit_s", "steps"):
            assert row[key] == fresh[line][key], (line, key)


def test_bad_arguments_fail_with_a_message(fmus, runner):
    plant, ctrl = fmus
    for args, text in [(["--law", "pid"], "law must be one of"), (["--h", "-1"], "positive"),
                       (["--bogus", "1"], "unknown option"), (["--set-plant", "payload"], "NAME=VALUE"),
                       (["--h", "1e-300", "--t-end", "0.01"], "at most 50000000 steps")]:
        proc = native(runner, plant, ctrl, *args, check=False)
        assert proc.returncode == 2, args
        assert text in proc.stderr, (args, proc.stderr)


def test_pass_through_pair_runs_under_both_loops(runner):
    """The benchmark floor: the real loop's call pattern on the pass-through FMUs."""
    p, c = REPO / "dist" / "PassThroughPlant.fmu", REPO / "dist" / "PassThroughController.fmu"
    r = run(p, c, Scenario(payload=10.0, t_end=0.05))
    assert np.all(r.theta == 0.0) and np.all(r.u == 0.0)
    out = json.loads(native(runner, p, c, "--t-end", "0.05", "--json").stdout)
    assert out["max_error_deg"] == [0.0, 0.0, 0.0] and out["steps"] == 500
