"""The plant as a Model Exchange FMU (FMI 2.0 §3) and its directional derivatives.

Independent expectations: the committed Co-Simulation reference run (tests/data), fmpy's own
solvers (CVode, and Euler's first order), central finite differences of the FMU's own
derivatives and outputs, the ModelStructure's declared dependencies, the Co-Simulation closed
loop's MODEL.md §8 figures.
"""

from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException

from conftest import LOADED, REPO
from hydro_pismc import cosim, model_exchange
from hydro_pismc.apps import reference as ref
from hydro_pismc.fmu import Fmu
from hydro_pismc.model_exchange import MePlant

CONTROLLER_FMU = REPO / "dist" / "PismcController.fmu"
STATES = [f"{b}[{i}]" for b in ("theta_m", "omega_m", "p_L") for i in (1, 2, 3)]
INPUTS = [f"{b}[{i}]" for b in ("u", "tau_ext", "f_tip") for i in (1, 2, 3)]
OUTPUTS = [f"{b}[{i}]" for b in ("theta_m", "omega_m", "alpha_m", "theta", "omega", "p_L", "tau", "p_tip", "v_tip")
           for i in (1, 2, 3)]
DERIVATIVES = [f"{b}[{i}]" for b in ("omega_m", "alpha_m") for i in (1, 2, 3)] + [f"der(p_L[{i}])" for i in (1, 2, 3)]
# A known's typical size (its finite-difference step is 1e-6 of it) and an unknown's.
KNOWN_SCALE = {"theta_m": 10.0, "omega_m": 10.0, "p_L": 2.1e7, "u": 10.0, "tau_ext": 300.0, "f_tip": 300.0}


def _zoh_input(t_end: float, h: float = 1e-4) -> np.ndarray:
    """The reference run's sampled sine held over each step: a step at every communication point."""
    rows, prev = [], None
    for k in range(round(t_end / h) + 1):
        t = k * h
        u = ref.open_loop_input(t)
        if prev is not None:
            rows.append((t, *prev))
        rows.append((t, *u))
        prev = u
    names = [("time", float)] + [(f"u[{i}]", float) for i in (1, 2, 3)]
    names += [(f"{b}[{i}]", float) for b in ("tau_ext", "f_tip") for i in (1, 2, 3)]
    return np.array([r + (0.0,) * 6 for r in rows], dtype=names)


def _simulate_me(plant_fmu, t_end, **kwargs):
    return simulate_fmu(str(plant_fmu), fmi_type="ModelExchange", stop_time=t_end, input=_zoh_input(t_end),
                        start_values=ref.plant_start_values(), output=ref.PLANT_SIGNALS, **kwargs)


def _at(res, times, name):
    """A signal at `times` (the states are continuous: the rows fmpy adds at events agree)."""
    return np.interp(times, res["time"], res[name])


def test_the_description_declares_both_interfaces_and_the_states(plant_fmu):
    with Fmu(plant_fmu) as p:
        md = p.md
    assert md.model_exchange is not None and md.model_exchange["modelIdentifier"] == md.model_identifier
    assert md.model_exchange["providesDirectionalDerivative"] == "true"
    assert md.co_simulation["providesDirectionalDerivative"] == "true"
    assert [v.name for v in md.states()] == STATES
    assert [md.by_index(d.index).name for d in md.derivatives] == DERIVATIVES
    assert md.number_of_event_indicators == 15


def test_cvode_reproduces_the_co_simulation_reference_run(plant_fmu):
    # The committed 4 s run (tests/data; MODEL.md §4 start, ±0.5 V sines held over each 1e-4 s
    # step: 40,000 input events, a solver restart at each): within 1e-6 of each signal's scale.
    t_end = 4.0
    res = _simulate_me(plant_fmu, t_end, solver="CVode", relative_tolerance=1e-11, output_interval=0.01)
    csv = ref.read_csv(REPO / "tests" / "data" / "hydraulic_manipulator_open_loop.csv")
    rows = csv["time"] <= t_end + 1e-12
    for name in ref.PLANT_SIGNALS:
        scale = np.max(np.abs(csv[name]))
        err = np.max(np.abs(_at(res, csv["time"][rows], name) - csv[name][rows])) / scale
        assert err <= 1e-6, f"{name}: {err:.2e} of its scale"


