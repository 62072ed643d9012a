"""Throughput benchmarks (issue 5): every figure measured in this one run, medians and ratios.

    hydro-pismc bench [--repeat 5] [--numpy-repeat 3]
        [--no-criterion] [--no-instructions] [--json out/bench.json]

1. Criterion (``cargo bench --bench plant``, ``cargo bench --bench fmu``; medians from
   ``target/criterion/*/new/estimates.json``): the model right-hand side, one RK4 step, each FMU's
   doStep at h = 1e-4 through the FMI layer (no C ABI), set against a hand count of the arithmetic
   one evaluation does (``FLOPS``: + − × ÷ each one flop, √ and sin/cos counted apart).
2. The closed loop through fmpy, 4 s at h = 1e-4 (``cosim.run``), on the real FMUs and on the
   pass-through pair (``PassThroughPlant``/``PassThroughController``: same variables, same calls,
   no computation): the ratio is what the real FMUs add to fmpy's own cost.
3. The native runner (``target/release/hydro-pismc-run``, through the C ABI): the same loop on
   both pairs, loop alone and with instantiate + initialize, and the first run with loading
   (unzip + dlopen); its speed-up over fmpy.
4. The numpy reference (``hydro_pismc.apps.numpy_reference``): the same loop in plain numpy.
5. Callgrind's instructions per closed-loop step (over the packaged FMUs' C ABI, and in-process),
   per plant doStep and per controller doStep (``hydro_pismc.apps.instructions``, as
   ``hydro-pismc instructions`` measures them; needs valgrind): counts that do not move with the
   machine's speed, against the goal of at most 4,000 per closed-loop step over the C ABI.

Real and pass-through runs alternate, and each fmpy round is followed by a native run, so a drift
of the machine's speed hits both sides of every ratio alike.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

from ..cosim import Scenario, run
from . import CARGO_TARGET, REPO
from . import instructions

DIST = REPO / "dist"
RUNNER = CARGO_TARGET / "release" / "hydro-pismc-run"

# Rough hand count of one evaluation, from MODEL.md §2-§4 as the Rust code implements it
# (src/plant: `Dynamics::derivatives` with its per-step constants prepared; M block-diagonal
# since M12 = M13 = 0). Each entry: (flops, square roots, sines/cosines).
FLOPS = {
    "theta, theta_dot from theta_m, omega_m (ng *)": (6, 0, 0),
    "sin/cos of theta2, theta3; s23, c23 by angle addition": (6, 0, 4),
    "M11, M22, M23, M33 from the arm coefficients (sec. 2)": (21, 0, 0),
    "d2, d3, hh, c (sec. 2)": (44, 0, 0),
    "g (sec. 2)": (5, 0, 0),
    "valve, flow gain, sgn, clamp (sec. 3, x3)": (21, 3, 0),
    "continuity dPL/dt (sec. 3, x3)": (18, 0, 0),
    "torque balance right side (sec. 4, x3)": (33, 0, 0),
    "Jm I + ng^2 M (sec. 4)": (8, 0, 0),
    "waist division + 2x2 Cramer solve (sec. 4)": (12, 0, 0),
}
RHS_FLOPS = sum(v[0] for v in FLOPS.values())
RHS_SQRT = sum(v[1] for v in FLOPS.values())
RHS_TRIG = sum(v[2] for v in FLOPS.values())
# One RK4 step of 9 states: 4 evaluations, 3 stage states (2 flops/state each) and the
# weighted sum (7 flops/state).
RK4_FLOPS = 4 * RHS_FLOPS + 9 * (3 * 2 + 7)
# The plant's doStep also recomputes its held outputs from one more arm evaluation: theta_m''
# (an RHS less the three flow equations, 39 flops) and T = M theta'' + c + g (3x3 product, 21),
# and prepares the per-step constants twice (arm coefficients, 4 beta_e/Vt, Cd w/sqrt(rho): ~35).
PLANT_STEP_FLOPS = RK4_FLOPS + (RHS_FLOPS - 39) + 21 + 2 * 35
# The controller's sample (sec. 7.2): septic reference (~45), X_d (9), A3 X_d and B3^-1 solve
# (54 + 3 + 33), C Z - xi (6, C sparse) or dense (54), three 9-/3-norms (42), S (12),
# (C Bbar)^-1 rho S (18 + 3), direction-preserving limit (~20), xi update (3x9 mat-vec + 6 = 60).
CONTROLLER_FLOPS = 45 + 9 + 90 + 54 + 42 + 12 + 21 + 20 + 60


def log(msg: str) -> None:
    print(f"[bench] {msg}", file=sys.stderr, flush=True)


def median(xs):
    return statistics.median(xs)


# -- 1. criterion --------------------------------------------------------------------------------


def criterion(benches=("plant", "fmu")) -> dict[str, float]:
    """Run the criterion benches; {benchmark id: median ns per iteration}."""
    started = time.time()
    for b in benches:
        log(f"cargo bench --bench {b}")
        subprocess.run(
            ["cargo", "bench", "--bench", b, "--", "--noplot"], cwd=REPO, check=True,
            stdout=subprocess.DEVNULL,
        )
    out = {}
    for bj in (CARGO_TARGET / "criterion").rglob("new/benchmark.json"):
        est = bj.parent / "estimates.json"
        if est.stat().st_mtime < started - 1:
            continue
        full_id = json.loads(bj.read_text())["full_id"]
        out[full_id] = json.loads(est.read_text())["median"]["point_estimate"]
    return out


# -- 2. fmpy ------------------------------------------------------------------------------------


def fmpy_loops(repeat: int, runner: Path, t_end: float = 4.0, h: float = 1e-4) -> dict:
    """fmpy on the real and pass-through pairs, each round followed by the native runner on the
    real pair: speed-ups are per-round ratios, so a drift of the machine's speed (this one is a
    shared VM) hits both sides of each ratio alike."""
    real = (DIST / "HydraulicManipulator.fmu", DIST / "PismcController.fmu")
    floor = (DIST / "PassThroughPlant.fmu", DIST / "PassThroughController.fmu")
    sc = Scenario(law="pismc_continuous", payload=10.0, h=h, t_end=t_end)
    res = {"real": [], "floor": [], "real_in_fmu": [], "floor_in_fmu": [], "native_loop": [],
           "speedup": []}
    native_fastest = []  # each round's fastest native loop
    run(*floor, Scenario(t_end=0.1))  # warm the import path and the page cache
    for i in range(repeat):
        for key, pair in (("floor", floor), ("real", real)):
            r = run(*pair, sc)
            res[key].append(r.wall_time_s)
            res[f"{key}_in_fmu"].append(r.fmu_time_s)
        nat = native(runner, *real, repeat=11, t_end=t_end)
        loop = nat["median_loop_s"]
        res["native_loop"].append(loop)
        native_fastest.append(nat["min_loop_s"])
        res["speedup"].append(res["real"][-1] / loop)
        log(f"round {i + 1}/{repeat}: fmpy real {res['real'][-1]:.3f} s, pass-through "
            f"{res['floor'][-1]:.3f} s; native {loop * 1e3:.2f} ms = {res['speedup'][-1]:.1f}x")
    out = {k: median(v) for k, v in res.items()}
    # Best of the rounds on each side: the runs least disturbed by the shared machine.
    out["real_best"] = min(res["real"])
    out["native_best"] = min(native_fastest)
    out["speedup_best"] = out["real_best"] / out["native_best"]
    out["speedup_rounds"] = res["speedup"]
    return out


# -- 3. native runner ---------------------------------------------------------------------------


def build_runner() -> Path:
    log("cargo build --release -p hydro_pismc_runner")
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "hydro_pismc_runner"], cwd=REPO, check=True)
    return RUNNER


def native(runner: Path, plant: Path, ctrl: Path, repeat: int, t_end: float = 4.0) -> dict:
    cmd = [str(runner), "--plant", str(plant), "--controller", str(ctrl), "--payload", "10",
           "--t-end", str(t_end), "--repeat", str(repeat), "--json"]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, check=True, capture_output=True, text=True)
    out = json.loads(proc.stdout)
    out["process_s"] = time.perf_counter() - t0
    return out


def native_single_process(runner: Path, plant: Path, ctrl: Path, repeat: int) -> float:
    """Median wall time of the whole command (process start, unzip, dlopen, one run, exit)."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run([str(runner), "--plant", str(plant), "--controller", str(ctrl), "--payload", "10"],
                       check=True, stdout=subprocess.DEVNULL)
        times.append(time.perf_counter() - t0)
    return median(times)


