"""Refused calls: wrong order, unknown references, wrong types, non-finite inputs, out-of-range
parameters, wrong GUID, bad communication points. Each raises an fmpy error, logs why, changes
nothing, and the instance keeps stepping afterwards."""

from __future__ import annotations

import ctypes
import math
import subprocess
import sys
import textwrap

import pytest
from conftest import INPUTS, LOADED, OUTPUTS, REPO, bits, run_steps
from fmpy.fmi1 import FMICallException

from hydro_pismc.fmu import Fmu

ERROR = 3


def refused(messages, call, *, mentions: str | None = None):
    """``call()`` must raise fmpy's error and log (status Error) a message."""
    before = len(messages.texts(status=ERROR))
    with pytest.raises(FMICallException) as info:
        call()
    assert info.value.status == ERROR
    new = messages.texts(status=ERROR)[before:]
    assert new, "the refusal was not logged"
    if mentions is not None:
        assert any(mentions in t for t in new), (mentions, new)
    return new


def keeps_stepping(plant, twin, k0=0, n=50):
    """The refused calls changed nothing: ``plant`` continues exactly like ``twin``."""
    assert bits(plant.get(*OUTPUTS)) == bits(twin.get(*OUTPUTS))
    assert [bits(r) for r in run_steps(plant, k0, n)] == [bits(r) for r in run_steps(twin, k0, n)]


# -- call order -------------------------------------------------------------------------------


def test_do_step_before_initialization(make_plant):
    plant, messages = make_plant(initialize=False)
    refused(messages, lambda: plant.slave.doStep(0.0, 1e-4), mentions="illegal call sequence")
    plant.slave.setupExperiment(startTime=0.0)
    refused(messages, lambda: plant.slave.doStep(0.0, 1e-4), mentions="illegal call sequence")
    plant.slave.enterInitializationMode()
    refused(messages, lambda: plant.slave.doStep(0.0, 1e-4), mentions="illegal call sequence")
    plant.slave.exitInitializationMode()
    twin, _ = make_plant()
    keeps_stepping(plant, twin)


def test_get_before_initialization_mode_is_refused(make_plant):
    plant, messages = make_plant(initialize=False)
    refused(messages, lambda: plant.get("theta[1]"), mentions="illegal call sequence")


def test_setup_experiment_after_initialization(make_plant):
    plant, messages = make_plant(LOADED, stop_time=1.0)
    twin, _ = make_plant(LOADED, stop_time=1.0)
    refused(messages, lambda: plant.slave.setupExperiment(startTime=0.5), mentions="fmi2SetupExperiment")
    keeps_stepping(plant, twin)


def test_setup_experiment_in_initialization_mode(make_plant):
    plant, messages = make_plant(initialize=False)
    plant.slave.setupExperiment(startTime=0.0)
    plant.slave.enterInitializationMode()
    refused(messages, lambda: plant.slave.setupExperiment(startTime=1.0))
    plant.slave.exitInitializationMode()
    assert plant.slave.getRealStatus(2) == 0.0  # fmi2LastSuccessfulTime: the start time held


def test_exit_initialization_mode_twice(make_plant):
    plant, messages = make_plant(LOADED)
    twin, _ = make_plant(LOADED)
    refused(messages, plant.slave.exitInitializationMode, mentions="illegal call sequence")
    refused(messages, plant.slave.enterInitializationMode, mentions="illegal call sequence")
    keeps_stepping(plant, twin)


def test_exit_initialization_mode_without_enter(make_plant):
    plant, messages = make_plant(initialize=False)
    refused(messages, plant.slave.exitInitializationMode, mentions="illegal call sequence")


def test_calls_after_terminate(make_plant):
    plant, messages = make_plant(LOADED)
    run_steps(plant, 0, 10)
    before = plant.get(*OUTPUTS)
    plant.slave.terminate()
    refused(messages, lambda: plant.slave.doStep(plant.time, 1e-4), mentions="illegal call sequence")
    refused(messages, lambda: plant.set({"u[1]": 1.0}), mentions="illegal call sequence")
    refused(messages, plant.slave.terminate)
    assert bits(plant.get(*OUTPUTS)) == bits(before)  # get stays allowed
    # Reset brings it back to Instantiated, and a new run works.
    plant.slave.reset()
    plant.initialize(LOADED)
    twin, _ = make_plant(LOADED)
    keeps_stepping(plant, twin)


def test_fixed_parameter_after_initialization(make_plant):
    plant, messages = make_plant(LOADED)
    twin, _ = make_plant(LOADED)
    # (payload is tunable: a grasp mid-run; test_tunable.py covers it.)
    refused(messages, lambda: plant.set({"theta0[1]": 1.0}), mentions="theta0[1]")
    refused(messages, lambda: plant.set({"integrator.max_step": 1e-5}), mentions="integrator.max_step")
    assert plant.get1("theta0[1]") == 0.0
    keeps_stepping(plant, twin)


