"""The standard's rules that issue 12 (items 6–9, 12) found bent, through the C API with ctypes:
status codes for kinds the slave cannot answer, '#' in logged text, white-space instance names,
communication points at a Unix-epoch start time, counts beyond 2^20, deserializing into an
unknown FMU state, and the initialization-mode preview kept until something changes."""

from __future__ import annotations

import ctypes
import sys
from ctypes import c_double, c_int, c_void_p
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from conformance.capi import (  # noqa: E402
    DISCARD,
    DO_STEP_STATUS,
    ERROR,
    LAST_SUCCESSFUL_TIME,
    OK,
    PENDING_STATUS,
    TERMINATED,
    WARNING,
    Library,
    doubles,
    uints,
)
from conformance.child import CONTROLLER, FMUS, PLANT, require_fmus  # noqa: E402

KINDS = (DO_STEP_STATUS, PENDING_STATUS, LAST_SUCCESSFUL_TIME, TERMINATED, 4)  # 4: not a kind at all


@pytest.fixture(scope="module", params=FMUS, ids=lambda p: p.stem)
def lib(request) -> Library:
    require_fmus()
    return Library.open(request.param)


def test_status_kinds_the_slave_cannot_answer_are_discarded(lib):
    """§2.1.3: fmi2Discard for a status kind the function cannot answer; only
    (GetRealStatus, fmi2LastSuccessfulTime) and (GetBooleanStatus, fmi2Terminated) answer."""
    inst = lib.instantiate("status")
    inst.initialize()
    inst.ok("fmi2DoStep", 0.0, 1e-3, 1)
    answerable = {("fmi2GetRealStatus", LAST_SUCCESSFUL_TIME), ("fmi2GetBooleanStatus", TERMINATED)}
    out = {"fmi2GetStatus": c_int(), "fmi2GetRealStatus": c_double(), "fmi2GetIntegerStatus": c_int(),
           "fmi2GetBooleanStatus": c_int(), "fmi2GetStringStatus": ctypes.c_char_p()}
    seen = {}
    for function, value in out.items():
        for kind in KINDS:
            seen[(function, kind)] = inst.call(function, kind, ctypes.byref(value))
    for (function, kind), status in seen.items():
        want = OK if (function, kind) in answerable else DISCARD
        assert status == want, (function, kind, status)
    inst.call("fmi2GetRealStatus", LAST_SUCCESSFUL_TIME, ctypes.byref(out["fmi2GetRealStatus"]))
    assert out["fmi2GetRealStatus"].value == pytest.approx(1e-3, abs=0)
    inst.free()


def test_a_declined_step_is_a_discard_and_the_master_can_recover():
    """A step the plant declines for its own reasons (too much work for one call) returns
    fmi2Discard before anything changes; the instance is in stepFailed (fmi2DoStep refused,
    fmi2Terminate allowed), and restoring an FMU state resumes the run."""
    require_fmus()
    lib = Library.open(PLANT)
    inst = lib.instantiate("discard", logging_on=True)
    inst.initialize()
    inst.ok("fmi2DoStep", 0.0, 1e-3, 1)
    saved = inst.get_state()
    _, before = inst.get_reals(["theta_m[1]", "p_L[1]"])
    status = inst.call("fmi2DoStep", 1e-3, 1e6, 1)  # 10^10 sub-steps of the default max_step
    assert status == DISCARD
    assert any(r.status == DISCARD and r.category == "logStatusDiscard" for r in inst.log)
    t = c_double()
    assert inst.call("fmi2GetRealStatus", LAST_SUCCESSFUL_TIME, ctypes.byref(t)) == OK
    assert t.value == 1e-3
    assert inst.get_reals(["theta_m[1]", "p_L[1]"])[1] == before  # nothing changed
    assert inst.call("fmi2DoStep", 1e-3, 1e-3, 1) == ERROR  # stepFailed: no further step
    inst.ok("fmi2SetFMUstate", c_void_p(saved))
    inst.ok("fmi2DoStep", 1e-3, 1e-3, 1)
    inst.ok("fmi2Terminate")
    inst.free()


def test_a_result_with_a_caveat_is_a_warning():
    """A step after which a joint leaves its Table 1 range succeeds with fmi2Warning (the
    standard's 'not quite right, but the computation can continue'), the others with fmi2OK."""
    require_fmus()
    lib = Library.open(PLANT)
    inst = lib.instantiate("warning", logging_on=True)
    inst.initialize()
    statuses = []
    t = 0.0
    for _ in range(400):
        inst.set_reals({"u[1]": 10.0, "u[2]": 10.0, "u[3]": 10.0})
        statuses.append(inst.call("fmi2DoStep", t, 1e-3, 1))
        t += 1e-3
    assert set(statuses) <= {OK, WARNING}
    warnings = [r for r in inst.log if r.status == WARNING]
    assert warnings and statuses.count(WARNING) >= 1
    assert statuses.count(OK) > statuses.count(WARNING)
    inst.free()


