#!/usr/bin/env bash
# The main command: set up, build and package the FMUs, then the open-loop reference run of the
# plant and the closed-loop study (MODEL.md §8), written to out/ (figures, summary, CSV traces).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/setup.sh
PY=.venv/bin/python
export PYTHONPATH="$PWD/python${PYTHONPATH:+:$PYTHONPATH}"

"$PY" -m hydro_pismc.package --out dist
mkdir -p out
"$PY" -m hydro_pismc.reference --fmu dist/HydraulicManipulator.fmu \
    --png out/plant_open_loop.png --csv out/plant_open_loop.csv
"$PY" -m hydro_pismc.study --plant dist/HydraulicManipulator.fmu \
    --controller dist/PismcController.fmu --out out
echo "[run] FMUs in dist/, results in out/ (figures, summary.md, summary.csv, runs/)"
