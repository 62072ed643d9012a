#!/usr/bin/env bash
# The main command: set up, build and package the FMUs, then the open-loop reference run of the
# plant, written to out/ (plot and CSV). The closed-loop study will be added here.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/setup.sh
PY=.venv/bin/python
export PYTHONPATH="$PWD/python${PYTHONPATH:+:$PYTHONPATH}"

"$PY" -m hydro_pismc.package --out dist
mkdir -p out
"$PY" -m hydro_pismc.reference --fmu dist/HydraulicManipulator.fmu \
    --png out/plant_open_loop.png --csv out/plant_open_loop.csv
echo "[run] FMUs in dist/, results in out/"
