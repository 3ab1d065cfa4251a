"""Running cases: :func:`run_case` computes one case as ``deburr simulate`` computes the
scenario (:func:`orchestration.simulate.run.run_one`, then :func:`orchestration.analysis.figures.summarize`);
:class:`Runner` keeps a process that runs cases one after another in its main thread.

Why a process of its own: a Dask task runs in a worker thread, where the master's per-step
timeout (SIGALRM) cannot fire; an FMU that crashes would take the worker with it; and every
pythonfmu binary a process loads stays mapped. The runner process runs each case in its
main thread (the step timeout works), loads the FMUs from one content-addressed extraction
(:class:`orchestration.ssp.archive.CachedUnpacked`: each binary mapped once), and is replaced
when it dies (the worker runs the case again, or records it ``crashed``:
:func:`orchestration.sweep.engine.case_task`), when a case overruns the study's
case timeout (it is killed: ``failed``, category ``timeout``) and after
:data:`CASES_PER_PROCESS` cases (a bound on anything a model keeps per run).

Protocol: length-prefixed pickles, requests on the runner's stdin, replies on a private copy
of its stdout (fd 1 itself is pointed at stderr, so that an FMU printing cannot corrupt a
reply). The runner ends at end of input, and when its parent process is gone.

A case's temporary files (its CSV, an FMU archive being extracted) are made in the runner's
scratch folder (:mod:`.scratch`), removed when the runner ends, however it ends: none
outlives its case.
"""
from __future__ import annotations

import os
import pickle
import select
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from . import scratch as S

#: a runner process is replaced after this many cases
CASES_PER_PROCESS = 100
#: wall-clock seconds a runner process may take to start (imports), apart from the cases
START_TIMEOUT = 300.0
#: what a runner process sends once it is ready for cases
READY = "ready"
#: the BLAS and OpenMP thread counts of a runner process, unless the environment sets them:
#: one thread each (a study runs a case per core; OpenBLAS's threads on the models' small
#: matrices make the controller's design at initialization several times slower)
ONE_THREAD = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
_LEN = struct.Struct("<Q")


@dataclass
class Request:
    scenario: object                # orchestration.scenario.scenario.Scenario of the case
    ssp: str                        # the system file on this machine
    keep_csv: bool = False


@dataclass
class Reply:
    status: str                     # "ok", "failed" (the simulation failed), "crashed"
    category: str | None = None     # of a failure: fmu-status, non-finite, timeout, output, ...
    message: str = ""
    summary: dict = field(default_factory=dict)   # orchestration.analysis.figures.summarize's figures
    failure: dict = field(default_factory=dict)   # orchestration.simulate.run's failure record
    rows: int = 0
    last_time: float | None = None
    wall_time_s: float = 0.0
    csv: bytes | None = None
    pid: int = 0                    # the runner process
    worker: str | None = None       # the Dask worker's address
    runs: int = 1                   # how many times the case was started (crashes retried)


def run_case(req: Request, unpacked, scratch: Path | None = None) -> Reply:
    """One case, in this process: the figures ``deburr simulate`` writes for the scenario
    (its CSV in a temporary folder under ``scratch``)."""
    # the master and the FMI layer: loaded by the runner process only, not by the client
    from ..analysis import figures as report
    from ..master.master import MasterError
    from ..simulate import run
    sc = req.scenario
    timeout = sc.step_timeout if sc.step_timeout is not None else run.DEFAULT_STEP_TIMEOUT
    with tempfile.TemporaryDirectory(prefix="case-", dir=scratch) as tmp:
        # the rows as .npy unless the CSV is kept: the same doubles, read back for the
        # figures in milliseconds where parsing the CSV takes a fifth of a second
        csv_path = Path(tmp) / ("case.csv" if req.keep_csv else "case.npy")
        ctx: dict = {}
        t0 = time.monotonic()
        try:
            rec, fig, _ = run.run_one(sc, Path(req.ssp), csv_path, {}, ctx=ctx,
                                      step_timeout=timeout, unpacked=unpacked)
        except (MasterError, run.OutputError, run.Interrupted) as exc:
            f = run._failure(exc, csv_path, ctx)
            f.pop("instances", None)
            f.pop("csv", None)           # the runner's own file (the case's: Reply.csv)
            return Reply(status=f["status"], category=f["category"], message=f["message"],
                         failure=f, rows=f["rows"], last_time=f["last_time"],
                         wall_time_s=time.monotonic() - t0, pid=os.getpid(),
                         csv=csv_path.read_bytes() if req.keep_csv and csv_path.exists() else None)
        except Exception as exc:    # noqa: BLE001 - a bad case is a row, not a dead runner
            return Reply(status="failed", category="error", message=f"{type(exc).__name__}: {exc}",
                         wall_time_s=time.monotonic() - t0, pid=os.getpid())
        summary = {}
        if fig:
            summary = report.summarize(rec.result(), fig["Controller.lambda_d"],
                                       fig["Trajectory.f_td"], fig["Trajectory.b3"],
                                       **report.summary_window(sc.summary, sc.stop_time)[0],
                                       end=report.end_settings(fig), edge=sc.edge)
        return Reply(status="ok", summary=summary, rows=rec.rows_flushed, last_time=rec.last_time,
                     wall_time_s=time.monotonic() - t0, pid=os.getpid(),
                     csv=csv_path.read_bytes() if req.keep_csv else None)


def _send(f, obj) -> None:
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    f.write(_LEN.pack(len(data)) + data)
    f.flush()


