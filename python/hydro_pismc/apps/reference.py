"""Reference runs of the FMUs: the plots in each FMU's documentation and the committed CSV.

The plant's open-loop reference run (MODEL.md §4 initial state, no controller):

- payload 10 kg, theta0 = [0, -90 deg, 45 deg], at rest in equilibrium at t = 0;
- valve commands u_i(t) = A_i sin(2 pi f_i t), A = 0.5 V, f = [0.5, 0.75, 1.0] Hz, sampled at each
  communication point and held over the step (zero-order hold, what a sampled controller does);
- 4 s with communication step h = 1e-4 s (the DefaultExperiment).

The shoulder sinks visibly: with the §5 leakage Kt = 1e-12 m^3/(s Pa) the motor creeps at
Kt PL / Dm against gravity (see tests/plant_equilibrium.rs); that is the physics, not a fault.

Regenerate the committed CSV (only when the plant's physics is meant to change, and say so in the
commit):

    bash scripts/setup.sh && .venv/bin/hydro-pismc package
    .venv/bin/hydro-pismc reference \\
        --fmu dist/HydraulicManipulator.fmu --csv tests/data/hydraulic_manipulator_open_loop.csv

(``bash scripts/generate_reference.sh`` does exactly that.)
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..fmu import Fmu

JOINTS = (1, 2, 3)

OPEN_LOOP = {
    "t_end": 4.0,
    "h": 1e-4,
    "payload": 10.0,
    "theta0_deg": (0.0, -90.0, 45.0),
    "amplitude_V": (0.5, 0.5, 0.5),
    "frequency_Hz": (0.5, 0.75, 1.0),
}

# Every Real output of the plant, in CSV column order (after "time" and the inputs).
PLANT_SIGNALS = [
    f"{base}[{i}]"
    for base in ("theta", "omega", "p_L", "tau", "theta_m", "omega_m", "alpha_m")
    for i in JOINTS
]
INPUTS = [f"u[{i}]" for i in JOINTS]

# Rows of the committed CSV: every CSV_EVERY-th communication point.
CSV_EVERY = 100


def open_loop_input(t: float, cfg: dict = OPEN_LOOP) -> list[float]:
    return [a * math.sin(2.0 * math.pi * f * t) for a, f in zip(cfg["amplitude_V"], cfg["frequency_Hz"])]


def plant_start_values(cfg: dict = OPEN_LOOP) -> dict[str, float]:
    values = {"payload": cfg["payload"]}
    for i, deg in zip(JOINTS, cfg["theta0_deg"]):
        values[f"theta0[{i}]"] = math.radians(deg)
    return values


def plant_open_loop(
    fmu: str | Path,
    cfg: dict = OPEN_LOOP,
    record_every: int = 1,
    logger: Callable | None = None,
) -> dict[str, np.ndarray]:
    """Run the plant FMU open loop; returns time, the inputs and every Real output, sampled at
    every ``record_every``-th communication point (t = 0 included)."""
    n = round(cfg["t_end"] / cfg["h"])
    h = cfg["h"]
    rows = []
    names = INPUTS + PLANT_SIGNALS
    with Fmu(fmu, instance_name="reference", logger=logger or (lambda *a: None)) as plant:
        plant.initialize(plant_start_values(cfg), start_time=0.0, stop_time=cfg["t_end"])
        for k in range(n + 1):
            t = k * h
            u = open_loop_input(t, cfg)
            plant.set(dict(zip(INPUTS, u)))
            if k % record_every == 0:
                rows.append([t] + plant.get(*names))
            if k < n:
                plant.step(h, t)
    data = np.array(rows, dtype=float)
    out = {"time": data[:, 0]}
    for j, name in enumerate(names, start=1):
        out[name] = data[:, j]
    return out


def write_csv(result: dict[str, np.ndarray], path: str | Path, header_lines: list[str]) -> None:
    """Values written with repr (shortest round-trip form), so the file holds the exact doubles."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    columns = ["time"] + INPUTS + PLANT_SIGNALS
    with path.open("w", newline="\n") as f:
        for line in header_lines:
            f.write(f"# {line}\n")
        f.write(",".join(columns) + "\n")
        for r in range(len(result["time"])):
            f.write(",".join(repr(float(result[c][r])) for c in columns) + "\n")


def read_csv(path: str | Path) -> dict[str, np.ndarray]:
    path = Path(path)
    lines = [ln for ln in path.read_text().splitlines() if ln and not ln.startswith("#")]
    columns = lines[0].split(",")
    data = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    return {c: data[:, j] for j, c in enumerate(columns)}


