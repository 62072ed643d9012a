"""The plant integrator is never silently wrong (issue 12, items 4, 5 and 14), through the C ABI.

Scenario (the issue's): the FMU's defaults (payload 0, theta0 = 0), u = +10 V on every joint
reversing to -10 V every 50 ms, h = 1e-4 s, 0.2 s. For each parameter value below, set alone,
every doStep either returns fmi2OK with states within 1e-6 of a converged reference, or returns
fmi2Discard naming the cause with nothing published (the outputs stay those of the last accepted
step, which were accurate).

Accuracy measure (README, "Integration"): for each state x_i (theta_m, omega_m, p_L per joint),
max over the communication points of |x_i - x_ref,i| divided by max(max |x_ref,i| over the run,
nominal_i), nominal = 1/ng (1 rad, 1 rad/s at the link) for theta_m and omega_m, Ps for p_L; the
worst state counts.

Reference: the same FMU with fmi2SetupExperiment's tolerance 1e-9 and integrator.max_step 1e-6,
itself checked against tolerance 1e-10 / max_step 1e-7 (distance below 1e-7). Where the stiff
valve makes that reference too much work per call (the reference is then refused, correctly),
the first of tolerance 1e-8, 1e-7, 1e-7 in communication steps of 1e-6 s (the work bound then
allows 100 times finer sub-steps) and 1e-6 in steps of 1e-6 s that completes serves, and is
named in the output: for those the check is one of consistency (a tighter tolerance, or at
least another sub-step grid), not against an independent solution.

Before this work, the fixed-step RK4 returned fmi2OK for all of them with errors from 1e-4
(defaults) to 1e2 (Vt = 1e-7), and blew up through several fmi2OK steps for beta_e, Kt and Bm.
"""

from __future__ import annotations

import ctypes
import math
import sys
import time
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from conformance.capi import DISCARD, OK, WARNING, Library  # noqa: E402
from conformance.child import PLANT, require_fmus  # noqa: E402

H = 1e-4
STEPS = 2000
STATES = [f"{b}[{i}]" for b in ("theta_m", "omega_m", "p_L") for i in (1, 2, 3)]
TARGET = 1e-6

# The list: MODEL.md symbol -> XML name and value.
EXTREMES = [
    ("Vt", 1e-7),
    ("Ps", 1.0),
    ("rho", 1e-3),
    ("w", 1.0),
    ("Kv", 1e-2),
    ("G", 1e6),
    ("beta_e", 1e12),
    ("Kt", 1e-9),
    ("Bm", 100.0),
]


@pytest.fixture(scope="module")
def lib():
    require_fmus()
    return Library.open(PLANT)


def square(k: int) -> float:
    return 10.0 if (k * H + 1e-12) // 0.05 % 2 == 0 else -10.0


class Run:
    def __init__(self, rows, status, message, seconds):
        self.rows = np.array(rows)
        self.status = status
        self.message = message
        self.seconds = seconds

    @property
    def complete(self) -> bool:
        return self.status in (OK, WARNING)


def discards_logged(inst) -> None:
    """Declined steps are logged under logStatusDiscard (off by default; errors always are)."""
    cats = (ctypes.c_char_p * 1)(b"logStatusDiscard")
    inst.ok("fmi2SetDebugLogging", 1, 1, cats)


def run(lib, params: dict, tolerance: float | None = None, max_step: float | None = None, steps: int = STEPS, cut: int = 1) -> Run:
    """The scenario; with ``cut`` > 1 each communication step is taken as ``cut`` doSteps with the
    same input (the per-call work bound then allows ``cut`` times finer sub-steps)."""
    inst = lib.instantiate("accuracy")
    discards_logged(inst)
    inst.ok("fmi2SetupExperiment", 0 if tolerance is None else 1, tolerance or 0.0, 0.0, 0, 0.0)
    values = dict(params)
    if max_step is not None:
        values["integrator.max_step"] = max_step
    if values:
        assert inst.set_reals(values) == OK
    inst.ok("fmi2EnterInitializationMode")
    inst.ok("fmi2ExitInitializationMode")
    rows = [inst.get_reals(STATES)[1]]
    status, message = OK, ""
    started = time.perf_counter()
    for k in range(steps):
        inst.set_reals({"u[1]": square(k), "u[2]": square(k), "u[3]": square(k)})
        for j in range(cut):
            before = inst.get_reals(STATES)[1]
            status = inst.call("fmi2DoStep", (k + j / cut) * H, H / cut, 1)
            # fmi2Warning is a completed step with a caveat (a joint left its Table 1 range).
            if status not in (OK, WARNING):
                message = inst.log[-1].text if inst.log else ""
                # Nothing was published: the outputs are the last accepted step's, bit for bit.
                assert inst.get_reals(STATES)[1] == before
                break
        if status not in (OK, WARNING):
            break
        rows.append(inst.get_reals(STATES)[1])
    seconds = time.perf_counter() - started
    inst.free()
    return Run(rows, status, message, seconds)


