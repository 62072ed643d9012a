"""Every packaged FMU's metadata (issue 17): the model.png icon at the archive root, copyright and
license (the crate's), generationTool, generationDateAndTime from the commit date of HEAD, and
the packaged modelDescription.xml being the committed one plus exactly those two attributes.

The expected values are computed here independently of the packager: the date through git's own
formatting, the license from Cargo.toml, the PNG decoded by hand and by Pillow.
"""

from __future__ import annotations

import io
import os
import re
import struct
import subprocess
import sys
import tomllib
import zipfile
import zlib
from pathlib import Path
from xml.sax.saxutils import quoteattr

import pytest
from conftest import REPO

from hydro_pismc.apps import icon, package

DIST = REPO / "dist"
MODELS = ["HydraulicManipulator", "PismcController", "PassThroughPlant", "PassThroughController"]
STAMP = re.compile(rb'(\s+)generationTool="[^"]*"\1generationDateAndTime="[^"]*"')


def _fmu(model: str) -> Path:
    fmu = DIST / f"{model}.fmu"
    if not fmu.is_file():
        pytest.fail(f"{fmu} missing: bash scripts/test.sh (or .venv/bin/hydro-pismc package) packages first")
    return fmu


def _read(model: str, name: str) -> bytes:
    with zipfile.ZipFile(_fmu(model)) as zf:
        return zf.read(name)


def _git_head_date() -> str:
    """HEAD's committer date in UTC, formatted by git itself."""
    return subprocess.run(
        ["git", "-C", str(REPO), "show", "-s", "--format=%cd", "--date=format-local:%Y-%m-%dT%H:%M:%SZ", "HEAD"],
        capture_output=True, text=True, check=True, env={**os.environ, "TZ": "UTC"},
    ).stdout.strip()


