"""The study's engine on Dask: an embedded :class:`distributed.LocalCluster` of worker
processes (one thread each; every server, dashboards included, on 127.0.0.1 and a free
port) or a running cluster (``--scheduler``); one task per case.

The system file travels with the work, and so do the swapped FMUs: their bytes are
scattered to the workers once, and each machine keeps them, and their extraction, in a
cache folder named by content hash (:func:`cache_dir`). A task hands its case to the worker's :class:`~.runner.Runner`
process. A worker that dies mid-case (killed, out of memory) has its task retried on
another worker by the scheduler (``distributed.scheduler.allowed-failures``); a case that
kills every worker it reaches is a row with status ``lost``. A case whose runner process
dies (a signal from outside, the out-of-memory killer, an FMU's segmentation fault) is
started again, :data:`CRASH_RETRIES` times at most, before it is a row with status
``crashed``. A scheduler that goes away mid-study is :class:`SchedulerLost`.
"""
from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import importlib.util
import logging
import threading
import os
import signal
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import distributed

from ..errors import InputError
from .runner import Reply, Request, Runner


class EngineError(InputError):
    """The cluster cannot be used (address, certificates); the message says why."""


class SchedulerLost(Exception):
    """The connection to the scheduler was lost mid-study (the scheduler ended, or its
    machine or the network went away): the cases not finished have no result."""


#: how many times a case whose runner process died is started again before it is a row
#: ``crashed`` (the case is run at most 1 + CRASH_RETRIES times, as Dask runs a task that
#: killed its worker: ``allowed-failures``, 3)
CRASH_RETRIES = 2

#: how many times a case the scheduler dropped (``already forgotten``) is submitted again
#: before the study stops as if its scheduler were lost
RESUBMITS = 2


#: the runner of this worker process (tasks run one at a time: one thread per worker)
_RUNNER: list[Runner] = []


def cache_dir() -> Path:
    """Where a machine keeps the system files and their extraction (per user)."""
    return Path(tempfile.gettempdir()) / f"deburr_sweep_{os.getuid()}"


def _cached(path: Path, content: bytes) -> Path:
    """``path`` in the cache holding ``content``: written once (atomically, so that the
    workers of one machine share it), then kept."""
    if not path.exists():
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}")
        try:
            tmp.write_bytes(content)
            tmp.replace(path)
        finally:
            tmp.unlink(missing_ok=True)
    return path


def _ssp_file(ssp_bytes: bytes, ssp_hash: str) -> Path:
    return _cached(cache_dir() / f"system-{ssp_hash[:20]}.ssp", ssp_bytes)


def _fmu_file(path: str, content: bytes, digest: str) -> Path:
    """A swapped FMU's bytes as the client read them, in this worker's cache under their
    hash (the file name kept: it is what messages name)."""
    return _cached(cache_dir() / f"fmu-{digest[:20]}" / Path(path).name, content)


def shipped_fmus(scenarios) -> dict[str, tuple[str, bytes]]:
    """The swapped FMUs of ``scenarios`` (``[components]``, ``--use``) read on the client:
    path -> (sha256 of the bytes, the bytes), sent with the system file so that a worker on
    another machine needs no copy of them."""
    out = {}
    for sc in scenarios:
        for p in sc.components.values():
            if str(p) not in out:
                content = Path(p).read_bytes()
                out[str(p)] = (hashlib.sha256(content).hexdigest(), content)
    return out


def case_task(payload, ssp_hash: str, scenario, keep_csv: bool,
              case_timeout: float) -> Reply:
    """The Dask task of one case (runs in a worker): ``payload`` is the system file's bytes,
    and the swapped FMUs' (:func:`shipped_fmus`), which the case runs from this worker's
    cache in place of their paths on the client. A case whose process died is started
    again, :data:`CRASH_RETRIES` times at most."""
    if not _RUNNER:
        _RUNNER.append(Runner(cache_dir()))
    ssp_bytes, fmus = payload if isinstance(payload, (tuple, list)) else (payload, {})
    if scenario.components and fmus:
        local = {role: _fmu_file(str(p), fmus[str(p)][1], fmus[str(p)][0])
                 if str(p) in fmus else p for role, p in scenario.components.items()}
        scenario = dataclasses.replace(scenario, components=local)
    ssp = _ssp_file(ssp_bytes, ssp_hash)
    req = Request(scenario=scenario, ssp=str(ssp), keep_csv=keep_csv)
    for run in range(1, CRASH_RETRIES + 2):
        reply = _RUNNER[0].run(req, case_timeout)
        if reply.status != "crashed":
            break
    reply.runs = run
    if reply.status == "crashed" and run > 1:
        reply.message += f" (in each of its {run} runs)"
    reply.worker = distributed.get_worker().address
    return reply


