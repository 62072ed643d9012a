"""The XML's ModelStructure tells the truth.

InitialUnknowns: perturbing each input and parameter, one at a time, changes an initial unknown
exactly when the XML lists it among the unknown's dependencies. Outputs: no direct feedthrough,
so setting u after a doStep changes no output until the next doStep.

"Changes" means |y1 - y0| > 1e-9 max(|y0|, |y1|) + ATOL[unit] for a relative perturbation of 1e-3
(1e-3 absolute for a zero value). A real dependency moves y by ~1e-3 relative; the rounding noise of
a structurally independent value is ~1e-16 relative. ATOL covers values that are zero up to
rounding at rest: alpha_m is the residual of the cancellation Dm PL0 - ng g (about 10 N m at the
motor, so eps * 10 N m / Jm ~ 2e-12 rad/s^2), and tau carries M ng alpha_m.
"""

from __future__ import annotations

import math

import pytest

from hydro_pismc import model_description as mdx
from hydro_pismc.fmu import Fmu

ATOL = {"rad": 1e-12, "rad/s": 1e-12, "rad/s2": 1e-8, "Pa": 1e-6, "N.m": 1e-9}

# A point where no dependency is structurally zero: every joint loaded and off its axes, springs on,
# every valve open.
GENERIC = {
    "payload": 5.0,
    "theta0[1]": 0.3,
    "theta0[2]": -0.7,
    "theta0[3]": 0.9,
    "G": 0.1,
    "Gn": 0.001,
    "u[1]": 0.3,
    "u[2]": -0.2,
    "u[3]": 0.1,
}

# Joint limits of Table 1 (deg): a pose just inside them flips limit_excursion on a small nudge.
EDGE_DEG = {1: 160.0, 2: 45.0, 3: 225.0}

# Listed dependencies that can never have an effect on the initial value (reported to the team):
# pressure_saturated[i] needs sgn(xv) PL >= Ps, but exitInitializationMode refuses any start with
# |PL| >= Ps, so at initialization it is False for every parameter and input value.
STRUCTURALLY_CONSTANT = {"pressure_saturated[1]", "pressure_saturated[2]", "pressure_saturated[3]"}


@pytest.fixture(scope="module")
def md(plant_dir):
    return mdx.parse(plant_dir / "modelDescription.xml")


def knowns(md):
    """What an initial unknown may depend on: inputs and exact/approx parameters."""
    return [v for v in md.variables if v.causality == "input" or (v.causality == "parameter" and v.initial in (None, "exact", "approx"))]


def initial_values(plant_dir, md, values):
    with Fmu(plant_dir, logger=lambda *a: None) as plant:
        plant.initialize(values)
        names = [md.by_index(u.index).name for u in md.initial_unknowns]
        return dict(zip(names, plant.get(*names)))


def start_of(md, name, base):
    return base[name] if name in base else float(md.variable(name).start)


def perturbed(md, name, base, zero_step=1e-3):
    v = start_of(md, name, base)
    return {**base, name: v * (1 + 1e-3) if v != 0 else zero_step}


def changed(var: mdx.Variable, y0, y1) -> bool:
    if var.type == "Boolean":
        return bool(y0) != bool(y1)
    return abs(y1 - y0) > 1e-9 * max(abs(y0), abs(y1)) + ATOL.get(var.unit, 0.0)


def effects(plant_dir, md, base):
    """{known name: set of initial-unknown names it changes} at ``base``."""
    y0 = initial_values(plant_dir, md, base)
    out = {}
    for k in knowns(md):
        y1 = initial_values(plant_dir, md, perturbed(md, k.name, base))
        out[k.name] = {n for n in y0 if changed(md.variable(n), y0[n], y1[n])}
    return out


def test_initial_unknowns_are_the_outputs_and_the_state_derivatives(md):
    """FMI 2.0 §2.2.8: InitialUnknowns holds the outputs and the continuous states and state
    derivatives with initial calculated (here the states and two of the three derivatives are
    outputs; der(p_L) are locals), and nothing here is calculatedParameter."""
    outputs = {v.index for v in md.variables if v.causality == "output"}
    derivatives = {d.index for d in md.derivatives}
    states = {v.index for v in md.states()}
    assert {u.index for u in md.initial_unknowns} == outputs | derivatives | states
    assert {u.index for u in md.outputs} == outputs


