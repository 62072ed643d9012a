"""Value references are unique across all types in each FMU (issue 15), in the ranges the README
gives: Real 1-299, Integer (and Enumeration) 301-399, Boolean 401-499. FMI 2.0 allows a Real and
a Boolean to share a number; a tool that keys variables by number alone would then mix them up."""

from __future__ import annotations

import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
XMLS = sorted((REPO / "modelDescription").glob("*.xml"))
RANGES = {"Real": range(1, 300), "Integer": range(301, 400), "Enumeration": range(301, 400), "Boolean": range(401, 500)}


def _variables(root: ET.Element) -> list[tuple[str, str, int]]:
    out = []
    for v in root.iter("ScalarVariable"):
        (kind,) = [c.tag for c in v if c.tag in ("Real", "Integer", "Enumeration", "Boolean", "String")]
        out.append((v.get("name"), kind, int(v.get("valueReference"))))
    return out


def _check(variables: list[tuple[str, str, int]]) -> None:
    seen: dict[int, str] = {}
    for name, kind, vr in variables:
        assert vr not in seen, f"{name} and {seen[vr]} share valueReference {vr}"
        seen[vr] = name
        assert vr in RANGES[kind], f"{name}: {kind} valueReference {vr} outside {RANGES[kind]}"


def test_there_are_model_descriptions():
    assert len(XMLS) == 4


@pytest.mark.parametrize("xml", XMLS, ids=lambda p: p.stem)
def test_committed_description(xml):
    _check(_variables(ET.parse(xml).getroot()))


@pytest.mark.parametrize("xml", XMLS, ids=lambda p: p.stem)
def test_packaged_description(xml):
    fmu = REPO / "dist" / f"{xml.stem}.fmu"
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    _check(_variables(root))
    assert _variables(root) == _variables(ET.parse(xml).getroot())


def test_the_check_finds_a_shared_number():
    with pytest.raises(AssertionError, match="share valueReference 1"):
        _check([("u[1]", "Real", 1), ("flag", "Boolean", 1)])
    with pytest.raises(AssertionError, match="outside"):
        _check([("flag", "Boolean", 7)])


def test_the_python_law_table_is_the_declared_one():
    """``law`` is declared once, with its items (src/fmus/pismc_controller/interface.rs); the XML
    lists them in the variable's description, its min/max are their range, and the Python
    library's ``LAWS`` (names for ``Scenario.law``) must say the same."""
    import re

    from hydro_pismc.cosim import LAWS

    for xml in ("PismcController.xml", "PassThroughController.xml"):
        root = ET.parse(REPO / "modelDescription" / xml).getroot()
        (law,) = [v for v in root.iter("ScalarVariable") if v.get("name") == "law"]
        items = {name: int(value) for value, name in re.findall(r"(\d+) = (\w+) \(", law.get("description"))}
        assert items == LAWS, xml
        integer = law.find("Integer")
        assert (int(integer.get("min")), int(integer.get("max"))) == (min(LAWS.values()), max(LAWS.values()))
