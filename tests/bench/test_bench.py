"""Smoke tests of the benchmark's two yardsticks (no timing assertions): the in-process
composition equals the co-simulation bit for bit, and the co-simulation converges to the
tight-tolerance reference as the coupling step shrinks."""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest

from bench import inprocess as ip, reference as rf
from orchestration import master as M, run, system
from orchestration.recorder import MemoryRecorder
from orchestration.scenario import load
from orchestration.ssp import read_ssp

STOP = 0.2


@pytest.fixture(scope="module")
def scenario():
    return load(system.PAPER_SCENARIO)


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


def test_inprocess_results_file_equals_the_cosimulations(dist_system, scenario, tmp_path):
    """Both write every output of the four models at every sample through the same CSV
    recorder: the files are equal byte for byte (the yardstick of the overhead ratio does
    the co-simulation's work, FMI aside)."""
    from orchestration.recorder import CsvRecorder
    spec = read_ssp(dist_system / "DeburringSystem.ssp", tmp_path / "ssp")
    run._apply_master_settings(spec, scenario)
    with M.Master(spec, overrides=scenario.parameters) as m:
        m.initialize()
        columns = [f"{c}.{n}" for c, n, _ in m.columns]
        rec = CsvRecorder(tmp_path / "cosim.csv", columns)
        m.run(STOP, rec, output_every=m.N)
        rec.close()
    ip.simulate(ip.cell_from_scenario(scenario), STOP, record=False,
                csv=tmp_path / "inprocess.csv", columns=columns)
    a, b = (tmp_path / "cosim.csv").read_bytes(), (tmp_path / "inprocess.csv").read_bytes()
    assert a.count(b"\n") == round(STOP / spec.macro_step) + 2      # header + every sample
    assert a == b
