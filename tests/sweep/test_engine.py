"""Studies run on a real LocalCluster of two worker processes: the figures equal those of
``deburr simulate``; a failing case, a case overrunning its timeout, a crashed case process
and a killed worker are rows (or retries), not the end of the study. A case that overruns
or is killed is held by a gate (tests/gates.py) first: it runs when the test acts on it,
however fast the machine."""
from __future__ import annotations

import json
import os
import signal
import threading

import psutil
import pytest

from orchestration.cli import main as cli
from orchestration.sweep import results as R
from orchestration.sweep import run as command

from .conftest import write_study

T = 0.0033333333333333335


def _records(out):
    return {p.stem: json.loads(p.read_text()) for p in (out / "cases").glob("*.json")}


def test_figures_equal_deburr_simulate(tmp_path, base, dist_system, cluster, capsys):
    p = write_study(tmp_path, 'stop_time = 0.3\nkeep_csv = true\n[grid]\n'
                              '"Controller.K_p" = [100, 400]\n"Controller.K_r" = [10.0, 20]\n')
    out = tmp_path / "out"
    rc = command.run_study(p, out, dist_system, scheduler=cluster.scheduler_address, quiet=True)
    assert rc == 0
    rows = R.read_table(out / "study.csv")
    assert [(r["Controller.K_p"], r["Controller.K_r"]) for r in rows] == \
        [("100", "10.0"), ("100", "20"), ("400", "10.0"), ("400", "20")]
    assert all(r["status"] == "ok" for r in rows)
    assert len({r["worker"] for r in rows}) >= 1
    recs = _records(out)
    for r in (rows[1], rows[2]):
        sim = tmp_path / f"sim_{r['case']}"
        assert cli.main(["simulate", str(base), "--out", str(sim), "--dist", str(dist_system),
                         "--no-ablations", "--quiet", "--stop-time", "0.3",
                         "--set", f"Controller.K_p={r['Controller.K_p']}",
                         "--set", f"Controller.K_r={r['Controller.K_r']}"]) == 0
        full = json.loads((sim / "paper_simulation.json").read_text())["variants"]["full"]
        summary = recs[r["case"]]["summary"]
        assert summary and set(summary) <= set(full)
        for k, v in summary.items():
            assert full[k] == v, k                          # bit for bit (JSON floats are exact)
        assert float(r["rms_lambda_error"]) == full["rms_lambda_error"]
        assert (out / "cases" / f"{r['case']}.csv").read_bytes() == (sim / "paper_simulation.csv").read_bytes()
    assert sorted(f.name for f in (out / "plots").glob("*.png")) == sorted(
        f"{f}.png" for f in ("rms_lambda_error", "rms_f_t_error", "feed_error_rel_max",
                             "tool_left_edge"))
    capsys.readouterr()


def test_failing_and_overrunning_cases_are_rows(tmp_path, base, gated, gate, dist_system,
                                                 cluster):
    # Plant.h_max = T: one RK4 step per coupling step T diverges (the plant reports it)
    p = write_study(tmp_path, f'stop_time = 0.25\n[grid]\n"Plant.h_max" = [{T / 2!r}, {T!r}]\n'
                              '"Controller.K_p" = [100, 200]\n')
    out = tmp_path / "out"
    assert command.run_study(p, out, dist_system, scheduler=cluster.scheduler_address,
                             quiet=True) == 0
    rows = R.read_table(out / "study.csv")
    assert [r["status"] for r in rows] == ["ok", "ok", "failed", "failed"]
    assert all("diverged" in r["message"] or "non-finite" in r["message"] for r in rows[2:])
    assert all(r["rms_lambda_error"] == "" for r in rows[2:])
    assert all(float(r["rms_lambda_error"]) > 0 for r in rows[:2])
    # a case overrunning the case timeout: held by a gate that never opens, it cannot
    # finish; its process is stopped, the row says so
    g = gate()
    p = write_study(tmp_path, 'stop_time = 1.0\ncase_timeout = 0.5\n[grid]\n'
                              '"Controller.K_p" = [100]\n', name="slow.toml",
                    scenario=gated(g, at=0.1).name)
    assert command.run_study(p, tmp_path / "slow", dist_system,
                             scheduler=cluster.scheduler_address, quiet=True) == 0
    (r,) = R.read_table(tmp_path / "slow" / "study.csv")
    assert (r["status"], r["category"]) == ("failed", "timeout"), r
    assert "case timeout of 0.5 s" in r["message"]
    assert g.passed() == 0


