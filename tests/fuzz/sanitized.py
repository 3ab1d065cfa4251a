"""A native FMU's binary built again with AddressSanitizer and UndefinedBehaviorSanitizer
(gcc ``-fsanitize=address,undefined``), from the sources the FMU carries, and what a process
needs to run it.

:func:`unpack` extracts a source FMU and puts the sanitized binary where the FMU's own was,
so that any host (the fuzzer, the C host) loads it as the FMU. Every report ends the process
(``-fno-sanitize-recover=all``, ``abort_on_error``), so that a report cannot go unnoticed.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

#: the flags of the sanitized build: the shipped build's C dialect and floating point
#: (orchestration/build/native.py), debug information for the reports, every report fatal
FLAGS = ("-std=c99", "-O1", "-g", "-fno-omit-frame-pointer", "-fPIC", "-shared",
         "-ffp-contract=off", "-fsanitize=address,undefined", "-fno-sanitize-recover=all")

#: the sanitizers' options: a report aborts the process; the Python host's own allocations
#: are not checked for leaks (the C host checks the FMU's)
ASAN_OPTIONS = "abort_on_error=1:detect_leaks=0:allocator_may_return_null=1"
UBSAN_OPTIONS = "abort_on_error=1:halt_on_error=1:print_stacktrace=1"


def compiler() -> str | None:
    """gcc, if it is on PATH (the sanitizers' runtime is gcc's)."""
    return shutil.which("gcc")


def runtime(cc: str = "gcc") -> Path | None:
    """The shared AddressSanitizer runtime (libasan.so) of ``cc``, or None: a host that is
    not built with it (python) must preload it."""
    p = subprocess.run([cc, "-print-file-name=libasan.so"], capture_output=True, text=True)
    path = Path(p.stdout.strip())
    return path.resolve() if p.returncode == 0 and path.is_absolute() and path.exists() else None


def environment(preload: bool, cc: str = "gcc", leaks: bool = False) -> dict[str, str]:
    """The environment of a process that runs a sanitized binary: the options, and for a
    host not built with AddressSanitizer the runtime preloaded."""
    env = {"ASAN_OPTIONS": ASAN_OPTIONS.replace("detect_leaks=0", f"detect_leaks={int(leaks)}"),
           "UBSAN_OPTIONS": UBSAN_OPTIONS}
    if preload:
        env["LD_PRELOAD"] = str(runtime(cc))
    return env


def unpack(fmu: Path, where: Path, headers: Path, cc: str = "gcc") -> Path:
    """``fmu`` (a native source FMU) extracted into ``where/<name>`` with its binary
    replaced by the sanitized build of its sources; the folder. Raises RuntimeError with
    the compiler's words if the build fails."""
    folder = where / Path(fmu).stem
    if folder.exists():
        shutil.rmtree(folder)
    with zipfile.ZipFile(fmu) as z:
        z.extractall(folder)
    root = ET.parse(folder / "modelDescription.xml").getroot()
    cs = root.find("CoSimulation")
    name = cs.get("modelIdentifier")
    sources = [f.get("name") for f in cs.iter("File")]
    so = folder / "binaries" / "linux64" / f"{name}.so"
    cmd = [cc, *FLAGS, "-I", str(folder / "sources"), "-I", str(headers),
           *[str(folder / "sources" / s) for s in sources], "-o", str(so), "-lm"]
    p = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, "LC_ALL": "C"})
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}:\n{p.stderr}")
    return folder
