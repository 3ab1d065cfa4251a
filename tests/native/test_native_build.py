"""`deburr build` and its C compilers (orchestration/build/platforms.py, docs/platforms.md):
zig (the ziglang package, or ``$ZIG``) builds every platform; ``$CC`` if set (a command with
options) builds this machine's; without zig the first of cc, gcc, clang on PATH builds this
machine's platform, and the others are skipped with one line of note. With no compiler at
all the build says so in one line, builds everything that needs none (the Python FMUs,
their SSPs, DeburringSystem.fmu) and exits 0; a CC or ZIG that names a missing program is
not replaced by another compiler; a compiler that fails stops the build (exit code 1) with
one message and no traceback. ``--platforms`` chooses the platforms."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import zipfile

import pytest

from orchestration.build import native
from orchestration.build.platforms import NAMES, host_platform, zig_command
from orchestration.master import compiled

ROOT = Path(__file__).resolve().parents[2]
NATIVE = ["ProcessNative.fmu", "TrajectoryNative.fmu", "PlantNative.fmu", "ControllerNative.fmu",
          "SensorsNative.fmu"]


def _deburr(args, env, cwd, ziglang=True):
    """`deburr ARGS` as a user runs it (this interpreter, the installed entry point); with
    ``ziglang`` False, as if the ziglang package were not installed."""
    hide = "" if ziglang else "import sys; sys.modules['ziglang'] = None; "
    return subprocess.run([sys.executable, "-c", hide + "from orchestration.cli.main import "
                           "entry; entry()", *args], capture_output=True, text=True, env=env,
                          cwd=cwd, timeout=600)


def _env(**extra):
    """An environment without a C compiler on PATH: only this interpreter's folder."""
    path = str(Path(sys.executable).parent)
    if any(shutil.which(c, path=path) for c in native.COMPILERS):
        pytest.skip(f"{path} holds a C compiler")
    env = {"PATH": path, "HOME": os.environ.get("HOME", "/tmp"), "PYTHONPATH": str(ROOT)}
    env.update(extra)
    return env


def test_the_compiler_is_cc_else_the_first_on_path(monkeypatch):
    gcc = shutil.which("gcc")
    if gcc is None:
        pytest.skip("no gcc")
    monkeypatch.setenv("CC", f"{gcc} -g0")
    assert native.find_c_compiler() == [gcc, "-g0"]             # a command with options
    monkeypatch.setenv("CC", "/nonexistent/cc")
    assert native.find_c_compiler() is None                     # not replaced by another
    assert native.no_compiler_reason() == \
        "no C compiler (CC = '/nonexistent/cc': '/nonexistent/cc' is not found)"
    monkeypatch.delenv("CC")
    monkeypatch.setenv("PATH", str(Path(gcc).parent))
    found = native.find_c_compiler()
    assert found is not None and Path(found[0]).name in native.COMPILERS


def test_build_without_a_compiler_builds_the_python_cell(tmp_path):
    dist = tmp_path / "dist"
    p = _deburr(["build", "--dist", str(dist)], _env(), tmp_path, ziglang=False)
    assert p.returncode == 0, p.stderr
    assert p.stderr.splitlines() == [
        "deburr: note: no C compiler (CC is not set, and none of cc, gcc, clang is on PATH; "
        "the ziglang package is not installed): " + ", ".join(NATIVE) +
        ", DeburringSystemNative.ssp, DeburringSystemSensedNative.ssp not built; the Python "
        "FMUs need none",
        "deburr: note: no C compiler (CC is not set, and none of cc, gcc, clang is on PATH; "
        f"the ziglang package is not installed): the compiled stepping loop "
        f"({compiled.LIBRARY.name}) not built; the master steps in Python"]
    assert sorted(f.name for f in (dist / "fmus").iterdir()) == \
        ["Controller.fmu", "Plant.fmu", "Process.fmu", "Sensors.fmu", "Trajectory.fmu"]
    assert sorted(f.name for f in dist.glob("*.*")) == [
        "DeburringSystem.fmu", "DeburringSystem.ssp",
        "DeburringSystemSensed.ssp"]
    # the native scenario then says what is missing, and why
    p = _deburr(["simulate", str(ROOT / "scenarios" / "paper_native.toml"), "--dist", str(dist),
                 "--out", str(tmp_path / "out")], _env(), tmp_path)
    assert p.returncode == 2
    assert p.stderr.splitlines() == [
        f"deburr: error: system file {dist / 'DeburringSystemNative.ssp'} not found (nor "
        f"{ROOT / 'scenarios' / 'DeburringSystemNative.ssp'}): run `deburr build` first (it "
        "needs a C compiler: docs/design.md, \"Native FMUs\")"]


