"""The all-native cell: the four C twins (PlantNative, ProcessNative, TrajectoryNative,
ControllerNative) against the four Python FMUs, and our master against the floor of any
master, ecos and libcosim on the same SSPs, side by side in one run.

    python -m bench.native [--dist dist] [--reps 5] [--repeat 5] [--cpu 0] [--stop-time 12] [--quick]

Needs the FMUs built (``deburr build``: ``dist/fmus/*.fmu``, the compiled stepping loop).
Writes the SSP files it runs into a temporary folder, from those FMUs: the paper scenario
with the Python FMUs and with the native ones, and the native cell at T = 4 ms, coupling
0.4 ms (whole nanoseconds, for libcosim). Every timed run is a fresh process
(``bench/child.py``) pinned to one core (``--cpu``, default 0), the repetitions of all
compared runs interleaved, medians reported; the stepping loops of the host comparison
(``bench/loops.py``) also run ``--repeat`` times in their process, the fastest kept.

1. The paper scenario through ``orchestration.simulate.run.run_one`` (our master, results streamed
   to CSV, and to ``.npy``), all-native against all-Python; and the same pair without
   recording; the Python cell in the compiled loop against the Python loop, in processes of
   their own and in one master whose run's parts alternate between the two (``alternate``).
2. The native cell, Jacobi and Gauss-Seidel, 3600 steps of T: our master (the compiled
   loop) against the floor (``bench/floor.c``: the same FMI calls, nothing else) and ecos
   (``ecospy``, Jacobi), without recording and with every output recorded (ours and the
   floor to ``.npy``, ecos with its CSV writer); ours writing CSV against ``.npy``.
3. libcosimpy, ecos and ours on the native 4 ms SSP, no recording.
4. The results checked against each other (not timed): ours against the floor, ecos
   against ours (Jacobi), on both SSPs; the compiled loop's CSV against the Python loop's.
5. Our master's own cost per FMI call with the native FMUs (``overhead`` in
   ``bench/child.py``: the stepping loop with every FMI call going to an empty C function,
   per call; the loop as it is less that one is the time inside the FMUs), on the paper
   scenario and on the 4 ms SSP, beside the cost of one call into a pythonfmu FMU and into
   a native one with no model work in it (``fmi_floor``).
6. Where the time goes in the native run (timers around the FMI calls and the master's
   phases, ``profile``: the timers replace fmpy's functions, so this is the Python loop).

Prints a table of each ratio beside its target, writes ``bench/native_results.json``.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from bench.run import PEER_DIV, PEER_T, SCENARIO, Runner, peer_ssp  # noqa: E402

#: every role by its C twin
ALL_NATIVE = {"Plant": "PlantNative.fmu", "Process": "ProcessNative.fmu",
              "Trajectory": "TrajectoryNative.fmu", "Controller": "ControllerNative.fmu"}


def ssps(dist: Path, out: Path) -> dict[str, str]:
    """The SSP files of the comparison, from the FMUs in ``dist/fmus``."""
    from orchestration.build import systemfiles as system
    from orchestration.ssp import cell
    missing = [f for f in list(ALL_NATIVE.values()) + list(cell.COMPONENTS.values())
               if not (dist / "fmus" / f).exists()]
    if missing:
        raise SystemExit(f"bench.native: {', '.join(missing)} not in {dist / 'fmus'}: run "
                         "`deburr build` first (or give --dist)")
    return {"python": str(system.build_ssp(dist, SCENARIO, out=out / "python.ssp")),
            "native": str(system.build_ssp(dist, SCENARIO, components=ALL_NATIVE,
                                           name="DeburringSystemAllNative",
                                           out=out / "native.ssp")),
            "peer": str(peer_ssp(dist, out, components=ALL_NATIVE,
                                 name="DeburringSystemAllNative4ms"))}


def tasks(files: dict[str, str], stop: float, tmp: Path, repeat: int = 5) -> dict[str, dict]:
    """The timed runs, by key."""
    sc = {"scenario": str(SCENARIO), "stop_time": stop}
    T = 0.0033333333333333335
    nat = {"ssp": files["native"], "stop_time": stop, "repeat": repeat}
    out = {
        "python_csv": dict(sc, kind="cosim", ssp=files["python"], label="all-Python, CSV"),
        "python_csv_pyloop": dict(sc, kind="cosim", ssp=files["python"], loop="python",
                                  label="all-Python, CSV, Python loop"),
        "native_csv": dict(sc, kind="cosim", ssp=files["native"], label="all-native, CSV"),
        "native_npy": dict(sc, kind="cosim", ssp=files["native"], format="npy",
                           label="all-native, npy"),
        "python_npy": dict(sc, kind="cosim", ssp=files["python"], format="npy",
                           label="all-Python, npy"),
        "python_alternate": {"kind": "alternate", "ssp": files["python"], "stop_time": stop,
                             "label": "all-Python, the loops alternating"},
        "python_norec": {"kind": "ours_ssp", "ssp": files["python"], "stop_time": stop,
                         "label": "all-Python, no recording"},
        "python_norec_pyloop": {"kind": "ours_ssp", "ssp": files["python"], "stop_time": stop,
                                "loop": "python", "label": "all-Python, no rec., Python loop"},
        "native_norec": {"kind": "ours_ssp", "ssp": files["native"], "stop_time": stop,
                         "label": "all-native, no recording"},
        "native_norec_pyloop": {"kind": "ours_ssp", "ssp": files["native"], "stop_time": stop,
                                "loop": "python", "label": "all-native, no rec., Python loop"},
        "ours_peer": {"kind": "ours_ssp", "ssp": files["peer"], "stop_time": stop,
                      "label": "ours, native 4 ms SSP"},
        "ours_peer_jacobi": {"kind": "ours_ssp", "ssp": files["peer"], "stop_time": stop,
                             "algorithm": "jacobi", "label": "ours (jacobi), native 4 ms"},
        "libcosim_peer": {"kind": "libcosim", "ssp": files["peer"], "stop_time": stop,
                          "base_step": PEER_T / PEER_DIV, "label": "libcosim, native 4 ms"},
        "ecos_peer": {"kind": "ecos", "ssp": files["peer"], "stop_time": stop,
                      "base_step": PEER_T / PEER_DIV, "label": "ecos, native 4 ms"},
        "ecos": {"kind": "ecos", "ssp": files["native"], "stop_time": stop, "base_step": T,
                 "label": "ecos, native cell"},
        "ecos_csv": {"kind": "ecos", "ssp": files["native"], "stop_time": stop,
                     "base_step": T, "record": True, "label": "ecos, native cell, CSV"},
        "overhead": {"kind": "overhead", "ssp": files["native"], "stop_time": stop,
                     "label": "master cost per FMI call"},
        "overhead_peer": {"kind": "overhead", "ssp": files["peer"], "stop_time": stop,
                          "label": "master cost per call, 4 ms SSP"},
        "floor_python": dict(sc, kind="fmi_floor", ssp=files["python"],
                             label="one FMI call, pythonfmu"),
        "floor_native": dict(sc, kind="fmi_floor", ssp=files["native"],
                             label="one FMI call, native"),
    }
    for alg, a in (("jacobi", "jac"), ("gauss-seidel", "gs")):
        out[f"ours_{a}"] = dict(nat, kind="loop", algorithm=alg, label=f"ours, {alg}")
        out[f"floor_{a}"] = dict(nat, kind="floor", algorithm=alg, label=f"floor, {alg}")
        out[f"ours_{a}_npy"] = dict(nat, kind="loop", algorithm=alg, record="npy",
                                    label=f"ours, {alg}, npy")
        out[f"floor_{a}_npy"] = dict(nat, kind="floor", algorithm=alg, record="npy",
                                     label=f"floor, {alg}, npy")
        out[f"ours_{a}_csv"] = dict(nat, kind="loop", algorithm=alg, record="csv",
                                    label=f"ours, {alg}, CSV")
    return out


def checks(run, files: dict[str, str], stop: float, tmp: Path) -> dict:
    """The results of the compared runs against each other (not timed)."""
    from bench.loops import compare
    from orchestration.hosts.ecos import run_ecos
    T = 0.0033333333333333335
    out = {}
    rows = {}
    for key, ssp, alg in (("ours_jac", "native", "jacobi"), ("ours_gs", "native", "gauss-seidel"),
                          ("ours_peer_jac", "peer", "jacobi")):
        rows[key] = str(tmp / f"{key}.npy")
        run({"kind": "loop", "ssp": files[ssp], "stop_time": stop, "algorithm": alg,
             "record": "npy", "rows": rows[key], "label": f"{key} (rows)"})
    for key, alg in (("floor_jac", "jacobi"), ("floor_gs", "gauss-seidel")):
        rows[key] = str(tmp / f"{key}.npy")
        run({"kind": "floor", "ssp": files["native"], "stop_time": stop, "algorithm": alg,
             "record": "npy", "rows": rows[key], "label": f"{key} (rows)"})
    for key, ssp, h, every in (("ecos", "native", T, 1), ("ecos_peer", "peer",
                                                          PEER_T / PEER_DIV, PEER_DIV)):
        import numpy as np
        rows[key] = str(tmp / f"{key}.npy")
        np.save(rows[key], run_ecos(files[ssp], stop, base_step=h, record_every=every))
    out["ours_vs_floor_jacobi"] = compare(rows["ours_jac"], rows["floor_jac"])
    out["ours_vs_floor_gauss_seidel"] = compare(rows["ours_gs"], rows["floor_gs"])
    out["ecos_vs_ours_jacobi"] = compare(rows["ecos"], rows["ours_jac"])
    out["ecos_vs_ours_jacobi_first_2s"] = compare(rows["ecos"], rows["ours_jac"], t_max=2.0)
    out["ecos_vs_ours_jacobi_peer"] = compare(rows["ecos_peer"], rows["ours_peer_jac"])
    # the compiled loop's results file against the Python loop's, byte for byte
    for cell in ("python", "native"):
        for loop in ("auto", "python"):
            run({"kind": "cosim", "scenario": str(SCENARIO), "stop_time": stop, "loop": loop,
                 "ssp": files[cell], "csv_copy": str(tmp / f"{cell}_{loop}.csv"),
                 "label": f"{cell} cell, {loop} loop (CSV copy)"})
        out[f"{cell}_compiled_csv_equals_python_loop_csv"] = (
            (tmp / f"{cell}_auto.csv").read_bytes() == (tmp / f"{cell}_python.csv").read_bytes())
    out["all_native_csv_equals_python_csv"] = (
        (tmp / "python_auto.csv").read_bytes() == (tmp / "native_auto.csv").read_bytes())
    return out


def _med(runs, key):
    return statistics.median(r[key] for r in runs)


def _per_call(floor: dict) -> float:
    """The mean cost of one call of a controller sample (4 getReal, 4 setReal, 4 doStep)."""
    return floor["per_sample_us"] / 12.0


def summarize(t: dict[str, list[dict]], profile: dict | None, check: dict | None) -> dict:
    """The ratios from the runs' medians."""
    loop = {k: _med(v, "loop") for k, v in t.items() if v and "loop" in v[0]}
    wall = {k: _med(v, "wall") for k, v in t.items() if v and "wall" in v[0]}
    ov = t["overhead"]
    out = {
        "loop_s": loop, "wall_s": wall,
        "stepping": {k: v[0].get("stepping") for k, v in t.items() if v and "stepping" in v[0]},
        "python_over_native_csv": loop["python_csv"] / loop["native_csv"],
        "python_over_native_csv_run": wall["python_csv"] / wall["native_csv"],
        "python_over_native_norec": loop["python_norec"] / loop["native_norec"],
        "python_over_native_npy": loop["python_npy"] / loop["native_npy"],
        "python_csv_over_native_npy": loop["python_csv"] / loop["native_npy"],
        "python_csv_over_npy": loop["python_csv"] / loop["python_npy"],
        "native_csv_over_npy": loop["native_csv"] / loop["native_npy"],
        "native_csv_over_norec": loop["native_csv"] / loop["native_norec"],
        "native_npy_over_norec": loop["native_npy"] / loop["native_norec"],
        "python_compiled_over_python_loop_csv": loop["python_csv"] / loop["python_csv_pyloop"],
        "python_compiled_over_python_loop_norec":
            loop["python_norec"] / loop["python_norec_pyloop"],
        "native_python_loop_over_compiled": loop["native_norec_pyloop"] / loop["native_norec"],
        "python_alternate_compiled_over_python": statistics.median(
            r["compiled_over_python"] for r in t["python_alternate"]),
        "libcosim_over_ours": loop["libcosim_peer"] / loop["ours_peer"],
        "libcosim_over_ours_jacobi": loop["libcosim_peer"] / loop["ours_peer_jacobi"],
        "ecos_peer_over_ours_jacobi": loop["ecos_peer"] / loop["ours_peer_jacobi"],
        "r_t_end": {"libcosim": t["libcosim_peer"][0]["r_t_end"],
                    "ours_jacobi": t["ours_peer_jacobi"][0]["r_t_end"]},
        "master_us_per_call": _med(ov, "master_us_per_call"),
        "fmu_us_per_call": _med(ov, "fmu_us_per_call"),
        "n_calls": ov[0]["n_calls"], "calls": ov[0]["calls"],
        "pythonfmu_us_per_call": statistics.median(_per_call(r) for r in t["floor_python"]),
        "native_us_per_call": statistics.median(_per_call(r) for r in t["floor_native"]),
        "floor_python": t["floor_python"][0], "floor_native": t["floor_native"][0],
        "checks": check,
    }
    for a in ("jac", "gs"):
        out[f"ours_over_floor_{a}"] = loop[f"ours_{a}"] / loop[f"floor_{a}"]
        out[f"ours_over_floor_{a}_npy"] = loop[f"ours_{a}_npy"] / loop[f"floor_{a}_npy"]
        out[f"csv_over_npy_{a}"] = loop[f"ours_{a}_csv"] / loop[f"ours_{a}_npy"]
    out["ecos_over_ours"] = loop["ecos"] / loop["ours_jac"]
    out["ecos_csv_over_ours_npy"] = loop["ecos_csv"] / loop["ours_jac_npy"]
    n_steps = round(t["ours_jac"][0]["stop_time"] / 0.0033333333333333335)
    out["us_per_step"] = {k: 1e6 * loop[k] / n_steps for k in
                          ("ours_jac", "floor_jac", "ecos", "ours_jac_npy", "floor_jac_npy",
                           "ecos_csv", "ours_jac_csv", "ours_gs", "floor_gs", "ours_gs_npy",
                           "floor_gs_npy", "ours_gs_csv")}
    out["master_over_pythonfmu_call"] = out["master_us_per_call"] / out["pythonfmu_us_per_call"]
    pe = t["overhead_peer"]
    out["peer"] = {"master_us_per_call": _med(pe, "master_us_per_call"),
                   "fmu_us_per_call": _med(pe, "fmu_us_per_call"), "n_calls": pe[0]["n_calls"],
                   "inside_fmus_s": _med(pe, "inside_fmus_s"), "loop_s": _med(pe, "loop"),
                   "loop_empty_s": _med(pe, "loop_empty")}
    # what any master pays on the 4 ms SSP: the time inside the FMUs (empty-FMU method)
    out["libcosim_over_inside_fmus"] = loop["libcosim_peer"] / out["peer"]["inside_fmus_s"]
    if profile is not None:
        out["profile"] = profile
    return out


