"""What a user waits for: ``deburr simulate`` end to end against its stepping loop.

    python -m bench.endtoend [--dist DIST] [--reps 5] [--cpu N] [--tree LABEL=DIR ...]

Runs the real command line in fresh processes,
``python -m orchestration.cli.main simulate scenarios/paper_simulation.toml --no-ablations --quiet``,
at the scenario's stop time (or ``--stop-time``) and at ``--short-stop-time`` (0.1 s), the
repetitions interleaved, and gives two ratios (medians):

* ``wall_over_run``: the process's wall time over the run's own (the JSON's
  ``wall_time_s`` = stop time / ``real_time_factor``: loading, initializing and stepping the
  FMUs), and ``wall_over_stepping``: over the stepping loop alone (the JSON's
  ``stepping_wall_s``, where the JSON has it);
* ``short_over_long``: the short run's wall time over the long one's.

``--tree LABEL=DIR`` measures the command line of other source trees beside this one (a
checkout of another commit, say), interleaved with it, on the same FMUs (``--dist``).
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "paper_simulation.toml"


def run_cli(tree: Path, dist: Path, out: Path, stop_time: float | None,
            prefix: list[str] = ()) -> dict:
    """One ``deburr simulate`` of the paper scenario (the command line of ``tree``) in a
    fresh process: its wall time and the JSON's timings of the run."""
    # the command line's module: orchestration.cli.main, or orchestration.cli in a tree laid
    # out flat
    cli = ("orchestration.cli.main" if (tree / "orchestration" / "cli" / "main.py").exists()
           else "orchestration.cli")
    cmd = list(prefix) + [sys.executable, "-m", cli, "simulate", str(SCENARIO),
                          "--no-ablations", "--quiet", "--out", str(out), "--dist", str(dist)]
    if stop_time is not None:
        cmd += ["--stop-time", repr(stop_time)]
    env = dict(os.environ, PYTHONPATH=str(tree) + os.pathsep + os.environ.get("PYTHONPATH", ""),
               OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    t = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=str(tree), env=env)
    wall = time.perf_counter() - t
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {p.returncode}:\n{p.stderr[-3000:]}")
    full = json.loads((out / f"{SCENARIO.stem}.json").read_text())["variants"]["full"]
    return {"wall_s": wall, "run_wall_s": full["wall_time_s"],
            "stepping_wall_s": full.get("stepping_wall_s")}


def _median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def _ratio(a, b):
    return a / b if a is not None and b else None


def measure(dist: Path, reps: int = 5, stop_time: float | None = None,
            short_stop_time: float = 0.1, prefix: list[str] = (),
            trees: dict[str, Path] | None = None, verbose: bool = True) -> dict:
    """The two ratios of each source tree (default: this one), repetitions interleaved."""
    trees = {"this": ROOT} if trees is None else trees
    runs = {(label, kind): [] for label in trees for kind in ("long", "short")}
    with tempfile.TemporaryDirectory(prefix="deburr_endtoend_") as tmp:
        for rep in range(reps):
            for label, tree in trees.items():
                for kind, stop in (("long", stop_time), ("short", short_stop_time)):
                    out = Path(tmp) / f"{label}_{kind}_{rep}"
                    r = run_cli(Path(tree), dist, out, stop, prefix)
                    runs[(label, kind)].append(r)
                    if verbose:
                        print(f"  end to end, {label}, {kind} run: {r['wall_s']:6.2f} s "
                              f"(run {r['run_wall_s']:.2f} s)", file=sys.stderr)
    out = {"command": "deburr simulate scenarios/paper_simulation.toml --no-ablations --quiet",
           "stop_time_s": stop_time, "short_stop_time_s": short_stop_time, "reps": reps,
           "trees": {}}
    for label in trees:
        med = {kind: {k: _median([r[k] for r in runs[(label, kind)]])
                      for k in ("wall_s", "run_wall_s", "stepping_wall_s")}
               for kind in ("long", "short")}
        long, short = med["long"], med["short"]
        out["trees"][label] = {
            "long": long, "short": short,
            "walls_s": {k: [r["wall_s"] for r in runs[(label, k)]] for k in ("long", "short")},
            "wall_over_run": _ratio(long["wall_s"], long["run_wall_s"]),
            "wall_over_stepping": _ratio(long["wall_s"], long["stepping_wall_s"]),
            "short_over_long": _ratio(short["wall_s"], long["wall_s"]),
        }
    return out


def table(r: dict) -> str:
    lines = [f"{r['command']}: medians of {r['reps']} runs",
             f"{'tree':<12s} {'wall':>7s} {'run':>7s} {'stepping':>9s} {'wall/run':>9s} "
             f"{'wall/stepping':>14s} {'short':>7s} {'short/long':>11s}"]

    def f(x, fmt):
        return format(x, fmt) if x is not None else "-"
    for label, t in r["trees"].items():
        lo = t["long"]
        lines.append(f"{label:<12s} {f(lo['wall_s'], '7.2f')} {f(lo['run_wall_s'], '7.2f')} "
                     f"{f(lo['stepping_wall_s'], '9.2f')} {f(t['wall_over_run'], '9.2f')} "
                     f"{f(t['wall_over_stepping'], '14.2f')} {f(t['short']['wall_s'], '7.2f')} "
                     f"{f(t['short_over_long'], '11.2f')}")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dist", type=Path, default=ROOT / "dist",
                    help="the FMUs and SSP files (deburr build), default ./dist")
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--stop-time", type=float, default=None,
                    help="stop time of the long run (default: the scenario's)")
    ap.add_argument("--short-stop-time", type=float, default=0.1)
    ap.add_argument("--cpu", type=int, default=None, help="pin the runs to this core (taskset)")
    ap.add_argument("--tree", action="append", default=[], metavar="LABEL=DIR",
                    help="also measure the command line of the source tree DIR")
    ap.add_argument("--out", type=Path, default=None, help="write the results (JSON) there")
    a = ap.parse_args(argv)
    trees = {"this": ROOT}
    for item in a.tree:
        label, _, d = item.partition("=")
        trees[label] = Path(d).resolve()
    prefix = ["taskset", "-c", str(a.cpu)] if a.cpu is not None else []
    r = measure(a.dist.resolve(), a.reps, a.stop_time, a.short_stop_time, prefix, trees)
    if a.out:
        a.out.write_text(json.dumps(r, indent=1) + "\n")
    print(table(r))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