def worker_stats() -> dict:
    """RSS and memory maps of this worker and of its runner process (for the benchmark)."""
    def stats(pid):
        try:
            with open(f"/proc/{pid}/status") as f:
                rss = next(int(l.split()[1]) for l in f if l.startswith("VmRSS:"))
            with open(f"/proc/{pid}/maps") as f:
                maps = sum(1 for _ in f)
            return {"rss_kib": rss, "maps": maps}
        except (OSError, StopIteration):
            return None
    r = _RUNNER[0] if _RUNNER else None
    return {"worker": stats(os.getpid()),
            "runner": stats(r.proc.pid) if r is not None and r.proc is not None else None,
            "runner_processes": r.started if r is not None else 0}


def has_dashboard() -> bool:
    """Dask's dashboard needs bokeh (the ``dashboard`` extra)."""
    return importlib.util.find_spec("bokeh") is not None


@contextlib.contextmanager
def _quiet_logs():
    """distributed's own log lines (a lost scheduler's reconnection tracebacks, a closing
    worker's warnings) kept off stderr: the study says what happened, in one line."""
    # the loggers dask's logging settings give a level of their own, each
    logs = [logging.getLogger(n) for n in ("distributed", "tornado.application")] + [
        lg for n, lg in list(logging.Logger.manager.loggerDict.items())
        if n.startswith("distributed.") and isinstance(lg, logging.Logger) and lg.level]
    old = [lg.level for lg in logs]
    for lg in logs:
        lg.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        for lg, level in zip(logs, old):
            lg.setLevel(level)


