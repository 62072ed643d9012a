"""The contact environment of issue 19: build the ContactWall FMU, and the figures its stiffness
and damping were chosen by.

    hydro-pismc contact build [--out dist/ContactWall.fmu]
    hydro-pismc contact design [--h 1e-4]

``build`` packages hydro_pismc/apps/contact_wall.py with pythonfmu (pinned in requirements.txt; its
prebuilt linux64 and win64 binaries load the importing process's Python) and checks the result
with fmpy's validator. ``design`` prints the wall's figures: the effective mass of the wrist
centre along the wall's normal at the pose where the default move meets the wall, the contact
mode's frequency and damping ratio, and the spectral radius of the sampled contact loop at the
co-simulation step h (below 1: stable), with the stiffness at which that loop would go unstable.

The wall (contact_wall.py): a floor at z = 0.45 m in the plant's base frame (origin at the shoulder
on the waist axis, z up). Along the default move the wrist centre goes from z = l2 + l3 = 0.865 m
(upright) to 0.306 m at the goal (θ = [90°, −90°, 45°]); it meets the floor at t ≈ 1.35 s moving
down at ≈ 0.6 m/s and the goal lies 0.14 m behind it, so the controller keeps pushing.

Effective tip mass. Seen from the tip the arm is M_link = M(θ) + (Jm / ng²) I (MODEL.md §2, and
the motors' inertia reflected through the gear, from (Jm I + ng² M) θ̈m = …), and a force f n at
the tip accelerates the tip along n as if it were a mass m_n = 1 / (nᵀ J M_link⁻¹ Jᵀ n),
J = ∂p_tip/∂θ.

Sampled contact loop. Under a 1e-4 s step the force is computed at t_k from p_tip, v_tip and held
over the step (zero-order hold): along n the tip is m_n δ̈ = −f, f = k δ + c δ̇ held, whose exact
one-step map is x_{k+1} = A x_k, x = [δ, δ̇], A = [[1 − k h²/2m, h − c h²/2m], [−k h/m, 1 − c h/m]].
It is stable when A's spectral radius is below 1.
"""

from __future__ import annotations

import argparse
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from . import REPO
from .numpy_reference import PLANT_DEFAULTS, arm_terms

SOURCE = Path(__file__).with_name("contact_wall.py")
DIST = REPO / "dist"

#: The ContactWall FMU's defaults (contact_wall.py): stiffness N/m, damping N s/m, the floor's
#: height m and normal.
K = 1.0e6
C = 2.0e3
OFFSET = 0.45
NORMAL = (0.0, 0.0, 1.0)

#: Where the default move meets the floor: the link angles at the first sample inside the wall,
#: rad (PISMC continuous, 0 and 10 kg, t = 1.351 s; tests/python/test_contact.py measures it).
CONTACT_POSE = (math.radians(75.6), math.radians(-75.5), math.radians(37.6))


def tip_position(theta, l2: float = PLANT_DEFAULTS["l2"], l3: float = PLANT_DEFAULTS["l3"]) -> np.ndarray:
    """p_tip (m): rp = l2 sin θ2 + l3 sin(θ2+θ3), p = [rp cos θ1, rp sin θ1, l2 cos θ2 + l3 cos(θ2+θ3)]."""
    t1, t2, t3 = theta
    rp = l2 * math.sin(t2) + l3 * math.sin(t2 + t3)
    return np.array([rp * math.cos(t1), rp * math.sin(t1), l2 * math.cos(t2) + l3 * math.cos(t2 + t3)])


def tip_jacobian(theta, l2: float = PLANT_DEFAULTS["l2"], l3: float = PLANT_DEFAULTS["l3"]) -> np.ndarray:
    """J = ∂p_tip/∂θ (3×3)."""
    t1, t2, t3 = theta
    s1, c1 = math.sin(t1), math.cos(t1)
    rp = l2 * math.sin(t2) + l3 * math.sin(t2 + t3)
    drp2 = l2 * math.cos(t2) + l3 * math.cos(t2 + t3)
    drp3 = l3 * math.cos(t2 + t3)
    return np.array([
        [-rp * s1, drp2 * c1, drp3 * c1],
        [rp * c1, drp2 * s1, drp3 * s1],
        [0.0, -rp, -l3 * math.sin(t2 + t3)],
    ])


