"""The plant and the controller in plain numpy, written from ../shared/MODEL.md (§2–§7) alone.

An independent implementation: what a Python user would write without the FMUs, and a check of
them (``tests/python/test_numpy_reference.py`` runs both closed loops and compares them). It is
not a translation of the Rust code; it follows the specification's equations as printed:

- plant (§2–§5): rigid-link M, c, g; valve, flow, continuity and torque balance; the 9 states
  θm, ωm, PL integrated by classical RK4 with n = ceil(h / max_step) sub-steps per communication
  step; initial state at rest with PL holding the arm;
- reference (§6): the septic rest-to-rest move;
- controller (§7): nominal model Ā, B̄ at θ̇ = 0, pole placement K, C, Ω, integral state ξ, the
  gain certificate (α, β_s, γ bounds, γ = margin × bounds), the continuous and sign switching laws
  with the direction-preserving limit, and the IJC baseline.

Library use::

    from hydro_pismc.apps.numpy_reference import run
    from hydro_pismc.cosim import Scenario, metrics
    r = run(Scenario(law="pismc_continuous", payload=10.0, t_end=0.5))   # a cosim.Result
    print(metrics(r)["max_error_deg"])

``run`` returns the same ``cosim.Result`` as ``cosim.run``, so ``cosim.metrics`` and
``cosim.write_csv`` apply unchanged. Only the default G = Gn = 0 springs are supported by the
nominal model here (§7.1's N_i term is not written out in MODEL.md); a run with Gn ≠ 0 is refused.
"""

from __future__ import annotations

import argparse
import math
import time as wallclock
from dataclasses import dataclass

import numpy as np

from ..cosim import LAWS, Result, Scenario, metrics

# §5 defaults, by the FMUs' variable names.
PLANT_DEFAULTS = {
    "m2": 17.4, "m3": 4.8, "l2": 0.4318, "l3": 0.4331, "lc2": 0.068, "lc3": 0.070,
    "I1": 0.35, "Ia2": 0.13, "In2": 0.524, "Ij2": 0.539, "Ia3": 0.0125, "In3": 0.066, "Ij3": 0.066,
    "g0": 9.81, "beta_e": 6.9e8, "Vt": 5.0e-5, "Kt": 1.0e-12, "Dm": 1.6e-6, "Jm": 1.0e-3,
    "Bm": 3.0e-3, "G": 0.0, "Gn": 0.0, "ng": 0.1, "Cd": 0.61, "w": 2.4e-3, "rho": 870.0,
    "Ps": 21e6, "Kv": 5.0e-5, "u_max": 10.0,
}

# §6 and §7 defaults of the controller.
CONTROLLER_DEFAULTS = {
    "theta_start": (0.0, 0.0, 0.0),
    "theta_goal": (math.radians(90.0), math.radians(-90.0), math.radians(45.0)),
    "move_time": 2.0,
    "poles": (-10.0, -15.0, -20.0),
    "delta0": (2.0, 2.0, 2.0),
    "delta1": (0.0, 0.0, 0.0),
    "gamma_margin": 1.1,
    "nominal_payload": 10.0,
    "nominal_pl_ratio": 0.4,
    "ijc_payload": 5.0,
    "clip_per_component": False,
}


def _with_overrides(defaults: dict, overrides: dict) -> dict:
    """Overrides by FMU variable name: ``beta_e``, ``delta0[2]``, ``poles[1]`` …"""
    p = {k: (list(v) if isinstance(v, tuple) else v) for k, v in defaults.items()}
    for name, value in overrides.items():
        if "[" in name:
            base, idx = name[:-1].split("[")
            if base not in p or not isinstance(p[base], list):
                raise KeyError(f"numpy reference: no array parameter {base!r}")
            p[base][int(idx) - 1] = float(value)
        else:
            if name not in p:
                raise KeyError(f"numpy reference: no parameter {name!r}")
            p[name] = value
    return p


# ---------------------------------------------------------------------------------------------
# §2 rigid-link dynamics


