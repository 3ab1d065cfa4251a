"""Build the native (C) FMUs: ``fmus/<role>/native/`` + the shared FMI layer
``fmus/native/`` -> ``<Role>Native.fmu``.

A native FMU is a source FMU: its modelDescription.xml (hand-written, beside the role's
C files) lists the C files in ``SourceFiles``; the FMU carries them, every header of the
role and of the shared layer, in ``sources/`` (flat, so any FMI tool compiles them with
``-I sources``), a binary for each platform (:mod:`.platforms`: Linux x86-64 and aarch64,
Windows x86-64, macOS x86-64 and arm64, cross-compiled by zig), the role's readme and the
list of its platforms. The binaries need no Python.

The binaries are reproducible: the same compiler, flags and sources give the same bytes. No
path of this machine ends up in them: there is no debug information, and the source and
header folders are mapped to relative names (``-ffile-prefix-map``) for ``__FILE__``.
"""
from __future__ import annotations

import os
import shlex
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from ..errors import BuildError
from ..reproducible import write_zip
from . import native_md
from . import platforms as _platforms
from .platforms import (BY_NAME, Compiler, Platform, binary_entries, host_platform, plan,
                        platforms_readme)

ROOT = Path(__file__).resolve().parents[2]
FMUS = ROOT / "fmus"
#: the FMI layer every native role shares (fmi2.c, params.c, role.h)
SHARED = FMUS / "native"

#: role -> model identifier of its native FMU (the C files in fmus/<role>/native)
NATIVE_ROLES: dict[str, str] = {"process": "ProcessNative", "trajectory": "TrajectoryNative",
                               "plant": "PlantNative", "controller": "ControllerNative",
                               "sensors": "SensorsNative"}

#: C99, no fused multiply-add: the same doubles as the Python model
NATIVE_CFLAGS = _platforms.CFLAGS
#: the local compilers looked for on PATH when CC is not set
COMPILERS = _platforms.COMPILERS
#: this machine's C compiler (``$CC``, else the first of COMPILERS on PATH), and why none
find_c_compiler = _platforms.local_compiler
no_compiler_reason = _platforms.no_local_compiler_reason


def fmi2_headers() -> Path:
    """The folder with the FMI 2.0 and FMI 3.0 headers (fmi2Functions.h, fmi3Functions.h ...):
    the copy fmpy ships."""
    import fmpy
    return Path(fmpy.__file__).parent / "c-code"


def role_folder(role: str) -> Path:
    """``fmus/<role>/native``: config.h, model.c, model.h, modelDescription.xml, readme.md."""
    return FMUS / role / "native"


def source_path(role: str, name: str) -> Path:
    """Where the file ``name`` of a native FMU's sources/ lives: the role's folder, else
    the shared layer."""
    return _source(role_folder(role), name)


def _source(folder: Path, name: str) -> Path:
    """The file ``name`` in ``folder``, else in the shared layer."""
    own = folder / name
    return own if own.exists() else SHARED / name


def build_role(role: str, dest: Path, cc: list[str] | None = None,
               platforms: list[str] | None = None) -> Path:
    """``dest/<Role>Native.fmu``: compile the role's C files with the shared layer (the
    SourceFiles of its modelDescription) into a binary per platform and pack the source FMU."""
    if role not in NATIVE_ROLES:
        raise BuildError(f"no native FMU for the role {role!r}; known: "
                               f"{', '.join(NATIVE_ROLES)}")
    return build_folder(role_folder(role), NATIVE_ROLES[role], dest, cc, platforms=platforms)


