"""`deburr build` and the C compiler (orchestration/build/native.py, docs/design.md "Native
FMUs"): the compiler is ``$CC`` if set (a command with options), else the first of cc, gcc,
clang on PATH. Without one the build says so in one line, builds everything that needs
none (the Python FMUs, their SSPs, DeburringSystem.fmu) and exits 0; a CC that
names a missing program is not replaced by another compiler; a compiler that fails stops
the build (exit code 1) with one message and no traceback."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from orchestration.build import native

ROOT = Path(__file__).resolve().parents[2]
NATIVE = ["ProcessNative.fmu", "TrajectoryNative.fmu", "PlantNative.fmu", "ControllerNative.fmu",
          "SensorsNative.fmu"]


def _deburr(args, env, cwd):
    """`deburr ARGS` as a user runs it (this interpreter, the installed entry point)."""
    return subprocess.run([sys.executable, "-c", "from orchestration.cli.main import entry; entry()",
                           *args], capture_output=True, text=True, env=env, cwd=cwd, timeout=600)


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
    p = _deburr(["build", "--dist", str(dist)], _env(), tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stderr.splitlines() == [
        "deburr: note: no C compiler (CC is not set, and none of cc, gcc, clang is on PATH): "
        + ", ".join(NATIVE) + ", DeburringSystemNative.ssp not built; the Python FMUs need none"]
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


def test_a_cc_naming_a_missing_program(tmp_path):
    missing = tmp_path / "no-such-cc"
    p = _deburr(["build", "--only", "process", "--dist", str(tmp_path)], _env(CC=str(missing)),
                tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stderr.splitlines() == [
        f"deburr: note: no C compiler (CC = '{missing}': '{missing}' is not found): "
        "ProcessNative.fmu not built; the Python FMUs need none"]
    assert [f.name for f in (tmp_path / "fmus").iterdir()] == ["Process.fmu"]


def test_a_compiler_that_fails_stops_the_build(tmp_path):
    false = shutil.which("false")
    if false is None:
        pytest.skip("no false(1)")
    p = _deburr(["build", "--only", "process", "--dist", str(tmp_path)], _env(CC=false), tmp_path)
    assert p.returncode == 1
    assert "Traceback" not in p.stderr
    [line] = p.stderr.splitlines()
    assert line.startswith("deburr: internal error: BuildError: compiling ProcessNative failed "
                           f"(exit status 1: {false} -std=c99"), line
