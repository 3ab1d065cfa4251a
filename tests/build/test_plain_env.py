"""Every FMU runs in a fresh Python environment that has only fmpy, numpy and scipy (the
versions of this one, ``plain_python`` in tests/conftest.py): our package is not installed there, the FMUs carry all their code,
and each gives there what it gives here, bit for bit. The system FMU runs there through
fmpy's command line (``fmpy simulate``) and its API (``fmpy.simulate_fmu``)."""
from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from fmpy.util import read_csv

T = 1.0 / 300.0
#: FMU -> (stop time, step size, start values) of each run
RUNS = {"Plant": (0.01, 1e-3, {"tau[1]": 0.1}),
        "Process": (0.01, 1e-3, {"x_tip[1]": 0.8501, "v_tip[2]": 0.01}),
        "Trajectory": (0.1, T, {"r_t": -0.08, "dr_t": 0.01, "f_t": 0.3}),
        "Controller": (0.1, T, {"q_r[1]": -0.4, "q_r[2]": 1.6, "lambda": 1.5, "f_t": 0.4}),
        "Sensors": (0.1, T, {"eps[1]": 1e-5, "lambda_true": 1.0}),
        "DeburringSystem": (0.1, T, {})}

#: runs each FMU of RUNS with fmpy.simulate_fmu, saves each result as <out>/<name>.npy and
#: says whether our package is importable
SCRIPT = r'''
import importlib.util, json, sys
print("our package:", importlib.util.find_spec("fmus") is not None)
import fmpy
import numpy as np
folder, out, runs = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])
for name, (stop, h, start) in runs.items():
    r = fmpy.simulate_fmu(f"{folder}/{name}.fmu", stop_time=stop, step_size=h,
                          output_interval=h, start_values=start)
    np.save(f"{out}/{name}.npy", r)
    print(name, "ok", len(r))
'''


def _run_all(python, folder, out, cwd, package: bool, runs=RUNS):
    """SCRIPT run by ``python`` (isolated: no PYTHONPATH, no user site, not the checkout on
    sys.path) from ``cwd``, on the FMUs of ``runs`` in ``folder``, where our package is
    importable or not (``package``); the results by name."""
    out.mkdir()
    script = cwd / "run_fmus.py"
    script.write_text(SCRIPT)
    p = subprocess.run([str(python), "-I", str(script), str(folder), str(out), json.dumps(runs)],
                       cwd=cwd, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    assert f"our package: {package}" in p.stdout
    return {name: np.load(out / f"{name}.npy") for name in runs}


@pytest.fixture
def fmu_folder(dist_system, tmp_path):
    """The component FMUs and the system FMU in one folder."""
    folder = tmp_path / "fmus"
    folder.mkdir()
    for name in RUNS:
        src = dist_system / ("fmus" if name != "DeburringSystem" else "") / f"{name}.fmu"
        (folder / f"{name}.fmu").write_bytes(src.read_bytes())
    return folder


def _assert_equal(a, b, what):
    assert a.dtype.names == b.dtype.names, what
    for n in a.dtype.names:
        np.testing.assert_array_equal(a[n], b[n], err_msg=f"{what}: {n}")


def test_every_fmu_runs_without_our_package_as_it_runs_here(plain_python, fmu_folder, tmp_path):
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    plain = _run_all(plain_python, fmu_folder, tmp_path / "plain", cwd, package=False)
    ours = _run_all(sys.executable, fmu_folder, tmp_path / "ours", cwd, package=True)
    for name in RUNS:
        stop, h, _ = RUNS[name]
        assert len(plain[name]) == round(stop / h) + 1, name
        _assert_equal(plain[name], ours[name], name)
    assert plain["DeburringSystem"]["lambda"].max() > 1.0         # in contact: a real run


def test_sensors_native_runs_without_our_package_as_it_runs_here(plain_python, dist, tmp_path):
    """The C twin of the Sensors FMU in the plain environment: what it gives here, and the
    Python FMU's encoders, rates and forces bit for bit (its modal coordinates to the
    calibration's rounding: tests/native/test_sensors_native.py)."""
    if not (dist / "fmus" / "SensorsNative.fmu").exists():
        pytest.skip("SensorsNative.fmu was not built (no C compiler)")
    folder = tmp_path / "fmus"
    folder.mkdir()
    for name in ("Sensors", "SensorsNative"):
        (folder / f"{name}.fmu").write_bytes((dist / "fmus" / f"{name}.fmu").read_bytes())
    runs = {"SensorsNative": RUNS["Sensors"], "Sensors": RUNS["Sensors"]}
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    plain = _run_all(plain_python, folder, tmp_path / "plain", cwd, package=False, runs=runs)
    ours = _run_all(sys.executable, folder, tmp_path / "ours", cwd, package=True, runs=runs)
    _assert_equal(plain["SensorsNative"], ours["SensorsNative"], "SensorsNative")
    c, py = plain["SensorsNative"], plain["Sensors"]
    assert c.dtype.names == py.dtype.names and len(c) == 31
    for n in c.dtype.names:
        if not n.startswith(("q_f", "dq_f")):
            np.testing.assert_array_equal(c[n], py[n], err_msg=n)
    assert np.ptp(c["lambda"]) > 0                     # the force sensor's noise


def _cli(python, fmu, out, cwd):
    """``fmpy simulate`` of ``fmu`` for 0.1 s at T, run by ``python`` isolated from ``cwd``."""
    p = subprocess.run([str(python), "-I", "-m", "fmpy", "simulate", str(fmu),
                        "--stop-time", "0.1", "--step-size", repr(T), "--output-interval", repr(T),
                        "--output-file", str(out)], cwd=cwd, capture_output=True, text=True,
                       timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    return read_csv(str(out))


def test_fmpy_simulate_runs_the_system_fmu_without_our_package(plain_python, fmu_folder,
                                                               tmp_path):
    fmu = fmu_folder / "DeburringSystem.fmu"
    plain = _cli(plain_python, fmu, tmp_path / "plain.csv", tmp_path)
    ours = _cli(sys.executable, fmu, tmp_path / "ours.csv", tmp_path)
    assert len(plain) == 31 and plain["lambda"].max() > 1.0
    _assert_equal(plain, ours, "fmpy simulate")
    assert (tmp_path / "plain.csv").read_bytes() == (tmp_path / "ours.csv").read_bytes()
