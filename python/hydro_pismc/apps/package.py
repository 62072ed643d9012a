"""Build and package every FMU of the workspace.

    hydro-pismc package [--profile release|debug] [--out dist] [--only ID ...]
                        [--platforms linux64 win64]
    hydro-pismc package --fmi3 [--only ID ...]   # the FMI 3.0 twins: <out>/fmi3/<id>.fmu
                                                # (x86_64-linux, x86_64-windows, aarch64-linux)

For each ``modelDescription/<modelIdentifier>.xml`` whose crate ``fmus/<snake_case id>/`` exists
(an XML without its crate yet is skipped, with a note), this

1. builds the cdylib for every FMI platform (default both): linux64 with ``cargo zigbuild
   --target x86_64-unknown-linux-gnu.2.17`` (zig and cargo-zigbuild from requirements.txt, so the
   binary needs nothing newer than GLIBC_2.17), win64 with ``cargo build --target
   x86_64-pc-windows-gnu`` (MinGW-w64, see .cargo/config.toml);
2. keeps the full binary, debug info included, in ``<out>/debug/<platform>/`` (for crash
   reports) and strips the copy that goes into the FMU;
3. checks each binary (hydro_pismc.apps.binaries): the platform's format and machine, the XML's GUID
   (a stale binary fails here, not in a user's tool), exactly the 34 fmi2 functions in the
   ELF/PE export table, and for linux64 no GLIBC symbol version newer than 2.17;
4. stages ``modelDescription.xml`` (the committed XML with ``generationTool`` and
   ``generationDateAndTime`` added, below), ``model.png`` (the icon, hydro_pismc.apps.icon) and
   ``binaries/<platform>/<modelIdentifier>.so|.dll`` (no ``lib`` prefix), runs the model's
   reference run on the staged FMU through fmpy and writes ``documentation/reference_run.png``
   and ``documentation/index.html`` (the hand-written part comes from
   ``python/hydro_pismc/apps/docs/<modelIdentifier>.html``, the variable table from the XML);
5. zips it to ``<out>/<modelIdentifier>.fmu`` deterministically (sorted entries, fixed
   timestamps and permissions), and validates the result with fmpy.

The committed ``modelDescription/<modelIdentifier>.xml`` is what build.rs generates from the
FMU's interface declaration (``src/fmus/*/interface.rs``; ``tests/model_descriptions.rs`` keeps
the two equal); its GUID is the content hash of exactly that text, so the GUID identifies the
interface. What
describes one packaging run is added by the packager to the packaged copy only, right after the
``license`` attribute: ``generationTool`` (this packager, the crate version and ``rustc
--version``, the compiler of the binaries) and ``generationDateAndTime``, the time of the sources:
``SOURCE_DATE_EPOCH`` if set (https://reproducible-builds.org/specs/source-date-epoch/), else the
commit date of HEAD (``git log -1 --format=%ct``; a dirty work tree is still dated by HEAD), in
UTC. Outside a git checkout and without ``SOURCE_DATE_EPOCH`` the packager refuses (a date from
file times would make the bytes depend on how the sources were copied). Neither attribute is
part of the GUID: the packaged XML minus that one inserted run of text is the committed file,
byte for byte, and the same commit and toolchain give the same FMU bytes.

A binary built elsewhere (darwin64 from a macOS user's own cargo build) is added to an FMU with
``hydro-pismc merge``, under the same checks.

Any failure stops the run with a non-zero exit status and says what failed.
"""

from __future__ import annotations

import argparse
import ctypes
import hashlib
import html
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib
import xml.etree.ElementTree as ET
import zipfile
from collections.abc import Mapping
from datetime import datetime, timezone
from pathlib import Path
from xml.sax.saxutils import quoteattr

from .. import model_description as mdx
from . import REPO, binaries, icon, tables
from .reference import REFERENCE_RUNS