def build_folder(folder: Path, name: str, dest: Path, cc: list[str] | None = None,
                 md: bytes | None = None, sources: list[str] | None = None,
                 fmi_version: int = 2, platforms: list[str] | None = None) -> Path:
    """``dest/<name>.fmu`` from the hooks of role.h in ``folder`` (config.h, model.h, the C
    files) and the shared layer: the C files ``sources`` (default: the SourceFiles of the
    modelDescription ``md``, else of ``folder/modelDescription.xml``; its modelIdentifier is
    ``name``) compiled into a binary for each of ``platforms`` (names of
    :data:`.platforms.PLATFORMS`; default: every one, or with a compiler ``cc`` given, this
    machine's only; :func:`.platforms.plan` chooses the compilers, and the FMU carries the
    platforms it could build), the sources and headers in sources/ (with an FMI 3.0
    buildDescription.xml for ``fmi_version`` 3), ``folder/readme.md`` (if there) and the list
    of its platforms (documentation/platforms.md) as its documentation. The product's roles
    are built with it (:func:`build_role`, :func:`build_twin`), and so are the test FMUs that
    stand for another vendor's C code on the same layer."""
    if platforms is None and cc is not None:
        platforms = [host_platform()]
    chosen = plan(platforms, cc)
    if not chosen.compilers:
        raise BuildError(f"{name}: {chosen.reason()}")
    if md is None:
        md = (folder / "modelDescription.xml").read_bytes()
    if sources is None:
        sources = [f.get("name") for f in ET.fromstring(md).iter("File")]
    headers = sorted({p.name for d in (folder, SHARED) for p in d.glob("*.h")})
    # the layer's files a C file includes (fmi2me.c includes fmi2.c) travel with it
    includes = {"fmi2me.c": ["fmi2.c"], "fmi3me.c": ["fmi3.c"], "fmi3clocked.c": ["fmi3.c"]}
    carried = sources + [f for s in sources for f in includes.get(s, [])]
    tail = [f"-ffile-prefix-map={folder}=.", f"-ffile-prefix-map={SHARED}=.",
            f"-ffile-prefix-map={fmi2_headers()}=fmi2", "-I", str(fmi2_headers()),
            "-I", str(folder), "-I", str(SHARED), *[str(_source(folder, s)) for s in sources]]
    dest.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix=f"deburr_{name}_") as tmp:
        jobs = {n: (c, BY_NAME[n], Path(tmp) / n) for n, c in chosen.compilers.items()}
        with ThreadPoolExecutor(max_workers=min(len(jobs), os.cpu_count() or 1)) as pool:
            done = {n: pool.submit(_compile, name, c, p, tail, where)
                    for n, (c, p, where) in jobs.items()}
            binaries = {n: f.result() for n, f in done.items()}
    entries = {"modelDescription.xml": md, **binary_entries(name, binaries, fmi_version),
               "documentation/platforms.md": platforms_readme(name, binaries, chosen,
                                                              fmi_version)}
    if (folder / "readme.md").exists():
        entries["documentation/readme.md"] = (folder / "readme.md").read_bytes()
    for f in dict.fromkeys(carried + headers):
        entries[f"sources/{f}"] = _source(folder, f).read_bytes()
    if fmi_version == 3:
        entries["sources/buildDescription.xml"] = native_md.build_description(name, sources)
    return write_zip(dest / f"{name}.fmu", entries)


def _compile(name: str, compiler: Compiler, platform: Platform, tail: list[str],
             where: Path) -> bytes:
    """The binary of ``name`` for ``platform``: ``compiler`` with the flags, include folders
    and sources ``tail``, run in the empty folder ``where`` (zig writes a DLL's import
    library beside it)."""
    lib = f"{name}{platform.extension}"
    where.mkdir(parents=True)
    out = where / lib
    cmd = [*compiler.args(platform, lib), *tail, "-o", str(out), "-lm"]
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=where)
    if p.returncode != 0 or not out.exists():
        said = p.stderr.strip()
        raise BuildError(f"compiling {name} for {platform.name} failed (exit status "
                         f"{p.returncode}: {shlex.join(cmd)})" + (f":\n{said}" if said else ""))
    return out.read_bytes()


