"""The study's engine on Dask: an embedded :class:`distributed.LocalCluster` of worker
processes (one thread each; every server, dashboards included, on 127.0.0.1 and a free
port) or a running cluster (``--scheduler``); one task per case.

The system file travels with the work: its bytes are scattered to the workers once, and
each machine keeps it, and its extraction, in a cache folder named by content hash
(:func:`cache_dir`). A task hands its case to the worker's :class:`~.runner.Runner`
process. A worker that dies mid-case (killed, out of memory) has its task retried on
another worker by the scheduler (``distributed.scheduler.allowed-failures``); a case that
kills every worker it reaches is a row with status ``lost``.
"""
from __future__ import annotations

import contextlib
import importlib.util
import logging
import os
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


#: the runner of this worker process (tasks run one at a time: one thread per worker)
_RUNNER: list[Runner] = []


def cache_dir() -> Path:
    """Where a machine keeps the system files and their extraction (per user)."""
    return Path(tempfile.gettempdir()) / f"deburr_sweep_{os.getuid()}"


def _ssp_file(ssp_bytes: bytes, ssp_hash: str) -> Path:
    path = cache_dir() / f"system-{ssp_hash[:20]}.ssp"
    if not path.exists():
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}")
        tmp.write_bytes(ssp_bytes)
        tmp.replace(path)
    return path


def case_task(ssp_bytes: bytes, ssp_hash: str, scenario, keep_csv: bool,
              case_timeout: float) -> Reply:
    """The Dask task of one case (runs in a worker)."""
    if not _RUNNER:
        _RUNNER.append(Runner(cache_dir()))
    ssp = _ssp_file(ssp_bytes, ssp_hash)
    reply = _RUNNER[0].run(Request(scenario=scenario, ssp=str(ssp), keep_csv=keep_csv),
                           case_timeout)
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
def client(workers: int | None = None, scheduler: str | None = None, security=None):
    """A Dask client: of ``scheduler`` (a running cluster) or of an embedded LocalCluster of
    ``workers`` processes (default: one per core), listening on 127.0.0.1 only, on free ports
    (two studies on one machine do not meet)."""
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
    with distributed.LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", scheduler_port=0,
                                  dashboard_address="127.0.0.1:0",
                                  worker_dashboard_address=None, silence_logs=logging.CRITICAL,
                                  security=security, protocol=protocol) as cluster, \
            distributed.Client(cluster, security=security) as c:
        yield c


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
    order. On an interruption the cases not finished are cancelled."""
    data = c.scatter(ssp_bytes, broadcast=True, hash=False)
    futures = {}
    for index, sc in jobs:
        f = c.submit(case_task, data, ssp_hash, sc, keep_csv, case_timeout, pure=False,
                     key=f"deburr-case-{index}-{ssp_hash[:8]}-{time.time_ns()}")
        futures[f] = index
    try:
        for f in distributed.as_completed(futures):
            index = futures[f]
            try:
                reply = f.result()
            except distributed.client.FutureCancelledError:
                continue
            except Exception as exc:   # noqa: BLE001 - KilledWorker and the like: a row
                reply = Reply(status="lost", category="engine",
                              message=f"{type(exc).__name__}: {exc}")
                reply.worker = None
            yield Done(index=index, reply=reply)
    finally:
        c.cancel(list(futures))
