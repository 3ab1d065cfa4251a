"""The paper scenario with the C process FMU swapped in through the system description only
(scenarios/paper_native.toml -> DeburringSystemNative.ssp): the same results as with the
Python one to 1e-9 (measured: bit for bit), over 1 s (the full 12 s run is tested for the
Python cell in tests/test_paper_scenario.py)."""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from native_drive import rel_diff
from orchestration import run, system
from orchestration.scenario import load
from orchestration.ssp import read_ssp

NATIVE_SCENARIO = system.SCENARIOS / "paper_native.toml"
STOP = 1.0


def test_the_scenarios_differ_only_in_the_system(native_fmu):
    a, b = load(system.PAPER_SCENARIO), load(NATIVE_SCENARIO)
    assert b.system == "DeburringSystemNative.ssp" and a.system == "DeburringSystem.ssp"
    same = {k: v for k, v in a.__dict__.items() if k not in ("name", "path", "description", "system")}
    assert same == {k: v for k, v in b.__dict__.items() if k in same}


def test_the_native_ssp_swaps_only_the_process_source(dist_system, native_fmu):
    with tempfile.TemporaryDirectory() as t1, tempfile.TemporaryDirectory() as t2:
        a = read_ssp(dist_system / "DeburringSystem.ssp", Path(t1))
        b = read_ssp(dist_system / "DeburringSystemNative.ssp", Path(t2))
        assert [c.source for c in b.components] == \
            [("resources/ProcessNative.fmu" if c.name == "Process" else c.source)
             for c in a.components]
        assert a.connections == b.connections
        assert [(c.name, c.parameters, c.step_divisor) for c in a.components] == \
            [(c.name, c.parameters, c.step_divisor) for c in b.components]
        from orchestration.wiring import check_system
        assert check_system(b) == []


def test_paper_scenario_with_the_native_process_agrees(dist_system, native_fmu, tmp_path):
    res = {}
    for path in (system.PAPER_SCENARIO, NATIVE_SCENARIO):
        sc = load(path)
        sc.stop_time = STOP
        rec, figures, _ = run.run_one(sc, dist_system / sc.system, tmp_path / f"{sc.name}.csv")
        res[sc.name] = (rec.result(), figures)
    (py, fig_py), (c, fig_c) = res["paper_simulation"], res["paper_native"]
    assert py.dtype.names == c.dtype.names and len(py) == len(c) == round(STOP * 300) + 1
    np.testing.assert_array_equal(py["time"], c["time"])
    worst = max(rel_diff(py[n], c[n]) for n in py.dtype.names)
    print(f"max relative difference over {len(py)} rows x {len(py.dtype.names)} columns: {worst:.3g}")
    assert worst <= 1e-9
    assert fig_py == fig_c
    assert py["Process.lambda"].max() > 1.0                  # the tool is cutting


def test_deburr_simulate_runs_the_native_scenario(dist_system, native_fmu, tmp_path):
    from orchestration.cli import main
    out = tmp_path / "out"
    assert main(["simulate", str(NATIVE_SCENARIO), "--dist", str(dist_system), "--out", str(out),
                 "--stop-time", "1.0", "--no-ablations", "--quiet"]) == 0
    assert (out / "paper_native.csv").exists()
