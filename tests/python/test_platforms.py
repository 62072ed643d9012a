"""Every packaged FMU's platforms (issue 13): linux64 built against glibc 2.17 and win64 built with
MinGW-w64, both stripped and exporting exactly the fmi2 API, read here with binutils (independent
of the packager's pyelftools/pefile); the win64 binaries run under Wine through two importers
(the `fmi` crate, runner/examples/fmi_drive.rs, and the native runner hydro-pismc-run) and are
compared with the linux64 results; a binary built elsewhere is merged under the same checks; the
setup script installs what is missing, or stops at once without root.
"""

from __future__ import annotations

import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import numpy as np
import pytest
from conftest import REPO

from hydro_pismc.apps import binaries, package, reference
from hydro_pismc import model_description as mdx

DIST = REPO / "dist"
MODELS = ["HydraulicManipulator", "PismcController", "PassThroughPlant", "PassThroughController"]
WIN = "x86_64-pc-windows-gnu"
WINE = os.environ.get("HYDRO_PISMC_WINE", "/usr/lib/wine/wine64")  # Debian's wine64 package


def _run(*cmd, **kw) -> str:
    return subprocess.run(cmd, capture_output=True, text=True, check=True, **kw).stdout


def _members(fmu: Path) -> dict[str, bytes]:
    with zipfile.ZipFile(fmu) as zf:
        return {n: zf.read(n) for n in zf.namelist()}


@pytest.fixture(scope="module")
def extracted(tmp_path_factory):
    """dist/<model>.fmu's binaries as files: {(model, platform): path}."""
    out = {}
    root = tmp_path_factory.mktemp("platform_binaries")
    for model in MODELS:
        fmu = DIST / f"{model}.fmu"
        assert fmu.is_file(), f"{fmu} missing: bash scripts/test.sh packages first"
        for name, data in _members(fmu).items():
            if name.startswith("binaries/"):
                path = root / model / name
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_bytes(data)
                out[(model, name.split("/")[1])] = path
    return out


@pytest.mark.parametrize("model", MODELS)
def test_fmu_carries_linux64_and_win64(model):
    names = sorted(n for n in _members(DIST / f"{model}.fmu") if n.startswith("binaries/"))
    assert names == [f"binaries/linux64/{model}.so", f"binaries/win64/{model}.dll"]
    proc = subprocess.run([sys.executable, "-m", "fmpy.cli", "info", str(DIST / f"{model}.fmu")],
                          capture_output=True, text=True, check=True)
    assert re.search(r"^\s*Platforms\s+linux64, win64\s*$", proc.stdout, re.M), proc.stdout


@pytest.mark.parametrize("model", MODELS)
def test_linux64_exports_only_fmi2_and_needs_at_most_glibc_2_17(model, extracted):
    so = extracted[(model, "linux64")]
    assert "ELF 64-bit LSB shared object, x86-64" in _run("file", str(so))
    exported = sorted(line.split()[-1] for line in _run("nm", "-D", "--defined-only", str(so)).splitlines())
    assert exported == sorted(binaries.FMI2_FUNCTIONS) and len(exported) == 44
    versions = set(re.findall(r"\bGLIBC_([0-9.]+)", _run("objdump", "-T", str(so))))
    newest = max(versions, key=lambda v: tuple(map(int, v.split("."))))
    print(f"{model}.so: {len(exported)} exports, newest GLIBC_{newest}, {so.stat().st_size} bytes")
    assert tuple(map(int, newest.split("."))) <= (2, 17), newest
    # Stripped: no symbol table, no debug sections (the full binary is in dist/debug/linux64/).
    sections = _run("readelf", "-S", "-W", str(so))
    assert ".symtab" not in sections and ".debug_" not in sections