def _act_when_held(gate, act, done):
    """Once ``gate`` holds a case: ``act(pid of the process running it)``, then open the
    gate (every other case runs through). ``done`` receives the pid acted on."""
    try:
        (pid, *_) = gate.wait_held(1)
        done.append(act(pid))
    finally:
        gate.open()


def _held_study(tmp_path, gated, gate, dist_system, cluster, act, values: str, name: str):
    """A study of the gated scenario over ``Controller.K_p = [values]``: ``act(pid)`` on the
    first case the gate holds, then the gate opened, the study run to its end (exit 0).
    Returns its folder, what ``act`` returned, and the gate."""
    g = gate()
    p = write_study(tmp_path, f'stop_time = 0.3\n[grid]\n"Controller.K_p" = [{values}]\n',
                    scenario=gated(g, at=0.1).name)
    done: list = []
    th = threading.Thread(target=_act_when_held, args=(g, act, done))
    th.start()
    out = tmp_path / name
    try:
        assert command.run_study(p, out, dist_system, scheduler=cluster.scheduler_address,
                                 quiet=True) == 0
    finally:
        th.join()
    assert done
    return out, done, g


def test_crashed_case_process_and_killed_worker(tmp_path, gated, gate, dist_system, cluster):
    """A case process killed mid-case costs a run of the case again in a new process (its
    worker lives on); a worker killed mid-case costs a retry of its case, not the study. The
    cases are held by a gate: the kill comes while the case is known to run. (A case killed
    in every run: tests/sweep/test_study_faults.py.)"""
    def kill_runner(pid):
        os.kill(pid, signal.SIGKILL)
        return pid

    out, killed, g = _held_study(tmp_path, gated, gate, dist_system, cluster, kill_runner,
                                 "100, 200, 300, 400", "crash")
    rows = R.read_table(out / "study.csv")
    assert [r["status"] for r in rows] == ["ok"] * 4, rows
    recs = _records(out)
    (again,) = [r for r in recs.values() if r["runs"] == 2]     # the killed case, run again
    assert all(r["runs"] == 1 for r in recs.values() if r is not again)
    assert again["pid"] != killed[0] and killed[0] not in {r["pid"] for r in recs.values()}
    assert g.passed() == 4

    # now kill the worker process running a case: the scheduler retries the case elsewhere
    def kill_worker(pid):
        runner = psutil.Process(pid)
        assert "orchestration.sweep.runner" in " ".join(runner.cmdline())
        os.kill(runner.ppid(), signal.SIGKILL)
        return pid

    out, killed, _ = _held_study(tmp_path, gated, gate, dist_system, cluster, kill_worker,
                                 "100, 200, 300, 400", "kill")
    rows = R.read_table(out / "study.csv")
    assert [r["status"] for r in rows] == ["ok"] * 4, rows
    # the held case was run again by another process (the held one lost its worker)
    assert killed[0] not in {rec["pid"] for rec in _records(out).values()}


def test_a_case_the_scheduler_drops_is_submitted_again(tmp_path, gated, gate, dist_system,
                                                       cluster):
    """A case's task dropped by the scheduler while the client is connected (Dask's
    ``already forgotten`` when the workers holding the system file went away; here another
    client cancels the held case's task with force) is submitted again, not taken for a lost
    scheduler: every case has its row, exit 0."""
    distributed = pytest.importorskip("distributed")

    def drop(pid):
        with distributed.Client(cluster.scheduler_address, timeout=30) as other:
            keys = other.run_on_scheduler(lambda dask_scheduler: [
                k for k, ts in dask_scheduler.tasks.items()
                if str(k).startswith("deburr-case-") and ts.state == "processing"])
            assert keys
            other.cancel([distributed.Future(k, other) for k in keys], force=True)
        return pid

    out, _, _ = _held_study(tmp_path, gated, gate, dist_system, cluster, drop, "100, 200",
                            "drop")
    assert [r["status"] for r in R.read_table(out / "study.csv")] == ["ok"] * 2