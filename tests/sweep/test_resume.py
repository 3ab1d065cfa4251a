"""An interrupted study (Ctrl-C of the ``deburr sweep`` process) keeps what finished; run
again, it runs only the cases not done: each case is computed once overall."""
from __future__ import annotations

import json
import signal
import subprocess
import sys
import time

from orchestration.sweep import results as R
from orchestration.sweep import run as command

from .conftest import write_study


def test_interrupted_study_resumes_running_each_case_once(tmp_path, gated, gate, dist_system,
                                                         cluster):
    """Two tickets of a gate let two cases through; the next two are held by it when the
    study is interrupted: exactly two cases are done, whatever the speed of a case."""
    g = gate()
    g.tickets(2)
    sc = gated(g, at=0.1).name
    p = write_study(tmp_path, 'stop_time = 0.5\n[grid]\n'
                              '"Controller.K_p" = [100, 150, 200, 250, 300, 350]\n', scenario=sc)
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "orchestration.cli.main", "sweep", str(p),
                             "--out", str(out), "--dist", str(dist_system), "--quiet",
                             "--scheduler", cluster.scheduler_address],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120
        while len(list((out / "cases").glob("*.json"))) < 2:    # the first two, recorded
            assert time.monotonic() < deadline and proc.poll() is None, proc.communicate()
            time.sleep(0.01)
        g.wait_held(2, proc)                      # two more, held: the study is running
    finally:
        proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "--resume" in err
    first = {f.name: f.read_bytes() for f in (out / "cases").glob("*.json")}
    assert len(first) == 2 and g.passed() == 2, err
    g.open()                                      # the held cases and the rest run through
    rows = R.read_table(out / "study.csv")
    assert sorted(r["case"] + ".json" for r in rows) == sorted(first)

    assert command.run_study(p, out, dist_system, scheduler=cluster.scheduler_address,
                             resume=True, quiet=True) == 0
    after = {f.name: f.read_bytes() for f in (out / "cases").glob("*.json")}
    assert len(after) == 6
    for name, data in first.items():
        assert after[name] == data                  # not run again
    runs = {json.loads(d)["run"] for n, d in after.items() if n not in first}
    assert len(runs) == 1 and runs.isdisjoint({json.loads(d)["run"] for d in first.values()})
    rows = R.read_table(out / "study.csv")
    assert [r["Controller.K_p"] for r in rows] == ["100", "150", "200", "250", "300", "350"]
    assert all(r["status"] == "ok" for r in rows)
    # the same study again: nothing left to run
    mtimes = {f.name: f.stat().st_mtime_ns for f in (out / "cases").glob("*.json")}
    assert command.run_study(p, out, dist_system, quiet=True) == 0
    assert {f.name: f.stat().st_mtime_ns for f in (out / "cases").glob("*.json")} == mtimes
    # another study into this folder: refused unless --resume
    other = write_study(tmp_path, 'stop_time = 0.5\n[grid]\n"Controller.K_p" = [100, 120]\n',
                        name="other.toml", scenario=sc)
    try:
        command.run_study(other, out, dist_system, quiet=True)
    except command.S.StudyError as exc:
        assert "another study" in str(exc)
    else:
        raise AssertionError("another study's folder was reused without --resume")
