"""Determinism and pause/resume: the same scenario twice gives bit-identical CSVs (in one
process and in a fresh one); a run paused at t1, every FMU's state saved (fmi2GetFMUstate +
fmi2SerializeFMUstate), restored into fresh instances and continued equals one run bit for
bit, through the master API and through ``deburr simulate --save-state / --resume``; each
FMU's hidden state is in its saved state (leaving it out changes the continuation)."""
from __future__ import annotations

import base64
import copy
import json

import numpy as np
import pytest
from fault_helpers import cli_subprocess, write_scenario

from orchestration.master import master as M
from orchestration.master.recorder import MemoryRecorder
from orchestration.scenario.scenario import load
from orchestration.simulate.run import _apply_master_settings
from orchestration.ssp.cell import PAPER_SCENARIO
from orchestration.ssp import ssd as S

T1, T2 = 0.5, 1.0


@pytest.fixture(scope="module")
def cell(dist_system, tmp_path_factory):
    """A factory of fresh masters of the real cell with the paper scenario's settings."""
    sc = load(PAPER_SCENARIO)
    spec = S.read_ssp(dist_system / "DeburringSystem.ssp", tmp_path_factory.mktemp("cell"))

    def make():
        s = copy.deepcopy(spec)
        _apply_master_settings(s, sc)
        return M.Master(s, overrides=sc.parameters)
    return make


def _run(m, stop, rec=None):
    rec = rec or MemoryRecorder([f"{c}.{n}" for c, n, _ in m.columns])
    m.run(stop, rec)
    return rec.result()


@pytest.fixture(scope="module")
def one_run(cell):
    with cell() as m:
        m.initialize()
        return _run(m, T2)


@pytest.fixture(scope="module")
def paused(cell):
    """(rows to T1, the saved state at T1)."""
    with cell() as m:
        m.initialize()
        first = _run(m, T1)
        return first, m.get_state()


def _resume(cell, blob):
    with cell() as m:
        m.initialize()
        m.set_state(blob)
        assert m.t == pytest.approx(T1)
        return _run(m, T2)


def _equal(a, b):
    return a.dtype == b.dtype and all(np.array_equal(a[n], b[n]) for n in a.dtype.names)


def test_same_scenario_twice_gives_identical_csv(tmp_path, cli, dist_system):
    """Twice in this process and once in a fresh interpreter: the same bytes."""
    args = ["--dist", dist_system, "--quiet", "--no-ablations", "--stop-time", "0.5"]
    outs = []
    for k in range(2):
        out = tmp_path / f"run{k}"
        code, _, err = cli("simulate", PAPER_SCENARIO, "--out", out, *args)
        assert code == 0, err
        outs.append(out / "paper_simulation.csv")
    out = tmp_path / "fresh"
    proc = cli_subprocess("simulate", PAPER_SCENARIO, "--out", out, *args)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    outs.append(out / "paper_simulation.csv")
    data = [o.read_bytes() for o in outs]
    assert data[0].count(b"\n") == 1 + 151         # header + rows
    assert data[0] == data[1] == data[2]
    figs = [json.loads(o.with_suffix(".json").read_text())["variants"]["full"] for o in outs]
    for f in figs:
        for k in ("wall_time_s", "real_time_factor", "stepping_wall_s"):
            f.pop(k)
    assert figs[0] == figs[1] == figs[2]


def test_pause_and_resume_equals_one_run(cell, one_run, paused):
    first, blob = paused
    second = _resume(cell, blob)
    assert first["time"][-1] == second["time"][0] == one_run["time"][len(first) - 1]
    assert _equal(first[-1:], second[:1])          # the row at t1, before and after
    assert _equal(np.concatenate([first[:-1], second]), one_run)


def test_the_saved_state_holds_every_hidden_state(paused):
    """What each FMU saves beside its variables: the plant's integrator state, the torque
    held over its last step, its time and the state and time before its last step (the
    stamps' linearization points), the process's removed volume, the trajectory's sampling state,
    the controller's state vector (adaptive estimates, fast-controller state) and its
    sampling state (next sample, communication point, last step size), and their start
    times."""
    st = json.loads(paused[1])
    assert st["format"] == M.Master.STATE_FORMAT and st["m"] == round(T1 / st["h_micro"])
    hidden = {c: json.loads(base64.b64decode(v["state"]))["hidden"] for c, v in st["components"].items()}
    assert set(hidden["Plant"]) == {"x", "tau_held", "t_x", "x_prev", "t_prev"}
    assert len(hidden["Plant"]["x"]) == len(hidden["Plant"]["x_prev"]) == 12
    assert hidden["Plant"]["t_x"] == pytest.approx(T1) and hidden["Plant"]["t_prev"] < T1
    assert len(hidden["Plant"]["tau_held"]) == 2
    assert set(hidden["Process"]) == {"state"}
    assert hidden["Process"]["state"][0] > 0          # material removed by t1 ([m3], a list)
    assert set(hidden["Trajectory"]) == {"state_vec", "t0"} and hidden["Trajectory"]["state_vec"][0] > 0
    assert set(hidden["Controller"]) == {"state", "t0", "k_next", "t_now", "h_last"}


