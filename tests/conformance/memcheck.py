"""valgrind memcheck of both FMUs: instantiate/free cycles (memcheck_driver.py) and a closed-loop
run (hydro-pismc cosim), each under valgrind on the real Python binary (the venv's
python resolved to its ELF file; the venv's site-packages on PYTHONPATH).

Attribution: valgrind writes XML (--xml-file) besides its text log. An error counts as ours when
any frame of its stack lies in an FMU's shared library (<obj> ends with
HydraulicManipulator.so or PismcController.so): for a leak that is the allocation stack, for an
invalid access the access stack. --keep-debuginfo=yes keeps the frames of a library that fmpy
dlclose()s before exit nameable. CPython's own noise (its allocator, dlopen, the interpreter's
exit) has no such frame and is counted but not held against us; PYTHONMALLOC=malloc makes
CPython use malloc directly so that memcheck sees real blocks, not pymalloc arenas.

Requirement per run: zero bytes definitely lost and zero memcheck errors (invalid read/write/
free, uninitialised use) attributable to our libraries.

    python -m conformance.memcheck --cycles 10000 --cosim-seconds 4 --json out/memcheck.json
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from .child import FMUS, REPO, TESTS

OURS = ("HydraulicManipulator.so", "PismcController.so")
VALGRIND_OPTIONS = [
    "--tool=memcheck",
    "--leak-check=full",
    "--show-leak-kinds=definite,indirect,possible",
    "--errors-for-leak-kinds=definite",
    "--keep-debuginfo=yes",
    "--num-callers=50",
    "--child-silent-after-fork=yes",
]


def real_python() -> str:
    """The venv's interpreter resolved to the ELF file (valgrind must not trace a shell shim)."""
    exe = os.path.realpath(sys.executable)
    with open(exe, "rb") as f:
        if f.read(4) != b"\x7fELF":
            raise RuntimeError(f"{exe} is not an ELF executable")
    return exe


def site_packages() -> list[str]:
    import site

    return [p for p in site.getsitepackages() if os.path.isdir(p)]


def run_under_valgrind(label: str, args: list[str], workdir: Path, timeout: float) -> dict:
    xml_path, log_path = workdir / f"{label}.xml", workdir / f"{label}.log"
    env = dict(os.environ)
    env["PYTHONMALLOC"] = "malloc"
    env["PYTHONPATH"] = os.pathsep.join([str(TESTS), str(REPO / "python"), *site_packages()])
    cmd = ["valgrind", *VALGRIND_OPTIONS, "--xml=yes", f"--xml-file={xml_path}", f"--log-file={log_path}", real_python(), *args]
    started = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=REPO, env=env)
    elapsed = time.perf_counter() - started
    result = analyse(xml_path, log_path)
    result.update(
        label=label,
        command=" ".join(["valgrind", *VALGRIND_OPTIONS, "python", *args]),
        exit_code=proc.returncode,
        seconds=round(elapsed, 1),
        stdout_tail=proc.stdout[-600:],
        stderr_tail=proc.stderr[-1500:],
    )
    result["ok"] = proc.returncode == 0 and result["ours_definitely_lost_bytes"] == 0 and not result["ours_errors"]
    return result


