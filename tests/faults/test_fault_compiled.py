"""Failures in the compiled stepping loop read as in the Python loop: the same error (its
message, component, time and kind), the same rows kept, the FMUs' life cycles the same; a
step timeout and an interruption stop it as they stop the Python loop."""
from __future__ import annotations

import signal

import pytest
from fault_helpers import logged, step_timeout_runs_out_when, write_scenario
from faulty_fmus import MODES

from orchestration.master import master as M
from orchestration.master.recorder import CsvRecorder
from orchestration.ssp import ssd as S


def _run(tmp_path, ssp, loop, stop=1.0, step_timeout=None, during=None):
    """(the error, the CSV's bytes, the life cycles, the loop it stepped in)."""
    spec = S.read_ssp(ssp, tmp_path / f"x_{loop}")
    m = M.Master(spec, loop=loop, step_timeout=step_timeout)
    error = None
    try:
        m.initialize()
        with CsvRecorder(tmp_path / f"{loop}.csv", [f"{c}.{n}" for c, n, _ in m.columns]) as rec:
            try:
                m.run(stop, rec, progress=during)
            except M.MasterError as exc:
                error = (str(exc), exc.component, exc.time, exc.kind)
    finally:
        m.close()
    return error, (tmp_path / f"{loop}.csv").read_bytes(), m.lifecycle, m.stepping


@pytest.mark.parametrize("mode,at", [("raise", 0.5), ("discard", 0.3), ("nan", 0.5),
                                     ("inf", 0.5), ("error", 0.4)])
def test_a_failure_is_the_same_in_both_loops(tmp_path, chain, mode, at):
    ssp = chain(mode=MODES[mode], fail_at=at)
    ref = _run(tmp_path, ssp, "python")
    got = _run(tmp_path, ssp, "auto")
    assert ref[3] == "python" and got[3] == "compiled"
    assert ref[0] is not None and got[:3] == ref[:3]


def test_a_step_timeout_stops_the_compiled_loop_inside_a_python_fmu(tmp_path, chain, fault_log):
    """The timer armed for the macro step runs out while the FMU hangs in Python code: the
    FMU is stopped there, as in the Python loop."""
    ssp = chain(mode=MODES["hang"], fail_at=0.4)
    with step_timeout_runs_out_when(logged(fault_log, "Src hanging")) as left:
        error, csv, life, used = _run(tmp_path, ssp, "auto", step_timeout=75.0)
    assert used == "compiled" and 0 < left[0] <= 75.0
    assert error == ("Src did not finish doStep within the step timeout of 75 s at t = 0.4 s: "
                     "stopped", "Src", 0.4, "timeout")
    assert csv.count(b"\n") == 1 + 5


def test_an_interruption_stops_the_compiled_loop_at_the_next_micro_step(tmp_path, chain):
    """SIGINT while the loop runs in C (sent from the progress callback, between chunks, and
    honoured at the next micro step): Interrupted, the rows so far kept."""
    from orchestration.master.aborts import Interrupted, interrupt_handlers
    ssp = chain()
    sent = []
    spec = S.read_ssp(ssp, tmp_path / "x")
    with interrupt_handlers(), M.Master(spec) as m:
        def during(frac):
            if not sent:
                sent.append(m.m)
                signal.raise_signal(signal.SIGINT)
        m.initialize()
        with CsvRecorder(tmp_path / "r.csv", [f"{c}.{n}" for c, n, _ in m.columns]) as rec:
            with pytest.raises(Interrupted):
                m.run(1e6, rec, progress=during)
        assert m.stepping == "compiled"
        assert m.m == sent[0] and 0 < m.m < 1e7            # not one micro step further
        assert rec.rows == m.m // m.N + (m.m % m.N > 0)     # every row before it


@pytest.fixture
def fault_log(tmp_path, monkeypatch):
    log = tmp_path / "lifecycle.log"
    monkeypatch.setenv("DEBURR_FAULT_LOG", str(log))
    return log


def test_the_results_json_says_which_loop_stepped(tmp_path, cli, chain):
    import json
    sc = write_scenario(tmp_path / "c.toml", system=chain(), stop_time=0.5)
    code, _, err = cli("simulate", sc, "--out", tmp_path / "out", "--quiet")
    assert code == 0, err
    js = json.loads((tmp_path / "out" / "c.json").read_text())["variants"]["full"]
    assert js["stepping"] == {"loop": "compiled"}


@pytest.mark.parametrize("with_sink", [False, True], ids=["native alone", "then a Python FMU"])
def test_a_slow_native_step_past_the_step_timeout_stops_both_loops(tmp_path, fault_fmus,
                                                                  with_sink):
    """A native FMU's step that takes 1 s in C, against a step timeout of 0.3 s: no Python
    runs in native code, so the timer's handler waits for the call to return; both loops stop
    the run at that macro step, kind "timeout". The message says where the handler could
    run: in the master (the Python loop, between the calls; the compiled loop, whose own
    check sees the macro step overran, when only native code follows), or in the next Python
    FMU's step (the compiled loop calls it before returning to the master)."""
    from fault_helpers import write_system
    if fault_fmus["Native"] is None:
        pytest.skip("no C compiler")
    comps = {"Native": {"u": 1.0, "slow_at": 0.3, "slow_for": 1.0}}
    if with_sink:
        comps["Sink"] = {}
    ssp = write_system(tmp_path / "slow.ssp", fault_fmus, comps,
                       [("Native", "y", "Sink", "u")] if with_sink else [])
    ref = _run(tmp_path, ssp, "python", step_timeout=0.3)
    got = _run(tmp_path, ssp, "auto", step_timeout=0.3)
    assert ref[3] == "python" and got[3] == "compiled"
    master = ("the macro step from t = 0.3 s did not finish within the step timeout of 0.3 s: "
              "stopped", None, 3 * 0.1, "timeout")
    assert ref[0] == master and ref[1] == got[1]
    assert got[0] == (master if not with_sink else
                      ("Sink did not finish doStep within the step timeout of 0.3 s at t = "
                       "0.3 s: stopped", "Sink", 3 * 0.1, "timeout"))