def test_initial_unknown_dependencies_are_exact(plant_dir, md):
    eff = effects(plant_dir, md, GENERIC)
    problems = []
    for u in md.initial_unknowns:
        var = md.by_index(u.index)
        if var.type == "Boolean":
            continue  # discrete: checked at the limits below
        listed = {md.by_index(i).name for i in (u.dependencies or ())}
        actual = {k for k, hit in eff.items() if var.name in hit}
        if actual - listed:
            problems.append(f"{var.name}: depends on {sorted(actual - listed)} but the XML does not list them")
        if listed - actual:
            problems.append(f"{var.name}: lists {sorted(listed - actual)} but they have no effect at a generic point")
    assert not problems, "\n".join(problems)


def test_limit_excursion_depends_exactly_on_its_joint_angle(plant_dir, md):
    for i, edge in EDGE_DEG.items():
        var = md.variable(f"limit_excursion[{i}]")
        (u,) = [x for x in md.initial_unknowns if x.index == var.index]
        listed = {md.by_index(j).name for j in (u.dependencies or ())}
        base = {"theta0[1]": 0.0, "theta0[2]": 0.0, "theta0[3]": 0.0}
        base[f"theta0[{i}]"] = math.radians(edge - 0.01)
        y0 = initial_values(plant_dir, md, base)[var.name]
        assert y0 is False
        flips = set()
        for k in knowns(md):
            # (a cubic spring of 1e-3 N m/rad^3 cannot be held at 225 deg: nudge zeros less)
            nudged = perturbed(md, k.name, base, zero_step=1e-6)
            if k.name == f"theta0[{i}]":
                nudged[k.name] = math.radians(edge + 0.01)
            if initial_values(plant_dir, md, nudged)[var.name] != y0:
                flips.add(k.name)
        assert flips == listed, (var.name, flips, listed)


def test_structurally_constant_initial_unknowns(plant_dir, md):
    """pressure_saturated[i] is False at initialization whatever the knowns (see STRUCTURALLY_CONSTANT)."""
    for base in (GENERIC, {**GENERIC, "u[1]": 10.0, "u[2]": -10.0, "u[3]": 10.0, "payload": 9.0}):
        for k in [None, *knowns(md)]:
            values = base if k is None else perturbed(md, k.name, base)
            y = initial_values(plant_dir, md, values)
            assert not any(y[n] for n in STRUCTURALLY_CONSTANT), (k and k.name, y)


def test_unlisted_knowns_have_no_effect_at_the_default_point(plant_dir, md):
    """At the XML's defaults (arm upright, no load, springs off) many effects are structurally
    zero; an unlisted known must still have none."""
    eff = effects(plant_dir, md, {})
    problems = []
    for u in md.initial_unknowns:
        var = md.by_index(u.index)
        listed = {md.by_index(i).name for i in (u.dependencies or ())}
        extra = {k for k, hit in eff.items() if var.name in hit} - listed
        if extra:
            problems.append(f"{var.name}: depends on {sorted(extra)} (not listed)")
    assert not problems, "\n".join(problems)


def test_initial_unknowns_in_initialization_mode_match_the_initial_values(plant_dir, md):
    """FMI 2.0: the InitialUnknowns can be inquired in Initialization Mode, computed from the
    parameters and inputs set so far, and must equal what the FMU starts from."""
    names = [md.by_index(u.index).name for u in md.initial_unknowns]
    with Fmu(plant_dir, logger=lambda *a: None) as plant:
        plant.slave.setupExperiment(startTime=0.0)
        plant.set(GENERIC)
        plant.slave.enterInitializationMode()
        during = dict(zip(names, plant.get(*names)))
        plant.slave.exitInitializationMode()
        after = dict(zip(names, plant.get(*names)))
    differ = {n: (during[n], after[n]) for n in names if during[n] != after[n]}
    assert not differ, f"{len(differ)} initial unknowns differ (in init mode, after exit): {differ}"


def test_no_direct_feedthrough(plant_dir, md):
    names = [v.name for v in md.variables if v.causality == "output"]
    with Fmu(plant_dir, logger=lambda *a: None) as plant:
        plant.initialize({**GENERIC})
        for k in range(3):
            before = plant.get(*names)
            for u in ([10.0, -10.0, 10.0], [-10.0, 10.0, -10.0], [0.0, 0.0, 0.0], [1e-3, 5.0, -7.0]):
                plant.set({"u[1]": u[0], "u[2]": u[1], "u[3]": u[2]})
                assert plant.get(*names) == before, f"an output changed with u = {u} before the step"
            plant.set({"u[1]": 3.0, "u[2]": -3.0, "u[3]": 3.0})
            plant.step(1e-3, k * 1e-3)
            assert plant.get(*names) != before, "the step did not move the outputs"
