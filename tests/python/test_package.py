"""The packaged FMU: fmpy's validator, the archive layout, the documentation, determinism."""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
import zipfile

import pytest
from conftest import REPO

from hydro_pismc import model_description as mdx
from hydro_pismc.apps import package, tables

EXPECTED_ENTRIES = [
    "binaries/linux64/HydraulicManipulator.so",
    "binaries/win64/HydraulicManipulator.dll",
    "documentation/index.html",
    "documentation/reference_run.png",
    "model.png",
    "modelDescription.xml",
]


def test_fmpy_validate_cli_reports_no_problems(plant_fmu):
    # `fmpy validate` exits with the number of problems found.
    proc = subprocess.run(
        [sys.executable, "-m", "fmpy.cli", "validate", str(plant_fmu)], capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "No problems found" in proc.stdout


def test_fmpy_validate_api_reports_no_problems(plant_fmu):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(plant_fmu)) == []


def test_archive_layout_and_fixed_timestamps(plant_fmu):
    with zipfile.ZipFile(plant_fmu) as zf:
        infos = zf.infolist()
        assert [i.filename for i in infos] == EXPECTED_ENTRIES
        assert all(i.date_time == package.ZIP_TIME for i in infos)
        assert zf.testzip() is None
        xml = zf.read("modelDescription.xml")
        so = zf.read("binaries/linux64/HydraulicManipulator.so")
        png = zf.read("documentation/reference_run.png")
        index = zf.read("documentation/index.html").decode("utf-8")
    # The packaged XML is the committed one plus generationTool and generationDateAndTime
    # (test_metadata checks that byte for byte, for every FMU); the binary carries its GUID.
    md = mdx.parse(xml)
    assert md.guid == mdx.parse(REPO / "modelDescription" / "HydraulicManipulator.xml").guid
    assert md.guid.encode() in so
    assert so[:4] == b"\x7fELF"
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    # The documentation names every variable, shows the plot, and carries the equations.
    for v in md.variables:
        assert f"<code>{v.name}</code>" in index, v.name
    assert '<img src="reference_run.png"' in index
    assert "(Jm I + ng² M(θ))" in index and "Kq = Cd · w · sqrt" in index
    # The tip and the external loads (issue 19): p_tip, J = ∂p_tip/∂θ, v_tip = J θ̇, T_ext in the dynamics.
    assert "p_tip = [ rp c1,   rp s1,   l2 c2 + l3 c23 ]" in index and "v_tip = J(θ) θ̇" in index
    assert "T_ext = tau_ext + J(θ)ᵀ f_tip" in index and "ng (c(θ, θ̇) + g(θ) − T_ext)" in index


def test_documentation_table_has_units_defaults_and_ranges(plant_fmu):
    with zipfile.ZipFile(plant_fmu) as zf:
        index = zf.read("documentation/index.html").decode("utf-8")
    row = next(line for line in index.splitlines() if line.startswith("<tr") and "<code>payload</code>" in line)
    assert "<td>kg</td>" in row and "<td>0.0</td>" in row and "[0.0, 10.0]" in row
    row = next(line for line in index.splitlines() if line.startswith("<tr") and "<code>p_L[2]</code>" in line)
    assert "<td>Pa</td>" in row and "<td>bar</td>" in row and "<td>calculated</td>" in row


def test_packaging_is_deterministic(tmp_path):
    """Two packaging runs give byte-identical archives."""
    digests = []
    for i in range(2):
        out = tmp_path / f"out{i}"
        proc = subprocess.run(
            [sys.executable, "-m", "hydro_pismc.apps.package", "--out", str(out), "--only", "HydraulicManipulator"],
            cwd=REPO,
            env={**os.environ, "PYTHONPATH": str(REPO / "python")},
            capture_output=True,
            text=True,
        )
        assert proc.returncode == 0, proc.stdout + proc.stderr
        digests.append(hashlib.sha256((out / "HydraulicManipulator.fmu").read_bytes()).hexdigest())
    assert digests[0] == digests[1]


def test_crate_names_and_skipping(tmp_path):
    assert mdx.crate_dir_name("PismcController") == "pismc_controller"
    assert mdx.crate_dir_name("HydraulicManipulator") == "hydraulic_manipulator"
    assert mdx.crate_dir_name("ABCModel") == "abc_model"
    fake = tmp_path / "repo"
    (fake / "fmus" / "hydraulic_manipulator").mkdir(parents=True)
    md = mdx.parse(REPO / "modelDescription" / "HydraulicManipulator.xml")
    assert package.crate_for(md, fake) is None  # no Cargo.toml: skipped
    (fake / "fmus" / "hydraulic_manipulator" / "Cargo.toml").write_text('[package]\nname = "hm"\n')
    assert package.crate_for(md, fake) == ("hm", fake / "fmus" / "hydraulic_manipulator")


def test_packager_fails_loudly_on_a_bad_profile():
    proc = subprocess.run(
        [sys.executable, "-m", "hydro_pismc.apps.package", "--profile", "fast"],
        cwd=REPO,
        env={**os.environ, "PYTHONPATH": str(REPO / "python")},
        capture_output=True,
        text=True,
    )
    assert proc.returncode != 0


def test_zip_writer_is_deterministic(tmp_path):
    stage = tmp_path / "stage"
    (stage / "binaries" / "linux64").mkdir(parents=True)
    (stage / "b.txt").write_text("b")
    (stage / "binaries" / "linux64" / "x.so").write_bytes(b"\0" * 100)
    package.write_zip(stage, tmp_path / "one.fmu")
    # Touch the files: the archive must not change.
    os.utime(stage / "b.txt", (1e9, 1e9))
    package.write_zip(stage, tmp_path / "two.fmu")
    assert (tmp_path / "one.fmu").read_bytes() == (tmp_path / "two.fmu").read_bytes()


def test_readme_interface_tables_are_current():
    text = (REPO / "README.md").read_text()
    md = mdx.parse(REPO / "modelDescription" / "HydraulicManipulator.xml")
    begin, end = tables._markers("HydraulicManipulator")
    assert begin in text and end in text, "README.md lacks the HydraulicManipulator interface table markers"
    assert tables.render_readme(text, [md]) == text, "run: .venv/bin/hydro-pismc tables --update-readme"


@pytest.mark.parametrize("name", ["u[1]", "theta[2]", "p_L[3]", "payload", "Ps", "integrator.max_step"])
def test_readme_lists_interface_variables(name):
    assert f"`{name}`" in (REPO / "README.md").read_text()
