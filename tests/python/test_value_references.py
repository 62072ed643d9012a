"""Value references are unique across all types in each FMU (issue 15), in the ranges the README
gives: Real 1-299, Integer (and Enumeration) 301-399, Boolean 401-499. FMI 2.0 allows a Real and
a Boolean to share a number; a tool that keys variables by number alone would then mix them up."""

from __future__ import annotations

import zipfile
from pathlib import Path

import pytest

from hydro_pismc.model_description import ModelDescription, parse

REPO = Path(__file__).resolve().parents[2]
XMLS = sorted((REPO / "modelDescription").glob("*.xml"))
RANGES = {"Real": range(1, 300), "Integer": range(301, 400), "Enumeration": range(301, 400), "Boolean": range(401, 500)}


def _variables(md: ModelDescription) -> list[tuple[str, str, int]]:
    return [(v.name, v.type, v.value_reference) for v in md.variables]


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
    _check(_variables(parse(xml)))


@pytest.mark.parametrize("xml", XMLS, ids=lambda p: p.stem)
def test_packaged_description(xml):
    fmu = REPO / "dist" / f"{xml.stem}.fmu"
    with zipfile.ZipFile(fmu) as z:
        packaged = parse(z.read("modelDescription.xml"))
    _check(_variables(packaged))
    assert _variables(packaged) == _variables(parse(xml))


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
        law = parse(REPO / "modelDescription" / xml).variable("law")
        items = {name: int(value) for value, name in re.findall(r"(\d+) = (\w+) \(", law.description)}
        assert items == LAWS, xml
        assert law.type == "Integer"
        assert (int(law.min), int(law.max)) == (min(LAWS.values()), max(LAWS.values()))
