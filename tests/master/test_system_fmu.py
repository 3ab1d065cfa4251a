"""The whole cell as one FMU: ``fmpy simulate dist/DeburringSystem.fmu`` equals the
master on the same scenario bit for bit, its parameters are the parameter records' (set on
the FMU as ``deburr simulate --set`` sets them), and its failures reach the FMI logger."""
from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from orchestration.scenario.scenario import load
from orchestration.simulate import run
from orchestration.ssp import cell

STOP = 0.5


def test_system_fmu_validates(dist_system):
    assert validate_fmu(str(dist_system / "DeburringSystem.fmu")) == []


def test_ssp_check_reports_no_problem(dist_system):
    from orchestration.validate.checks import validate_ssp
    assert validate_ssp(dist_system / "DeburringSystem.ssp") == []


def test_system_fmu_equals_the_master(dist_system, tmp_path):
    sc = load(cell.PAPER_SCENARIO)
    sc.stop_time = STOP
    rec, _, _ = run.run_one(sc, dist_system / "DeburringSystem.ssp", tmp_path / "m.csv")
    ref = rec.result()
    T = sc.parameters["Controller"]["T"]
    res = simulate_fmu(str(dist_system / "DeburringSystem.fmu"), stop_time=STOP, step_size=T,
                       output_interval=T)
    assert len(res) == len(ref)
    np.testing.assert_array_equal(res["time"], ref["time"])
    from orchestration.master.system_slave import OUTPUTS
    for name, (comp, var) in OUTPUTS.items():
        np.testing.assert_array_equal(res[name], ref[f"{comp}.{var}"], err_msg=name)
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


# ---------------------------------------------------------------- parameters
def _variables(dist_system):
    from fmpy import read_model_description
    md = read_model_description(str(dist_system / "DeburringSystem.fmu"))
    return {v.name: v for v in md.modelVariables if v.causality == "parameter"}


def test_every_scenario_parameter_is_exposed_from_its_record(dist_system):
    from fmus.params import fields
    from orchestration.master.system_slave import RECORDS
    from orchestration.scenario.scenario import START_KEYS, component_records
    from orchestration.ssp.cell import COMPONENTS

    # the system FMU wraps DeburringSystem.ssp: the records of its components
    records = {c: r for c, r in component_records().items() if c in COMPONENTS}
    assert RECORDS == records
    params = _variables(dist_system)
    expected = {f"{c}.{f.name}": f for c, rec in records.items() for f in fields(rec)
                if f.metadata["causality"] == "parameter"}
    # and the String parameters: the burr table's path, the contour's table in the process
    # and the controller, the burr profile as a table
    strings = {"Process.burr_table", "Process.edge", "Process.burr_profile", "Controller.edge"}
    assert set(params) == set(expected) | strings | {f"start.{k}" for k in START_KEYS}
    assert all(params[n].type == "String" for n in strings)
    for name, f in expected.items():
        v, m = params[name], f.metadata
        assert (v.unit or "1") == m["unit"] or m["unit"] == "1", name
        assert v.description.startswith(m["doc"]), name
        assert (None if v.min is None else float(v.min)) == m["lo"], name
        assert (None if v.max is None else float(v.max)) == m["hi"], name
    assert params["Controller.K_p"].unit == "N.s/m" and params["Plant.l1"].unit == "m"
    assert params["start.r_t"].unit == "m" and params["Process.burr_table"].type == "String"


def test_defaults_are_the_ssp_values(dist_system, tmp_path):
    from orchestration.ssp.ssd import read_ssp
    spec = read_ssp(dist_system / "DeburringSystem.ssp", tmp_path)
    params = _variables(dist_system)
    for c in spec.components:
        for p, value in c.parameters.items():
            assert float(params[f"{c.name}.{p}"].start) == value, (c.name, p)
    assert spec.start == {"r_t": -0.08, "r_n": 0.0, "elbow": 1.0}
    assert [float(params[f"start.{k}"].start) for k in ("r_t", "r_n", "elbow")] == [-0.08, 0.0, 1.0]


