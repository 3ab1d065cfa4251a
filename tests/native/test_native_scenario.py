"""The paper scenario with the C twin of every role (scenarios/paper_native.toml ->
DeburringSystemNative.ssp, whose four components are PlantNative, ProcessNative,
TrajectoryNative and ControllerNative): the same system but for the components' sources,
and over the full 12 s every recorded column within 1e-9 of its largest magnitude of the
Python cell's, with the same summary figures to the digits `deburr simulate` prints, in
Gauss-Seidel and in Jacobi order (the coupling stamps t_x, t_s make both right).

Measured per role (one twin swapped in at a time): the process and the trajectory bit for
bit (tested together below); the plant and the controller each carry the rounding of their setup (the plant's modal
constants, the controller's design: scipy's Riccati and Lyapunov solvers against the C
ones) into the loop, about 6e-11 of the largest magnitude at worst (in Plant.dq_f[4]). An
entry by entry relative measure means nothing in signals that pass through zero (the
normal velocity v_tip[1] is rounding noise about zero while the tool cuts)."""
from __future__ import annotations

import io
import tempfile
import zipfile
from pathlib import Path

import numpy as np
import pytest
from cell_figures import RTOL, columns_rel, figures, printed

from orchestration.build import systemfiles as system
from orchestration.scenario import expect
from orchestration.scenario.scenario import load
from orchestration.simulate import run
from orchestration.ssp import cell
from orchestration.ssp.ssd import read_ssp
from orchestration.ssp.wiring import check_system

NATIVE_SCENARIO = cell.SCENARIOS / "paper_native.toml"


@pytest.fixture(scope="module")
def native_ssp(dist_system) -> Path:
    ssp = dist_system / "DeburringSystemNative.ssp"
    if not ssp.exists():
        pytest.skip("DeburringSystemNative.ssp was not built (no C compiler)")
    return ssp


def test_the_scenarios_differ_only_in_the_system():
    a, b = load(cell.PAPER_SCENARIO), load(NATIVE_SCENARIO)
    assert b.system == "DeburringSystemNative.ssp" and a.system == "DeburringSystem.ssp"
    same = {k: v for k, v in a.__dict__.items() if k not in ("name", "path", "description", "system")}
    assert same == {k: v for k, v in b.__dict__.items() if k in same}


def test_the_native_ssp_swaps_every_source_for_its_c_twin(dist_system, native_ssp):
    with tempfile.TemporaryDirectory() as t1, tempfile.TemporaryDirectory() as t2:
        a = read_ssp(dist_system / "DeburringSystem.ssp", Path(t1))
        b = read_ssp(native_ssp, Path(t2))
        assert [c.source for c in b.components] == \
            [f"resources/{c.name}Native.fmu" for c in a.components]
        assert a.connections == b.connections
        assert [(c.name, c.parameters, c.step_divisor) for c in a.components] == \
            [(c.name, c.parameters, c.step_divisor) for c in b.components]
        assert check_system(b) == []
    with zipfile.ZipFile(native_ssp) as z:              # C binaries and sources, no Python
        for c in b.components:
            with zipfile.ZipFile(io.BytesIO(z.read(c.source))) as fmu:
                names = fmu.namelist()
            assert any(n.startswith("binaries/") for n in names), c.name
            assert any(n.startswith("sources/") and n.endswith(".c") for n in names), c.name
            assert not any(n.endswith(".py") for n in names), (c.name, names)


def test_paper_scenario_all_native_agrees_with_the_python_cell(native_ssp, paper_python_run,
                                                               tmp_path):
    sc_py, py = paper_python_run
    sc = load(NATIVE_SCENARIO)
    rec, _, _ = run.run_one(sc, native_ssp, tmp_path / "paper_native.csv")
    c = rec.result()
    assert py.dtype.names == c.dtype.names and len(py) == len(c) == round(12.0 * 300) + 1
    np.testing.assert_array_equal(py["time"], c["time"])
    rel = columns_rel(c, py)
    worst = max(rel, key=rel.get)
    print(f"worst column: {worst}, {rel[worst]:.3g} of its largest magnitude")
    assert rel[worst] <= RTOL, worst
    assert printed(sc, c) == printed(sc_py, py)
    assert py["Process.lambda"].max() > 1.0                  # the tool is cutting
    assert sum(line.startswith("section ") for line in printed(sc, c)) == 3


def test_under_jacobi_the_native_cell_agrees_with_the_python_cell(native_ssp, dist_system,
                                                                  paper_python_run, tmp_path):
    """Stepped Jacobi-style (every FMU on the outputs of the previous exchange: the plant's
    force about the state before its last step, the trajectory's inputs a step old, as
    their stamps t_s say): every recorded column of the native cell within RTOL of the
    Python cell's, the same printed figures, every expectation met, and other figures than
    Gauss-Seidel's (the coupling order changes the run)."""
    sc_py, sc = load(cell.PAPER_SCENARIO), load(NATIVE_SCENARIO)
    rec_py, _, alg_py = run.run_one(sc_py, dist_system / sc_py.system, tmp_path / "py.csv",
                                    algorithm="jacobi")
    rec, _, alg = run.run_one(sc, native_ssp, tmp_path / "native.csv", algorithm="jacobi")
    assert alg_py == alg == "jacobi"
    py, c = rec_py.result(), rec.result()
    assert py.dtype.names == c.dtype.names and len(c) == round(12.0 * 300) + 1
    rel = columns_rel(c, py)
    worst = max(rel, key=rel.get)
    print(f"jacobi: worst column: {worst}, {rel[worst]:.3g} of its largest magnitude")
    assert rel[worst] <= RTOL, worst
    lines = printed(sc, c)
    assert lines == printed(sc_py, py)
    outcomes = expect.check(sc, {"full": {**figures(sc, c), "status": "ok"}})
    assert len(outcomes) == 6 and all(o.ok for o in outcomes), [o.line() for o in outcomes]
    assert lines[0] != printed(*paper_python_run)[0]


def test_the_process_and_trajectory_twins_in_the_cell_bit_for_bit(dist_system, paper_python_run,
                                                                 tmp_path):
    """ProcessNative and TrajectoryNative swapped in (the Python plant and controller): the
    Python cell's 12 s, every column bit for bit."""
    sc, py = paper_python_run
    comps = {**cell.COMPONENTS, **{c: cell.NATIVE_COMPONENTS[c] for c in ("Process",
                                                                                "Trajectory")}}
    if not all((dist_system / "fmus" / f).exists() for f in comps.values()):
        pytest.skip("the native FMUs were not built (no C compiler)")
    ssp = system.build_ssp(dist_system, components=comps, name="PTNative",
                           out=tmp_path / "PTNative.ssp")
    rec, _, _ = run.run_one(sc, ssp, tmp_path / "pt.csv")
    got = rec.result()
    assert got.dtype.names == py.dtype.names
    for n in py.dtype.names:
        np.testing.assert_array_equal(got[n], py[n], err_msg=n)


def test_deburr_simulate_runs_the_native_scenario(dist_system, native_ssp, tmp_path):
    from orchestration.cli.main import main
    out = tmp_path / "out"
    assert main(["simulate", str(NATIVE_SCENARIO), "--dist", str(dist_system), "--out", str(out),
                 "--stop-time", "1.0", "--no-ablations", "--quiet"]) == 0
    assert (out / "paper_native.csv").exists()
