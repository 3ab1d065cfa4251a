"""Studies under faults, each made by killing or stopping real processes on 127.0.0.1: a
scheduler killed mid-study, case processes killed from outside (once, in every run, with
their worker), a case overrunning its timeout, a disk filling up (a small tmpfs of its own),
damaged case files, a second client on one results folder, a killed client, Ctrl-C on the
study's process group. Each study is a few cases of 0.2-0.3 s, held by a gate
(tests/gates.py) where a test acts while a case runs.

The workers of these tests keep the machine's cache, and so every case's temporary files,
under a TMPDIR of their own, which each test checks: no file outlives its case."""
from __future__ import annotations

import fcntl
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from orchestration.sweep import results as R
from orchestration.sweep import run as command
from orchestration.sweep import scratch

from .conftest import ROOT, write_study
from .test_dask_cli import DASK, _scheduler_address

#: bounds on starting a cluster, a client and running a few 0.3 s cases (seconds on a quiet
#: machine): hang detectors, far above what a slow or loaded machine takes
LIMIT = 300.0
STUDY = ('stop_time = 0.3\nfigures = ["rms_lambda_error"]\n[grid]\n'
         '"Controller.K_p" = [100, 200, 300, 400]\n')


@pytest.fixture(scope="module")
def worker_tmp(tmp_path_factory) -> Path:
    """The TMPDIR of the workers of :func:`fault_cluster` and of the studies run here."""
    return tmp_path_factory.mktemp("worker_tmp")


@pytest.fixture(scope="module")
def fault_cluster(worker_tmp):
    distributed = pytest.importorskip("distributed")
    import logging
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None,
                                  silence_logs=logging.CRITICAL,
                                  env={"TMPDIR": str(worker_tmp)}) as c:
        yield c


def _leftovers(tmp: Path) -> list[str]:
    """Files in the runners' scratch folders under the TMPDIR ``tmp`` (a live runner keeps
    an empty one), and scratch folders whose lock no process holds."""
    left = []
    for root in Path(tmp).glob("deburr_sweep_*/scratch"):
        left += [str(p) for p in root.glob("runner-*/**/*")]
        left += [str(p) for p in root.glob(".new-*")]
        for lock in root.glob("runner-*.lock"):
            fd = os.open(lock, os.O_RDWR)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                left.append(f"{lock} (no process holds it)")
            except OSError:
                pass
            finally:
                os.close(fd)
    return left


def _no_leftovers(tmp: Path, limit: float = 20.0) -> None:
    """No temporary file of a case is left once the processes running cases have ended
    (a runner whose worker is gone notices it within a second)."""
    deadline = time.monotonic() + limit
    while (left := _leftovers(tmp)) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not left, left


def _sweep(study: Path, out: Path, dist: Path, *args, tmp: Path, **popen):
    """``deburr sweep`` in a process of its own (TMPDIR ``tmp``), as a user runs it."""
    env = {**os.environ, "TMPDIR": str(tmp)}
    return subprocess.Popen([sys.executable, "-m", "orchestration.cli.main", "sweep",
                             str(study), "--out", str(out), "--dist", str(dist), "--quiet",
                             *args], cwd=ROOT, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **popen)


def _wait(cond, proc=None, limit: float = LIMIT, what: str = "") -> None:
    deadline = time.monotonic() + limit
    while not cond():
        if proc is not None and proc.poll() is not None:
            raise AssertionError(f"the study ended first ({what}): {proc.communicate()}")
        assert time.monotonic() < deadline, f"not after {limit:g} s: {what}"
        time.sleep(0.02)


def _jsons(out: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in (out / "cases").glob("*.json")}


def _errors(err: str) -> list[str]:
    """The lines of ``deburr``'s stderr that are not its progress lines (``<study>: ...``)."""
    return [ln for ln in err.splitlines() if ln and not ln.startswith("study: ")]