def _cli_run(dist_system, tmp_path, scenario, *sets, stop=0.2):
    from fmpy.util import read_csv

    from orchestration.cli import main as cli
    out = tmp_path / "cli"
    args = ["simulate", str(scenario), "--dist", str(dist_system), "--out", str(out),
            "--no-ablations", "--quiet", "--stop-time", str(stop)]
    for s in sets:
        args += ["--set", s]
    assert cli.main(args) == 0
    return read_csv(next(out.glob("*.csv")))


def _fmu_run(dist_system, start_values, stop=0.2, T=1.0 / 300.0):
    return simulate_fmu(str(dist_system / "DeburringSystem.fmu"), stop_time=stop, step_size=T,
                        output_interval=T, start_values=start_values)


def _assert_same(res, ref):
    from orchestration.master.system_slave import OUTPUTS
    np.testing.assert_array_equal(res["time"], ref["time"])
    for name, (comp, var) in OUTPUTS.items():
        np.testing.assert_array_equal(res[name], ref[f"{comp}.{var}"], err_msg=name)


def test_a_gain_set_on_the_fmu_acts_as_deburr_simulate_set(dist_system, tmp_path):
    ref = _cli_run(dist_system, tmp_path, cell.PAPER_SCENARIO, "Controller.K_p=100")
    res = _fmu_run(dist_system, {"Controller.K_p": 100.0})
    _assert_same(res, ref)
    plain = _fmu_run(dist_system, {})
    assert not np.array_equal(plain["tau[1]"], res["tau[1]"])     # the gain reached the law


def test_a_sample_period_set_on_the_fmu_acts_as_deburr_simulate_set(dist_system, tmp_path):
    ref = _cli_run(dist_system, tmp_path, cell.PAPER_SCENARIO, "Controller.T=0.005",
                   "Trajectory.T=0.005", stop=0.1)
    res = _fmu_run(dist_system, {"Controller.T": 0.005, "Trajectory.T": 0.005}, stop=0.1, T=0.005)
    assert len(res) == 21
    _assert_same(res, ref)


def test_a_start_pose_set_on_the_fmu_acts_as_a_scenario_start(dist_system, tmp_path):
    text = cell.PAPER_SCENARIO.read_text()
    assert "r_t = -0.08" in text
    scenario = tmp_path / "start.toml"
    scenario.write_text(text.replace("r_t = -0.08", "r_t = -0.05"))
    ref = _cli_run(dist_system, tmp_path, scenario, stop=0.1)
    res = _fmu_run(dist_system, {"start.r_t": -0.05}, stop=0.1)
    _assert_same(res, ref)
    assert res["r_t"][0] == pytest.approx(-0.05, abs=1e-3)


def test_the_start_pose_is_the_scenario_loaders():
    from orchestration.master.system_slave import start_pose
    from orchestration.scenario.scenario import apply_start, load
    sc = load(cell.PAPER_SCENARIO)
    for start in ({"r_t": 0.03, "r_n": 0.002, "elbow": -1}, {"r_t": -0.08, "r_n": 0.0, "elbow": 1}):
        sc.start = dict(start)
        apply_start(sc)
        got = start_pose(sc.parameters["Process"], sc.parameters["Plant"], start)
        assert got["Plant"] == {k: sc.parameters["Plant"][k] for k in ("q_r0_1", "q_r0_2")}
        assert got["Trajectory"] == {"r_t0": sc.parameters["Trajectory"]["r_t0"]}