def tip_mass(theta, payload: float, normal=NORMAL, p: dict = PLANT_DEFAULTS) -> float:
    """m_n = 1 / (nᵀ J M_link⁻¹ Jᵀ n), M_link = M(θ) + (Jm / ng²) I, kg."""
    M, _, _ = arm_terms(p, payload, np.asarray(theta, dtype=float))
    m_link = M + (p["Jm"] / p["ng"] ** 2) * np.eye(3)
    J = tip_jacobian(theta, p["l2"], p["l3"])
    n = np.asarray(normal, dtype=float)
    return float(1.0 / (n @ J @ np.linalg.solve(m_link, J.T @ n)))


def sampled_contact_map(k: float, c: float, m: float, h: float) -> np.ndarray:
    """A of the held-force contact loop along n (module docstring)."""
    return np.array([[1 - k * h * h / (2 * m), h - c * h * h / (2 * m)], [-k * h / m, 1 - c * h / m]])


def spectral_radius(k: float, c: float, m: float, h: float) -> float:
    return float(max(abs(np.linalg.eigvals(sampled_contact_map(k, c, m, h)))))


def stiffness_limit(c: float, m: float, h: float) -> float:
    """The smallest k (N/m) at which the sampled loop is no longer stable (bisection)."""
    lo, hi = 0.0, 1.0
    while spectral_radius(hi, c, m, h) < 1.0:
        lo, hi = hi, hi * 2
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if spectral_radius(mid, c, m, h) < 1.0 else (lo, mid)
    return hi


def design(h: float = 1e-4, k: float = K, c: float = C) -> list[dict]:
    """The wall's figures at the contact pose, 0 and 10 kg."""
    rows = []
    for payload in (0.0, 10.0):
        m = tip_mass(CONTACT_POSE, payload)
        rows.append({
            "payload_kg": payload,
            "tip_mass_kg": m,
            "omega_rad_s": math.sqrt(k / m),
            "zeta": c / (2 * math.sqrt(k * m)),
            "omega_h": math.sqrt(k / m) * h,
            "spectral_radius": spectral_radius(k, c, m, h),
            "k_limit_n_per_m": stiffness_limit(c, m, h),
        })
    return rows


def build(out: str | Path = DIST / "ContactWall.fmu") -> Path:
    """Package contact_wall.py with pythonfmu into ``out`` and validate it with fmpy."""
    from fmpy.validation import validate_fmu

    out = Path(out).resolve()
    out.parent.mkdir(parents=True, exist_ok=True)
    # In a child process, from a copy of the source in a scratch directory: pythonfmu's builder
    # imports the script by its file name from its folder (sys.path), which stays out of this
    # process.
    with tempfile.TemporaryDirectory(prefix="hydro_pismc_contact_") as tmp:
        script = Path(tmp) / SOURCE.name
        script.write_bytes(SOURCE.read_bytes())
        subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", str(script), "-d", str(out)],
                       check=True, cwd=tmp, stdout=subprocess.DEVNULL)
    problems = validate_fmu(str(out))
    if problems:
        raise RuntimeError(f"{out}: fmpy's validator: {problems}")
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 epilog=__doc__.split("\n\n", 1)[1], formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    b = sub.add_parser("build", help="package the ContactWall FMU with pythonfmu")
    b.add_argument("--out", type=Path, default=DIST / "ContactWall.fmu")
    d = sub.add_parser("design", help="the wall's stiffness, damping and sampled-loop stability figures")
    d.add_argument("--h", type=float, default=1e-4)
    args = ap.parse_args(argv)
    if args.what == "build":
        path = build(args.out)
        print(f"[contact] wrote {path} ({path.stat().st_size} bytes), fmpy validate: no problems")
        return 0
    print(f"ContactWall: k = {K:g} N/m, c = {C:g} N s/m, floor z = {OFFSET:g} m; h = {args.h:g} s; "
          f"contact pose θ = [{', '.join(f'{math.degrees(x):.1f}' for x in CONTACT_POSE)}] deg")
    print("| payload | tip mass m_n | ω = √(k/m_n) | ζ = c / 2√(k m_n) | ω h | spectral radius | unstable from k = |")
    print("|---|---|---|---|---|---|---|")
    for r in design(args.h):
        print(f"| {r['payload_kg']:g} kg | {r['tip_mass_kg']:.3g} kg | {r['omega_rad_s']:.4g} rad/s | "
              f"{r['zeta']:.3g} | {r['omega_h']:.3g} | {r['spectral_radius']:.6f} | {r['k_limit_n_per_m']:.3g} N/m |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