def test_fmpy_euler_converges_at_first_order(plant_fmu):
    # Constant commands (fmpy's Euler steps to the next input event or output point, so a sampled
    # input would fix its step; its step is the output interval): halving the step halves the
    # error against CVode at 1e-12.
    t_end = 0.02
    start = {**ref.plant_start_values(), "u[1]": 0.5, "u[2]": -0.3, "u[3]": 0.2}

    def simulate(interval, **kwargs):
        return simulate_fmu(str(plant_fmu), fmi_type="ModelExchange", stop_time=t_end, start_values=start,
                            output=ref.PLANT_SIGNALS, output_interval=interval, **kwargs)

    exact = simulate(1e-3, solver="CVode", relative_tolerance=1e-12)
    errors = []
    for step in (4e-5, 2e-5, 1e-5):
        res = simulate(step, solver="Euler", step_size=step)
        errors.append(max(float(np.max(np.abs(_at(res, exact["time"], n) - exact[n])) / np.max(np.abs(exact[n])))
                          for n in ("theta[2]", "omega[2]", "p_L[2]")))
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    assert all(1.8 < r < 2.2 for r in ratios), (errors, ratios)


def _random_point(plant: MePlant, rng) -> None:
    """A state off equilibrium, inside Table 1, valves below their limits, a load at the wrist."""
    theta = [rng.uniform(-2.5, 2.5), rng.uniform(-3.0, 0.5), rng.uniform(-0.5, 3.0)]
    omega = rng.uniform(-1.5, 1.5, 3)
    p_l = rng.uniform(-0.6, 0.6, 3) * 21e6
    plant.set_states([t * 10 for t in theta] + [w * 10 for w in omega] + list(p_l))
    values = {f"u[{i}]": rng.uniform(0.2, 8.0) * rng.choice([-1, 1]) for i in (1, 2, 3)}
    values.update({f"tau_ext[{i}]": rng.uniform(-100, 100) for i in (1, 2, 3)})
    values.update({f"f_tip[{i}]": rng.uniform(-100, 100) for i in (1, 2, 3)})
    plant.set(values)


def _values(plant: MePlant, names):
    return np.array(plant.get(*names), dtype=float)


@pytest.fixture
def me_plant(plant_fmu):
    # G and Gn non-zero so that every structural entry is non-zero somewhere.
    with MePlant(plant_fmu, {**LOADED, "G": 0.05, "Gn": 1e-4}) as plant:
        yield plant


def test_directional_derivatives_match_central_differences(me_plant):
    rng = np.random.default_rng(7)
    unknowns = DERIVATIVES + OUTPUTS
    worst = 0.0
    for _ in range(10):
        _random_point(me_plant, rng)
        jac = me_plant.jacobian(unknowns, STATES + INPUTS)
        x0 = me_plant.states()
        inputs0 = dict(zip(INPUTS, _values(me_plant, INPUTS)))
        base = _values(me_plant, unknowns)
        scale = np.maximum(np.abs(base), 1e-300)
        for j, known in enumerate(STATES + INPUTS):
            step = 1e-6 * KNOWN_SCALE[known.split("[")[0]]
            columns = []
            for sign in (1, -1):
                if known in STATES:
                    x = x0.copy()
                    x[STATES.index(known)] += sign * step
                    me_plant.set_states(x)
                else:
                    me_plant.set({known: inputs0[known] + sign * step})
                columns.append(_values(me_plant, unknowns))
            me_plant.set_states(x0)
            me_plant.set(inputs0)
            fd = (columns[0] - columns[1]) / (2 * step)
            # Relative to the entry, or to the unknown's size per the known's size.
            err = np.abs(jac[:, j] - fd) / (np.abs(jac[:, j]) + np.abs(scale) / KNOWN_SCALE[known.split("[")[0]])
            worst = max(worst, float(np.max(err)))
    print(f"worst relative difference from central differences: {worst:.2e}")
    assert worst <= 1e-6, worst


def test_the_declared_dependencies_are_the_jacobian_sparsity(me_plant):
    md = me_plant.md
    index = {v.name: v.index for v in md.variables}
    declared = {md.by_index(u.index).name: {md.by_index(d).name for d in u.dependencies}
                for u in md.outputs + md.derivatives if md.by_index(u.index).type == "Real"}
    rng = np.random.default_rng(11)
    seen = {name: set() for name in declared}
    unknowns = list(declared)
    for _ in range(30):
        _random_point(me_plant, rng)
        jac = me_plant.jacobian(unknowns, STATES + INPUTS)
        for i, name in enumerate(unknowns):
            nonzero = {k for k, v in zip(STATES + INPUTS, jac[i]) if v != 0.0}
            assert nonzero <= declared[name], f"{name} depends on {nonzero - declared[name]} undeclared"
            seen[name] |= nonzero
    for name in unknowns:
        assert seen[name] == declared[name], f"{name}: declared but never non-zero: {declared[name] - seen[name]}"
    assert index  # the dependency indices above resolved through ModelVariables


