"""The SSP archive of the closed loop (hydro_pismc.apps.ssp, issue 5): fmpy's SSP reader parses it (and
validates it against the SSP 1.0 schema), every connector and connection matches the FMUs'
variables, and two SSP tools run it: fmpy's SSP simulation and libcosim."""

from __future__ import annotations

import zipfile

import numpy as np
import pytest
from conftest import REPO
from lxml import etree

from hydro_pismc import model_description as mdx
from hydro_pismc.apps import ssp
from hydro_pismc.cosim import Scenario, metrics, run
from test_closed_loop import fmus  # noqa: F401  (fixture)

NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}


@pytest.fixture(scope="module")
def archive(fmus, tmp_path_factory):
    plant, ctrl = fmus
    return ssp.build(tmp_path_factory.mktemp("ssp") / "HydraulicPismc.ssp", plant, ctrl, payload=10.0)


def test_fmpy_reads_it_and_it_matches_the_fmus(archive, fmus):
    from fmpy.ssp.ssd import read_ssd

    ssd = read_ssd(str(archive))  # validates against SystemStructureDescription.xsd
    assert ssd.name == "HydraulicPismc"
    comps = {c.name: c for c in ssd.system.elements}
    assert set(comps) == {"plant", "controller"}
    with zipfile.ZipFile(archive) as zf:
        names = sorted(zf.namelist())
        assert names == ["SystemStructure.ssd", "resources/HydraulicManipulator.fmu", "resources/PismcController.fmu"]
        root = etree.fromstring(zf.read("SystemStructure.ssd"))
        mds = {}
        for name, fmu in zip(("plant", "controller"), fmus):
            src = comps[name].source
            assert zf.read(src) == fmu.read_bytes()  # the packaged FMU, byte for byte
            with zipfile.ZipFile(zf.open(src)) as inner:
                mds[name] = mdx.parse(inner.read("modelDescription.xml"))
    # Every connector is a variable of its FMU with the same kind (causality) and type; every output
    # and every connected input of each FMU is a connector, no unconnected input is (fmpy 0.3.32's
    # SSP simulation would feed it from another connection's source).
    for name, md in mds.items():
        el = root.find(f"ssd:System/ssd:Elements/ssd:Component[@name='{name}']", NS)
        connectors = el.findall("ssd:Connectors/ssd:Connector", NS)
        assert [c.name for c in comps[name].connectors] == [c.get("name") for c in connectors]
        seen = set()
        for c in connectors:
            v = md.variable(c.get("name"))
            assert c.get("kind") == v.causality, c.get("name")
            (t,) = list(c)
            assert etree.QName(t).localname == v.type, c.get("name")
            seen.add(v.name)
        fed = {c.endConnector for c in ssd.system.connections if c.endElement == name}
        assert {v.name for v in md.variables if v.causality == "output"} | fed <= seen
        assert not {v.name for v in md.variables if v.causality == "input"} - fed & seen
    # Connections: by name, output -> input of the same type, exactly the loop.
    got = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    want = {("plant", f"{b}[{i}]", "controller", f"{b}[{i}]") for b in ("theta_m", "omega_m", "alpha_m") for i in (1, 2, 3)}
    want |= {("controller", f"u[{i}]", "plant", f"u[{i}]") for i in (1, 2, 3)}
    assert got == want
    for se, sc, ee, ec in got:
        a, b = mds[se].variable(sc), mds[ee].variable(ec)
        assert (a.causality, b.causality) == ("output", "input") and a.type == b.type == "Real"
    # The parameter set: payload 10 kg on the plant.
    (binding,) = comps["plant"].parameterBindings
    ((p,),) = [ps.parameters for ps in binding.parameterValues]
    assert (p.name, p.type, float(p.value)) == ("payload", "Real", 10.0)
    assert mds["plant"].variable("payload").causality == "parameter"


