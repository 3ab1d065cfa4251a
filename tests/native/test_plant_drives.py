"""PlantNative's drives' limits (fmus/plant/native/drives.h) against the Python plant's
(fmus/plant/drives.py): torque saturation and joint friction on random held torques that
cross the limits, bit for bit against the Python plant on the C arm's constants (RK4; DOP853
with sequential stage sums) and to 1e-12 of each output's range against the Python FMU; the
same messages for bad drive parameters; tau_applied restored with the FMU state."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from fmpy import extract, read_model_description

from native_drive import slave
from fmus.plant import drives, model
from fmus.plant.params import PlantFmuParams
from plant_drive import INPUTS, OUTPUTS, T, column_rel_diff, drive, random_table
from plant_twin import constants_from_flat, dop853_sequential, outputs
from test_plant_native import _changes, _errors, _vector, c_fmu, probe, py_fmu  # noqa: F401

APPLIED = ("tau_applied[1]", "tau_applied[2]")
#: limits the random torques (spread 3 and 1.5 N m) cross often, the default friction
#: (1.28 / 1.0 N m Coulomb) and a rate scale the RK4 substeps resolve
CASES = {
    "saturation and friction, rk4, T": (dict(saturation=1, tau_max1=2.0, tau_max2=0.8,
                                             friction=1), "T", 0),
    "saturation, dop853, random steps": (dict(saturation=1, tau_max1=1.5, tau_max2=1.0,
                                              integrator=1), "random", 1),
    "friction, dop853, T/4 substeps": (dict(friction=1, f_v1=2.0, dq_reg=5e-3, integrator=1,
                                            h_max=T / 4), "T", 1),
    "friction, rk4, random steps": (dict(friction=1, f_c2=3.0, h_max=1e-3), "random", 0),
}


def _twin(rec, kc, u, times, integrator) -> np.ndarray:
    """The Python plant's steps (slave.Plant.step with the drives) on the C arm's constants:
    the outputs and tau_applied after initialization and after each step."""
    arm = dataclasses.replace(model.build(rec), scalar=constants_from_flat(kc))
    d = drives.of(rec)
    x, held = model.initial_state(arm).tolist(), [0.0, 0.0]
    rows = [outputs(arm, x) + list(model.applied_torque(d, held, x[6:8]))]
    for k, h in enumerate(np.diff(times)):
        tau, F = [float(u[k, 0]), float(u[k, 1])], [float(u[k, 2]), float(u[k, 3])]
        n_sub = max(1, math.ceil(h / rec.h_max - 1e-9))
        if integrator:
            x = dop853_sequential(arm.scalar, x, drives.saturate(d, tau), F[0], F[1], h / n_sub,
                                  n_sub, drives.scalar_dynamics(d) if d.friction else
                                  model.scalar.dynamics)
        else:
            x = model.step_list(arm, x, tau, F, h, n_sub, "rk4", d)
        held = tau
        rows.append(outputs(arm, x) + list(model.applied_torque(d, held, x[6:8])))
    return np.array(rows)


@pytest.mark.parametrize("case", list(CASES))
def test_drives_agree_bit_for_bit(py_fmu, c_fmu, probe, case):
    extra, steps, integrator = CASES[case]
    rec = dataclasses.replace(PlantFmuParams(), **extra)
    rng = np.random.default_rng(sorted(CASES).index(case) + 11)
    n = 300
    u = random_table(rng, n + 1)
    if steps == "T":
        times = np.arange(n + 1) * T
    else:
        times = np.r_[0.0, np.cumsum(rng.uniform(0.0, 2 * T, n))]
    names = OUTPUTS + APPLIED
    _, y_py = drive(py_fmu, u, times, _changes(rec), outputs=names)
    _, y_c = drive(c_fmu, u, times, _changes(rec), outputs=names)
    kc, _, _ = probe.build(_vector(rec))
    np.testing.assert_array_equal(y_c, _twin(rec, kc, u, times, integrator))
    assert np.max(column_rel_diff(y_py, y_c)) < 1e-12
    applied = y_c[1:, len(OUTPUTS):]
    if rec.saturation:                           # the limits were crossed often
        assert np.mean(np.abs(u[:n, 0]) > rec.tau_max1) > 0.1
        if not rec.friction:
            assert np.max(np.abs(applied[:, 0])) == rec.tau_max1
    if rec.friction:                             # the friction shows in tau_applied
        assert np.max(np.abs(applied - np.clip(u[:n, :2], -99, 99))) > 0.1


@pytest.mark.parametrize("bad, name", [
    ({"tau_max1": -1.0}, "tau_max1"), ({"tau_max2": float("inf")}, "tau_max2"),
    ({"f_c1": -0.1}, "f_c1"), ({"f_v2": -1e-6}, "f_v2"), ({"dq_reg": 0.0}, "dq_reg"),
    ({"saturation": 0.5}, "saturation"), ({"friction": 2.0}, "friction"),
])
def test_bad_drive_parameters_give_the_same_message(py_fmu, c_fmu, bad, name):
    msgs = {f.stem: _errors(f, "bad", bad)[0] for f in (py_fmu, c_fmu)}
    for m in msgs.values():
        assert f"parameter {name} " in m, msgs
    assert msgs["Plant"].split("invalid parameters: ")[1] == \
        msgs["PlantNative"].split("invalid parameters: ")[1]


@pytest.mark.parametrize("which", ["py", "c"])
def test_tau_applied_comes_back_with_the_fmu_state(py_fmu, c_fmu, which):
    """The torque held over the last step is part of the state: restored, tau_applied is
    the saved one's, not the last input's."""
    fmu = py_fmu if which == "py" else c_fmu
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    ivr, avr = [vr[n] for n in INPUTS], [vr[n] for n in APPLIED]
    s = slave(fmu, extract(str(fmu)), "state")
    s.setupExperiment(startTime=0.0)
    s.setReal([vr["saturation"], vr["tau_max1"]], [1.0, 2.0])
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.setReal(ivr, [5.0, -0.3, 0.0, 0.0])
    s.doStep(0.0, T)
    state = s.getFMUstate()
    saved = s.getReal(avr)
    assert saved == [2.0, -0.3]
    s.setReal(ivr, [-1.0, 0.7, 0.0, 0.0])
    s.doStep(T, T)
    assert s.getReal(avr) == [-1.0, 0.7]
    s.setFMUstate(state)
    assert s.getReal(avr) == saved
    s.freeFMUstate(state)
    s.terminate()
    s.freeInstance()
