#!/usr/bin/env bash
# Installs what is missing (scripts/prerequisites.sh: Debian packages as root, rustup's Windows
# target; --test: what the test suite needs too), creates .venv (python3 -m venv), installs the
# pinned requirements.txt into it (zig and cargo-zigbuild among them, and setuptools, the build
# backend) and then this checkout's Python package, editable (pip install -e .; pyproject.toml):
# the hydro_pismc package of python/ and the command .venv/bin/hydro-pismc.
# Idempotent: a second run with everything in place does nothing.
#
#   bash scripts/setup.sh [--test]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/prerequisites.sh "$@"

PYTHON="${PYTHON:-python3}"
VENV=.venv
STAMP="$VENV/.requirements.sha256"
# The pins, the package's metadata and where it is installed from (an editable install points at
# one checkout: a .venv copied from another must be reinstalled).
want="$({ cat requirements.txt pyproject.toml; pwd; } | sha256sum | cut -d' ' -f1)"

if [ ! -x "$VENV/bin/python" ]; then
    echo "[setup] creating $VENV with $("$PYTHON" --version)"
    "$PYTHON" -m venv "$VENV"
fi
if [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$want" ] && [ -x "$VENV/bin/hydro-pismc" ]; then
    echo "[setup] $VENV is up to date with requirements.txt and pyproject.toml"
    exit 0
fi
echo "[setup] installing requirements.txt into $VENV"
"$VENV/bin/python" -m pip install --quiet -r requirements.txt
# The backend is setuptools from requirements.txt and every dependency is pinned there: no
# build isolation, no dependency resolution, nothing downloaded.
echo "[setup] installing hydro-pismc (pip install -e .) into $VENV"
"$VENV/bin/python" -m pip install --quiet --no-build-isolation --no-deps -e .
"$VENV/bin/python" -m pip check
echo "$want" > "$STAMP"
echo "[setup] done"
