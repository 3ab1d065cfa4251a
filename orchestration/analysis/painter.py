"""The run's PNGs drawn by a child process that starts with the run (:class:`Painter`).

While the FMUs step on one core, the child loads matplotlib and warms its caches (fonts,
glyphs, the artists' machinery) on the other by drawing a small figure of the same kind;
after the run it draws the PNGs the run sends it, with :mod:`.plots`, so they are the
pictures :func:`.plots.plot` and :func:`.plots.plot_compare` draw in-process, byte for byte.
When the child cannot start, dies or fails, the pictures are drawn in-process instead: the
child changes how long a user waits, never what is written.

Protocol: one pickled list of jobs ``(function name in .plots, args, kwargs)`` on the
child's stdin, one pickled reply (``None``, or the text of the child's error) on its stdout.
The child ignores SIGINT (the run's Ctrl-C is the parent's to handle) and ends at the end
of its input.
"""
from __future__ import annotations

import os
import pickle
import signal
import subprocess
import sys
from pathlib import Path

#: the jobs a child may run: the drawing functions of .plots
JOBS = ("plot", "plot_compare")
#: wall-clock seconds the pictures may take in the child before they are drawn in-process
TIMEOUT = 300.0


class Painter:
    """The child that draws the run's PNGs; ``with Painter() as p: ... p.draw(jobs)``."""

    def __init__(self):
        root = str(Path(__file__).resolve().parents[2])
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join([root] + [p for p in
                                                      env.get("PYTHONPATH", "").split(os.pathsep) if p])
        try:
            self.proc = subprocess.Popen([sys.executable, "-m", __name__], stdin=subprocess.PIPE,
                                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                         env=env)
        except OSError:
            self.proc = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def draw(self, jobs) -> None:
        """Draw ``jobs`` (``(name, args, kwargs)`` of :data:`JOBS`): in the child if it
        draws them, else here."""
        if self.proc is not None:
            try:
                out, _ = self.proc.communicate(pickle.dumps(list(jobs)), timeout=TIMEOUT)
                if out and pickle.loads(out) is None and self.proc.returncode == 0:
                    return
            except (OSError, ValueError, EOFError, pickle.UnpicklingError,
                    subprocess.TimeoutExpired):
                pass
            finally:
                self.close()
        _run(jobs)

    def close(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()


def _run(jobs) -> None:
    from . import plots
    for name, args, kwargs in jobs:
        if name not in JOBS:
            raise ValueError(f"not a drawing job: {name!r}")
        getattr(plots, name)(*args, **kwargs)


def _warm_up() -> None:
    """A small figure of the run's kind drawn in memory: the first drawing of a process
    pays for loading fonts and building the artists' machinery, the next ones do not."""
    import io

    import numpy as np

    from . import plots
    t = np.linspace(0.0, 1.0, 50)
    names = ["Process.lambda", "Process.r_t", "Trajectory.r_td", "Process.f_t",
             "Controller.tau[1]", "Controller.tau[2]", "Plant.q_r[1]", "Plant.q_r[2]",
             "Plant.tip_deflection[1]", "Plant.tip_deflection[2]", "Process.dr_t",
             "Process.b1"]
    res = np.zeros(len(t), dtype=[("time", float)] + [(n, float) for n in names])
    res["time"] = t
    for n in names:
        res[n] = np.sin(7.0 * t + len(n))
    res["Process.b1"] = 20.0
    plots.figure(res, 1.0, 0.5, "warm-up", 0.5, 0.0).savefig(io.BytesIO(), dpi=plots.DPI)


def main() -> int:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        _warm_up()
    except Exception:  # noqa: BLE001 - a failed warm-up only costs time
        pass
    data = sys.stdin.buffer.read()
    if not data:
        return 0
    try:
        _run(pickle.loads(data))
        reply = None
    except Exception as exc:  # noqa: BLE001 - the parent draws them itself then
        reply = f"{type(exc).__name__}: {exc}"
    sys.stdout.buffer.write(pickle.dumps(reply))
    sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
