"""The study engine's benchmark: throughput, per-case overhead and memory of ``deburr sweep``.

    python -m bench.sweep [--cases 8] [--stop-time 12] [--short-cases 300] [--dist dist]

1. Throughput (``--reps`` repetitions of parts 1 and 2, interleaved; medians):
   ``--cases`` cases of the paper scenario (``--stop-time`` s, K_p varied about
   the paper's 200 N s/m) on an embedded LocalCluster of 1 and of 2 worker processes, timed
   from the first submission to the last result (the cluster's start apart): cases per
   minute, and the ratio 2 workers / 1.
2. Per-case overhead: the same cases one after another in this process
   (``orchestration.simulate.run.run_one`` and the summary, as a case computes them) against the
   1-worker study: the ratio of their wall times; the start of a runner process.
3. Memory over many short cases (``--short-cases`` of 0.1 s on 1 worker): resident memory
   and memory maps of the client, the worker and its case runner after every 50 cases; the
   figure is the peak at the end over the value after 100 cases.

The load of the machine (``/proc/loadavg``, its cores) is recorded before and after each
part: the machine is shared, compare only ratios measured in one run. Writes
``bench/sweep_results.json``.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import resource
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from orchestration.analysis import figures as report  # noqa: E402
from orchestration.scenario import scenario
from orchestration.simulate import run
from orchestration.ssp.archive import Unpacked  # noqa: E402
from orchestration.sweep import engine  # noqa: E402
from orchestration.sweep.runner import CASES_PER_PROCESS, Runner  # noqa: E402

SCENARIO = ROOT / "scenarios" / "paper_simulation.toml"


def _load() -> str:
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3]) + f" on {os.cpu_count()} cores"


_SPIN = "import time; t = time.monotonic(); x = 0\nfor i in range(20_000_000): x += i\nprint(time.monotonic() - t)"


def _ceiling() -> float:
    """What two processes get from this machine now: the throughput of two CPU-bound loops
    run at once over that of one (2.0 on two idle cores)."""
    import subprocess
    t0 = time.monotonic()
    subprocess.run([sys.executable, "-c", _SPIN], check=True, capture_output=True)
    one = time.monotonic() - t0
    t0 = time.monotonic()
    ps = [subprocess.Popen([sys.executable, "-c", _SPIN], stdout=subprocess.DEVNULL)
          for _ in range(2)]
    for p in ps:
        p.wait()
    return 2 * one / (time.monotonic() - t0)


def _cases(n: int, stop_time: float) -> list:
    out = []
    for i in range(n):
        sc = scenario.load(SCENARIO, overrides=[f"Controller.K_p={150.0 + 100.0 * i / max(1, n - 1)!r}"])
        sc.ablations, sc.stop_time = {}, stop_time
        out.append(sc)
    return out


def _study(workers: int, scs: list, ssp: bytes, batch: int | None = None, stats=None):
    """Wall time of the cases on a fresh LocalCluster of ``workers`` (start excluded)."""
    with engine.client(workers) as c:
        c.run(lambda: 0)                      # the workers are up
        t0 = time.monotonic()
        chunks = [scs] if batch is None else [scs[i:i + batch] for i in range(0, len(scs), batch)]
        replies, done = [], 0
        for chunk in chunks:
            jobs = [(done + i, sc) for i, sc in enumerate(chunk)]
            got = sorted(engine.run_cases(c, jobs, ssp, hashlib.sha256(ssp).hexdigest(), False,
                                          600.0), key=lambda d: d.index)
            replies += [d.reply for d in got]
            done += len(chunk)
            if stats is not None:
                w = list(c.run(engine.worker_stats).values())[0]
                stats.append({"cases": done, "client_rss_kib": _rss(os.getpid()), **w})
        wall = time.monotonic() - t0
    bad = [r.message for r in replies if r.status != "ok"]
    if bad:
        raise SystemExit(f"bench: a case failed: {bad[0]}")
    return wall, replies


def _rss(pid: int) -> int:
    with open(f"/proc/{pid}/status") as f:
        return next(int(l.split()[1]) for l in f if l.startswith("VmRSS:"))


def _plain(scs: list, ssp: Path) -> tuple[float, list]:
    """The cases one after another in this process, as a case computes them."""
    t0 = time.monotonic()
    figs = []
    with tempfile.TemporaryDirectory() as tmp:
        unpacked = Unpacked(Path(tmp) / "x")
        for i, sc in enumerate(scs):
            rec, fig, _ = run.run_one(sc, ssp, Path(tmp) / f"{i}.csv", {}, unpacked=unpacked,
                                      step_timeout=run.DEFAULT_STEP_TIMEOUT)
            figs.append(report.summarize(rec.result(), fig["Controller.lambda_d"],
                                         fig["Trajectory.f_td"], fig["Trajectory.b3"],
                                         **sc.summary))
    return time.monotonic() - t0, figs


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cases", type=int, default=8)
    ap.add_argument("--stop-time", type=float, default=12.0)
    ap.add_argument("--short-cases", type=int, default=300)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--dist", default=str(ROOT / "dist"))
    ap.add_argument("--skip", default="", help="comma-separated: throughput,memory")
    a = ap.parse_args(argv)
    ssp_path = Path(a.dist) / "DeburringSystem.ssp"
    ssp = ssp_path.read_bytes()
    skip = set(filter(None, a.skip.split(",")))
    res: dict = {"stop_time": a.stop_time, "cases": a.cases}
    if "throughput" not in skip:
        scs = _cases(a.cases, a.stop_time)
        res["load_before"] = _load()
        res["ceiling"] = []
        w1s, w2s, wps = [], [], []
        for _ in range(a.reps):          # interleaved: the ratios come from the same minutes
            res["ceiling"].append(_ceiling())
            w1, r1 = _study(1, scs, ssp)
            w2, r2 = _study(2, scs, ssp)
            wp, figs = _plain(scs, ssp_path)
            w1s.append(w1), w2s.append(w2), wps.append(wp)
        res["load_after"] = _load()
        res["ceiling"].append(_ceiling())
        res.update(walls_1_worker_s=w1s, walls_2_workers_s=w2s, walls_plain_s=wps,
                   speedups=[x / y for x, y in zip(w1s, w2s)],
                   overheads=[x / y for x, y in zip(w1s, wps)])
        w1, w2, wp = (statistics.median(v) for v in (w1s, w2s, wps))
        same = all(r.summary == f for r, f in zip(r1 + r2, figs + figs))
        res.update(wall_1_worker_s=w1, wall_2_workers_s=w2, wall_plain_s=wp,
                   cases_per_min_1=60 * a.cases / w1, cases_per_min_2=60 * a.cases / w2,
                   speedup_2_over_1=w1 / w2, overhead_1_worker_over_plain=w1 / wp,
                   figures_equal_plain=same)
        print(f"throughput: 1 worker {res['cases_per_min_1']:.1f} cases/min, 2 workers "
              f"{res['cases_per_min_2']:.1f} cases/min: x{res['speedup_2_over_1']:.2f} "
              f"(target >= 1.7), medians of {a.reps}; per repetition "
              + ", ".join(f"x{v:.2f}" for v in res["speedups"]) + f"; load {res['load_before']} -> "
              f"{res['load_after']}; two CPU-bound processes got "
              + ", ".join(f"x{v:.2f}" for v in res["ceiling"]) + " of one")
        print(f"overhead: 1-worker study {w1:.1f} s / plain loop {wp:.1f} s = "
              f"{res['overhead_1_worker_over_plain']:.3f} (target <= 1.25), per repetition "
              + ", ".join(f"{v:.2f}" for v in res["overheads"]) + f"; figures equal: {same}")
    if "throughput" not in skip:
        starts = []
        for _ in range(3):
            r = Runner(engine.cache_dir())
            t0 = time.monotonic()
            r._start()
            starts.append(time.monotonic() - t0)
            r.stop()
        res["runner_start_s"] = sorted(starts)[1]
        print(f"runner process start (imports, before its first case): median of 3 "
              f"{res['runner_start_s']:.2f} s, once per {CASES_PER_PROCESS} cases")
    if "memory" not in skip and a.short_cases:
        scs = _cases(a.short_cases, 0.1)
        stats: list = []
        res["load_before_memory"] = _load()
        _study(1, scs, ssp, batch=50, stats=stats)
        res["load_after_memory"] = _load()
        res["memory"] = stats
        at100 = next(s for s in stats if s["cases"] >= 100)
        end = stats[-1]
        for who in ("worker", "runner"):
            peak = max(s[who]["rss_kib"] for s in stats if s["cases"] >= 100)
            res[f"{who}_rss_end_over_100"] = peak / at100[who]["rss_kib"]
            print(f"memory: {who} RSS {at100[who]['rss_kib'] / 1024:.1f} MiB after 100 cases, "
                  f"peak {peak / 1024:.1f} MiB to {end['cases']} cases: "
                  f"x{res[f'{who}_rss_end_over_100']:.3f} (target <= 1.2); maps "
                  f"{at100[who]['maps']} -> {end[who]['maps']}")
        cpeak = max(s["client_rss_kib"] for s in stats if s["cases"] >= 100)
        res["client_rss_end_over_100"] = cpeak / at100["client_rss_kib"]
        print(f"memory: client RSS {at100['client_rss_kib'] / 1024:.1f} -> "
              f"{cpeak / 1024:.1f} MiB: x{res['client_rss_end_over_100']:.3f}; runner processes "
              f"started: {end['runner_processes']}")
    res["peak_rss_bench_mib"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    (ROOT / "bench" / "sweep_results.json").write_text(json.dumps(res, indent=1) + "\n")
    sys.stdout.flush()
    os._exit(0)     # pythonfmu binaries loaded by the plain loop: no orderly teardown


if __name__ == "__main__":
    main()