def test_the_controller_binding_sets_law_as_an_integer(fmus, tmp_path):
    from fmpy.ssp.ssd import read_ssd

    path = ssp.build(tmp_path / "ijc.ssp", *fmus, payload=0.0, law="ijc", compensate_delay=True)
    ssd = read_ssd(str(path))
    ctrl = next(c for c in ssd.system.elements if c.name == "controller")
    (params,) = [ps.parameters for b in ctrl.parameterBindings for ps in b.parameterValues]
    assert [(p.name, p.type, p.value) for p in params] == [("law", "Integer", "3"), ("compensate_delay", "Boolean", "true")]
    # No Enumeration anywhere: libcosim's SSP parser aborts on them.
    with zipfile.ZipFile(path) as zf:
        assert b"Enumeration" not in zf.read("SystemStructure.ssd")


def test_archive_is_deterministic(fmus, archive, tmp_path):
    again = ssp.build(tmp_path / "again.ssp", *fmus, payload=10.0)
    assert again.read_bytes() == archive.read_bytes()


def test_fmpy_simulates_it(archive):
    from fmpy.ssp.simulation import simulate_ssp

    r = simulate_ssp(str(archive), stop_time=0.05, step_size=1e-4)
    assert len(r) == 500 and "controller.e[2]" in r.dtype.names
    assert np.all(np.isfinite(r["controller.u[1]"]))


def _libcosim_max_error(archive, steps):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(str(archive), step_size=100_000)
    idx = {s.name.decode(): s.index for s in ex.slave_infos()}
    cv = {v.name.decode(): v.reference for v in ex.slave_variables(idx["controller"])}
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    e_vr = [cv[f"e[{j}]"] for j in (1, 2, 3)]
    worst = np.zeros(3)
    for _ in range(steps):
        assert ex.step(1)
        worst = np.maximum(worst, np.degrees(np.abs(obs.last_real_values(idx["controller"], e_vr))))
    return worst


def test_the_archive_sets_the_law_in_libcosim_and_fmpy(fmus, tmp_path):
    """law = 3 (IJC) from the archive's binding: both tools run IJC, whose gravity sag at 10 kg is
    degrees where PISMC's error is a fraction of one (MODEL.md §8), and agree with this project's
    Jacobi master running IJC."""
    from fmpy.ssp.simulation import simulate_ssp

    path = ssp.build(tmp_path / "ijc.ssp", *fmus, payload=10.0, law="ijc")
    own = np.array(metrics(run(*fmus, Scenario(law="ijc", payload=10.0, t_end=1.0, master="jacobi")))["max_error_deg"])
    assert np.all(own[1:] > 2.0), own  # IJC, not PISMC (0.19 / 0.35 deg)
    worst = _libcosim_max_error(path, 10_000)
    print(f"IJC from SSP, 1 s: libcosim {worst}, own Jacobi {own}")
    assert worst == pytest.approx(own, rel=0.05)
    r = simulate_ssp(str(path), stop_time=1.0, step_size=1e-4, parameter_set=ssp.fmpy_parameter_set(path))
    fmpy_worst = np.degrees(np.abs(np.column_stack([r[f"controller.e[{j}]"] for j in (1, 2, 3)]))).max(axis=0)
    print(f"IJC from SSP, 1 s: fmpy {fmpy_worst}")
    assert fmpy_worst == pytest.approx(own, rel=0.05)


def test_libcosim_runs_it(archive, fmus):
    """libcosim opens the .ssp itself, applies the payload binding and runs 2 s (Jacobi)."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(str(archive), step_size=100_000)
    idx = {s.name.decode(): s.index for s in ex.slave_infos()}
    assert set(idx) == {"plant", "controller"}
    pv = {v.name.decode(): v.reference for v in ex.slave_variables(idx["plant"])}
    cv = {v.name.decode(): v.reference for v in ex.slave_variables(idx["controller"])}
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    e_vr = [cv[f"e[{j}]"] for j in (1, 2, 3)]
    worst = np.zeros(3)
    for _ in range(20_000):
        assert ex.step(1)
        worst = np.maximum(worst, np.degrees(np.abs(obs.last_real_values(idx["controller"], e_vr))))
    assert obs.last_real_values(idx["plant"], [pv["payload"]]) == [10.0]
    own = metrics(run(*fmus, Scenario(payload=10.0, t_end=2.0, master="jacobi")))["max_error_deg"]
    print(f"libcosim from SSP: max |e| = {worst}, own Jacobi master {own}")
    assert worst == pytest.approx(own, rel=0.1)
