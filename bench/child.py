"""One measurement of the benchmark, run in a fresh process (``bench/run.py`` starts it,
pinned to one core): ``python -m bench.child '<json task>'``. Prints one JSON line.

Tasks (``kind``):

* ``cosim``: the scenario through ``orchestration.simulate.run.run_one`` (our master, the four
  FMUs, the results streamed to CSV): wall time of the whole run and of the stepping
  loop (``Master.run``), peak resident memory; optionally the recorded signals.
* ``profile``: the same run with timers around every FMI call (per FMU) and the master's
  phases (exchange, step, record), the controller's doStep times, and cProfile's top
  functions.
* ``inprocess``: the cell composed without FMI (``bench.inprocess``).
* ``reference``: the tight-tolerance reference solution (``bench.reference``).
* ``ours_ssp`` / ``libcosim``: an SSP file run by our master and by libcosim (no
  recording), wall time of setup and stepping.

The process ends with ``os._exit``: pythonfmu binaries and libcosim do not survive an
orderly interpreter teardown (README, pythonfmu workarounds).
"""
from __future__ import annotations

import json
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


def _peak_rss_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0   # KiB on Linux


def _scenario(a):
    from orchestration.scenario.scenario import load
    sc = load(Path(a["scenario"]))
    if a.get("stop_time"):
        sc.stop_time = float(a["stop_time"])
    if a.get("divisor"):
        sc.coupling_divisor = int(a["divisor"])
    for comp, vals in (a.get("set") or {}).items():
        sc.parameters.setdefault(comp, {}).update(vals)
    if a.get("loop"):
        sc.loop = a["loop"]
    return sc


def _time_master_run():
    """Wrap Master.run to time the stepping loop (this process only)."""
    from orchestration.master import master as M
    box = {}
    orig = M.Master.run

    def run(self, *args, **kw):
        t = time.perf_counter()
        try:
            return orig(self, *args, **kw)
        finally:
            box["loop"] = time.perf_counter() - t
            box["stepping"] = self.stepping
    M.Master.run = run
    return box


def task_cosim(a):
    from orchestration.simulate import run
    sc = _scenario(a)
    box = _time_master_run()
    with tempfile.TemporaryDirectory(prefix="deburr_bench_") as tmp:
        csv = Path(tmp) / ("run." + a.get("format", "csv"))      # the recorder by suffix
        t = time.perf_counter()
        rec, _, _ = run.run_one(sc, Path(a["ssp"]), csv, algorithm=a.get("algorithm"))
        wall = time.perf_counter() - t
        out = {"wall": wall, "loop": box["loop"], "stop_time": sc.stop_time,
               "stepping": box.get("stepping"),
               "rows": rec.rows, "csv_bytes": csv.stat().st_size,
               "peak_rss_mib": _peak_rss_mib()}
        if a.get("csv_copy"):
            import shutil
            shutil.copyfile(csv, a["csv_copy"])
        if a.get("signals"):
            import numpy as np
            res = rec.result()
            sig = {"time": res["time"], "lambda": res["Process.lambda"],
                   "r_t": res["Process.r_t"], "f_t": res["Process.f_t"],
                   "tau1": res["Controller.tau[1]"], "tau2": res["Controller.tau[2]"]}
            np.savez(a["signals"], **sig)
            # the paper scenario's figures of this run (README; tests/simulate/test_paper_scenario.py)
            from orchestration.analysis import figures as report
            P = sc.parameters
            s = report.summarize(res, P["Controller"]["lambda_d"], P["Trajectory"]["f_td"],
                                 P["Trajectory"]["b3"], **sc.summary)
            out["paper_figures"] = {
                "rms_lambda_error_rel": s["rms_lambda_error_rel"],
                "tool_left_edge": s["tool_left_edge"],
                "rms_f_t_error_rel": s["rms_f_t_error_rel"],
                "rms_r_t_error_m": s["rms_r_t_error"],
                "feed_error_rel": [x["feed_error_rel"] for x in s["sections"]]}
    return out


