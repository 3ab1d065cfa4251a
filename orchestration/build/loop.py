"""Build the compiled stepping loop: ``orchestration/master/loop.c`` (``loop.h``) and ``rows.c`` ->
``orchestration/master/loop.so`` (``.dll``, ``.dylib``), the library the master steps with
(:mod:`orchestration.master.compiled`), with the native FMUs' compiler and flags
(:mod:`.native`). Without a C compiler it is not built and the master steps in Python.

The library is reproducible as the native FMUs are (no debug information, the source folder
mapped to ``.``); it carries the fingerprint of its sources, so that the master never uses
one built from other sources."""
from __future__ import annotations

import os
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path

from ..errors import BuildError
from ..master import compiled
from .native import NATIVE_CFLAGS, find_c_compiler, no_compiler_reason


def build_loop(cc: list[str] | None = None) -> list[Path]:
    """Compile :data:`compiled.LIBRARY` (replaced atomically: a process that loaded the
    previous one keeps it); without a C compiler say so in one line (stderr) and build
    nothing. Returns the files built."""
    cc = cc or find_c_compiler()
    if cc is None:
        print(f"deburr: note: {no_compiler_reason()}: the compiled stepping loop "
              f"({compiled.LIBRARY.name}) not built; the master steps in Python",
              file=sys.stderr)
        return []
    lib = compiled.LIBRARY
    folder = lib.parent
    with tempfile.TemporaryDirectory(prefix="deburr_loop_", dir=folder) as tmp:
        so = Path(tmp) / lib.name
        cmd = [*cc, *NATIVE_CFLAGS, f"-ffile-prefix-map={folder}=.",
               f'-DDL_SOURCE="{compiled.source_hash()}"',
               *[str(f) for f in compiled.SOURCES if f.suffix == ".c"], "-o", str(so), "-lm"]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0 or not so.exists():
            said = p.stderr.strip()
            raise BuildError(f"compiling the stepping loop failed (exit status "
                             f"{p.returncode}: {shlex.join(cmd)})" + (f":\n{said}" if said else ""))
        os.replace(so, lib)
    return [lib]