DOCS = Path(__file__).resolve().parent / "docs"
# How each FMI platform is built here: cargo's target, the target given to cargo (zigbuild's
# glibc suffix), whether cargo-zigbuild links it, the strip tool (Debian's binutils).
BUILDS = {
    "linux64": ("x86_64-unknown-linux-gnu", "x86_64-unknown-linux-gnu.2.17", True, "strip"),
    "win64": ("x86_64-pc-windows-gnu", "x86_64-pc-windows-gnu", False, "x86_64-w64-mingw32-strip"),
}
# The FMUs' binaries link a standard library compiled from source (rustup's rust-src) without
# its backtrace symbolizer (gimli, addr2line, object, miniz_oxide: about 180 KB of every binary).
# A panic never leaves the binary (the FMI layer catches it and returns fmi2Error with a logged
# message), so the symbolizer would only ever print a RUST_BACKTRACE to the host's stderr; such a
# trace now shows addresses, which the unstripped copies in dist/debug resolve. This keeps each
# FMU under 0.5 MB. -Zbuild-std is unstable: RUSTC_BOOTSTRAP=1 enables it on the same stable
# toolchain that builds and tests everything else, rather than a second, nightly compiler.
BUILD_STD = ["-Zbuild-std=std,panic_unwind", "-Zbuild-std-features=panic-unwind"]
# Their own target directory: a standard library built from source does not mix with rustup's
# in one directory (every alternation would rebuild every crate).
FMU_TARGET_DIR = Path("target") / "fmu"
# 1980-01-01 00:00:00, the earliest time a zip entry can carry.
ZIP_TIME = (1980, 1, 1, 0, 0, 0)


class PackagingError(RuntimeError):
    pass


def log(msg: str) -> None:
    print(f"[package] {msg}", flush=True)


def check_platform() -> None:
    if not (sys.platform.startswith("linux") and platform.machine() in ("x86_64", "AMD64")):
        raise PackagingError(
            f"the FMUs are built on Linux x86_64 (for {', '.join(BUILDS)}); this is {sys.platform}/{platform.machine()}"
        )


