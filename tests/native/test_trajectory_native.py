"""TrajectoryNative against the Python Trajectory FMU, standalone: bit for bit on the inputs
the trajectory sees in the paper scenario (recorded from a run, where both also give the
run's own trajectory outputs), on random inputs, parameters and communication points (finer
than T, off the grid, zero steps), on stamped inputs (stamped = 1: ages 0, T, 1.5 T and
others, a host's rounded times); the same parameter-error and step-error messages (a stamp
whose age lies beyond [-T, 2T] too); the FMU state round trip; the same interface; fmpy's
validator finds nothing; it runs in the plain C host with no Python."""
from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu
from native_drive import slave
from native_host import run_host
from trajectory_drive import INPUTS, OUTPUTS, STAMPED, T, drive, random_table, random_times

from orchestration.validate import interface


@pytest.fixture(scope="module")
def py_fmu(dist):
    return dist / "fmus" / "Trajectory.fmu"


@pytest.fixture(scope="module")
def c_fmu(dist):
    fmu = dist / "fmus" / "TrajectoryNative.fmu"
    if not fmu.exists():
        pytest.skip("TrajectoryNative.fmu was not built (no C compiler)")
    return fmu


def test_paper_scenario_inputs_bit_for_bit(py_fmu, c_fmu, paper_python_run):
    """The trajectory's inputs are the process's r_t, dr_t, f_t and their stamp t_s; at row
    k they are what the trajectory got before its step from t_k. Both FMUs, with the
    scenario's parameters (stamped = 1) and driven by them alone, give the trajectory
    outputs the run recorded, and each other's, bit for bit."""
    sc, r = paper_python_run
    params = sc.parameters["Trajectory"]
    assert params["stamped"] == 1
    u = np.c_[[r[f"Process.{n}"] for n in STAMPED]].T
    times = np.arange(len(u)) * T
    recorded = np.c_[[r[f"Trajectory.{n}"] for n in OUTPUTS]].T
    y_py = drive(py_fmu, u, times, params, h=T, inputs=STAMPED)
    y_c = drive(c_fmu, u, times, params, h=T, inputs=STAMPED)
    np.testing.assert_array_equal(y_c, y_py)
    np.testing.assert_array_equal(y_py, recorded)
    # Gauss-Seidel: the stamps are the sample instants (to the tolerance), the age 0
    assert np.max(np.abs(u[:, 3] - times)) <= 1e-9 * T
    adapting = y_c[:, OUTPUTS.index("adapting")]
    assert 0.5 < adapting.mean() < 1.0                    # both branches of eq. 4
    assert len(np.unique(np.round(y_c[:, OUTPUTS.index("v_c")], 4))) > 3   # the feed adapts


CASES = {
    "on the grid": ({}, 0.0, "T"),
    "T/3: between the samples": ({}, 0.0, "T/3"),
    "random steps off the grid": ({}, 0.0, "random"),
    "PE term, later start, random steps": ({"pe_amp": 1e-4, "pe_freq": 3.5}, 7 * T, "random"),
    "constant feed (modify = 0), other T": ({"modify": 0.0, "T": 1e-3, "v0": 0.01}, 0.0,
                                            "random"),
    "other forces, r_t0": ({"f_td": 0.8, "b3": 0.05, "v_e": 0.1, "r_t0": 0.02}, 0.0, "random"),
    "steps up to 3T, start off the grid": ({}, 0.0123, "random 3T"),
    "libcosim's nanoseconds": ({}, 0.0, "ns"),
    "one ulp above T": ({}, 0.0, "ulp"),
    "input_age (Jacobi host), T/10": ({"input_age": T / 10}, 0.0, "T/10"),
    "input_age = T, random steps, PE": ({"input_age": T, "pe_amp": 1e-4}, 0.5 * T, "random 3T"),
    "the end of the cut within the inputs' range": ({"r_t_end": 0.0, "a_stop": 0.2}, 0.0, "T"),
}


@pytest.mark.parametrize("case", list(CASES))
def test_random_inputs_bit_for_bit(py_fmu, c_fmu, case):
    params, t0, steps = CASES[case]
    rng = np.random.default_rng(sorted(CASES).index(case))
    period = params.get("T", T)
    n = 400
    h = {"T": period, "T/3": period / 3, "T/10": period / 10, "ns": round(1e9 * period) * 1e-9,
         "ulp": np.nextafter(period, 1.0)}.get(steps)
    if h is not None:
        times = t0 + np.arange(n + 1) * h
    else:
        times = random_times(rng, t0, n, 3 * period if steps == "random 3T" else period)
    u = random_table(rng, n + 1)
    y_py = drive(py_fmu, u, times, params, h)
    y_c = drive(c_fmu, u, times, params, h)
    np.testing.assert_array_equal(y_c, y_py)
    assert np.all(np.isfinite(y_c))
    assert 0 < y_c[:, OUTPUTS.index("adapting")].mean() < 1 or params.get("modify") == 0.0


