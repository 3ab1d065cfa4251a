"""Small FMI 3.0 test FMUs: Flags3 (flags3/, C), whose fmi3DoStep returns what its
parameters ask (terminateSimulation, earlyReturn, eventHandlingNeeded) and which has Float32
variables; built with the C compiler the native build uses."""
from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import fmpy

from orchestration.build.native import find_c_compiler

HERE = Path(__file__).with_name("flags3")


def build_flags3(dest: Path) -> Path | None:
    """``dest/Flags3.fmu``; None without a C compiler (or off Linux)."""
    cc = find_c_compiler()
    if cc is None or not sys.platform.startswith("linux"):
        return None
    dest.mkdir(parents=True, exist_ok=True)
    so = dest / "Flags3.so"
    headers = Path(fmpy.__file__).parent / "c-code"         # fmi3Functions.h, as fmpy ships it
    subprocess.run([*cc, "-shared", "-fPIC", "-O1", "-I", str(headers), "-o", str(so),
                    str(HERE / "flags3.c"), str(HERE / "stubs.c")], check=True, capture_output=True)
    fmu = dest / "Flags3.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.write(HERE / "modelDescription.xml", "modelDescription.xml")
        z.write(so, "binaries/x86_64-linux/Flags3.so")
    return fmu
