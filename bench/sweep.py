"""The study engine's benchmark: throughput, per-case overhead and memory of ``deburr sweep``.

    python -m bench.sweep [--cases 8] [--stop-time 12] [--short-cases 300] [--dist dist]
                          [--skip throughput,memory,overhead,gains]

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
4. A case's fixed overhead (``overhead``): its phases (reading and checking the system,
   loading and initializing the FMUs, the controller's design among them, stepping, reading
   the rows back, the figures) in a process of its own, the rows in CSV with the
   environment's BLAS threads, and as a runner runs a case (``.npy``, one BLAS thread).
5. The shipped gains study (``gains``): ``deburr sweep scenarios/studies/gains.toml`` (as
   many workers as cores, and one) against a plain loop of ``deburr simulate`` processes,
   one per case: cases per minute of the whole commands.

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
import subprocess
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
from orchestration.sweep.runner import ONE_THREAD as Runner_ONE_THREAD  # noqa: E402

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


#: a case's phases, timed in a process of its own (``_fixed_overhead``): the cases of the
#: gains study's first grid points, as a runner runs them (run_one into CSV or .npy, the
#: rows read back, the figures), the first case apart (the imports)
_PHASES = """
import json, os, sys, tempfile, time
from pathlib import Path
from orchestration.analysis import figures as report
from orchestration.master import master as M
from orchestration.scenario import scenario
from orchestration.simulate import run
from orchestration.ssp.archive import CachedUnpacked
ssp, fmt, n = Path(sys.argv[1]), sys.argv[2], int(sys.argv[3])
T = {}
orig_init, orig_run = M.Master.initialize, M.Master.run
def init(self):
    t = time.perf_counter(); orig_init(self); T["initialize"] = time.perf_counter() - t
def step(self, *a, **k):
    t = time.perf_counter(); orig_run(self, *a, **k); T["run"] = time.perf_counter() - t
M.Master.initialize, M.Master.run = init, step
rows = []
with tempfile.TemporaryDirectory() as tmp:
    unpacked = CachedUnpacked(Path(tmp) / "cache")
    for i in range(n):
        sc = scenario.load(Path(sys.argv[4]), overrides=[f"Controller.K_p={100.0 + 50 * i!r}"])
        sc.ablations = {}
        t0 = time.perf_counter()
        p = run.prepare(sc, ssp, {}, unpacked=unpacked)
        t1 = time.perf_counter()
        rec, fig, _ = run.run_one(sc, ssp, Path(tmp) / f"case.{fmt}", {}, prepared=p,
                                  step_timeout=run.DEFAULT_STEP_TIMEOUT)
        t2 = time.perf_counter()
        res = rec.result()
        t3 = time.perf_counter()
        report.summarize(res, fig["Controller.lambda_d"], fig["Trajectory.f_td"],
                         fig["Trajectory.b3"], **report.summary_window(sc.summary, sc.stop_time)[0])
        t4 = time.perf_counter()
        rows.append({"prepare": t1 - t0, "initialize": T["initialize"], "run": T["run"],
                     "read_rows": t3 - t2, "summary": t4 - t3, "case": t4 - t0})
    from fmus.controller import model
    d = []
    for _ in range(5):
        t = time.perf_counter(); model.design(model.ControllerParams()); d.append(time.perf_counter() - t)
