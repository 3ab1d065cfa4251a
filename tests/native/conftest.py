"""Fixtures of the native-FMU tests: ProcessNative.fmu from the real build, the plain C
host (host.c) compiled here, the FMUs unpacked for it, and the libpython a non-Python
host must preload to run our Python FMUs."""
from __future__ import annotations

import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest
from native_host import unpack

from orchestration.build import fmus as build
from orchestration.build import native
from orchestration.scenario.scenario import load
from orchestration.simulate import run
from orchestration.ssp import cell

HERE = Path(__file__).resolve().parent


@pytest.fixture(scope="session")
def native_fmu(dist) -> Path:
    """dist/fmus/ProcessNative.fmu (the build makes it when a C compiler is found)."""
    fmu = dist / "fmus" / "ProcessNative.fmu"
    if not fmu.exists():
        pytest.skip("ProcessNative.fmu was not built (no C compiler)")
    return fmu


@pytest.fixture(scope="session")
def paper_python_run(dist_system, tmp_path_factory):
    """The paper scenario's 12 s in the Python cell, once for every test that compares a
    native twin with it: (scenario, recorded result)."""
    sc = load(cell.PAPER_SCENARIO)
    csv = tmp_path_factory.mktemp("paper_python") / "paper_simulation.csv"
    rec, _, _ = run.run_one(sc, dist_system / sc.system, csv)
    return sc, rec.result()


@pytest.fixture(scope="session")
def python_fmu(dist) -> Path:
    return dist / "fmus" / "Process.fmu"


@pytest.fixture(scope="session")
def c_host(tmp_path_factory) -> Path:
    """The plain C host (tests/native/host.c), compiled with the system C compiler."""
    cc = native.find_c_compiler()
    if cc is None or not sys.platform.startswith("linux"):
        pytest.skip("needs a C compiler on Linux")
    exe = tmp_path_factory.mktemp("host") / "host"
    p = subprocess.run([*cc, "-std=c99", "-O2", "-Wall", "-Wextra", "-I", str(native.fmi2_headers()),
                        str(HERE / "host.c"), "-o", str(exe), "-ldl"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return exe


@pytest.fixture(scope="session")
def checker(tmp_path_factory) -> Path:
    """tests/native/checker.c (the FMU Compliance Checker's calls), compiled with the system
    C compiler."""
    cc = native.find_c_compiler()
    if cc is None or not sys.platform.startswith("linux"):
        pytest.skip("needs a C compiler on Linux")
    exe = tmp_path_factory.mktemp("checker") / "checker"
    p = subprocess.run([*cc, "-std=c99", "-O2", "-g", "-Wall", "-Wextra", "-Werror",
                        "-I", str(native.fmi2_headers()), str(HERE / "checker.c"), "-o", str(exe),
                        "-ldl"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return exe


@pytest.fixture(scope="session")
def unpacked(tmp_path_factory):
    where = tmp_path_factory.mktemp("unpacked")
    return lambda fmu: unpack(fmu, where)


@pytest.fixture(scope="session")
def libpython() -> dict[str, str]:
    """What a non-Python host needs to run our Python FMUs: LD_PRELOAD of the shared
    libpython of this interpreter, PYTHONHOME of that interpreter (else the embedded one
    takes the first python3 on PATH for its home, and its standard library) and
    PYTHONPATH to the site-packages with numpy and scipy."""
    import numpy
    import scipy
    lib = Path(sysconfig.get_config_var("LIBDIR") or "") / (sysconfig.get_config_var("LDLIBRARY") or "")
    if not lib.name.endswith(".so") and ".so." not in lib.name or not lib.exists():
        pytest.skip(f"this Python has no shared libpython ({lib})")
    paths = []
    for m in (numpy, scipy):
        p = str(Path(m.__file__).resolve().parent.parent)
        if p not in paths:
            paths.append(p)
    return {"LD_PRELOAD": str(lib), "PYTHONHOME": sys.base_prefix, "PYTHONPATH": ":".join(paths)}
