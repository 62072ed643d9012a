#!/usr/bin/env bash
# The main command: set up, build and package the FMUs, then the open-loop reference run of the
# plant and the closed-loop study (MODEL.md §8), written to out/ (figures, summary, CSV traces).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/setup.sh
HP=.venv/bin/hydro-pismc  # installed by setup.sh (pip install -e .)

"$HP" package --out dist
mkdir -p out
"$HP" reference --fmu dist/HydraulicManipulator.fmu \
    --png out/plant_open_loop.png --csv out/plant_open_loop.csv
"$HP" contact build --out dist/ContactWall.fmu
"$HP" study --plant dist/HydraulicManipulator.fmu \
    --controller dist/PismcController.fmu --environment dist/ContactWall.fmu --out out
echo "[run] FMUs in dist/, results in out/ (figures, summary.md, summary.csv, runs/)"
