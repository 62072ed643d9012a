"""The plant linearized at an operating point, from its exact directional derivatives
(fmi2GetDirectionalDerivative of the Model Exchange FMU), against the controller's nominal model.

    hydro-pismc linearize --payload 10 --theta 90 -90 45 [--p-l-ratio 0.4] [--json out/lin.json]

The point: at rest at the link angles θ (ωm = 0, u = 0, no external load), with each load
pressure holding the arm (§4's equilibrium) or, with ``--p-l-ratio r``, at PL = r Ps. Printed:
A = ∂ẋ/∂x and B = ∂ẋ/∂(u, τ_ext, f_tip) for x = (θm, ωm, PL), C and D of the Real outputs, the
eigenvalues of A, and the comparison with §7.1's Ā, B̄ (numpy_reference's reading of MODEL.md).

The relation (src/plant/jacobian/paper_coordinates.rs derives it; tests/plant_jacobian.rs tests
it exactly): in the paper's coordinates X = (θm, θ̇m, θ̈m) — T = ∂X/∂x, whose θ̈m rows are the α
rows of A — the plant's T A T⁻¹ has Ā's integrator chains and Ā's θ̇m and θ̈m columns, and
differs in the θm columns by the leakage acting on tangent minus secant gravity stiffness,
−(4βe Kt/Vt) 𝒜⁻¹ ng² (∂g/∂θ − Ĝ) with 𝒜 = Jm I + ng² M (Ā factors g = Ĝ θ, the Jacobian
differentiates it); and T B = B̄ diag(Kq_i / Kq̄), the plant's flow gain at its own PL against the
nominal's at PL = 0.4 Ps. Both hold exactly at a rest equilibrium with G = Gn = 0 (the defaults);
at PL = r Ps off equilibrium the arm accelerates (α ≠ 0), which adds a term in ∂M/∂θ · α.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from ..model_exchange import MePlant
from . import numpy_reference as nr

JOINTS = (1, 2, 3)
STATES = [f"{b}[{i}]" for b in ("theta_m", "omega_m", "p_L") for i in JOINTS]
DERIVATIVES = [f"{b}[{i}]" for b in ("omega_m", "alpha_m") for i in JOINTS] + [f"der(p_L[{i}])" for i in JOINTS]
INPUTS = [f"{b}[{i}]" for b in ("u", "tau_ext", "f_tip") for i in JOINTS]


def _paper_order(m: np.ndarray) -> np.ndarray:
    """Rows (and columns, for a square matrix) grouped by kind (θm1..3, ωm1..3, ·1..3) to the
    paper's per-joint order X = [θm1, θ̇m1, θ̈m1, θm2, …]."""
    order = [3 * k + i for i in range(3) for k in range(3)]
    m = m[order]
    return m[:, order] if m.shape[1] == 9 else m


def linearize(fmu: str | Path, payload: float, theta_deg, p_l_ratio: float | None = None) -> dict:
    theta = np.radians(np.asarray(theta_deg, dtype=float))
    start = {"payload": payload, **{f"theta0[{i}]": float(t) for i, t in zip(JOINTS, theta)}}
    with MePlant(fmu, start) as plant:
        if p_l_ratio is not None:
            x = plant.states()
            x[6:9] = p_l_ratio * plant.get1("Ps")
            plant.set_states(x)
        outputs = [v.name for v in plant.md.of_causality("output") if v.type == "Real"]
        a = plant.jacobian(DERIVATIVES, STATES)
        b = plant.jacobian(DERIVATIVES, INPUTS)
        c = plant.jacobian(outputs, STATES)
        d = plant.jacobian(outputs, INPUTS)
        p_l = np.array(plant.get(*STATES[6:9]))
    p = nr.PLANT_DEFAULTS
    ng, h = p["ng"], 4 * p["beta_e"] / p["Vt"]

    # T = ∂(θm, ωm, α)/∂(θm, ωm, PL): identity but for the α rows, A's rows 3..5.
    t = np.eye(9)
    t[6:9] = a[3:6]
    in_x = _paper_order(t @ a @ np.linalg.inv(t))
    b_x = _paper_order(t @ b[:, :3])
    kq_nominal = nr._kq(p, nr.CONTROLLER_DEFAULTS["nominal_pl_ratio"])
    a3, b3 = nr.jerk_rows(p, payload, theta, kq_nominal)
    a_bar, b_bar = nr.full_model(a3, b3)
    # The named differences: tangent vs secant gravity stiffness under leakage, and Kq_i / Kq̄.
    m, _, _ = nr.arm_terms(p, payload, theta)
    g_hat, dg = nr.gravity_factor(p, payload, theta)
    inertia = p["Jm"] * np.eye(3) + ng**2 * m
    secant = -h * p["Kt"] * np.linalg.solve(inertia, ng**2 * (dg - g_hat))
    predicted = a_bar.copy()
    for i in range(3):
        predicted[3 * i + 2, 0:9:3] += secant[i]
    kq = np.array([p["Cd"] * p["w"] * math.sqrt(max(p["Ps"] - pl, 0.0) / p["rho"]) for pl in p_l])
    b_predicted = b_bar @ np.diag(kq / kq_nominal)

    def rel(x, y):
        scale = np.maximum(np.abs(y).max(axis=1, keepdims=True), 1e-300)
        return float(np.max(np.abs(x - y) / scale))

    return {
        "payload": payload, "theta_deg": list(map(float, theta_deg)), "p_l": p_l.tolist(),
        "A": a, "B": b, "C": c, "D": d, "outputs": outputs,
        "eigenvalues": np.linalg.eigvals(a),
        "A_paper": in_x, "B_paper": b_x, "A_bar": a_bar, "B_bar": b_bar,
        "A_vs_nominal": rel(in_x, a_bar), "A_vs_nominal_plus_secant_term": rel(in_x, predicted),
        "B_vs_nominal": rel(b_x, b_bar), "B_vs_nominal_times_kq_ratio": rel(b_x, b_predicted),
        "kq_ratio": (kq / kq_nominal).tolist(),
    }


