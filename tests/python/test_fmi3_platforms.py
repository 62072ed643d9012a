"""The FMI 3.0 twins on the three platforms they carry (dist/fmi3/*.fmu: binaries/x86_64-linux,
binaries/x86_64-windows, binaries/aarch64-linux), through one small C host
(tests/wine/fmi3_host.c) built for each: gcc on Linux; MinGW-w64 for Windows, run under Wine
(Debian's wine64, the test's own prefix with the ProcessPrng shim, as tests/python/test_platforms.py
does for FMI 2.0); zig cc for aarch64-linux (glibc 2.17), run under qemu-user (Debian's
qemu-user with the libc6-arm64-cross and libgcc-s1-arm64-cross runtime in /usr/aarch64-linux-gnu).

- the binaries are the platform's format and export exactly the FMI 3.0 functions;
- on x86_64-linux the host's closed loop (Gauss–Seidel, controller first, h = 1e-4, 4 s,
  pismc_continuous, 10 kg) is the FMI 2.0 loop of hydro_pismc.cosim.run bit for bit;
- on x86_64-windows under Wine it agrees with x86_64-linux to 1e-10 of each column's scale (the
  FMI 2.0 bound: the controller's sin and hypot come from msvcrt there, glibc's libm here);
- on aarch64-linux under qemu-user likewise (glibc's libm for aarch64).
"""

from __future__ import annotations

import os
import struct
import subprocess
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import sys

import numpy as np
import pytest

from hydro_pismc.apps import binaries
from hydro_pismc.cosim import Scenario, run

from conftest import REPO

FMI3 = REPO / "dist" / "fmi3"
WINE = os.environ.get("HYDRO_PISMC_WINE", "/usr/lib/wine/wine64")
QEMU = os.environ.get("HYDRO_PISMC_QEMU_AARCH64", "/usr/bin/qemu-aarch64")
AARCH64_SYSROOT = os.environ.get("HYDRO_PISMC_AARCH64_SYSROOT", "/usr/aarch64-linux-gnu")
HOST = REPO / "tests" / "wine" / "fmi3_host.c"
STEPS = 40_000
CLOSED_LOOP_BOUND = 1e-10


def _hex(x: float) -> str:
    return struct.pack("<d", x)[::-1].hex()


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    out = {}
    for ident in ("HydraulicManipulator", "PismcController"):
        path = FMI3 / f"{ident}.fmu"
        if not path.is_file():
            pytest.fail(f"{path} does not exist: run `hydro-pismc package --fmi3` first")
        d = tmp_path_factory.mktemp(ident)
        zipfile.ZipFile(path).extractall(d)
        root = ET.parse(d / "modelDescription.xml").getroot()
        vr = {v.get("name"): v.get("valueReference") for v in root.find("ModelVariables")}
        out[ident] = (d, root.get("instantiationToken"), vr)
    return out


def test_both_platforms_binaries_export_exactly_the_fmi3_functions(fmus):
    for ident, (d, token, _) in fmus.items():
        for platform, (fmt, _, suffix) in binaries.PLATFORMS3.items():
            b = binaries.check3(d / "binaries" / platform / f"{ident}{suffix}", platform, token)
            assert b.format == fmt and sorted(b.exports) == sorted(binaries.FMI3_FUNCTIONS)


def _args(fmus, platform: str, suffix: str) -> list[str]:
    (pd, pt, pv), (cd, ct, cv) = fmus["HydraulicManipulator"], fmus["PismcController"]
    state = ["theta_m", "omega_m", "alpha_m"]
    return [str(pd / "binaries" / platform / f"HydraulicManipulator{suffix}"), pt,
            str(cd / "binaries" / platform / f"PismcController{suffix}"), ct,
            str(STEPS), _hex(1e-4), _hex(10.0), "1",
            ",".join(pv[n] for n in state + ["theta", "p_L"]), pv["u"],
            ",".join(cv[n] for n in state), ",".join(cv[n] for n in ("u", "sigma", "theta_d", "e")),
            pv["payload"], cv["law"]]


def _parse(stdout: str) -> np.ndarray:
    rows = [[struct.unpack(">d", bytes.fromhex(w))[0] for w in line.split()] for line in stdout.splitlines()]
    return np.array(rows)


