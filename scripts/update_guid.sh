#!/usr/bin/env bash
# After editing a modelDescription/*.xml: write the content-hash GUID that build.rs demands.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
for _ in 1 2 3; do
    msg=$(cargo build -p hydro_pismc 2>&1 | grep -o '[^ ]*\.xml: guid is stale; the content hash says guid="{[^}]*}"' | head -1 || true)
    [ -n "$msg" ] || { echo "GUIDs are current"; exit 0; }
    file=${msg%%:*}
    new=$(echo "$msg" | grep -o '{[^}]*}')
    sed -i -E "0,/guid=\"\{[^}]*\}\"/s//guid=\"$new\"/" "$file"
    echo "$file: guid=\"$new\""
done