@pytest.mark.skipif(not DASK.exists(), reason="no dask CLI beside this Python")
def test_lost_scheduler_exits_as_interrupted_and_resumes(tmp_path, gated, gate, dist_system,
                                                        fault_cluster, worker_tmp):
    """``dask scheduler`` killed (SIGKILL) while a case is done and another held by its one
    worker: one line, exit 130, study.csv with the one row, no plots; the same command on a
    scheduler again runs only the other three."""
    sched_file = tmp_path / "scheduler.json"
    env = {**os.environ, "TMPDIR": str(worker_tmp)}
    procs = [subprocess.Popen([str(DASK), "scheduler", "--host", "127.0.0.1", "--port", "0",
                               "--dashboard-address", "127.0.0.1:0",
                               "--scheduler-file", str(sched_file)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        address = _scheduler_address(sched_file, procs[0])
        procs.append(subprocess.Popen(
            [str(DASK), "worker", "--scheduler-file", str(sched_file), "--host", "127.0.0.1",
             "--dashboard-address", "127.0.0.1:0", "--nthreads", "1", "--nworkers", "1"],
            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        import distributed
        with distributed.Client(address, timeout="120s") as c:
            c.wait_for_workers(1, timeout=LIMIT)
        g = gate()
        g.tickets(1)
        p = write_study(tmp_path, STUDY, scenario=gated(g, at=0.1).name)
        out = tmp_path / "out"
        proc = _sweep(p, out, dist_system, "--scheduler", address, tmp=worker_tmp)
        _wait(lambda: len(_jsons(out)) == 1 and len(g.held()) == 1, proc, what="1 done, 1 held")
        procs[0].kill()                                   # the scheduler
        _, err = proc.communicate(timeout=LIMIT)
        assert proc.returncode == 130, err
        (line,) = _errors(err)
        assert line == (f"deburr: lost the Dask scheduler at {address}: 1 of 4 cases done "
                        f"and kept in {out}; run again with --resume for the others"), err
        assert len(R.read_table(out / "study.csv")) == 1
        assert not (out / "plots").exists()
        first = _jsons(out)
        assert len(first) == 1
        g.open()
        # resumed on another scheduler: the other three cases only
        assert command.run_study(p, out, dist_system, scheduler=fault_cluster.scheduler_address,
                                 resume=True, quiet=True) == 0
        rows = R.read_table(out / "study.csv")
        assert [(r["Controller.K_p"], r["status"]) for r in rows] == \
            [("100", "ok"), ("200", "ok"), ("300", "ok"), ("400", "ok")]
        after = _jsons(out)
        assert all(after[n] == b for n, b in first.items())
    finally:
        for pr in reversed(procs):
            pr.terminate()
        for pr in reversed(procs):
            try:
                pr.wait(timeout=30)
            except subprocess.TimeoutExpired:
                pr.kill()
                pr.wait()
    _no_leftovers(worker_tmp)


def _held_anew(g, before: set[int]) -> int:
    """The pid of a run the gate holds that is not one of ``before``."""
    _wait(lambda: set(g.held()) - before, what="a case held")
    return (set(g.held()) - before).pop()


def _meanwhile(act):
    """``act()`` in a thread of its own while the caller runs a study in the main thread
    (where its signal handlers go); join it with the returned function, which re-raises
    what ``act`` raised."""
    import threading
    box: list = []

    def run():
        try:
            act()
        except BaseException as exc:   # noqa: BLE001 - re-raised by join
            box.append(exc)
    th = threading.Thread(target=run)
    th.start()

    def join():
        th.join(LIMIT)
        assert not th.is_alive()
        if box:
            raise box[0]
    return join


def test_killed_case_process_is_run_again_then_crashed(tmp_path, gated, gate, dist_system,
                                                       fault_cluster, worker_tmp):
    """A case whose process is killed (SIGKILL, as the out-of-memory killer does) is run
    again; killed in each of its 1 + CRASH_RETRIES runs, it is a row ``crashed``, and the
    next run of the study runs it again. A case overrunning its timeout has its process
    stopped. After each, no temporary file is left."""
    from orchestration.sweep.engine import CRASH_RETRIES
    sched = fault_cluster.scheduler_address

    def study(name, kp, extra=""):
        g = gate()
        p = write_study(tmp_path, f'stop_time = 0.3\n{extra}[grid]\n"Controller.K_p" = [{kp}]\n',
                        name=f"{name}.toml", scenario=gated(g, at=0.1).name)
        return g, p, tmp_path / name

    def run(p, out):
        return command.run_study(p, out, dist_system, scheduler=sched, quiet=True, plot=False)

    # killed once: run again, and done
    g, p, out = study("once", 100)
    killed: set[int] = set()

    def kill_once():
        try:
            pid = _held_anew(g, set())
            os.kill(pid, signal.SIGKILL)
            killed.add(pid)
            _held_anew(g, killed)                         # its second run
        finally:
            g.open()
    join = _meanwhile(kill_once)
    assert run(p, out) == 0
    join()
    (rec,) = [json.loads(b) for b in _jsons(out).values()]
    assert (rec["status"], rec["runs"]) == ("ok", 2) and rec["pid"] not in killed
    _no_leftovers(worker_tmp)

    # killed in every run: crashed, after 1 + CRASH_RETRIES runs
    g, p, out = study("every", 200)
    killed.clear()

    def kill_every():
        for _ in range(1 + CRASH_RETRIES):
            pid = _held_anew(g, killed)
            killed.add(pid)
            os.kill(pid, signal.SIGKILL)
    join = _meanwhile(kill_every)
    assert run(p, out) == 0                               # a crashed case is a row
    join()
    (row,) = R.read_table(out / "study.csv")
    assert row["status"] == "crashed"
    assert row["message"] == (f"the case's process ended with signal SIGKILL (in each of its "
                              f"{1 + CRASH_RETRIES} runs)")
    (rec,) = [json.loads(b) for b in _jsons(out).values()]
    assert rec["runs"] == 1 + CRASH_RETRIES and rec["pid"] in killed
    assert len(killed) == 1 + CRASH_RETRIES
    _no_leftovers(worker_tmp)
    g.open()
    assert run(p, out) == 0                               # a crashed case is run again
    (rec,) = [json.loads(b) for b in _jsons(out).values()]
    assert (rec["status"], rec["runs"]) == ("ok", 1)

    # overrunning its timeout (held by a gate that does not open): its process is
    # stopped, the row says so
    g, p, out = study("slow", 300, extra="case_timeout = 0.5\n")
    assert run(p, out) == 0
    (row,) = R.read_table(out / "study.csv")
    assert (row["status"], row["category"]) == ("failed", "timeout")
    _no_leftovers(worker_tmp)


def test_scratch_of_processes_killed_together_is_removed(tmp_path):
    """A scratch folder stays while a process holds its lock, and is removed by the next
    one made once its holders are killed (a worker and its runner killed together)."""
    cache = tmp_path / "cache"
    code = ("import sys, time\n"
            "from orchestration.sweep.scratch import Scratch\n"
            f"s = Scratch({str(cache)!r})\n"
            "(s.folder / 'case.csv').write_text('t,x\\n')\n"
            "print(s.folder, flush=True)\n"
            "time.sleep(120)\n")
    proc = subprocess.Popen([sys.executable, "-c", code], cwd=ROOT, stdout=subprocess.PIPE,
                            text=True)
    try:
        folder = Path(proc.stdout.readline().strip())
        assert (folder / "case.csv").is_file()
        mine = scratch.Scratch(cache)                     # the other's is held: kept
        assert (folder / "case.csv").is_file()
    finally:
        proc.kill()
        proc.wait()
    again = scratch.Scratch(cache)                        # its holder is gone: removed
    assert not folder.exists() and not folder.with_name(folder.name + ".lock").exists()
    assert mine.folder.is_dir() and again.folder.is_dir()
    mine.remove()
    again.remove()
    assert list((cache / "scratch").iterdir()) == []


@pytest.fixture
def small_disk(tmp_path):
    """A file system of 2 MiB of its own (a tmpfs: mounting needs root), to fill up."""
    d = tmp_path / "disk"
    d.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", str(d)],
                       capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip(f"a full disk is made with a small tmpfs, which cannot be mounted here: "
                    f"{r.stderr.strip()}")
    try:
        yield d
    finally:
        subprocess.run(["umount", "-l", str(d)], capture_output=True)


def _fill(disk: Path, leave: int = 0) -> Path:
    """Fill ``disk`` but ``leave`` blocks of it; the filler file."""
    filler = disk / "filler"
    fd = os.open(filler, os.O_WRONLY | os.O_CREAT | os.O_APPEND)
    try:
        for chunk in (1 << 16, 4096, 1):
            try:
                while True:
                    os.write(fd, b"\0" * chunk)
            except OSError:
                pass
    finally:
        os.close(fd)
    os.truncate(filler, max(0, filler.stat().st_size - leave * os.statvfs(disk).f_bsize))
    return filler


def _names(folder: Path) -> set[str]:
    return {str(p.relative_to(folder)) for p in folder.rglob("*")}


def test_full_disk_names_the_file_and_resumes(tmp_path, small_disk, gated, gate, dist_system,
                                              fault_cluster, worker_tmp):
    """The disk fills up while two cases are done and two held: one line naming the case
    file that could not be written and saying to run again, exit 5, nothing half-written.
    With room again the same command runs the other two. A disk full when the plots are
    written: the same, naming the plot. A file left half-written by a killed process is
    removed by the next run."""
    sched = fault_cluster.scheduler_address
    g = gate()
    g.tickets(2)
    p = write_study(tmp_path, STUDY, scenario=gated(g, at=0.1).name)
    out = small_disk / "out"
    proc = _sweep(p, out, dist_system, "--scheduler", sched, tmp=worker_tmp)
    _wait(lambda: len(_jsons(out)) == 2 and len(g.held()) == 2, proc, what="2 done, 2 held")
    filler = _fill(small_disk)
    g.open()
    _, err = proc.communicate(timeout=LIMIT)
    assert proc.returncode == 5, err
    (line,) = _errors(err)
    first = _jsons(out)
    ids = json.loads((out / "study.json").read_text())["cases"]
    assert len(first) == 2 and set(first) < {f"{c}.json" for c in ids}
    m = re.fullmatch(r"deburr: error: cannot write (\S+): No space left on device; 2 of 4 "
                     r"cases done and kept in (\S+): make room, then run the same command "
                     r"again \(with --resume\) for the rest", line)
    assert m, line
    failed = Path(m[1])
    assert failed.parent == out / "cases" and failed.name in {f"{c}.json" for c in ids} - set(first)
    assert m[2] == str(out)
    # nothing half-written: the two cases and the table of their two rows, whole
    assert _names(out) == {R.LOCK, "study.json", "study.csv", "cases"} | {
        f"cases/{n}" for n in first}
    assert all(json.loads(b)["status"] == "ok" for b in first.values())
    assert {f"{r['case']}.json" for r in R.read_table(out / "study.csv")} <= set(first)

    # room again: the other two cases
    filler.unlink()
    assert command.run_study(p, out, dist_system, scheduler=sched, quiet=True) == 0
    assert [r["status"] for r in R.read_table(out / "study.csv")] == ["ok"] * 4
    assert all(_jsons(out)[n] == b for n, b in first.items())
    plots = sorted((out / "plots").glob("*.png"))
    assert len(plots) == 1

    # full while the plots are written (room for the table and study.json, not a plot):
    # the first plot named; files left half-written by a killed process are removed
    for f in plots:
        f.unlink()
    partial = [out / ".study.csv.1234.tmp", out / "cases" / f".{ids[0]}.json.1234.tmp"]
    for f in partial:
        f.write_bytes(b"")
    filler = _fill(small_disk, leave=4)
    with pytest.raises(R.OutputError) as exc:
        command.run_study(p, out, dist_system, scheduler=sched, quiet=True)
    m = re.fullmatch(r"cannot write (\S+): No space left on device; every "
                     r"case is done and kept in (\S+): make room, then run the same command "
                     r"again for the plots", str(exc.value))
    assert m and Path(m[1]).parent == out / "plots" and m[1].endswith(".png"), exc.value
    assert m[2] == str(out) and exc.value.exit_code == 5
    assert list((out / "plots").iterdir()) == []
    assert not any(f.exists() for f in partial)
    filler.unlink()
    assert command.run_study(p, out, dist_system, scheduler=sched, quiet=True) == 0
    assert len(list((out / "plots").glob("*.png"))) == 1
    _no_leftovers(worker_tmp)


def test_case_files_checked_on_resume(tmp_path, base, dist_system, fault_cluster, capsys):
    """Damaged case files (JSON null, a list, a record without its case, another case's
    file, one cut short, one whose settings are not its case's) are each named in a note
    and their cases run again; the study's rows are then each its own case's figures. A
    case that failed because its CSV could not be written on its worker is run again."""
    sched = fault_cluster.scheduler_address
    p = write_study(tmp_path, 'stop_time = 0.2\n[grid]\n'
                              '"Controller.K_p" = [100, 150, 200, 250, 300, 350, 400, 450]\n')
    out = tmp_path / "out"
    assert command.run_study(p, out, dist_system, scheduler=sched, quiet=True, plot=False) == 0
    rows = R.read_table(out / "study.csv")
    files = [out / "cases" / f"{r['case']}.json" for r in rows]
    before = [f.read_bytes() for f in files]
    tampered = json.loads(before[5])
    tampered["settings"]["stop_time"] = 12.0
    files[0].write_text("null")
    files[1].write_text("[1, 2]")
    files[2].write_text('{"status": "ok"}')
    files[3].write_bytes(before[4])                     # another case's file
    files[4].write_bytes(before[4][:len(before[4]) // 2])
    files[5].write_text(json.dumps(tampered))
    full = json.loads(before[7])
    full.update(status="failed", category="output", message="cannot write case.csv")
    files[7].write_text(json.dumps(full))
    capsys.readouterr()
    assert command.run_study(p, out, dist_system, scheduler=sched, quiet=True, plot=False) == 0
    err = capsys.readouterr().err
    notes = [ln for ln in err.splitlines() if ln.startswith("deburr: note: ")]
    assert len(notes) == 6, err
    why = ["a JSON NoneType", "a JSON list", "no case id", f"of case {rows[4]['case']!r}",
           "is not JSON", "settings are not those of the case"]
    for note, f, w in zip(notes, files, why):
        assert note.startswith(f"deburr: note: {f} ") and w in note, note
        assert note.endswith("the case is run again"), note
    assert files[6].read_bytes() == before[6]           # the sound one: not run again
    again = R.read_table(out / "study.csv")
    assert [r["status"] for r in again] == ["ok"] * 8
    for r0, r1, f in zip(rows, again, files):
        assert r1["case"] == r0["case"] == json.loads(f.read_text())["case"]
        assert r1["rms_lambda_error"] == r0["rms_lambda_error"]     # its own figures


def test_one_client_per_results_folder(tmp_path, gated, gate, dist_system, fault_cluster,
                                       worker_tmp):
    """A second ``deburr sweep`` on a folder in use is refused at once, naming the first
    one's process (exit 5), and runs no case; once the first is killed (SIGKILL), the
    folder is free again and the same command runs what is left."""
    sched = fault_cluster.scheduler_address
    g = gate()
    p = write_study(tmp_path, STUDY, scenario=gated(g, at=0.1).name)
    out = tmp_path / "out"
    first = _sweep(p, out, dist_system, "--scheduler", sched, tmp=worker_tmp)
    try:
        _wait(lambda: len(g.held()) == 2, first, what="2 cases held")
        second = _sweep(p, out, dist_system, "--scheduler", sched, tmp=worker_tmp)
        _, err = second.communicate(timeout=LIMIT)
        assert second.returncode == 5, err
        (line,) = _errors(err)
        assert line == (f"deburr: error: {out} is in use by another deburr sweep (process "
                        f"{first.pid}): wait for it to end, or give another --out")
        assert len(g.held()) == 2 and g.passed() == 0 and not _jsons(out)
    finally:
        first.kill()
        first.communicate()
    g.open()
    assert command.run_study(p, out, dist_system, scheduler=sched, quiet=True, plot=False) == 0
    assert [r["status"] for r in R.read_table(out / "study.csv")] == ["ok"] * 4


def test_ctrl_c_is_quiet_and_resumes(tmp_path, gated, gate, dist_system, fault_cluster):
    """SIGINT to the process group of ``deburr sweep`` on its embedded cluster (Ctrl-C on
    a terminal) while one case is done and two are held: the one line of an interrupted
    study, exit 130; every process it started ends, and no temporary file is left. The same
    command runs the other three."""
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    g = gate()
    g.tickets(1)
    p = write_study(tmp_path, STUDY, scenario=gated(g, at=0.1).name)
    out = tmp_path / "out"
    proc = _sweep(p, out, dist_system, "--workers", "2", tmp=tmp, start_new_session=True)
    try:
        _wait(lambda: len(_jsons(out)) == 1 and len(g.held()) == 2, proc,
              what="1 done, 2 held")
        tree = psutil.Process(proc.pid).children(recursive=True)
        runners = [psutil.Process(pid) for pid in g.held()]
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=LIMIT)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 130, err
    (line,) = _errors(err)
    assert line == (f"deburr: interrupted: 1 of 4 cases done and kept in {out}; run again "
                    "with --resume for the others"), err
    gone, alive = psutil.wait_procs(tree + runners, timeout=30)
    assert not alive, alive
    _no_leftovers(tmp)
    g.open()
    assert command.run_study(p, out, dist_system, scheduler=fault_cluster.scheduler_address,
                             quiet=True, plot=False) == 0
    assert [r["status"] for r in R.read_table(out / "study.csv")] == ["ok"] * 4