def nominal(params: dict) -> np.ndarray:
    ng = params.get("ng", 0.1)
    ps = params.get("Ps", 21e6)
    return np.array([1 / ng] * 6 + [ps] * 3)


def deviation(a: np.ndarray, ref: np.ndarray, params: dict) -> float:
    """The measure of the module doc on the common prefix of two runs."""
    n = min(len(a), len(ref))
    scale = np.maximum(np.abs(ref).max(axis=0), nominal(params))
    return float((np.abs(a[:n] - ref[:n]).max(axis=0) / scale).max())


def reference(lib, params: dict) -> tuple[Run, str]:
    ref = run(lib, params, tolerance=1e-9, max_step=1e-6)
    if ref.complete:
        check = run(lib, params, tolerance=1e-10, max_step=1e-7)
        if check.complete:
            d = deviation(ref.rows, check.rows, params)
            assert d <= 1e-7, f"the reference is not converged: {d:.2e} from a tighter one"
            return ref, f"tolerance 1e-9 (checked: {d:.1e} from 1e-10)"
    for tol, max_step, cut in ((1e-8, None, 1), (1e-7, None, 1), (1e-7, None, 100), (1e-6, 7e-6, 1), (1e-6, 3e-6, 1)):
        ref = run(lib, params, tolerance=tol, max_step=max_step, cut=cut)
        if ref.complete:
            grid = f", max_step {max_step:g} s" if max_step else ""
            return ref, f"tolerance {tol:g}{grid}, h = {H / cut:g} s (the tightest that completes)"
    return ref, "none completes"


@pytest.mark.parametrize("name, value", [("defaults", None)] + EXTREMES, ids=lambda v: str(v))
def test_every_step_is_accurate_or_refused_naming_the_cause(lib, name, value):
    params = {} if value is None else {name: value}
    got = run(lib, params)
    ref, how = reference(lib, params)
    n_ok = len(got.rows) - 1
    if got.complete:
        assert ref.complete, f"{name}: the default run completed but no reference did ({ref.message})"
        d = deviation(got.rows, ref.rows, params)
        print(f"{name} = {value}: fmi2OK x {n_ok}, deviation {d:.2e} vs the FMU at {how}; {got.seconds:.2f} s")
        assert d <= TARGET
    else:
        assert got.status == DISCARD, (got.status, got.message)
        assert "too stiff" in got.message and "dominated by" in got.message, got.message
        assert "per-call work bound" in got.message
        # The steps accepted before the refusal were accurate, where a reference exists.
        d = deviation(got.rows, ref.rows, params) if len(ref.rows) > 1 and n_ok > 0 else float("nan")
        print(f"{name} = {value}: fmi2Discard after {n_ok} fmi2OK steps (deviation {d:.2e} vs the FMU at {how}): {got.message}")
        if not math.isnan(d):
            assert d <= TARGET


def test_the_tolerance_of_setup_experiment_is_honoured(lib):
    """Item 5: the error against the converged reference stays below each tolerance (the README
    table is this test's output)."""
    params = {}
    ref, how = reference(lib, params)
    assert ref.complete
    print(f"reference: {how}")
    errors = {}
    for tol in (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10):
        got = run(lib, params, tolerance=tol)
        assert got.complete, got.message
        errors[tol] = deviation(got.rows, ref.rows, params)
        print(f"tolerance {tol:.0e}: error {errors[tol]:.2e} ({got.seconds:.3f} s for {STEPS} steps)")
        # Down to 1e-9 the reference (3e-13 from a tighter one) is far more accurate than tol.
        assert errors[tol] <= tol
    default = run(lib, params)
    assert np.array_equal(default.rows, run(lib, params, tolerance=1e-6).rows), "no tolerance = 1e-6"


def test_a_step_beyond_the_work_bound_is_discarded_at_once(lib):
    """Item 14: a step that would take more sub-steps than the per-call bound is declined before
    any work (the old check allowed 1e8 sub-steps, about 40 s, in one call)."""
    inst = lib.instantiate("bound")
    discards_logged(inst)
    inst.initialize({"integrator.max_step": 1e-9})
    before = inst.get_reals(STATES)[1]
    started = time.perf_counter()
    status = inst.call("fmi2DoStep", 0.0, 0.1, 1)  # 1e8 sub-steps of 1e-9 s
    elapsed = time.perf_counter() - started
    assert status == DISCARD
    assert "per-call work bound" in inst.log[-1].text, inst.log[-1].text
    assert inst.get_reals(STATES)[1] == before
    print(f"declined in {elapsed * 1e3:.2f} ms: {inst.log[-1].text}")
    inst.free()