#: stamped = 1: (parameters, start time, steps, the inputs' ages at the step's start: a list
#: to draw from, or (lo, hi) of uniform ones)
STAMPED_CASES = {
    "ages 0, T, 1.5 T on the grid": ({}, 0.0, "T", [0.0, T, 1.5 * T]),
    "ages 0, T, 1.5 T, T/3 steps": ({}, 0.0, "T/3", [0.0, T, 1.5 * T]),
    "ages -T/2 .. 0.9 T, random steps, PE": ({"pe_amp": 1e-4}, 0.5 * T, "random",
                                             (-0.5 * T, 0.9 * T)),
    "other T, start off the grid, ages 0 .. T": ({"T": 1e-3, "v0": 0.01}, 0.0123, "random",
                                                 (0.0, 1e-3)),
    # the host's time as the stamp: libcosim's whole nanoseconds fall behind the sample
    # instants by 0.33 ns a step, a real age; one ulp a step stays within the tolerance
    "libcosim's nanoseconds, stamped with the host's time": ({}, 0.0, "ns", [0.0]),
    "one ulp above T, stamped with the host's time": ({}, 0.0, "ulp", [0.0]),
}
#: the cases whose ages all lie within the sample tolerance: eq. 4 as published
AGE_ZERO = {"one ulp above T, stamped with the host's time"}


@pytest.mark.parametrize("case", list(STAMPED_CASES))
def test_stamped_inputs_bit_for_bit(py_fmu, c_fmu, case):
    """The inputs' age at a sample from their stamp (model.stamped_age, anchor): the same
    doubles in both; an age of 0 within the sample tolerance (a host's rounded times) is
    eq. 4 as published, any other moves the anchor."""
    params, t0, steps, ages = STAMPED_CASES[case]
    params = {**params, "stamped": 1}
    rng = np.random.default_rng(100 + sorted(STAMPED_CASES).index(case))
    period = params.get("T", T)
    n = 400
    h = {"T": period, "T/3": period / 3, "ns": round(1e9 * period) * 1e-9,
         "ulp": np.nextafter(period, 1.0)}.get(steps)
    times = t0 + np.arange(n + 1) * h if h is not None else random_times(rng, t0, n, period)
    age = rng.choice(ages, n + 1) if isinstance(ages, list) else rng.uniform(*ages, n + 1)
    u = np.c_[random_table(rng, n + 1), times - age]
    y_py = drive(py_fmu, u, times, params, h, inputs=STAMPED)
    y_c = drive(c_fmu, u, times, params, h, inputs=STAMPED)
    np.testing.assert_array_equal(y_c, y_py)
    assert np.all(np.isfinite(y_c))
    y_unstamped = drive(c_fmu, u, times, {**params, "stamped": 0}, h, inputs=STAMPED)
    if case in AGE_ZERO:
        np.testing.assert_array_equal(y_c, y_unstamped)
    else:
        assert np.max(np.abs(y_c - y_unstamped)) > 1e-6


@pytest.mark.parametrize("t_s", [-1.5 * T, 2.5 * T, -10.0])
def test_a_stamp_beyond_the_ages_is_refused_with_the_python_message(py_fmu, c_fmu, t_s):
    """The sample at T of a step [0, 2T) with inputs stamped t_s: an age T - t_s beyond
    [-T, 2T] is refused with the Python model's StepError text; the native FMU returns
    fmi2Error (the Python FMU fmi2Discard), as for the other steps that cannot be taken."""
    msgs = {f.stem: _errors(f, "stamp", {"stamped": 1}, h=2 * T, inputs={"t_s": t_s})
            for f in (py_fmu, c_fmu)}
    said = (f"StepError: the inputs r_t, dr_t, f_t at the sample t = {T!r} s are stamped "
            f"t_s = {t_s!r} s: their age {T - t_s!r} s lies beyond [-T, 2T] (T = {T!r} s); is "
            "the process's t_s connected to the trajectory's t_s?")
    assert msgs["TrajectoryNative"] == [f"TrajectoryNative 'stamp' failed at t = 0.0 s: {said}"]
    assert msgs["Trajectory"] == [f"Trajectory 'stamp' failed at t = 0.0 s: {said}"]
    assert _step_status(c_fmu, 2 * T, {"t_s": t_s}, {"stamped": 1}) == "fmi2Error"
    assert _step_status(c_fmu, 2 * T, {"t_s": t_s}) == "fmi2OK"          # unstamped: unused


