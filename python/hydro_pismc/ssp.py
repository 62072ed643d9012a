"""The closed loop as an SSP 1.0 archive (System Structure and Parameterization).

    PYTHONPATH=python .venv/bin/python -m hydro_pismc.ssp --out dist/HydraulicPismc.ssp [--payload 10]

``HydraulicPismc.ssp`` is a zip with

- ``SystemStructure.ssd``: one system, ``HydraulicPismc``, with two components, ``plant``
  (``resources/HydraulicManipulator.fmu``) and ``controller`` (``resources/PismcController.fmu``).
  Each component lists every input and output of its FMU as a connector (same name, kind =
  causality, type = the FMU's type), plus the parameters the parameter set binds. The connections
  join connectors by name: ``theta_m[i]``, ``omega_m[i]``, ``alpha_m[i]`` plant → controller and
  ``u[i]`` controller → plant. A parameter set binds ``payload`` on the plant (10 kg by default);
  ``--law`` other than the default (pismc_continuous) adds a binding of the controller's ``law``
  (an Enumeration: libcosim's SSP parser aborts on Enumerations, so the default archive has
  none). DefaultExperiment: 0 … 4 s.
- ``resources/``: the two packaged FMUs, byte for byte as in ``dist/``.

Note for SSP masters: the controller is sampled-data and should step before the plant
(Gauss–Seidel, MODEL.md §8); SSP 1.0 has no way to say so, and a Jacobi master (fmpy's SSP
simulation, libcosim) adds one sample of delay. The archive is deterministic (same inputs, same
bytes) like the FMUs.
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import zipfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

from . import model_description as mdx
from .cosim import LAWS
from .package import write_zip

REPO = Path(__file__).resolve().parents[2]
DIST = REPO / "dist"
JOINTS = (1, 2, 3)

# (from component, to component, connector names): the closed loop, by name.
CONNECTIONS = [("plant", "controller", [f"{b}[{i}]" for b in ("theta_m", "omega_m", "alpha_m") for i in JOINTS]),
               ("controller", "plant", [f"u[{i}]" for i in JOINTS])]
DEFAULT_LAW = "pismc_continuous"  # the controller FMU's start value of law
SSP_TYPE = {"Real": "Real", "Integer": "Integer", "Boolean": "Boolean", "String": "String",
            "Enumeration": "Enumeration"}


def _md_of(fmu: Path) -> mdx.ModelDescription:
    with zipfile.ZipFile(fmu) as zf:
        return mdx.parse(zf.read("modelDescription.xml"))


def enumerations(fmu: Path) -> tuple[dict[str, str], dict[str, list[tuple[str, int]]]]:
    """({variable name: declaredType} of the Enumeration variables, {type: [(item, value)]})."""
    from lxml import etree

    with zipfile.ZipFile(fmu) as zf:
        root = etree.fromstring(zf.read("modelDescription.xml"))
    declared = {sv.get("name"): sv.find("Enumeration").get("declaredType")
                for sv in root.iter("ScalarVariable") if sv.find("Enumeration") is not None}
    types = {st.get("name"): [(i.get("name"), int(i.get("value"))) for i in st.iter("Item")]
             for st in root.iter("SimpleType") if st.find("Enumeration") is not None}
    return declared, types


def _connector(v: mdx.Variable, declared: dict[str, str]) -> str:
    kind = v.causality  # input / output / parameter map one to one onto SSP connector kinds
    t = SSP_TYPE[v.type]
    inner = f"<ssc:{t} name={quoteattr(declared[v.name])}/>" if t == "Enumeration" else f"<ssc:{t}/>"
    desc = f" description={quoteattr(v.description)}" if v.description else ""
    return f"          <ssd:Connector name={quoteattr(v.name)} kind={quoteattr(kind)}{desc}>{inner}</ssd:Connector>"


def _parameter(v: mdx.Variable, value) -> str:
    if v.type == "Real":
        inner = f'<ssv:Real value="{float(value)!r}"/>'
    elif v.type == "Enumeration":
        inner = f"<ssv:Enumeration value={quoteattr(str(value))}/>"
    elif v.type == "Integer":
        inner = f'<ssv:Integer value="{int(value)}"/>'
    elif v.type == "Boolean":
        inner = f'<ssv:Boolean value="{"true" if value else "false"}"/>'
    else:
        inner = f"<ssv:String value={quoteattr(str(value))}/>"
    return f"                  <ssv:Parameter name={quoteattr(v.name)}>{inner}</ssv:Parameter>"


def _component(name: str, fmu_name: str, md: mdx.ModelDescription, params: dict, declared: dict) -> str:
    connectors = [_connector(v, declared) for v in md.variables if v.causality in ("input", "output")]
    connectors += [_connector(md.variable(p), declared) for p in params]
    out = [f'      <ssd:Component name="{name}" type="application/x-fmu-sharedlibrary" '
           f'source="resources/{fmu_name}">',
           "        <ssd:Connectors>", *connectors, "        </ssd:Connectors>"]
    if params:
        values = [_parameter(md.variable(p), v) for p, v in params.items()]
        label = ", ".join(f"{p} = {v}" for p, v in params.items())
        out += ["        <ssd:ParameterBindings>",
                "          <ssd:ParameterBinding>",
                "            <ssd:ParameterValues>",
                f'              <ssv:ParameterSet version="1.0" name={quoteattr(name + ": " + label)}>',
                "                <ssv:Parameters>", *values, "                </ssv:Parameters>",
                "              </ssv:ParameterSet>",
                "            </ssd:ParameterValues>",
                "          </ssd:ParameterBinding>",
                "        </ssd:ParameterBindings>"]
    out.append("      </ssd:Component>")
    return "\n".join(out)


def system_structure(plant: mdx.ModelDescription, ctrl: mdx.ModelDescription, payload: float, law: str,
                     plant_file: str, ctrl_file: str, declared: dict, enum_types: dict,
                     stop_time: float = 4.0) -> str:
    """The SystemStructure.ssd text."""
    for src, dst, names in CONNECTIONS:
        for n in names:
            a = (plant if src == "plant" else ctrl).variable(n)
            b = (plant if dst == "plant" else ctrl).variable(n)
            if (a.causality, b.causality) != ("output", "input") or a.type != b.type:
                raise ValueError(f"{src}.{n} ({a.causality} {a.type}) cannot feed {dst}.{n} ({b.causality} {b.type})")
    # The law is bound only when it is not the FMU's default: libcosim's SSP parser aborts on any
    # Enumeration ("Don't know how to handle Enumeration type"), so the default archive has none.
    ctrl_params = {} if law == DEFAULT_LAW else {"law": law}
    enums = ""
    if ctrl_params:
        law_type = declared["law"]
        items = "\n".join(f'      <ssc:Item name={quoteattr(n)} value="{v}"/>' for n, v in enum_types[law_type])
        enums = (f"\n  <ssd:Enumerations>\n    <ssc:Enumeration name={quoteattr(law_type)}>\n{items}\n"
                 "    </ssc:Enumeration>\n  </ssd:Enumerations>")
    connections = "\n".join(
        f'      <ssd:Connection startElement="{s}" startConnector="{n}" endElement="{d}" endConnector="{n}"/>'
        for s, d, names in CONNECTIONS for n in names
    )
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="HydraulicPismc"
  xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
  generationTool="hydro-pismc hydro_pismc.ssp">
  <ssd:System name="HydraulicPismc" description={quoteattr(
        "Hydraulic 3-DOF manipulator under PISMC: the controller samples the plant's motor state X and "
        "commands the servo valves u. Step the controller before the plant (Gauss-Seidel); a Jacobi "
        "master adds one sample of delay.")}>
    <ssd:Elements>
{_component("plant", plant_file, plant, {"payload": payload}, declared)}
{_component("controller", ctrl_file, ctrl, ctrl_params, declared)}
    </ssd:Elements>
    <ssd:Connections>
{connections}
    </ssd:Connections>
  </ssd:System>{enums}
  <ssd:DefaultExperiment startTime="0.0" stopTime="{stop_time!r}"/>
</ssd:SystemStructureDescription>
"""