@pytest.fixture(scope="module")
def linux_loop(fmus, tmp_path_factory):
    exe = tmp_path_factory.mktemp("host") / "fmi3_host"
    subprocess.run(["gcc", "-O2", "-std=c11", "-o", str(exe), str(HOST), "-ldl"], check=True)
    proc = subprocess.run([str(exe), *_args(fmus, "x86_64-linux", ".so")], capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return _parse(proc.stdout)


def test_the_linux_host_s_closed_loop_is_the_fmi2_one_bit_for_bit(linux_loop):
    ref = run(REPO / "dist" / "HydraulicManipulator.fmu", REPO / "dist" / "PismcController.fmu",
              Scenario(law="pismc_continuous", payload=10.0))
    assert linux_loop.shape == (STEPS, 27)
    fmi2 = np.column_stack([ref.theta, ref.p_l, ref.u, ref.sigma, ref.theta_d, ref.error])
    fmi3 = np.column_stack([linux_loop[:, 9:15], linux_loop[:, 15:27]])
    assert fmi3.tobytes() == fmi2.tobytes()


@pytest.fixture(scope="module")
def wine():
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


def test_x86_64_windows_under_wine_matches_x86_64_linux(fmus, linux_loop, wine, tmp_path):
    exe = tmp_path / "fmi3_host.exe"
    subprocess.run(["x86_64-w64-mingw32-gcc", "-O2", "-std=c11", "-o", str(exe), str(HOST)], check=True)
    proc = subprocess.run([WINE, str(exe), *_args(fmus, "x86_64-windows", ".dll")], env=wine,
                          capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr[-3000:]
    windows = _parse(proc.stdout)
    assert windows.shape == linux_loop.shape == (STEPS, 27)
    assert np.all(np.isfinite(windows))
    scale = np.maximum(np.abs(linux_loop).max(axis=0), np.finfo(float).tiny)
    rel = float((np.abs(windows - linux_loop) / scale).max())
    same = windows.tobytes() == linux_loop.tobytes()
    differing = float(np.mean(windows != linux_loop))
    print(f"\nx86_64-windows under Wine vs x86_64-linux, FMI 3.0 closed loop 4 s: "
          f"{'bit-identical' if same else f'max diff {rel:.2e} of column scale, {differing:.1e} of the values differ'}")
    assert rel <= CLOSED_LOOP_BOUND, rel


def _compare(name: str, other: np.ndarray, linux_loop: np.ndarray) -> None:
    assert other.shape == linux_loop.shape == (STEPS, 27)
    assert np.all(np.isfinite(other))
    scale = np.maximum(np.abs(linux_loop).max(axis=0), np.finfo(float).tiny)
    rel = float((np.abs(other - linux_loop) / scale).max())
    same = other.tobytes() == linux_loop.tobytes()
    print(f"\n{name} vs x86_64-linux, FMI 3.0 closed loop 4 s: "
          f"{'bit-identical' if same else f'max diff {rel:.2e} of column scale'}")
    assert rel <= CLOSED_LOOP_BOUND, rel


def test_aarch64_linux_under_qemu_matches_x86_64_linux(fmus, linux_loop, tmp_path):
    assert Path(QEMU).is_file(), f"{QEMU} missing: apt-get install qemu-user"
    assert (Path(AARCH64_SYSROOT) / "lib" / "libgcc_s.so.1").is_file(), \
        f"{AARCH64_SYSROOT}: apt-get install libc6-arm64-cross libgcc-s1-arm64-cross"
    exe = tmp_path / "fmi3_host_aarch64"
    subprocess.run([sys.executable, "-m", "ziglang", "cc", "-target", "aarch64-linux-gnu.2.17", "-O2", "-std=c11",
                    "-o", str(exe), str(HOST), "-ldl"], check=True, cwd=tmp_path)
    proc = subprocess.run([QEMU, "-L", AARCH64_SYSROOT, str(exe), *_args(fmus, "aarch64-linux", ".so")],
                          capture_output=True, text=True, timeout=1800)
    assert proc.returncode == 0, proc.stderr[-3000:]
    _compare("aarch64-linux under qemu-user", _parse(proc.stdout), linux_loop)