def test_outputs_cannot_be_set(make_plant):
    plant, messages = make_plant(LOADED)
    twin, _ = make_plant(LOADED)
    refused(messages, lambda: plant.set({"theta[2]": 0.0}), mentions="theta[2]")
    excursion = plant.vr("limit_excursion[1]")
    refused(messages, lambda: plant.slave.setBoolean([excursion], [True]), mentions="limit_excursion[1]")
    keeps_stepping(plant, twin)


def test_unsupported_functions_are_refused(make_plant):
    plant, messages = make_plant(LOADED)
    twin, _ = make_plant(LOADED)
    refused(messages, lambda: plant.slave.setRealInputDerivatives([1], [1], [0.0]), mentions="not supported")
    refused(messages, lambda: plant.slave.getRealOutputDerivatives([11], [1]), mentions="not supported")
    # Directional derivatives are provided, of outputs and state derivatives only.
    refused(messages, lambda: plant.slave.getDirectionalDerivative([100], [1], [1.0]), mentions="neither an output")
    refused(messages, lambda: plant.slave.getDirectionalDerivative([11], [100], [1.0]), mentions="neither an input")
    refused(messages, lambda: plant.slave.getDirectionalDerivative([11], [1], [math.nan]), mentions="not finite")
    refused(messages, plant.slave.cancelStep)
    keeps_stepping(plant, twin)


# -- value references and types -----------------------------------------------------------------


def test_unknown_value_references(make_plant):
    plant, messages = make_plant(LOADED)
    twin, _ = make_plant(LOADED)
    refused(messages, lambda: plant.slave.getReal([9999]), mentions="9999")
    refused(messages, lambda: plant.slave.setReal([9999], [1.0]), mentions="9999")
    refused(messages, lambda: plant.slave.getReal([11, 4242]), mentions="4242")
    # A call with one good and one unknown reference writes neither.
    refused(messages, lambda: plant.slave.setReal([1, 4242], [0.7, 1.0]), mentions="4242")
    assert plant.get1("u[1]") == 0.0
    refused(messages, lambda: plant.slave.getBoolean([77]), mentions="77")
    refused(messages, lambda: plant.slave.getString([1]))
    refused(messages, lambda: plant.slave.setString([1], ["x"]))
    keeps_stepping(plant, twin)


def test_wrong_variable_types(make_plant):
    plant, messages = make_plant(LOADED)
    twin, _ = make_plant(LOADED)
    # 11 is theta_m[1], a Real; no Boolean or Integer has it.
    refused(messages, lambda: plant.slave.getBoolean([11]), mentions="11")
    refused(messages, lambda: plant.slave.getInteger([11]), mentions="11")
    refused(messages, lambda: plant.slave.setInteger([1], [1]), mentions="1")  # u[1]
    refused(messages, lambda: plant.slave.setBoolean([100], [True]), mentions="100")  # payload
    assert plant.get1("u[1]") == 0.0
    keeps_stepping(plant, twin)


# -- values -------------------------------------------------------------------------------------


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
@pytest.mark.parametrize("name", INPUTS)
def test_non_finite_inputs(make_plant, name, bad):
    plant, messages = make_plant(LOADED)
    twin, _ = make_plant(LOADED)
    run_steps(plant, 0, 20)
    run_steps(twin, 0, 20)
    previous = plant.get1(name)
    refused(messages, lambda: plant.set({name: bad}), mentions=name)
    assert bits([plant.get1(name)]) == bits([previous])
    # Several values in one call: the good ones are not written either.
    refused(messages, lambda: plant.slave.setReal([1, 2, 3], [0.1, bad, 0.3] if name != "u[1]" else [bad, 0.2, 0.3]))
    assert bits(plant.get(*INPUTS)) == bits(twin.get(*INPUTS))
    keeps_stepping(plant, twin, k0=20)


OUT_OF_RANGE = [
    ("payload", -0.1),
    ("payload", -1e-12),
    ("payload", 10.000001),
    ("payload", 1e9),
    ("beta_e", 0.0),
    ("beta_e", -6.9e8),
    ("Vt", 0.0),
    ("Vt", -5e-5),
    ("Jm", 0.0),
    ("Jm", -1e-3),
    ("Dm", 0.0),
    ("Dm", -1.6e-6),
    ("Ps", 0.0),
    ("Ps", -21e6),
    ("ng", 0.0),
    ("integrator.max_step", 0.0),
    ("integrator.max_step", -1e-4),
    ("m2", -1.0),
    ("Kt", -1e-12),
    ("u_max", 0.0),
    ("payload", math.nan),
    ("Ps", math.inf),
    ("theta0[2]", math.nan),
]


