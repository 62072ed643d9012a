"""Conformance: physically bad input. Valve commands far beyond the limit, payloads beyond the
range, a parameter set that drives load pressure to the supply pressure, an integrator step far
too large for the stiff hydraulics (sub-stepped from the stiffness bound), absurd measurements
into the controller: the FMUs stay finite, report what happened, and fail a step with fmi2Error
(in bounded time) rather than hang or emit NaN. Through the C ABI (tests/conformance/capi.py)."""

from __future__ import annotations

import math
import re
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from conformance.capi import ERROR, OK, WARNING, Library, errors  # noqa: E402
from conformance.child import CONTROLLER, PLANT, require_fmus  # noqa: E402

H = 1e-4
LOADED = {"payload": 10.0, "theta0[2]": math.radians(-90.0), "theta0[3]": math.radians(45.0)}


@pytest.fixture(scope="module")
def plant():
    require_fmus()
    return Library.open(PLANT)


@pytest.fixture(scope="module")
def controller():
    require_fmus()
    return Library.open(CONTROLLER)


def real_outputs(lib):
    return [v.name for v in lib.variables("Real", "output")]


def all_finite(inst, names) -> bool:
    status, values = inst.get_reals(names)
    return status == OK and all(math.isfinite(v) for v in values)


def run_plant(inst, names, n, u):
    """n steps with the held command u(k); returns the Real outputs after each step."""
    rows = []
    for k in range(n):
        assert inst.set_reals(dict(zip(("u[1]", "u[2]", "u[3]"), u(k)))) == OK
        assert inst.call("fmi2DoStep", k * H, H, 1) in (OK, WARNING), errors(inst.log)[-1:]
        rows.append(inst.get_reals(names)[1])
    return rows