# -- 4. numpy -----------------------------------------------------------------------------------


def numpy_loop(repeat: int, t_end: float = 4.0) -> float:
    from . import numpy_reference

    times = []
    for i in range(repeat):
        r = numpy_reference.run(Scenario(law="pismc_continuous", payload=10.0, t_end=t_end))
        times.append(r.wall_time_s)
        log(f"numpy loop {i + 1}/{repeat}: {times[-1]:.2f} s")
    return median(times)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=5, help="runs per fmpy/native measurement (median)")
    ap.add_argument("--numpy-repeat", type=int, default=3)
    ap.add_argument("--no-criterion", action="store_true", help="skip cargo bench (the slowest part)")
    ap.add_argument("--no-instructions", action="store_true", help="skip the callgrind counts")
    ap.add_argument("--json", type=Path, help="also write every figure here")
    args = ap.parse_args(argv)
    for f in ("HydraulicManipulator", "PismcController", "PassThroughPlant", "PassThroughController"):
        if not (DIST / f"{f}.fmu").is_file():
            print(f"dist/{f}.fmu is missing: run hydro-pismc package first", file=sys.stderr)
            return 1
    fig: dict = {"machine": {"cpus": os.cpu_count(), "python": sys.version.split()[0]}}

    if not args.no_criterion:
        fig["criterion_median_ns"] = criterion()
    runner = build_runner()
    real = (DIST / "HydraulicManipulator.fmu", DIST / "PismcController.fmu")
    floor = (DIST / "PassThroughPlant.fmu", DIST / "PassThroughController.fmu")
    log("native runner")
    fig["native_real"] = native(runner, *real, repeat=max(args.repeat, 10))
    fig["native_floor"] = native(runner, *floor, repeat=max(args.repeat, 10))
    fig["native_command_s"] = native_single_process(runner, *real, repeat=args.repeat)
    fig["fmpy"] = fmpy_loops(args.repeat, runner)
    fig["numpy_s"] = numpy_loop(args.numpy_repeat)
    if not args.no_instructions and shutil.which("valgrind") is not None:
        log("callgrind instructions per step")
        fig["instructions_per_step"] = instructions.figures()

    # -- report ---------------------------------------------------------------------------------
    lines = ["", "== hydro-pismc throughput (medians; 4 s closed loop = 40,000 steps at h = 1e-4, "
             "pismc_continuous, 10 kg) =="]
    c = fig.get("criterion_median_ns", {})
    if c:
        rhs = c.get("Dynamics::derivatives (constants prepared)")
        rhs_cold = c.get("derivatives")
        rk4 = c.get("Plant::step(1e-4, 1e-4)")
        ps = c.get("HydraulicManipulator doStep (h = 1e-4)")
        cs = c.get("PismcController doStep (continuous law)")
        inproc = c.get("closed loop/4 s at h = 1e-4, in-process, 10 kg")
        lines += [
            "", "-- model and FMU steps (criterion, through the FMI layer, no C ABI) --",
            f"RHS (derivatives): {rhs:8.1f} ns; ~{RHS_FLOPS} flops + {RHS_SQRT} sqrt + {RHS_TRIG} sin/cos "
            f"-> {rhs / RHS_FLOPS:.3f} ns/flop, {RHS_FLOPS / rhs:.2f} Gflop/s "
            f"({rhs_cold:.1f} ns with the per-step constants computed in the call)",
            f"RK4 step (4 RHS): {rk4:8.1f} ns; ~{RK4_FLOPS} flops -> {RK4_FLOPS / rk4:.2f} Gflop/s "
            f"({rk4 / rhs:.2f} RHS)",
            f"HydraulicManipulator doStep: {ps:8.1f} ns; ~{PLANT_STEP_FLOPS} flops -> "
            f"{PLANT_STEP_FLOPS / ps:.2f} Gflop/s; RK4 {rk4 / ps:.0%} of it, held outputs + layer the rest",
            f"PismcController doStep: {cs:8.1f} ns; ~{CONTROLLER_FLOPS} flops -> {CONTROLLER_FLOPS / cs:.2f} Gflop/s",
            f"closed loop in-process (Rust, no C ABI): {inproc / 1e6:8.2f} ms",
        ]
    f = fig["fmpy"]
    nr, nf = fig["native_real"], fig["native_floor"]
    lines += [
        "", "-- closed loop through fmpy (cosim.run) --",
        f"real FMUs:         {f['real']:.3f} s  ({f['real_in_fmu']:.3f} s inside FMI calls)",
        f"pass-through pair: {f['floor']:.3f} s  ({f['floor_in_fmu']:.3f} s inside FMI calls) = fmpy's own floor",
        f"our FMUs add {f['real'] / f['floor'] - 1:+.1%} to fmpy's cost (goal <= +30 %)",
        "", "-- native runner (target/release/hydro-pismc-run, C ABI) --",
        f"real FMUs: loop {nr['median_loop_s'] * 1e3:.2f} ms, instantiate + initialize + loop "
        f"{nr['median_init_and_loop_s'] * 1e3:.2f} ms (median of {nr['repeat']}); load (unzip + dlopen) "
        f"{nr['load_s'] * 1e3:.2f} ms; first run with load {nr['first_run_with_load_s'] * 1e3:.2f} ms; "
        f"whole command (process start to exit) {fig['native_command_s'] * 1e3:.1f} ms",
        f"pass-through pair: loop {nf['median_loop_s'] * 1e3:.2f} ms "
        f"= {nf['median_loop_s'] / 40000 * 1e9:.0f} ns per step for 6 FMI calls (the layer's + C ABI's floor)",
        f"goal 4 s in < 40 ms: {'met' if nr['median_init_and_loop_s'] < 0.040 else 'NOT met'} "
        f"({4.0 / nr['median_init_and_loop_s']:.0f}x real time incl. init)",
        f"speed-up over fmpy: {f['speedup']:.1f}x (loops; median of per-round ratios, native "
        f"{f['native_loop'] * 1e3:.2f} ms in those rounds), "
        f"{f['real'] / nr['median_init_and_loop_s']:.1f}x (with init), "
        f"{f['real'] / fig['native_command_s']:.1f}x (whole command incl. process start and load) (goal >= 20x)",
        f"  per-round ratios {min(f['speedup_rounds']):.1f}-{max(f['speedup_rounds']):.1f}x; best of the rounds on "
        f"each side: fmpy {f['real_best']:.3f} s / native {f['native_best'] * 1e3:.2f} ms = {f['speedup_best']:.1f}x",
        "", "-- numpy reference (hydro_pismc.apps.numpy_reference) --",
        f"numpy loop: {fig['numpy_s']:.2f} s = {fig['numpy_s'] / f['real']:.1f}x the fmpy loop, "
        f"{fig['numpy_s'] / nr['median_loop_s']:.0f}x the native runner",
    ]
    counts = fig.get("instructions_per_step")
    if counts:
        native_count = counts[instructions.NATIVE]
        lines += ["", "-- instructions per step (callgrind; hydro-pismc instructions) --"]
        lines += [f"{k}: {v:.1f}" for k, v in counts.items()]
        lines.append(f"goal <= {instructions.NATIVE_GOAL:,} per closed-loop step over the C ABI: "
                     f"{'met' if native_count <= instructions.NATIVE_GOAL else 'NOT met'} ({native_count:,.1f})")
    elif not args.no_instructions:
        lines += ["", "-- instructions per step: not counted (valgrind not found: apt install valgrind) --"]
    print("\n".join(lines))
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(fig, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