@pytest.mark.parametrize("model", MODELS)
def test_win64_exports_only_fmi2(model, extracted):
    dll = extracted[(model, "win64")]
    assert "PE32+ executable (DLL)" in _run("file", str(dll)) and "x86-64" in _run("file", str(dll))
    dump = _run("x86_64-w64-mingw32-objdump", "-p", str(dll))
    table = dump[dump.index("[Ordinal/Name Pointer] Table"):].split("\n\n")[0]
    exported = sorted(re.findall(r"^\s*\[\s*\d+\]\s+(\S+)$", table, re.M))
    assert exported == sorted(binaries.FMI2_FUNCTIONS) and len(exported) == 44
    # No exports by ordinal only: the export address table has exactly as many entries as names.
    m = re.search(r"Address Table -- Ordinal Base \d+\n((?:\s*\[\s*\d+\].*\n)+)", dump)
    assert m and len(m.group(1).strip().splitlines()) == 44
    # Plain Windows DLLs only (Rust's std for windows-gnu also wants bcryptprimitives.dll, which
    # the FMUs never reach), no timestamp (same inputs, same bytes), stripped.
    imports = set(re.findall(r"DLL Name: (\S+)", dump))
    assert {i.lower() for i in imports} <= {"kernel32.dll", "msvcrt.dll", "ntdll.dll", "api-ms-win-core-synch-l1-2-0.dll"}
    assert re.search(r"^Time/Date\s+Thu Jan  1 00:00:00 1970$", dump, re.M)
    assert ".debug_" not in _run("x86_64-w64-mingw32-objdump", "-h", str(dll))


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("platform", ["linux64", "win64"])
def test_debug_copy_beside_dist_has_debug_info_and_the_same_code(model, platform, extracted, tmp_path):
    suffix = binaries.PLATFORMS[platform][2]
    full = DIST / "debug" / platform / f"{model}{suffix}"
    assert full.is_file()
    tool = "objdump" if platform == "linux64" else "x86_64-w64-mingw32-objdump"
    assert ".debug_info" in _run(tool, "-h", str(full))
    # Stripping it again gives the packaged binary, byte for byte.
    strip = "strip" if platform == "linux64" else "x86_64-w64-mingw32-strip"
    _run(strip, "--strip-all", "-o", str(tmp_path / "again"), str(full), env={**os.environ, "SOURCE_DATE_EPOCH": "0"})
    assert (tmp_path / "again").read_bytes() == extracted[(model, platform)].read_bytes()


# Issue 13: an FMU with both platforms' binaries stays at most 0.5 MB (10^6 / 2 bytes).
MAX_FMU_BYTES = 500_000


@pytest.mark.parametrize("model", MODELS)
def test_fmu_size_is_at_most_half_a_megabyte(model):
    size = (DIST / f"{model}.fmu").stat().st_size
    print(f"{model}.fmu: {size} bytes")
    assert size <= MAX_FMU_BYTES, f"{model}.fmu is {size} bytes, over {MAX_FMU_BYTES}"


# -- win64 under Wine ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def wine(tmp_path_factory):
    """Environment for running Windows programs: a Wine prefix of the test's own under target/,
    with the ProcessPrng shim Rust's std needs on Wine 8.0 (tests/wine/bcryptprimitives.c)."""
    assert Path(WINE).is_file(), f"{WINE} missing: bash scripts/setup.sh --test installs wine64"
    prefix = REPO / "target" / "wine-prefix"
    env = {**os.environ, "WINEPREFIX": str(prefix), "WINEDEBUG": "-all", "WINEDLLOVERRIDES": "mscoree,mshtml="}
    system32 = prefix / "drive_c" / "windows" / "system32"
    if not system32.is_dir():
        subprocess.run([WINE, "wineboot", "--init"], env=env, capture_output=True, timeout=300)
    assert system32.is_dir()
    subprocess.run(["x86_64-w64-mingw32-gcc", "-O2", "-shared", "-o", str(system32 / "bcryptprimitives.dll"),
                    str(REPO / "tests" / "wine" / "bcryptprimitives.c"), "-ladvapi32"], check=True)
    return env


