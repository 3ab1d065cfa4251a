"""The master algorithm: system checks before running, the exact time grid, recording,
SSP round trip, Gauss-Seidel vs Jacobi."""
from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
from fmpy.util import read_csv

from orchestration.build import systemfiles as system
from orchestration.master import master as M
from orchestration.master.recorder import CsvRecorder
from orchestration.scenario.scenario import load
from orchestration.ssp import cell
from orchestration.ssp import ssd as S
from orchestration.ssp import wiring as W


@pytest.fixture(scope="module")
def spec(dist_system, tmp_path_factory):
    return S.read_ssp(dist_system / "DeburringSystem.ssp", tmp_path_factory.mktemp("ssp"))


def test_the_built_system_is_fit_to_run(spec):
    assert W.check_system(spec) == []


def test_ssp_round_trip(spec, tmp_path, dist_system):
    fmus = {c.name: spec.path / c.source for c in spec.components}
    out = S.write_ssp(spec, fmus, tmp_path / "copy.ssp")
    again = S.read_ssp(out, tmp_path / "x")
    assert again.connections == spec.connections
    assert [(c.name, c.source, c.parameters, c.step_divisor) for c in again.components] == \
        [(c.name, c.source, c.parameters, c.step_divisor) for c in spec.components]
    assert (again.macro_step, again.algorithm, again.stop_time) == \
        (spec.macro_step, spec.algorithm, spec.stop_time)


def _broken(spec, change):
    s = copy.deepcopy(spec)
    change(s)
    return W.check_system(s)


def test_output_to_output_connection_is_refused(spec):
    p = _broken(spec, lambda s: s.connections.append(("Plant", "x_tip[1]", "Process", "lambda")))
    assert any("is an output, not an input" in x for x in p)


def test_connection_to_missing_variable_is_refused(spec):
    p = _broken(spec, lambda s: s.connections.append(("Plant", "nope", "Process", "x_tip[1]")))
    assert any("Plant has no variable 'nope'" in x for x in p)


def test_unit_mismatch_is_refused(spec):
    def change(s):
        s.connections = [c for c in s.connections if c[3] != "r_t"]
        s.connections.append(("Process", "lambda", "Trajectory", "r_t"))
    p = _broken(spec, change)
    assert any("units differ (N -> m)" in x for x in p)


def test_unconnected_input_without_value_is_refused(spec):
    p = _broken(spec, lambda s: s.connections.remove(("Process", "f_t", "Trajectory", "f_t")))
    assert p == ["component Trajectory: input 'f_t' is neither connected nor given a value"]


def test_the_coupling_signals_are_connected_and_recorded_only_where_a_cell_uses_them(
        spec, dist_system):
    """The force Jacobians and the stamps of the tool state: a cell without them (the plant's
    force held, Plant.force_jacobian = 0, and Trajectory.stamped = 0) leaves the plant's and
    the trajectory's inputs unconnected (their start 0, unused) and records none of them;
    the standard cell connects and records them; a plant switched on with its coupling
    inputs unconnected is refused, as a trajectory with its stamp unconnected."""
    sc = load(cell.PAPER_SCENARIO)
    sc.parameters["Plant"]["force_jacobian"] = 0
    sc.parameters["Trajectory"]["stamped"] = 0
    bare = system.spec_from_scenario(sc)
    bare.path = spec.path
    assert W.check_system(bare) == []
    coupling = ["dF_dx", "dF_dv", "t_x", "t_s"]
    cols = [(c, n) for c, n, _ in W.recorded_columns(bare, W.load_models(bare))]
    assert not [n for c, n in cols if n.split("[")[0] in coupling]
    assert ("Process", "F_tip[1]") in cols
    assert W.check_system(spec) == []
    scols = [(c, n) for c, n, _ in W.recorded_columns(spec, W.load_models(spec))]
    plant_end = cols.index(("Plant", "tau_applied[2]")) if ("Plant", "tau_applied[2]") in cols \
        else max(i for i, (c, _) in enumerate(cols) if c == "Plant")
    i_contact = cols.index(("Process", "in_contact"))
    assert scols == cols[:plant_end + 1] + [("Plant", "t_x")] + cols[plant_end + 1:i_contact + 1] \
        + [("Process", f"dF_d{w}[{i}]") for w in "xv" for i in range(1, 5)] \
        + [("Process", "t_s")] + cols[i_contact + 1:]
    p = _broken(bare, lambda s: s.components[[c.name for c in s.components].index(
        "Plant")].parameters.update(force_jacobian=1))
    assert p == ["component Plant: inputs " + ", ".join(
        f"dF_d{w}[{i}]" for w in "xv" for i in range(1, 5))
        + ", t_s are not connected, but force_jacobian = 1 uses them"]
    assert W.check_system(bare, overrides={"Plant": {"force_jacobian": 1}}) == p   # --set
    assert W.check_system(bare, overrides={"Trajectory": {"stamped": 1}}) == [
        "component Trajectory: inputs t_s are not connected, but stamped = 1 uses them"]