def arm_terms(p: dict, mp: float, th: np.ndarray, thd: np.ndarray | None = None):
    """M(θ) (3×3), c(θ, θ̇) (3) and g(θ) (3) of §2."""
    m2, m3, l2, l3, lc2, lc3 = p["m2"], p["m3"], p["l2"], p["l3"], p["lc2"], p["lc3"]
    s2, c2 = math.sin(th[1]), math.cos(th[1])
    s23, c23 = math.sin(th[1] + th[2]), math.cos(th[1] + th[2])
    c3 = math.cos(th[2])
    r3 = l2 * s2 + lc3 * s23
    rp = l2 * s2 + l3 * s23
    A2 = p["In2"] - p["Ia2"] + m2 * lc2**2
    A3 = p["In3"] - p["Ia3"]
    a = m2 * lc2 + (m3 + mp) * l2
    b = m3 * lc3 + mp * l3
    M11 = (p["I1"] + p["Ia2"] * c2**2 + p["In2"] * s2**2 + m2 * lc2**2 * s2**2 + p["Ia3"] * c23**2
           + p["In3"] * s23**2 + m3 * r3**2 + mp * rp**2)
    M22 = (p["Ij2"] + p["Ij3"] + m2 * lc2**2 + m3 * (l2**2 + lc3**2 + 2 * l2 * lc3 * c3)
           + mp * (l2**2 + l3**2 + 2 * l2 * l3 * c3))
    M23 = p["Ij3"] + m3 * (lc3**2 + l2 * lc3 * c3) + mp * (l3**2 + l2 * l3 * c3)
    M33 = p["Ij3"] + m3 * lc3**2 + mp * l3**2
    M = np.array([[M11, 0.0, 0.0], [0.0, M22, M23], [0.0, M23, M33]])
    g0 = p["g0"]
    g = -g0 * np.array([0.0, a * s2 + b * s23, b * s23])
    if thd is None:
        return M, None, g
    d2 = (2 * A2 * s2 * c2 + 2 * A3 * s23 * c23 + 2 * m3 * r3 * (l2 * c2 + lc3 * c23)
          + 2 * mp * rp * (l2 * c2 + l3 * c23))
    d3 = 2 * A3 * s23 * c23 + 2 * m3 * r3 * lc3 * c23 + 2 * mp * rp * l3 * c23
    hh = l2 * b * math.sin(th[2])
    w1, w2, w3 = thd
    c = np.array([
        d2 * w1 * w2 + d3 * w1 * w3,
        -0.5 * d2 * w1**2 - hh * (2 * w2 * w3 + w3**2),
        -0.5 * d3 * w1**2 + hh * w2**2,
    ])
    return M, c, g


def _sinc(x: float) -> float:
    return 1.0 if x == 0.0 else math.sin(x) / x