def cargo_env(fmi_platform: str) -> dict[str, str]:
    """The environment of the cargo build for one platform."""
    env = dict(os.environ)
    env["RUSTC_BOOTSTRAP"] = "1"  # for BUILD_STD only
    # cargo-zigbuild and zig (PyPI's ziglang, `python -m ziglang`) come from this interpreter's venv.
    env["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), env.get("PATH", "")])
    if fmi_platform == "win64":
        # fmi-sys runs bindgen (libclang) for the target; it needs the MinGW gcc's own headers.
        var = "BINDGEN_EXTRA_CLANG_ARGS_x86_64_pc_windows_gnu"
        if var not in env:
            gcc = shutil.which("x86_64-w64-mingw32-gcc")
            if gcc is None:
                raise PackagingError("x86_64-w64-mingw32-gcc not found: run bash scripts/setup.sh")
            inc = subprocess.run([gcc, "-print-file-name=include"], capture_output=True, text=True, check=True)
            env[var] = f"-I{inc.stdout.strip()}"
    return env


def crate_for(md: mdx.ModelDescription, repo: Path = REPO) -> tuple[str, Path] | None:
    """(cargo package name, crate dir), or None if fmus/<snake_case id>/Cargo.toml does not exist."""
    crate_dir = repo / "fmus" / mdx.crate_dir_name(md.model_identifier)
    manifest = crate_dir / "Cargo.toml"
    if not manifest.is_file():
        return None
    with manifest.open("rb") as f:
        meta = tomllib.load(f)
    try:
        name = meta["package"]["name"]
    except KeyError:
        raise PackagingError(f"{manifest}: no [package] name") from None
    return name, crate_dir


def crate_license(crate_dir: Path) -> str | None:
    """The ``license`` of a crate's Cargo.toml (None if it has none)."""
    with (crate_dir / "Cargo.toml").open("rb") as f:
        return tomllib.load(f).get("package", {}).get("license")


def check_legal(md: mdx.ModelDescription, crate_dir: Path) -> None:
    """The committed XML carries a copyright and the crate's own license, verbatim."""
    if not md.attributes.get("copyright"):
        raise PackagingError(f"{md.path}: no copyright attribute on <fmiModelDescription>")
    want = crate_license(crate_dir)
    if md.attributes.get("license") != want:
        raise PackagingError(
            f"{md.path}: license={md.attributes.get('license')!r}, but {crate_dir / 'Cargo.toml'} says license = {want!r}"
        )


def source_date_epoch(repo: Path = REPO, env: Mapping[str, str] | None = None) -> int:
    """When the sources are dated, in seconds since 1970 (UTC): SOURCE_DATE_EPOCH if set, else
    the commit date of HEAD of `repo`'s own git checkout."""
    env = os.environ if env is None else env
    if "SOURCE_DATE_EPOCH" in env:
        value = env["SOURCE_DATE_EPOCH"]
        if not re.fullmatch(r"[0-9]+", value):
            raise PackagingError(f"SOURCE_DATE_EPOCH={value!r} is not a whole number of seconds since 1970")
        return int(value)
    refuse = (f"{repo} is not a git checkout (or git is missing), so there is no commit date to put in "
              "generationDateAndTime: set SOURCE_DATE_EPOCH (seconds since 1970, UTC)")
    try:
        top = subprocess.run(["git", "-C", str(repo), "rev-parse", "--show-toplevel"],
                             capture_output=True, text=True, env={**env, "LC_ALL": "C"})
        if top.returncode != 0 or Path(top.stdout.strip()).resolve() != repo.resolve():
            raise PackagingError(refuse)  # not a checkout, or a directory inside another one
        log_ = subprocess.run(["git", "-C", str(repo), "log", "-1", "--format=%ct", "HEAD"],
                              capture_output=True, text=True, env={**env, "LC_ALL": "C"})
    except FileNotFoundError:
        raise PackagingError(refuse) from None
    if log_.returncode != 0 or not re.fullmatch(r"[0-9]+", log_.stdout.strip()):
        raise PackagingError(refuse + f" ({log_.stderr.strip() or 'no commit'})")
    return int(log_.stdout.strip())


def generation_date(epoch: int) -> str:
    """xs:dateTime in UTC, to the second: 2026-12-16T20:31:58Z."""
    return datetime.fromtimestamp(epoch, timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def generation_tool(repo: Path = REPO) -> str:
    """What made the FMU: this packager at the crate's version, around the XML build.rs generates
    from the interface declarations, and
    the compiler of its binaries (cargo's rustc: $RUSTC, else rustc as seen from the build's
    working directory, so a rust-toolchain file applies as it does to cargo)."""
    with (repo / "Cargo.toml").open("rb") as f:
        version = tomllib.load(f)["package"]["version"]
    rustc = os.environ.get("RUSTC", "rustc")
    try:
        proc = subprocess.run([rustc, "--version"], capture_output=True, text=True, cwd=repo,
                              env=cargo_env("linux64"))
    except FileNotFoundError:
        raise PackagingError(f"{rustc} not found: install Rust through rustup") from None
    if proc.returncode != 0 or not proc.stdout.startswith("rustc "):
        raise PackagingError(f"{rustc} --version failed: {proc.stderr.strip()}")
    return (f"hydro-pismc {version} packager (hydro_pismc.apps.package): modelDescription.xml generated by build.rs "
            f"from src/fmus/*/interface.rs, "
            f"binaries by {proc.stdout.strip()}")


# The start tag of the root element: attributes in double quotes (a value may hold '>').
ROOT_TAG = re.compile(r'<fmiModelDescription(?:\s+[\w:.-]+\s*=\s*"[^"]*")*\s*/?>')
LICENSE_ATTRIBUTE = re.compile(r'(\s+)license\s*=\s*"[^"]*"')
STAMPED = ("generationTool", "generationDateAndTime")


def stamp(xml: bytes, tool: str, date: str) -> bytes:
    """The packaged modelDescription.xml: the committed bytes with ``generationTool`` and
    ``generationDateAndTime`` inserted right after the root's ``license`` attribute, each after
    the same whitespace that precedes ``license`` (one attribute a line stays so). Nothing else
    changes: the GUID, a hash of the committed text, still names this interface."""
    text = xml.decode("utf-8")
    root = ROOT_TAG.search(text)
    if root is None:
        raise PackagingError("no <fmiModelDescription ...> start tag with double-quoted attributes")
    before = ET.fromstring(xml).attrib
    for name in STAMPED:
        if name in before:
            raise PackagingError(f"{name} is written by the packager; remove it from the committed XML")
    lic = LICENSE_ATTRIBUTE.search(text, root.start(), root.end())
    if lic is None:
        raise PackagingError("no license attribute on <fmiModelDescription>")
    ws = lic.group(1)
    inserted = f"{ws}generationTool={quoteattr(tool)}{ws}generationDateAndTime={quoteattr(date)}"
    out = (text[: lic.end()] + inserted + text[lic.end() :]).encode("utf-8")
    after = ET.fromstring(out).attrib
    if after != {**before, "generationTool": tool, "generationDateAndTime": date}:
        raise PackagingError("stamping changed more than generationTool and generationDateAndTime")
    return out


def cargo_build(package: str, crate_dir: Path, profile: str, fmi_platform: str = "linux64", repo: Path = REPO,
                features: tuple[str, ...] = (), target_dir: Path = FMU_TARGET_DIR,
                build: tuple | None = None, suffix: str | None = None) -> Path:
    """Build one cdylib for one FMI platform and return the shared library cargo produced
    (``features``: the crate's, e.g. ``fmi3`` for the FMI 3.0 twin, in its own ``target_dir``;
    ``build`` and ``suffix``: a platform BUILDS does not have, e.g. BUILDS3's aarch64-linux)."""
    triple, cargo_target, zig, _ = build or BUILDS[fmi_platform]
    suffix = suffix or binaries.PLATFORMS[fmi_platform][2]
    cmd = ["cargo", "zigbuild" if zig else "build", "--target", cargo_target, "-p", package,
           *(["--features", ",".join(features)] if features else []),
           *BUILD_STD, "--target-dir", str(repo / target_dir),
           "--manifest-path", str(repo / "Cargo.toml"), "--message-format=json-render-diagnostics"]
    if profile == "release":
        cmd.insert(2, "--release")
    if zig:
        if shutil.which("cargo-zigbuild", path=cargo_env(fmi_platform)["PATH"]) is None:
            raise PackagingError("cargo-zigbuild not found: run bash scripts/setup.sh (requirements.txt pins it)")
    # zig reports its own include directories relative to the working directory when they lie
    # under it (.venv/...), and cargo-zigbuild hands them to bindgen, which runs elsewhere: so
    # cargo runs from target/, which is outside .venv.
    cwd = repo / "target"
    cwd.mkdir(exist_ok=True)
    log(" ".join(cmd[:-3]))
    proc = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, text=True, env=cargo_env(fmi_platform))
    if proc.returncode != 0:
        raise PackagingError(f"{' '.join(cmd)} failed with exit status {proc.returncode}")
    libs = []
    for line in proc.stdout.splitlines():
        try:
            msg = json.loads(line)
        except json.JSONDecodeError:
            continue
        if msg.get("reason") != "compiler-artifact":
            continue
        target = msg.get("target", {})
        same_crate = Path(msg.get("manifest_path", "")).resolve() == (crate_dir / "Cargo.toml").resolve()
        if same_crate and "cdylib" in target.get("kind", []):
            libs += [Path(f) for f in msg.get("filenames", []) if f.endswith(suffix)]
    if len(libs) != 1 or not libs[0].is_file() or triple not in libs[0].parts:
        raise PackagingError(f"cargo built no single {triple} cdylib ({suffix}) for {package}: {libs}")
    return libs[0]


def strip(lib: Path, fmi_platform: str, dest: Path, tool: str | None = None) -> None:
    """The FMU's copy of a binary: symbols and debug info removed (the dynamic exports stay)."""
    tool = tool or BUILDS[fmi_platform][3]
    if shutil.which(tool) is None:
        raise PackagingError(f"{tool} not found: run bash scripts/setup.sh")
    # GNU strip writes the current time into a PE header unless SOURCE_DATE_EPOCH says otherwise
    # (the linker wrote 0: exports_build.rs passes --no-insert-timestamp).
    env = {**os.environ, "SOURCE_DATE_EPOCH": "0"}
    subprocess.run([tool, "--strip-all", "-o", str(dest), str(lib)], check=True, env=env)


def check_binary(lib: Path, md: mdx.ModelDescription, fmi_platform: str = "linux64") -> None:
    try:
        binaries.check(lib, fmi_platform, md.guid)
    except binaries.BinaryError as e:
        raise PackagingError(f"{md.model_identifier}, {fmi_platform}: {e}") from None
    if fmi_platform == "linux64":
        # Look the functions up the way an FMI importer does, too: dlopen and dlsym.
        handle = ctypes.CDLL(str(lib), mode=os.RTLD_LOCAL)
        missing = [f for f in REQUIRED_FUNCTIONS if not hasattr(handle, f)]
        if missing:
            raise PackagingError(f"{lib} does not export {', '.join(missing)}")


REQUIRED_FUNCTIONS = list(binaries.FMI2_FUNCTIONS)


STYLE = """
body { font-family: sans-serif; max-width: 70em; margin: 2em auto; padding: 0 1em; line-height: 1.4; }
pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; }
table { border-collapse: collapse; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: left; vertical-align: top; }
th { background: #eee; }
tr.input td:first-child { border-left: 4px solid #2a7; }
tr.output td:first-child { border-left: 4px solid #27a; }
tr.parameter td:first-child { border-left: 4px solid #a72; }
img { max-width: 100%; }
""".strip()


def strip_leading_comment(fragment: str) -> str:
    """The fragments open with a comment for their maintainers; the FMU's page does not need it."""
    text = fragment.strip()
    if text.startswith("<!--"):
        text = text[text.index("-->") + 3 :].strip()
    return text


def index_html(md: mdx.ModelDescription, fragment: str, summary: dict) -> str:
    e = html.escape
    cs = md.co_simulation
    de = md.default_experiment
    flags = "".join(
        f"<tr><td><code>{e(k)}</code></td><td>{e(v)}</td></tr>" for k, v in sorted(cs.items())
    )
    cats = "".join(f"<tr><td><code>{e(n)}</code></td><td>{e(d)}</td></tr>" for n, d in md.log_categories)
    counts = {c: len(md.of_causality(c)) for c in ("input", "output", "parameter")}
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{e(md.model_name)}: FMI 2.0 Co-Simulation FMU</title>
<style>
{STYLE}
</style>
</head>
<body>
<h1>{e(md.model_name)}</h1>
<p>{e(md.description)}</p>
<p>FMI {e(md.fmi_version)} Co-Simulation, model identifier <code>{e(md.model_identifier)}</code>,
version {e(md.version or "")}, GUID <code>{e(md.guid)}</code>. Default experiment: start
{e(de.get("startTime", "0"))} s, stop {e(de.get("stopTime", "-"))} s, step {e(de.get("stepSize", "-"))} s.
{counts["input"]} inputs, {counts["output"]} outputs, {counts["parameter"]} parameters.</p>
<p>{e(md.attributes.get("copyright", ""))}. License: {e(md.attributes.get("license", ""))}.
Generated {e(md.attributes.get("generationDateAndTime", ""))} by {e(md.attributes.get("generationTool", ""))}.</p>

{strip_leading_comment(fragment)}

<h2 id="reference-run">Reference run</h2>
<p>{e(summary["caption"])}. Produced by this very binary through fmpy when the FMU was packaged.</p>
<p><img src="reference_run.png" alt="reference run: link angles, load pressures and inputs over time"></p>

<h2 id="variables">Variables</h2>
<p>Generated from <code>modelDescription.xml</code>. SI units; <em>displayUnit</em> is the unit a tool
should show. Setting a value outside <em>min / max</em>, a non-finite value, or a value a parameter's
description excludes (e.g. "&gt; 0") is refused with fmi2Error and leaves the stored value unchanged.</p>
{tables.html_table(md)}

<h2 id="capabilities">Co-simulation capabilities</h2>
<table>{flags}</table>

<h2 id="logging">Log categories</h2>
<p>Switched with <code>fmi2SetDebugLogging</code>; errors are always reported.</p>
<table>{cats}</table>
</body>
</html>
"""


def shrink_png(png: Path) -> None:
    """The plot as a 256-colour palette PNG: a third of matplotlib's RGBA file, the same picture
    to the eye (lines on white), and deterministic (median cut, no dithering)."""
    from PIL import Image

    with Image.open(png) as im:
        q = im.convert("RGB").quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    q.save(png, "PNG", optimize=True)


def write_zip(stage: Path, target: Path) -> None:
    """Deterministic archive: sorted entries, fixed time and permissions, fixed compression."""
    files = sorted(p for p in stage.rglob("*") if p.is_file())
    tmp = target.with_name(target.name + ".tmp")
    with zipfile.ZipFile(tmp, "w") as zf:
        for p in files:
            arc = p.relative_to(stage).as_posix()
            info = zipfile.ZipInfo(arc, date_time=ZIP_TIME)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.create_system = 3  # Unix, so the permission bits below are meaningful
            mode = 0o755 if arc.startswith("binaries/") else 0o644
            info.external_attr = (0o100000 | mode) << 16
            zf.writestr(info, p.read_bytes(), compresslevel=9)
    os.replace(tmp, target)


def package_one(
    md: mdx.ModelDescription, profile: str, out: Path, repo: Path = REPO, platforms: tuple[str, ...] = tuple(BUILDS)
) -> Path | None:
    ident = md.model_identifier
    crate = crate_for(md, repo)
    if crate is None:
        log(f"{ident}: skipped (no crate fmus/{mdx.crate_dir_name(ident)}/Cargo.toml yet)")
        return None
    package, crate_dir = crate
    check_legal(md, crate_dir)
    xml = stamp(md.path.read_bytes(), generation_tool(repo), generation_date(source_date_epoch(repo)))
    packaged = mdx.parse(xml)
    fragment_path = DOCS / f"{ident}.html"
    if not fragment_path.is_file():
        raise PackagingError(f"{ident}: write its documentation fragment {fragment_path}")
    if ident not in REFERENCE_RUNS:
        raise PackagingError(f"{ident}: register its reference run in hydro_pismc.apps.reference.REFERENCE_RUNS")
    out.mkdir(parents=True, exist_ok=True)
    libs = {p: cargo_build(package, crate_dir, profile, p, repo) for p in platforms}
    with tempfile.TemporaryDirectory(prefix=f"package_{ident}_") as tmp:
        stage = Path(tmp) / ident
        (stage / "documentation").mkdir(parents=True)
        (stage / "modelDescription.xml").write_bytes(xml)
        (stage / "model.png").write_bytes(icon.icon(ident))
        for p, lib in libs.items():
            name = f"{ident}{binaries.PLATFORMS[p][2]}"
            debug = out / "debug" / p / name
            debug.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(lib, debug)  # with its debug info, for crash reports
            (stage / "binaries" / p).mkdir(parents=True)
            strip(lib, p, stage / "binaries" / p / name)
            check_binary(stage / "binaries" / p / name, md, p)
        log(f"{ident}: reference run")
        # Run on a copy, so nothing the run leaves behind can end up in the archive.
        run_dir = Path(tmp) / "run"
        shutil.copytree(stage, run_dir)
        png = stage / "documentation" / "reference_run.png"
        summary = REFERENCE_RUNS[ident](run_dir, png)
        shrink_png(png)
        (stage / "documentation" / "index.html").write_text(
            index_html(packaged, fragment_path.read_text(encoding="utf-8"), summary), encoding="utf-8"
        )
        target = out / f"{ident}.fmu"
        write_zip(stage, target)
    check_archive(target)
    digest = hashlib.sha256(target.read_bytes()).hexdigest()
    log(f"{ident}: wrote {target} ({target.stat().st_size} bytes, sha256 {digest[:16]}…)")
    return target


# The FMI 3.0 twins (issue 16): the FMUs whose crate has an `fmi3` feature, each built from the
# same declaration (modelDescription/fmi3/<id>.xml, codegen/xml3.rs) into <out>/fmi3/<id>.fmu with
# binaries/x86_64-linux/<id>.so and binaries/x86_64-windows/<id>.dll: the same builds as the
# FMI 2.0 linux64 and win64 binaries (zigbuild and glibc 2.17, MinGW; std from source), in their
# own target directory (a feature changes the crate's artifacts).
FMI3_FMUS = ("HydraulicManipulator", "PismcController")
FMU3_TARGET_DIR = Path("target") / "fmu3"
# FMI 3.0 platform tuple -> the FMI 2.0 platform whose build (BUILDS) makes it, or (BUILDS3) the
# build of a platform FMI 2.0 has no name for: aarch64-linux (zigbuild against glibc 2.17, std
# from source for the target, so no rustup target is needed; LLVM's strip reads aarch64 ELF).
FMI3_PLATFORMS = {"x86_64-linux": "linux64", "x86_64-windows": "win64", "aarch64-linux": None}
BUILDS3 = {"aarch64-linux": ("aarch64-unknown-linux-gnu", "aarch64-unknown-linux-gnu.2.17", True, "llvm-strip")}


def package_fmi3(ident: str, profile: str, out: Path, repo: Path = REPO,
                 platforms: tuple[str, ...] = tuple(FMI3_PLATFORMS)) -> Path:
    """Build, check and zip the FMI 3.0 twin of one FMU; returns <out>/fmi3/<ident>.fmu."""
    xml_path = repo / "modelDescription" / "fmi3" / f"{ident}.xml"
    if not xml_path.is_file():
        raise PackagingError(f"{xml_path} does not exist (UPDATE_MODEL_DESCRIPTIONS=1 cargo test --test model_descriptions)")
    raw = xml_path.read_bytes()
    root = ET.fromstring(raw)
    if root.get("fmiVersion") != "3.0" or root.get("modelName") != ident:
        raise PackagingError(f"{xml_path}: not the FMI 3.0 description of {ident}")
    token = root.get("instantiationToken", "")
    crate_dir = repo / "fmus" / mdx.crate_dir_name(ident)
    with (crate_dir / "Cargo.toml").open("rb") as f:
        meta = tomllib.load(f)
    if "fmi3" not in meta.get("features", {}):
        raise PackagingError(f"{crate_dir / 'Cargo.toml'} has no `fmi3` feature")
    package = meta["package"]["name"]
    xml = stamp(raw, generation_tool(repo), generation_date(source_date_epoch(repo)))
    libs = {p: cargo_build(package, crate_dir, profile, FMI3_PLATFORMS[p] or "linux64", repo, features=("fmi3",),
                           target_dir=FMU3_TARGET_DIR, build=BUILDS3.get(p),
                           suffix=binaries.PLATFORMS3[p][2]) for p in platforms}
    target_dir = out / "fmi3"
    target_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix=f"package3_{ident}_") as tmp:
        stage = Path(tmp) / ident
        stage.mkdir()
        (stage / "modelDescription.xml").write_bytes(xml)
        for p, lib in libs.items():
            name = f"{ident}{binaries.PLATFORMS3[p][2]}"
            debug = out / "debug" / "fmi3" / p / name
            debug.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(lib, debug)
            (stage / "binaries" / p).mkdir(parents=True)
            binary = stage / "binaries" / p / name
            strip(lib, FMI3_PLATFORMS[p] or "linux64", binary, tool=BUILDS3.get(p, (None,) * 4)[3])
            try:
                binaries.check3(binary, p, token)
            except binaries.BinaryError as e:
                raise PackagingError(f"{ident}, FMI 3.0 {p}: {e}") from None
            if p == "x86_64-linux":
                handle = ctypes.CDLL(str(binary), mode=os.RTLD_LOCAL)
                missing = [f for f in binaries.FMI3_FUNCTIONS if not hasattr(handle, f)]
                if missing:
                    raise PackagingError(f"{binary} does not export {', '.join(missing)}")
        target = target_dir / f"{ident}.fmu"
        write_zip(stage, target)
    check_archive(target)
    digest = hashlib.sha256(target.read_bytes()).hexdigest()
    log(f"{ident} (FMI 3.0, {', '.join(platforms)}): wrote {target} ({target.stat().st_size} bytes, sha256 {digest[:16]}…)")
    return target


def check_archive(target: Path) -> None:
    problems = validate(target)
    if problems:
        raise PackagingError(f"{target}: fmpy validation found {len(problems)} problems:\n" + "\n".join(problems))


def validate(fmu: Path) -> list[str]:
    from fmpy.validation import validate_fmu

    return list(validate_fmu(str(fmu)))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--profile", choices=("release", "debug"), default="release")
    p.add_argument("--out", type=Path, default=REPO / "dist")
    p.add_argument("--only", nargs="*", metavar="MODEL_IDENTIFIER", help="package only these")
    p.add_argument("--platforms", nargs="+", choices=tuple(BUILDS), default=None,
                   help="FMI platforms to build (default: all); linux64 is needed for the reference run")
    p.add_argument("--fmi3", action="store_true",
                   help="package the FMI 3.0 twins instead (<out>/fmi3/<id>.fmu, x86_64-linux)")
    args = p.parse_args(argv)
    try:
        check_platform()
        if args.fmi3:
            # --platforms names FMI 2.0 platforms, each making its FMI 3.0 twin's tuple; without it,
            # every FMI 3.0 platform (aarch64-linux too).
            platforms3 = tuple(p3 for p3, p2 in FMI3_PLATFORMS.items()
                               if args.platforms is None or p2 in args.platforms)
            built = [package_fmi3(i, args.profile, args.out.resolve(), platforms=platforms3) for i in FMI3_FMUS
                     if not args.only or i in args.only]
            if not built:
                raise PackagingError("nothing was packaged")
            return 0
        if args.platforms is None:
            args.platforms = list(BUILDS)
        if "linux64" not in args.platforms:
            raise PackagingError("--platforms must include linux64: the reference run is made on this machine")
        xmls = sorted((REPO / "modelDescription").glob("*.xml"))
        if not xmls:
            raise PackagingError(f"no model descriptions in {REPO / 'modelDescription'}")
        built = []
        for xml in xmls:
            # The file name is the modelIdentifier; an XML whose crate does not exist yet is not
            # even parsed (it may be work in progress).
            if args.only and xml.stem not in args.only:
                continue
            if not (REPO / "fmus" / mdx.crate_dir_name(xml.stem) / "Cargo.toml").is_file():
                log(f"{xml.stem}: skipped (no crate fmus/{mdx.crate_dir_name(xml.stem)}/Cargo.toml yet)")
                continue
            try:
                md = mdx.parse(xml)
            except Exception as e:
                raise PackagingError(f"{xml}: {e}") from e
            if xml.stem != md.model_identifier:
                raise PackagingError(f"{xml}: file name must be the modelIdentifier {md.model_identifier}.xml")
            target = package_one(md, args.profile, args.out.resolve(), platforms=tuple(args.platforms))
            if target is not None:
                built.append(target)
        if not built:
            raise PackagingError("nothing was packaged")
    except PackagingError as e:
        print(f"[package] ERROR: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
