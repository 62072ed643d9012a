"""Every FMU of the project went through the README's seven steps ("Adding an FMU"), and nothing
else is needed: the pass-through FMUs, added by these steps alone, are checked like the others.
A new FMU that misses a step fails here with the step's number."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import pytest

from hydro_pismc.apps.reference import REFERENCE_RUNS
from hydro_pismc.model_description import crate_dir_name

REPO = Path(__file__).resolve().parents[2]
IDS = sorted(p.stem for p in (REPO / "modelDescription").glob("*.xml"))
INTERFACES = sorted((REPO / "src" / "fmus").glob("*/interface.rs"))


def _declaring(model: str) -> Path:
    hits = [p for p in INTERFACES if f'model_identifier: "{model}"' in p.read_text()]
    assert len(hits) == 1, f"step 1: exactly one src/fmus/*/interface.rs declares {model}, not {hits}"
    return hits[0]


def test_the_project_has_its_four_fmus():
    assert IDS == ["HydraulicManipulator", "PassThroughController", "PassThroughPlant", "PismcController"]


@pytest.mark.parametrize("model", IDS)
def test_each_step_of_the_checklist_holds(model: str):
    interface = _declaring(model)
    folder = interface.parent
    # The declaration's constant, named in build.rs's FMUS, and its file mounted there.
    text = interface.read_text()
    (const,) = [
        m.group(1)
        for m in re.finditer(r"pub const (\w+): Fmu = Fmu \{\s*model_identifier: \"(\w+)\"", text)
        if m.group(2) == model
    ]
    build = (REPO / "build.rs").read_text()
    module = f"{folder.name}_interface"
    assert f'#[path = "src/fmus/{folder.name}/interface.rs"]' in build, "step 2: the #[path] module"
    assert f"&{module}::{const}," in build, f"step 2: {module}::{const} in FMUS"

    # The model: the generated code included, FmuModel implemented, the folder a module.
    sources = {p: p.read_text() for p in folder.glob("*.rs")}
    includes = [p for p, s in sources.items() if f'include!(concat!(env!("OUT_DIR"), "/{model}.rs"))' in s]
    assert len(includes) == 1, f"step 3: one module includes OUT_DIR/{model}.rs"
    assert f"impl FmuModel for {model} {{" in sources[includes[0]], f"step 3: impl FmuModel for {model}"
    assert f"pub mod {folder.name};" in (REPO / "src" / "fmus" / "mod.rs").read_text(), "step 3"

    # The crate: a cdylib exporting the model, a workspace member.
    crate = REPO / "fmus" / crate_dir_name(model)
    with (crate / "Cargo.toml").open("rb") as f:
        manifest = tomllib.load(f)
    assert manifest["lib"]["crate-type"] == ["cdylib"], "step 4"
    assert re.search(rf"hydro_pismc::export_fmu!\([\w:]*\b{model}\);", (crate / "src" / "lib.rs").read_text()), "step 4"
    with (REPO / "Cargo.toml").open("rb") as f:
        workspace = tomllib.load(f)["workspace"]
    assert f"fmus/{crate.name}" in workspace["members"], "step 4: a workspace member"

    # The XML, generated (tests/model_descriptions.rs checks it is the build's).
    assert (REPO / "modelDescription" / f"{model}.xml").is_file(), "step 5"

    # Its documentation.
    assert (REPO / "python" / "hydro_pismc" / "apps" / "docs" / f"{model}.html").is_file(), "step 6"
    assert model in REFERENCE_RUNS, "step 6: a REFERENCE_RUNS entry"

    # Packaged (scripts/test.sh packages before the Python tests).
    assert (REPO / "dist" / f"{model}.fmu").is_file(), "step 7"
