"""Build the compiled stepping loop: ``orchestration/master/loop.c`` (``loop.h``) and ``rows.c`` ->
``orchestration/master/loop.so`` (``.dll``, ``.dylib``), the library the master steps with
(:mod:`orchestration.master.compiled`), with the compiler and flags the native FMUs take for this machine's platform
(:mod:`.platforms`: zig, else the local C compiler). Without a compiler it is not built and
the master steps in Python.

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
from .platforms import BY_NAME, host_platform, plan


def build_loop(cc: list[str] | None = None) -> list[Path]:
    """Compile :data:`compiled.LIBRARY` (replaced atomically: a process that loaded the
    previous one keeps it); without a C compiler say so in one line (stderr) and build
    nothing. Returns the files built."""
    host = host_platform()
    chosen = plan([host], cc) if host else None
    if chosen is None or not chosen.compilers:
        why = chosen.reason() if chosen else "this machine's platform has no native build"
        print(f"deburr: note: {why}: the compiled stepping loop "
              f"({compiled.LIBRARY.name}) not built; the master steps in Python",
              file=sys.stderr)
        return []
    compiler = chosen.compilers[host]
    lib = compiled.LIBRARY
    folder = lib.parent
    with tempfile.TemporaryDirectory(prefix="deburr_loop_", dir=folder) as tmp:
        so = Path(tmp) / lib.name
        cmd = [*compiler.args(BY_NAME[host], lib.name), f"-ffile-prefix-map={folder}=.",
               f'-DDL_SOURCE="{compiled.source_hash()}"',
               *[str(f) for f in compiled.SOURCES if f.suffix == ".c"], "-o", str(so), "-lm"]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0 or not so.exists():
            said = p.stderr.strip()
            raise BuildError(f"compiling the stepping loop failed (exit status "
                             f"{p.returncode}: {shlex.join(cmd)})" + (f":\n{said}" if said else ""))
        os.replace(so, lib)
    return [lib]
