"""Extreme parameter values: every settable Real parameter of an FMU set, alone, to each value of
EXTREMES that its own rules accept, then initialization and a few steps. The FMU must answer
each call in bounded time (a call still running after DEADLINE_S is a hang) and never crash;
whether it accepts or refuses the value is its business.

A watchdog thread notices a hang; the child then reports it and exits, and the parent restarts it
after that case. ``python -m conformance.extremes --json out.json FMU...``
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import threading
import time

from .capi import OK, Library, errors

DEADLINE_S = 5.0
EXTREMES = [5e-324, 1e-300, 1e-30, 1e30, 1e100, 1e200, 1e300, 1.7976931348623157e308, -1e300, -1e30]
STEPS = 20


def cases(lib: Library, values=None, names=None) -> list[tuple[str, float]]:
    params = [v.name for v in lib.variables("Real", "parameter") if v.variability in ("fixed", "tunable")]
    return [(n, x) for n in params if names is None or n in names for x in (values or EXTREMES)]


def child(fmu: str, start: int, out_path: str, values=None, names=None, deadline: float = DEADLINE_S) -> None:
    lib = Library.open(fmu)
    todo = cases(lib, values, names)
    current = {"case": None, "since": None}

    def watchdog():
        while True:
            time.sleep(0.2)
            since = current["since"]
            if since is not None and time.perf_counter() - since > deadline:
                with open(out_path, "a") as f:
                    f.write(json.dumps({"index": current["index"], "case": current["case"], "result": "hang", "call": current["call"]}) + "\n")
                os._exit(3)

    threading.Thread(target=watchdog, daemon=True).start()
    with open(out_path, "a") as f:
        for index in range(start, len(todo)):
            name, value = todo[index]
            current.update(index=index, case=[name, value])
            inst = lib.instantiate("extreme")

            def call(function, *args):
                current.update(call=function, since=time.perf_counter())
                status = inst.call(function, *args)
                current["since"] = None
                return status

            inst.call("fmi2SetupExperiment", 0, 0.0, 0.0, 0, 0.0)
            current.update(call="fmi2SetReal", since=time.perf_counter())
            accepted = inst.set_reals({name: value}) == OK
            current["since"] = None
            call("fmi2EnterInitializationMode")
            initialized = call("fmi2ExitInitializationMode") == OK
            steps = 0
            if initialized:
                for k in range(STEPS):
                    if call("fmi2DoStep", k * 1e-4, 1e-4, 1) != OK:
                        break
                    steps += 1
            result = "refused" if not accepted else "initialization refused" if not initialized else f"{steps} steps"
            why = errors(inst.log)[-1:] if not initialized or steps < STEPS else []
            inst.free()
            f.write(json.dumps({"index": index, "case": [name, value], "result": result, "why": why}) + "\n")
            f.flush()


def run(fmu: str, out_path: str, values=None, names=None, deadline: float = DEADLINE_S) -> list[dict]:
    """Runs the child until every case is answered (restarting it after a hang or crash)."""
    if os.path.exists(out_path):
        os.remove(out_path)
    spec = json.dumps({"values": values, "names": names, "deadline": deadline})
    n = len(cases(Library.open(fmu), values, names))
    start = 0
    results = []
    while start < n:
        proc = subprocess.run(
            [sys.executable, "-m", "conformance.extremes", "--child", str(fmu), str(start), out_path, spec],
            capture_output=True,
            text=True,
            cwd=os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
        )
        lines = [json.loads(x) for x in open(out_path)] if os.path.exists(out_path) else []
        done = {r["index"] for r in lines}
        if proc.returncode not in (0, 3):
            # a crash: the first case without an answer is the culprit
            missing = min(set(range(start, n)) - done)
            with open(out_path, "a") as f:
                name, value = cases(Library.open(fmu), values, names)[missing]
                f.write(json.dumps({"index": missing, "case": [name, value], "result": f"crash (exit {proc.returncode})", "stderr": proc.stderr[-2000:]}) + "\n")
            done.add(missing)
        start = max(done) + 1 if done else n
    results = [json.loads(x) for x in open(out_path)]
    return results


def main(argv=None) -> int:
    if argv is None:
        argv = sys.argv[1:]
    if argv and argv[0] == "--child":
        spec = json.loads(argv[4])
        child(argv[1], int(argv[2]), argv[3], spec["values"], spec["names"], spec["deadline"])
        return 0
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("fmus", nargs="+")
    ap.add_argument("--json")
    ap.add_argument("--deadline", type=float, default=DEADLINE_S)
    args = ap.parse_args(argv)
    allr = []
    for fmu in args.fmus:
        res = run(fmu, f"/tmp/extremes_{os.getpid()}_{os.path.basename(fmu)}.jsonl", deadline=args.deadline)
        for r in res:
            r["fmu"] = os.path.basename(fmu)
        allr += res
    bad = [r for r in allr if r["result"] == "hang" or r["result"].startswith("crash")]
    for r in bad:
        print(f"{r['fmu']}: {r['case'][0]} = {r['case'][1]!r}: {r['result']} in {r.get('call', '?')}")
    print(f"{len(allr)} cases, {len(bad)} hangs or crashes")
    if args.json:
        json.dump(allr, open(args.json, "w"), indent=1)
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