def _errors(fmu, name, params=None, t0=0.0, h=T, inputs=None) -> list[str]:
    """The errors an FMU logs (message texts) when it starts at t0 with the parameters
    and takes one step of h (with ``inputs`` set before it)."""
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = slave(fmu, extract(str(fmu)), name)
    s.setupExperiment(startTime=t0)
    if params:
        s.setReal([vr[k] for k in params], [float(v) for v in params.values()])
    s.enterInitializationMode()
    set_inputs = (lambda: s.setReal([vr[k] for k in inputs], list(inputs.values()))) \
        if inputs else (lambda: None)
    for call in (lambda: s.getReal([vr["r_td"]]), s.exitInitializationMode, set_inputs,
                 lambda: s.doStep(t0, h)):
        try:
            call()
        except Exception:  # noqa: BLE001 - the native FMU's fmi2Error / fmi2Discard
            pass
    s.freeInstance()
    return [m for inst, status, m in s.log.messages if inst == name and status >= 3]


@pytest.mark.parametrize("bad, name", [
    ({"f_td": -1.0}, "f_td"), ({"v_e": 0.0}, "v_e"), ({"T": 0.0}, "T"),
    ({"pe_freq": float("nan")}, "pe_freq"), ({"modify": 2.0}, "modify"),
    ({"modify": 0.5}, "modify"), ({"f_td": 0.05}, "f_td"), ({"b3": 0.5}, "f_td"),
    ({"r_t0": float("inf")}, "r_t0"), ({"input_age": -1e-3}, "input_age"),
    ({"input_age": 2 * T}, "input_age"), ({"stamped": 0.5}, "stamped"),
    ({"stamped": 2.0}, "stamped"), ({"stamped": -1.0}, "stamped"),
    ({"stamped": 1.0, "input_age": T / 10}, "input_age"),
    ({"stamped": 1.0, "input_age": 2 * T, "modify": 0.5}, "modify"),
])
def test_invalid_parameter_messages_are_equal(py_fmu, c_fmu, bad, name):
    msgs = {f.stem: _errors(f, "bad", bad)[0] for f in (py_fmu, c_fmu)}
    for m in msgs.values():
        assert f"parameter {name} " in m, msgs
    assert msgs["Trajectory"].split("invalid parameters: ")[1] == \
        msgs["TrajectoryNative"].split("invalid parameters: ")[1]


@pytest.mark.parametrize("t0, h, what, status", [
    (0.0, -T / 2, "': fmi2DoStep(0.0, -0.0016666666666666668): the step size must be > 0",
     "fmi2Error"),
    (0.0, 0.0, "': fmi2DoStep(0.0, 0.0): the step size must be > 0", "fmi2Error"),
    (0.0, float("nan"), "': fmi2DoStep(0.0, nan): the communication point and the step size "
     "must be finite", "fmi2Error"),
    (0.0, 1e6, "StepError: communication step doStep(0.0, 1000000.0) would take more than "
     "10000 samples of T = 0.0033333333333333335 s: take shorter steps", "fmi2Error"),
    (0.0, T, "StepError: input dr_t = nan is not finite at t = 0.0 s", "fmi2Error"),
    (0.0, T, "StepError: input t_s = inf is not finite at t = 0.0 s", "fmi2Error"),
])
def test_steps_that_cannot_be_taken_give_the_same_message(py_fmu, c_fmu, t0, h, what, status):
    """A step of size <= 0 or not finite (the FMI layer's refusal), one of more than 10000
    samples, a non-finite input (the stamp too, whether used or not): the same message from
    both; the native FMU returns fmi2Error (the Python FMU fmi2Discard: pythonfmu 0.7.0 has
    no fmi2Error for a step)."""
    bad = ({"t_s": float("inf")} if "t_s" in what else {"dr_t": float("nan")}) \
        if "input" in what else None
    msgs = {f.stem: _errors(f, "grid", t0=t0, h=h, inputs=bad) for f in (py_fmu, c_fmu)}
    py, c = (next(m for m in msgs[k] if what in m) for k in ("Trajectory", "TrajectoryNative"))
    assert py.replace("Trajectory '", "TrajectoryNative '", 1) == c
    assert _step_status(c_fmu, h, bad) == status


