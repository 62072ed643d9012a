"""Every call works on a 64 KiB thread stack (issue 12, item 13): tests/conformance/c/stack_probe.c
runs one whole life of each FMU (initialization with its preview, 200 steps, FMU state round trip,
reset, free) on a painted 4 MiB stack, prints the peak depth, and runs it again on a thread of
exactly 64 KiB, which must complete. A stack overflow kills the child, failing the test."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from conformance.child import FMUS, require_fmus  # noqa: E402
from hydro_pismc import model_description as mdx  # noqa: E402

SOURCE = Path(__file__).resolve().parents[1] / "conformance" / "c" / "stack_probe.c"
SMALL_STACK = 64 * 1024


@pytest.fixture(scope="module")
def probe(tmp_path_factory) -> Path:
    if shutil.which("gcc") is None:
        pytest.fail("gcc is needed to build the stack probe")
    exe = tmp_path_factory.mktemp("probe") / "stack_probe"
    subprocess.run(["gcc", "-O1", "-Wall", "-Werror", "-o", str(exe), str(SOURCE), "-ldl", "-lpthread"], check=True)
    return exe


@pytest.mark.parametrize("fmu", FMUS, ids=lambda p: p.stem)
def test_every_call_fits_a_64_kib_stack(fmu, probe, tmp_path):
    require_fmus()
    with zipfile.ZipFile(fmu) as z:
        z.extractall(tmp_path)
    md = mdx.parse(tmp_path / "modelDescription.xml")
    so = tmp_path / "binaries" / "linux64" / f"{md.model_identifier}.so"
    ins = [v.value_reference for v in md.variables if v.api_type == "Real" and v.causality == "input"]
    outs = [v.value_reference for v in md.variables if v.api_type == "Real" and v.causality == "output"]
    args = [str(probe), str(so), md.guid, str(SMALL_STACK), str(len(ins)), *map(str, ins), str(len(outs)), *map(str, outs)]
    proc = subprocess.run(args, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, (proc.returncode, proc.stdout, proc.stderr)
    peak = int(re.search(r"^peak_stack_bytes (\d+)$", proc.stdout, re.M).group(1))
    print(f"{md.model_identifier}: peak stack {peak} bytes ({peak / 1024:.1f} KiB)")
    assert 0 < peak < SMALL_STACK
    assert f"small_stack_ok {SMALL_STACK}" in proc.stdout
