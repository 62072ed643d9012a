"""Binary hygiene of each packaged FMU's shared library: its dynamic symbol table exports exactly
the 44 fmi2* functions of FMI 2.0 (fmus/exports.map hides fmi-sys's `callback_log`), it needs
nothing beyond the C runtime (libc, libm, libgcc_s, the dynamic loader; libpthread and libdl,
separate libraries in the glibc 2.17 the linux64 binary is built against), and the newest glibc
symbol version it needs is recorded (binutils: nm -D, readelf -d, objdump -T).

    python -m conformance.hygiene dist/HydraulicManipulator.fmu dist/PismcController.fmu
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

from .capi import FUNCTIONS

ALLOWED_NEEDED = re.compile(
    r"^(libc\.so\.6|libm\.so\.6|libgcc_s\.so\.1|ld-linux-x86-64\.so\.2|libpthread\.so\.0|libdl\.so\.2)$"
)


def _run(*cmd) -> str:
    return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout


def _version_key(v: str):
    return tuple(int(x) for x in v.split("."))


def inspect_so(so: Path) -> dict:
    exported = sorted(
        line.split()[-1]
        for line in _run("nm", "-D", "--defined-only", str(so)).splitlines()
        if line.strip() and line.split()[-2] not in ("U", "w", "v")
    )
    needed = re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", _run("readelf", "-d", str(so)))
    dyn = _run("objdump", "-T", str(so))
    glibc = {}
    for line in dyn.splitlines():
        m = re.search(r"\bGLIBC_([0-9.]+)\)?\s+(\S+)\s*$", line)
        if m:
            glibc.setdefault(m.group(1), []).append(m.group(2))
    newest = max(glibc, key=_version_key) if glibc else None
    return {
        "library": so.name,
        "exports": exported,
        "export_count": len(exported),
        "unexpected_exports": sorted(set(exported) - set(FUNCTIONS)),
        "missing_exports": sorted(set(FUNCTIONS) - set(exported)),
        "needed": needed,
        "unexpected_needed": [n for n in needed if not ALLOWED_NEEDED.match(n)],
        "newest_glibc": newest,
        "newest_glibc_symbols": sorted(glibc.get(newest, [])),
    }


def inspect_fmu(fmu: Path) -> dict:
    with tempfile.TemporaryDirectory() as d, zipfile.ZipFile(fmu) as z:
        sos = [n for n in z.namelist() if n.startswith("binaries/linux64/") and n.endswith(".so")]
        z.extractall(d, members=sos)
        result = inspect_so(Path(d) / sos[0])
    result["fmu"] = fmu.name
    result["ok"] = not (result["unexpected_exports"] or result["missing_exports"] or result["unexpected_needed"])
    return result


def main(argv=None) -> int:
    results = [inspect_fmu(Path(p)) for p in (argv if argv is not None else sys.argv[1:])]
    for r in results:
        print(
            f"{r['fmu']}: {r['export_count']} exports (unexpected {r['unexpected_exports']}, missing {r['missing_exports']}), "
            f"NEEDED {r['needed']}, newest GLIBC_{r['newest_glibc']} ({', '.join(r['newest_glibc_symbols'])})"
        )
    return 0 if all(r["ok"] for r in results) else 1


if __name__ == "__main__":
    raise SystemExit(main())