def gravity_factor(p: dict, mp: float, th: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Ĝ(θ) with g = Ĝ θ, and ∂g/∂θ (§2)."""
    a = p["m2"] * p["lc2"] + (p["m3"] + mp) * p["l2"]
    b = p["m3"] * p["lc3"] + mp * p["l3"]
    g0 = p["g0"]
    s = _sinc(th[1] + th[2])
    G_hat = -g0 * np.array([[0.0, 0.0, 0.0], [0.0, a * _sinc(th[1]) + b * s, b * s], [0.0, b * s, b * s]])
    c2, c23 = math.cos(th[1]), math.cos(th[1] + th[2])
    dg = -g0 * np.array([[0.0, 0.0, 0.0], [0.0, a * c2 + b * c23, b * c23], [0.0, b * c23, b * c23]])
    return G_hat, dg


# ---------------------------------------------------------------------------------------------
# §3–§4 actuator and the integrated plant


class NumpyPlant:
    """9 states x = [θm(3), ωm(3), PL(3)], RK4 with sub-steps of at most ``max_step``."""

    def __init__(self, params: dict, payload: float, theta0=(0.0, 0.0, 0.0), max_step: float = 1e-4):
        self.p = params
        self.mp = float(payload)
        self.max_step = max_step
        ng, Dm = params["ng"], params["Dm"]
        th0 = np.asarray(theta0, dtype=float)
        thm0 = th0 / ng
        _, _, g = arm_terms(params, self.mp, th0)
        pl0 = (params["G"] * thm0 + params["Gn"] * thm0**3 + ng * g) / Dm
        if np.any(np.abs(pl0) >= params["Ps"]):
            raise ValueError("holding the arm at rest needs |PL| >= Ps")
        self.x = np.concatenate([thm0, np.zeros(3), pl0])
        self.u = np.zeros(3)

    def _accel(self, x: np.ndarray) -> np.ndarray:
        """θ̈m from (Jm I + ng² M) θ̈m = Dm PL − Bm ωm − G θm − Gn θm³ − ng (c + g)."""
        p, ng = self.p, self.p["ng"]
        thm, om, pl = x[0:3], x[3:6], x[6:9]
        M, c, g = arm_terms(p, self.mp, ng * thm, ng * om)
        lhs = p["Jm"] * np.eye(3) + ng**2 * M
        rhs = p["Dm"] * pl - p["Bm"] * om - p["G"] * thm - p["Gn"] * thm**3 - ng * (c + g)
        return np.linalg.solve(lhs, rhs)

    def rhs(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        p = self.p
        om, pl = x[3:6], x[6:9]
        xv = p["Kv"] * np.clip(u, -p["u_max"], p["u_max"])
        sgn = np.where(xv >= 0.0, 1.0, -1.0)  # sgn(0) = +1
        kq = p["Cd"] * p["w"] * np.sqrt(np.maximum(p["Ps"] - sgn * pl, 0.0) / p["rho"])
        pl_dot = (4.0 * p["beta_e"] / p["Vt"]) * (kq * xv - p["Dm"] * om - p["Kt"] * pl)
        return np.concatenate([om, self._accel(x), pl_dot])

    def step(self, h: float) -> None:
        n = max(1, math.ceil(h / self.max_step))
        dt = h / n
        x, u = self.x, self.u
        for _ in range(n):
            k1 = self.rhs(x, u)
            k2 = self.rhs(x + 0.5 * dt * k1, u)
            k3 = self.rhs(x + 0.5 * dt * k2, u)
            k4 = self.rhs(x + dt * k3, u)
            x = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if not np.all(np.isfinite(x)):
            raise FloatingPointError("the plant state became non-finite")
        self.x = x

    def outputs(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """X = (θm, ωm, θ̈m) and PL."""
        return self.x[0:3], self.x[3:6], self._accel(self.x), self.x[6:9]


# ---------------------------------------------------------------------------------------------
# §6 reference


def septic(cp: dict, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """θd, θ̇d, θ̈d, θ⃛d of the septic rest-to-rest move."""
    T = cp["move_time"]
    tau = min(max(t / T, 0.0), 1.0)
    s = 35 * tau**4 - 84 * tau**5 + 70 * tau**6 - 20 * tau**7
    inside = 0.0 < t / T < 1.0
    s1 = (140 * tau**3 - 420 * tau**4 + 420 * tau**5 - 140 * tau**6) / T if inside else 0.0
    s2 = (420 * tau**2 - 1680 * tau**3 + 2100 * tau**4 - 840 * tau**5) / T**2 if inside else 0.0
    s3 = (840 * tau - 5040 * tau**2 + 8400 * tau**3 - 4200 * tau**4) / T**3 if inside else 0.0
    start = np.asarray(cp["theta_start"], dtype=float)
    delta = np.asarray(cp["theta_goal"], dtype=float) - start
    return start + delta * s, delta * s1, delta * s2, delta * s3


# ---------------------------------------------------------------------------------------------
# §7 controller design


def _kq(p: dict, pl_ratio: float) -> float:
    """Flow gain at PL = pl_ratio · Ps (in the direction of flow)."""
    return p["Cd"] * p["w"] * math.sqrt((1.0 - pl_ratio) * p["Ps"] / p["rho"])


def jerk_rows(p: dict, mp: float, pose: np.ndarray, kq: float) -> tuple[np.ndarray, np.ndarray]:
    """A₃ (3×9) and B₃ (3×3) of §7.1 at θ̇ = 0."""
    if p["Gn"] != 0.0:
        raise NotImplementedError("numpy reference: the nominal model's N_i term (Gn != 0) is not written")
    be, Vt, Kt, Dm, Jm, Bm, G, ng = (p[k] for k in ("beta_e", "Vt", "Kt", "Dm", "Jm", "Bm", "G", "ng"))
    M, _, _ = arm_terms(p, mp, pose)
    G_hat, dg = gravity_factor(p, mp, pose)
    S = np.eye(3) + (ng**2 / Jm) * M
    row = np.array([
        -4 * be * Kt * G / (Vt * Jm),
        -(4 * be * Kt * Bm / (Vt * Jm) + G / Jm + 4 * be * Dm**2 / (Vt * Jm)),
        -(4 * be * Kt / Vt + Bm / Jm),
    ])
    f2 = -4 * be * Kt * ng**2 / (Vt * Jm)
    w2 = -(ng**2) / Jm
    inner = np.zeros((3, 9))
    for i in range(3):
        inner[i, 3 * i : 3 * i + 3] = row
    pos, vel, acc = slice(0, 9, 3), slice(1, 9, 3), slice(2, 9, 3)
    inner[:, acc] += f2 * M
    inner[:, pos] += f2 * G_hat
    inner[:, vel] += w2 * dg
    A3 = np.linalg.solve(S, inner)
    B3 = np.linalg.solve(S, np.eye(3) * (4 * be * Dm * kq * p["Kv"] / (Vt * Jm)))
    return A3, B3


def full_model(A3: np.ndarray, B3: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Ā (9×9) with the integrator chains, B̄ (9×3)."""
    A = np.zeros((9, 9))
    B = np.zeros((9, 3))
    for i in range(3):
        A[3 * i, 3 * i + 1] = 1.0
        A[3 * i + 1, 3 * i + 2] = 1.0
        A[3 * i + 2] = A3[i]
        B[3 * i + 2] = B3[i]
    return A, B


@dataclass
class Design:
    A3: np.ndarray
    B3: np.ndarray
    A: np.ndarray
    B: np.ndarray
    K: np.ndarray
    C: np.ndarray
    xi_gain: np.ndarray  # C Ā + C B̄ K (3×9)
    CB_inv: np.ndarray
    alpha: float
    beta_s: float
    gamma_min: np.ndarray
    gamma: np.ndarray
    ijc_a: np.ndarray  # (3, 3): third row of each joint's A_i with J_eff
    ijc_b: np.ndarray  # (3,)
    ijc_K: np.ndarray  # (3, 3)


def design(p: dict, cp: dict) -> Design:
    """§7.1–§7.4 from the controller's own copy of the plant parameters."""
    ng = p["ng"]
    pose = np.asarray(cp["theta_goal"], dtype=float)
    mp_n = cp["nominal_payload"]
    kq_n = _kq(p, cp["nominal_pl_ratio"])
    A3, B3 = jerk_rows(p, mp_n, pose, kq_n)
    A, B = full_model(A3, B3)
    # characteristic polynomial s³ + a2 s² + a1 s + a0 of the poles
    coeffs = np.real(np.poly(cp["poles"]))  # [1, a2, a1, a0]
    A_des = np.zeros((3, 9))
    for i in range(3):
        A_des[i, 3 * i : 3 * i + 3] = [-coeffs[3], -coeffs[2], -coeffs[1]]
    K = np.linalg.solve(B3, A_des - A3)
    M_n, _, _ = arm_terms(p, mp_n, pose)
    C = np.zeros((3, 9))
    for i in range(3):
        b_hat = 4 * p["beta_e"] * p["Dm"] * kq_n * p["Kv"] / (p["Vt"] * (p["Jm"] + ng**2 * M_n[i, i]))
        C[i, 3 * i + 2] = 1.0 / b_hat
    CB = C @ B
    CB_inv = np.linalg.inv(CB)
    # §7.3 certificate
    B_pinv = np.linalg.pinv(B)
    alpha, beta_s = 0.0, -np.inf
    for mp in np.arange(0.0, 10.0 + 1e-9, 2.0):
        for j in range(41):
            th, _, _, _ = septic(cp, cp["move_time"] * j / 40.0)
            for ratio in (-0.4, 0.0, 0.4):
                A3s, B3s = jerk_rows(p, mp, th, _kq(p, ratio))
                As, Bs = full_model(A3s, B3s)
                alpha = max(alpha, np.linalg.norm(B_pinv @ (As - A), 2))
                X = C @ Bs @ CB_inv
                lam = np.linalg.eigvalsh(0.5 * (X + X.T)).min()
                beta_s = max(beta_s, 1.0 - lam)
    nCB = np.linalg.norm(CB, 2)
    nCBK = np.linalg.norm(CB @ K, 2)
    gamma_min = np.array([
        (alpha * nCB + nCBK) / (1 - beta_s),
        alpha * nCB / (1 - beta_s),
        beta_s * nCB / (1 - beta_s),
    ])
    # §7.4 IJC: J_eff at the mid-move pose and ijc_payload, Kq at PL = 0.
    mid, _, _, _ = septic(cp, cp["move_time"] / 2)
    M_mid, _, _ = arm_terms(p, cp["ijc_payload"], mid)
    be, Vt, Kt, Dm, Bm, G = (p[k] for k in ("beta_e", "Vt", "Kt", "Dm", "Bm", "G"))
    kq0 = _kq(p, 0.0)
    ijc_a = np.zeros((3, 3))
    ijc_b = np.zeros(3)
    for i in range(3):
        J = p["Jm"] + ng**2 * M_mid[i, i]
        ijc_a[i] = [
            -4 * be * Kt * G / (Vt * J),
            -(4 * be * Kt * Bm / (Vt * J) + G / J + 4 * be * Dm**2 / (Vt * J)),
            -(4 * be * Kt / Vt + Bm / J),
        ]
        ijc_b[i] = 4 * be * Dm * kq0 * p["Kv"] / (Vt * J)
    des = np.array([-coeffs[3], -coeffs[2], -coeffs[1]])
    ijc_K = (des[None, :] - ijc_a) / ijc_b[:, None]
    return Design(
        A3=A3, B3=B3, A=A, B=B, K=K, C=C, xi_gain=C @ A + CB @ K, CB_inv=CB_inv,
        alpha=float(alpha), beta_s=float(beta_s), gamma_min=gamma_min,
        gamma=cp["gamma_margin"] * gamma_min, ijc_a=ijc_a, ijc_b=ijc_b, ijc_K=ijc_K,
    )


def direction_preserving(omega: np.ndarray, u_sw: np.ndarray, u_max: float) -> np.ndarray:
    """u = Ω + s u_sw with the largest s ∈ [0, 1] keeping every |u_i| ≤ u_max, then clipped."""
    s = 1.0
    for o, d in zip(omega, u_sw):
        if d > 0.0:
            s = min(s, (u_max - o) / d)
        elif d < 0.0:
            s = min(s, (-u_max - o) / d)
    s = max(s, 0.0)
    return np.clip(omega + s * u_sw, -u_max, u_max)


class NumpyController:
    """Sampled-data: ``sample(t, X, h)`` returns (u, σ, θd) of sample t and advances ξ by h."""

    def __init__(self, params: dict, cp: dict, law: str):
        if law not in LAWS:
            raise ValueError(f"law must be one of {sorted(LAWS)}")
        self.p, self.cp, self.law = params, cp, law
        self.d = design(params, cp)
        self.xi = np.zeros(3)

    def sample(self, t: float, thm, om, am, h: float):
        p, cp, d = self.p, self.cp, self.d
        ng, u_max = p["ng"], p["u_max"]
        th_d, w_d, a_d, j_d = septic(cp, t)
        X = np.empty(9)
        X[0::3], X[1::3], X[2::3] = thm, om, am
        Xd = np.empty(9)
        Xd[0::3], Xd[1::3], Xd[2::3] = th_d / ng, w_d / ng, a_d / ng
        jerk_m = j_d / ng
        Z = X - Xd
        if self.law == "ijc":
            u = np.empty(3)
            for i in range(3):
                zi, xdi = Z[3 * i : 3 * i + 3], Xd[3 * i : 3 * i + 3]
                om_i = (jerk_m[i] - d.ijc_a[i] @ xdi) / d.ijc_b[i]
                u[i] = d.ijc_K[i] @ zi + om_i
            return np.clip(u, -u_max, u_max), np.zeros(3), th_d
        omega = np.linalg.solve(d.B3, jerk_m - d.A3 @ Xd)
        sigma = d.C @ Z - self.xi
        rho = d.gamma[0] * np.linalg.norm(Z) + d.gamma[1] * np.linalg.norm(Xd) + d.gamma[2] * np.linalg.norm(omega)
        if self.law == "pismc_sign":
            S = np.sign(sigma)
        else:
            delta1 = np.asarray(cp["delta1"])
            S = sigma / (np.abs(sigma) + np.asarray(cp["delta0"]) + delta1 * np.abs(Z[0::3]))
        u_sw = -d.CB_inv @ (rho * S)
        if cp["clip_per_component"]:
            u = np.clip(omega + u_sw, -u_max, u_max)
        else:
            u = direction_preserving(omega, u_sw, u_max)
        self.xi = self.xi + h * (d.xi_gain @ Z)
        return u, sigma, th_d


def run(scenario: Scenario, *, theta0=(0.0, 0.0, 0.0)) -> Result:
    """The closed loop of ``cosim.run`` (same grid, same master, same logged signals)."""
    if scenario.master not in ("gauss-seidel", "jacobi"):
        raise ValueError("master must be 'gauss-seidel' or 'jacobi'")
    started = wallclock.perf_counter()
    plant_over = dict(scenario.plant)
    max_step = float(plant_over.pop("integrator.max_step", 1e-4))
    p_plant = _with_overrides(PLANT_DEFAULTS, plant_over)
    ctrl_over = dict(scenario.controller)
    ctrl_phys = {k: v for k, v in ctrl_over.items() if k in PLANT_DEFAULTS}
    ctrl_rest = {k: v for k, v in ctrl_over.items() if k not in PLANT_DEFAULTS}
    p_ctrl = _with_overrides(PLANT_DEFAULTS, ctrl_phys)
    cp = _with_overrides(CONTROLLER_DEFAULTS, ctrl_rest)
    plant = NumpyPlant(p_plant, scenario.payload, theta0, max_step)
    ctrl = NumpyController(p_ctrl, cp, scenario.law)
    h = scenario.h
    n = int(round(scenario.t_end / h))
    ng = p_plant["ng"]
    log = np.empty((n, 15))  # θ, p_L, u, σ, θd
    u_prev = np.zeros(3)
    for k in range(n):
        t = k * h
        thm, om, am, pl = plant.outputs()
        u, sigma, th_d = ctrl.sample(t, thm, om, am, h)
        # Gauss–Seidel: the plant holds u_k over [t_k, t_k+h]; Jacobi: still u_{k-1}.
        plant.u = u if scenario.master == "gauss-seidel" else u_prev
        log[k, 0:3] = ng * thm
        log[k, 3:6] = pl
        log[k, 6:9] = u
        log[k, 9:12] = sigma
        log[k, 12:15] = th_d
        plant.step(h)
        u_prev = u
    wall = wallclock.perf_counter() - started
    theta, theta_d = log[:, 0:3], log[:, 12:15]
    return Result(
        scenario=scenario, t=np.arange(n) * h, theta=theta, theta_d=theta_d, error=theta - theta_d,
        u=log[:, 6:9], sigma=log[:, 9:12], p_l=log[:, 3:6], u_max=p_ctrl["u_max"],
        wall_time_s=wall, fmu_time_s=0.0,
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--law", choices=sorted(LAWS), default="pismc_continuous")
    ap.add_argument("--payload", type=float, default=0.0)
    ap.add_argument("--h", type=float, default=1e-4)
    ap.add_argument("--t-end", type=float, default=4.0)
    ap.add_argument("--master", choices=("gauss-seidel", "jacobi"), default="gauss-seidel")
    ap.add_argument("--csv", help="write the trace (cosim.write_csv's format) here")
    args = ap.parse_args(argv)
    sc = Scenario(law=args.law, payload=args.payload, h=args.h, t_end=args.t_end, master=args.master)
    r = run(sc)
    for key, values in metrics(r).items():
        print(f"{key:>16}: " + "  ".join(f"{v:10.4g}" for v in values))
    print(f"{'wall time':>16}: {r.wall_time_s:.2f} s")
    if args.csv:
        from ..cosim import write_csv

        write_csv(r, args.csv)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
