#!/usr/bin/env bash
# Installs what is missing (scripts/prerequisites.sh: Debian packages as root, rustup's Windows
# target; --test: what the test suite needs too), creates .venv (python3 -m venv) and installs the
# pinned requirements.txt into it (zig and cargo-zigbuild among them).
# Idempotent: a second run with everything in place does nothing.
#
#   bash scripts/setup.sh [--test]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/prerequisites.sh "$@"

PYTHON="${PYTHON:-python3}"
VENV=.venv
STAMP="$VENV/.requirements.sha256"
want="$(sha256sum requirements.txt | cut -d' ' -f1)"

if [ ! -x "$VENV/bin/python" ]; then
    echo "[setup] creating $VENV with $("$PYTHON" --version)"
    "$PYTHON" -m venv "$VENV"
fi
if [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$want" ]; then
    echo "[setup] $VENV is up to date with requirements.txt"
    exit 0
fi
echo "[setup] installing requirements.txt into $VENV"
"$VENV/bin/python" -m pip install --quiet -r requirements.txt
"$VENV/bin/python" -m pip check
echo "$want" > "$STAMP"
echo "[setup] done"