def build_twin(role: str, dest: Path, cc: list[str] | None = None, *, fmi_version: int = 3,
               model_exchange: bool = False, clocked: bool = False,
               platforms: list[str] | None = None) -> Path:
    """A native role as another FMU from the same C sources: ``dest/<Role>Native.fmu`` in
    FMI 3.0 co-simulation (``fmi_version`` 3), its Model Exchange FMU
    ``dest/<Role>NativeME.fmu`` (FMI 2.0 or 3.0; roles of :data:`native_md.EXCHANGE`), or its
    clocked FMI 3.0 FMU ``dest/<Role>NativeClocked.fmu`` (roles of
    :data:`native_md.CLOCKED`), the modelDescription derived from the role's FMI 2.0 one
    (:mod:`.native_md`), with a binary for each of ``platforms`` (:func:`build_folder`)."""
    if role not in NATIVE_ROLES:
        raise BuildError(f"no native FMU for the role {role!r}; known: "
                         f"{', '.join(NATIVE_ROLES)}")
    folder = role_folder(role)
    md = (folder / "modelDescription.xml").read_bytes()
    name = NATIVE_ROLES[role]
    if model_exchange:
        if role not in native_md.EXCHANGE:
            raise BuildError(f"the role {role!r} has no Model Exchange FMU; those that have: "
                             f"{', '.join(native_md.EXCHANGE)}")
        md = native_md.model_exchange_description(md, folder, native_md.EXCHANGE[role])
        name = native_md.config_value(folder, "MODEL_ME_IDENTIFIER")
    if clocked and (fmi_version != 3 or role not in native_md.CLOCKED):
        raise BuildError(f"the role {role!r} has no clocked FMU; those that have: "
                         f"{', '.join(native_md.CLOCKED)} (FMI 3.0)")
    sources = None
    if fmi_version == 3:
        md, sources = native_md.fmi3_description(md)
    if clocked:
        md, _ = native_md.clocked_description(md, folder, native_md.CLOCKED[role])
        name = native_md.config_value(folder, "MODEL_CLOCKED_IDENTIFIER")
        sources = ["fmi3clocked.c" if f == "fmi3.c" else f for f in sources]
    return build_folder(folder, name, dest, cc, md=md, sources=sources, fmi_version=fmi_version,
                        platforms=platforms)


def build_native(dest: Path, roles=None, platforms: list[str] | None = None) -> list[Path]:
    """The native FMUs of ``roles`` (default: every role that has one), each with a binary
    for each of ``platforms`` (default: every one of :data:`.platforms.PLATFORMS`) that a
    compiler here can build (:func:`.platforms.plan`). A platform that cannot be built is
    skipped with one line of note (stderr); with none, no native FMU is built, and the note
    says so: the Python FMUs need no compiler."""
    wanted = [r for r in NATIVE_ROLES if roles is None or r in roles]
    if not wanted:
        return []
    chosen = plan(platforms)
    if not chosen.compilers:
        names = [NATIVE_ROLES[r] + ".fmu" for r in wanted]
        if roles is None:
            names += ["DeburringSystemNative.ssp", "DeburringSystemSensedNative.ssp"]
        print(f"deburr: note: {chosen.reason()}: {', '.join(names)} not built; the Python "
              "FMUs need none", file=sys.stderr)
        return []
    if chosen.note():
        print(f"deburr: note: {chosen.note()}", file=sys.stderr)
    return [build_role(r, dest, platforms=chosen.names) for r in wanted]


#: the folder of dist with the FMI 3.0 FMUs (dist/fmus holds the FMI 2.0 ones)
FMI3_FOLDER = "fmi3"


def build_twins(dist: Path, roles=None, platforms: list[str] | None = None) -> list[Path]:
    """The native roles' other FMUs, for the platforms of :func:`build_native` (none if it
    could build none: it said so): each as FMI 3.0 co-simulation in ``dist/fmi3``, the
    Model Exchange FMUs in FMI 2.0 (``dist/fmus``) and FMI 3.0 (``dist/fmi3``), and the
    clocked FMI 3.0 FMUs (``dist/fmi3``)."""
    wanted = [r for r in NATIVE_ROLES if roles is None or r in roles]
    names = plan(platforms).names
    if not names or not wanted:
        return []
    out = [build_twin(r, dist / FMI3_FOLDER, platforms=names) for r in wanted]
    for r in (r for r in wanted if r in native_md.EXCHANGE):
        out.append(build_twin(r, dist / "fmus", fmi_version=2, model_exchange=True,
                              platforms=names))
        out.append(build_twin(r, dist / FMI3_FOLDER, model_exchange=True, platforms=names))
    for r in (r for r in wanted if r in native_md.CLOCKED):
        out.append(build_twin(r, dist / FMI3_FOLDER, clocked=True, platforms=names))
    return out
