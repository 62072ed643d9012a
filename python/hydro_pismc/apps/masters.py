"""The closed loop under three masters, with and without ``compensate_delay`` (issue #17).

    hydro-pismc masters [--laws pismc_continuous,pismc_sign,ijc] \\
        [--payloads 0,10] [--jobs 2] [--markdown out/masters.md]

Masters: this project's Gauss–Seidel (controller first: no delay) and Jacobi masters through fmpy
(``cosim.run``), and libcosim's fixed-step master through libcosimpy (Jacobi: the plant gets u one
sample late). Each Jacobi run is made with ``compensate_delay`` false and true; with it true the
controller's ``prediction_payload`` is the payload held (the prediction is made with the load the
arm carries). Printed per run: max |θ − θd| per joint (deg) and the total variation of u per
second (V/s), the two figures of MODEL.md §8.
"""

from __future__ import annotations

import argparse
import itertools
import zipfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from ..cosim import LAWS, Scenario, metrics, run
from . import REPO

DIST = REPO / "dist"
JOINTS = (1, 2, 3)


def libcosim_run(plant_fmu, controller_fmu, law: str = "pismc_continuous", payload: float = 0.0,
                 controller: dict | None = None, h_ns: int = 100_000, steps: int = 40_000) -> dict:
    """One libcosim run; ``controller`` holds extra start values by name (Real, Integer or
    Boolean). Returns max |e| (deg), the final |e| (deg) and TV(u)/t_f (V/s) per joint, and the
    execution's time at the end (ns)."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    from .. import model_description as mdx

    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_step_size(step_size=h_ns)
    p = ex.add_local_slave(CosimLocalSlave(fmu_path=str(plant_fmu), instance_name="plant"))
    c = ex.add_local_slave(CosimLocalSlave(fmu_path=str(controller_fmu), instance_name="controller"))
    pv = {v.name.decode(): v.reference for v in ex.slave_variables(p)}
    cv = {v.name.decode(): v.reference for v in ex.slave_variables(c)}
    for base in ("theta_m", "omega_m", "alpha_m"):
        for j in JOINTS:
            ex.connect_real_variables(p, pv[f"{base}[{j}]"], c, cv[f"{base}[{j}]"])
    for j in JOINTS:
        ex.connect_real_variables(c, cv[f"u[{j}]"], p, pv[f"u[{j}]"])
    ex.real_initial_value(p, pv["payload"], float(payload))
    with zipfile.ZipFile(controller_fmu) as zf:
        md = mdx.parse(zf.read("modelDescription.xml"))
    for name, value in {"law": LAWS[law], **(controller or {})}.items():
        kind = md.variable(name).api_type
        if kind == "Real":
            ex.real_initial_value(c, cv[name], float(value))
        elif kind == "Integer":
            ex.integer_initial_value(c, cv[name], int(value))
        else:
            ex.boolean_initial_value(c, cv[name], bool(value))
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    e_vr = [cv[f"e[{j}]"] for j in JOINTS]
    u_vr = [cv[f"u[{j}]"] for j in JOINTS]
    e = np.empty((steps, 3))
    u = np.empty((steps, 3))
    for k in range(steps):
        if not ex.step(1):
            raise RuntimeError(f"libcosim step {k} failed")
        e[k] = observer.last_real_values(c, e_vr)
        u[k] = observer.last_real_values(c, u_vr)
    err = np.degrees(np.abs(e))
    t_f = steps * h_ns * 1e-9
    return {"max_error_deg": err.max(axis=0).tolist(), "final_error_deg": err[-1].tolist(),
            "tv_u_per_s": (np.abs(np.diff(u, axis=0)).sum(axis=0) / t_f).tolist(),
            "end_time_ns": ex.status().current_time}


def measure(task: tuple) -> tuple:
    """One table row: (master, law, payload, compensate) -> metrics."""
    master, law, payload, compensate, plant, ctrl = task
    extra = {"compensate_delay": True, "prediction_payload": payload} if compensate else {}
    if master == "libcosim":
        m = libcosim_run(plant, ctrl, law, payload, extra)
    else:
        m = metrics(run(plant, ctrl, Scenario(law=law, payload=payload, master=master, controller=extra)))
    return task[:4], m


def tasks(laws, payloads, plant, ctrl) -> list[tuple]:
    out = []
    for law, mp in itertools.product(laws, payloads):
        out.append(("gauss-seidel", law, mp, False, plant, ctrl))
        for master, comp in itertools.product(("jacobi", "libcosim"), (False, True)):
            out.append((master, law, mp, comp, plant, ctrl))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--plant", type=Path, default=DIST / "HydraulicManipulator.fmu")
    ap.add_argument("--controller", type=Path, default=DIST / "PismcController.fmu")
    ap.add_argument("--laws", default="pismc_continuous,pismc_sign,ijc")
    ap.add_argument("--payloads", default="0,10")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--markdown", type=Path, help="also write the table here")
    args = ap.parse_args(argv)
    todo = tasks(args.laws.split(","), [float(x) for x in args.payloads.split(",")],
                 str(args.plant), str(args.controller))
    head = "| law | payload | master | compensate_delay | max \\|e\\| (deg) 1 / 2 / 3 | TV(u) (V/s) 1 / 2 / 3 |"
    lines = [head, "|---|---|---|---|---|---|"]
    print(head, flush=True)
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        for (master, law, mp, comp), m in pool.map(measure, todo):
            err = " / ".join(f"{v:.4g}" for v in m["max_error_deg"])
            tv = " / ".join(f"{v:.3g}" for v in m["tv_u_per_s"])
            line = f"| {law} | {mp:g} kg | {master} | {'true' if comp else 'false'} | {err} | {tv} |"
            lines.append(line)
            print(line, flush=True)
    if args.markdown:
        args.markdown.parent.mkdir(parents=True, exist_ok=True)
        args.markdown.write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
