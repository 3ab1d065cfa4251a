"""Each native FMU in C hosts with no Python anywhere in their environment (an empty
environment: no PYTHON* variable, no LD_PRELOAD; the hosts fail if a libpython is mapped),
and under valgrind's memcheck: no invalid read or write, no definitely lost block.

* The FMU Compliance Checker's calls (tests/native/checker.c): instantiate, every get and
  set function with a zero-length array, the setup without a stop time, initialization,
  every variable of every type got in initialization mode and after each step, 1 s in 500
  steps (the FMI Library's defaults, a step off the FMUs' T; the time accumulated), terminate,
  free, dlclose. Beyond the checker: the FMU state got, serialized and deserialized half
  way, set after the stop time and stepped on from again, which gives the same values.
* The plain host (tests/native/host.c): two instances side by side over 300 steps of
  T = 1/300 s, with ramped inputs (the process also reading a burr table file).

The inputs put each model in motion: the tool on the edge, torques on the arm, the
controller's arm off its start pose (tests/native/test_alone_at_defaults.py runs each FMU at
its defaults and its DefaultExperiment)."""
from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest
from fmpy import read_model_description

from native_drive import write_table
from native_host import run_host

ROLES = ("Process", "Trajectory", "Plant", "Controller", "Sensors")
#: the FMI Library checker's defaults (for an FMU without a DefaultExperiment)
STOP, N_STEPS = 1.0, 500
T = 1.0 / 300.0
#: Real inputs a + b t per role (the checker holds a)
INPUTS = {
    "Process": {"x_tip[1]": (0.8501, 0.0), "x_tip[2]": (-0.09, 0.05), "v_tip[1]": (1e-3, 0.0),
                "v_tip[2]": (0.05, 0.0)},
    "Trajectory": {"r_t": (-0.08, 0.01), "dr_t": (0.01, 0.0), "f_t": (0.4, 0.0)},
    "Plant": {"tau[1]": (0.3, 0.1), "tau[2]": (-0.1, 0.0), "F_tip[1]": (-0.5, 0.0)},
    "Controller": {"q_r[1]": (-0.87, 0.0), "q_r[2]": (1.9, 0.0), "dq_r[1]": (0.01, 0.0),
                   "q_f[1]": (1e-4, 0.0), "lambda": (1.8, 0.0), "f_t": (0.4, 0.0),
                   "r_td": (-0.079, 0.0), "dr_td": (0.01, 0.0)},
    "Sensors": {"eps[1]": (2e-5, 1e-4), "eps[3]": (-1e-5, 0.0), "q_r_true[1]": (-0.87, 0.05),
                "q_r_true[2]": (1.55, 0.0), "lambda_true": (1.0, 0.2), "f_t_true": (0.2, 0.0)},
}
MEMCHECK = ("--error-exitcode=99", "--leak-check=full", "--errors-for-leak-kinds=definite",
            "-q")


@pytest.fixture(scope="module")
def valgrind():
    exe = shutil.which("valgrind")
    if exe is None:
        pytest.skip("valgrind is not installed")
    return [exe, *MEMCHECK]


def _fmu(dist, role):
    fmu = dist / "fmus" / f"{role}Native.fmu"
    if not fmu.exists():
        pytest.skip(f"{fmu.name} was not built (no C compiler)")
    return fmu


def _check(checker, fmu, folder, prefix=()):
    md = read_model_description(str(fmu))
    by = {t: [] for t in ("Real", "Integer", "Boolean", "String")}
    for v in md.modelVariables:
        by["Integer" if v.type == "Enumeration" else v.type].append(str(v.valueReference))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    role = md.coSimulation.modelIdentifier.removesuffix("Native")
    args = [*prefix, str(checker), str(folder / "binaries" / "linux64" /
                                        f"{md.coSimulation.modelIdentifier}.so"),
            (folder / "resources").as_uri(), md.guid, repr(STOP), repr(STOP / N_STEPS),
            "--no-python", "--state"]
    for t, vrs in by.items():
        args += [f"--{t.lower()}", ",".join(vrs) or "-"]
    for name, (a, _) in INPUTS[role].items():
        args += ["--in", f"{vr[name]}={a!r}"]
    p = subprocess.run(args, capture_output=True, text=True, env={}, timeout=600)
    return md, by, p


def _memcheck_clean(p):
    assert p.returncode == 0, p.stderr[-4000:]
    assert "Invalid read" not in p.stderr and "Invalid write" not in p.stderr, p.stderr[-4000:]
    assert "definitely lost" not in p.stderr, p.stderr[-4000:]


@pytest.mark.parametrize("role", ROLES)
def test_the_checkers_calls_without_python(dist, checker, unpacked, role):
    fmu = _fmu(dist, role)
    md, by, p = _check(checker, fmu, unpacked(fmu))
    assert p.returncode == 0, p.stderr[-3000:]
    assert "library unloaded" in p.stderr
    first, again = (np.array([float(x) for x in line.split(",")]) for line in p.stdout.split())
    assert first[0] == STOP and len(first) == 1 + len(by["Real"])
    assert np.all(np.isfinite(first))
    np.testing.assert_array_equal(again, first)     # the state set half way: the same run on


@pytest.mark.parametrize("role", ROLES)
def test_the_checkers_calls_under_valgrind(dist, checker, unpacked, valgrind, role):
    fmu = _fmu(dist, role)
    _, _, p = _check(checker, fmu, unpacked(fmu), prefix=valgrind)
    _memcheck_clean(p)
    assert "library unloaded" in p.stderr


@pytest.mark.parametrize("role", ROLES)
def test_the_plain_host_under_valgrind(dist, c_host, unpacked, valgrind, role, tmp_path):
    fmu = _fmu(dist, role)
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outs = [v.valueReference for v in md.modelVariables if v.causality == "output"]
    extra = ["--no-python", "--instances", "2"]
    if role == "Process":
        table = write_table(tmp_path / "burr.csv", [(-0.1, 0.0), (-0.05, 1e-3), (0.0, 2.5e-3),
                                                    (0.1, 0.0)])
        extra += ["--string", f"{vr['burr_table']}={table}"]
    p = run_host(c_host, unpacked(fmu), md, 300, T, env={},
                 inputs={vr[k]: ab for k, ab in INPUTS[role].items()}, outputs=outs,
                 extra=extra, timeout=600, prefix=valgrind)
    _memcheck_clean(p)
    y = np.array([[float(x) for x in line.split(",")] for line in p.stdout.splitlines()])
    assert y.shape == (301, 1 + len(outs)) and np.all(np.isfinite(y))
    assert np.ptp(y[:, 1:], axis=0).max() > 0                 # the model moves