def test_hash_in_caller_text_is_escaped_and_blank_names_are_refused():
    """§2.1.5: '#' starts a variable reference in a message, so text from the caller is logged
    with '#' doubled; an instance name of white space only is refused."""
    require_fmus()
    lib = Library.open(CONTROLLER)
    bad = lib.instantiate("guid-check", guid="{not#the#guid}")
    assert not bad.handle
    text = " ".join(r.text for r in bad.log)
    assert "{not##the##guid}" in text and "{not#the" not in text
    cats = (ctypes.c_char_p * 1)(b"no#such#category")
    inst = lib.instantiate("cats")
    assert inst.call("fmi2SetDebugLogging", 1, 1, cats) == ERROR
    assert "no##such##category" in inst.log[-1].text
    inst.free()
    for name in (" ", "\t\n ", "   "):
        blank = lib.instantiate(name)
        assert not blank.handle, repr(name)
        assert any("white space" in r.text for r in blank.log)


@pytest.mark.parametrize("start", [0.0, 1.7e9])
def test_communication_points_are_checked_to_the_step_not_to_t(lib, start):
    """At a Unix-epoch start time, a repeated, a skipped or a 1 s-off communication point is
    refused as it is at t = 0; the master's own sums and products of h are accepted."""
    h = 1e-3
    inst = lib.instantiate("epoch")
    inst.initialize(start=start)
    t = start
    for k in range(1, 6):
        inst.ok("fmi2DoStep", t, h, 1)
        t = start + k * h  # a master that multiplies (differs from the sum by an ulp or two)
    for wrong in (t - h, t + h, t + 1.0, t - 1.0):
        assert inst.call("fmi2DoStep", wrong, h, 1) == ERROR, wrong
    inst.ok("fmi2DoStep", t, h, 1)
    inst.free()


def test_counts_beyond_two_to_the_twenty_work(lib):
    """The standard sets no limit on nvr: a get and a set of 2^20 + 3 values work."""
    n = (1 << 20) + 3
    out_vr = lib.variables("Real", "output")[0].value_reference
    in_var = lib.variables("Real", "input")[0]
    inst = lib.instantiate("big")
    inst.initialize()
    vrs = (ctypes.c_uint * n)(*([out_vr] * n))
    out = (ctypes.c_double * n)()
    assert inst.call("fmi2GetReal", vrs, n, out) == OK
    single = inst.get_reals([lib.variables("Real", "output")[0].name])[1][0]
    assert out[0] == out[n - 1] == single
    in_vrs = (ctypes.c_uint * n)(*([in_var.value_reference] * n))
    values = (ctypes.c_double * n)(*([0.0] * (n - 1) + [0.5]))
    assert inst.call("fmi2SetReal", in_vrs, n, values) == OK
    assert inst.get_reals([in_var.name])[1] == [0.5]  # the last of repeated references wins
    booleans = lib.variables("Boolean")
    if booleans:
        bvrs = (ctypes.c_uint * n)(*([booleans[0].value_reference] * n))
        bout = (ctypes.c_int * n)()
        assert inst.call("fmi2GetBoolean", bvrs, n, bout) == OK
    inst.free()


def test_deserialize_into_an_unknown_state_is_refused_and_leaves_it(lib):
    """A non-NULL *FMUstate names a state of this instance to overwrite (as fmi2GetFMUstate reads
    it); one the instance does not own is refused, and the pointer is left as it was."""
    inst = lib.instantiate("deser")
    inst.initialize()
    blob = inst.serialize()
    other = lib.instantiate("other")
    foreign = other.get_state()
    for unknown in (foreign, 12345):
        s = c_void_p(unknown)
        buf = ctypes.create_string_buffer(blob, len(blob))
        assert inst.call("fmi2DeSerializeFMUstate", buf, len(blob), ctypes.byref(s)) == ERROR
        assert s.value == unknown
        assert "not created by this instance" in inst.log[-1].text
    mine = inst.get_state()
    s = c_void_p(mine)
    buf = ctypes.create_string_buffer(blob, len(blob))
    assert inst.call("fmi2DeSerializeFMUstate", buf, len(blob), ctypes.byref(s)) == OK
    assert s.value == mine  # overwritten in place
    inst.ok("fmi2SetFMUstate", s)
    inst.free()
    other.free()


def test_the_initialization_preview_follows_every_change():
    """In initialization mode fmi2GetReal answers from a preview computed once and dropped by
    every change (a set, a new start time): each answer equals what exitInitializationMode then
    publishes."""
    require_fmus()
    lib = Library.open(PLANT)
    inst = lib.instantiate("preview")
    inst.ok("fmi2SetupExperiment", 0, 0.0, 0.0, 0, 0.0)
    inst.ok("fmi2EnterInitializationMode")
    first = inst.get_reals(["theta[2]", "p_L[2]"])[1]
    assert inst.get_reals(["theta[2]", "p_L[2]"])[1] == first
    inst.set_reals({"theta0[2]": 0.3})
    second = inst.get_reals(["theta[2]", "p_L[2]"])[1]
    assert second != first and second[0] == pytest.approx(0.3, abs=1e-12)
    inst.set_reals({"payload": 10.0})
    third = inst.get_reals(["theta[2]", "p_L[2]"])[1]
    assert third[0] == second[0] and third[1] != second[1]
    inst.ok("fmi2ExitInitializationMode")
    assert inst.get_reals(["theta[2]", "p_L[2]"])[1] == third
    inst.free()