@pytest.fixture(scope="module")
def win_programs():
    """hydro-pismc-run.exe and fmi_drive.exe, cross-compiled (a no-op when up to date)."""
    subprocess.run(["cargo", "build", "--release", "-q", "--target", WIN, "-p", "hydro_pismc_runner",
                    "--bin", "hydro-pismc-run", "--example", "fmi_drive"],
                   cwd=REPO, env=package.cargo_env("win64"), check=True)
    d = REPO / "target" / WIN / "release"
    return {"runner": d / "hydro-pismc-run.exe", "fmi_drive": d / "examples" / "fmi_drive.exe"}


@pytest.fixture(scope="module")
def linux_fmi_drive():
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "hydro_pismc_runner", "--example", "fmi_drive"],
                   cwd=REPO, check=True)
    return REPO / "target" / "release" / "examples" / "fmi_drive"


def _hex(x: float) -> str:
    return struct.pack(">d", float(x)).hex()


def _open_loop_through_fmi_drive(cmd: list[str], env=None) -> np.ndarray:
    """The reference run of the plant (hydro_pismc.apps.reference) with the inputs computed here, so
    both platforms get the same input bits; returns every output at every communication point."""
    cfg = reference.OPEN_LOOP
    n = round(cfg["t_end"] / cfg["h"])
    inputs = "".join(" ".join(_hex(u) for u in reference.open_loop_input(k * cfg["h"])) + "\n" for k in range(n + 1))
    sets = [x for k, v in reference.plant_start_values().items() for x in ("--set", f"{k}={_hex(v)}")]
    args = [str(DIST / "HydraulicManipulator.fmu"), "--h", _hex(cfg["h"]), "--steps", str(n),
            "--stop", _hex(cfg["t_end"]), *sets, "--inputs", ",".join(reference.INPUTS),
            "--outputs", ",".join(reference.PLANT_SIGNALS)]
    proc = subprocess.run([*cmd, *args], input=inputs, capture_output=True, text=True, env=env, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    rows = [[struct.unpack(">d", bytes.fromhex(w))[0] for w in line.split()] for line in proc.stdout.splitlines()]
    assert len(rows) == n + 1
    return np.array(rows)


@pytest.fixture(scope="module")
def open_loop_fmpy_linux64():
    r = reference.plant_open_loop(DIST / "HydraulicManipulator.fmu")
    return np.column_stack([r[name] for name in reference.PLANT_SIGNALS])


def test_open_loop_reference_run_win64_under_wine_is_bit_identical_to_linux64(
    wine, win_programs, linux_fmi_drive, open_loop_fmpy_linux64
):
    """The plant's 4 s open-loop reference run: fmpy on linux64, the fmi crate on linux64 and the
    fmi crate on win64 under Wine give the same bits (the plant's maths is the libm crate's)."""
    native = _open_loop_through_fmi_drive([str(linux_fmi_drive)])
    windows = _open_loop_through_fmi_drive([WINE, str(win_programs["fmi_drive"])], env=wine)
    ref = open_loop_fmpy_linux64
    assert native.shape == windows.shape == ref.shape == (40001, 21)
    assert native.tobytes() == ref.tobytes(), "the fmi crate and fmpy disagree on linux64"
    diff = np.abs(windows - ref)
    assert windows.tobytes() == ref.tobytes(), f"win64 differs from linux64: max |diff| {diff.max()} at {np.unravel_index(diff.argmax(), diff.shape)}"


# The closed loop on win64 is not bit-identical: the controller's sin and hypot come from the C
# runtime (glibc's libm on linux64, msvcrt on win64; under Wine, Wine's msvcrt), which round a few
# results differently in the last bit. Measured for the two laws below, 4 s, 10 kg: about 4e-5 of
# the rows' values differ, by at most 2.1e-12 of a column's largest magnitude. The bound: 1e-10.
CLOSED_LOOP_BOUND = 1e-10


@pytest.mark.parametrize("law", ["pismc_continuous", "pismc_sign"])
def test_closed_loop_win64_under_wine_matches_linux64(wine, win_programs, law, tmp_path):
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "hydro_pismc_runner"], cwd=REPO, check=True)
    args = ["--plant", str(DIST / "HydraulicManipulator.fmu"), "--controller", str(DIST / "PismcController.fmu"),
            "--law", law, "--payload", "10", "--t-end", "4"]
    subprocess.run([str(REPO / "target" / "release" / "hydro-pismc-run"), *args, "--csv", str(tmp_path / "linux64.csv")],
                   check=True, capture_output=True)
    proc = subprocess.run([WINE, str(win_programs["runner"]), *args, "--csv", str(tmp_path / "win64.csv")],
                          env=wine, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    a = np.loadtxt(tmp_path / "linux64.csv", delimiter=",", skiprows=1)
    b = np.loadtxt(tmp_path / "win64.csv", delimiter=",", skiprows=1)
    assert a.shape == b.shape == (40000, 19)
    assert np.all(np.isfinite(b))
    scale = np.maximum(np.abs(a).max(axis=0), np.finfo(float).tiny)
    rel = (np.abs(a - b) / scale).max()
    identical = (tmp_path / "linux64.csv").read_bytes() == (tmp_path / "win64.csv").read_bytes()
    print(f"{law}: win64 under Wine vs linux64: {'bit-identical' if identical else f'max diff {rel:.2e} of column scale'}")
    assert rel <= CLOSED_LOOP_BOUND, rel
    # The time column and the reference trajectory's first joint use no C runtime maths.
    assert np.array_equal(a[:, 0], b[:, 0])


# -- merging a binary built elsewhere --------------------------------------------------------


def _package(out: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "hydro_pismc.apps.package", "--out", str(out), *extra],
                          cwd=REPO, env={**os.environ, "PYTHONPATH": str(REPO / "python")},
                          capture_output=True, text=True)


