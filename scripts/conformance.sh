#!/usr/bin/env bash
# The conformance and robustness suite of both FMUs (issue 4): packages them, runs every check and
# writes out/conformance.md (each check, its number of cases, pass/fail, the figures).
#
#   bash scripts/conformance.sh          # fast part (minutes; CI runs the same checks through pytest)
#   bash scripts/conformance.sh --long   # + 10^7 misuse calls, the complete extreme-parameter scan,
#                                        #   the full 4 s closed loop under valgrind, cargo fuzz 60 s/target
#
# setup.sh --test installs valgrind; --long also needs cargo-fuzz (`cargo install cargo-fuzz`), run on the stable
# toolchain with RUSTC_BOOTSTRAP=1 (libFuzzer's -Zsanitizer flags are nightly features).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/setup.sh --test  # valgrind among what it installs
PY=.venv/bin/python
export PYTHONPATH="$PWD/tests${PYTHONPATH:+:$PYTHONPATH}"  # the conformance package
.venv/bin/hydro-pismc package --out dist
"$PY" -m conformance.report "$@" --out out/conformance.md