@contextlib.contextmanager
def _sigint_blocked():
    """SIGINT blocked in this thread while the embedded cluster starts: the threads that
    distributed starts meanwhile (its event loop, its nannies' process watchers) inherit the
    mask, and so do the worker processes they spawn (a signal mask survives fork and exec).
    Ctrl-C on the terminal signals the whole process group: the workers then do not see it
    (no KeyboardInterrupt tracebacks of theirs), and the client, whose main thread has it
    unblocked again, stops the study and closes the cluster."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    # multiprocessing's resource tracker, started first: starting it unblocks SIGINT in the
    # thread that starts it, whatever its mask was (python/cpython#110844)
    from multiprocessing import resource_tracker
    resource_tracker.ensure_running()
    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


@contextlib.contextmanager
def client(workers: int | None = None, scheduler: str | None = None, security=None):
    """A Dask client: of ``scheduler`` (a running cluster) or of an embedded LocalCluster of
    ``workers`` processes (default: one per core), listening on 127.0.0.1 only, on free ports
    (two studies on one machine do not meet)."""
    with _quiet_logs():
        with _client(workers, scheduler, security) as c:
            yield c


@contextlib.contextmanager
def _client(workers, scheduler, security):
    if scheduler:
        try:
            c = distributed.Client(scheduler, security=security, timeout="20s")
        except Exception as exc:  # noqa: BLE001
            # whatever connecting raised: a refused TLS handshake surfaces as an OSError, or,
            # on a loaded machine, as a bare AssertionError from within distributed
            tls = " (a TLS scheduler needs --tls-ca-file, --tls-cert, --tls-key)" \
                if scheduler.startswith("tls://") and security is None else ""
            raise EngineError(f"cannot use the Dask scheduler at {scheduler}{tls}: "
                              f"{type(exc).__name__}: {exc}") from None
        with c:
            yield c
        return
    n = workers or os.cpu_count() or 1
    protocol = "tls://" if security is not None else None
    # every server on 127.0.0.1 (``host``) and a free port: the scheduler's HTTP server (the
    # dashboard with bokeh, its health and metrics routes without) takes 8787 unless given
    # an address, with or without a dashboard; the workers' HTTP servers (no dashboard) take
    # a free port of ``host``
    cluster = None
    try:
        with _sigint_blocked():      # a Ctrl-C meanwhile is raised here once it is made
            cluster = distributed.LocalCluster(
                n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                scheduler_port=0, dashboard_address="127.0.0.1:0",
                worker_dashboard_address=None, silence_logs=logging.CRITICAL,
                security=security, protocol=protocol)
        with distributed.Client(cluster, security=security) as c:
            yield c
    finally:
        if cluster is not None:
            cluster.close()


@dataclass
class Done:
    """One finished case as the engine reports it."""
    index: int
    reply: Reply


class Progress:
    """Cases done / failed / running, with an ETA, on stderr."""

    def __init__(self, name: str, total: int, skipped: int, threads: int, quiet: bool):
        self.name, self.total, self.skipped, self.threads = name, total, skipped, threads
        self.quiet, self.tty = quiet, sys.stderr.isatty()
        self.done = self.failed = 0
        self.t0 = self._last = time.monotonic()

    def update(self, ok: bool, force: bool = False) -> None:
        self.done += 1
        self.failed += not ok
        self.show(force)

    def show(self, force: bool = False) -> None:
        now = time.monotonic()
        if self.quiet or (not force and now - self._last < (0.5 if self.tty else 10.0)):
            return
        self._last = now
        left = self.total - self.done
        rate = self.done / (now - self.t0) if now > self.t0 else 0.0
        eta = f"{left / rate:.0f} s" if rate > 0 and left else ("-" if left else "0 s")
        line = (f"{self.name}: {self.done + self.skipped}/{self.total + self.skipped} done "
                f"({self.skipped} before), {self.failed} failed, {min(left, self.threads)} "
                f"running, ETA {eta}")
        sys.stderr.write(("\r" + line + "\x1b[K") if self.tty else line + "\n")
        sys.stderr.flush()

    def close(self) -> None:
        if not self.quiet and self.tty:
            sys.stderr.write("\n")


def run_cases(c: distributed.Client, jobs: list, ssp_bytes: bytes, ssp_hash: str,
              keep_csv: bool, case_timeout: float):
    """Submit ``jobs`` (index, scenario) and yield :class:`Done` as cases finish, in any
    order. A case the scheduler dropped while the client is still connected to it (Dask's
    ``already forgotten``: the system file's replicas were lost with the workers that held
    them) is submitted again, :data:`RESUBMITS` times at most, with the file scattered
    anew. On an interruption the cases not finished are cancelled; a lost scheduler raises
    :class:`SchedulerLost`."""
    futures = {}
    scenarios = dict(jobs)
    resubmitted: dict[int, int] = {}
    data = None

    def submit(index):
        f = c.submit(case_task, data, ssp_hash, scenarios[index], keep_csv, case_timeout,
                     pure=False, key=f"deburr-case-{index}-{ssp_hash[:8]}-{time.time_ns()}")
        futures[f] = index
        return f

    try:
        payload = (ssp_bytes, shipped_fmus(scenarios.values()))
        # one object (a tuple given to scatter would be scattered element by element)
        data = c.scatter([payload], broadcast=True, hash=False)[0]
        for index, _ in jobs:
            submit(index)
        done = distributed.as_completed(list(futures))
        for f in done:
            index = futures[f]
            try:
                reply = f.result()
            except distributed.client.FutureCancelledError as exc:
                # only the study cancels its cases, after this loop: a case cancelled now
                # was cancelled by the client losing its scheduler, or dropped by it
                lost = exc.reason == "scheduler-connection-lost" or c.status != "running"
                if not lost and resubmitted.get(index, 0) < RESUBMITS:
                    resubmitted[index] = resubmitted.get(index, 0) + 1
                    data = c.scatter([payload], broadcast=True, hash=False)[0]
                    done.add(submit(index))
                    continue
                raise SchedulerLost("" if exc.reason == "scheduler-connection-lost"
                                    else exc.reason) from None
            except Exception as exc:   # noqa: BLE001 - KilledWorker and the like: a row
                reply = Reply(status="lost", category="engine",
                              message=f"{type(exc).__name__}: {exc}")
                reply.worker = None
            yield Done(index=index, reply=reply)
    except (OSError, TimeoutError) as exc:   # distributed's CommClosedError is an OSError
        raise SchedulerLost(f"{type(exc).__name__}: {exc}") from None
    finally:
        if c.status == "running":
            c.cancel(list(futures))
