"""PlantNative's force_jacobian against the Python plant: on random torques, tip forces and
force Jacobians (a stiff contact's scale, changed every few steps), stamped t_s with the time
of the current state or of the one before the last step at random (as Gauss-Seidel and
Jacobi hosts pass them), the C RK4 step with the force linear about the stamped tool state is
the Python one on the C arm's constants bit for bit, and both agree with the Python FMU (its
own constants; numpy sums DOP853's stages in another order) to 5e-11 of each output's range;
t_x is the time of the state. A stamp of neither state is refused with the Python plant's
message, the state kept; the FMU state carries the previous state and its time."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException

from fmus.plant import model
from fmus.plant.params import PlantFmuParams
from native_drive import slave
from plant_drive import INPUTS, OUTPUTS, T, column_rel_diff, drive, random_table
from plant_native_probe import Probe, compile_probe, flat_constants
from plant_twin import constants_from_flat, outputs
from test_plant_native import _vector

JACOBIANS = tuple(f"dF_dx[{i}]" for i in range(1, 5)) + tuple(f"dF_dv[{i}]" for i in range(1, 5))
#: the inputs of a force_jacobian run: torques, forces, Jacobians, and their stamp
STAMPED = INPUTS + JACOBIANS + ("t_s",)


@pytest.fixture(scope="module")
def fmus(dist):
    c = dist / "fmus" / "PlantNative.fmu"
    if not c.exists():
        pytest.skip("PlantNative.fmu was not built (no C compiler)")
    return dist / "fmus" / "Plant.fmu", c


def _table(rng, n) -> np.ndarray:
    """random_table's torques and forces, and Jacobians of a contact (k_e 1e4-3e4 N/m,
    c_e 100-300 N s/m, a cutting damper 20-80 N s/m, small cross terms), held 1-10 rows."""
    base = random_table(rng, n, F=0.5)
    rows, k = [], 0
    while k < n:
        m = int(rng.integers(1, 11))
        A = [-rng.uniform(1e4, 3e4), rng.normal(0, 50), rng.normal(0, 50), rng.normal(0, 50)]
        B = [-rng.uniform(100, 300), rng.normal(0, 2), rng.normal(0, 2), -rng.uniform(20, 80)]
        rows += [A + B] * m
        k += m
    return np.c_[base, np.array(rows[:n])]


def _state_times(times, h) -> np.ndarray:
    """The plant's t_x before each step from times[k] (k = 0 .. len - 1): the start time,
    then times[k - 1] + h as the FMU adds them (slave.Plant.step)."""
    return np.r_[times[0], times[:-1] + h]


def _stamps(rng, times, h) -> tuple[np.ndarray, np.ndarray]:
    """The stamps t_s of the force inputs before each step: the time of the current state
    or, at random from the second step on, of the one before it (a Jacobi host passes the
    process outputs of the previous communication point); and which one (1: previous)."""
    t_x = _state_times(times, h)
    prev = (rng.random(len(times)) < 0.5).astype(int)
    prev[0] = 0
    return np.where(prev == 1, np.r_[t_x[0], t_x[:-1]], t_x), prev


@pytest.mark.parametrize("integrator", [0, 1])
def test_random_inputs_with_the_force_jacobian(fmus, tmp_path_factory, integrator):
    py_fmu, c_fmu = fmus
    rec = dataclasses.replace(PlantFmuParams(), force_jacobian=1, h_max=T / 2,
                              integrator=integrator)
    params = {"force_jacobian": 1, "h_max": T / 2, "integrator": integrator}
    rng = np.random.default_rng(11 + integrator)
    n = 300
    times = np.arange(n + 1) * T
    t_s, prev = _stamps(rng, times, T)
    u = np.c_[_table(rng, n + 1), t_s]
    outs = OUTPUTS + ("t_x",)
    _, y_py = drive(py_fmu, u, times, params, h=T, inputs=STAMPED, outputs=outs)
    _, y_c = drive(c_fmu, u, times, params, h=T, inputs=STAMPED, outputs=outs)
    assert np.all(np.isfinite(y_c))
    assert 100 < prev.sum() < 200                          # both states, many times each
    # t_x: the time of the state after each step, in both
    np.testing.assert_array_equal(y_c[:, -1], np.r_[times[0], times[:-1] + T])
    np.testing.assert_array_equal(y_py[:, -1], y_c[:, -1])
    # the setups' rounding (constants equal to rounding, test_plant_native.py) through a
    # stiff contact: seen 4e-12 (RK4) and 1e-11 (DOP853)
    assert np.max(column_rel_diff(y_py, y_c)) < 5e-11
    _, y_held = drive(c_fmu, u, times, {**params, "force_jacobian": 0}, h=T, inputs=STAMPED,
                      outputs=outs)
    assert np.max(column_rel_diff(y_c, y_held)) > 1e-3      # the Jacobians act
    _, y_now = drive(c_fmu, np.c_[u[:, :-1], _state_times(times, T)], times, params, h=T,
                     inputs=STAMPED, outputs=outs)
    assert np.max(column_rel_diff(y_c, y_now)) > 1e-9       # the stamp chooses the state
    y_c = y_c[:, :-1]
    if integrator:
        return
    probe = Probe(compile_probe(tmp_path_factory.mktemp("plant_probe_fj")))
    kc, _, _ = probe.build(_vector(rec))
    # the C integrators themselves, on the Python arm's constants: Python's RK4 and DOP853
    # stage forces (DOP853 with numpy's stage sums: to rounding)
    arm_py = model.build(rec)
    k_py = flat_constants(arm_py.scalar)
    for row in u[:20]:
        x0 = model.initial_state(arm_py).tolist()
        lin = model.linear_force_of(arm_py, x0, row[4:8].tolist(), row[8:12].tolist())
        args = (row[:2].tolist(), row[2:4].tolist(), T / 2, 2)
        assert probe.step_linear(k_py, x0, *args, lin).tolist() == \
            model.step_list(arm_py, x0, *args[:2], T, 2, "rk4", lin=lin)
    arm = dataclasses.replace(model.build(rec), scalar=constants_from_flat(kc))
    x = x_prev = model.initial_state(arm).tolist()
    rows = [outputs(arm, x)]
    n_sub = max(1, math.ceil(T / rec.h_max - 1e-9))
    for row, before in zip(u[:-1], prev):
        lin = model.linear_force_of(arm, x_prev if before else x, row[4:8].tolist(),
                                    row[8:12].tolist())
        x, x_prev = model.step_list(arm, x, row[:2].tolist(), row[2:4].tolist(), T, n_sub,
                                    "rk4", lin=lin), x
        rows.append(outputs(arm, x))
    np.testing.assert_array_equal(y_c, np.array(rows))
    assert OUTPUTS.index("x_tip[1]") == 12


def _run_stamped(fmu, name, u, times, stamps):
    """Start at times[0] with force_jacobian = 1, then step from times[k] by T with the
    inputs u[k] and the stamp stamps[k]: the outputs (OUTPUTS and t_x) after each step
    (None where the step was refused, the next step taken from the FMU state got before
    it, as FMI 2.0 redoes a step), the step statuses and the errors logged."""
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    ivr, ovr = [vr[n] for n in STAMPED], [vr[n] for n in OUTPUTS + ("t_x",)]
    s = slave(fmu, extract(str(fmu)), name)
    s.setupExperiment(startTime=float(times[0]))
    s.setReal([vr["force_jacobian"], vr["h_max"]], [1.0, T / 2])
    s.enterInitializationMode()
    s.exitInitializationMode()
    rows, status = [], []
    for k in range(len(times) - 1):
        s.setReal(ivr, [*map(float, u[k]), float(stamps[k])])
        before = s.getFMUstate()
        try:
            s.doStep(float(times[k]), T)
            status.append(0)
            rows.append(s.getReal(ovr))
        except FMICallException as e:
            status.append(e.status)
            rows.append(None)
            s.setFMUstate(before)
        s.freeFMUstate(before)
    s.terminate()
    s.freeInstance()
    return rows, status, [m for inst, st, m in s.log.messages if inst == name and st >= 3]


@pytest.mark.parametrize("case", ["no previous state", "two steps old", "between the two",
                                  "unconnected"])
def test_a_stamp_of_neither_state_is_refused_with_the_python_message(fmus, case):
    """fmi2Discard with the Python plant's words (the times as Python prints them); the
    state stays as it was, and the step taken again with a right stamp goes on as the
    Python plant does."""
    py_fmu, c_fmu = fmus
    t0 = 0.25
    times = t0 + np.arange(6) * T
    u = _table(np.random.default_rng(5), 6)
    t_x = _state_times(times, T)
    stamps = t_x.copy()
    bad = {"no previous state": (0, t0 - T), "two steps old": (3, t_x[1]),
           "between the two": (3, 0.5 * (t_x[2] + t_x[3])), "unconnected": (2, 0.0)}[case]
    stamps[bad[0]] = bad[1]
    # the refused step is taken again from the same time with the right stamp
    times_again = np.insert(times, bad[0] + 1, times[bad[0]])
    u_again = np.insert(u, bad[0] + 1, u[bad[0]], axis=0)
    stamps_again = np.insert(stamps, bad[0] + 1, t_x[bad[0]])
    runs = {f.stem: _run_stamped(f, "stamp", u_again, times_again, stamps_again)
            for f in (py_fmu, c_fmu)}
    (y_py, st_py, err_py), (y_c, st_c, err_c) = runs["Plant"], runs["PlantNative"]
    assert st_c == [0] * bad[0] + [2] + [0] * (len(times) - 1 - bad[0])     # fmi2Discard
    assert st_py == st_c
    k = bad[0]
    held = f"{float(t_x[k])!r} s" + ("" if k == 0 else f" and {float(t_x[k - 1])!r} s")
    said = ("with force_jacobian = 1 the force inputs must describe the tool state at the "
            f"current or the previous communication point ({held}), but their stamp t_s is "
            f"{float(bad[1])!r} s: connect the process's t_s to the plant's t_s")
    assert err_c == [f"PlantNative 'stamp' failed at t = {float(times[k])!r} s: ModelError: "
                     + said]
    assert err_py == [err_c[0].replace("PlantNative '", "Plant '", 1)]
    kept = [j for j, r in enumerate(y_c) if r is not None]
    y_c, y_py = np.array([y_c[j] for j in kept]), np.array([y_py[j] for j in kept])
    np.testing.assert_array_equal(y_c[:, -1], (times_again[:-1] + T)[kept])
    np.testing.assert_array_equal(y_py[:, -1], y_c[:, -1])
    assert np.max(column_rel_diff(y_py[:, :-1], y_c[:, :-1])) < 5e-11


def test_the_fmu_state_carries_the_previous_state(fmus):
    """Jacobi stamps: saved mid-run (the next step's force about the state before), run on,
    restored and deserialized: the same continuation bit for bit, which is the run's own
    and the Python FMU's (to the setups' rounding)."""
    py_fmu, c_fmu = fmus
    n = 120
    times = np.arange(n + 1) * T
    rng = np.random.default_rng(3)
    t_s, prev = _stamps(rng, times, T)
    prev[60] = 1
    t_s[60] = _state_times(times, T)[59]
    u = np.c_[_table(rng, n + 1), t_s]
    md = read_model_description(str(c_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    ivr, ovr = [vr[k] for k in STAMPED], [vr[k] for k in OUTPUTS + ("t_x",)]
    s = slave(c_fmu, extract(str(c_fmu)), "state")
    s.setupExperiment(startTime=0.0)
    s.setReal([vr["force_jacobian"], vr["h_max"]], [1.0, T / 2])
    s.enterInitializationMode()
    s.exitInitializationMode()

    def steps(k0, k1):
        rows = []
        for k in range(k0, k1):
            s.setReal(ivr, list(u[k]))
            s.doStep(times[k], T)
            rows.append(s.getReal(ovr))
        return np.array(rows)

    first = steps(0, 60)
    state = s.getFMUstate()
    blob = s.serializeFMUstate(state)
    ref = steps(60, n)
    s.setFMUstate(state)
    np.testing.assert_array_equal(steps(60, n), ref)
    again = s.deSerializeFMUstate(blob)
    s.setFMUstate(again)
    np.testing.assert_array_equal(steps(60, n), ref)
    s.freeFMUstate(state)
    s.freeFMUstate(again)
    s.terminate()
    s.freeInstance()
    _, y_c = drive(c_fmu, u, times, {"force_jacobian": 1, "h_max": T / 2}, h=T,
                   inputs=STAMPED, outputs=OUTPUTS + ("t_x",))
    np.testing.assert_array_equal(np.r_[first, ref], y_c[1:])
    _, y_py = drive(py_fmu, u, times, {"force_jacobian": 1, "h_max": T / 2}, h=T,
                    inputs=STAMPED, outputs=OUTPUTS + ("t_x",))
    assert np.max(column_rel_diff(y_py, y_c)) < 5e-11