def _step_status(fmu, h, inputs=None, params=None) -> str:
    """The status name of one doStep(0, h) after initialization with the parameters
    (inputs set before the step)."""
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = slave(fmu, extract(str(fmu)), "status")
    s.setupExperiment(startTime=0.0)
    if params:
        s.setReal([vr[k] for k in params], [float(v) for v in params.values()])
    s.enterInitializationMode()
    s.exitInitializationMode()
    if inputs:
        s.setReal([vr[k] for k in inputs], list(inputs.values()))
    try:
        s.doStep(0.0, h)
        status = "fmi2OK"
    except FMICallException as e:
        status = {1: "fmi2Warning", 2: "fmi2Discard", 3: "fmi2Error", 4: "fmi2Fatal"}[e.status]
    s.freeInstance()
    return status


def test_fmu_state_get_set_and_serialize(c_fmu, py_fmu):
    """Save the state mid-run, run on, restore (and deserialize) it, run on again: the same
    continuation, which is also the Python FMU's."""
    md = read_model_description(str(c_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    ivr, ovr = [vr[n] for n in INPUTS], [vr[n] for n in OUTPUTS]
    rng = np.random.default_rng(7)
    u = random_table(rng, 200)
    times = random_times(rng, 0.0, 199, T)
    s = slave(c_fmu, extract(str(c_fmu)), "state")
    s.setupExperiment(startTime=0.0)
    s.setReal([vr["pe_amp"]], [1e-4])
    s.enterInitializationMode()
    s.setReal(ivr, list(u[0]))
    s.exitInitializationMode()

    def steps(k0, k1):
        rows = []
        for k in range(k0, k1):
            s.setReal(ivr, list(u[k]))
            s.doStep(times[k], times[k + 1] - times[k])
            rows.append(s.getReal(ovr))
        return np.array(rows)

    first = steps(0, 100)
    state = s.getFMUstate()
    blob = s.serializeFMUstate(state)
    ref = steps(100, 199)
    s.setFMUstate(state)
    np.testing.assert_array_equal(steps(100, 199), ref)
    again = s.deSerializeFMUstate(blob)
    s.setFMUstate(again)
    np.testing.assert_array_equal(steps(100, 199), ref)
    s.freeFMUstate(state)
    s.freeFMUstate(again)
    s.terminate()
    s.freeInstance()
    y_py = drive(py_fmu, u, times, {"pe_amp": 1e-4})
    np.testing.assert_array_equal(np.r_[first, ref], y_py[1:])


def test_same_interface_as_the_python_trajectory_fmu(py_fmu, c_fmu):
    assert interface.compare(py_fmu, c_fmu, starts=True) == []
    a, b = (read_model_description(str(f)) for f in (py_fmu, c_fmu))
    assert [(v.name, v.valueReference, v.description, v.start) for v in a.modelVariables] == \
        [(v.name, v.valueReference, v.description, v.start) for v in b.modelVariables]


def test_c_defaults_are_the_declared_start_values(c_fmu):
    md = read_model_description(str(c_fmu))
    s = slave(c_fmu, extract(str(c_fmu)), "defaults")
    params = [v for v in md.modelVariables if v.causality == "parameter"]
    s.enterInitializationMode()         # FMI 2.0 allows no get before it
    assert s.getReal([v.valueReference for v in params]) == [float(v.start) for v in params]
    s.freeInstance()


def test_fmpy_validate_reports_no_problem(c_fmu):
    assert validate_fmu(str(c_fmu)) == []
    p = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(c_fmu)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr


#: inputs a + b t for the C host: the tool moving at 12 mm/s, the force rising through
#: the thresholds b3 and b3 + v_e into the adaptive branch, stamped half a period before
#: the step's start (stamped = 1: the anchor half a period along the hold)
RAMP = {"r_t": (-0.08, 0.012), "dr_t": (0.012, 0.0), "f_t": (0.0, 1.0), "t_s": (-T / 2, 1.0)}


def test_runs_in_a_plain_c_host_without_python(c_host, c_fmu, py_fmu, unpacked):
    md = read_model_description(str(c_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    n = 300
    p = run_host(c_host, unpacked(c_fmu), md, n, T, env={},
                 inputs={vr[k]: ab for k, ab in RAMP.items()},
                 outputs=[vr[o] for o in OUTPUTS], params={vr["stamped"]: 1.0},
                 extra=["--no-python"])
    assert p.returncode == 0, p.stderr
    assert "library unloaded" in p.stderr
    y = np.array([[float(x) for x in line.split(",")] for line in p.stdout.splitlines()])
    np.testing.assert_array_equal(y[:, 0], np.arange(n + 1) * T)
    times = np.arange(n + 1) * T
    u = np.c_[[RAMP[k][0] + RAMP[k][1] * times for k in STAMPED]].T
    np.testing.assert_array_equal(y[:, 1:], drive(py_fmu, u, times, {"stamped": 1}, h=T,
                                                  inputs=STAMPED))
    assert set(y[:, 1 + OUTPUTS.index("adapting")]) == {0.0, 1.0}