def test_a_cc_or_zig_naming_a_missing_program(tmp_path):
    missing, zig = tmp_path / "no-such-cc", tmp_path / "no-such-zig"
    p = _deburr(["build", "--only", "process", "--dist", str(tmp_path)],
                _env(CC=str(missing), ZIG=str(zig)), tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stderr.splitlines() == [
        f"deburr: note: no C compiler (CC = '{missing}': '{missing}' is not found): "
        "ProcessNative.fmu not built; the Python FMUs need none"]
    assert [f.name for f in (tmp_path / "fmus").iterdir()] == ["Process.fmu"]


def _binaries(fmu):
    with zipfile.ZipFile(fmu) as z:
        return sorted(n for n in z.namelist() if n.startswith("binaries/")), \
            z.read("documentation/platforms.md").decode()


def test_without_zig_the_local_compiler_builds_this_machines_platform(tmp_path):
    gcc = shutil.which("gcc")
    if gcc is None or host_platform() != "x86_64-linux":
        pytest.skip("needs gcc on Linux x86-64")
    env = _env(PATH=f"{Path(gcc).parent}:{Path(sys.executable).parent}")
    p = _deburr(["build", "--only", "process", "--dist", str(tmp_path)], env, tmp_path,
                ziglang=False)
    assert p.returncode == 0, p.stderr
    assert p.stderr.splitlines() == [
        "deburr: note: no zig (the ziglang package is not installed): the native FMUs carry "
        "x86_64-linux only (aarch64-linux, x86_64-windows, x86_64-darwin, aarch64-darwin not "
        "built)"]
    names, doc = _binaries(tmp_path / "fmus" / "ProcessNative.fmu")
    assert names == ["binaries/linux64/ProcessNative.so"]
    assert "compiled by the local C compiler" in doc and "Not carried: aarch64-linux" in doc


def test_platforms_chooses_the_binaries(tmp_path):
    if zig_command() is None:
        pytest.skip("no zig")
    p = _deburr(["build", "--only", "process", "--dist", str(tmp_path), "--platforms",
                 "x86_64-windows,aarch64-linux"], dict(os.environ), tmp_path)
    assert p.returncode == 0 and p.stderr == "", p.stderr
    assert _binaries(tmp_path / "fmus" / "ProcessNative.fmu")[0] == [
        "binaries/aarch64-linux/ProcessNative.so", "binaries/win64/ProcessNative.dll"]
    assert _binaries(tmp_path / "fmi3" / "ProcessNative.fmu")[0] == [
        "binaries/aarch64-linux/ProcessNative.so", "binaries/x86_64-windows/ProcessNative.dll"]


@pytest.mark.parametrize("value, said", [
    ("x86_64-linux,win64", "unknown platform 'win64'"), (",", "no platform given")])
def test_an_unknown_platform_is_refused(tmp_path, value, said):
    p = _deburr(["build", "--only", "process", "--dist", str(tmp_path), "--platforms", value],
                dict(os.environ), tmp_path)
    assert p.returncode == 2
    assert p.stderr.splitlines() == [
        f"deburr: error: --platforms {value}: {said}; known: {', '.join(NAMES)} (or all)"]
    assert not (tmp_path / "fmus").exists()


def test_a_compiler_that_fails_stops_the_build(tmp_path):
    false = shutil.which("false")
    if false is None:
        pytest.skip("no false(1)")
    p = _deburr(["build", "--only", "process", "--dist", str(tmp_path)], _env(CC=false), tmp_path)
    assert p.returncode == 1
    assert "Traceback" not in p.stderr
    [line] = p.stderr.splitlines()
    assert line.startswith("deburr: internal error: BuildError: compiling ProcessNative for "
                           f"{host_platform()} failed (exit status 1: {false} -std=c99"), line
