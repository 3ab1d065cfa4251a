"""Every FMU, Python and C, runs alone at its default start values over its DefaultExperiment
(1 s from the cell's start pose, fmus/startpose.py, stepped with T) with no error: in fmpy's
simulate_fmu with nothing set, in the fmpy command line, and in the FMU Compliance Checker's
calls (tests/native/checker.c, no input given; the native FMUs with no Python anywhere, the
Python FMUs with libpython preloaded). The C twins' instances start at the start values their
modelDescriptions declare."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave, fmi2Error

PYTHON = ("Plant", "Process", "Trajectory", "Controller", "Sensors")
NATIVE = ("PlantNative", "ProcessNative", "TrajectoryNative", "ControllerNative",
          "SensorsNative")
T = 1.0 / 300.0


def _fmu(dist, name) -> Path:
    fmu = dist / "fmus" / f"{name}.fmu"
    if not fmu.exists():
        pytest.skip(f"{fmu.name} was not built (no C compiler)")
    return fmu


@pytest.mark.parametrize("name", PYTHON + NATIVE)
def test_the_default_experiment_is_one_second_stepped_with_T(dist, name):
    de = read_model_description(str(_fmu(dist, name))).defaultExperiment
    assert (float(de.startTime), float(de.stopTime), float(de.stepSize)) == (0.0, 1.0, T)


@pytest.mark.parametrize("name", PYTHON + NATIVE)
def test_alone_at_its_defaults_in_fmpy(dist, name):
    """Nothing set: the start values and the DefaultExperiment; every message logged (debug
    logging on), none of status error or worse."""
    logged = []
    r = simulate_fmu(str(_fmu(dist, name)), debug_logging=True,
                     logger=lambda env, inst, status, cat, msg: logged.append((status, msg)))
    assert [m for s, m in logged if s >= fmi2Error] == []
    np.testing.assert_array_equal(r["time"], np.arange(301) * T)    # to the stop time
    for col in r.dtype.names:
        assert np.all(np.isfinite(r[col])), col


@pytest.mark.parametrize("name", PYTHON + NATIVE)
def test_alone_at_its_defaults_in_the_fmpy_command_line(dist, name, tmp_path):
    out = tmp_path / f"{name}.csv"
    p = subprocess.run([sys.executable, "-m", "fmpy.cli", "simulate",
                        str(_fmu(dist, name)), "--output-file", str(out)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    rows = np.genfromtxt(out, delimiter=",", skip_header=1)
    assert rows.shape[0] == 301 and rows[-1, 0] == 1.0 and np.all(np.isfinite(rows))


def _checker_args(checker, fmu, folder, extra=()):
    """The checker's call of an unpacked FMU at its defaults: the DefaultExperiment's stop
    time and step, every variable of each type, no input set."""
    md = read_model_description(str(fmu))
    by = {t: [] for t in ("Real", "Integer", "Boolean", "String")}
    for v in md.modelVariables:
        by["Integer" if v.type == "Enumeration" else v.type].append(str(v.valueReference))
    de = md.defaultExperiment
    args = [str(checker), str(folder / "binaries" / "linux64" /
                             f"{md.coSimulation.modelIdentifier}.so"),
            (folder / "resources").as_uri(), md.guid, repr(float(de.stopTime)),
            repr(float(de.stepSize)), *extra]
    for t, vrs in by.items():
        args += [f"--{t.lower()}", ",".join(vrs) or "-"]
    return md, by, args


def _ran_to_the_stop_time(p, by, lines=1):
    assert p.returncode == 0, p.stderr[-3000:]
    assert "library unloaded" in p.stderr
    assert not re.search(r"^\[[^\]]*\] \S* \([34]\): ", p.stderr, re.M), p.stderr[-3000:]
    rows = [np.array([float(x) for x in line.split(",")]) for line in p.stdout.split()]
    assert len(rows) == lines
    assert rows[0][0] == 1.0 and len(rows[0]) == 1 + len(by["Real"])
    assert np.all(np.isfinite(rows[0]))
    return rows


@pytest.mark.parametrize("name", NATIVE)
def test_native_alone_at_its_defaults_in_the_checker(dist, checker, unpacked, name):
    fmu = _fmu(dist, name)
    _, by, args = _checker_args(checker, fmu, unpacked(fmu), ("--no-python", "--state"))
    p = subprocess.run(args, capture_output=True, text=True, env={}, timeout=600)
    first, again = _ran_to_the_stop_time(p, by, lines=2)
    np.testing.assert_array_equal(again, first)


@pytest.mark.parametrize("name", PYTHON)
def test_python_alone_at_its_defaults_in_the_checker(dist, checker, unpacked, libpython, name):
    fmu = _fmu(dist, name)
    _, by, args = _checker_args(checker, fmu, unpacked(fmu))
    p = subprocess.run(args, capture_output=True, text=True, env=libpython, timeout=600)
    _ran_to_the_stop_time(p, by)


@pytest.mark.parametrize("name", NATIVE)
def test_a_c_instance_starts_at_the_declared_start_values(dist, unpacked, name):
    """model.c's tables (MODEL_PARAMS, MODEL_INPUT_START) are the modelDescription's start
    values: read back in initialization mode (FMI 2.0 allows no get before it) before
    anything is set, and again after fmi2Reset."""
    fmu = _fmu(dist, name)
    md = read_model_description(str(fmu))
    starts = [v for v in md.modelVariables if v.type == "Real"
              and v.causality in ("parameter", "input")]
    s = FMU2Slave(guid=md.guid, unzipDirectory=str(unpacked(fmu)),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="defaults")
    s.instantiate()
    vrs = [v.valueReference for v in starts]
    try:
        s.enterInitializationMode()
        assert s.getReal(vrs) == [float(v.start) for v in starts]
        s.setReal([vrs[-1]], [123.0])
        s.reset()
        s.enterInitializationMode()
        assert s.getReal(vrs) == [float(v.start) for v in starts]
    finally:
        s.freeInstance()
