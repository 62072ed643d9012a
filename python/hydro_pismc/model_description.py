"""A small, dependency-free reader of an FMI 2.0 modelDescription.xml.

It reads exactly what the packager, the documentation and the tests need: the model's identity,
every ScalarVariable with its attributes, the unit definitions (for display units) and the
ModelStructure. The XML in ``modelDescription/`` is the single source of truth; nothing here
duplicates a variable.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

TYPES = ("Real", "Integer", "Boolean", "String", "Enumeration")


@dataclass(frozen=True)
class Variable:
    index: int  # 1-based position in ModelVariables, as ModelStructure refers to it
    name: str
    value_reference: int
    type: str  # Real, Integer, Boolean, String or Enumeration
    causality: str
    variability: str
    initial: str | None
    description: str
    unit: str | None
    display_unit: str | None
    start: str | None
    min: str | None
    max: str | None
    #: For a state derivative: the ModelVariables index of its state (the `derivative` attribute).
    derivative: int | None = None

    @property
    def api_type(self) -> str:
        """The fmi2Get/Set family the variable travels through."""
        return "Integer" if self.type == "Enumeration" else self.type


@dataclass(frozen=True)
class Unknown:
    index: int
    dependencies: tuple[int, ...] | None  # None: attribute absent (depends on everything)


@dataclass
class ModelDescription:
    path: Path | None
    fmi_version: str
    model_name: str
    model_identifier: str
    guid: str
    description: str
    version: str | None
    attributes: dict[str, str]
    co_simulation: dict[str, str]
    default_experiment: dict[str, str]
    log_categories: list[tuple[str, str]]
    units: dict[str, dict[str, str]]  # unit -> {displayUnit name -> factor}
    variables: list[Variable]
    outputs: list[Unknown]
    initial_unknowns: list[Unknown]
    #: <ModelExchange>'s attributes (None: Co-Simulation only).
    model_exchange: dict[str, str] | None = None
    #: ModelStructure/Derivatives, in the continuous-state vector's order.
    derivatives: list[Unknown] = field(default_factory=list)
    number_of_event_indicators: int = 0
    by_name: dict[str, Variable] = field(init=False)

    def __post_init__(self) -> None:
        self.by_name = {v.name: v for v in self.variables}

    def variable(self, name: str) -> Variable:
        try:
            return self.by_name[name]
        except KeyError:
            raise KeyError(f"{self.model_identifier} has no variable {name!r}") from None

    @property
    def number_of_continuous_states(self) -> int:
        return len(self.derivatives)

    def states(self) -> list[Variable]:
        """The continuous states, in the state vector's order (each derivative's `derivative`)."""
        return [self.by_index(self.by_index(d.index).derivative) for d in self.derivatives]

    def by_index(self, index: int) -> Variable:
        return self.variables[index - 1]

    def of_causality(self, *causalities: str) -> list[Variable]:
        return [v for v in self.variables if v.causality in causalities]


def crate_dir_name(model_identifier: str) -> str:
    """PismcController -> pismc_controller, HydraulicManipulator -> hydraulic_manipulator."""
    s = re.sub(r"(?<=[a-z0-9])([A-Z])", r"_\1", model_identifier)
    s = re.sub(r"(?<=[A-Z])([A-Z][a-z])", r"_\1", s)
    return s.lower()


def _deps(text: str | None) -> tuple[int, ...] | None:
    if text is None:
        return None
    return tuple(int(t) for t in text.split())


def parse(source: str | Path | bytes) -> ModelDescription:
    """Parse a modelDescription.xml given as a path or as its bytes."""
    if isinstance(source, bytes):
        root = ET.fromstring(source)
        path = None
    else:
        path = Path(source)
        root = ET.parse(path).getroot()
    if root.tag != "fmiModelDescription":
        raise ValueError(f"{path}: root element is <{root.tag}>, not <fmiModelDescription>")
    cs = root.find("CoSimulation")
    if cs is None:
        raise ValueError(f"{path}: no <CoSimulation> element")
    de = root.find("DefaultExperiment")
    units: dict[str, dict[str, str]] = {}
    for u in root.iterfind("UnitDefinitions/Unit"):
        units[u.get("name")] = {d.get("name"): d.get("factor", "1") for d in u.iterfind("DisplayUnit")}
    variables = []
    for i, sv in enumerate(root.iterfind("ModelVariables/ScalarVariable"), start=1):
        typed = [c for c in sv if c.tag in TYPES]
        if len(typed) != 1:
            raise ValueError(f"{path}: variable {sv.get('name')} needs exactly one type element")
        t = typed[0]
        causality = sv.get("causality", "local")
        variables.append(
            Variable(
                index=i,
                name=sv.get("name"),
                value_reference=int(sv.get("valueReference")),
                type=t.tag,
                causality=causality,
                variability=sv.get("variability", "continuous"),
                initial=sv.get("initial"),
                description=sv.get("description", ""),
                unit=t.get("unit"),
                display_unit=t.get("displayUnit"),
                start=t.get("start"),
                min=t.get("min"),
                max=t.get("max"),
                derivative=int(t.get("derivative")) if t.get("derivative") else None,
            )
        )

    def unknowns(where: str) -> list[Unknown]:
        return [
            Unknown(int(u.get("index")), _deps(u.get("dependencies")))
            for u in root.iterfind(f"ModelStructure/{where}/Unknown")
        ]

    return ModelDescription(
        path=path,
        fmi_version=root.get("fmiVersion"),
        model_name=root.get("modelName"),
        model_identifier=cs.get("modelIdentifier"),
        guid=root.get("guid"),
        description=root.get("description", ""),
        version=root.get("version"),
        attributes=dict(root.attrib),
        co_simulation=dict(cs.attrib),
        default_experiment=dict(de.attrib) if de is not None else {},
        log_categories=[(c.get("name"), c.get("description", "")) for c in root.iterfind("LogCategories/Category")],
        units=units,
        variables=variables,
        outputs=unknowns("Outputs"),
        initial_unknowns=unknowns("InitialUnknowns"),
        model_exchange=dict(me.attrib) if (me := root.find("ModelExchange")) is not None else None,
        derivatives=unknowns("Derivatives"),
        number_of_event_indicators=int(root.get("numberOfEventIndicators", "0")),
    )
