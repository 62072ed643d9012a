"""The sweep through a real dask cluster (issue 18): a `dask scheduler` and two `dask worker`
processes started on loopback, apart from the test's process, the sweep pointed at the scheduler's
address as `--scheduler` does; the rows are those of a LocalCluster, run for run."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

from hydro_pismc.apps import sweep
from test_closed_loop import fmus  # noqa: F401  (fixture)
from test_runner import runner  # noqa: F401  (fixture: builds the native runner)

DASK = Path(sys.executable).parent / "dask"
TIMEOUT_S = 60.0


def _wait(what: str, ready) -> None:
    deadline = time.monotonic() + TIMEOUT_S
    while not ready():
        if time.monotonic() > deadline:
            raise TimeoutError(f"the dask cluster did not come up: {what}")
        time.sleep(0.2)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """The scheduler's address; the three processes stop at the end of the module."""
    from distributed import Client

    d = tmp_path_factory.mktemp("dask")
    scheduler_file = d / "scheduler.json"
    log = (d / "cluster.log").open("w")
    procs = [subprocess.Popen([str(DASK), "scheduler", "--host", "127.0.0.1", "--port", "0",
                               "--no-dashboard", "--scheduler-file", str(scheduler_file)],
                              stdout=log, stderr=subprocess.STDOUT)]
    try:
        _wait("scheduler file", lambda: scheduler_file.exists() and "address" in scheduler_file.read_text())
        address = json.loads(scheduler_file.read_text())["address"]
        for i in (1, 2):
            procs.append(subprocess.Popen([str(DASK), "worker", address, "--nthreads", "1", "--nworkers", "1",
                                           "--no-dashboard", "--name", f"worker-{i}",
                                           "--local-directory", str(d / f"worker-{i}")],
                                          stdout=log, stderr=subprocess.STDOUT))
        with Client(address, timeout=TIMEOUT_S) as c:
            _wait("two workers", lambda: len(c.scheduler_info()["workers"]) == 2)
        yield address
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
        log.close()


def specs():
    s = sweep.grid(laws=["pismc_continuous", "ijc"], payloads=[0.0, 10.0], t_end=0.2)
    s += [sweep.spec("pismc_continuous", 5.0, t_end=0.2, f_beta_e=0.7, f_Kt=1.3)]
    return sweep._number(s)


def test_a_separate_process_cluster_gives_the_local_cluster_s_rows(fmus, runner, cluster):
    from distributed import Client

    plant, ctrl = fmus
    remote = sweep.run_sweep(specs(), scheduler=cluster, backend="native", plant_fmu=plant,
                             controller_fmu=ctrl, progress=False)
    local = sweep.run_sweep(specs(), workers=1, backend="native", plant_fmu=plant, controller_fmu=ctrl,
                            progress=False)
    assert [r["error"] for r in remote] == [""] * len(specs())
    with Client(cluster) as c:
        workers = set(c.scheduler_info()["workers"])
    assert {r["worker"] for r in remote} <= workers, "the runs ran on the separate workers"
    metrics = [f"{m}[{i}]" for m in sweep.METRICS for i in (1, 2, 3)]
    for a, b in zip(remote, local):
        assert a["run_id"] == b["run_id"]
        assert [a[k] for k in metrics] == [b[k] for k in metrics], a["run_id"]
