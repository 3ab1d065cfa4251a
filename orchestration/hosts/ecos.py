"""Run one of our SSP files in ecos (PyPI ``ecospy``, the C++ co-simulation engine of
Ecos-platform) as a user would, and return every output of every component in fmpy's layout:
a structured array with ``time`` first and ``Component.variable`` columns, one row at the
start and one after each base step (or every ``record_every``), which ``fmpy.util.write_csv``
and the report's figure functions (``orchestration/analysis/figures.py``) read.

ecos loads the SSP (``EcosSimulation(ssp_path=..., step_size=base_step)``), applies ONE named
ParameterSet at initialization (``init(parameter_set=...)``: every SSP we write names each
component's set :data:`~orchestration.ssp.ssd.PARAMETER_SET`) and steps Jacobi-style: every FMU
on the outputs of the previous exchange. Each FMU steps every ``ceil(stepSizeHint /
base_step)`` base steps (``calculateDecimationFactor`` in its fixed_step_algorithm.cpp): a
base step a hair below a hint doubles that FMU's step. :func:`ecos_steps` computes those
steps, and :func:`run_ecos` refuses a base step at which an FMU would not step at its hint.

The values are read with ``get_real`` after each step: ecos's CSV writer prints values with
six decimals and the time with six significant digits, less than a double carries. The
rows' times are ``k * base_step`` (ecos accumulates its time by addition; the run checks that
its clock agrees to 1e-9 s). ecos ignores an FMU's refused step (fmi2Discard, fmi2Error):
the run fails when an FMU logs an error, with its message, and when ecos applied the
ParameterSet to fewer components than bind parameters (its log says to how many).

ecos runs in a child process: a crash there (a pythonfmu FMU in a Python without scipy makes
ecos segfault) is an :class:`EcosError` with its exit status and output, not a dead caller.
"""
from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np

from ..ssp.ssd import NS, PARAMETER_SET

#: what ecos's log says of an FMU's error message ("[instance] fmi2Error ...": its FMI
#: logger, fmilibcpp/fmi2/fmi2_slave.cpp, logs at debug level) and of its own errors
_ERROR_MARKS = ("] fmi2Error ", "] fmi2Fatal ", "[error]", "[critical]")
#: ecos's log line on the ParameterSet applied at initialization (simulation.cpp)
_APPLIED = re.compile(r"Parameterset '(.*)' applied to (\d+) instances")


class EcosError(RuntimeError):
    """ecos could not run the SSP: it failed, crashed, an FMU logged an error, or the base
    step does not give an FMU its step."""


def step_size_hints(ssp_path) -> dict[str, float]:
    """component -> its ``osp:StepSizeHint`` in the SSP (the communication step ecos is asked
    for), for the components that have one."""
    with zipfile.ZipFile(ssp_path) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    out = {}
    for comp in root.findall("ssd:System/ssd:Elements/ssd:Component", NS):
        hint = comp.find("ssd:Annotations/ssc:Annotation/osp:StepSizeHint", NS)
        if hint is not None:
            out[comp.get("name")] = float(hint.get("value"))
    return out


def _bound_components(ssp_path) -> list[str]:
    """The components of the SSP that bind parameter values."""
    with zipfile.ZipFile(ssp_path) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    return [c.get("name") for c in root.findall("ssd:System/ssd:Elements/ssd:Component", NS)
            if c.find("ssd:ParameterBindings/ssd:ParameterBinding", NS) is not None]


def ecos_steps(ssp_path, base_step: float) -> dict[str, float]:
    """component -> the communication step ecos gives it at ``base_step``: the base step
    times ``ceil(hint / base_step)`` (at least 1; a component without a hint: the base
    step)."""
    return {c: base_step * max(1, math.ceil(h / base_step))
            for c, h in step_size_hints(ssp_path).items()}


def _outputs(ssp_path) -> list[tuple[str, str]]:
    """(component, variable) of every Real output (FMI 3.0: Float64) of every component, in
    the SSP's order of components and each modelDescription's order of variables."""
    with zipfile.ZipFile(ssp_path) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
        cols = []
        for comp in root.findall("ssd:System/ssd:Elements/ssd:Component", NS):
            with zipfile.ZipFile(z.open(comp.get("source"))) as fmu:
                md = ET.fromstring(fmu.read("modelDescription.xml"))
            real = [v for v in md.find("ModelVariables")
                    if (v.tag == "ScalarVariable" and v.find("Real") is not None)
                    or v.tag == "Float64"]
            cols += [(comp.get("name"), v.get("name")) for v in real
                     if v.get("causality") == "output"]
    return cols


