"""A bad parameter or start value of any component FMU, Python or C, is refused at
initialization with a message naming it, its value and its valid range; never NaN outputs
without an error. Through fmpy's public API, every field of every role's record: a value that
is not finite (NaN, +inf, -inf in turn), and one just outside its range where it has one;
every input's start value NaN, +inf and -inf. fmi2ExitInitializationMode refuses it (fmpy
raises): the C FMUs with fmi2Error, the Python FMUs with fmi2Fatal (pythonfmu 0.7.0's only
refusal there: docs/pythonfmu.md), the error logged either way."""
from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import fmi2Error

from fmus.controller.params import ControllerParams
from fmus.params import fields, plain
from fmus.plant.params import PlantFmuParams
from fmus.process.params import ProcessParams
from fmus.sensors.params import SensorsParams
from fmus.trajectory.params import TrajectoryParams

RECORDS = {"Plant": PlantFmuParams, "Process": ProcessParams, "Trajectory": TrajectoryParams,
           "Controller": ControllerParams, "Sensors": SensorsParams}
FMUS = ["Plant", "Process", "Trajectory", "Controller", "Sensors", "PlantNative",
        "ProcessNative", "TrajectoryNative", "ControllerNative", "SensorsNative"]
NOT_FINITE = (math.nan, math.inf, -math.inf)


@pytest.fixture(scope="module")
def unzipped(dist):
    """Each FMU extracted once (a fresh extraction per run would load its binary again)."""
    cache = {}

    def get(name):
        fmu = dist / "fmus" / f"{name}.fmu"
        if not fmu.exists():
            pytest.skip(f"{fmu.name} was not built (no C compiler)")
        if name not in cache:
            cache[name] = (extract(str(fmu)), read_model_description(str(fmu)))
        return cache[name]
    return get


def _outside(f):
    """Values just outside the field's valid range, with the words of its bound."""
    m = f.metadata
    out = []
    if m["lo"] is not None:
        v = m["lo"] if m["lo_open"] else m["lo"] - 1.0
        out.append((v, f"it must be {'>' if m['lo_open'] else '>='} {m['lo']}"))
    if m["hi"] is not None:
        v = m["hi"] if m["hi_open"] else m["hi"] + 1.0
        out.append((v, f"it must be {'<' if m['hi_open'] else '<='} {m['hi']}"))
    return out


def _run(unzipdir, values):
    """fmpy's run with ``values`` as start values, debug logging off: (the result or None
    if fmpy raised, the error messages the host was told)."""
    logged = []
    try:
        r = simulate_fmu(unzipdir, start_values=values, debug_logging=False,
                         logger=lambda env, inst, status, cat, msg: logged.append((status, msg)))
    except Exception:       # noqa: BLE001 - an FMI call that returned fmi2Error
        r = None
    return r, [m.decode() for s, m in logged if s >= fmi2Error]


def _refused(name, unzipdir, values, words):
    r, errors = _run(unzipdir, values)
    assert any(words in e for e in errors), (values, errors)
    assert r is None, values                    # fmi2ExitInitializationMode refused


def _cases(name, md):
    """(start values, the words the message must hold) of every bad value of the FMU."""
    record = RECORDS[name.removesuffix("Native")]
    declared = {v.name for v in md.modelVariables}
    k = 0
    for f in fields(record):
        if f.name not in declared or isinstance(f.default, str):
            continue
        bad = NOT_FINITE[k % 3]
        k += 1
        yield {f.name: bad}, f"parameter {f.name} = {plain(bad)} is not a finite number"
        for v, bound in _outside(f):
            yield {f.name: v}, (f"parameter {f.name} = {plain(v)} {f.metadata['unit']} is out "
                                f"of range: {bound}")
    for v in md.modelVariables:
        if v.causality == "input":
            for bad in NOT_FINITE:
                yield {v.name: bad}, f"input {v.name} = {plain(bad)} is not a finite number"


@pytest.mark.parametrize("name", FMUS)
def test_every_bad_value_is_refused_with_its_name_value_and_range(unzipped, name):
    unzipdir, md = unzipped(name)
    cases = list(_cases(name, md))
    assert len(cases) > len([v for v in md.modelVariables if v.causality == "input"])
    for values, words in cases:
        _refused(name, unzipdir, values, words)


@pytest.mark.parametrize("name", FMUS)
def test_the_defaults_run(unzipped, name):
    """The same runs at the defaults: no error, finite outputs (the refusals above are the
    bad values')."""
    unzipdir, _ = unzipped(name)
    r, errors = _run(unzipdir, {})
    assert errors == [] and r["time"][-1] == 1.0
    assert all(np.all(np.isfinite(r[c])) for c in r.dtype.names)


@pytest.mark.parametrize("name", FMUS)
def test_an_input_that_turns_nan_during_the_run_is_an_error(unzipped, name):
    """fmpy's input table: every input at its start value, then one of them NaN from
    t = 0.5 s: the step that would take it is refused with its name (the C FMUs with
    fmi2Error, fmpy raises; the Python FMUs with fmi2Discard, fmpy ends the run there), and
    no output recorded before is NaN (fmpy reads the outputs once more after a discarded
    step: that last row is the refused FMU's, NaN with the error told)."""
    unzipdir, md = unzipped(name)
    inputs = [v for v in md.modelVariables if v.causality == "input"]
    bad = inputs[len(inputs) // 2]
    rows = np.zeros(4, dtype=[("time", float)] + [(v.name, float) for v in inputs])
    rows["time"] = [0.0, 0.5 - 1e-9, 0.5, 1.0]
    for v in inputs:
        rows[v.name] = float(v.start)
    rows[bad.name][2:] = math.nan
    logged = []
    try:
        r = simulate_fmu(unzipdir, input=rows, debug_logging=False,
                         logger=lambda env, inst, status, cat, msg: logged.append((status, msg)))
    except Exception:       # noqa: BLE001 - fmi2DoStep returned fmi2Error
        assert name.endswith("Native")
        r = None
    errors = [m.decode() for s, m in logged if s >= fmi2Error]
    assert len(errors) >= 1 and f"input {bad.name} = nan is not" in errors[0], errors
    assert "finite" in errors[0]
    if r is not None:
        assert 0.49 < r["time"][-1] < 0.51
        before = r[r["time"] < r["time"][-1]]
        assert len(before) > 100
        assert all(np.all(np.isfinite(before[c])) for c in r.dtype.names)
