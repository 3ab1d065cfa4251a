"""Smoke tests of the benchmark's two yardsticks (no timing assertions): the in-process
composition equals the co-simulation bit for bit, and the co-simulation converges to the
tight-tolerance reference as the coupling step shrinks."""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest

from bench import inprocess as ip
from bench import reference as rf
from orchestration.master import master as M
from orchestration.master.recorder import MemoryRecorder
from orchestration.scenario.scenario import load
from orchestration.simulate import run
from orchestration.ssp import cell
from orchestration.ssp.ssd import read_ssp

STOP = 0.2


@pytest.fixture(scope="module")
def scenario():
    return load(cell.PAPER_SCENARIO)


def test_inprocess_composition_equals_the_cosimulation(dist_system, scenario):
    with tempfile.TemporaryDirectory() as tmp:
        spec = read_ssp(dist_system / "DeburringSystem.ssp", Path(tmp))
        run._apply_master_settings(spec, scenario)
        with M.Master(spec, overrides=scenario.parameters) as m:
            m.initialize()
            rec = MemoryRecorder([f"{c}.{n}" for c, n, _ in m.columns])
            m.run(STOP, rec)
    co = rec.result()
    mine = ip.simulate(ip.cell_from_scenario(scenario), STOP)
    assert np.array_equal(co["time"], mine["time"])
    for a, b in (("Process.lambda", "lambda"), ("Process.r_t", "r_t"), ("Process.f_t", "f_t"),
                 ("Controller.tau[1]", "tau1"), ("Controller.tau[2]", "tau2"),
                 ("Plant.x_tip[1]", "x_tip1")):
        assert np.array_equal(co[a], mine[b]), a


def test_cosimulation_converges_to_the_reference(scenario):
    ref = rf.simulate(ip.cell_from_scenario(scenario), STOP)
    assert ref["n_rhs"] > 0
    dev = {}
    for div in (1, 10):
        r = ip.simulate(ip.cell_from_scenario(scenario, div), STOP)
        np.testing.assert_allclose(r["time"], ref["time"], rtol=0, atol=1e-12)
        dev[div] = np.sqrt(np.mean((r["lambda"] - ref["lambda"]) ** 2))
    assert dev[10] < 0.3 * dev[1]


def _files(dist_system, scenario, tmp_path, algorithm="gauss-seidel", divisor=None):
    """The co-simulation's and the in-process composition's CSV of every output at every
    sample (``divisor``: plant <-> process communication steps per T)."""
    from orchestration.master.recorder import CsvRecorder
    spec = read_ssp(dist_system / "DeburringSystem.ssp", tmp_path / "ssp")
    run._apply_master_settings(spec, scenario)
    if divisor is not None:
        for c in spec.components:
            if c.name in ("Plant", "Process"):
                c.step_divisor = divisor
    with M.Master(spec, overrides=scenario.parameters, algorithm=algorithm) as m:
        m.initialize()
        columns = [f"{c}.{n}" for c, n, _ in m.columns]
        rec = CsvRecorder(tmp_path / "cosim.csv", columns)
        m.run(STOP, rec, output_every=m.N)
        rec.close()
        assert m.N == (divisor or 1)
    ip.simulate(ip.cell_from_scenario(scenario, divisor), STOP, record=False,
                csv=tmp_path / "inprocess.csv", columns=columns, algorithm=algorithm)
    a, b = (tmp_path / "cosim.csv").read_bytes(), (tmp_path / "inprocess.csv").read_bytes()
    assert a.count(b"\n") == round(STOP / spec.macro_step) + 2      # header + every sample
    return a, b


def test_inprocess_results_file_equals_the_cosimulations(dist_system, scenario, tmp_path):
    """Both write every output of the four models at every sample through the same CSV
    recorder: the files are equal byte for byte (the yardstick of the overhead ratio does
    the co-simulation's work, FMI aside)."""
    a, b = _files(dist_system, scenario, tmp_path)
    assert a == b


@pytest.mark.parametrize("divisor", [1, 3])
def test_inprocess_jacobi_equals_the_masters_jacobi(dist_system, scenario, tmp_path, divisor):
    """The master's jacobi mode, every input from the values before the exchange, gives the
    in-process Jacobi composition's file byte for byte, with plant and process coupled
    every T and every T/3; and it is another run than Gauss-Seidel's."""
    a, b = _files(dist_system, scenario, tmp_path / "j", "jacobi", divisor)
    assert a == b
    gs, _ = _files(dist_system, scenario, tmp_path / "gs", "gauss-seidel", divisor)
    assert gs != a and gs.splitlines()[:2] == a.splitlines()[:2]     # the same start


def test_the_native_bench_counts_the_masters_calls(dist):
    """bench.native's system files from the built FMUs, and its measure of the master's own
    cost on the all-native cell (bench/child.py ``overhead``: the loop as it is and with
    every FMI call going to an empty C function): 4 getReal, 4 setReal and 4 doStep per
    controller sample, the plant and process coupled every T."""
    from orchestration.build.native import find_c_compiler
    if find_c_compiler() is None:
        pytest.skip("no C compiler for the native FMUs and the empty FMU")
    from bench import child, native
    with tempfile.TemporaryDirectory() as tmp:
        files = native.ssps(dist, Path(tmp))
        assert set(files) == {"python", "native", "peer"}
        out = child.task_overhead({"ssp": files["native"], "stop_time": 0.1})
    n = 30                                           # samples in 0.1 s at T = 1/300 s
    assert out["calls"] == {"fmi2GetReal": 4 * n, "fmi2SetReal": 4 * n, "fmi2DoStep": 4 * n}
    assert out["n_calls"] == 12 * n and out["loop_empty"] > 0
