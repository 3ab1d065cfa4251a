"""Run one of our SSP files in libcosim (the Open Simulation Platform's master, through
libcosimpy) and record the same columns as our master, for the interoperability check.

libcosim counts time in integer nanoseconds: use step sizes it represents exactly (for
example T = 4 ms with a coupling divisor of 10) when the two masters are compared bit for
bit; the sampled FMUs also take its rounded steps (3333333 ns for T = 1/300 s).
libcosim's fixed-step algorithm steps the due components, then passes their outputs on;
it is a Jacobi scheme, so compare it with our master's ``jacobi`` mode.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from ..ssp.archive import safe_extract
from ..ssp.ssd import read_ssd
from ..ssp.wiring import read_model


class LibcosimStepError(RuntimeError):
    """libcosim's ``step()`` returned false: a component did not complete its step."""


def run_libcosim(ssp_path, stop_time: float, base_step: float, columns: list[tuple[str, str]],
                 record_every: int = 1, timeout: float = 900.0,
                 force: tuple[tuple[str, str, float], ...] = ()):
    """Simulate ``ssp_path`` to ``stop_time`` with libcosim's fixed-step algorithm at
    ``base_step`` (s); return a structured array with ``time`` and ``Comp.var`` columns,
    one row every ``record_every`` base steps (starting after the first step).
    ``force``: (component, variable, value) held on Real variables by a libcosim override
    manipulator from the first step on (an input forced in, e.g. a non-finite one, which
    libcosim's SSP parameter bindings cannot carry). A step that fails (an FMU returns an
    error status) raises :class:`LibcosimStepError` with libcosim's log.

    libcosim runs in a child process: when it destroys an execution it unloads the FMU
    binaries, and unloading a pythonfmu binary from a live interpreter crashes that
    interpreter later (README, pythonfmu workarounds). The child writes its rows before
    it exits; its exit status is not trusted for more than that."""
    with tempfile.TemporaryDirectory(prefix="deburr_cosim_run_") as tmp:
        out = Path(tmp) / "rows.npy"
        args = json.dumps({"ssp": str(ssp_path), "stop": stop_time, "step": base_step,
                           "columns": columns, "every": record_every, "out": str(out),
                           "force": [list(f) for f in force]})
        p = subprocess.run([sys.executable, "-m", "orchestration.hosts.libcosim", args],
                           capture_output=True, text=True, timeout=timeout,
                           cwd=str(Path(__file__).resolve().parents[2]))
        if not out.exists():
            cls = LibcosimStepError if "LibcosimStepError" in p.stderr else RuntimeError
            log = "\n".join(x for x in (p.stdout.strip(), p.stderr.strip()) if x)
            raise cls(f"libcosim run failed (exit {p.returncode}): {log[-3000:]}")
        return np.load(out)


def _run_here(ssp_path, stop_time: float, base_step: float, columns, record_every: int = 1,
              force=()):
    """The libcosim run itself (in the current process; see run_libcosim)."""
    # libcosimpy is an optional test dependency, loaded in the child process only
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    log_output_level(CosimLogLevel.ERROR)    # the FMUs' error messages reach stderr

    ns = round(base_step * 1e9)
    if abs(ns - base_step * 1e9) > 1e-6:
        raise ValueError(f"base step {base_step!r} s is not a whole number of nanoseconds")
    n_steps = round(stop_time / base_step)
    with tempfile.TemporaryDirectory(prefix="deburr_cosim_") as tmp:
        safe_extract(Path(ssp_path), Path(tmp), "SSP")
        execution = CosimExecution.from_ssp_file(str(Path(tmp)), step_size=ns)
        observer = CosimObserver.create_last_value()
        execution.add_observer(observer)
        # each component's FMU by its source in the SSP (e.g. resources/PlantNative.fmu)
        sources = {c.name: Path(tmp) / c.source
                   for c in read_ssd((Path(tmp) / "SystemStructure.ssd").read_bytes()).components}
        vr = {}
        for comp, var in list(columns) + [(c, v) for c, v, _ in force]:
            if comp not in vr:
                vr[comp] = read_model(sources[comp])
        index = {comp: execution.slave_index_from_instance_name(comp) for comp in vr}
        refs = [(index[c], vr[c].vars[v].vr) for c, v in columns]
        # one observer call per component: column positions and value references
        per_slave: dict[int, tuple[list[int], list[int]]] = {}
        for j, (si, r) in enumerate(refs, start=1):
            cols_j, vrs = per_slave.setdefault(si, ([], []))
            cols_j.append(j)
            vrs.append(r)
        if force:
            override = CosimManipulator.create_override()
            execution.add_manipulator(override)
            for c, v, value in force:
                override.slave_real_values(index[c], [vr[c].vars[v].vr], [float(value)])
        rows = []
        for k in range(1, n_steps + 1):
            if not execution.step():
                # a component refused or failed its step: libcosim stops there (it logs
                # the component's message); the rows so far are not a finished run
                raise LibcosimStepError(f"libcosim: the step to t = {k * base_step!r} s "
                                        "failed (an FMU returned an error status)")
            if k % record_every == 0:
                row = [k * base_step] + [0.0] * len(refs)
                for si, (cols_j, vrs) in per_slave.items():
                    for j, x in zip(cols_j, observer.last_real_values(si, vrs)):
                        row[j] = x
                rows.append(tuple(row))
        execution.stop()
        del observer, execution
    dtype = [("time", float)] + [(f"{c}.{v}", float) for c, v in columns]
    return np.array(rows, dtype=dtype)


if __name__ == "__main__":
    a = json.loads(sys.argv[1])
    rows = _run_here(a["ssp"], a["stop"], a["step"], [tuple(c) for c in a["columns"]], a["every"],
                     [tuple(f) for f in a["force"]])
    tmp = a["out"] + ".part.npy"
    np.save(tmp, rows)
    os.replace(tmp, a["out"])
    sys.stdout.flush()
    os._exit(0)   # skip interpreter teardown: libcosim has unloaded pythonfmu binaries