def _merge(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "hydro_pismc.apps.merge", *args], cwd=REPO,
                          env={**os.environ, "PYTHONPATH": str(REPO / "python")}, capture_output=True, text=True)


def test_merging_win64_into_a_linux64_only_fmu_gives_the_packaged_fmu(extracted, tmp_path):
    proc = _package(tmp_path, "--only", "HydraulicManipulator", "--platforms", "linux64")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    fmu = tmp_path / "HydraulicManipulator.fmu"
    assert [n for n in _members(fmu) if n.startswith("binaries/")] == ["binaries/linux64/HydraulicManipulator.so"]
    proc = _merge(str(fmu), f"win64={extracted[('HydraulicManipulator', 'win64')]}")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert fmu.read_bytes() == (DIST / "HydraulicManipulator.fmu").read_bytes()


def test_merge_refuses_a_binary_of_another_model_or_platform(extracted, tmp_path):
    fmu = DIST / "HydraulicManipulator.fmu"
    out = tmp_path / "x.fmu"
    proc = _merge(str(fmu), f"win64={extracted[('PismcController', 'win64')]}", "--out", str(out))
    assert proc.returncode == 1 and "does not contain the GUID" in proc.stderr and not out.exists()
    proc = _merge(str(fmu), f"darwin64={extracted[('HydraulicManipulator', 'win64')]}", "--out", str(out))
    assert proc.returncode == 1 and "darwin64 needs Mach-O" in proc.stderr and not out.exists()
    proc = _merge(str(fmu), f"linux64={DIST / 'debug' / 'linux64' / 'PismcController.so'}", "--out", str(out))
    assert proc.returncode == 1 and "GUID" in proc.stderr


FAKE_C = """
__attribute__((used)) static const char guid[] = GUID;
#define F(n) int n(void) { return guid[0]; }
"""


def _fake_dylib(tmp_path: Path, guid: str, functions, name="fake.dylib") -> Path:
    """A Mach-O dylib (zig cc, from requirements.txt, links for macOS without an SDK) with the
    given exports and the GUID, standing in for a macOS user's own cargo build."""
    src = tmp_path / "fake.c"
    src.write_text(FAKE_C + "".join(f"F({f})\n" for f in functions))
    out = tmp_path / name
    subprocess.run([sys.executable, "-m", "ziglang", "cc", "-target", "x86_64-macos", "-shared", "-O1",
                    f'-DGUID="{guid}"', str(src), "-o", str(out)], check=True, cwd=tmp_path)
    return out


