"""How fast a run stops when asked: the wall time from Ctrl-C (SIGINT) to the end of
``deburr simulate``, its results flushed and every FMU terminated and freed.

    python -m bench.stopping [--dist DIST] [--reps 5] [--cpu N]

Runs ``python -m orchestration.cli.main simulate scenarios/paper_simulation.toml --no-ablations
--quiet --stop-time 60`` in fresh processes, sends SIGINT once the results file holds rows
(the run is then stepping), and takes the median of the wall time from the signal to the
process's end (``interrupt_to_exit_s``). The tests check what such a
stop leaves behind (tests/faults/test_fault_interrupt_output.py: the run stops at the next
micro step, exit 130, every row readable); this is the figure of how long it takes.
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "paper_simulation.toml"
#: simulated seconds of the run that is interrupted: far longer than the wait for its rows
STOP_TIME = 60.0


def interrupt_once(dist: Path, out: Path, prefix: list[str] = ()) -> dict:
    """One interrupted run: the seconds from SIGINT to the end of the process, the exit
    status and the simulated time the run stopped at (None: it ended before the signal)."""
    cmd = list(prefix) + [sys.executable, "-m", "orchestration.cli.main", "simulate", str(SCENARIO),
                          "--no-ablations", "--quiet", "--out", str(out), "--dist", str(dist),
                          "--stop-time", repr(STOP_TIME)]
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
               OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    csv = out / f"{SCENARIO.stem}.csv"
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                         cwd=str(ROOT), env=env)
    while p.poll() is None and not (csv.exists() and csv.stat().st_size > 0
                                    and csv.read_bytes().count(b"\n") > 1):
        time.sleep(0.01)
    if p.poll() is not None:
        p.communicate()
        return {"interrupt_to_exit_s": None, "returncode": p.returncode, "stopped_at_s": None}
    t = time.perf_counter()
    p.send_signal(signal.SIGINT)
    _, err = p.communicate()
    wall = time.perf_counter() - t
    full = json.loads((out / f"{SCENARIO.stem}.json").read_text())["variants"]["full"]
    return {"interrupt_to_exit_s": wall, "returncode": p.returncode,
            "stopped_at_s": full.get("time"), "status": full.get("status")}


def measure(dist: Path, reps: int = 5, prefix: list[str] = (), verbose: bool = True) -> dict:
    runs = []
    with tempfile.TemporaryDirectory(prefix="deburr_stopping_") as tmp:
        for rep in range(reps):
            r = interrupt_once(dist, Path(tmp) / f"run{rep}", prefix)
            runs.append(r)
            if verbose and r["interrupt_to_exit_s"] is not None:
                print(f"  Ctrl-C to exit: {r['interrupt_to_exit_s']:.3f} s (stopped at "
                      f"t = {r['stopped_at_s']:.4g} s, exit {r['returncode']})", file=sys.stderr)
    walls = [r["interrupt_to_exit_s"] for r in runs if r["interrupt_to_exit_s"] is not None]
    return {"command": f"deburr simulate scenarios/paper_simulation.toml --no-ablations "
                       f"--quiet --stop-time {STOP_TIME:g}, SIGINT once rows are written",
            "reps": reps, "runs": runs,
            "interrupt_to_exit_s": statistics.median(walls) if walls else None,
            "all_exit_130": all(r["returncode"] == 130 for r in runs)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dist", type=Path, default=ROOT / "dist",
                    help="the FMUs and SSP files (deburr build), default ./dist")
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--cpu", type=int, default=None, help="pin the runs to this core (taskset)")
    ap.add_argument("--out", type=Path, default=None, help="write the results (JSON) there")
    a = ap.parse_args(argv)
    prefix = ["taskset", "-c", str(a.cpu)] if a.cpu is not None else []
    r = measure(a.dist.resolve(), a.reps, prefix)
    if a.out:
        a.out.write_text(json.dumps(r, indent=1) + "\n")
    x = r["interrupt_to_exit_s"]
    print(f"{r['command']}: Ctrl-C to exit, median of {r['reps']}: "
          + (f"{x:.3f} s" if x is not None else "-")
          + ("" if r["all_exit_130"] else " (not every run exited 130)"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
