"""One closed-loop run of the plant and controller FMUs through fmpy (hydro_pismc.cosim.run).

    hydro-pismc cosim --law pismc_sign --payload 10 [--h 1e-4] [--t-end 4] \\
        [--master jacobi [--compensate-delay]] [--csv out/sign_10kg.csv] [--plot out/sign_10kg.png]

Prints the metrics of ``hydro_pismc.cosim.metrics`` per joint and the wall time; ``--csv``
writes the trace (``hydro_pismc.cosim.write_csv``), ``--plot`` a PNG of the errors and commands.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..cosim import LAWS, Scenario, metrics, run, write_csv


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
    ap.add_argument("--csv", type=Path, help="write the trace here")
    ap.add_argument("--plot", type=Path, help="write a PNG of errors and commands here")
    args = ap.parse_args(argv)
    controller = {"compensate_delay": True} if args.compensate_delay else {}
    if args.prediction_payload is not None:
        controller["prediction_payload"] = args.prediction_payload
    sc = Scenario(law=args.law, payload=args.payload, h=args.h, t_end=args.t_end, master=args.master,
                  controller=controller)
    r = run(args.plant, args.controller, sc, progress=True)
    m = metrics(r)
    for key, values in m.items():
        print(f"{key:>16}: " + "  ".join(f"{v:10.4g}" for v in values))
    print(f"{'wall time':>16}: {r.wall_time_s:.2f} s ({r.fmu_time_s / r.wall_time_s:.0%} in FMU calls)")
    if args.csv:
        write_csv(r, args.csv)
    if args.plot:
        from .figures import errors_and_commands  # matplotlib only when asked

        errors_and_commands(r, args.plot)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
