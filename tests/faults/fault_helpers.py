"""Plain helpers of the fault tests (a module of its own: test modules import it by a
name no other test folder uses; ``conftest`` is not importable by name when several
test folders have one)."""
from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from orchestration.ssp import ssd as S

ROOT = Path(__file__).resolve().parents[2]


def write_system(path: Path, fmus: dict[str, Path], components: dict[str, dict],
                 connections, stop_time=1.0, macro_step=0.1, sources=None) -> Path:
    """An SSP of ``components`` (name -> parameter bindings; the FMU is ``fmus[name]``)."""
    comps = [S.ComponentSpec(name=n, source=(sources or {}).get(n, f"resources/{n}.fmu"),
                             parameters=dict(p)) for n, p in components.items()]
    spec = S.SystemSpec(name=path.stem, components=comps, connections=list(connections),
                        stop_time=stop_time, macro_step=macro_step)
    return S.write_ssp(spec, {n: fmus[n] for n in components}, path)


def write_scenario(path: Path, body: str = "", system: Path | None = None,
                   stop_time: float | None = 1.0) -> Path:
    lines = []
    if system is not None:
        lines.append(f'system = "{system}"')
    lines.append(body)
    if stop_time is not None:
        lines.append(f"[experiment]\nstop_time = {stop_time!r}")
    path.write_text("\n".join(lines) + "\n")
    return path


def cli_subprocess(*argv, env=None, **kw):
    """``python -m orchestration.cli.main ARGS`` as a child process (Popen)."""
    e = dict(os.environ)
    e["PYTHONPATH"] = str(ROOT) + os.pathsep + e.get("PYTHONPATH", "")
    e.update(env or {})
    return subprocess.Popen([sys.executable, "-m", "orchestration.cli.main", *map(str, argv)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=e, cwd=kw.get("cwd"))


def assert_all_freed(calls, expect=None):
    """Every instance fmpy instantiated was terminated and freed last, except one that
    returned fmi2Error, which is freed without fmi2Terminate (FMI 2.0 allows only fmi2Reset
    or fmi2FreeInstance then), and one that returned fmi2Fatal: after that FMI 2.0 allows no
    call at all (and pythonfmu 0.7.0 crashes the process later if it is freed), so its fatal
    call must be its last. An instance never out of initialization mode is freed without
    fmi2Terminate, which FMI 2.0 allows only after it.
    Returns name -> its FMI calls."""
    per = {}
    for oid, name, fname, st in calls:
        per.setdefault(oid, (name, []))[1].append((fname, st))
    done = {}
    for name, seq in per.values():
        fnames = [f for f, _ in seq]
        if "fmi2Instantiate" not in fnames:
            continue
        if any(st == 4 for _, st in seq):
            assert seq[-1][1] == 4 and [st for _, st in seq].count(4) == 1, \
                f"{name} called after fmi2Fatal: {fnames[-4:]}"
        elif any(st == 3 for _, st in seq):
            # after fmi2Error, FMI 2.0 allows fmi2Reset or fmi2FreeInstance, not fmi2Terminate
            after = fnames[[st for _, st in seq].index(3) + 1:]
            assert fnames[-1] == "fmi2FreeInstance" and "fmi2Terminate" not in after, \
                f"{name} not freed as FMI 2.0 allows after fmi2Error: {fnames[-4:]}"
        elif ("fmi2ExitInitializationMode", 0) in seq:
            assert fnames[-2:] == ["fmi2Terminate", "fmi2FreeInstance"], \
                f"{name} not terminated and freed: {fnames[-4:]}"
        else:
            # never out of initialization mode: FMI 2.0 allows no fmi2Terminate there
            assert fnames[-1] == "fmi2FreeInstance" and "fmi2Terminate" not in fnames, \
                f"{name} not freed as FMI 2.0 allows before initialization ends: {fnames[-4:]}"
        done[name] = fnames
    assert done, "no FMU was instantiated"
    if expect is not None:
        assert sorted(done) == sorted(expect)
    return done


def expire_step_timeout() -> float:
    """Let the master's step timeout, armed for the call running now, run out at once: its
    timer (``ITIMER_REAL``) expires in 1 ms, as it would at the end of its interval. Returns
    the time the timer had left; with none armed it is left alone (0.0 returned: a SIGALRM
    without the master's handler would end the process)."""
    left = signal.getitimer(signal.ITIMER_REAL)[0]
    if left > 0:
        signal.setitimer(signal.ITIMER_REAL, 1e-3)
    return left


@contextlib.contextmanager
def step_timeout_runs_out_when(ready, limit: float = 120.0):
    """Inside, a thread waits until ``ready()`` (the run is known to hang in a step) and then
    lets the step timeout run out (:func:`expire_step_timeout`). A test of the timeout so
    gives a step timeout far above anything the run does before the hang, yet does not wait
    it out. Yields a list that receives the time the timer had left then (> 0: a timer was
    armed for the step, for at most the step timeout)."""
    left: list[float] = []
    stop = threading.Event()

    def watch():
        deadline = time.monotonic() + limit
        while not stop.is_set() and time.monotonic() < deadline:
            if ready():
                left.append(expire_step_timeout())
                return
            stop.wait(0.01)

    th = threading.Thread(target=watch, daemon=True)
    th.start()
    try:
        yield left
    finally:
        stop.set()
        th.join()


def logged(log: Path, line: str):
    """``ready()`` of :func:`step_timeout_runs_out_when`: ``line`` is in the file ``log``."""
    return lambda: log.exists() and line in log.read_text().splitlines()