@pytest.mark.filterwarnings("ignore::RuntimeWarning")   # the plant diverging without its state
@pytest.mark.parametrize("component", ["Plant", "Process", "Trajectory", "Controller"])
def test_leaving_out_a_hidden_state_changes_the_continuation(cell, one_run, paused, component):
    """The negative control of the pause/resume test: restoring a component's variables
    but not its hidden state (the fresh instance keeps its initial one) gives another
    continuation, so the test above would see a hidden state that was not saved."""
    first, blob = paused
    st = json.loads(blob)
    c = st["components"][component]
    inner = json.loads(base64.b64decode(c["state"]))
    inner["hidden"] = {k: v for k, v in inner["hidden"].items() if k == "t0"}
    c["state"] = base64.b64encode(json.dumps(inner).encode()).decode()
    rest = one_run[len(first) - 1:]
    with cell() as m:
        m.initialize()
        m.set_state(json.dumps(st).encode())
        rec = MemoryRecorder([f"{c}.{n}" for c, n, _ in m.columns])
        try:
            m.run(T2, rec)
        except M.MasterError as exc:
            # the plant, its integrator back at the initial state (the arm at rest in the
            # start pose) and its time at the start time: the trajectory sees inputs stamped
            # at the start time in its first sample past t1 and refuses the step
            assert component == "Plant", exc
            assert exc.component == "Trajectory" and T1 <= exc.time < T2, exc
            assert f"stamped t_s = 0.0 s" in str(exc), exc
        else:
            assert component != "Plant", "the plant without its hidden state ran to the end"
    second = rec.result()
    assert second["time"][0] == T1
    assert not _equal(second, rest[:len(second)])
    if component != "Plant":
        assert len(second) == len(rest)


def test_save_state_and_resume_from_the_command_line(tmp_path, cli, dist_system):
    args = ["--dist", dist_system, "--quiet"]
    whole, part = tmp_path / "whole", tmp_path / "part"
    code, _, err = cli("simulate", PAPER_SCENARIO, "--out", whole, "--no-ablations",
                       "--stop-time", "1.0", *args)
    assert code == 0, err
    state = tmp_path / "t05.state"
    code, out, err = cli("simulate", PAPER_SCENARIO, "--out", part, "--stop-time", "0.5",
                         "--save-state", state, *args)
    assert code == 0, err
    assert state.exists() and f"state {state}" in out
    code, _, err = cli("simulate", PAPER_SCENARIO, "--out", part, "--stop-time", "1.0",
                       "--resume", state, *args)
    assert code == 0, err
    a = (whole / "paper_simulation.csv").read_bytes()
    b = (part / "paper_simulation.csv").read_bytes()
    assert a.count(b"\n") == 1 + 301 and a == b


def test_resume_from_a_bad_state_file(tmp_path, cli, dist_system, chain):
    out = tmp_path / "o"
    out.mkdir()
    (out / "paper_simulation.csv").write_text("")
    bad = tmp_path / "bad.state"
    bad.write_text("{not json")
    args = ["--dist", dist_system, "--quiet", "--out", out, "--stop-time", "1.0"]
    code, _, err = cli("simulate", PAPER_SCENARIO, "--resume", bad, *args)
    assert code == 2 and "not a saved master state" in err
    code, _, err = cli("simulate", PAPER_SCENARIO, "--resume", tmp_path / "nope", *args)
    assert code == 2 and "cannot read the state file" in err
    # the state of another system
    with M.Master(S.read_ssp(chain(), tmp_path / "x")) as m:
        pass
    other = tmp_path / "other.state"
    other.write_text(json.dumps({"format": M.Master.STATE_FORMAT, "components": {"Src": {}},
                                 "start_time": 0.0, "h_micro": 0.1, "algorithm": "gauss-seidel",
                                 "m": 1, "time": 0.1}))
    code, _, err = cli("simulate", PAPER_SCENARIO, "--resume", other, *args)
    assert code == 2 and "the saved state is of components ['Src'], this system has" in err


def test_resume_without_the_results_to_continue(tmp_path, cli, dist_system, paused):
    state = tmp_path / "s.state"
    state.write_bytes(paused[1])
    code, _, err = cli("simulate", PAPER_SCENARIO, "--dist", dist_system, "--quiet",
                       "--out", tmp_path / "empty", "--resume", state)
    assert code == 2 and "paper_simulation.csv, which does not exist" in err


def test_save_state_of_fmus_that_cannot_is_refused_before_the_run(tmp_path, cli, chain, fmi_calls):
    sc = write_scenario(tmp_path / "c.toml", system=chain(), stop_time=0.5)
    code, _, err = cli("simulate", sc, "--out", tmp_path / "o", "--quiet", "--save-state",
                       tmp_path / "s.state")
    assert code == 2
    assert ("component Src cannot save its state: its FMU declares canGetAndSetFMUstate / "
            "canSerializeFMUstate false") in err
    assert not fmi_calls
