"""The Python plant with another arm's constants, and the reference the C DOP853 is held to:
what the agreement tests of PlantNative compare it with.

* :func:`constants_from_flat` turns the 77 doubles of the C setup back into a
  ``scalar.Constants``: the Python plant run on the C arm's constants.
* :func:`dop853_sequential`: ``integrators.runge_kutta_scalar`` with the DOP853 tableau,
  its stage sums written out left to right (numpy's BLAS sums them in another order).
* :func:`run_model`: the Plant FMU's step (``slave.Plant.step``) and outputs in-process.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from fmus.plant import integrators, model, scalar

DOP853 = integrators.TABLEAUX["dop853"]


def constants_from_flat(k) -> scalar.Constants:
    k = [float(v) for v in k]
    return scalar.Constants(kinematics=scalar.Kinematics(*k[0:8]), inertia=scalar.Inertia(*k[8:24]),
                          gravity=scalar.Gravity(*k[24:32]), mass=scalar.MassMatrix(*k[32:53]),
                          stiffness=scalar.StiffnessDamping(*k[53:65]),
                          strain=scalar.Strain(*k[65:71]), factor=scalar.Factor(*k[71:77]))


def dop853_sequential(c: scalar.Constants, x, tau, F0, F1, hs, n_sub,
                      dynamics=scalar.dynamics) -> list | None:
    """n_sub DOP853 substeps of hs on scalar.dynamics (or ``dynamics``, of its signature),
    every stage sum from left to right."""
    A, b = DOP853.A.tolist(), DOP853.b.tolist()
    s = len(b)
    x = list(x)
    for _ in range(n_sub):
        k = []
        for i in range(s):
            if i:
                y = []
                for m in range(12):
                    acc = 0.0
                    for j in range(i):
                        acc += A[i][j] * k[j][m]
                    y.append(x[m] + hs * acc)
            else:
                y = list(x)
            a = dynamics(c, y[:6], y[6:], F0, F1, tau)
            if a is None:
                return None
            k.append(y[6:] + list(a))
        for m in range(12):
            acc = 0.0
            for i in range(s):
                acc += b[i] * k[i][m]
            x[m] = x[m] + hs * acc
    return x


def outputs(arm, x) -> list:
    """The Plant FMU's outputs (plant_drive.OUTPUTS order) at state x, as the slave
    publishes them."""
    (px, py), (vx, vy) = model.tip_state(arm, x)
    strain, rigid, energy = model.state_signals(arm, x)
    return [*x[:2], *x[6:8], *x[2:6], *x[8:], px, py, vx, vy, *strain, px - rigid[0],
            py - rigid[1], energy]


def run_model(arm, x0, u, h, h_max, integrator=0, constants=None, t0=0.0) -> np.ndarray:
    """slave.Plant's steps of h from t0 + k h with the inputs u[k] (tau, F_tip; or tau,
    F_tip, dF_dx, dF_dv, t_s: force_jacobian = 1, the force linear about the state whose
    time is t_s, the current one or the one before the last step, as slave.Plant._state_at
    chooses it), in-process, on ``constants`` (default: the arm's own); DOP853 with
    sequential stage sums (without the force Jacobian). The outputs after each step and at
    the start: len(u) + 1 rows."""
    if constants is not None:
        arm = dataclasses.replace(arm, scalar=constants)
    n_sub = max(1, math.ceil(h / h_max - 1e-9))
    x = list(x0)
    t_x, prev = t0, None          # the time of x; the state before the last step, its time
    rows = [outputs(arm, x)]
    for k, row in enumerate(u):
        tau, F = [float(row[0]), float(row[1])], [float(row[2]), float(row[3])]
        lin = None
        if len(row) > 4:
            t_s = float(row[12])
            base = x if t_s == t_x else prev[0] if prev and t_s == prev[1] else None
            assert base is not None, f"stamp t_s = {t_s!r} s of neither state"
            lin = model.linear_force_of(arm, base, [float(v) for v in row[4:8]],
                                        [float(v) for v in row[8:12]])
        if integrator:
            assert lin is None
            x_next = dop853_sequential(arm.scalar, x, tau, F[0], F[1], h / n_sub, n_sub)
        else:
            x_next = model.step_list(arm, x, tau, F, h, n_sub, "rk4", lin=lin)
        prev, x = (x, t_x), x_next
        t_x = (t0 + k * h) + h                 # the communication point plus the step
        rows.append(outputs(arm, x))
    return np.array(rows)