def _head_date() -> str:
    """The date dist/ should carry: SOURCE_DATE_EPOCH if the packaging ran with it, else HEAD's."""
    if "SOURCE_DATE_EPOCH" in os.environ:
        from datetime import datetime, timezone

        return datetime.fromtimestamp(int(os.environ["SOURCE_DATE_EPOCH"]), timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    return _git_head_date()


def _cargo(path: Path) -> dict:
    with path.open("rb") as f:
        return tomllib.load(f)["package"]


def decode_png(data: bytes) -> tuple[int, int, list[bytes]]:
    """(width, height, rows of RGBA bytes) of an 8-bit RGBA, non-interlaced PNG, every CRC checked
    and every filter type (0-4) undone."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG signature"
    pos, chunks = 8, []
    while pos < len(data):
        (length,) = struct.unpack_from(">I", data, pos)
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + length]
        (crc,) = struct.unpack_from(">I", data, pos + 8 + length)
        assert crc == zlib.crc32(kind + body), f"bad CRC in {kind!r}"
        chunks.append((kind, body))
        pos += 12 + length
    assert chunks[0][0] == b"IHDR" and chunks[-1][0] == b"IEND"
    w, h, depth, colour, compression, filtering, interlace = struct.unpack(">IIBBBBB", chunks[0][1])
    assert (depth, colour, compression, filtering, interlace) == (8, 6, 0, 0, 0), "expected 8-bit RGBA, not interlaced"
    raw = zlib.decompress(b"".join(body for kind, body in chunks if kind == b"IDAT"))
    stride = 4 * w
    assert len(raw) == h * (1 + stride)
    rows, prev = [], bytes(stride)
    for y in range(h):
        f, line = raw[y * (1 + stride)], bytearray(raw[y * (1 + stride) + 1 : (y + 1) * (1 + stride)])
        for i in range(stride):
            a = line[i - 4] if i >= 4 else 0
            b = prev[i]
            c = prev[i - 4] if i >= 4 else 0
            if f == 1:
                line[i] = (line[i] + a) & 0xFF
            elif f == 2:
                line[i] = (line[i] + b) & 0xFF
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 0xFF
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 0xFF
            else:
                assert f == 0, f"filter type {f}"
        rows.append(bytes(line))
        prev = line
    return w, h, rows


@pytest.mark.parametrize("model", MODELS)
def test_model_png_is_a_valid_icon_that_is_not_blank(model):
    png = _read(model, "model.png")
    w, h, rows = decode_png(png)
    assert (w, h) == (icon.SIZE, icon.SIZE) == (256, 256)
    pixels = {row[i : i + 4] for row in rows for i in range(0, len(row), 4)}
    assert len(pixels) >= 2, "a blank icon"
    assert rows[0][:4] == b"\0\0\0\0" and rows[h // 2][4 * (w // 2) + 3] == 255  # clear corner, opaque middle
    # Pillow, an independent decoder, reads the same pixels.
    from PIL import Image

    with Image.open(io.BytesIO(png)) as im:
        assert (im.format, im.mode, im.size) == ("PNG", "RGBA", (w, h))
        assert im.tobytes() == b"".join(rows)


@pytest.mark.parametrize("model", MODELS)
def test_model_png_is_the_icon_module_s_deterministic_drawing(model):
    assert _read(model, "model.png") == icon.icon(model) == icon.icon(model)


def test_each_fmu_has_its_own_icon():
    assert len({icon.icon(m) for m in MODELS}) == len(MODELS)


@pytest.mark.parametrize("model", MODELS)
def test_model_png_sits_at_the_archive_root(model):
    with zipfile.ZipFile(_fmu(model)) as zf:
        names = zf.namelist()
        info = zf.getinfo("model.png")
    assert "model.png" in names
    assert info.date_time == package.ZIP_TIME and (info.external_attr >> 16) & 0o777 == 0o644


@pytest.mark.parametrize("model", MODELS)
def test_fmpy_reads_generation_date_copyright_license_and_tool(model):
    from fmpy import read_model_description

    md = read_model_description(str(_fmu(model)))
    date = _head_date()
    assert md.generationDateAndTime == date, "dist/ is older than HEAD: repackage (bash scripts/test.sh does)"
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", md.generationDateAndTime)
    license_ = _cargo(REPO / "Cargo.toml")["license"]
    assert license_ == "MIT OR Apache-2.0"
    assert md.license == license_
    assert md.license == _cargo(REPO / "fmus" / package.mdx.crate_dir_name(model) / "Cargo.toml")["license"]
    assert md.copyright == "Copyright 2026 hydro-pismc"
    rustc = subprocess.run(["rustc", "--version"], capture_output=True, text=True, check=True, cwd=REPO).stdout.strip()
    version = _cargo(REPO / "Cargo.toml")["version"]
    assert md.generationTool == (
        f"hydro-pismc {version} packager (hydro_pismc.apps.package): modelDescription.xml generated by build.rs from src/fmus/*/interface.rs, binaries by {rustc}"
    )


@pytest.mark.parametrize("model", MODELS)
def test_fmpy_info_shows_the_generation_date(model):
    proc = subprocess.run([sys.executable, "-m", "fmpy.cli", "info", str(_fmu(model))], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert re.search(rf"Generation Date\s+{re.escape(_head_date())}\n", proc.stdout), proc.stdout


@pytest.mark.parametrize("model", MODELS)
def test_packaged_xml_is_the_committed_xml_plus_the_two_attributes(model):
    """The packaged bytes minus one run `<ws>generationTool="…"<ws>generationDateAndTime="…"`,
    placed right after the license attribute, are the committed file byte for byte; so the GUID
    (the committed text's hash, build.rs) still names the interface, and the binary carries it."""
    from fmpy import read_model_description

    packaged = _read(model, "modelDescription.xml")
    committed = (REPO / "modelDescription" / f"{model}.xml").read_bytes()
    assert b"generationTool" not in committed and b"generationDateAndTime" not in committed
    stamps = list(STAMP.finditer(packaged))
    assert len(stamps) == 1
    s = stamps[0]
    assert packaged[: s.start()] + packaged[s.end() :] == committed
    assert packaged[: s.start()].endswith(b'license="MIT OR Apache-2.0"')
    # The values in that run are the ones fmpy reads (written as XML attribute literals).
    md = read_model_description(str(_fmu(model)))
    ws = s.group(1).decode()
    expected = f"{ws}generationTool={quoteattr(md.generationTool)}{ws}generationDateAndTime={quoteattr(md.generationDateAndTime)}"
    assert s.group(0).decode() == expected
    assert md.guid.encode() in _read(model, f"binaries/linux64/{model}.so")


@pytest.mark.parametrize("model", MODELS)
def test_documentation_page_names_copyright_license_and_date(model):
    page = _read(model, "documentation/index.html").decode("utf-8")
    assert f"Copyright 2026 hydro-pismc. License: MIT OR Apache-2.0.\nGenerated {_head_date()} by hydro-pismc" in page


# The packager's pieces, without a build.


def test_source_date_epoch_wins_and_must_be_whole_seconds(tmp_path):
    assert package.source_date_epoch(REPO, {"SOURCE_DATE_EPOCH": "1797453118"}) == 1797453118
    assert package.generation_date(1797453118) == "2026-12-16T20:31:58Z"
    assert package.generation_date(0) == "1970-01-01T00:00:00Z"
    for bad in ("", "1.5", "-1", "now"):
        with pytest.raises(package.PackagingError, match="SOURCE_DATE_EPOCH"):
            package.source_date_epoch(REPO, {"SOURCE_DATE_EPOCH": bad})


def test_source_date_epoch_is_the_head_commit_date_in_a_checkout():
    env = {k: v for k, v in os.environ.items() if k != "SOURCE_DATE_EPOCH"}
    assert package.generation_date(package.source_date_epoch(REPO, env)) == _git_head_date()


def test_outside_a_checkout_the_packager_refuses_without_source_date_epoch(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "SOURCE_DATE_EPOCH"}
    # Neither a directory outside any git repository nor one inside someone else's checkout.
    for where in (tmp_path, REPO / "python"):
        with pytest.raises(package.PackagingError, match="not a git checkout.*set SOURCE_DATE_EPOCH"):
            package.source_date_epoch(where, env)


ONE_LINE = b'<?xml version="1.0" encoding="UTF-8"?>\n<fmiModelDescription fmiVersion="2.0" description="a &gt; b" license="MIT" variableNamingConvention="flat">\n  <CoSimulation modelIdentifier="X"/>\n</fmiModelDescription>\n'
MULTI_LINE = b'<fmiModelDescription\n  fmiVersion="2.0"\n  license="MIT"\n  numberOfEventIndicators="0">\n  <ModelVariables license="not this one"/>\n</fmiModelDescription>\n'


def test_stamp_inserts_after_license_in_the_file_s_own_layout():
    assert package.stamp(ONE_LINE, 'a "tool" & co', "1970-01-01T00:00:00Z") == ONE_LINE.replace(
        b'license="MIT"', b'license="MIT" generationTool=\'a "tool" &amp; co\' generationDateAndTime="1970-01-01T00:00:00Z"'
    )
    assert package.stamp(MULTI_LINE, "t", "d") == MULTI_LINE.replace(
        b'  license="MIT"\n', b'  license="MIT"\n  generationTool="t"\n  generationDateAndTime="d"\n'
    )


def test_stamp_refuses_a_committed_xml_that_already_has_them_or_lacks_a_license():
    with pytest.raises(package.PackagingError, match="generationTool is written by the packager"):
        package.stamp(ONE_LINE.replace(b'license="MIT"', b'license="MIT" generationTool="x"'), "t", "d")
    with pytest.raises(package.PackagingError, match="generationDateAndTime is written by the packager"):
        package.stamp(MULTI_LINE.replace(b'  license', b'  generationDateAndTime="x"\n  license'), "t", "d")
    with pytest.raises(package.PackagingError, match="no license attribute"):
        package.stamp(ONE_LINE.replace(b' license="MIT"', b""), "t", "d")


def test_packaging_with_source_date_epoch_dates_the_fmu_by_it(tmp_path):
    """An end-to-end run (one small FMU, linux64 only): the date is SOURCE_DATE_EPOCH's, and only
    the date differs from the same FMU packaged without it."""
    env = {**os.environ, "PYTHONPATH": str(REPO / "python"), "SOURCE_DATE_EPOCH": "0"}
    runs = {}
    for name, run_env in (("epoch", env), ("head", {k: v for k, v in env.items() if k != "SOURCE_DATE_EPOCH"})):
        out = tmp_path / name
        proc = subprocess.run(
            [sys.executable, "-m", "hydro_pismc.apps.package", "--out", str(out), "--only", "PassThroughPlant",
             "--platforms", "linux64"],
            cwd=REPO, env=run_env, capture_output=True, text=True,
        )
        assert proc.returncode == 0, proc.stdout + proc.stderr
        with zipfile.ZipFile(out / "PassThroughPlant.fmu") as zf:
            runs[name] = {n: zf.read(n) for n in zf.namelist()}
    epoch, head = runs["epoch"], runs["head"]
    assert b'generationDateAndTime="1970-01-01T00:00:00Z"' in epoch["modelDescription.xml"]
    date = _git_head_date().encode()
    assert epoch["modelDescription.xml"].replace(b"1970-01-01T00:00:00Z", date) == head["modelDescription.xml"]
    assert {n for n in epoch if epoch[n] != head[n]} == {"modelDescription.xml", "documentation/index.html"}
