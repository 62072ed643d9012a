"""Add a binary built on another machine to a packaged FMU, under the packager's checks.

    hydro-pismc merge dist/HydraulicManipulator.fmu darwin64=libhydraulic_manipulator.dylib
                      [PLATFORM=BINARY ...] [--out OTHER.fmu]

PLATFORM is an FMI 2.0 platform (linux64, win64, darwin64). Each binary must be that platform's
format and machine, carry the FMU's GUID (the same modelDescription.xml it was built from) and
export exactly the 34 fmi2 functions (hydro_pismc.apps.binaries.check); it goes in as
``binaries/<PLATFORM>/<modelIdentifier>.so|.dll|.dylib``, replacing one already there. The
archive is rewritten deterministically (hydro_pismc.apps.package.write_zip) and validated with fmpy;
``--out`` writes a new file instead of replacing the FMU.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import zipfile
from pathlib import Path

from . import binaries
from .. import model_description as mdx
from .package import PackagingError, check_archive, log, write_zip


def merge(fmu: Path, additions: dict[str, Path], out: Path | None = None) -> Path:
    out = out or fmu
    with tempfile.TemporaryDirectory(prefix="merge_") as tmp:
        stage = Path(tmp) / "fmu"
        with zipfile.ZipFile(fmu) as zf:
            zf.extractall(stage)
        md = mdx.parse(stage / "modelDescription.xml")
        for platform, binary in additions.items():
            try:
                b = binaries.check(binary, platform, md.guid)
            except binaries.BinaryError as e:
                raise PackagingError(f"{fmu.name}, {platform}: {e}") from None
            dest = stage / "binaries" / platform / f"{md.model_identifier}{binaries.PLATFORMS[platform][2]}"
            dest.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(binary, dest)
            log(f"{md.model_identifier}: {platform} from {binary} ({b.format} {'/'.join(b.machines)}, "
                f"{len(b.exports)} exports)")
        tmp_out = Path(tmp) / out.name
        write_zip(stage, tmp_out)
        check_archive(tmp_out)
        out.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(tmp_out, out)
    log(f"wrote {out} ({out.stat().st_size} bytes)")
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("fmu", type=Path)
    p.add_argument("binaries", nargs="+", metavar="PLATFORM=BINARY")
    p.add_argument("--out", type=Path)
    args = p.parse_args(argv)
    try:
        additions = {}
        for item in args.binaries:
            platform, sep, path = item.partition("=")
            if not sep or platform not in binaries.PLATFORMS:
                raise PackagingError(f"{item!r}: expected PLATFORM=BINARY, PLATFORM one of {', '.join(binaries.PLATFORMS)}")
            if not Path(path).is_file():
                raise PackagingError(f"{path}: no such file")
            additions[platform] = Path(path)
        merge(args.fmu, additions, args.out)
    except PackagingError as e:
        print(f"[merge] ERROR: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