def test_valve_commands_far_beyond_the_limit_are_clamped(plant):
    """±1e6 V behaves exactly like ±u_max (the clamp is inside): same bits, all finite."""
    names = real_outputs(plant)
    huge, limit = plant.instantiate("huge"), plant.instantiate("limit")
    huge.initialize(LOADED)
    limit.initialize(LOADED)

    def sign(k):
        return [1, -1, 1] if (k // 500) % 2 == 0 else [-1, 1, -1]

    a = run_plant(huge, names, 2000, lambda k: [1e6 * s for s in sign(k)])
    b = run_plant(limit, names, 2000, lambda k: [10.0 * s for s in sign(k)])
    assert all(math.isfinite(x) for row in a for x in row)
    assert a == b
    huge.free()
    limit.free()


@pytest.mark.parametrize("payload", [10.000001, 10.5, 1e6, -1e-9, -1.0, float("nan"), float("inf")])
def test_payload_beyond_its_range_is_refused(plant, payload):
    inst = plant.instantiate("payload")
    assert inst.set_reals({"payload": 4.0}) == OK
    assert inst.set_reals({"payload": payload}) == ERROR
    assert any("payload" in t for t in errors(inst.log)), inst.log
    assert inst.get_reals(["payload"])[0] == ERROR  # (instantiated: no get yet)
    inst.initialize()
    assert inst.get_reals(["payload"]) == (OK, [4.0])
    inst.free()


def test_load_pressure_at_the_supply_pressure_is_reported_once_per_excursion(plant):
    """Ps = 76 bar barely holds the loaded, horizontal upper arm; a full reversing command then
    drives joints 2 and 3 into the supply pressure, repeatedly. Every rising edge of
    pressure_saturated[i] comes with exactly one warning naming the joint; all outputs stay
    finite."""
    names = real_outputs(plant)
    inst = plant.instantiate("saturate", logging_on=True)
    inst.initialize({"payload": 10.0, "theta0[2]": math.radians(-90.0), "Ps": 7.6e6})
    flags = [f"pressure_saturated[{j}]" for j in (1, 2, 3)]
    edges = [0, 0, 0]
    previous = [False, False, False]
    saturated_steps = 0
    for k in range(20_000):
        u2 = -10.0 if math.sin(2 * math.pi * 2 * k * H) >= 0 else 10.0
        assert inst.set_reals({"u[2]": u2}) == OK
        logged = len(inst.log)
        status = inst.call("fmi2DoStep", k * H, H, 1)
        warned = any(r.status == WARNING for r in inst.log[logged:])
        # fmi2Warning exactly for the steps that raised a warning (the clamp engaging).
        assert status == (WARNING if warned else OK), errors(inst.log)[-1:]
        assert all_finite(inst, names), k
        status, now = inst.get_booleans(flags)
        assert status == OK
        for j in range(3):
            edges[j] += now[j] and not previous[j]
        saturated_steps += any(now)
        previous = now
    warnings = [r.text for r in inst.log if r.status == WARNING and "supply pressure" in r.text]
    per_joint = [sum(bool(re.search(rf"joint {j}\b", w)) for w in warnings) for j in (1, 2, 3)]
    print(f"rising edges per joint {edges}, warnings per joint {per_joint}, saturated steps {saturated_steps}")
    assert sum(edges) >= 2, "the scenario must reach the supply pressure"
    assert per_joint == edges
    inst.free()


def test_an_integrator_step_far_too_large_is_sub_stepped_from_the_stiffness_bound(plant):
    """integrator.max_step = 0.05 s is far beyond RK4's stability limit for the stiff pressure
    dynamics (the fixed-step RK4 blew up to fmi2Error here, after returning non-physical values
    with fmi2OK). The stiffness bound now refines the grid and the error estimate checks it: the
    run matches one at the default max_step (1e-4 s, one sub-step per 1e-4 s) to 1e-6 of each
    signal's largest magnitude, in bounded time."""
    names = real_outputs(plant)

    def run(max_step, h, n):
        inst = plant.instantiate("large max_step")
        inst.initialize({**LOADED, "integrator.max_step": max_step})
        for k in range(n):
            inst.set_reals({"u[1]": 10.0, "u[2]": 10.0, "u[3]": 10.0})
            assert inst.call("fmi2DoStep", k * h, h, 1) in (OK, WARNING), errors(inst.log)
            assert all_finite(inst, names), "an OK step returned non-finite outputs"
        out = inst.get_reals(["theta_m[1]", "theta_m[2]", "theta_m[3]", "omega_m[1]", "omega_m[2]", "omega_m[3]"])[1]
        inst.free()
        return out

    started = time.perf_counter()
    coarse = run(0.05, 0.05, 4)
    assert time.perf_counter() - started < 5.0
    fine = run(1e-4, 1e-4, 2000)
    scale = max(abs(v) for v in fine)
    worst = max(abs(a - b) for a, b in zip(coarse, fine)) / scale
    print(f"max_step 0.05 vs 1e-4 over 0.2 s at 10 V: {worst:.2e} of the largest |theta_m|, |omega_m|")
    assert worst <= 1e-6

def test_absurd_measurements_make_the_controller_fail_the_step_not_emit_nan(controller):
    inst = controller.instantiate("absurd")
    inst.initialize()
    names = real_outputs(controller)
    inputs = {f"{b}[{j}]": 1e300 for b in ("theta_m", "omega_m", "alpha_m") for j in (1, 2, 3)}
    assert inst.set_reals(inputs) == OK  # finite values are accepted
    assert inst.call("fmi2DoStep", 0.0, H, 1) == ERROR
    assert any("not finite" in m for m in errors(inst.log))
    assert all_finite(inst, names)
    inst.free()


def test_valve_command_of_the_controller_stays_within_its_limit(controller):
    """Large but finite tracking errors: the command saturates at ±u_max, never beyond."""
    inst = controller.instantiate("limit")
    inst.initialize()
    for k in range(200):
        inst.set_reals({"theta_m[1]": 1e6 * (-1) ** k, "theta_m[2]": -1e6, "theta_m[3]": 3e5})
        assert inst.call("fmi2DoStep", k * H, H, 1) == OK
        status, u = inst.get_reals(["u[1]", "u[2]", "u[3]"])
        assert all(math.isfinite(x) and abs(x) <= 10.0 * (1 + 1e-12) for x in u), u
    inst.free()