def test_co_simulation_offers_the_same_directional_derivatives(plant_fmu):
    names = [f"alpha_m[{i}]" for i in (1, 2, 3)] + [f"tau[{i}]" for i in (1, 2, 3)]
    forces = [f"f_tip[{i}]" for i in (1, 2, 3)]
    with Fmu(plant_fmu) as cs, MePlant(plant_fmu, LOADED) as me:
        cs.initialize(LOADED)
        vu = [cs.vr(n) for n in names]
        got = np.array([cs.slave.getDirectionalDerivative(vu, [cs.vr(f)], [1.0]) for f in forces]).T
        assert np.array_equal(got, me.jacobian(names, forces))
        assert np.any(got != 0.0)


def test_a_state_event_locates_the_limit_and_flips_the_flag_there(plant_fmu):
    # The waist driven at +4 V from 150 deg crosses its speed limit (120 deg/s), then its angle
    # limit (160 deg): limit_excursion[1] changes only in the event mode the first crossing
    # triggers, with the crossed indicator at zero there, and stays set through the second.
    start = {**LOADED, "theta0[1]": math.radians(150.0)}
    with MePlant(plant_fmu, start) as plant:
        plant.set({"u[1]": 4.0})
        flags, t = [], 0.0
        while plant.events == 0 and t < 1.0:
            t += 1e-3
            plant.advance(t)
            flags.append(plant.get1("limit_excursion[1]"))
        assert plant.events == 1, "no state event within 1 s"
        assert not any(flags[:-1]) and flags[-1]
        while plant.events == 1 and t < 1.0:
            t += 1e-3
            plant.advance(t)
        assert plant.events == 2 and plant.get1("limit_excursion[1]")
        assert plant.get1("theta[1]") > math.radians(160.0)
    with MePlant(plant_fmu, start) as plant:
        plant.set({"u[1]": 4.0})
        plant.advance(0.05)
        while plant.events == 0:
            event, _roots, time = plant.solver.step(plant.time, 1.0)
            plant.time = time
            if event:
                z = plant.event_indicators()
                assert min(abs(z[[0, 3, 6, 9]])) <= 1e-9
                assert plant.get1("omega[1]") == pytest.approx(math.radians(120.0), rel=1e-9)
                plant.events += 1


def test_event_indicators_are_the_limits_and_the_valve_margin(me_plant):
    rng = np.random.default_rng(3)
    _random_point(me_plant, rng)
    z = me_plant.event_indicators()
    theta, omega = _values(me_plant, [f"theta[{i}]" for i in (1, 2, 3)]), _values(me_plant, [f"omega[{i}]" for i in (1, 2, 3)])
    u, p_l = _values(me_plant, [f"u[{i}]" for i in (1, 2, 3)]), _values(me_plant, [f"p_L[{i}]" for i in (1, 2, 3)])
    lo, hi = np.radians([-160, -225, -46]), np.radians([160, 45, 225])
    wmax = np.radians([120, 110, 110])
    expected = np.concatenate([theta - lo, hi - theta, omega + wmax, wmax - omega, 21e6 - np.sign(u) * p_l])
    assert np.allclose(z, expected, rtol=1e-12, atol=1e-9)


def test_model_exchange_state_machine_and_fmu_state(plant_fmu):
    with MePlant(plant_fmu, LOADED) as plant:
        s = plant.slave
        do_step = s.dll.fmi2DoStep  # a Co-Simulation call on a Model Exchange instance: refused
        do_step.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
        assert do_step(s.component, 0.0, 1e-4, 1) == 3  # fmi2Error
        plant.set({"u[2]": 1.0})
        plant.advance(0.01)
        saved = plant.serialize()
        x = plant.states()
        plant.advance(0.02)
        assert not np.array_equal(plant.states(), x)
        plant.deserialize(saved)
        assert np.array_equal(plant.states(), x)
    with Fmu(plant_fmu) as cs:
        cs.initialize(LOADED)
        set_time = cs.slave.dll.fmi2SetTime  # a Model Exchange call on a Co-Simulation instance
        set_time.argtypes = [ctypes.c_void_p, ctypes.c_double]
        assert set_time(cs.slave.component, 0.0) == 3  # fmi2Error
        with pytest.raises(FMICallException):
            cs.deserialize(saved)  # a state of the other interface
    with pytest.raises(Exception):
        Fmu(CONTROLLER_FMU, model_exchange=True)  # the controller is Co-Simulation only


@pytest.mark.parametrize("law", ["pismc_continuous", "ijc"])
def test_the_closed_loop_with_the_model_exchange_plant_reaches_the_co_simulation_figures(plant_fmu, law):
    sc = cosim.Scenario(law=law, payload=10.0)
    me, _events = model_exchange.run(plant_fmu, CONTROLLER_FMU, sc, relative_tolerance=1e-8)
    cs = cosim.run(plant_fmu, CONTROLLER_FMU, sc)
    got, want = (np.max(np.abs(r.error), axis=0) for r in (me, cs))
    assert np.allclose(got, want, rtol=0.01), (np.degrees(got), np.degrees(want))
