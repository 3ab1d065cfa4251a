"""The all-native cell: the four C twins (PlantNative, ProcessNative, TrajectoryNative,
ControllerNative) against the four Python FMUs, side by side in one run.

    python -m bench.native [--dist dist] [--reps 5] [--cpu 0] [--stop-time 12] [--quick]

Needs the FMUs built (``deburr build``: ``dist/fmus/*.fmu``). Writes the SSP files it runs
into a temporary folder, from those FMUs: the paper scenario with the Python FMUs and with
the native ones, and the native cell at T = 4 ms, coupling 0.4 ms (whole nanoseconds, for
libcosim). Every timed run is a fresh process (``bench/child.py``) pinned to one core
(``--cpu``, default 0), the repetitions of all compared runs interleaved, medians reported.

1. The paper scenario through ``orchestration.simulate.run.run_one`` (our master, results streamed
   to CSV, and to ``.npy``), all-native against all-Python; and the same pair without
   recording.
2. libcosimpy / ours on the native 4 ms SSP, no recording in either.
3. Our master's own cost per FMI call with the native FMUs (``overhead`` in
   ``bench/child.py``: the stepping loop with every FMI call going to an empty C function,
   per call; the loop as it is less that one is the time inside the FMUs), on the paper
   scenario and on the 4 ms SSP, beside the cost of one call into a pythonfmu FMU and into
   a native one with no model work in it (``fmi_floor``).
4. Where the time goes in the native run (timers around the FMI calls and the master's
   phases, ``profile``).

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


def tasks(files: dict[str, str], stop: float, tmp: Path) -> dict[str, dict]:
    """The timed runs, by key."""
    sc = {"scenario": str(SCENARIO), "stop_time": stop}
    return {
        "python_csv": dict(sc, kind="cosim", ssp=files["python"], label="all-Python, CSV"),
        "native_csv": dict(sc, kind="cosim", ssp=files["native"], label="all-native, CSV"),
        "native_npy": dict(sc, kind="cosim", ssp=files["native"], format="npy",
                           label="all-native, npy"),
        "python_npy": dict(sc, kind="cosim", ssp=files["python"], format="npy",
                           label="all-Python, npy"),
        "python_norec": {"kind": "ours_ssp", "ssp": files["python"], "stop_time": stop,
                         "label": "all-Python, no recording"},
        "native_norec": {"kind": "ours_ssp", "ssp": files["native"], "stop_time": stop,
                         "label": "all-native, no recording"},
        "ours_peer": {"kind": "ours_ssp", "ssp": files["peer"], "stop_time": stop,
                      "label": "ours, native 4 ms SSP"},
        "ours_peer_jacobi": {"kind": "ours_ssp", "ssp": files["peer"], "stop_time": stop,
                             "algorithm": "jacobi", "label": "ours (jacobi), native 4 ms"},
        "libcosim_peer": {"kind": "libcosim", "ssp": files["peer"], "stop_time": stop,
                          "base_step": PEER_T / PEER_DIV, "label": "libcosim, native 4 ms"},
        "overhead": {"kind": "overhead", "ssp": files["native"], "stop_time": stop,
                     "label": "master cost per FMI call"},
        "overhead_peer": {"kind": "overhead", "ssp": files["peer"], "stop_time": stop,
                          "label": "master cost per call, 4 ms SSP"},
        "floor_python": dict(sc, kind="fmi_floor", ssp=files["python"],
                             label="one FMI call, pythonfmu"),
        "floor_native": dict(sc, kind="fmi_floor", ssp=files["native"],
                             label="one FMI call, native"),
    }


def _med(runs, key):
    return statistics.median(r[key] for r in runs)


def _per_call(floor: dict) -> float:
    """The mean cost of one call of a controller sample (4 getReal, 4 setReal, 4 doStep)."""
    return floor["per_sample_us"] / 12.0


def summarize(t: dict[str, list[dict]], profile: dict | None, same_csv: bool | None) -> dict:
    """The ratios from the runs' medians."""
    loop = {k: _med(v, "loop") for k, v in t.items() if v and "loop" in v[0]}
    wall = {k: _med(v, "wall") for k, v in t.items() if v and "wall" in v[0]}
    ov = t["overhead"]
    out = {
        "loop_s": loop, "wall_s": wall,
        "python_over_native_csv": loop["python_csv"] / loop["native_csv"],
        "python_over_native_csv_run": wall["python_csv"] / wall["native_csv"],
        "python_over_native_norec": loop["python_norec"] / loop["native_norec"],
        "python_over_native_npy": loop["python_npy"] / loop["native_npy"],
        "python_csv_over_native_npy": loop["python_csv"] / loop["native_npy"],
        "python_csv_over_npy": loop["python_csv"] / loop["python_npy"],
        "native_csv_over_npy": loop["native_csv"] / loop["native_npy"],
        "native_csv_over_norec": loop["native_csv"] / loop["native_norec"],
        "native_npy_over_norec": loop["native_npy"] / loop["native_norec"],
        "libcosim_over_ours": loop["libcosim_peer"] / loop["ours_peer"],
        "libcosim_over_ours_jacobi": loop["libcosim_peer"] / loop["ours_peer_jacobi"],
        "r_t_end": {"libcosim": t["libcosim_peer"][0]["r_t_end"],
                    "ours_jacobi": t["ours_peer_jacobi"][0]["r_t_end"]},
        "master_us_per_call": _med(ov, "master_us_per_call"),
        "fmu_us_per_call": _med(ov, "fmu_us_per_call"),
        "n_calls": ov[0]["n_calls"], "calls": ov[0]["calls"],
        "pythonfmu_us_per_call": statistics.median(_per_call(r) for r in t["floor_python"]),
        "native_us_per_call": statistics.median(_per_call(r) for r in t["floor_native"]),
        "floor_python": t["floor_python"][0], "floor_native": t["floor_native"][0],
        "all_native_csv_equals_python_csv": same_csv,
    }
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


