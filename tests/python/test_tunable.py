"""Tunable parameters (FMI 2.0 §4.2.4: variability = tunable is settable in stepComplete), through
fmpy (issue #17): the plant's payload (a grasp or a release mid-run) and the controller's gamma,
delta0, delta1 and compensate_delay. Fixed parameters stay refused after initialization.

Expectations come from MODEL.md: §2's test vectors and §4's equation for the plant, §7.2's law
for the controller (with ρ = 0 or an infinite boundary layer, u = Ω, which depends on the
reference only).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hydro_pismc.fmu import Fmu
from test_closed_loop import fmus  # noqa: F401  (fixture)

JOINTS = (1, 2, 3)
STATE = [f"{b}[{i}]" for b in ("theta_m", "omega_m", "alpha_m") for i in JOINTS]
HELD = [f"{b}[{i}]" for b in ("theta", "omega", "p_L") for i in JOINTS]

# MODEL.md §5 and §2 at θ = [0, −90°, 0].
NG, JM, G0 = 0.1, 1.0e-3, 9.81
M2, M3, L2, L3, LC2, LC3 = 17.4, 4.8, 0.4318, 0.4331, 0.068, 0.070
M_10KG = np.array([[9.7096, 0.0, 0.0], [0.0, 9.3746, 3.9805], [0.0, 3.9805, 1.9653]])


def gravity_upper_arm_horizontal(mp: float) -> np.ndarray:
    """g(θ) of §2 at θ = [0, −90°, 0]: s2 = s23 = −1, so g = g0 [0, a + b, b]."""
    a = M2 * LC2 + (M3 + mp) * L2
    b = M3 * LC3 + mp * L3
    return G0 * np.array([0.0, a + b, b])


def test_the_gravity_helper_matches_the_test_vector():
    assert gravity_upper_arm_horizontal(10.0) == pytest.approx([0.0, 120.083, 45.783], abs=1e-3)


def test_a_grasp_keeps_the_state_and_recomputes_the_held_outputs(fmus):
    plant, _ = fmus
    with Fmu(plant) as p:
        p.initialize({"payload": 0.0, "theta0[2]": -math.pi / 2})
        before = p.get_dict(HELD)
        assert p.get("alpha_m[1]", "alpha_m[2]", "alpha_m[3]") == pytest.approx([0, 0, 0], abs=1e-9)
        p.set({"payload": 10.0})  # stepComplete: fixed would be refused here
        assert p.get1("payload") == 10.0
        assert p.get_dict(HELD) == before  # θ, θ̇, PL: continuous, to the bit
        alpha = np.array(p.get("alpha_m[1]", "alpha_m[2]", "alpha_m[3]"))
        tau = np.array(p.get("tau[1]", "tau[2]", "tau[3]"))
        # §4 at rest (c = 0, G = Gn = 0), PL still holding the empty arm:
        # (Jm I + ng² M) θ̈m = Dm PL − ng g(θ) = ng (g_0kg − g_10kg).
        g0, g10 = gravity_upper_arm_horizontal(0.0), gravity_upper_arm_horizontal(10.0)
        want = np.linalg.solve(JM * np.eye(3) + NG**2 * M_10KG, NG * (g0 - g10))
        # The shoulder-elbow block is ill-conditioned (det/trace² ≈ 0.03): the table's 5 digits
        # of M give ~1e-4 in the solution.
        assert alpha == pytest.approx(want, rel=1e-3, abs=1e-9)
        assert want[1] < -1.0  # the arm starts to fall under the added load
        # T = M θ̈ + c + g with θ̈ = ng θ̈m.
        assert tau == pytest.approx(M_10KG @ (NG * alpha) + g10, rel=1e-3, abs=1e-3)
        # Release: back to the empty arm's equilibrium, θ̈m = 0 again.
        p.set({"payload": 0.0})
        assert p.get("alpha_m[1]", "alpha_m[2]", "alpha_m[3]") == pytest.approx([0, 0, 0], abs=1e-9)
        p.set({"payload": 10.0})
        h = 1e-4
        p.step(h)
        omega = np.array(p.get("omega_m[1]", "omega_m[2]", "omega_m[3]"))
        assert omega[1] == pytest.approx(alpha[1] * h, rel=0.05)  # the step starts from the new θ̈m


def test_fixed_plant_parameters_stay_fixed_after_initialization(fmus):
    plant, _ = fmus
    with Fmu(plant) as p:
        p.initialize()
        with pytest.raises(Exception):
            p.set({"theta0[1]": 0.1})


CERTIFIED_GAMMA = {"gamma[1]": 46.094, "gamma[2]": 43.607, "gamma[3]": 6.206}


def _controller(ctrl, start_time=0.0, **extra):
    c = Fmu(ctrl)
    c.__enter__()
    c.initialize({"gamma_from_certificate": False, **CERTIFIED_GAMMA, **extra}, start_time=start_time)
    return c


def _u_for(c: Fmu, t: float, h: float, state: list[float]) -> list[float]:
    """u after doStep(t, h) on the given inputs, then the instance rewound to before the step."""
    saved = c.get_state()
    c.set(dict(zip(STATE, state)))
    c.step(h, t)
    u = c.get("u[1]", "u[2]", "u[3]")
    c.set_state(saved)
    c.slave.freeFMUstate(saved)
    return u


X_A = [0.0] * 9
X_B = [0.05, -0.05, 0.02, 0.3, -0.2, 0.1, 2.0, -1.0, 3.0]


@pytest.mark.parametrize("change", [{"gamma[1]": 0.0, "gamma[2]": 0.0, "gamma[3]": 0.0},
                                    {"delta0[1]": 1e15, "delta0[2]": 1e15, "delta0[3]": 1e15}])
def test_gains_set_in_step_mode_act_from_the_next_step(fmus, change):
    """ρ = 0 (γ = 0) or δ0 → ∞ leaves u = Ω: the command then no longer depends on the state."""
    _, ctrl = fmus
    c = _controller(ctrl, start_time=0.5)
    try:
        t, h = 0.5, 1e-4
        assert _u_for(c, t, h, X_A) != pytest.approx(_u_for(c, t, h, X_B), abs=1e-3)
        c.set(change)
        assert _u_for(c, t, h, X_A) == pytest.approx(_u_for(c, t, h, X_B), abs=1e-9)
        if "gamma[1]" in change:
            assert c.get("gamma_effective[1]", "gamma_effective[2]", "gamma_effective[3]") == [0.0, 0.0, 0.0]
            assert c.get1("gamma_certified") is False
        c.set({"delta1[1]": 0.5, "delta1[2]": 0.5, "delta1[3]": 0.5})  # tunable too
    finally:
        c.__exit__(None, None, None)


def test_delta0_must_stay_positive_and_fixed_parameters_stay_fixed(fmus):
    _, ctrl = fmus
    c = _controller(ctrl)
    try:
        for bad in ({"delta0[2]": 0.0}, {"delta0[1]": -1.0}, {"poles[1]": -5.0}, {"law": 3},
                    {"gamma_margin": 2.0}):
            with pytest.raises(Exception):
                c.set(bad)
        assert c.get1("delta0[2]") == 2.0 and c.get1("law") == 1
    finally:
        c.__exit__(None, None, None)


def test_compensate_delay_outputs_the_command_of_the_next_interval(fmus):
    """With γ = 0, u_k = Ω(t_k) (§7.2); with compensate_delay, doStep(t_k) must end with the
    command for [t_{k+1}, t_{k+2}]: Ω(t_{k+1}), what the uncompensated controller outputs one
    step later. Switched on mid-run, in stepComplete."""
    _, ctrl = fmus
    zero = {"gamma[1]": 0.0, "gamma[2]": 0.0, "gamma[3]": 0.0}
    plain, switched = _controller(ctrl, 0.5, **zero), _controller(ctrl, 0.5, **zero)
    try:
        h, n = 1e-4, 40
        outs = {id(plain): [], id(switched): []}
        for k in range(n):
            if k == n // 2:
                switched.set({"compensate_delay": True})
            for c in (plain, switched):
                c.set(dict(zip(STATE, X_B)))
                c.step(h, 0.5 + k * h)
                outs[id(c)].append(c.get("u[1]", "u[2]", "u[3]"))
        a, b = np.array(outs[id(plain)]), np.array(outs[id(switched)])
        assert np.array_equal(a[: n // 2], b[: n // 2])  # same law, same bits, until switched
        assert b[n // 2 : -1] == pytest.approx(a[n // 2 + 1 :], abs=1e-12, rel=1e-12)
        assert np.abs(a[n // 2 + 1 :] - a[n // 2 : -1]).max() > 1e-9  # Ω moves: the test can fail
    finally:
        plain.__exit__(None, None, None)
        switched.__exit__(None, None, None)


def test_compensation_extrapolates_an_external_reference_by_its_derivatives(fmus):
    """An external reference with constant jerk is a cubic: its value at t_{k+1} follows exactly
    from θ, θ̇, θ̈, θ⃛ at t_k, so the compensated command at t_k equals the plain one at t_{k+1}
    (γ = 0: u = Ω of the reference alone)."""
    _, ctrl = fmus
    zero = {"gamma[1]": 0.0, "gamma[2]": 0.0, "gamma[3]": 0.0, "external_reference": True}
    plain, ahead = _controller(ctrl, **zero), _controller(ctrl, **zero, compensate_delay=True)
    th0, w0, a0, j = np.array([0.1, -0.2, 0.3]), np.array([0.5, -0.4, 0.2]), np.array([1.0, 2.0, -1.5]), np.array([3.0, -2.0, 4.0])

    def ref(t):
        return {**{f"theta_ref[{i}]": v for i, v in zip(JOINTS, th0 + w0 * t + a0 * t**2 / 2 + j * t**3 / 6)},
                **{f"omega_ref[{i}]": v for i, v in zip(JOINTS, w0 + a0 * t + j * t**2 / 2)},
                **{f"alpha_ref[{i}]": v for i, v in zip(JOINTS, a0 + j * t)},
                **{f"jerk_ref[{i}]": v for i, v in zip(JOINTS, j)}}

    try:
        h, n = 1e-3, 20
        a, b = [], []
        for k in range(n):
            for c, out in ((plain, a), (ahead, b)):
                c.set({**dict(zip(STATE, X_B)), **ref(k * h)})
                c.step(h, k * h)
                out.append(c.get("u[1]", "u[2]", "u[3]"))
        a, b = np.array(a), np.array(b)
        assert np.abs(a[1:] - a[:-1]).max() > 1e-6  # Ω moves with the reference
        assert b[:-1] == pytest.approx(a[1:], rel=1e-9, abs=1e-12)
    finally:
        plain.__exit__(None, None, None)
        ahead.__exit__(None, None, None)


def test_pick_and_place_pismc_keeps_tracking_ijc_does_not(fmus):
    """10 kg grasped at t = 1 s, mid-move, with the designs unchanged: PISMC stays within the 0.5°
    of the fixed-payload runs (MODEL.md §8: ≤ 0.35° at 0 and at 10 kg), IJC sags as at 10 kg
    (15.6 / 34 / 85°), at least five times worse on every joint."""
    from hydro_pismc.cosim import Scenario, metrics, run
    from hydro_pismc.apps.study import PICK

    plant, ctrl = fmus
    pismc = metrics(run(plant, ctrl, Scenario(law="pismc_continuous", payload=0.0, changes=PICK)))["max_error_deg"]
    ijc = metrics(run(plant, ctrl, Scenario(law="ijc", payload=0.0, changes=PICK)))["max_error_deg"]
    print(f"pick and place: PISMC {pismc}, IJC {ijc}")
    assert max(pismc) <= 0.5, pismc
    assert all(i >= 5 * p for i, p in zip(ijc, pismc)), (ijc, pismc)
    assert ijc[2] > 30.0  # the load reached the plant: the empty-arm IJC run stays under 8°
