"""The deburr benchmark: speed, overhead, a peer master, accuracy, controller latency and
memory, measured side by side in one run.

    python -m bench.run [--stop-time 12] [--reps 5] [--long-stop-time 600] [--quick]

Prints a table of every figure beside its target, writes ``bench/results.json`` and
``bench/convergence.png``. Every timed run is a fresh process (``bench/child.py``)
pinned to one core with ``taskset`` (when available); timings are medians over
``--reps`` repetitions, the repetitions of all compared runs interleaved, so that the
ratios come from the same minutes of this (noisy) machine.

1. Real-time factor of ``scenarios/paper_simulation.toml`` through our master with the
   four FMUs (``orchestration.simulate.run.run_one``, results streamed to CSV), as the scenario is
   (coupling step T, Plant.h_max = T/2) and at an alternative setting (``--alt-divisor``,
   ``--alt-h-max``; default T/10 and the Plant's own h_max: ten times finer coupling).
2. The same cell composed in-process without FMI (``bench/inprocess.py``), the ratio
   co-simulation / in-process, both writing the same results (every output of the four
   models at every sample, through the same CSV recorder; the two files are compared byte
   for byte), and both without recording; and where the time goes (timers around every FMI
   call and the master's phases; cProfile's top functions).
3. The same SSP in libcosimpy and in our master at T = 4 ms, coupling step 0.4 ms.
4. Accuracy against a reference at rtol 1e-10 (``bench/reference.py``): RMS of
   lambda - lambda_ref and r_t - r_t_ref, at the default steps and for a sweep of the
   coupling divisor; the convergence order and ``bench/convergence.png``.
5. The controller FMU's doStep time (p50, p99) against the 3.33 ms sample period.
6. Peak resident memory of a 10 s and a long run (``--long-stop-time``).
7. ``deburr simulate`` end to end (``bench/endtoend.py``): the command's wall time over its
   run's and over its stepping loop's, and a 0.1 s run's wall time over the full one's.
8. Stopping a run (``bench/stopping.py``): the wall time from Ctrl-C to the end of
   ``deburr simulate``, its results flushed and its FMUs freed.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from bench import endtoend, stopping  # noqa: E402 - after the path above

BENCH = ROOT / "bench"
SCENARIO = ROOT / "scenarios" / "paper_simulation.toml"
PEER_T, PEER_DIV = 0.004, 10          # libcosim needs whole nanoseconds
#: the memory runs hold the tool on the edge: the paper scenario's trajectory keeps feeding
#: at v0 = 5 mm/s past the burr and leaves the arm's reach after about 160 s
HOLD = {"Trajectory": {"modify": 0, "v0": 0.0}}


# ------------------------------------------------------------------------- helpers
def _pin_prefix(cpu: int | None) -> list[str]:
    if cpu is None or shutil.which("taskset") is None:
        return []
    return ["taskset", "-c", str(cpu)]


class Runner:
    """Starts ``bench.child`` tasks in fresh processes pinned to one core."""

    def __init__(self, cpu: int | None, verbose: bool = True):
        self.prefix = _pin_prefix(cpu)
        self.verbose = verbose

    def __call__(self, task: dict, timeout: float = 7200.0) -> dict:
        cmd = self.prefix + [sys.executable, "-m", "bench.child", json.dumps(task)]
        env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
                   OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
        t = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=str(ROOT),
                           env=env)
        lines = [ln for ln in p.stdout.splitlines() if ln.startswith("BENCH-RESULT ")]
        if not lines:
            raise RuntimeError(f"bench task {task['kind']} gave no result (exit {p.returncode}):"
                               f"\n{(p.stderr or p.stdout)[-3000:]}")
        out = json.loads(lines[-1][len("BENCH-RESULT "):])
        if not out.get("ok"):
            raise RuntimeError(f"bench task {task['kind']} failed: {out.get('error')}\n"
                               f"{out.get('traceback', '')}")
        out["process_wall"] = time.perf_counter() - t
        if self.verbose:
            label = task.get("label", task["kind"])
            print(f"  {label:<34s} {out.get('wall', float('nan')):8.2f} s", file=sys.stderr)
        return out


def _median(xs):
    return statistics.median(xs) if xs else math.nan


def _rms(x) -> float:
    import numpy as np
    x = np.asarray(x, float)
    return float(np.sqrt(np.mean(x * x)))


def build(dist: Path) -> dict:
    """The four FMUs and the two SSP files (the paper scenario's; the peer comparison's at
    T = 4 ms, coupling T/10) from the current code."""
    from orchestration.build import fmus as B
    from orchestration.build import systemfiles as system
    B.build_all(dist, native=False)
    paper = system.build_ssp(dist)
    return {"paper": str(paper), "peer": str(peer_ssp(dist, dist))}


def peer_ssp(dist: Path, out: Path, components: dict[str, str] | None = None,
             name: str = "DeburringSystem4ms") -> Path:
    """The paper scenario's SSP at T = 4 ms, coupling T/10, from the FMUs in dist/fmus
    (``components``: role -> FMU file there, default the Python FMUs)."""
    from orchestration.build import systemfiles as system
    from orchestration.scenario.scenario import load
    from orchestration.ssp import cell
    from orchestration.ssp import ssd as S
    sc = load(SCENARIO)
    for c in ("Controller", "Trajectory"):
        sc.parameters[c]["T"] = PEER_T
    sc.coupling_divisor = PEER_DIV
    components = components or cell.COMPONENTS
    spec = system.spec_from_scenario(sc, name=name, components=components)
    fmus = {c: dist / "fmus" / f for c, f in components.items()}
    spec.connectors, spec.units = system._connectors(fmus)
    return S.write_ssp(spec, fmus, out / f"{name}.ssp")


# ------------------------------------------------------------------------- sections
def accuracy(run, ssp, stop, divisors, alt, tmp: Path, default_div: int, lambda_d: float):
    """Reference, the co-simulation at each divisor (and the alternative setting), deviations."""
    import numpy as np
    ref_file = tmp / "ref.npz"
    ref = run({"kind": "reference", "label": "reference (solve_ivp, rtol 1e-10)",
               "scenario": str(SCENARIO), "stop_time": stop, "signals": str(ref_file)})
    R = np.load(ref_file)
    rows = []
    settings = [(d, None) for d in divisors] + [(alt["divisor"], alt["set"])]
    for div, extra in settings:
        f = tmp / f"sig_{div}_{'alt' if extra else 'h'}.npz"
        label = f"co-simulation, divisor {div}" + (" (alternative)" if extra else "")
        res = run({"kind": "cosim", "label": label, "scenario": str(SCENARIO), "ssp": ssp,
                   "stop_time": stop, "divisor": div, "set": extra, "signals": str(f)})
        S = np.load(f)
        if len(S["time"]) != len(R["time"]) or np.max(np.abs(S["time"] - R["time"])) > 1e-9:
            raise RuntimeError(f"divisor {div}: the co-simulation's rows are not the "
                               "reference's sample instants")
        T = float(R["time"][1] - R["time"][0])
        dl = S["lambda"] - R["lambda"]
        dr = S["r_t"] - R["r_t"]
        rows.append({"divisor": div, "h_coupling_s": T / div, "alt_setting": bool(extra),
                     "set": extra or {},
                     "rms_lambda_dev_N": _rms(dl), "rms_lambda_dev_rel_lambda_d": _rms(dl) / lambda_d,
                     "max_lambda_dev_N": float(np.max(np.abs(dl))),
                     "rms_r_t_dev_m": _rms(dr), "max_r_t_dev_m": float(np.max(np.abs(dr))),
                     "paper_figures": res.get("paper_figures"), "wall_s": res["wall"]})
    sweep = [r for r in rows if not r["alt_setting"]]
    h = np.log([r["h_coupling_s"] for r in sweep])
    order = {}
    for key in ("rms_lambda_dev_N", "rms_r_t_dev_m"):
        e = np.log([r[key] for r in sweep])
        order[key] = float(np.polyfit(h, e, 1)[0])
    default = next(r for r in sweep if r["divisor"] == default_div) if default_div in divisors \
        else None
    return {"reference": {"method": "DOP853", "rtol": 1e-10, "atol": 1e-12,
                          "wall_s": ref["wall"], "n_rhs": ref["n_rhs"]},
            "stop_time_s": stop, "sweep": sweep,
            "alt": next(r for r in rows if r["alt_setting"]),
            "default": default, "convergence_order": order}


def plot_convergence(acc: dict, path: Path, lambda_d: float) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    sw = acc["sweep"]
    h = np.array([r["h_coupling_s"] for r in sw]) * 1e3
    el = np.array([r["rms_lambda_dev_N"] for r in sw])
    er = np.array([r["rms_r_t_dev_m"] for r in sw]) * 1e3
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for a, e, lab, unit, key in ((ax[0], el, "RMS(lambda - lambda_ref)", "N", "rms_lambda_dev_N"),
                                 (ax[1], er, "RMS(r_t - r_t_ref)", "mm", "rms_r_t_dev_m")):
        a.loglog(h, e, "o-", label=f"co-simulation (order {acc['convergence_order'][key]:.2f})")
        a.loglog(h, e[-1] * (h / h[-1]), "k:", label="slope 1")
        for r, x, y in zip(sw, h, e):
            a.annotate(f"T/{r['divisor']}", (x, y), textcoords="offset points", xytext=(4, -10),
                       fontsize=8)
        f = acc["alt"]
        fy = f[key] * (1e3 if unit == "mm" else 1.0)
        a.loglog([f["h_coupling_s"] * 1e3], [fy], "s", color="C3",
                 label=f"alternative setting (T/{f['divisor']}, h_max {f['set'].get('Plant', {}).get('h_max', 0) * 1e3:.3g} ms)")
        if unit == "N":
            a.axhline(0.01 * lambda_d, color="C2", ls="--", label="target: 1 % of lambda_d")
        a.set_xticks(h)
        a.set_xticklabels([f"{x:.3g}" for x in h])
        a.minorticks_off()
        a.set_xlabel("plant <-> process communication step (ms)")
        a.set_ylabel(f"{lab} ({unit})")
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(f"paper scenario, {acc['stop_time_s']:g} s: deviation from the reference "
                 f"(solve_ivp DOP853, rtol 1e-10) at the controller samples")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ------------------------------------------------------------------------- main
def main(argv=None) -> int:
    # the first paragraph of the docstring, whole (its first line alone ends mid-sentence)
    ap = argparse.ArgumentParser(prog="python -m bench.run",
                                 description=" ".join(__doc__.split("\n\n")[0].split()))
    ap.add_argument("--stop-time", type=float, default=12.0,
                    help="simulated seconds of the timed runs and the accuracy study (>= 10)")
    ap.add_argument("--reps", type=int, default=5, help="repetitions of each timed run")
    ap.add_argument("--long-stop-time", type=float, default=600.0,
                    help="simulated seconds of the long memory run")
    ap.add_argument("--short-stop-time", type=float, default=10.0,
                    help="simulated seconds of the short memory run")
    ap.add_argument("--sweep", default="1,2,5,10,20,40",
                    help="coupling divisors of the accuracy sweep")
    ap.add_argument("--alt-divisor", type=int, default=10,
                    help="coupling divisor of the alternative setting (default 10: ten "
                         "times finer coupling than the scenario's)")
    ap.add_argument("--alt-h-max", type=float, default=1e-3,
                    help="Plant.h_max of the alternative setting, s (default: the Plant's own)")
    ap.add_argument("--cpu", type=int, default=None,
                    help="core to pin the timed runs to (default: the last one)")
    ap.add_argument("--dist", type=Path, default=None,
                    help="use FMUs already built there (default: build into a temp folder)")
    ap.add_argument("--out", type=Path, default=BENCH / "results.json",
                    help="the figures as JSON (default: bench/results.json)")
    ap.add_argument("--plot", type=Path, default=BENCH / "convergence.png",
                    help="the convergence plot (default: bench/convergence.png)")
    ap.add_argument("--quick", action="store_true",
                    help="a smoke run: 2 s simulated, 1 repetition, sweep 1,10, long run 20 s")
    ap.add_argument("--skip", default="",
                    help="comma-separated sections to skip: peer, accuracy, memory, profile, "
                         "endtoend, stopping")
    a = ap.parse_args(argv)
    if a.quick:
        a.stop_time, a.reps, a.long_stop_time, a.short_stop_time = 2.0, 1, 20.0, 2.0
        a.sweep = "1,10"
    skip = set(filter(None, a.skip.split(",")))
    cpu = a.cpu if a.cpu is not None else (os.cpu_count() or 1) - 1
    run = Runner(cpu)

    import numpy as np

    from orchestration.scenario.scenario import load
    from orchestration.ssp.cell import DEFAULT_COUPLING_DIVISOR
    sc = load(SCENARIO)
    T = float(sc.parameters["Controller"]["T"])
    lambda_d = float(sc.parameters["Controller"]["lambda_d"])
    default_div = sc.coupling_divisor or DEFAULT_COUPLING_DIVISOR
    alt = {"divisor": a.alt_divisor, "set": {"Plant": {"h_max": a.alt_h_max}}}
    stop = a.stop_time
    results: dict = {
        "command": "python -m bench.run " + " ".join(argv if argv is not None else sys.argv[1:]),
        "machine": {"python": platform.python_version(), "platform": platform.platform(),
                    "cpus": os.cpu_count(), "pinned_to_cpu": cpu if run.prefix else None,
                    "loadavg_at_start": os.getloadavg() if hasattr(os, "getloadavg") else None},
        "scenario": str(SCENARIO.relative_to(ROOT)), "T_s": T, "lambda_d_N": lambda_d,
        "default_divisor": default_div, "alt_setting": alt, "stop_time_s": stop,
        "reps": a.reps,
    }
    tmp = Path(tempfile.mkdtemp(prefix="deburr_bench_"))
    try:
        print("building the FMUs and SSP files ...", file=sys.stderr)
        if a.dist is None:
            ssps = build(tmp / "dist")
        else:
            ssps = {"paper": str(a.dist / "DeburringSystem.ssp"),
                    "peer": str(peer_ssp(a.dist, tmp))}
        base = {"scenario": str(SCENARIO), "ssp": ssps["paper"], "stop_time": stop}

        def section(name, fn):
            """Run one section; a failure is recorded and the others still run."""
            try:
                fn()
            except Exception as exc:  # noqa: BLE001 - reported in the results
                print(f"  section {name} failed: {exc}", file=sys.stderr)
                results.setdefault("errors", {})[name] = str(exc)[-3000:]
            save(results, a.out)

        def check():
            # -- 0. the in-process composition gives the co-simulation's numbers
            print("checking the in-process composition against the co-simulation ...",
                  file=sys.stderr)
            run(dict(base, kind="cosim", label="co-simulation (signals)",
                     signals=str(tmp / "c.npz")))
            run(dict(base, kind="inprocess", label="in-process (signals)",
                     signals=str(tmp / "i.npz")))
            C, I = np.load(tmp / "c.npz"), np.load(tmp / "i.npz")
            results["inprocess_equals_cosim"] = {
                k: float(np.max(np.abs(C[k] - I[k]))) for k in ("lambda", "r_t", "f_t",
                                                               "tau1", "tau2")}
            # the whole results file: every output at every sample, byte for byte
            run(dict(base, kind="cosim", label="co-simulation (CSV)",
                     csv_copy=str(tmp / "c.csv")))
            run(dict(base, kind="inprocess", label="in-process (CSV)", csv=True,
                     csv_copy=str(tmp / "i.csv")))
            results["inprocess_csv_equals_cosim_csv"] = (
                (tmp / "c.csv").read_bytes() == (tmp / "i.csv").read_bytes())

        def timed():
            # -- 1-3. timed runs, interleaved
            print(f"timed runs, {a.reps} repetitions ...", file=sys.stderr)
            tasks = {
                "cosim_default": dict(base, kind="cosim", label="co-sim, scenario as is"),
                "cosim_alt": dict(base, kind="cosim", label="co-sim, alternative setting",
                                   divisor=alt["divisor"], set=alt["set"]),
                "inprocess_default": dict(base, kind="inprocess", csv=True,
                                          label="in-process, as is, same CSV"),
                "ours_norecord": {"kind": "ours_ssp", "label": "co-sim, as is, no recording",
                                  "ssp": ssps["paper"], "stop_time": stop},
                "inprocess_norecord": dict(base, kind="inprocess",
                                           label="in-process, as is, no recording"),
                "inprocess_alt": dict(base, kind="inprocess", csv=True,
                                      label="in-process, alternative setting, same CSV",
                                      divisor=alt["divisor"], set=alt["set"]),
            }
            if "peer" not in skip:
                tasks["ours_peer"] = {"kind": "ours_ssp", "label": "ours, 4 ms SSP (gauss-seidel)",
                                      "ssp": ssps["peer"], "stop_time": stop}
                tasks["ours_peer_jacobi"] = {"kind": "ours_ssp",
                                             "label": "ours, 4 ms SSP (jacobi)",
                                             "ssp": ssps["peer"], "stop_time": stop,
                                             "algorithm": "jacobi"}
                tasks["libcosim_peer"] = {"kind": "libcosim", "label": "libcosim, 4 ms SSP",
                                          "ssp": ssps["peer"], "stop_time": stop,
                                          "base_step": PEER_T / PEER_DIV}
            timings = {k: [] for k in tasks}
            for rep in range(a.reps):
                print(f" repetition {rep + 1}/{a.reps}", file=sys.stderr)
                for k, task in tasks.items():
                    timings[k].append(run(task))
            med = {k: {"wall_s": _median([r["wall"] for r in v]),
                       "loop_s": _median([r["loop"] for r in v]),
                       "walls_s": [r["wall"] for r in v], "loops_s": [r["loop"] for r in v]}
                   for k, v in timings.items()}
            results["timings"] = med
            cd, cf = med["cosim_default"], med["cosim_alt"]
            results["rtf"] = {
                "scenario_as_is": {"divisor": default_div, "loop": stop / cd["loop_s"],
                                   "end_to_end": stop / cd["wall_s"],
                                   "loop_best": stop / min(cd["loops_s"])},
                "alt_setting": {"divisor": alt["divisor"], "set": alt["set"],
                                 "loop": stop / cf["loop_s"], "end_to_end": stop / cf["wall_s"],
                                 "loop_best": stop / min(cf["loops_s"])},
            }
            results["overhead"] = {
                "cosim_over_inprocess_as_is": cd["loop_s"] / med["inprocess_default"]["loop_s"],
                "cosim_over_inprocess_no_recording":
                    med["ours_norecord"]["loop_s"] / med["inprocess_norecord"]["loop_s"],
                "cosim_over_inprocess_alt": cf["loop_s"] / med["inprocess_alt"]["loop_s"],
                # the fastest repetition of each: the machine's noise only adds time
                "cosim_over_inprocess_as_is_best": min(cd["loops_s"])
                / min(med["inprocess_default"]["loops_s"]),
            }
            if "peer" not in skip:
                lc, ours = med["libcosim_peer"], med["ours_peer"]
                results["peer"] = {
                    "T_s": PEER_T, "coupling_step_s": PEER_T / PEER_DIV,
                    "libcosim_wall_s": lc["wall_s"], "libcosim_loop_s": lc["loop_s"],
                    "ours_wall_s": ours["wall_s"], "ours_loop_s": ours["loop_s"],
                    "ours_jacobi_loop_s": med["ours_peer_jacobi"]["loop_s"],
                    "libcosim_over_ours_loop": lc["loop_s"] / ours["loop_s"],
                    "libcosim_over_ours_wall": lc["wall_s"] / ours["wall_s"],
                    "r_t_end": {"libcosim": timings["libcosim_peer"][0]["r_t_end"],
                                "ours_gauss_seidel": timings["ours_peer"][0]["r_t_end"],
                                "ours_jacobi": timings["ours_peer_jacobi"][0]["r_t_end"]},
                }

        def profile():
            # -- 2, 5. where the time goes; controller latency
            print("profiles ...", file=sys.stderr)
            results["profile"] = {
                "scenario_as_is": run(dict(base, kind="profile", label="profile, as is")),
                "alt_setting": run(dict(base, kind="profile", label="profile, alternative",
                                         divisor=alt["divisor"], set=alt["set"])),
                "cprofile_as_is": run(dict(base, kind="profile", cprofile=True,
                                           label="cProfile, as is"))["cprofile_top"],
            }
            results["fmi_floor"] = run(dict(base, kind="fmi_floor",
                                            label="FMI calls without model work"))
            if "peer" not in skip:
                results["peer_inside_fmus"] = run({
                    "kind": "ours_ssp", "label": "ours, 4 ms SSP, timers on the FMI calls",
                    "ssp": ssps["peer"], "stop_time": stop, "fmu_time": True})

        def accuracy_section():
            # -- 4. accuracy
            print("accuracy ...", file=sys.stderr)
            divisors = [int(x) for x in a.sweep.split(",")]
            acc = accuracy(run, ssps["paper"], stop, divisors, alt, tmp, default_div, lambda_d)
            results["accuracy"] = acc
            plot_convergence(acc, a.plot, lambda_d)

        def memory():
            # -- 6. memory
            print(f"memory: {a.short_stop_time:g} s and {a.long_stop_time:g} s runs ...",
                  file=sys.stderr)
            mem = {"set": HOLD}
            for key, s in (("short", a.short_stop_time), ("long", a.long_stop_time)):
                r = run(dict(base, kind="cosim", stop_time=s, set=HOLD,
                             label=f"memory, {s:g} s run"), timeout=max(7200.0, 20 * s))
                mem[key] = {"stop_time_s": s, "peak_rss_mib": r["peak_rss_mib"],
                            "csv_bytes": r["csv_bytes"], "rows": r["rows"], "wall_s": r["wall"]}
            mem["ratio_long_over_short"] = (mem["long"]["peak_rss_mib"]
                                            / mem["short"]["peak_rss_mib"])
            results["memory"] = mem

        def end_to_end():
            # -- 7. the command line end to end
            print("deburr simulate end to end ...", file=sys.stderr)
            results["end_to_end"] = endtoend.measure(
                Path(ssps["paper"]).parent, a.reps, stop_time=stop, prefix=run.prefix)

        def stopping_section():
            # -- 8. Ctrl-C to exit
            print("deburr simulate interrupted ...", file=sys.stderr)
            results["stopping"] = stopping.measure(Path(ssps["paper"]).parent, a.reps,
                                                   prefix=run.prefix)

        section("check", check)
        section("timed", timed)
        for name, fn in (("profile", profile), ("accuracy", accuracy_section),
                         ("memory", memory), ("endtoend", end_to_end),
                         ("stopping", stopping_section)):
            if name not in skip:
                section(name, fn)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    save(results, a.out)
    print(table(results))
    print(f"\nwrote {a.out}" + (f" and {a.plot}" if "accuracy" in results else ""))
    return 0


def save(results: dict, path: Path) -> None:
    """Write the results (with the targets table of what is there so far)."""
    results["targets"] = targets(results)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(results, indent=1, default=float) + "\n")
    tmp.replace(path)


def targets(r: dict) -> list[dict]:
    """Each figure beside its target."""
    out = []

    def add(figure, target, measured, met, note=""):
        out.append({"figure": figure, "target": target, "measured": measured,
                    "met": None if met is None else bool(met), "note": note})
    acc = r.get("accuracy")
    for key, label in (("scenario_as_is", f"T/{r['default_divisor']} (scenario as is)"),
                       ("alt_setting", f"T/{r['alt_setting']['divisor']}, Plant.h_max = "
                                        f"{r['alt_setting']['set']['Plant']['h_max'] * 1e3:.3g} ms")):
        if "rtf" not in r:
            break
        x = r["rtf"][key]
        dev = None
        if acc:
            row = acc["alt"] if key == "alt_setting" else acc["default"]
            dev = row["rms_lambda_dev_rel_lambda_d"] if row else None
        ok = x["loop"] >= 20 and (dev is not None and dev <= 0.01)
        add(f"RTF, 1 core, {label}: stepping loop (end to end)", ">= 20, accuracy <= 1 % lambda_d",
            f"{x['loop']:.1f} ({x['end_to_end']:.1f})"
            + (f", fastest run {x['loop_best']:.1f}" if "loop_best" in x else "")
            + (f", accuracy {100 * dev:.2f} %" if dev is not None else ""), ok)
    if acc:
        d = acc["default"]
        if d:
            add("accuracy at the default steps: RMS(lambda - lambda_ref), RMS(r_t - r_t_ref)",
                "<= 1 % of lambda_d",
                f"{d['rms_lambda_dev_N']:.2e} N = {100 * d['rms_lambda_dev_rel_lambda_d']:.3f} %, "
                f"{d['rms_r_t_dev_m'] * 1e3:.2e} mm", d["rms_lambda_dev_rel_lambda_d"] <= 0.01)
        for row, label in ((acc["default"], "scenario as is"), (acc["alt"], "alternative setting")):
            f = row.get("paper_figures") if row else None
            if not f:
                continue
            ok = (f["rms_lambda_error_rel"] <= 0.02 and not f["tool_left_edge"]
                  and f["rms_f_t_error_rel"] <= 0.10 and f["rms_r_t_error_m"] <= 0.5e-3
                  and all(abs(x) <= 0.10 for x in f["feed_error_rel"]))
            add(f"paper figures ({label}): RMS(lambda - lambda_d), RMS(f_t - f_td), "
                "RMS(r_t - r_td), feed per section",
                "2 %, 10 %, 0.5 mm, 10 % (tests)",
                f"{100 * f['rms_lambda_error_rel']:.2f} %, {100 * f['rms_f_t_error_rel']:.2f} %, "
                f"{f['rms_r_t_error_m'] * 1e3:.4f} mm, "
                + " ".join(f"{100 * x:+.1f} %" for x in f["feed_error_rel"])
                + (" (over the simulated time; sections need 12 s)" if r["stop_time_s"] < 12 else ""),
                ok)
        o = acc["convergence_order"]
        add("convergence order in the coupling step (lambda, r_t)", "(measured)",
            f"{o['rms_lambda_dev_N']:.2f}, {o['rms_r_t_dev_m']:.2f}", None)
    ov = r.get("overhead")
    if ov:
        add("co-simulation / in-process (stepping loop, both writing the same CSV), as is",
            "<= 1.25",
            f"{ov['cosim_over_inprocess_as_is']:.2f} (neither recording: "
            f"{ov['cosim_over_inprocess_no_recording']:.2f})"
            + (f", fastest runs {ov['cosim_over_inprocess_as_is_best']:.2f}"
               if "cosim_over_inprocess_as_is_best" in ov else "")
            + ("" if r.get("inprocess_csv_equals_cosim_csv", True) else " CSVs DIFFER"),
            ov["cosim_over_inprocess_as_is"] <= 1.25)
        add("co-simulation / in-process, alternative setting", "<= 1.25",
            f"{ov['cosim_over_inprocess_alt']:.2f}", ov["cosim_over_inprocess_alt"] <= 1.25)
    fl = r.get("fmi_floor")
    if fl:
        note = ""
        tm = r.get("timings", {}).get("inprocess_default")
        if tm:
            per = 1e6 * tm["loop_s"] / round(r["stop_time_s"] / r["T_s"])
            note = (f"; with the in-process {per:.0f} us per sample: co-simulation / in-process "
                    f">= {(per + fl['per_sample_us']) / per:.2f} for any master")
        add("FMI calls alone (no model work): 4 getReal + 4 setReal + 4 doStep per sample",
            "(measured)", f"{fl['per_sample_us']:.1f} us per sample" + note, None)
    p = r.get("peer")
    if p:
        pin = r.get("peer_inside_fmus")
        bound = ""
        if pin:
            bound = (f"; inside the FMUs {pin['inside_fmus_s']:.2f} s of our loop: any master "
                     f"<= {p['libcosim_loop_s'] / pin['inside_fmus_s']:.2f}")
        add("libcosimpy / ours, same SSP (T = 4 ms, coupling 0.4 ms): stepping (end to end)",
            ">= 3", f"{p['libcosim_over_ours_loop']:.2f} ({p['libcosim_over_ours_wall']:.2f}); "
            f"{p['libcosim_loop_s']:.2f} s vs {p['ours_loop_s']:.2f} s" + bound,
            p["libcosim_over_ours_loop"] >= 3)
    pr = r.get("profile")
    if pr:
        for key, label in (("scenario_as_is", "scenario as is"), ("alt_setting", "alternative setting")):
            c = pr[key]["controller_doStep_us"]
            s = pr[key]["controller_sample_us"]
            add(f"controller doStep p50 / p99 ({label}); torque read + doStep p50 / p99",
                "p99 <= 200 us (period 3333 us)",
                f"{c['p50']:.0f} / {c['p99']:.0f} us; {s['p50']:.0f} / {s['p99']:.0f} us",
                c["p99"] <= 200)
    e = r.get("end_to_end")
    if e:
        x = e["trees"]["this"]
        add("deburr simulate --no-ablations --quiet: wall / stepping loop (wall / run)", "<= 1.3",
            f"{x['wall_over_stepping']:.2f} ({x['wall_over_run']:.2f}); {x['long']['wall_s']:.2f} s, "
            f"stepping {x['long']['stepping_wall_s']:.2f} s", x["wall_over_stepping"] <= 1.3)
        add(f"deburr simulate, {e['short_stop_time_s']:g} s run / full run: wall", "(measured)",
            f"{x['short_over_long']:.2f}; {x['short']['wall_s']:.2f} s / {x['long']['wall_s']:.2f} s",
            None)
    st = r.get("stopping")
    if st and st["interrupt_to_exit_s"] is not None:
        add("deburr simulate: Ctrl-C to exit (results flushed, FMUs freed)", "(measured)",
            f"{st['interrupt_to_exit_s']:.3f} s"
            + ("" if st["all_exit_130"] else ", not every run exited 130"), None)
    m = r.get("memory")
    if m:
        add(f"peak RSS, {m['long']['stop_time_s']:g} s run / {m['short']['stop_time_s']:g} s run",
            "<= 1.2", f"{m['ratio_long_over_short']:.3f} ({m['long']['peak_rss_mib']:.1f} / "
            f"{m['short']['peak_rss_mib']:.1f} MiB)", m["ratio_long_over_short"] <= 1.2)
    return out


def table(r: dict) -> str:
    lines = ["", f"deburr benchmark: {r['scenario']}, {r['stop_time_s']:g} s simulated, "
             f"medians of {r['reps']} runs, pinned to cpu {r['machine']['pinned_to_cpu']}", ""]
    w = max([len(t["figure"]) for t in r["targets"]] + [6])
    wt = max([len(t["target"]) for t in r["targets"]] + [6])
    lines.append(f"{'figure':<{w}}  {'target':<{wt}}  {'met':<4}  measured")
    for t in r["targets"]:
        met = {True: "yes", False: "NO", None: "-"}[t["met"]]
        lines.append(f"{t['figure']:<{w}}  {t['target']:<{wt}}  {met:<4}  {t['measured']}")
    pr = r.get("profile")
    if pr:
        p = pr["scenario_as_is"]
        lines += ["", f"where the time goes (scenario as is, {p['stop_time']:g} s, loop "
                      f"{p['loop']:.2f} s with timers):"]
        for comp, calls in p["fmus"].items():
            tot = sum(c["total_s"] for c in calls.values())
            parts = ", ".join(f"{k} {v['us_per_call']:.1f} us x {v['calls']}"
                              for k, v in calls.items())
            lines.append(f"  {comp:<11s} {tot:6.2f} s  {100 * tot / p['loop']:5.1f} %   ({parts})")
        for ph, v in p["phases"].items():
            lines.append(f"  master: {ph:<34s} {v['total_s']:6.2f} s  "
                         f"{100 * v['total_s'] / p['loop']:5.1f} %")
    acc = r.get("accuracy")
    if acc:
        lines += ["", "accuracy sweep (deviation from the reference at the controller samples):"]
        for row in acc["sweep"] + [acc["alt"]]:
            lines.append(f"  T/{row['divisor']:<3d} h = {row['h_coupling_s'] * 1e3:7.4f} ms"
                         f"{' (alternative setting)' if row['alt_setting'] else '':15s}"
                         f"  RMS dlambda {row['rms_lambda_dev_N']:.3e} N"
                         f" ({100 * row['rms_lambda_dev_rel_lambda_d']:.3f} % of lambda_d)"
                         f"  RMS dr_t {row['rms_r_t_dev_m'] * 1e3:.3e} mm")
    for name, msg in r.get("errors", {}).items():
        lines += ["", f"section {name} FAILED: {msg.strip().splitlines()[-1] if msg.strip() else msg}"]
    return "\n".join(lines)


if __name__ == "__main__":
    raise SystemExit(main())
