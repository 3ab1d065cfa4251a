"""The stepping loops of the benchmark's host comparison (tasks of ``bench/child.py``, each
in a fresh process pinned to one core):

* ``loop``: our master on an SSP as it is, in the compiled loop (``loop = "auto"``) or the
  Python one (``"python"``), every output recorded to ``.npy`` or CSV or nothing; the wall
  time of ``Master.run`` and the recorder's flush (every row handed to the operating
  system; the fsync at its closing is left out, as the floor makes none);
* ``floor``: the FMI calls of the same plans and nothing else (``bench/floor.c``, the same
  FMUs instantiated and initialized by our master), rows copied into memory and saved as
  one ``.npy`` at the end: the floor of any master on this system;
* ``ecos``: ecos (``ecospy``) on the same SSP at its base step, ``step(n)`` in C++,
  optionally with its CSV writer on every output; the wall time of stepping.

Each may save its rows (``rows``: a ``.npy`` of every output, for the check of the results
against each other, :func:`compare`); ``loop`` and ``floor`` run ``repeat`` times in the
process, each time on a fresh master, and report the fastest.
"""
from __future__ import annotations

import ctypes
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def _master(a, tmp: Path, loop: str = "auto"):
    from orchestration.master.master import Master
    from orchestration.ssp.ssd import read_ssp
    spec = read_ssp(Path(a["ssp"]), tmp / "ssp")
    m = Master(spec, algorithm=a.get("algorithm"), loop=loop)
    m.initialize()
    return spec, m


def _repeat(a, once) -> dict:
    """``once()`` ``repeat`` times in this process (default 1), each on a fresh master: the
    fastest loop (the least disturbed by the machine's other work), and all of them."""
    runs = [once() for _ in range(int(a.get("repeat", 1)))]
    best = min(runs, key=lambda r: r["loop"])
    return dict(best, loops=[r["loop"] for r in runs])


def task_loop(a):
    return _repeat(a, lambda: _loop_once(a))