print("PHASES " + json.dumps({"cases": rows, "design_s": sorted(d)[2]}))
sys.stdout.flush()
os._exit(0)
"""


def _fixed_overhead(dist: Path, n: int = 4) -> dict:
    """A case's phases (median of the cases after the first), in a fresh process each: as
    before (the rows in CSV, the environment's BLAS threads) and as the runner now runs it
    (.npy, one BLAS thread)."""
    out = {}
    for label, fmt, one in (("csv, BLAS threads as the environment", "csv", False),
                            ("npy, one BLAS thread", "npy", True)):
        env = {k: v for k, v in os.environ.items() if k not in Runner_ONE_THREAD}
        if one:
            env.update({k: "1" for k in Runner_ONE_THREAD})
        env["PYTHONPATH"] = str(ROOT)
        p = subprocess.run([sys.executable, "-c", _PHASES, str(dist / "DeburringSystem.ssp"), fmt,
                            str(n), str(SCENARIO)], capture_output=True, text=True, env=env,
                           cwd=str(ROOT), timeout=1800)
        line = [ln for ln in p.stdout.splitlines() if ln.startswith("PHASES ")]
        if not line:
            raise SystemExit(f"bench: the phases run failed: {p.stderr[-2000:]}")
        got = json.loads(line[0][len("PHASES "):])
        warm = got["cases"][1:]
        out[label] = {k: statistics.median(c[k] for c in warm) for k in warm[0]}
        out[label]["first_case_s"] = got["cases"][0]["case"]
        out[label]["controller_design_s"] = got["design_s"]
    return out


def _gains(dist: Path, out: Path) -> dict:
    """The shipped gains study (``scenarios/studies/gains.toml``, its 30 cases of the 12 s
    paper scenario) by ``deburr sweep`` on the embedded cluster (as many workers as cores,
    and one), against a plain loop of ``deburr simulate`` processes, one per case, one after
    another (``--set`` the case's gains, ``--no-ablations``): the whole commands' wall time,
    cases per minute."""
    from orchestration.sweep import cases as C
    from orchestration.sweep import study as S
    study = ROOT / "scenarios" / "studies" / "gains.toml"
    todo = [dict(zip(v, v.values())) for v in C.combinations(S.load(study))]
    deburr = [sys.executable, "-m", "orchestration.cli.main"]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    res = {"cases": len(todo), "cores": os.cpu_count(), "load_before": _load()}
    for label, extra in (("sweep", []), ("sweep_1_worker", ["--workers", "1"])):
        t0 = time.monotonic()
        subprocess.run(deburr + ["sweep", str(study), "--out", str(out / label), "--dist",
                                 str(dist), "--quiet"], check=True, env=env, cwd=str(ROOT),
                       capture_output=True)
        res[f"{label}_wall_s"] = time.monotonic() - t0
    t0 = time.monotonic()
    for i, case in enumerate(todo):
        sets = [x for item in C.set_items(case) for x in ("--set", item)]
        p = subprocess.run(deburr + ["simulate", str(SCENARIO), *sets, "--no-ablations",
                                     "--quiet", "--out", str(out / "plain" / str(i)), "--dist",
                                     str(dist)], env=env, cwd=str(ROOT), capture_output=True,
                           text=True)
        # 4: the case's run failed (the loop unstable at the largest gains), 6: its figures
        # miss the scenario's [expect]: rows of the study too
        if p.returncode not in (0, 4, 6):
            raise SystemExit(f"bench: deburr simulate failed ({p.returncode}): {p.stderr[-2000:]}")
    res["plain_wall_s"] = time.monotonic() - t0
    res["load_after"] = _load()
    for k in ("sweep", "sweep_1_worker", "plain"):
        res[f"{k}_cases_per_min"] = 60 * len(todo) / res[f"{k}_wall_s"]
    res["sweep_over_plain"] = res["sweep_cases_per_min"] / res["plain_cases_per_min"]
    res["sweep_1_worker_over_plain"] = res["sweep_1_worker_cases_per_min"] / res["plain_cases_per_min"]
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cases", type=int, default=8)
    ap.add_argument("--stop-time", type=float, default=12.0)
    ap.add_argument("--short-cases", type=int, default=300)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--dist", default=str(ROOT / "dist"))
    ap.add_argument("--skip", default="",
                    help="comma-separated: throughput,memory,overhead,gains")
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
    if "overhead" not in skip:
        res["fixed_overhead"] = _fixed_overhead(Path(a.dist))
        for label, ph in res["fixed_overhead"].items():
            print(f"a case's phases ({label}), medians: " + ", ".join(
                f"{k} {v:.3f} s" for k, v in ph.items()))
    if "gains" not in skip:
        with tempfile.TemporaryDirectory(prefix="deburr_bench_gains_") as tmp:
            g = res["gains"] = _gains(Path(a.dist).resolve(), Path(tmp))
        print(f"the gains study ({g['cases']} cases): deburr sweep {g['sweep_cases_per_min']:.1f} "
              f"cases/min ({g['sweep_wall_s']:.0f} s, {g['cores']} workers), 1 worker "
              f"{g['sweep_1_worker_cases_per_min']:.1f} ({g['sweep_1_worker_wall_s']:.0f} s); a "
              f"plain loop of deburr simulate processes {g['plain_cases_per_min']:.1f} "
              f"({g['plain_wall_s']:.0f} s): x{g['sweep_over_plain']:.2f}, 1 worker "
              f"x{g['sweep_1_worker_over_plain']:.2f}; load {g['load_before']} -> {g['load_after']}")
    res["peak_rss_bench_mib"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    (ROOT / "bench" / "sweep_results.json").write_text(json.dumps(res, indent=1) + "\n")
    sys.stdout.flush()
    os._exit(0)     # pythonfmu binaries loaded by the plain loop: no orderly teardown


if __name__ == "__main__":
    main()