@pytest.mark.parametrize("name,value", OUT_OF_RANGE)
def test_out_of_range_parameters(make_plant, name, value):
    plant, messages = make_plant(initialize=False)
    plant.slave.setupExperiment(startTime=0.0)
    refused(messages, lambda: plant.set({name: value}), mentions=name)
    plant.slave.enterInitializationMode()
    # Also refused in initialization mode, and the stored value is still the XML's start value.
    refused(messages, lambda: plant.set({name: value}), mentions=name)
    start = float(plant.variable(name).start)
    assert plant.get1(name) == start
    plant.slave.exitInitializationMode()
    twin, _ = make_plant()
    keeps_stepping(plant, twin)


@pytest.mark.parametrize("name,value", [("payload", 0.0), ("payload", 10.0), ("Kt", 0.0), ("G", 0.0), ("theta0[1]", -3.0)])
def test_boundary_values_are_accepted(make_plant, name, value):
    plant, _ = make_plant({name: value})
    assert plant.get1(name) == value
    plant.step(1e-4)


def test_initial_equilibrium_beyond_supply_pressure_is_refused(make_plant):
    """Holding 10 kg horizontally with Ps = 1 bar is impossible: exitInitializationMode fails."""
    plant, messages = make_plant(initialize=False)
    plant.slave.setupExperiment(startTime=0.0)
    plant.set({**LOADED, "Ps": 1e5})
    plant.slave.enterInitializationMode()
    refused(messages, plant.slave.exitInitializationMode, mentions="Ps")


# -- instantiate ----------------------------------------------------------------------------------


def test_wrong_guid_fails_to_instantiate(plant_dir):
    from conftest import Messages

    messages = Messages()
    with pytest.raises(Exception, match="Failed to instantiate"):
        Fmu(plant_dir, guid="{00000000-0000-0000-0000-000000000000}", logger=messages)
    assert any("GUID" in t for t in messages.texts(status=ERROR)), messages
    # The process is fine and a correct instance works.
    with Fmu(plant_dir) as ok:
        ok.initialize(LOADED)
        ok.step(1e-4)


def test_model_exchange_is_refused_by_the_controller_and_an_unknown_fmu_type_by_both(plant_dir):
    """fmuType = fmi2ModelExchange: NULL from the controller's fmi2Instantiate (Co-Simulation
    only; the plant offers both); any other fmuType: NULL from both."""
    from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

    from conftest import REPO

    for fmu, kind, says in [(REPO / "dist" / "PismcController.fmu", 0, b"Co-Simulation"),
                            (plant_dir, 7, b"neither"), (REPO / "dist" / "PismcController.fmu", 7, b"neither")]:
        with Fmu(fmu) as unit:
            seen = []
            cb = fmi2CallbackFunctions()
            cb.logger = fmi2CallbackLoggerTYPE(lambda env, name, status, cat, msg: seen.append(msg))
            c = unit.slave.fmi2Instantiate(b"me", kind, unit.md.guid.encode(), b"", ctypes.byref(cb), 0, 0)
            assert c is None
            assert any(says in m for m in seen), seen


# -- doStep arguments ---------------------------------------------------------------------------


@pytest.mark.parametrize("offset", [1e-4, -1e-4, 1e-6, 1.0])
def test_do_step_at_the_wrong_communication_point(make_plant, offset):
    plant, messages = make_plant(LOADED)
    twin, _ = make_plant(LOADED)
    run_steps(plant, 0, 10)
    run_steps(twin, 0, 10)
    refused(messages, lambda: plant.slave.doStep(plant.time + offset, 1e-4), mentions="currentCommunicationPoint")
    keeps_stepping(plant, twin, k0=10)


@pytest.mark.parametrize("h", [0.0, -1e-4, math.nan, math.inf])
def test_do_step_with_a_bad_step_size(make_plant, h):
    plant, messages = make_plant(LOADED)
    twin, _ = make_plant(LOADED)
    refused(messages, lambda: plant.slave.doStep(0.0, h), mentions="communicationStepSize")
    keeps_stepping(plant, twin)


def test_do_step_past_the_stop_time(make_plant):
    plant, messages = make_plant(LOADED, stop_time=0.01)
    for k in range(100):
        plant.step(1e-4, k * 1e-4)
    assert plant.time == pytest.approx(0.01)
    after = plant.get(*OUTPUTS)
    refused(messages, lambda: plant.slave.doStep(plant.time, 1e-4), mentions="stop time")
    assert bits(plant.get(*OUTPUTS)) == bits(after)
    # A step that would cross the stop time from before it is refused too.
    other, messages2 = make_plant(LOADED, stop_time=0.01)
    refused(messages2, lambda: other.slave.doStep(0.0, 0.02), mentions="stop time")
    other.step(0.01, 0.0)  # landing exactly on it is fine


