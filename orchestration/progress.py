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
