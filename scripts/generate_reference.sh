#!/usr/bin/env bash
# Regenerates the committed reference CSV of the plant's open-loop run,
# tests/data/hydraulic_manipulator_open_loop.csv (see python/hydro_pismc/reference.py for the run).
# Only do this when the plant's physics is meant to change, and say so in the commit.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/setup.sh
PY=.venv/bin/python
export PYTHONPATH="$PWD/python${PYTHONPATH:+:$PYTHONPATH}"
"$PY" -m hydro_pismc.package --out dist --only HydraulicManipulator
"$PY" -m hydro_pismc.reference --fmu dist/HydraulicManipulator.fmu \
    --csv tests/data/hydraulic_manipulator_open_loop.csv