def _loop_once(a):
    from orchestration.master.recorder import recorder_for
    fmt = a.get("record")                          # None, "npy", "csv"
    with tempfile.TemporaryDirectory(prefix="deburr_bench_") as tmpdir:
        tmp = Path(tmpdir)
        spec, m = _master(a, tmp, a.get("loop", "auto"))
        try:
            columns = [f"{c}.{n}" for c, n, _ in m.columns]
            path = tmp / f"rows.{fmt}"
            rec = recorder_for(path, columns) if fmt else None
            every = max(1, m.N // spec.output_divisor)
            t = time.perf_counter()
            m.run(float(a["stop_time"]), rec, output_every=every)
            if rec is not None:
                rec.flush(sync=False)      # every row to the operating system (not the disk)
            loop = time.perf_counter() - t
            if rec is not None:
                rec.close()
            out = {"wall": loop, "loop": loop, "stepping": m.stepping,
                   "stop_time": a["stop_time"], "r_t_end": m.get_parameter("Process", "r_t")}
            if a.get("rows"):
                if fmt is None:
                    raise ValueError("rows: record something")
                np.save(a["rows"], rec.result())
        finally:
            m.close()
    return out


def _floor_library(tmp: Path):
    from orchestration.build.native import NATIVE_CFLAGS, find_c_compiler
    so = tmp / "floor.so"
    subprocess.run(find_c_compiler() + [*NATIVE_CFLAGS, "-I", str(ROOT / "orchestration" / "master"),
                                        str(ROOT / "bench" / "floor.c"), "-o", str(so)],
                   check=True)
    lib = ctypes.CDLL(str(so))
    lib.floor_run.restype = ctypes.c_int64
    lib.floor_run.argtypes = [ctypes.c_void_p, ctypes.c_int64, ctypes.c_int64, ctypes.c_int64,
                              ctypes.c_int32, ctypes.c_void_p]
    return lib


def task_floor(a):
    with tempfile.TemporaryDirectory(prefix="deburr_bench_floor_") as tmpdir:
        floor = _floor_library(Path(tmpdir))
        return _repeat(a, lambda: _floor_once(a, floor))


def _floor_once(a, floor):
    from orchestration.master import compiled
    record = bool(a.get("record"))
    with tempfile.TemporaryDirectory(prefix="deburr_bench_") as tmpdir:
        tmp = Path(tmpdir)
        spec, m = _master(a, tmp)
        try:
            m._make_plans()
            prog = compiled.Program(compiled.library()[0], m)
            n_total = round(float(a["stop_time"]) / m.h_micro)
            every = max(1, m.N // spec.output_divisor)
            rows = np.empty((n_total // every + 1, 1 + prog.n_columns)) if record else None
            names = ["time"] + [f"{c}.{n}" for c, n, _ in m.columns]
            t = time.perf_counter()
            n = floor.floor_run(prog.ref, 0, n_total, every, record,
                                rows.ctypes.data if record else None)
            if record:
                np.save(tmp / "rows.npy", rows[:n].view([(c, "<f8") for c in names]).ravel())
            loop = time.perf_counter() - t
            if a.get("rows"):
                np.save(a["rows"], rows[:n].view([(c, "<f8") for c in names]).ravel())
        finally:
            m.close()
    return {"wall": loop, "loop": loop, "stop_time": a["stop_time"]}


def task_ecos(a):
    """ecos on the SSP: ``EcosSimulation`` at ``base_step``, its parameter set applied,
    ``step(n)`` timed; ``record``: its CSV writer on every Real output."""
    from ecospy import EcosSimulation

    from orchestration.hosts import ecos
    from orchestration.ssp.ssd import PARAMETER_SET
    h = float(a["base_step"])
    n = round(float(a["stop_time"]) / h)
    with tempfile.TemporaryDirectory(prefix="deburr_bench_ecos_") as tmp:
        t0 = time.perf_counter()
        sim = EcosSimulation(ssp_path=str(a["ssp"]), step_size=h)
        if a.get("record"):
            sim.add_csv_writer(str(Path(tmp) / "ecos.csv"),
                               identifiers=[f"{c}::{v}" for c, v in ecos._outputs(a["ssp"])])
        if not sim.init(parameter_set=PARAMETER_SET):
            raise RuntimeError("ecos init failed")
        t1 = time.perf_counter()
        sim.step(n)
        t2 = time.perf_counter()
        out = {"wall": t2 - t0, "loop": t2 - t1, "stop_time": a["stop_time"],
               "time_end": sim.get_time()}
        sim.terminate()
    return out


def compare(a_path: str, b_path: str, t_max: float | None = None) -> dict:
    """The largest difference of two runs' rows, per column relative to its largest
    magnitude, over the columns both have (the rows at the same times; up to ``t_max``),
    and each run's last r_t."""
    a, b = np.load(a_path), np.load(b_path)
    n = min(len(a), len(b))
    a, b = a[:n], b[:n]
    ends = {"r_t_end": [float(a["Process.r_t"][-1]), float(b["Process.r_t"][-1])]}
    if t_max is not None:
        keep = a["time"] <= t_max + 1e-9
        a, b = a[keep], b[keep]
        n = len(a)
    worst, where = 0.0, None
    time_diff = float(np.max(np.abs(a["time"] - b["time"])))
    for c in a.dtype.names:
        if c == "time" or c not in b.dtype.names:
            continue
        scale = max(float(np.max(np.abs(a[c]))), 1e-300)
        d = float(np.max(np.abs(a[c] - b[c]))) / scale
        if d > worst:
            worst, where = d, c
    return {"rows": n, "max_rel_diff": worst, "column": where, "max_time_diff": time_diff,
            "columns": len([c for c in a.dtype.names if c in b.dtype.names]) - 1, **ends}


def task_alternate(a):
    """One master on the SSP, its run cut into ``segments`` equal parts stepped alternately
    in the compiled loop and in the Python one (the same FMU instances, their state going on
    from each other), every output recorded to CSV: each loop's times per part."""
    from orchestration.master.recorder import CsvRecorder
    n = int(a.get("segments", 12))
    out = {"compiled": [], "python": []}
    with tempfile.TemporaryDirectory(prefix="deburr_bench_") as tmpdir:
        tmp = Path(tmpdir)
        spec, m = _master(a, tmp)
        try:
            rec = CsvRecorder(tmp / "rows.csv", [f"{c}.{n}" for c, n, _ in m.columns])
            every = max(1, m.N // spec.output_divisor)
            seg = float(a["stop_time"]) / n
            for k in range(n):
                m.loop = "auto" if k % 2 == 0 else "python"
                t = time.perf_counter()
                m.run(m.time_at(round((k + 1) * seg / m.h_micro)), rec, output_every=every)
                out["compiled" if m.stepping == "compiled" else "python"].append(
                    time.perf_counter() - t)
                rec.skip = 1          # the row at the end of a part comes again
            rec.close()
        finally:
            m.close()
    med = {k: float(np.median(v)) for k, v in out.items()}
    return {"wall": sum(map(sum, out.values())), "loop": med["compiled"], "parts": out,
            "median": med, "compiled_over_python": med["compiled"] / med["python"],
            "stop_time": a["stop_time"]}