# A spool gain so large that the valve flow of a 10 V command overflows: the right-hand side
# cannot be evaluated, so the step's computation fails (fmi2Error). (A sub-step too long for the
# stiff hydraulics, the old recipe, is now sub-stepped from the stiffness bound instead.)
OVERFLOWING = {**LOADED, "Kv": 1e300}


def test_a_failed_step_enters_the_error_state(make_plant):
    """A step whose right-hand side overflows fails with fmi2Error, and only inspection, reset,
    state restore and free remain."""
    plant, messages = make_plant(OVERFLOWING)
    state = plant.get_state()
    good = plant.get(*OUTPUTS)
    with pytest.raises(FMICallException):
        for k in range(200):
            plant.set({"u[1]": 10.0, "u[2]": 10.0, "u[3]": 10.0})
            plant.step(0.05, k * 0.05)
    assert any("fmi2DoStep" in t for t in messages.texts(status=ERROR))
    t_fail = plant.time
    refused(messages, lambda: plant.slave.doStep(t_fail, 0.05), mentions="illegal call sequence")
    refused(messages, lambda: plant.set({"u[1]": 0.0}), mentions="illegal call sequence")
    plant.get(*OUTPUTS)  # inspection stays allowed
    # Restoring an FMU state brings it back to a steppable instance.
    plant.set_state(state)
    assert bits(plant.get(*OUTPUTS)) == bits(good)
    plant.set({"u[1]": 0.0, "u[2]": 0.0, "u[3]": 0.0})
    plant.step(1e-4, 0.0)
    # So does fmi2Reset.
    plant.slave.reset()
    plant.initialize(LOADED)
    plant.step(1e-4)


def test_a_step_that_returns_ok_has_finite_outputs(make_plant):
    """Whatever happens numerically, a master that gets fmi2OK must not read NaN or Inf."""
    plant, _ = make_plant({**LOADED, "integrator.max_step": 0.05})
    for k in range(200):
        try:
            plant.step(0.05, k * 0.05)
        except FMICallException:
            break
        values = dict(zip(OUTPUTS, plant.get(*OUTPUTS)))
        bad = {n: v for n, v in values.items() if not math.isfinite(v)}
        assert not bad, f"doStep #{k} to t = {plant.time} returned fmi2OK with non-finite outputs {bad}"


# -- the interpreter survives raw abuse -----------------------------------------------------------

ABUSE = textwrap.dedent(
    """
    import ctypes, sys
    sys.path.insert(0, {python!r})
    from hydro_pismc.fmu import Fmu
    from fmpy.fmi1 import FMICallException
    plant = Fmu({fmu!r}, logger=lambda *a: None)
    dll = plant.slave.dll
    c = ctypes.c_void_p(plant.slave.component)
    NULL = None
    def status(f, *args):
        f.restype = ctypes.c_int
        return f(*args)
    results = []
    results.append(status(dll.fmi2GetReal, c, NULL, ctypes.c_size_t(1), NULL))
    results.append(status(dll.fmi2SetReal, c, NULL, ctypes.c_size_t(3), NULL))
    results.append(status(dll.fmi2DoStep, NULL, ctypes.c_double(0), ctypes.c_double(1e-4), 1))
    results.append(status(dll.fmi2SetDebugLogging, c, 1, ctypes.c_size_t(2), NULL))
    results.append(status(dll.fmi2GetFMUstate, c, NULL))
    results.append(status(dll.fmi2SetFMUstate, c, ctypes.c_void_p(0xdeadbeef)))
    results.append(status(dll.fmi2FreeFMUstate, c, NULL))
    results.append(status(dll.fmi2SerializedFMUstateSize, c, ctypes.c_void_p(0x1234), NULL))
    results.append(status(dll.fmi2DeSerializeFMUstate, c, NULL, ctypes.c_size_t(10), NULL))
    results.append(status(dll.fmi2GetRealStatus, c, 2, NULL))
    results.append(status(dll.fmi2GetReal, c, (ctypes.c_uint * 1)(11), ctypes.c_size_t(1 << 40), NULL))
    dll.fmi2FreeInstance(NULL)
    dll.fmi2Instantiate.restype = ctypes.c_void_p
    assert dll.fmi2Instantiate(b"x", 1, plant.md.guid.encode(), b"", NULL, 0, 0) is None
    assert all(r == 3 for r in results), results
    plant.initialize()
    plant.step(1e-4)
    plant.close()
    print("alive")
    """
)


def test_raw_abuse_does_not_crash_the_interpreter(plant_dir, tmp_path):
    script = tmp_path / "abuse.py"
    script.write_text(ABUSE.format(python=str(REPO / "python"), fmu=str(plant_dir)))
    proc = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip().endswith("alive")