def test_merging_a_darwin64_dylib_checks_its_mach_o_exports(tmp_path):
    md = mdx.parse(REPO / "modelDescription" / "HydraulicManipulator.xml")
    good = _fake_dylib(tmp_path, md.guid, binaries.FMI2_FUNCTIONS)
    out = tmp_path / "merged.fmu"
    proc = _merge(str(DIST / "HydraulicManipulator.fmu"), f"darwin64={good}", "--out", str(out))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    members = _members(out)
    assert members["binaries/darwin64/HydraulicManipulator.dylib"] == good.read_bytes()
    assert {n: d for n, d in members.items() if "darwin64" not in n} == _members(DIST / "HydraulicManipulator.fmu")
    info = _run(sys.executable, "-m", "fmpy.cli", "info", str(out))
    assert re.search(r"Platforms\s+darwin64, linux64, win64", info), info
    # One function short, one too many:
    for functions, text in [(binaries.FMI2_FUNCTIONS[:-1], f"missing ['{binaries.FMI2_FUNCTIONS[-1]}']"),
                            ((*binaries.FMI2_FUNCTIONS, "callback_log"), "extra ['callback_log']")]:
        bad = _fake_dylib(tmp_path, md.guid, functions, name="bad.dylib")
        proc = _merge(str(DIST / "HydraulicManipulator.fmu"), f"darwin64={bad}", "--out", str(tmp_path / "bad.fmu"))
        assert proc.returncode == 1 and text in proc.stderr, proc.stderr


# -- prerequisites ---------------------------------------------------------------------------


def _stub_tools(tmp_path: Path) -> Path:
    """dpkg-query that knows no package, apt-get that records its call: a bare machine."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    (bin_dir / "dpkg-query").write_text("#!/bin/sh\nexit 1\n")
    (bin_dir / "apt-get").write_text(f'#!/bin/sh\necho "apt-get $*" >> {tmp_path}/apt.log\n')
    for f in bin_dir.iterdir():
        f.chmod(0o755)
    script = tmp_path / "prerequisites.sh"
    shutil.copyfile(REPO / "scripts" / "prerequisites.sh", script)
    script.chmod(0o755)
    tmp_path.chmod(0o777)
    return bin_dir


@pytest.fixture
def world_readable_tmp():
    """A directory another user can enter (pytest's tmp_path lies under a 0700 directory)."""
    with tempfile.TemporaryDirectory(prefix="hydro_pismc_prereq_") as d:
        os.chmod(d, 0o777)
        yield Path(d)


def test_prerequisites_without_root_stop_at_once_with_the_command(world_readable_tmp):
    tmp_path = world_readable_tmp
    bin_dir = _stub_tools(tmp_path)
    env = {"PATH": f"{bin_dir}:/usr/bin:/bin", "HOME": str(tmp_path)}
    proc = subprocess.run(["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups",
                           "bash", str(tmp_path / "prerequisites.sh"), "--test"],
                          env=env, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 1
    want = ("sudo sh -c 'apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y "
            "--no-install-recommends libclang-dev gcc-mingw-w64-x86-64 llvm wine64 valgrind qemu-user "
            "libc6-arm64-cross libgcc-s1-arm64-cross")
    assert want in proc.stderr, proc.stderr
    assert not (tmp_path / "apt.log").exists()


def test_prerequisites_as_root_install_the_missing_packages(tmp_path):
    if os.geteuid() != 0:
        pytest.fail("run the test suite as root (CI does)")
    bin_dir = _stub_tools(tmp_path)
    env = {**os.environ, "PATH": f"{bin_dir}:{os.environ['PATH']}"}
    proc = subprocess.run(["bash", str(tmp_path / "prerequisites.sh")], env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "apt.log").read_text().splitlines() == [
        "apt-get update",
        "apt-get install -y --no-install-recommends libclang-dev gcc-mingw-w64-x86-64 llvm",
    ]
