#!/usr/bin/env bash
# Regenerates the committed reference CSV of the plant's open-loop run,
# tests/data/hydraulic_manipulator_open_loop.csv (see python/hydro_pismc/apps/reference.py for the run).
# Only do this when the plant's physics is meant to change, and say so in the commit.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/setup.sh
HP=.venv/bin/hydro-pismc  # installed by setup.sh (pip install -e .)
"$HP" package --out dist --only HydraulicManipulator
"$HP" reference --fmu dist/HydraulicManipulator.fmu \
    --csv tests/data/hydraulic_manipulator_open_loop.csv
