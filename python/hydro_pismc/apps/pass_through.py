"""The two pass-through FMUs (the benchmark floor of ``hydro-pismc bench``).

``PassThroughPlant`` and ``PassThroughController`` have the real FMUs' inputs and outputs (same
names, value references and types) and the parameters ``cosim.run`` sets (``payload``; ``law``,
``u_max``), on the same Rust FMI layer, but do no physics and no control: doStep copies the held
inputs into the outputs. ``cosim.run`` drives them unchanged, so the difference between a run on the
real FMUs and one on these is what the real FMUs' computation adds to fmpy's own cost.

Their reference run (the packager requires one per FMU) steps the FMU over a sine input and checks
that each output after a step equals the input held over it.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..fmu import Fmu

JOINTS = (1, 2, 3)
# (input base names, output base names fed by each input) per pass-through FMU.
ROUTES = {
    "PassThroughPlant": {"u": ("theta_m", "omega_m", "alpha_m", "theta", "omega", "p_L", "tau")},
    "PassThroughController": {"theta_m": ("u", "e"), "omega_m": ("sigma",), "alpha_m": ("theta_d",)},
}


def pass_through_run(fmu: str | Path, n: int = 200, h: float = 1e-3) -> dict:
    """Step over u_i = sin(2π i t); returns time, inputs and outputs, and checks the copy."""
    with Fmu(fmu, instance_name="pass_through", logger=lambda *a: None) as f:
        ident = f.md.model_identifier
        routes = ROUTES[ident]
        f.initialize(stop_time=n * h)
        t = np.arange(n) * h
        inputs = {b: np.zeros((n, 3)) for b in routes}
        outputs = {o: np.zeros((n, 3)) for outs in routes.values() for o in outs}
        for k in range(n):
            for b in routes:
                inputs[b][k] = [math.sin(2 * math.pi * i * t[k]) + len(b) for i in JOINTS]
                f.set({f"{b}[{i}]": inputs[b][k][i - 1] for i in JOINTS})
            f.step(h, t[k])
            for outs in routes.values():
                for o in outs:
                    outputs[o][k] = f.get(*[f"{o}[{i}]" for i in JOINTS])
        for b, outs in routes.items():
            for o in outs:
                if not np.array_equal(outputs[o], inputs[b]):
                    raise AssertionError(f"{ident}: {o} is not a copy of {b}")
    return {"ident": ident, "t": t, "inputs": inputs, "outputs": outputs}


def pass_through_reference_plot(fmu: str | Path, png: str | Path) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    r = pass_through_run(fmu)
    fig, ax = plt.subplots(figsize=(8.0, 3.5), dpi=100)
    for b, outs in ROUTES[r["ident"]].items():
        for i in JOINTS:
            ax.plot(r["t"], r["inputs"][b][:, i - 1], label=f"input {b}[{i}]")
            ax.plot(r["t"], r["outputs"][outs[0]][:, i - 1], "--", label=f"output {outs[0]}[{i}] after the step")
    ax.set_xlabel("time (s)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=7, ncol=2)
    caption = f"{r['ident']}: each output after doStep(t_k, h) equals the input held over [t_k, t_k + h] (h = 1e-3 s, 200 steps)"
    ax.set_title(caption, fontsize=9)
    fig.tight_layout()
    png = Path(png)
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, format="png", metadata={"Software": None})
    plt.close(fig)
    return {"caption": caption}