def run_ecos(ssp_path, stop_time: float, base_step: float | None = None,
             parameter_set: str | None = PARAMETER_SET, record_every: int = 1,
             also: tuple[tuple[str, str], ...] = (), timeout: float = 900.0) -> np.ndarray:
    """Simulate ``ssp_path`` in ecos from 0 to ``stop_time`` at ``base_step`` (s; default:
    the smallest step size hint of its components, so that each steps at its hint) with the
    ParameterSet ``parameter_set`` applied (None: none); return every Real output of every
    component and the Real variables ``also`` ((component, variable), e.g. parameters), see
    the module docstring. Raises :class:`EcosError`, also when the base step would not step
    a component at its hint."""
    hints = step_size_hints(ssp_path)
    if base_step is None:
        if not hints:
            raise EcosError(f"{ssp_path}: no component has a step size hint: give base_step")
        base_step = min(hints.values())
    for comp, h in ecos_steps(ssp_path, base_step).items():
        if not math.isclose(h, hints[comp], rel_tol=1e-9):
            raise EcosError(f"{ssp_path}: at a base step of {base_step!r} s ecos steps {comp} "
                            f"every {h!r} s, not at its step size hint {hints[comp]!r} s")
    n_steps = round(stop_time / base_step)
    if not math.isclose(n_steps * base_step, stop_time, rel_tol=1e-9):
        raise EcosError(f"stop time {stop_time!r} s is not a multiple of the base step "
                        f"{base_step!r} s")
    with tempfile.TemporaryDirectory(prefix="deburr_ecos_") as tmp:
        out = Path(tmp) / "rows.npy"
        args = json.dumps({"ssp": str(Path(ssp_path).resolve()), "steps": n_steps,
                           "step": base_step, "every": record_every, "out": str(out),
                           "set": parameter_set, "also": [list(a) for a in also]})
        p = subprocess.run([sys.executable, "-m", "orchestration.hosts.ecos", args], cwd=tmp,
                           capture_output=True, text=True, timeout=timeout,
                           env={**os.environ, "PYTHONPATH": os.pathsep.join(
                               [str(Path(__file__).resolve().parents[2])]
                               + os.environ.get("PYTHONPATH", "").split(os.pathsep))})
        log = "\n".join(x for x in (p.stdout.strip(), p.stderr.strip()) if x)
        errors = [line for line in log.splitlines() if any(m in line for m in _ERROR_MARKS)]
        if p.returncode < 0:
            raise EcosError(f"ecos crashed running {ssp_path} (signal {-p.returncode}; a Python "
                            f"FMU whose imports fail in {sys.executable}, e.g. without scipy, "
                            f"crashes ecos): {log[-3000:]}")
        if p.returncode != 0 or not out.exists():
            raise EcosError(f"ecos run of {ssp_path} failed (exit {p.returncode}): {log[-3000:]}")
        if errors:
            raise EcosError(f"ecos run of {ssp_path}: an FMU logged an error:\n  "
                            + "\n  ".join(errors[:10]))
        bound = _bound_components(ssp_path)
        applied = _APPLIED.search(log)
        if parameter_set is not None and (applied is None or int(applied[2]) != len(bound)):
            raise EcosError(f"ecos applied the ParameterSet {parameter_set!r} of {ssp_path} to "
                            f"{applied[2] if applied else 'no'} of the {len(bound)} components "
                            f"that bind parameters ({', '.join(bound)}): each component's set "
                            f"must carry that name")
        return np.load(out)


def _run_here(ssp: str, n_steps: int, h: float, every: int, parameter_set: str | None,
              also=()):
    """The ecos run itself (in the current process; see run_ecos)."""
    # ecospy is a test dependency, loaded in the child process only
    from ecospy import EcosLib, EcosSimulation
    EcosLib.set_log_level("debug")    # the FMUs' messages and the set applied, on stdout
    columns = _outputs(ssp) + [tuple(a) for a in also]
    ids = [f"{c}::{v}" for c, v in columns]
    sim = EcosSimulation(ssp_path=ssp, step_size=h)
    if not sim.init(parameter_set=parameter_set):
        raise EcosError(f"ecos init(parameter_set={parameter_set!r}): {EcosLib.get_last_error()}")
    rows = [(0.0, *(sim.get_real(i) for i in ids))]
    for k in range(1, n_steps + 1):
        sim.step()
        if k % every == 0:
            rows.append((k * h, *(sim.get_real(i) for i in ids)))
    if abs(sim.get_time() - n_steps * h) > 1e-9:
        raise EcosError(f"ecos's clock reads {sim.get_time()!r} s after {n_steps} steps of "
                        f"{h!r} s")
    sim.terminate()
    return np.array(rows, dtype=[("time", float)] + [(f"{c}.{v}", float) for c, v in columns])


if __name__ == "__main__":
    a = json.loads(sys.argv[1])
    result = _run_here(a["ssp"], a["steps"], a["step"], a["every"], a["set"], a["also"])
    part = a["out"] + ".part.npy"
    np.save(part, result)
    os.replace(part, a["out"])
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)   # no teardown: the pythonfmu binaries' exit is fragile (docs/pythonfmu.md)