def analyse(xml_path: Path, log_path: Path) -> dict:
    root = ET.parse(xml_path).getroot()
    kinds_total: dict[str, int] = {}
    ours: list[dict] = []
    definitely_lost_total = 0
    definitely_lost_ours = 0
    frames_seen_ours = 0
    for err in root.iter("error"):
        kind = err.findtext("kind")
        kinds_total[kind] = kinds_total.get(kind, 0) + 1
        frames = [(fr.findtext("obj") or "", fr.findtext("fn") or "?", fr.findtext("file") or "", fr.findtext("line") or "") for fr in err.iter("frame")]
        mine = any(os.path.basename(obj).endswith(OURS) for obj, *_ in frames)
        frames_seen_ours += mine
        leaked = 0
        xw = err.find("xwhat")
        if xw is not None and xw.findtext("leakedbytes"):
            leaked = int(xw.findtext("leakedbytes"))
        if kind == "Leak_DefinitelyLost":
            definitely_lost_total += leaked
            if mine:
                definitely_lost_ours += leaked
        if mine and kind != "Leak_PossiblyLost" and kind != "Leak_IndirectlyLost":
            ours.append(
                {
                    "kind": kind,
                    "bytes": leaked,
                    "what": (err.findtext("what") or (xw.findtext("text") if xw is not None else "")),
                    "stack": [f"{fn} ({os.path.basename(obj)}{':' + os.path.basename(file) + ':' + line if file else ''})" for obj, fn, file, line in frames[:12]],
                }
            )
    # valgrind's own summary lines, rebuilt from the XML (in XML mode it prints no text summary).
    leaks = {}
    for err in root.iter("error"):
        xw = err.find("xwhat")
        if xw is not None and xw.findtext("leakedbytes"):
            b, n = leaks.get(err.findtext("kind"), (0, 0))
            leaks[err.findtext("kind")] = (b + int(xw.findtext("leakedbytes")), n + int(xw.findtext("leakedblocks") or 0))
    contexts = sum(1 for _ in root.iter("error"))
    counted = sum(int(p.findtext("count")) for p in root.iter("pair")) if root.find("errorcounts") is not None else contexts
    non_leak = {k: v for k, v in kinds_total.items() if not k.startswith("Leak_")}
    summary_lines = [f"ERROR SUMMARY: {counted} errors from {contexts} contexts (non-leak: {non_leak or 'none'})"]
    for kind, name in (("Leak_DefinitelyLost", "definitely lost"), ("Leak_IndirectlyLost", "indirectly lost"), ("Leak_PossiblyLost", "possibly lost")):
        b, n = leaks.get(kind, (0, 0))
        summary_lines.append(f"{name}: {b:,} bytes in {n:,} blocks")
    return {
        "kinds_total": kinds_total,
        "definitely_lost_bytes_total": definitely_lost_total,
        "ours_definitely_lost_bytes": definitely_lost_ours,
        "ours_errors": ours,
        "ours_error_count": len(ours),
        "summary_lines": summary_lines,
    }


def run(cycles: int, cosim_seconds: float, workdir: Path | None = None, timeout: float = 3600) -> list[dict]:
    if shutil.which("valgrind") is None:
        raise RuntimeError("valgrind is not installed (apt-get install valgrind)")
    workdir = Path(workdir or tempfile.mkdtemp(prefix="memcheck_"))
    workdir.mkdir(parents=True, exist_ok=True)
    jobs = [
        ("cycles", ["-m", "conformance.memcheck_driver", "cycles", str(cycles), *map(str, FMUS)]),
        (
            "cosim",
            [
                "-m",
                "hydro_pismc.apps.cosim",
                "--plant",
                str(FMUS[0]),
                "--controller",
                str(FMUS[1]),
                "--payload",
                "10",
                "--h",
                "1e-4",
                "--t-end",
                repr(cosim_seconds),
            ],
        ),
    ]
    with ThreadPoolExecutor(max_workers=2) as pool:  # the two runs in parallel (2 cores)
        futures = [pool.submit(run_under_valgrind, label, args, workdir, timeout) for label, args in jobs]
        results = [f.result() for f in futures]
    results[0]["cycles"] = cycles
    results[1]["cosim_seconds"] = cosim_seconds
    return results


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cycles", type=int, default=10_000)
    ap.add_argument("--cosim-seconds", type=float, default=4.0)
    ap.add_argument("--workdir")
    ap.add_argument("--json")
    args = ap.parse_args(argv)
    results = run(args.cycles, args.cosim_seconds, Path(args.workdir) if args.workdir else None)
    for r in results:
        print(f"{r['label']}: exit {r['exit_code']} in {r['seconds']} s; ours: {r['ours_definitely_lost_bytes']} bytes definitely lost, {r['ours_error_count']} errors; all kinds {r['kinds_total']}")
        for line in r["summary_lines"]:
            print(f"    {line}")
        for e in r["ours_errors"][:5]:
            print(f"  OURS {e['kind']} {e['bytes']} bytes: {e['what']}\n      " + "\n      ".join(e["stack"]))
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1))
    return 0 if all(r["ok"] for r in results) else 1


if __name__ == "__main__":
    raise SystemExit(main())
