"""One closed-loop run of the plant and controller FMUs through fmpy (hydro_pismc.cosim.run).

    hydro-pismc cosim --law pismc_sign --payload 10 [--h 1e-4] [--t-end 4] \\
        [--master jacobi [--compensate-delay]] [--csv out/sign_10kg.csv] [--plot out/sign_10kg.png] \
        [--environment dist/ContactWall.fmu [--set-environment k=2e5 ...]]

Prints the metrics of ``hydro_pismc.cosim.metrics`` per joint and the wall time; ``--csv``
writes the trace (``hydro_pismc.cosim.write_csv``), ``--plot`` a PNG of the errors and commands.
``--environment`` adds a third unit wired by name (the ContactWall FMU of ``hydro-pismc contact
build``; ``--set-environment NAME=VALUE`` sets its start values) and prints the contact figures
of ``hydro_pismc.cosim.contact_metrics`` too.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..cosim import LAWS, Scenario, contact_metrics, metrics, run, write_csv


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--plant", default="dist/HydraulicManipulator.fmu")
    ap.add_argument("--controller", default="dist/PismcController.fmu")
    ap.add_argument("--law", choices=sorted(LAWS), default="pismc_continuous")
    ap.add_argument("--payload", type=float, default=0.0)
    ap.add_argument("--h", type=float, default=1e-4, help="communication step = controller period")
    ap.add_argument("--t-end", type=float, default=4.0)
    ap.add_argument("--master", choices=("gauss-seidel", "jacobi"), default="gauss-seidel")
    ap.add_argument("--compensate-delay", action="store_true",
                    help="the controller compensates a Jacobi master's one-sample delay (use with --master jacobi)")
    ap.add_argument("--prediction-payload", type=float,
                    help="payload of the model the compensation predicts with (default: the controller's, 10 kg)")
    ap.add_argument("--environment", type=Path, help="a third unit wired by name, e.g. dist/ContactWall.fmu")
    ap.add_argument("--set-environment", action="append", default=[], metavar="NAME=VALUE",
                    help="a start value of the environment (repeatable), e.g. k=2e5")
    ap.add_argument("--plant-interface", choices=("cs", "me"), default="cs",
                    help="me: the plant as Model Exchange, integrated here by fmpy's CVode between samples")
    ap.add_argument("--rtol", type=float, default=1e-8, help="CVode's relative tolerance (--plant-interface me)")
    ap.add_argument("--csv", type=Path, help="write the trace here")
    ap.add_argument("--plot", type=Path, help="write a PNG of errors and commands here")
    args = ap.parse_args(argv)
    controller = {"compensate_delay": True} if args.compensate_delay else {}
    if args.prediction_payload is not None:
        controller["prediction_payload"] = args.prediction_payload
    environment = {}
    for item in args.set_environment:
        name, sep, value = item.partition("=")
        if not sep:
            ap.error(f"--set-environment takes NAME=VALUE, not {item!r}")
        environment[name] = float(value)
    sc = Scenario(law=args.law, payload=args.payload, h=args.h, t_end=args.t_end, master=args.master,
                  controller=controller, environment=environment)
    if args.plant_interface == "me":
        if args.environment is not None:
            ap.error("--environment runs with the Co-Simulation plant only")
        from .. import model_exchange

        r, events = model_exchange.run(args.plant, args.controller, sc, relative_tolerance=args.rtol, progress=True)
        print(f"{'state events':>16}: {events}")
    else:
        r = run(args.plant, args.controller, sc, environment_fmu=args.environment, progress=True)
    m = metrics(r)
    for key, values in m.items():
        print(f"{key:>16}: " + "  ".join(f"{v:10.4g}" for v in values))
    if args.environment is not None and "penetration" in r.environment and "f_normal" in r.environment:
        for key, value in contact_metrics(r).items():
            shown = "  ".join(f"{v:10.4g}" for v in value) if isinstance(value, list) else f"{value}"
            print(f"{key:>28}: {shown}")
    print(f"{'wall time':>16}: {r.wall_time_s:.2f} s ({r.fmu_time_s / r.wall_time_s:.0%} in FMU calls)")
    if args.csv:
        write_csv(r, args.csv)
    if args.plot:
        from .figures import errors_and_commands  # matplotlib only when asked

        errors_and_commands(r, args.plot)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