def build(out: str | Path, plant_fmu: str | Path = DIST / "HydraulicManipulator.fmu",
          controller_fmu: str | Path = DIST / "PismcController.fmu", payload: float = 10.0,
          law: str = "pismc_continuous") -> Path:
    if law not in LAWS:
        raise ValueError(f"law must be one of {sorted(LAWS)}")
    plant_fmu, controller_fmu, out = Path(plant_fmu), Path(controller_fmu), Path(out)
    declared, enum_types = enumerations(controller_fmu)
    ssd = system_structure(_md_of(plant_fmu), _md_of(controller_fmu), payload, law,
                           plant_fmu.name, controller_fmu.name, declared, enum_types)
    out.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="hydro_pismc_ssp_") as tmp:
        stage = Path(tmp)
        (stage / "resources").mkdir()
        (stage / "SystemStructure.ssd").write_text(ssd, encoding="utf-8")
        shutil.copyfile(plant_fmu, stage / "resources" / plant_fmu.name)
        shutil.copyfile(controller_fmu, stage / "resources" / controller_fmu.name)
        write_zip(stage, out)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=DIST / "HydraulicPismc.ssp")
    ap.add_argument("--plant", type=Path, default=DIST / "HydraulicManipulator.fmu")
    ap.add_argument("--controller", type=Path, default=DIST / "PismcController.fmu")
    ap.add_argument("--payload", type=float, default=10.0)
    ap.add_argument("--law", choices=sorted(LAWS), default="pismc_continuous")
    args = ap.parse_args(argv)
    path = build(args.out, args.plant, args.controller, args.payload, args.law)
    print(f"[ssp] wrote {path} ({path.stat().st_size} bytes)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
