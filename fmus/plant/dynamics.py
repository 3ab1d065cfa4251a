"""The arm's equations as the plant evaluates them: each function takes the scalar path
of :mod:`.scalar` on an arm that has it (two links, two modes: ``arm.scalar``) when its
arguments have the shapes of that arm, and the reference N-link form of :mod:`.reference`
otherwise (any other arm, a scalar torque broadcast over the joints, ...). The two give
the same values (``tests/plant/test_plant_scalar_path.py``); ``dataclasses.replace(arm,
scalar=None)`` is the same arm on the reference form.
"""
from __future__ import annotations

import numpy as np

from . import reference, scalar
from .arm import Arm

#: index of each entry of a symmetric 6 x 6 matrix in its upper triangle, row by row
SYM6 = np.array([[0, 1, 2, 3, 4, 5], [1, 6, 7, 8, 9, 10], [2, 7, 11, 12, 13, 14],
                 [3, 8, 12, 15, 16, 17], [4, 9, 13, 16, 18, 19], [5, 10, 14, 17, 19, 20]])


def as_floats(arm: Arm, v, n: int):
    """``v`` as a list of n floats if the arm has the scalar path and v has shape (n,);
    otherwise None (the caller takes the reference form, with its own broadcasting and
    errors). A list of n values whose first and last are floats is taken as it is (the
    FMU's state and inputs, made by ``tolist``; checking every element cost more than
    the conversion it saves)."""
    if arm.scalar is None:
        return None
    if type(v) is list and len(v) == n and type(v[0]) is float and type(v[-1]) is float:
        return v                # already one (the FMU's state, its inputs): read only
    v = np.asarray(v, dtype=float)
    return v.tolist() if v.shape == (n,) else None


def mass_matrix(arm: Arm, q) -> np.ndarray:
    """Inertia matrix M(q) (nq x nq), symmetric positive definite (eq. 6-7)."""
    ql = as_floats(arm, q, 6)
    if ql is None:
        return reference.mass_matrix(arm, q)
    return np.array(scalar.mass_matrix_and_bias(arm.scalar, ql, scalar.ZERO6)[:21])[SYM6]


def bias(arm: Arm, q, dq) -> np.ndarray:
    """C(q, q') q' + G(q) (without damping and stiffness)."""
    ql, dql = as_floats(arm, q, 6), as_floats(arm, dq, 6)
    if ql is None or dql is None:
        return reference.bias(arm, q, dq)
    return np.array(scalar.mass_matrix_and_bias(arm.scalar, ql, dql)[21:])


def mass_matrix_and_bias22(arm: Arm, q, dq) -> scalar.MassAndBias | None:
    """The two-link, two-mode path's M(q) (upper triangle, row by row: 21 floats) and
    C(q, q') q' + G(q) (6 floats) in one evaluation (:class:`.scalar.MassAndBias`, a tuple of
    27 floats): the values of :func:`mass_matrix` and :func:`bias`; None without that
    path."""
    ql, dql = as_floats(arm, q, 6), as_floats(arm, dq, 6)
    if ql is None or dql is None:
        return None
    return scalar.mass_matrix_and_bias(arm.scalar, ql, dql)


def forward_dynamics(arm: Arm, q, dq, tau, F_tip=(0.0, 0.0)) -> np.ndarray:
    """q'' from M q'' + C q' + D q' + K q + G = [tau; 0] + J_tip^T F_tip (eq. 6-7).

    On the scalar path M is factored by Cholesky; where rounding makes M not numerically
    positive definite (:func:`.scalar.forward_dynamics` gives None) the reference LU solve
    decides."""
    ql, dql = as_floats(arm, q, 6), as_floats(arm, dq, 6)
    tl, Fl = as_floats(arm, tau, 2), as_floats(arm, F_tip, 2)
    if ql is not None and dql is not None and tl is not None and Fl is not None:
        ddq = scalar.forward_dynamics(arm.scalar, ql, dql, tl, Fl[0], Fl[1])
        if ddq is not None:
            return np.array(ddq)
    return reference.forward_dynamics(arm, q, dq, tau, F_tip)


def tip_position(arm: Arm, q) -> np.ndarray:
    """Tool tip position (2,) in the world frame, deflections included (eq. 8)."""
    ql = as_floats(arm, q, 6)
    if ql is None:
        return reference.tip_position(arm, q)
    return np.array(scalar.tip_position_and_velocity(arm.scalar.kinematics, ql))


def tip_velocity(arm: Arm, q, dq) -> np.ndarray:
    """Tool tip velocity (2,) in the world frame."""
    ql, dql = as_floats(arm, q, 6), as_floats(arm, dq, 6)
    if ql is None or dql is None:
        return tip_jacobian(arm, q) @ np.asarray(dq, float)
    return np.array(scalar.tip_position_and_velocity(arm.scalar.kinematics, ql, dql)[2:])


def tip_jacobian(arm: Arm, q) -> np.ndarray:
    """d x_tip / dq (2 x nq) = [J_rq_r, J_rq_f] of eq. 8 (in world coordinates)."""
    ql = as_floats(arm, q, 6)
    if ql is None:
        return reference.tip_jacobian(arm, q)
    return scalar.tip_jacobian(arm.scalar.kinematics, ql)


def tip_jacobian_dot(arm: Arm, q, dq) -> np.ndarray:
    """d/dt of :func:`tip_jacobian` (2 x nq) (eq. 9)."""
    ql, dql = as_floats(arm, q, 6), as_floats(arm, dq, 6)
    if ql is None or dql is None:
        return reference.tip_jacobian_dot(arm, q, dq)
    return scalar.tip_jacobian_dot(arm.scalar.kinematics, ql, dql)


def generalized_tip_force(arm: Arm, q, F_tip) -> np.ndarray:
    """J_tip^T F_tip (nq,): the generalized force of a world-frame tip force (eq. 10)."""
    return tip_jacobian(arm, q).T @ np.asarray(F_tip, float)


def kinetic_energy(arm: Arm, q, dq) -> float:
    """T = 1/2 q'^T M(q) q' (J)."""
    ql, dql = as_floats(arm, q, 6), as_floats(arm, dq, 6)
    if ql is None or dql is None:
        return reference.kinetic_energy(arm, q, dq)
    return scalar.kinetic_energy(arm.scalar, ql, dql)


def potential_energy(arm: Arm, q) -> float:
    """Elastic energy 1/2 q^T K q plus gravity energy (J; zero height at the base)."""
    ql = as_floats(arm, q, 6)
    if ql is None:
        return reference.potential_energy(arm, q)
    return scalar.potential_energy(arm.scalar, ql)


def total_energy(arm: Arm, x) -> float:
    """T + V at the state x = [q; q']."""
    xl = as_floats(arm, x, 12)
    if xl is None:
        return reference.total_energy(arm, x)
    return scalar.kinetic_energy(arm.scalar, xl[:6], xl[6:]) + scalar.potential_energy(arm.scalar, xl[:6])


def root_strain(arm: Arm, q) -> np.ndarray:
    """Bending strain at the root surface of each link, ``thick_i/2 * w_i''(0)`` (N,)
    (the strain gauges; sign convention in :func:`.reference.root_strain`)."""
    ql = as_floats(arm, q, 6)
    if ql is None:
        return reference.root_strain(arm, q)
    return np.array(scalar.root_strain(arm.scalar.strain, ql))