def _rel(c: dict) -> str:
    return f"{c['max_rel_diff']:.1e} of a column's largest value ({c['rows']} rows)"


def table(s: dict) -> str:
    """Each ratio beside its target."""
    L, us = s["loop_s"], s["us_per_step"]
    rows = [
        ("native cell, Jacobi, no recording: ecos / ours", ">= 2.5",
         f"{s['ecos_over_ours']:.2f} ({us['ecos']:.2f} / {us['ours_jac']:.2f} us per step)",
         s["ecos_over_ours"] >= 2.5),
        ("native cell, Jacobi, no recording: ours / floor", "<= 1.3",
         f"{s['ours_over_floor_jac']:.2f} ({us['ours_jac']:.2f} / {us['floor_jac']:.2f} us)",
         s["ours_over_floor_jac"] <= 1.3),
        ("native cell, Jacobi, every output recorded: ecos (its CSV) / ours (npy)", ">= 2.5",
         f"{s['ecos_csv_over_ours_npy']:.2f} ({us['ecos_csv']:.2f} / {us['ours_jac_npy']:.2f} us)",
         s["ecos_csv_over_ours_npy"] >= 2.5),
        ("native cell, Jacobi, every output to npy: ours / floor", "<= 1.3",
         f"{s['ours_over_floor_jac_npy']:.2f} ({us['ours_jac_npy']:.2f} / "
         f"{us['floor_jac_npy']:.2f} us)", s["ours_over_floor_jac_npy"] <= 1.3),
        ("native cell, Gauss-Seidel: ours / floor, no recording; npy", "<= 1.3",
         f"{s['ours_over_floor_gs']:.2f} ({us['ours_gs']:.2f} / {us['floor_gs']:.2f} us); "
         f"{s['ours_over_floor_gs_npy']:.2f} ({us['ours_gs_npy']:.2f} / {us['floor_gs_npy']:.2f} us)",
         max(s["ours_over_floor_gs"], s["ours_over_floor_gs_npy"]) <= 1.3),
        ("CSV / npy recording, ours (Jacobi; Gauss-Seidel)", "<= 2",
         f"{s['csv_over_npy_jac']:.2f} ({us['ours_jac_csv']:.2f} us per step); "
         f"{s['csv_over_npy_gs']:.2f}; through run_one (paper scenario) "
         f"{s['native_csv_over_npy']:.2f}", max(s["csv_over_npy_jac"], s["csv_over_npy_gs"]) <= 2),
        ("Python cell: compiled loop / Python loop (CSV; no recording; one master, the loops "
         "alternating)", "<= 1",
         f"{s['python_compiled_over_python_loop_csv']:.2f} ({L['python_csv']:.2f} s / "
         f"{L['python_csv_pyloop']:.2f} s); {s['python_compiled_over_python_loop_norec']:.2f}; "
         f"{s['python_alternate_compiled_over_python']:.2f}",
         s["python_compiled_over_python_loop_csv"] <= 1),
        ("libcosimpy / ours, all-native 4 ms SSP (gauss-seidel; jacobi)", ">= 6",
         f"{s['libcosim_over_ours']:.2f}; {s['libcosim_over_ours_jacobi']:.2f} "
         f"({L['libcosim_peer']:.3f} s / {L['ours_peer']:.3f} s); ecos / ours (jacobi) "
         f"{s['ecos_peer_over_ours_jacobi']:.2f} ({L['ecos_peer']:.3f} s); libcosim / the "
         f"time inside the FMUs {s['libcosim_over_inside_fmus']:.1f}",
         min(s["libcosim_over_ours"], s["libcosim_over_ours_jacobi"]) >= 6),
        ("native cell, paper scenario, no recording: Python loop / compiled loop", "(measured)",
         f"{s['native_python_loop_over_compiled']:.1f} ({L['native_norec_pyloop']:.3f} s / "
         f"{L['native_norec']:.3f} s)", None),
        ("all-Python / all-native, paper scenario, recording to CSV (stepping loop)", "(measured)",
         f"{s['python_over_native_csv']:.1f} ({L['python_csv']:.2f} s / {L['native_csv']:.3f} s;"
         f" whole run {s['python_over_native_csv_run']:.1f}); npy "
         f"{s['python_over_native_npy']:.1f}; no recording {s['python_over_native_norec']:.1f}",
         None),
        ("master's own cost per FMI call, native FMUs (empty FMUs)", "(measured)",
         f"{s['master_us_per_call']:.2f} us ({s['n_calls']} calls, {s['fmu_us_per_call']:.2f} us "
         f"inside each); one pythonfmu call {s['pythonfmu_us_per_call']:.2f} us, one native "
         f"call {s['native_us_per_call']:.2f} us", None),
    ]
    c = s.get("checks")
    if c:
        rows.append(("results checked", "(measured)",
                     f"ours = floor bit for bit: Jacobi {c['ours_vs_floor_jacobi']['max_rel_diff'] == 0}, "
                     f"Gauss-Seidel {c['ours_vs_floor_gauss_seidel']['max_rel_diff'] == 0}; "
                     f"ecos against ours (Jacobi): native cell {_rel(c['ecos_vs_ours_jacobi'])}, "
                     f"over t <= 2 s {_rel(c['ecos_vs_ours_jacobi_first_2s'])}; 4 ms SSP "
                     f"{_rel(c['ecos_vs_ours_jacobi_peer'])}, r_t at the end "
                     f"{c['ecos_vs_ours_jacobi_peer']['r_t_end'][0]:.4f} m (ecos) and "
                     f"{c['ecos_vs_ours_jacobi_peer']['r_t_end'][1]:.4f} m (ours; libcosim "
                     f"{s['r_t_end']['libcosim']:.4f} m); compiled loop's CSV = "
                     f"Python loop's: Python cell {c['python_compiled_csv_equals_python_loop_csv']}"
                     f", native cell {c['native_compiled_csv_equals_python_loop_csv']}", None))
    out = []
    for fig, target, measured, met in rows:
        flag = "" if met is None else ("  met" if met else "  NOT met")
        out.append(f"{fig}\n    target {target}: {measured}{flag}")
    for fmt, p in s.get("profile", {}).items():
        tot = p["loop"]
        out.append(f"where the time goes (all-native, {fmt}, timers on every FMI call, "
                   "Python loop):")
        for k, v in p["phases"].items():
            out.append(f"    {k:<34s} {v['total_s']:.3f} s  {100 * v['total_s'] / tot:4.1f} %")
        fmi = {w: sum(f[w]["total_s"] for f in p["fmus"].values() if w in f)
               for w in ("getReal", "setReal", "doStep")}
        out.append("    inside the FMI calls: " + ", ".join(
            f"{w} {v:.3f} s" for w, v in fmi.items()))
    return "\n".join(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m bench.native", description=__doc__.split("\n\n")[0])
    ap.add_argument("--dist", type=Path, default=ROOT / "dist")
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--repeat", type=int, default=5,
                    help="in-process repetitions of the host comparison's loops (the fastest)")
    ap.add_argument("--cpu", type=int, default=0)
    ap.add_argument("--stop-time", type=float, default=None, help="default: the scenario's (12 s)")
    ap.add_argument("--quick", action="store_true", help="0.4 s simulated, 1 repetition")
    ap.add_argument("--skip", default="", help="comma list: checks, profile")
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "native_results.json")
    a = ap.parse_args(argv)
    from orchestration.scenario.scenario import load
    stop = 0.4 if a.quick else (a.stop_time or load(SCENARIO).stop_time)
    reps = 1 if a.quick else a.reps
    repeat = 1 if a.quick else a.repeat
    skip = set(filter(None, a.skip.split(",")))
    run = Runner(a.cpu)
    with tempfile.TemporaryDirectory(prefix="deburr_bench_native_") as tmpdir:
        tmp = Path(tmpdir)
        files = ssps(a.dist.resolve(), tmp)
        todo = tasks(files, stop, tmp, repeat)
        check = None if "checks" in skip else checks(run, files, stop, tmp)
        timings = {k: [] for k in todo}
        for rep in range(reps):
            print(f" repetition {rep + 1}/{reps}", file=sys.stderr)
            for k, task in todo.items():
                timings[k].append(run(task))
        a.out.parent.mkdir(parents=True, exist_ok=True)
        a.out.write_text(json.dumps({"runs": timings, "checks": check}, default=float) + "\n")
        profile = None if "profile" in skip else {
            fmt: run({"kind": "profile", "ssp": files["native"], "format": fmt,
                      "scenario": str(SCENARIO), "stop_time": stop,
                      "label": f"profile, all-native, {fmt}"}) for fmt in ("csv", "npy")}
    s = summarize(timings, profile, check)
    s.update(stop_time=stop, reps=reps, repeat=repeat, cpu=a.cpu, runs=timings)
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(s, indent=1, default=float) + "\n")
    print(table(s))
    print(f"\nwrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
