"""Logging through a custom fmi2CallbackLogger: categories, errors always, '%' passed safely."""

from __future__ import annotations

import math
import subprocess
import sys
import textwrap

import pytest
from conftest import LOADED, REPO, Messages
from fmpy.fmi1 import FMICallException

from hydro_pismc.fmu import Fmu, printf_without_arguments

OK, WARNING, ERROR = 0, 1, 3


def test_call_traces_follow_set_debug_logging(plant_dir):
    messages = Messages()
    with Fmu(plant_dir, logger=messages, logging_on=False) as plant:
        plant.initialize(LOADED)
        plant.step(1e-4)
        assert messages == [], "logging off: no messages at all"
        plant.set_debug_logging(True, ["logCalls"])
        plant.step(1e-4)
        plant.get("theta[1]")
        calls = messages.texts(category="logCalls")
        assert calls[:2] == ["fmi2DoStep", "fmi2GetReal"], calls
        assert all(s == OK for (_, s, _, _) in messages)
        assert all(name == "instance" for (name, _, _, _) in messages)
        plant.set_debug_logging(False, ["logCalls"])
        n = len(messages)
        for _ in range(5):
            plant.step(1e-4)
        plant.get("theta[1]")
        assert len(messages) == n, messages[n:]


def test_logging_on_at_instantiate_traces_everything(plant_dir):
    messages = Messages()
    with Fmu(plant_dir, logger=messages, logging_on=True) as plant:
        plant.initialize(LOADED)
        plant.step(1e-4)
    calls = messages.texts(category="logCalls")
    for f in ("fmi2SetupExperiment", "fmi2SetReal", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2DoStep"):
        assert f in calls, (f, calls)


@pytest.mark.parametrize(
    "switch",
    [
        lambda p: None,
        lambda p: p.set_debug_logging(False, []),
        lambda p: p.set_debug_logging(False, ["logStatusError"]),
        lambda p: p.set_debug_logging(False, ["logStatusError", "logCalls", "logEvents", "logStatusWarning"]),
    ],
    ids=["default", "all-off", "error-off", "each-off"],
)
def test_errors_always_arrive(plant_dir, switch):
    messages = Messages()
    with Fmu(plant_dir, logger=messages, logging_on=False) as plant:
        plant.initialize(LOADED)
        switch(plant)
        with pytest.raises(FMICallException):
            plant.set({"u[2]": math.nan})
    errors = [m for m in messages if m[1] == ERROR]
    assert len(errors) == 1, messages
    _, _, category, text = errors[0]
    assert category == "logStatusError"
    assert "u[2]" in text and "NaN" in text


def test_unknown_category_is_an_error(plant_dir):
    messages = Messages()
    with Fmu(plant_dir, logger=messages) as plant:
        with pytest.raises(FMICallException):
            plant.set_debug_logging(True, ["logNothing"])
        assert 'unknown log category "logNothing"' in messages.texts(status=ERROR)[-1]
        # Nothing was switched on by the refused call.
        plant.initialize(LOADED)
        plant.step(1e-4)
        assert messages.texts(category="logCalls") == []


def _limit_excursion_run(plant_dir, logging_on, categories=None):
    """Drive the waist at full command: it exceeds its 120 deg/s speed limit within 0.1 s."""
    messages = Messages()
    with Fmu(plant_dir, logger=messages, logging_on=logging_on) as plant:
        plant.initialize(LOADED)
        if categories is not None:
            plant.set_debug_logging(True, categories)
        plant.set({"u[1]": 10.0})
        flagged = False
        for k in range(2000):
            plant.step(1e-4, k * 1e-4)
            flagged = flagged or plant.get1("limit_excursion[1]")
        return messages, flagged


def test_warnings_follow_their_category(plant_dir):
    on, flagged = _limit_excursion_run(plant_dir, logging_on=True)
    assert flagged
    warnings = [m for m in on if m[1] == WARNING and m[2] == "logStatusWarning"]
    assert any("joint 1 left its Table 1 range" in m[3] for m in warnings), on
    off, flagged = _limit_excursion_run(plant_dir, logging_on=False)
    assert flagged, "the output reports the excursion whether or not it is logged"
    assert off == []
    only, _ = _limit_excursion_run(plant_dir, logging_on=False, categories=["logStatusWarning"])
    assert only and all(m[2] == "logStatusWarning" for m in only)


def test_percent_in_user_text_is_escaped_for_printf(plant_dir):
    """A '%' the user supplies reaches the C logger as '%%' (printf semantics, FMI 2.0 §2.1.5):
    the raw format string has every '%' doubled, and reading it as a printf format with no
    arguments gives the text back exactly."""
    evil = "100%s %n %d %%x"
    raw = Messages()
    with Fmu(plant_dir, logger=raw, format_messages=False) as plant:
        with pytest.raises(FMICallException):
            plant.set_debug_logging(True, [evil])
    (fmt,) = raw.texts(status=ERROR)
    assert fmt == 'fmi2SetDebugLogging: unknown log category "' + evil.replace("%", "%%") + '"'
    assert printf_without_arguments(fmt) == f'fmi2SetDebugLogging: unknown log category "{evil}"'


def test_percent_in_a_wrong_guid_is_escaped(plant_dir):
    evil = "{%s%s%s%n-guid}"
    messages = Messages()
    with pytest.raises(Exception, match="Failed to instantiate"):
        Fmu(plant_dir, guid=evil, logger=messages)
    (text,) = messages.texts(status=ERROR)
    assert evil in text, text


FMPY_PROXY = textwrap.dedent(
    """
    # fmpy's own native proxy (fmpy.logging.addLoggerProxy) formats the message with vsnprintf,
    # exactly as a C master would. It keeps one process-wide logger, hence its own process.
    import ctypes, sys
    sys.path.insert(0, {python!r})
    from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
    from fmpy.logging import addLoggerProxy
    from hydro_pismc import model_description as mdx
    md = mdx.parse({fmu!r} + "/modelDescription.xml")
    seen = []
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(lambda env, name, status, cat, msg: seen.append(msg.decode()))
    addLoggerProxy(ctypes.byref(cb))
    s = FMU2Slave(guid=md.guid, unzipDirectory={fmu!r}, modelIdentifier=md.model_identifier, instanceName="p%sx")
    s.instantiate(callbacks=cb)
    try:
        s.setDebugLogging(True, [{evil!r}])
    except Exception:
        pass
    s.freeInstance()
    print(seen[-1])
    """
)


def test_fmpy_native_logger_proxy_prints_percent_intact(plant_dir, tmp_path):
    evil = "100%s %n %d %%x"
    script = tmp_path / "proxy.py"
    script.write_text(FMPY_PROXY.format(python=str(REPO / "python"), fmu=str(plant_dir), evil=evil))
    proc = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == f'fmi2SetDebugLogging: unknown log category "{evil}"'


def test_messages_arrive_intact(plant_dir):
    """Non-ASCII and long user text survive unchanged (no truncation, no re-encoding)."""
    name = "θ-Gelenk ✓ " + "x" * 3000
    messages = Messages()
    with Fmu(plant_dir, logger=messages) as plant:
        with pytest.raises(FMICallException):
            plant.set_debug_logging(True, [name])
    (text,) = messages.texts(status=ERROR)
    assert text == f'fmi2SetDebugLogging: unknown log category "{name}"'


def test_instance_name_is_passed_to_the_logger(plant_dir):
    messages = Messages()
    with Fmu(plant_dir, logger=messages, instance_name="arm 50%") as plant:
        with pytest.raises(FMICallException):
            plant.set({"u[1]": math.inf})
    assert messages[-1][0] == "arm 50%"