def _matrix(name: str, m: np.ndarray, rows=None, cols=None) -> str:
    lines = [f"{name} ({m.shape[0]}x{m.shape[1]}):"]
    if cols:
        lines.append(" " * 14 + " ".join(f"{c:>11s}" for c in cols))
    for r in range(m.shape[0]):
        label = rows[r] if rows else ""
        lines.append(f"  {label:>12s}" + " ".join(f"{v:11.4g}" for v in m[r]))
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="hydro-pismc linearize", description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", default="dist/HydraulicManipulator.fmu")
    ap.add_argument("--payload", type=float, default=10.0)
    ap.add_argument("--theta", type=float, nargs=3, default=[90.0, -90.0, 45.0], metavar="DEG")
    ap.add_argument("--p-l-ratio", type=float, help="PL = ratio * Ps in every joint instead of the holding pressure")
    ap.add_argument("--json", type=Path, help="write every matrix here")
    args = ap.parse_args(argv)
    r = linearize(args.fmu, args.payload, args.theta, args.p_l_ratio)
    np.set_printoptions(linewidth=160)
    print(f"operating point: payload {r['payload']} kg, theta {r['theta_deg']} deg, at rest, u = 0; "
          f"p_L = {[f'{v:.4g}' for v in r['p_l']]} Pa")
    print(_matrix("A = d(der x)/dx", r["A"], DERIVATIVES, STATES))
    print(_matrix("B = d(der x)/d(u, tau_ext, f_tip)", r["B"], DERIVATIVES, INPUTS))
    print(_matrix("C = d(outputs)/dx", r["C"], r["outputs"], STATES))
    print(_matrix("D = d(outputs)/d(u, tau_ext, f_tip)", r["D"], r["outputs"], INPUTS))
    eig = sorted(r["eigenvalues"], key=lambda z: (abs(z), z.imag))
    print("eigenvalues of A (1/s):", ", ".join(f"{z.real:.4g}{z.imag:+.4g}j" for z in eig))
    print("in the paper's coordinates X = (theta_m, dtheta_m, d2theta_m) per joint, against MODEL.md 7.1:")
    print(f"  T A T^-1 vs A_bar: {r['A_vs_nominal']:.3g} of each row's scale; "
          f"with the leakage's tangent-minus-secant gravity term: {r['A_vs_nominal_plus_secant_term']:.3g}")
    print(f"  T B vs B_bar: {r['B_vs_nominal']:.3g}; with Kq_i/Kq_bar = "
          f"{[f'{k:.6g}' for k in r['kq_ratio']]}: {r['B_vs_nominal_times_kq_ratio']:.3g}")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        out = {k: (np.asarray(v).tolist() if isinstance(v, np.ndarray) else v) for k, v in r.items()}
        out["eigenvalues"] = [[z.real, z.imag] for z in r["eigenvalues"]]
        args.json.write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
