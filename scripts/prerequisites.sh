#!/usr/bin/env bash
# What the build (and, with --test, the test suite) needs beyond Rust, Python 3 and gcc, installed
# when missing: Debian packages (as root; otherwise this stops at once and prints the command to
# run), rustup's Windows target and the standard library's source (rust-src). scripts/setup.sh
# runs it; zig and cargo-zigbuild come pinned
# through requirements.txt into .venv.
#
#   bash scripts/prerequisites.sh          # build: bindgen's libclang, MinGW-w64 for win64
#   bash scripts/prerequisites.sh --test   # + Wine (win64 tests), valgrind (memcheck), rustfmt, clippy
set -euo pipefail

test_too=0
[ "${1:-}" = "--test" ] && test_too=1

# libclang-dev: fmi-sys runs bindgen. gcc-mingw-w64-x86-64: links x86_64-pc-windows-gnu (win64).
# llvm: llvm-strip, which strips the FMI 3.0 twins' aarch64-linux binaries (package --fmi3).
packages=(libclang-dev gcc-mingw-w64-x86-64 llvm)
if [ "$test_too" -eq 1 ]; then
    # wine64: runs the win64 binaries (tests/python/test_platforms.py); valgrind: memcheck tests.
    packages+=(wine64 valgrind)
    # qemu-user and the arm64 runtime: the FMI 3.0 twins' aarch64-linux binaries under
    # qemu-aarch64 (tests/python/test_fmi3_platforms.py).
    packages+=(qemu-user libc6-arm64-cross libgcc-s1-arm64-cross)
fi
if ! python3 -c 'import ensurepip, venv' >/dev/null 2>&1; then
    packages+=(python3-venv)  # Debian's python3 lacks ensurepip without it
fi

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done
if [ "${#missing[@]}" -gt 0 ]; then
    cmd="apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends ${missing[*]}"
    if [ "$(id -u)" -ne 0 ]; then
        echo "[setup] missing Debian packages: ${missing[*]}. Run as root, then this again:" >&2
        echo "    sudo sh -c '$cmd'" >&2
        exit 1
    fi
    echo "[setup] installing Debian packages: ${missing[*]}"
    sh -c "$cmd"
fi

targets=(x86_64-pc-windows-gnu)
# rust-src: the packager builds the FMUs' standard library from source (hydro-pismc package).
components=(rust-src)
[ "$test_too" -eq 1 ] && components+=(rustfmt clippy)
if command -v rustup >/dev/null 2>&1; then
    installed="$(rustup target list --installed)"
    for t in "${targets[@]}"; do
        grep -qx "$t" <<<"$installed" || rustup target add "$t"
    done
    installed="$(rustup component list --installed)"
    for c in "${components[@]}"; do
        grep -qE "^$c(-|\$)" <<<"$installed" || rustup component add "$c"
    done
else
    for t in "${targets[@]}"; do
        [ -d "$(rustc --print sysroot)/lib/rustlib/$t" ] || {
            echo "[setup] the Rust standard library for $t is missing and there is no rustup to add it" >&2
            exit 1
        }
    done
    [ -d "$(rustc --print sysroot)/lib/rustlib/src/rust/library/std" ] || {
        echo "[setup] the standard library's source (rustup component rust-src) is missing and there is no rustup to add it" >&2
        exit 1
    }
fi
