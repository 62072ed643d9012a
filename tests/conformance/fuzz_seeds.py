"""Seed inputs for the cargo-fuzz target fmu_state (fuzz/seeds/fmu_state): real serialized states
of both FMUs in each reachable state, as raw blobs (selector 0/1) and as bare payloads for the
framing mode (selector 2/3). ``python -m conformance.fuzz_seeds fuzz/seeds/fmu_state``"""

from __future__ import annotations

import struct
import sys
from pathlib import Path

from . import table as T
from .child import FMUS
from .capi import Library
from .matrix import drive, profile


def payload(blob: bytes) -> bytes:
    g = struct.unpack_from("<H", blob, 12)[0]
    n = struct.unpack_from("<Q", blob, 14 + g)[0]
    return blob[22 + g : 22 + g + n]


def main(argv=None) -> int:
    out = Path((argv or sys.argv[1:])[0])
    out.mkdir(parents=True, exist_ok=True)
    for index, fmu in enumerate(FMUS):
        lib = Library.open(fmu)
        prof = profile(lib)
        for state in T.REACHABLE:
            case = drive(lib, prof, state)
            blob = case.inst.serialize()
            (out / f"{lib.model_identifier}_{state}_raw").write_bytes(bytes([index]) + blob)
            (out / f"{lib.model_identifier}_{state}_payload").write_bytes(bytes([index + 2]) + payload(blob))
            case.inst.free()
    print(f"wrote {len(list(out.iterdir()))} seeds to {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