def table(s: dict) -> str:
    """Each ratio beside its target."""
    L = s["loop_s"]
    rows = [
        ("all-Python / all-native, paper scenario, recording to CSV (stepping loop)", ">= 8",
         f"{s['python_over_native_csv']:.1f} ({L['python_csv']:.2f} s / {L['native_csv']:.3f} s;"
         f" whole run {s['python_over_native_csv_run']:.1f})", s["python_over_native_csv"] >= 8),
        ("all-Python / all-native, both recording to npy", "(measured)",
         f"{s['python_over_native_npy']:.1f} ({L['python_npy']:.2f} s / {L['native_npy']:.3f} s);"
         f" all-Python CSV / all-native npy {s['python_csv_over_native_npy']:.1f}", None),
        ("all-Python / all-native, no recording", "(measured)",
         f"{s['python_over_native_norec']:.1f} ({L['python_norec']:.2f} s / "
         f"{L['native_norec']:.3f} s)", None),
        ("libcosimpy / ours, all-native 4 ms SSP (gauss-seidel; jacobi)", ">= 3",
         f"{s['libcosim_over_ours']:.2f}; {s['libcosim_over_ours_jacobi']:.2f} "
         f"({L['libcosim_peer']:.3f} s / {L['ours_peer']:.3f} s); of ours, "
         f"{s['peer']['master_us_per_call']:.2f} us per call the master's, "
         f"{s['peer']['fmu_us_per_call']:.2f} us inside the FMUs ({s['peer']['n_calls']} calls;"
         f" libcosim / the time inside the FMUs {s['libcosim_over_inside_fmus']:.1f})",
         s["libcosim_over_ours"] >= 3),
        ("master's own cost per FMI call, native FMUs", "<= 1.5 us at ~2 us per pythonfmu call",
         f"{s['master_us_per_call']:.2f} us ({s['n_calls']} calls, {s['fmu_us_per_call']:.2f} us "
         f"inside each); one pythonfmu call {s['pythonfmu_us_per_call']:.2f} us, one native "
         f"call {s['native_us_per_call']:.2f} us: ratio {s['master_over_pythonfmu_call']:.2f}",
         s["master_us_per_call"] <= 1.5 * s["pythonfmu_us_per_call"] / 2.0),
        ("CSV / npy (stepping loop), all-native; all-Python", "(measured)",
         f"{s['native_csv_over_npy']:.2f}; {s['python_csv_over_npy']:.2f} (all-native: CSV / no "
         f"recording {s['native_csv_over_norec']:.2f}, npy / no recording "
         f"{s['native_npy_over_norec']:.2f})", None),
    ]
    out = []
    for fig, target, measured, met in rows:
        flag = "" if met is None else ("  met" if met else "  NOT met")
        out.append(f"{fig}\n    target {target}: {measured}{flag}")
    for fmt, p in s.get("profile", {}).items():
        tot = p["loop"]
        out.append(f"where the time goes (all-native, {fmt}, timers on every FMI call):")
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
    ap.add_argument("--cpu", type=int, default=0)
    ap.add_argument("--stop-time", type=float, default=None, help="default: the scenario's (12 s)")
    ap.add_argument("--quick", action="store_true", help="0.4 s simulated, 1 repetition")
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "native_results.json")
    a = ap.parse_args(argv)
    from orchestration.scenario.scenario import load
    stop = 0.4 if a.quick else (a.stop_time or load(SCENARIO).stop_time)
    reps = 1 if a.quick else a.reps
    run = Runner(a.cpu)
    with tempfile.TemporaryDirectory(prefix="deburr_bench_native_") as tmpdir:
        tmp = Path(tmpdir)
        files = ssps(a.dist.resolve(), tmp)
        todo = tasks(files, stop, tmp)
        # the two cells' results files, compared byte for byte (information)
        for k in ("python", "native"):
            run(dict(todo[f"{k}_csv"], csv_copy=str(tmp / f"{k}.csv"), label=f"{k} (CSV copy)"))
        same = (tmp / "python.csv").read_bytes() == (tmp / "native.csv").read_bytes()
        timings = {k: [] for k in todo}
        for rep in range(reps):
            print(f" repetition {rep + 1}/{reps}", file=sys.stderr)
            for k, task in todo.items():
                timings[k].append(run(task))
        a.out.parent.mkdir(parents=True, exist_ok=True)
        a.out.write_text(json.dumps({"runs": timings}, default=float) + "\n")   # kept if what follows fails
        profile = {fmt: run({"kind": "profile", "ssp": files["native"], "format": fmt,
                             "scenario": str(SCENARIO), "stop_time": stop,
                             "label": f"profile, all-native, {fmt}"}) for fmt in ("csv", "npy")}
    s = summarize(timings, profile, same)
    s.update(stop_time=stop, reps=reps, cpu=a.cpu, runs=timings)
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(s, indent=1, default=float) + "\n")
    print(table(s))
    print(f"\nwrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