def task_profile(a):
    """Timers around each FMI call and each master phase of one co-simulation run."""
    import cProfile
    import io
    import math
    import pstats

    from orchestration.master import master as M
    from orchestration.master.recorder import recorder_for
    from orchestration.simulate import run
    from orchestration.ssp.ssd import read_ssp
    sc = _scenario(a)
    pc = time.perf_counter
    acc: dict = {}
    ctl_step: list[float] = []
    ctl_read: list[float] = []

    def timed(key, fn, store=None):
        def g(*args):
            t = pc()
            try:
                return fn(*args)
            finally:
                dt = pc() - t
                acc[key] = acc.get(key, 0.0) + dt
                acc[key + ("n",)] = acc.get(key + ("n",), 0) + 1
                if store is not None:
                    store.append(dt)
        return g

    with tempfile.TemporaryDirectory(prefix="deburr_bench_") as tmp:
        spec = read_ssp(Path(a["ssp"]), Path(tmp) / "ssp")
        run._apply_master_settings(spec, sc)
        m = M.Master(spec, overrides=sc.parameters, algorithm=a.get("algorithm"))
        try:
            m.initialize()
            for name, inst in m.instances.items():
                f = inst.fmu
                f.fmi2DoStep = timed((name, "doStep"), f.fmi2DoStep,
                                     ctl_step if name == "Controller" else None)
                f.fmi2GetReal = timed((name, "getReal"), f.fmi2GetReal,
                                      ctl_read if name == "Controller" else None)
                f.fmi2SetReal = timed((name, "setReal"), f.fmi2SetReal)
            m._transfer = timed(("master", "exchange"), m._transfer)
            m.sample = timed(("master", "record: read outputs"), m.sample)
            row_key = f"record: {a.get('format', 'csv').upper()} row"
            rec = recorder_for(Path(tmp) / ("run." + a.get("format", "csv")),
                               [f"{c}.{n}" for c, n, _ in m.columns])
            rec.sample = timed(("master", row_key), rec.sample)
            prof = cProfile.Profile() if a.get("cprofile") else None
            t = pc()
            if prof is not None:
                prof.enable()
            m.run(sc.stop_time, rec, output_every=max(1, m.N // spec.output_divisor))
            if prof is not None:
                prof.disable()
            loop = pc() - t
            rec.close()
        finally:
            m.close()
    n_steps = round(sc.stop_time / spec.macro_step) * m.N
    fmus, phases = {}, {}
    for key, v in acc.items():
        if len(key) == 3:
            continue
        comp, what = key
        n = acc[key + ("n",)]
        entry = {"total_s": v, "calls": n, "us_per_call": 1e6 * v / n}
        (phases if comp == "master" else fmus.setdefault(comp, {}))[what] = entry
    t_fmi_step = sum(fmus[c]["doStep"]["total_s"] for c in fmus if "doStep" in fmus[c])
    phases["step (doStep of the due FMUs)"] = {"total_s": t_fmi_step}
    accounted = sum(phases[k]["total_s"] for k in ("exchange", "record: read outputs",
                                                   row_key)) + t_fmi_step
    phases["loop bookkeeping (rest)"] = {"total_s": loop - accounted}

    def pct(values, q):
        s = sorted(values)
        if not s:
            return math.nan
        i = min(len(s) - 1, max(0, math.ceil(q / 100.0 * len(s)) - 1))
        return s[i]
    # the torque read at each sample is the first Controller getReal after its inputs were
    # set: the law is evaluated there (direct feedthrough); doStep then commits the state
    out = {"wall": loop, "loop": loop, "stop_time": sc.stop_time, "micro_steps": n_steps,
           "fmus": fmus, "phases": phases,
           "controller_doStep_us": {"p50": 1e6 * pct(ctl_step, 50),
                                    "p99": 1e6 * pct(ctl_step, 99),
                                    "max": 1e6 * max(ctl_step), "n": len(ctl_step)},
           "controller_read_us": {"p50": 1e6 * pct(ctl_read, 50),
                                  "p99": 1e6 * pct(ctl_read, 99),
                                  "max": 1e6 * max(ctl_read), "n": len(ctl_read)},
           "controller_sample_us": {
               # read of the torque at the sample plus doStep, per sample
               "p50": 1e6 * pct([r + s for r, s in zip(ctl_read, ctl_step)], 50),
               "p99": 1e6 * pct([r + s for r, s in zip(ctl_read, ctl_step)], 99)}}
    if a.get("cprofile"):
        s = io.StringIO()
        st = pstats.Stats(prof, stream=s)
        rows = []
        for (fn, line, name), (cc, nc, tt, ct, _) in sorted(
                st.stats.items(), key=lambda kv: -kv[1][2])[:a.get("cprofile_n", 15)]:
            rows.append({"function": f"{Path(fn).name}:{line}({name})", "calls": nc,
                         "tottime_s": tt, "cumtime_s": ct})
        out["cprofile_top"] = rows
    return out


def _columns(ssp: str) -> list[str]:
    """The co-simulation's recorded columns (``master.recorded_columns``)."""
    from orchestration.ssp.ssd import read_ssp
    from orchestration.ssp.wiring import load_models, recorded_columns
    with tempfile.TemporaryDirectory(prefix="deburr_bench_") as tmp:
        spec = read_ssp(Path(ssp), Path(tmp) / "ssp")
        return [f"{c}.{n}" for c, n, _ in recorded_columns(spec, load_models(spec))]


def task_inprocess(a):
    from bench import inprocess as ip
    sc = _scenario(a)
    t = time.perf_counter()
    cell = ip.cell_from_scenario(sc)        # the scenario's values, with a["set"] merged
    columns = _columns(a["ssp"]) if a.get("csv") else None
    with tempfile.TemporaryDirectory(prefix="deburr_bench_") as tmp:
        csv = (a.get("csv_copy") or str(Path(tmp) / "inprocess.csv")) if columns else None
        t1 = time.perf_counter()
        res = ip.simulate(cell, sc.stop_time, record=bool(a.get("signals")), csv=csv,
                          columns=columns)
        t2 = time.perf_counter()
    if a.get("signals"):
        import numpy as np
        np.savez(a["signals"], **res)
    return {"wall": t2 - t, "loop": t2 - t1, "stop_time": sc.stop_time}


def task_reference(a):
    import numpy as np

    from bench import inprocess as ip
    from bench import reference as rf
    sc = _scenario(a)
    cell = ip.cell_from_scenario(sc)
    t = time.perf_counter()
    res = rf.simulate(cell, sc.stop_time, rtol=a.get("rtol", 1e-10), atol=a.get("atol", 1e-12))
    wall = time.perf_counter() - t
    n_rhs = res.pop("n_rhs")
    np.savez(a["signals"], **res)
    return {"wall": wall, "n_rhs": n_rhs, "stop_time": sc.stop_time}


def task_ours_ssp(a):
    """Our master on an SSP file as it is (its own step sizes), no recording. With
    ``fmu_time``: timers around every FMI call of the stepping loop, and their sum (the
    time inside the FMUs, which any master pays)."""
    from orchestration.master import master as M
    from orchestration.ssp.ssd import read_ssp
    inside = [0.0]

    def timed(fn):
        pc = time.perf_counter

        def g(*args):
            t0 = pc()
            try:
                return fn(*args)
            finally:
                inside[0] += pc() - t0
        return g
    with tempfile.TemporaryDirectory(prefix="deburr_bench_") as tmp:
        t = time.perf_counter()
        spec = read_ssp(Path(a["ssp"]), Path(tmp) / "ssp")
        m = M.Master(spec, algorithm=a.get("algorithm"), loop=a.get("loop", "auto"))
        try:
            m.initialize()
            if a.get("fmu_time"):
                for inst in m.instances.values():
                    f = inst.fmu
                    for name in ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep"):
                        setattr(f, name, timed(getattr(f, name)))
            t1 = time.perf_counter()
            m.run(float(a["stop_time"]))
            t2 = time.perf_counter()
            probe = m.get_parameter("Process", "r_t")
        finally:
            m.close()
    out = {"wall": t2 - t, "loop": t2 - t1, "stop_time": a["stop_time"], "r_t_end": probe,
           "stepping": m.stepping}
    if a.get("fmu_time"):
        out["inside_fmus_s"] = inside[0]
    return out


def task_libcosim(a):
    """libcosim's fixed-step algorithm on the same SSP, no observer, no recording."""
    import zipfile

    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    log_output_level(CosimLogLevel.ERROR)
    base = float(a["base_step"])
    ns = round(base * 1e9)
    n = round(float(a["stop_time"]) / base)
    tmp = tempfile.mkdtemp(prefix="deburr_bench_cosim_")
    t = time.perf_counter()
    with zipfile.ZipFile(a["ssp"]) as z:
        z.extractall(tmp)
    ex = CosimExecution.from_ssp_file(tmp, step_size=ns)
    t1 = time.perf_counter()
    for _ in range(n):
        ex.step()
    t2 = time.perf_counter()
    obs = CosimObserver.create_last_value()       # after the loop: it costs nothing there
    ex.add_observer(obs)
    from orchestration.ssp.wiring import read_model

    # the Process role's FMU (Process.fmu or its C twin ProcessNative.fmu)
    info = read_model(min((Path(tmp) / "resources").glob("Process*.fmu")))
    probe = obs.last_real_values(ex.slave_index_from_instance_name("Process"),
                                 [info.vars["r_t"].vr])[0]
    return {"wall": t2 - t, "loop": t2 - t1, "stop_time": a["stop_time"], "r_t_end": probe}


def task_fmi_floor(a):
    """What one FMI call into our FMUs costs with no model work in it: after a short run,
    fmi2GetReal of every output (already computed: a list slice in the slave) and
    fmi2SetReal of every input (the values they hold), through the ctypes functions as the
    stepping loop calls them, and fmi2DoStep of the Process (steps of 1 us: its model
    work is one multiply-add); best of 7 x 3000 calls each. Times per call, in us; the
    sum per controller sample (4 reads, 4 sets, 4 doSteps) is the least the stepping loop
    pays for FMI whatever the models and the master do."""
    import ctypes
    import timeit

    from orchestration.master import master as M
    from orchestration.simulate import run
    from orchestration.ssp.ssd import read_ssp
    sc = _scenario(a)
    sc.stop_time = 0.1
    out = {}
    with tempfile.TemporaryDirectory(prefix="deburr_bench_") as tmp:
        spec = read_ssp(Path(a["ssp"]), Path(tmp) / "ssp")
        run._apply_master_settings(spec, sc)
        m = M.Master(spec, overrides=sc.parameters)
        try:
            m.initialize()
            m.run(sc.stop_time)

            def best(fn, n=3000):
                return 1e6 * min(timeit.repeat(fn, number=n, repeat=7)) / n
            for name, inst in m.instances.items():
                fmu, c = inst.fmu, inst.fmu.component
                real = [v for v in m.models[name].vars.values() if v.type == "Real"]
                outs = [v.vr for v in real if v.causality == "output"]
                ins = [v.vr for v in real if v.causality == "input"]
                get, put = fmu._functions["fmi2GetReal"], fmu._functions["fmi2SetReal"]
                vo, bo = (ctypes.c_uint * len(outs))(*outs), (ctypes.c_double * len(outs))()
                vi, bi = (ctypes.c_uint * len(ins))(*ins), (ctypes.c_double * len(ins))()
                get(c, vi, len(ins), bi)
                get(c, vo, len(outs), bo)        # evaluates what is due, once
                out[name] = {"outputs": len(outs), "getReal_us": best(lambda: get(c, vo, len(outs), bo)),
                             "inputs": len(ins), "setReal_us": best(lambda: put(c, vi, len(ins), bi))}
                get(c, vo, len(outs), bo)
            # consecutive steps of 1 us of the Process (time invariant; its model work is
            # one multiply-add on the removed volume, the inputs held)
            pr = m.instances["Process"].fmu
            step, clock = pr._functions["fmi2DoStep"], [m.t]

            def one():
                step(pr.component, clock[0], 1e-6, 1)
                clock[0] += 1e-6
            out["Process"]["doStep_us"] = best(one)
        finally:
            m.close()
    out["per_sample_us"] = sum(v["getReal_us"] + v["setReal_us"] for k, v in out.items()
                               if isinstance(v, dict)) + 4 * out["Process"]["doStep_us"]
    return out


#: the three calls of the stepping loop, each returning fmi2OK at once (bench ``overhead``)
_EMPTY_C = """
int fmi2GetReal(void *c, const unsigned *vr, unsigned long n, double *v) { return 0; }
int fmi2SetReal(void *c, const unsigned *vr, unsigned long n, const double *v) { return 0; }
int fmi2DoStep(void *c, double t, double h, int no_set) { return 0; }
"""


def _empty_calls(tmp: Path, fmu):
    """fmi2GetReal / fmi2SetReal / fmi2DoStep of a C library that does nothing, as ctypes
    functions typed as fmpy types ``fmu``'s."""
    import ctypes
    import subprocess

    from orchestration.build.native import find_c_compiler
    (tmp / "empty.c").write_text(_EMPTY_C)
    subprocess.run(find_c_compiler() + ["-O2", "-shared", "-fPIC", "-o", str(tmp / "empty.so"),
                                        str(tmp / "empty.c")], check=True)
    lib = ctypes.CDLL(str(tmp / "empty.so"))
    out = {}
    for name in ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep"):
        fn = getattr(lib, name)
        fn.argtypes = fmu._functions[name].argtypes
        fn.restype = ctypes.c_int
        out[name] = fn
    return out


def task_overhead(a):
    """Our master's own cost per FMI call on an SSP (no recording): the stepping loop as it
    is, and the same loop with every FMI call of it going to a C function that returns at
    once (an empty FMU: the master does all its work, the FMUs none; what the FMUs
    computed at initialization stays in the buffers). The empty loop's time per call is
    the master's own cost, the call itself included; the difference of the two loops is
    the time inside the FMUs. The calls are counted in a third run."""
    from orchestration.master import master as M
    from orchestration.ssp.ssd import read_ssp
    pc = time.perf_counter
    counts: dict = {}

    def counting(what, fn):
        def g(*args):
            counts[what] = counts.get(what, 0) + 1
            return fn(*args)
        return g

    def counted(calls):
        def wrapped():             # an FMI 2.0 instance's batched calls (Calls2), counted
            c = calls()
            c._get = counting("fmi2GetReal", c._get)
            c._set = counting("fmi2SetReal", c._set)
            c._step = counting("fmi2DoStep", c._step)
            return c
        return wrapped
    loops: dict = {"plain": [], "empty": []}
    with tempfile.TemporaryDirectory(prefix="deburr_bench_") as tmp:
        empty: dict = {}
        for k, mode in enumerate(("plain", "empty", "plain", "empty", "count")):
            spec = read_ssp(Path(a["ssp"]), Path(tmp) / f"{mode}{k}")
            m = M.Master(spec)
            try:
                m.initialize()
                for inst in m.instances.values():
                    if mode == "empty":     # the empty FMU, where fmpy calls the FMU's
                        empty = empty or _empty_calls(Path(tmp), inst.fmu)
                        inst.fmu._functions.update(empty)
                    elif mode == "count":
                        inst.calls = counted(inst.calls)
                m._plans = None     # the plans made at initialization, made again with these
                t1 = pc()
                m.run(float(a["stop_time"]))
                if mode in loops:
                    loops[mode].append(pc() - t1)
            finally:
                m.close()
    n = sum(counts.values())
    plain, emp = min(loops["plain"]), min(loops["empty"])
    return {"wall": plain, "loop": plain, "loop_empty": emp, "stop_time": a["stop_time"],
            "calls": counts, "n_calls": n, "inside_fmus_s": plain - emp,
            "master_us_per_call": 1e6 * emp / n, "fmu_us_per_call": 1e6 * (plain - emp) / n}

def _loops(name):
    def task(a):
        from bench import loops
        return getattr(loops, name)(a)
    return task


TASKS = {"cosim": task_cosim, "profile": task_profile, "inprocess": task_inprocess,
         "reference": task_reference, "ours_ssp": task_ours_ssp, "libcosim": task_libcosim,
         "fmi_floor": task_fmi_floor, "overhead": task_overhead,
         "loop": _loops("task_loop"), "floor": _loops("task_floor"), "ecos": _loops("task_ecos"),
         "alternate": _loops("task_alternate")}


def main() -> None:
    a = json.loads(sys.argv[1])
    try:
        out = TASKS[a["kind"]](a)
        out["ok"] = True
    except BaseException as exc:  # noqa: BLE001 - reported to the parent
        import traceback
        out = {"ok": False, "error": f"{type(exc).__name__}: {exc}",
               "traceback": traceback.format_exc()[-3000:]}
    out["peak_rss_mib"] = out.get("peak_rss_mib", _peak_rss_mib())
    sys.stdout.write("BENCH-RESULT " + json.dumps(out) + "\n")
    sys.stdout.flush()
    os._exit(0)


if __name__ == "__main__":
    main()