def plot_plant_open_loop(result: dict[str, np.ndarray], png: str | Path, title: str) -> None:
    """theta (deg) and p_L (bar) per joint, with the inputs; a deterministic PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = result["time"]
    fig, axes = plt.subplots(3, 1, figsize=(8.0, 8.0), sharex=True, dpi=100)
    for i in JOINTS:
        axes[0].plot(t, np.degrees(result[f"theta[{i}]"]), label=f"θ{i}")
        axes[1].plot(t, result[f"p_L[{i}]"] * 1e-5, label=f"p_L{i}")
        axes[2].plot(t, result[f"u[{i}]"], label=f"u{i}")
    axes[0].set_ylabel("link angle θ (deg)")
    axes[1].set_ylabel("load pressure p_L (bar)")
    axes[2].set_ylabel("valve command u (V)")
    axes[2].set_xlabel("time (s)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    axes[0].set_title(title.replace("; ", "\n"), fontsize=10)
    fig.tight_layout()
    png = Path(png)
    png.parent.mkdir(parents=True, exist_ok=True)
    # No timestamp or version in the PNG's metadata: the same run gives the same bytes.
    fig.savefig(png, format="png", metadata={"Software": None})
    plt.close(fig)


def plant_reference_plot(fmu: str | Path, png: str | Path) -> dict:
    """The documentation's reference run: run, plot, and return a summary for the HTML."""
    cfg = OPEN_LOOP
    result = plant_open_loop(fmu, cfg, record_every=10)
    theta0 = ", ".join(f"{d:g}" for d in cfg["theta0_deg"])
    freqs = ", ".join(f"{f:g}" for f in cfg["frequency_Hz"])
    title = (
        f"Open loop from rest at θ0 = [{theta0}] deg, payload {cfg['payload']:g} kg; "
        f"u_i = {cfg['amplitude_V'][0]:g} V · sin(2π f_i t), f = [{freqs}] Hz, h = {cfg['h']:g} s"
    )
    plot_plant_open_loop(result, png, title)
    final = {name: float(result[name][-1]) for name in PLANT_SIGNALS}
    return {"config": cfg, "final": final, "caption": title}


# modelIdentifier -> function(fmu file or extracted directory, png path) -> summary dict.
# Every packaged FMU needs an entry (the packager fails loudly without one).
REFERENCE_RUNS: dict[str, Callable[[str | Path, str | Path], dict]] = {
    "HydraulicManipulator": plant_reference_plot,
    "PismcController": lambda fmu, png: _controller_reference_plot(fmu, png),
    # The benchmark floor's pass-through FMUs (issue 5, hydro_pismc.apps.pass_through).
    "PassThroughPlant": lambda fmu, png: _pass_through_reference_plot(fmu, png),
    "PassThroughController": lambda fmu, png: _pass_through_reference_plot(fmu, png),
}


def _pass_through_reference_plot(fmu: str | Path, png: str | Path) -> dict:
    from .pass_through import pass_through_reference_plot

    return pass_through_reference_plot(fmu, png)


def _controller_reference_plot(fmu: str | Path, png: str | Path) -> dict:
    from .figures import controller_reference_plot  # imported late: it pulls in the co-simulation

    return controller_reference_plot(fmu, png)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--fmu", default="dist/HydraulicManipulator.fmu", help="the plant FMU")
    p.add_argument("--csv", help="write the committed reference CSV here")
    p.add_argument("--png", help="write the reference plot here")
    args = p.parse_args(argv)
    if not args.csv and not args.png:
        p.error("nothing to do: give --csv and/or --png")
    result = plant_open_loop(args.fmu, OPEN_LOOP, record_every=1)
    if args.csv:
        every = {k: v[::CSV_EVERY] for k, v in result.items()}
        cfg = OPEN_LOOP
        write_csv(
            every,
            args.csv,
            [
                "HydraulicManipulator open-loop reference run; generated by bash scripts/generate_reference.sh:",
                "  hydro-pismc reference --fmu dist/HydraulicManipulator.fmu "
                "--csv tests/data/hydraulic_manipulator_open_loop.csv",
                f"payload = {cfg['payload']} kg, theta0 = {list(cfg['theta0_deg'])} deg, at rest at t = 0",
                f"u_i(t_k) = {list(cfg['amplitude_V'])} V * sin(2 pi {list(cfg['frequency_Hz'])} Hz t_k), "
                f"held over [t_k, t_k + h], h = {cfg['h']} s, t_end = {cfg['t_end']} s",
                f"one row every {CSV_EVERY} communication points; SI units (rad, rad/s, Pa, N.m, V)",
            ],
        )
        print(f"wrote {args.csv} ({len(every['time'])} rows)")
    if args.png:
        plot_plant_open_loop(result, args.png, "HydraulicManipulator open-loop reference run")
        print(f"wrote {args.png}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
