"""Stopping a run from outside the FMUs: the per-step timeout (``SIGALRM``) and SIGINT /
SIGTERM (:func:`interrupt_handlers`).

The timeout (:class:`Alarm`, seconds of wall time per macro step) comes from
``signal.setitimer``, re-armed once per macro step (one system call per macro step, not per
FMI call). Its handler raises :class:`StepTimeout` wherever the main thread is, inside a
pythonfmu FMU's Python code too: our slaves turn it into a refused step (fmi2Discard),
another pythonfmu FMU into fmi2Fatal; either way the master reports the timeout
(:func:`raise_abort` remembers it in :data:`PENDING`). Limits: only in the main thread
(elsewhere the timeout is off), and a hang in native code (a C FMU looping, a blocking C
call that restarts on EINTR) is not interrupted: Python runs signal handlers between
bytecodes only.

SIGINT and SIGTERM stop the run at the next micro step, between FMI calls, so that every FMU
can be terminated and freed; outside the stepping loop (:func:`stepping`), or at a second
signal, they raise at once; while instances are freed (:func:`shield`) they wait.
"""
from __future__ import annotations

import contextlib
import ctypes
import signal
import threading

from ..errors import Exit


class Abort(BaseException):
    """Raised by a signal handler wherever the main thread runs, inside an FMU's Python code
    too. A BaseException, so that an FMU's ``except Exception`` does not swallow it."""


class StepTimeout(Abort):
    """A macro step (or an initialization call) took longer than the per-step timeout."""

    def __init__(self, seconds: float):
        super().__init__(f"step timeout of {seconds:g} s")
        self.seconds = seconds


class Interrupted(Abort):
    """Ctrl-C or SIGTERM: stop, keep the results so far, free the FMUs."""
    exit_code = Exit.INTERRUPT


#: the abort a signal handler raised or requested, until the master has seen it
PENDING: list[Abort] = []

#: nonzero while an abort is pending: the compiled stepping loop reads it between micro steps
STOP = ctypes.c_int32(0)


def _pend(exc: Abort):
    PENDING[:] = [exc]
    STOP.value = 1

#: > 0 while instances are being freed: an abort then waits until they all are
_SHIELD = [0]

#: > 0 while a stepping loop runs: an interruption then stops it at the next step
_STEPPING = [0]


def raise_abort(exc: Abort):
    """Raise ``exc`` (from a signal handler) and remember it: if it surfaces inside an FMU,
    the FMU returns an error status and the master re-raises ``exc`` rather than reporting
    an FMU failure. Inside :func:`shield` the abort waits; the shield raises it at its end."""
    _pend(exc)
    if _SHIELD[0]:
        return
    raise exc


def take_pending() -> Abort | None:
    """The pending abort (None: none), which is then no longer pending."""
    exc = PENDING[0] if PENDING else None
    PENDING.clear()
    STOP.value = 0
    return exc


@contextlib.contextmanager
def shield():
    """An abort arriving inside waits until the block ends, then is raised."""
    before = PENDING[0] if PENDING else None
    _SHIELD[0] += 1
    try:
        yield
    finally:
        _SHIELD[0] -= 1
    if not _SHIELD[0] and PENDING and PENDING[0] is not before:
        raise take_pending()


@contextlib.contextmanager
def stepping():
    """Inside, an interruption is a request the stepping loop honours (see PENDING)."""
    _STEPPING[0] += 1
    try:
        yield
    finally:
        _STEPPING[0] -= 1


@contextlib.contextmanager
def interrupt_handlers():
    """SIGINT (Ctrl-C) and SIGTERM stop the simulation with :class:`Interrupted`. Inside
    :func:`stepping`, the first signal is a request the loop honours at the next micro
    step, so that no FMU is interrupted inside a call (which pythonfmu would turn into
    fmi2Fatal, leaving the instance unfreeable); a second signal while that request is
    pending (an FMU hanging in a step) raises at once. Elsewhere (loading, initialization)
    the signal raises at once. Inside :func:`shield` it waits. Main thread only."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def on_signal(signum, frame):
        name = signal.Signals(signum).name
        exc = Interrupted(f"interrupted by {name}" + (" (Ctrl-C)" if name == "SIGINT" else ""))
        if _SHIELD[0]:
            if not PENDING:
                _pend(exc)
            return
        if _STEPPING[0] and not PENDING:
            _pend(exc)
            return
        raise_abort(PENDING[0] if PENDING else exc)

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        take_pending()


class Alarm:
    """The per-step timeout: SIGALRM after ``seconds`` unless re-armed (see module doc)."""

    def __init__(self, seconds: float | None):
        self.seconds = seconds
        self.active = bool(seconds) and hasattr(signal, "setitimer") and \
            threading.current_thread() is threading.main_thread()
        self._old = None

    def __enter__(self):
        if self.active:
            self._old = signal.signal(signal.SIGALRM, self._fire)
        return self

    def _fire(self, signum, frame):
        raise_abort(StepTimeout(self.seconds))

    def arm(self):
        if self.active:
            signal.setitimer(signal.ITIMER_REAL, self.seconds)

    def disarm(self):
        if self.active:
            signal.setitimer(signal.ITIMER_REAL, 0)

    def __exit__(self, *exc):
        if self.active:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, self._old if self._old is not None else signal.SIG_DFL)
