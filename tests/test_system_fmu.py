"""The whole cell as one FMU: ``fmpy simulate dist/DeburringSystem.fmu`` equals the
master on the same scenario (to 1e-9), and the SSP passes the checks."""
from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from orchestration import run, system
from orchestration.scenario import load

STOP = 0.5


def test_system_fmu_validates(dist_system):
    assert validate_fmu(str(dist_system / "DeburringSystem.fmu")) == []


def test_ssp_check_reports_no_problem(dist_system):
    from orchestration.checks import validate_ssp
    assert validate_ssp(dist_system / "DeburringSystem.ssp") == []


def test_system_fmu_equals_the_master(dist_system, tmp_path):
    sc = load(system.PAPER_SCENARIO)
    sc.stop_time = STOP
    rec, _, _ = run.run_one(sc, dist_system / "DeburringSystem.ssp", tmp_path / "m.csv")
    ref = rec.result()
    T = sc.parameters["Controller"]["T"]
    res = simulate_fmu(str(dist_system / "DeburringSystem.fmu"), stop_time=STOP, step_size=T,
                       output_interval=T)
    assert len(res) == len(ref)
    np.testing.assert_allclose(res["time"], ref["time"], rtol=0, atol=1e-12)
    from orchestration.system_slave import OUTPUTS
    for name, (comp, var) in OUTPUTS.items():
        np.testing.assert_allclose(res[name], ref[f"{comp}.{var}"], rtol=1e-9, atol=1e-12,
                                   err_msg=name)
    assert res["lambda"].max() > 1.0


def test_fmpy_simulate_command_runs_the_system_fmu(dist_system, tmp_path):
    out = tmp_path / "sys.csv"
    p = subprocess.run([sys.executable, "-m", "fmpy", "simulate",
                        str(dist_system / "DeburringSystem.fmu"), "--stop-time", "0.1",
                        "--output-file", str(out)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    from fmpy.util import read_csv
    r = read_csv(out)
    assert r["time"][-1] == pytest.approx(0.1) and "lambda" in r.dtype.names
