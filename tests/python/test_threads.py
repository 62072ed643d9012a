"""Several instances in one process, stepped from different threads at once, give results
bit-identical to sequential runs (fmpy's ctypes calls release the GIL, so the steps overlap):
8 instances on 8 threads, for each FMU."""

from __future__ import annotations

import math
import threading
import time

import pytest
from conftest import OUTPUTS, REPO, bits

from hydro_pismc.fmu import Fmu, extract

CONTROLLER_FMU = REPO / "dist" / "PismcController.fmu"
CONTROLLER_OUTPUTS = [f"{b}[{i}]" for b in ("u", "sigma", "theta_d", "e") for i in (1, 2, 3)]

# Long communication steps (100 RK4 sub-steps each) so most of the time is spent in the FMU with
# the GIL released, and the threads really run the model concurrently on the available cores.
H = 1e-2
N = 1200  # 12 s: ~50 ms of model time per instance, so the threads surely overlap


def config(j: int) -> dict:
    return {
        "payload": 1.25 * j,
        "theta0[1]": 0.1 * j,
        "theta0[2]": -0.4 - 0.3 * j,
        "theta0[3]": 0.2 + 0.2 * j,
    }


def run(plant_dir, j: int, barrier: threading.Barrier | None = None, spans: list | None = None):
    with Fmu(plant_dir, instance_name=f"arm{j}", logger=lambda *a: None) as plant:
        plant.initialize(config(j))
        if barrier is not None:
            barrier.wait()
        t0 = time.perf_counter()
        rows = []
        for k in range(N):
            t = k * H
            plant.set({"u[1]": 0.3 * math.sin(3 * t + j), "u[2]": 0.2 * j * math.cos(2 * t), "u[3]": -0.1 * j})
            plant.step(H, t)
            rows.append(bits(plant.get(*OUTPUTS)))
        if spans is not None:
            spans.append((t0, time.perf_counter()))
        return rows


def run_controller(controller_dir, j: int, barrier: threading.Barrier | None = None, spans: list | None = None):
    """The controller sampled at 1e-4 s on a synthetic measurement; each j its own law and model."""
    h, n = 1e-4, 3000
    with Fmu(controller_dir, instance_name=f"ctl{j}", logger=lambda *a: None) as ctl:
        ctl.initialize({"law": 1 + j % 3, "nominal_payload": 1.25 * j, "move_time": 1.0 + 0.1 * j})
        if barrier is not None:
            barrier.wait()
        t0 = time.perf_counter()
        rows = []
        for k in range(n):
            t = k * h
            ctl.set({f"theta_m[{i}]": 2.0 * math.sin(t * (i + j)) for i in (1, 2, 3)})
            ctl.set({f"omega_m[{i}]": 2.0 * (i + j) * math.cos(t * (i + j)) for i in (1, 2, 3)})
            ctl.step(h, t)
            rows.append(bits(ctl.get(*CONTROLLER_OUTPUTS)))
        if spans is not None:
            spans.append((t0, time.perf_counter()))
        return rows


@pytest.fixture(scope="module")
def controller_dir(tmp_path_factory):
    if not CONTROLLER_FMU.is_file():
        pytest.fail(f"{CONTROLLER_FMU} does not exist: package the FMUs first")
    return extract(CONTROLLER_FMU, tmp_path_factory.mktemp("controller_fmu"))


@pytest.mark.parametrize("which", ["plant", "controller"])
def test_threads_match_sequential_runs(which, plant_dir, request):
    n = 8
    directory, runner = (plant_dir, run) if which == "plant" else (request.getfixturevalue("controller_dir"), run_controller)
    sequential = [runner(directory, j) for j in range(n)]
    assert len({tuple(map(tuple, r)) for r in sequential}) == n, "the configurations must differ"
    results: list = [None] * n
    errors: list = []
    barrier = threading.Barrier(n)
    spans: list = []

    def worker(j):
        try:
            results[j] = runner(directory, j, barrier, spans)
        except BaseException as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=worker, args=(j,)) for j in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    for j in range(n):
        assert results[j] == sequential[j], f"instance {j} differs when run concurrently"
    # The runs did overlap in time (otherwise this test would prove nothing).
    starts, ends = zip(*spans)
    assert max(starts) < min(ends)


def test_many_instances_interleaved_in_one_thread(plant_dir):
    """Instances interleaved step by step do not see each other's state."""
    alone = [run(plant_dir, j) for j in range(3)]
    plants = [Fmu(plant_dir, instance_name=f"i{j}", logger=lambda *a: None) for j in range(3)]
    try:
        for j, p in enumerate(plants):
            p.initialize(config(j))
        rows = [[] for _ in plants]
        for k in range(N):
            t = k * H
            for j, p in enumerate(plants):
                p.set({"u[1]": 0.3 * math.sin(3 * t + j), "u[2]": 0.2 * j * math.cos(2 * t), "u[3]": -0.1 * j})
                p.step(H, t)
                rows[j].append(bits(p.get(*OUTPUTS)))
        assert rows == alone
    finally:
        for p in plants:
            p.close()
