"""ControllerNative against the Python Controller FMU at the communication steps a host
chooses (fmus/sampling.py): any step size on or off the grid t0 + k T, the samples taken
where the Python FMU takes them and the torque read at each communication point; the steps
it refuses (negative, non-finite, a non-finite input) and the failed ones (a singular arm)
with the Python FMU's words; the FMU state saved between two samples.
"""
from __future__ import annotations

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException

import controller_native_drive as cd
from native_drive import slave
from test_controller_native import OUTPUT_RTOL, _columns_rel, _errors, c_fmu, py_fmu  # noqa: F401 - fixtures
from trajectory_drive import random_times


def _held_changes(y) -> np.ndarray:
    """The rows where the torque read differs from the row before: the samples taken."""
    tau = y[:, :2]
    return np.flatnonzero(np.any(tau[1:] != tau[:-1], axis=1)) + 1


ANY_STEP = {
    "T/3: between the samples": ({}, 0.0, "T/3"),
    "T/10 (libcosim's base step)": ({}, 0.0, "T/10"),
    "random steps up to T": ({}, 0.0, "random"),
    "steps up to 3T, start off the grid": ({"edge_kind": 1}, 0.0123, "random 3T"),
    "libcosim's nanoseconds": ({}, 0.0, "ns"),
    "one ulp above T": ({}, 0.0, "ulp"),
    "one ulp below T, other T": ({"T": 1e-3}, 0.0, "ulp below"),
}


@pytest.mark.parametrize("case", list(ANY_STEP))
def test_any_communication_step(py_fmu, c_fmu, case):
    """Any step a host chooses: the torque read at each communication point is the Python
    FMU's (the same samples taken at the same points, bit for bit in where the held torque
    changes; the values to OUTPUT_RTOL); steps of T/3 or T/10 hold it between the samples."""
    params, t0, steps = ANY_STEP[case]
    rng = np.random.default_rng(sorted(ANY_STEP).index(case))
    period = params.get("T", cd.T)
    n = 240
    h = {"T/3": period / 3, "T/10": period / 10, "ns": round(1e9 * period) * 1e-9,
         "ulp": np.nextafter(period, 1.0), "ulp below": np.nextafter(period, 0.0)}.get(steps)
    if h is not None:
        times = t0 + np.arange(n + 1) * h
    else:
        times = random_times(rng, t0, n, 3 * period if steps == "random 3T" else period)
    u = cd.random_inputs(rng, n)
    _, y_py = cd.drive(py_fmu, u, params, times=times, h=h)
    _, y_c = cd.drive(c_fmu, u, params, times=times, h=h)
    assert np.all(np.isfinite(y_c))
    np.testing.assert_array_equal(_held_changes(y_c), _held_changes(y_py))
    assert np.max(_columns_rel(y_c, y_py)) <= OUTPUT_RTOL
    if steps in ("T/3", "T/10"):          # one sample every 3 (10) steps, held between
        per = 3 if steps == "T/3" else 10
        np.testing.assert_array_equal(_held_changes(y_c), np.arange(per, n, per))
    if steps in ("ns", "ulp", "ulp below"):    # every step takes its one sample
        np.testing.assert_array_equal(_held_changes(y_c), np.arange(1, n))


def _good_inputs():
    return cd.random_inputs(np.random.default_rng(1), 1)[0]


@pytest.mark.parametrize("t0, h, u, after", [
    (0.0, cd.T, "singular", None),       # zero torque in initialization, refused at the step
    (0.0, cd.T, "good", "singular"),     # refused when read after initialization
])
def test_step_errors_give_the_same_message(py_fmu, c_fmu, t0, h, u, after):
    u = _good_inputs() if u == "good" else np.zeros(17)
    after = None if after is None else np.zeros(17)
    msgs = {f.stem: _errors(f, "grid", t0=t0, h=h, u=u, after=after) for f in (py_fmu, c_fmu)}
    assert msgs["Controller"] and msgs["ControllerNative"], msgs
    py, c = msgs["Controller"][0], msgs["ControllerNative"][0]
    assert "ModelError: " in py
    assert py.replace("Controller '", "ControllerNative '", 1) == c
    assert _step_status(c_fmu, h, u, after) == "fmi2Discard"


def _nan_at(name):
    u = _good_inputs()
    u[cd.INPUTS.index(name)] = np.nan
    return u


