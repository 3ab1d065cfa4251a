"""Build ``ProcessNative.fmu``: the C implementation of the process role
(``fmus/process/native``), a source FMU (``sources/``, listed in its hand-written
modelDescription's SourceFiles) with a binary compiled here. It needs no Python to run.

The binary is reproducible: the same compiler, flags and sources give the same bytes. No
path of this machine ends up in it: there is no debug information, and the source and
header folders are mapped to relative names (``-ffile-prefix-map``) for ``__FILE__``.
"""
from __future__ import annotations

import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

from .builderror import BuildError
from .reproducible import write_zip

ROOT = Path(__file__).resolve().parent.parent

#: the C implementation of the process role: model name, folder, compiler flags (C99, no
#: fused multiply-add: the same doubles as the Python model)
NATIVE_NAME = "ProcessNative"
NATIVE = ROOT / "fmus" / "process" / "native"
NATIVE_CFLAGS = ("-std=c99", "-O2", "-fPIC", "-shared", "-ffp-contract=off",
                 "-fvisibility=hidden", "-Wall", "-Wextra", "-pedantic")


def find_c_compiler() -> list[str] | None:
    """The C compiler command: ``$CC`` if set, else the first of cc, gcc, clang on PATH."""
    cc = os.environ.get("CC")
    if cc:
        cmd = shlex.split(cc)
        return cmd if cmd and shutil.which(cmd[0]) else None
    for name in ("cc", "gcc", "clang"):
        if shutil.which(name):
            return [shutil.which(name)]
    return None


def fmi2_headers() -> Path:
    """The folder with the FMI 2.0 headers (fmi2Functions.h ...): the copy fmpy ships."""
    import fmpy
    return Path(fmpy.__file__).parent / "c-code"


def build_native_process(dest: Path, cc: list[str] | None = None) -> Path:
    """``dest/ProcessNative.fmu``, compiled with ``cc`` (default :func:`find_c_compiler`)."""
    import fmpy
    cc = cc or find_c_compiler()
    if cc is None:
        raise BuildError("no C compiler found (set CC, or install cc, gcc or clang)")
    md = (NATIVE / "modelDescription.xml").read_bytes()
    sources = [f.get("name") for f in ET.fromstring(md).iter("File")]
    headers = sorted(p.name for p in NATIVE.glob("*.h"))
    lib = f"{NATIVE_NAME}{fmpy.sharedLibraryExtension}"
    with tempfile.TemporaryDirectory(prefix="deburr_native_") as tmp:
        so = Path(tmp) / lib
        cmd = [*cc, *NATIVE_CFLAGS, f"-ffile-prefix-map={NATIVE}=.",
               f"-ffile-prefix-map={fmi2_headers()}=fmi2", "-I", str(fmi2_headers()),
               "-I", str(NATIVE), *[str(NATIVE / s) for s in sources], "-o", str(so), "-lm"]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0 or not so.exists():
            raise BuildError(f"compiling {NATIVE_NAME} failed ({shlex.join(cmd)}):\n"
                             f"{p.stderr.strip()}")
        entries = {"modelDescription.xml": md,
                   f"binaries/{fmpy.platform}/{lib}": so.read_bytes(),
                   "documentation/readme.md": (NATIVE / "readme.md").read_bytes()}
    for name in sources + headers:
        entries[f"sources/{name}"] = (NATIVE / name).read_bytes()
    return write_zip(dest / f"{NATIVE_NAME}.fmu", entries)


def build_native(dest: Path) -> Path | None:
    """Build ProcessNative.fmu if a C compiler is found; else say so (stderr) and skip."""
    cc = find_c_compiler()
    if cc is None:
        print(f"deburr build: no C compiler found (set CC, or install cc, gcc or clang): "
              f"{NATIVE_NAME}.fmu, the C process FMU, is not built", file=sys.stderr)
        return None
    return build_native_process(dest, cc)
