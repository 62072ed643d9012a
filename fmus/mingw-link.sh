#!/bin/sh
# The linker of x86_64-pc-windows-gnu builds (see .cargo/config.toml): MinGW-w64's gcc, after one
# edit of the export list (.def) that rustc writes for a DLL. rustc lists every #[no_mangle]
# function of the dependency graph there, fmi-sys's importer-side `callback_log` among them, and
# GNU ld exports everything a .def lists (--exclude-symbols only filters automatic exports; the
# ELF version script fmus/exports.map does not apply to PE). Only fmi2* may leave an FMU.
set -eu
for arg in "$@"; do
    case "$arg" in
        -Wl,*.def)
            def="${arg#-Wl,}"
            if [ -f "$def" ]; then
                sed -i '/^[[:space:]]*"\{0,1\}callback_log"\{0,1\}[[:space:]]*$/d' "$def"
            fi
            ;;
    esac
done
exec "${HYDRO_PISMC_MINGW_GCC:-x86_64-w64-mingw32-gcc}" "$@"