def test_algebraic_loop_is_found(spec):
    def change(s):
        s.connections = [c for c in s.connections
                         if (c[2], c[3]) != ("Process", "v_tip[1]")]
        s.connections.append(("Process", "dr_n", "Process", "v_tip[1]"))
    p = _broken(spec, change)
    assert any(x.startswith("algebraic loop") and "Process.dr_n" in x for x in p), p


def test_master_grid_is_exact_and_results_read_by_fmpy(spec, tmp_path):
    sc = load(cell.PAPER_SCENARIO)
    from orchestration.simulate.run import _apply_master_settings
    s = copy.deepcopy(spec)
    _apply_master_settings(s, sc)
    with M.Master(s, overrides=sc.parameters) as m:
        m.initialize()
        rec = CsvRecorder(tmp_path / "r.csv", [f"{c}.{n}" for c, n, _ in m.columns])
        m.run(0.2, rec)
        rec.close()
        T = s.macro_step
    res = read_csv(tmp_path / "r.csv")
    k = np.arange(len(res))
    assert len(res) == 61
    assert np.array_equal(res["time"], k * (T / m.N) * m.N) or \
        np.array_equal(res["time"], (k * m.N) * (T / m.N))
    assert "Process.lambda" in res.dtype.names and "Plant.q_f[4]" in res.dtype.names
    # initial outputs were exchanged: the trajectory starts at the tool's position
    assert res["Trajectory.r_td"][0] == pytest.approx(res["Process.r_t"][0], abs=1e-3)
    assert res["Controller.tau[1]"][0] != 0.0


def test_jacobi_runs_and_differs_by_the_coupling_delay_only(spec):
    sc = load(cell.PAPER_SCENARIO)
    from orchestration.simulate.run import _apply_master_settings
    out = {}
    for alg in ("gauss-seidel", "jacobi"):
        s = copy.deepcopy(spec)
        _apply_master_settings(s, sc)
        from orchestration.master.recorder import MemoryRecorder
        with M.Master(s, overrides=sc.parameters, algorithm=alg) as m:
            m.initialize()
            rec = MemoryRecorder([f"{c}.{n}" for c, n, _ in m.columns])
            m.run(0.3, rec)
        out[alg] = rec.result()
    gs, ja = out["gauss-seidel"], out["jacobi"]
    assert np.array_equal(gs["time"], ja["time"])
    assert not np.array_equal(gs["Process.lambda"], ja["Process.lambda"])
    assert np.max(np.abs(gs["Plant.x_tip[2]"] - ja["Plant.x_tip[2]"])) < 1e-3


def test_initial_outputs_are_exchanged_before_the_first_step(spec):
    """The tool starts at r_t = -0.06 m (not the scenario's -0.08 m) and the trajectory's
    value before any sample, r_t0, is 0.05 m, far from both: its first sample, taken when
    it leaves initialization, gives r_td(t0) = r_tc(t0) from the process's r_t, dr_t and
    f_t at t0 only if those were exchanged into it (its unset inputs start at 0)."""
    from bench.inprocess import cell_from_scenario
    from fmus.trajectory import model as tm
    from orchestration.master.recorder import MemoryRecorder
    from orchestration.scenario.scenario import apply_start
    from orchestration.simulate.run import _apply_master_settings
    sc = load(cell.PAPER_SCENARIO)
    sc.start["r_t"] = -0.06
    apply_start(sc)
    sc.parameters["Trajectory"]["r_t0"] = 0.05
    s = copy.deepcopy(spec)
    _apply_master_settings(s, sc)
    with M.Master(s, overrides=sc.parameters) as m:
        m.initialize()
        rec = MemoryRecorder([f"{c}.{n}" for c, n, _ in m.columns])
        m.run(s.macro_step, rec)
    first = rec.result()[0]
    assert first["time"] == 0.0
    assert first["Process.r_t"] == pytest.approx(-0.06, abs=1e-9)      # the start pose
    tp = cell_from_scenario(sc).trajectory
    sampled = tm.init((first["Process.r_t"], first["Process.dr_t"], first["Process.f_t"]), tp)
    assert first["Trajectory.r_td"] == tm.outputs_flat(sampled, 0.0, tp)[0]
    assert first["Trajectory.r_td"] == pytest.approx(-0.06, abs=1e-3)
    unexchanged = tm.outputs_flat(tm.init((0.0, 0.0, 0.0), tp), 0.0, tp)[0]
    assert abs(unexchanged - first["Trajectory.r_td"]) > 0.05