# ---------------------------------------------------------------- failures
def _logged(dist_system, start_values, logging_on=False):
    """A short run with ``start_values``, the host's loggingOn as given; its result (None
    if fmpy raised: a call refused) and the messages of status discard or worse (status,
    message), pythonfmu's own line after a refusal left out."""
    messages = []

    def logger(env, instance, status, category, message):
        messages.append((status, message.decode()))
    try:
        res = simulate_fmu(str(dist_system / "DeburringSystem.fmu"), stop_time=0.05,
                           start_values=start_values, logger=logger, debug_logging=logging_on)
    except FMICallException:
        res = None
    return res, [(st, m) for st, m in messages                 # not the copies warning
                 if st >= 2 and not m.startswith("Fatal py exception encountered")]


LAMBDA_D = ("deburr: error: Controller.lambda_d: parameter lambda_d = -1.0 N is out of range: "
            "it must be >= 0.0 (desired contact normal force lambda_d of eq. 33)")


@pytest.mark.parametrize("logging_on", [False, True])
def test_an_invalid_parameter_is_refused_with_the_records_words(dist_system, logging_on):
    """The value, its unit and its valid range reach the host's logger once, as an error,
    whether logging is on or not; fmi2ExitInitializationMode refuses it (fmpy raises)."""
    res, messages = _logged(dist_system, {"Controller.lambda_d": -1.0}, logging_on)
    assert messages == [(3, LAMBDA_D)]
    assert res is None


def test_an_invalid_parameter_is_refused_at_initialization(dist_system, tmp_path):
    """Through fmpy's FMU2Slave, logging off: fmi2ExitInitializationMode refuses it with the
    error logged (fmi2Fatal: pythonfmu 0.7.0's only refusal there); the instance is in the
    state error: fmi2DoStep is refused (fmi2Discard, fmi2Terminated set), the outputs read
    for debugging are finite, and it is freed."""
    from fmpy import calloc, extract, free, read_model_description
    from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                           fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2Discard,
                           fmi2Fatal, fmi2Terminated)
    fmu = dist_system / "DeburringSystem.fmu"
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    messages = []

    def logger(env, instance, status, category, message):
        messages.append((status, message.decode()))
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(logger)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu), str(tmp_path / "x")),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="system")
    s.instantiate(callbacks=cb, loggingOn=False)
    s.setReal([vr["Controller.lambda_d"]], [-1.0])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    assert messages == []
    with pytest.raises(FMICallException) as refused:
        s.exitInitializationMode()
    assert refused.value.status == fmi2Fatal
    assert messages == [(3, LAMBDA_D)]
    with pytest.raises(FMICallException) as refused:
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1.0 / 300.0)
    assert refused.value.status == fmi2Discard and s.getBooleanStatus(fmi2Terminated)
    assert messages[-1] == (3, "DeburringSystem 'system': fmi2DoStep: not allowed in state error")
    assert np.all(np.isfinite(s.getReal([vr[n] for n in ("lambda", "f_t", "tau[1]")])))
    s.freeInstance()


def test_a_run_failure_is_logged_as_deburr_simulate_prints_it(dist_system, tmp_path):
    p = subprocess.run([sys.executable, "-m", "orchestration.cli.main", "simulate",
                        str(cell.PAPER_SCENARIO), "--dist", str(dist_system), "--out",
                        str(tmp_path / "o"), "--no-ablations", "--quiet", "--stop-time", "0.05",
                        "--set", "Plant.thick1=0.7"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 4
    cli_line = p.stderr.strip().splitlines()[-1]
    assert cli_line.startswith("deburr: error: Plant ")
    _, messages = _logged(dist_system, {"Plant.thick1": 0.7})
    assert (3, cli_line) in messages


def test_a_start_out_of_reach_is_logged(dist_system):
    _, messages = _logged(dist_system, {"start.r_t": 0.9})
    assert messages[0][0] == 3 and "out of reach of the arm" in messages[0][1]
    _, messages = _logged(dist_system, {"start.elbow": 0.0})
    assert messages[0] == (3, "deburr: error: start.elbow = 0.0 must be 1 or -1")
