"""Progress of a run on stderr: a bar redrawn in place on a terminal, a plain line every
10 % when stderr is a pipe or a file (a log then holds ten lines per variant, not one
carriage-return update per percent)."""
from __future__ import annotations

import sys
import time

#: percent between two lines on a stream that is not a terminal
PIPE_STEP = 10


def progress(label: str, stream=None):
    """A callback ``show(fraction)`` for :meth:`Master.run`, writing to ``stream``
    (default ``sys.stderr``) as a bar on a terminal, else a line per :data:`PIPE_STEP` %."""
    stream = sys.stderr if stream is None else stream
    tty = bool(getattr(stream, "isatty", lambda: False)())
    start = time.monotonic()
    last = [-1]

    def bar(frac: float):
        pct = int(frac * 100)
        if pct == last[0]:
            return
        last[0] = pct
        n = pct // 4
        el = time.monotonic() - start
        stream.write(f"\r{label} [{'#' * n}{'.' * (25 - n)}] {pct:3d}% {el:6.1f} s")
        if pct >= 100:
            stream.write("\n")
        stream.flush()

    def lines(frac: float):
        pct = int(frac * 100) // PIPE_STEP * PIPE_STEP
        if pct <= max(last[0], 0):             # the first line at PIPE_STEP %
            return
        last[0] = pct
        stream.write(f"{label}: {pct:3d}% {time.monotonic() - start:6.1f} s\n")
        stream.flush()
    show = bar if tty else lines
    show.tty = tty
    return show


class Pacer:
    """A progress callback that paces a run: simulated time advances ``pace`` times as
    fast as wall-clock time (1.0: real time), by sleeping after each macro step until its
    deadline; a macro step that ends after its deadline is an overrun (counted, with the
    greatest lateness; the steps after a long one are overruns too until the run has
    caught up). The schedule is absolute (deadline k = start + t_k / pace), so an
    oversleep does not accumulate; it starts at the first macro step, after the FMUs are
    initialized. ``inner``: the progress callback it passes each fraction on to."""

    #: the compiled stepping loop hands it every macro step (not one chunk of them)
    every_step = True

    def __init__(self, pace: float, stop_time: float, inner=None, clock=time.monotonic,
                 sleep=time.sleep):
        self.pace, self.stop_time, self.inner = pace, stop_time, inner
        self.tty = getattr(inner, "tty", False)
        self._clock, self._sleep = clock, sleep
        self._origin = None
        self.steps = self.overruns = 0
        self.max_lateness = 0.0

    def __call__(self, frac: float):
        t_sim = frac * self.stop_time
        now = self._clock()
        if self._origin is None:
            self._origin = now - t_sim / self.pace
        deadline = self._origin + t_sim / self.pace
        self.steps += 1
        if now > deadline:
            self.overruns += 1
            self.max_lateness = max(self.max_lateness, now - deadline)
        elif deadline > now:
            self._sleep(deadline - now)
        if self.inner is not None:
            self.inner(frac)

    def record(self) -> dict:
        """The JSON record: ``pace``, ``steps`` paced, ``overruns``, ``max_lateness_s``."""
        return {"pace": self.pace, "steps": self.steps, "overruns": self.overruns,
                "max_lateness_s": self.max_lateness}