@pytest.mark.parametrize("t0, h, after, what", [
    (0.0, -cd.T / 2, None, "': fmi2DoStep(0.0, -0.0016666666666666668): the step size must be "
     "> 0"),
    (0.5, float("nan"), None, "': fmi2DoStep(0.5, nan): the communication point and the step "
     "size must be finite"),
    (0.0, float("inf"), None, "': fmi2DoStep(0.0, inf): the communication point and the step "
     "size must be finite"),
    (0.0, 1e6, None, "StepError: communication step doStep(0.0, 1000000.0) would take more "
     "than 10000 samples of T = 0.0033333333333333335 s: take shorter steps"),
    (0.0, cd.T, "ddr_td", "': input ddr_td = nan is not a finite number"),
    (0.0, cd.T / 3, "f_t", "': input f_t = nan is not a finite number"),
])
def test_steps_that_cannot_be_taken_give_the_same_message(py_fmu, c_fmu, t0, h, after, what):
    """A step of size <= 0 or not finite (the FMI layer's refusal), one of more than 10000
    samples, a non-finite input: the same message from both (a non-finite input already
    where the torque is read from it, before the step); the native
    FMU returns fmi2Error (the Python FMU fmi2Discard: pythonfmu 0.7.0 has no fmi2Error for
    a step)."""
    u = _good_inputs()
    after = None if after is None else _nan_at(after)
    msgs = {f.stem: _errors(f, "grid", t0=t0, h=h, u=u, after=after) for f in (py_fmu, c_fmu)}
    py, c = (next(m for m in msgs[k] if what in m) for k in ("Controller", "ControllerNative"))
    assert py.replace("Controller '", "ControllerNative '", 1) == c
    assert _step_status(c_fmu, h, u, after, t0) == "fmi2Error"


def _step_status(fmu, h, u, after=None, t0=0.0) -> str:
    """The status name of one doStep(t0, h) after initialization with the inputs u (then
    ``after`` set before the step)."""
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    ivr = [vr[n] for n in cd.INPUTS]
    s = slave(fmu, extract(str(fmu)), "status")
    s.setupExperiment(startTime=t0)
    s.enterInitializationMode()
    s.setReal(ivr, [float(v) for v in u])
    s.exitInitializationMode()
    if after is not None:
        s.setReal(ivr, [float(v) for v in after])
    try:
        s.doStep(t0, h)
        status = "fmi2OK"
    except FMICallException as e:
        status = {1: "fmi2Warning", 2: "fmi2Discard", 3: "fmi2Error", 4: "fmi2Fatal"}[e.status]
    s.freeInstance()
    return status


def test_fmu_state_get_set_and_serialize(c_fmu, py_fmu):
    """Save the state mid-run between two samples (random communication steps: the next
    sample, the communication point and the last step's size are part of it), run on,
    restore (and deserialize) it, run on again: the same continuation, which is also the run
    without a restore, and the Python FMU's."""
    md = read_model_description(str(c_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    ivr, ovr = [vr[n] for n in cd.INPUTS], [vr[n] for n in cd.OUTPUTS]
    rng = np.random.default_rng(7)
    u = cd.random_inputs(rng, 200)
    times = random_times(rng, 0.0, 200, 2 * cd.T)
    r = times[100] / cd.T
    assert abs(r - round(r)) > 0.1                  # saved between two sample instants
    s = slave(c_fmu, extract(str(c_fmu)), "state")
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal(ivr, list(u[0]))
    s.exitInitializationMode()

    def steps(k0, k1):
        rows = []
        for k in range(k0, k1):
            s.setReal(ivr, list(u[k]))
            rows.append(s.getReal(ovr))
            s.doStep(times[k], times[k + 1] - times[k])
        return np.array(rows)

    first = steps(0, 100)
    state = s.getFMUstate()
    blob = s.serializeFMUstate(state)
    ref = steps(100, 200)
    s.setFMUstate(state)
    np.testing.assert_array_equal(steps(100, 200), ref)
    again = s.deSerializeFMUstate(blob)
    s.setFMUstate(again)
    np.testing.assert_array_equal(steps(100, 200), ref)
    s.freeFMUstate(state)
    s.freeFMUstate(again)
    s.terminate()
    s.freeInstance()
    _, y_c = cd.drive(c_fmu, u, times=times)
    np.testing.assert_array_equal(np.r_[first, ref], y_c)
    _, y_py = cd.drive(py_fmu, u, times=times)
    np.testing.assert_array_equal(_held_changes(y_c), _held_changes(y_py))
    assert np.max(_columns_rel(y_c, y_py)) <= OUTPUT_RTOL