def _recv(f):
    head = f.read(_LEN.size)
    if len(head) < _LEN.size:
        return None
    return pickle.loads(f.read(_LEN.unpack(head)[0]))


def _watch_parent(parent: int, scratch: Path) -> None:
    while True:
        time.sleep(0.5)
        if os.getppid() != parent:
            S.remove(scratch)
            os._exit(1)


def main(argv=None) -> int:
    """``python -m orchestration.sweep.runner CACHE SCRATCH``: serve cases until end of
    input (SCRATCH: its scratch folder, whose lock it holds through an inherited
    descriptor)."""
    argv = sys.argv[1:] if argv is None else argv
    cache, scratch = Path(argv[0]), Path(argv[1])
    replies = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    signal.signal(signal.SIGINT, signal.SIG_IGN)     # the client stops the study
    threading.Thread(target=_watch_parent, args=(os.getppid(), scratch), daemon=True).start()
    try:
        # the master, the FMI layer and the figures, before the first case's clock starts
        from ..analysis import figures as report  # noqa: F401
        from ..simulate import run  # noqa: F401
        from ..ssp.archive import CachedUnpacked
        unpacked = CachedUnpacked(cache, scratch=scratch)
        _send(replies, READY)
        requests = sys.stdin.buffer
        while True:
            req = _recv(requests)
            if req is None:
                return 0
            _send(replies, run_case(req, unpacked, scratch))
    finally:
        S.remove(scratch)


class Runner:
    """A runner process, started when needed and replaced when it dies, overruns a case or
    has run :data:`CASES_PER_PROCESS` cases. One per Dask worker (one thread each)."""

    def __init__(self, cache: Path):
        self.cache = Path(cache)
        self.proc: subprocess.Popen | None = None
        self.cases = 0
        self.started = 0                 # processes started (the first included)
        self._log = None
        self._scratch: S.Scratch | None = None

    def _start(self) -> None:
        self.stop()
        self.cache.mkdir(parents=True, exist_ok=True)
        self._log = tempfile.TemporaryFile(dir=self.cache, prefix="runner_log_")
        self._scratch = S.Scratch(self.cache)
        env = {**{k: "1" for k in ONE_THREAD}, **os.environ}
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "orchestration.sweep.runner", str(self.cache),
             str(self._scratch.folder)],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self._log,
            start_new_session=True, pass_fds=(self._scratch.fd,), env=env)
        self.cases = 0
        self.started += 1
        try:
            head = self._read(_LEN.size, time.monotonic() + START_TIMEOUT)
            ready = head is not None and pickle.loads(
                self._read(_LEN.unpack(head)[0], time.monotonic() + START_TIMEOUT) or b"N.")
        except TimeoutError:
            ready = None
        if ready != READY:
            tail = self._stderr_tail()
            self.stop()
            raise RuntimeError("the case runner process did not start"
                               + (f": {tail}" if tail else ""))

    def stop(self) -> None:
        if self.proc is not None:
            if self.proc.poll() is None:
                self.proc.kill()
            self.proc.wait()
            for f in (self.proc.stdin, self.proc.stdout):
                try:
                    f.close()
                except OSError:
                    pass
            self.proc = None
        if self._scratch is not None:
            self._scratch.remove()
            self._scratch = None
        if self._log is not None:
            self._log.close()
            self._log = None

    def _stderr_tail(self, n: int = 400) -> str:
        try:
            self._log.seek(0, os.SEEK_END)
            size = self._log.tell()
            self._log.seek(max(0, size - n))
            text = self._log.read().decode(errors="replace").strip().splitlines()
            return text[-1] if text else ""
        except (OSError, AttributeError):
            return ""

    def _read(self, n: int, deadline: float) -> bytes | None:
        """``n`` bytes of the reply; None at end of output; TimeoutError past ``deadline``."""
        fd, buf = self.proc.stdout.fileno(), b""
        while len(buf) < n:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError
            ready, _, _ = select.select([fd], [], [], min(left, 1.0))
            if ready:
                chunk = os.read(fd, n - len(buf))
                if not chunk:
                    return None
                buf += chunk
        return buf

    def run(self, req: Request, case_timeout: float) -> Reply:
        if self.proc is None or self.proc.poll() is not None or self.cases >= CASES_PER_PROCESS:
            try:
                self._start()
            except RuntimeError:
                self._start()        # once more: a process killed while it started
        self.cases += 1
        t0 = time.monotonic()
        deadline = t0 + case_timeout
        try:
            _send(self.proc.stdin, req)
            head = self._read(_LEN.size, deadline)
            data = self._read(_LEN.unpack(head)[0], deadline) if head is not None else None
        except TimeoutError:
            self.stop()
            return Reply(status="failed", category="timeout", wall_time_s=time.monotonic() - t0,
                         message=f"the case did not finish within the case timeout of "
                                 f"{case_timeout:g} s: its process was stopped")
        except BrokenPipeError:
            data = None
        if data is None:
            rc = self.proc.wait()
            why = f"signal {signal.Signals(-rc).name}" if rc < 0 else f"exit status {rc}"
            tail = self._stderr_tail()
            pid = self.proc.pid
            self.stop()
            return Reply(status="crashed", category="crash", wall_time_s=time.monotonic() - t0,
                         pid=pid, message=f"the case's process ended with {why}"
                                          + (f": {tail}" if tail else ""))
        return pickle.loads(data)


if __name__ == "__main__":
    # run as the module of its own name, so that its replies pickle as
    # orchestration.sweep.runner.Reply, not __main__.Reply
    from . import runner
    sys.exit(runner.main())
