"""The arm at rest under gravity: the links' static sag and the joint angles that put the
sagged tool at a point (readme, "At rest under gravity").

:func:`static_sag` ``(arm, q_r) -> q_f`` [m kg^0.5] is the readable form (any arm, numpy);
:func:`static_sag_scalar` ``(constants, t1, t2)`` the same in floats on the two-link,
two-mode path, what the FMUs and the C twins run;
:func:`holding_torque` [N.m], :func:`rest_pose` [rad]. Zero sag without gravity.
"""
from __future__ import annotations

import numpy as np

from . import reference, scalar
from .arm import Arm

#: at most this many fixed-point iterations, each stopping once no modal coordinate moves
#: by more than SAG_RTOL of the largest (the C twins use the same two numbers)
SAG_ITERATIONS = 40
SAG_RTOL = 1e-13


def no_sag_message(who: str, q_r) -> str:
    """The words of a missing static sag at the joint angles q_r (the C twins' too)."""
    return (f"{who} has no static sag under gravity at q_r = [{float(q_r[0])!r}, "
            f"{float(q_r[1])!r}] rad (the fixed point K q_f = -G_f(q_r, q_f) does not "
            f"converge: the links buckle under their weight)")


def static_sag(arm: Arm, q_r) -> np.ndarray | None:
    """q_f of the arm at rest under gravity at the joint angles q_r (module docstring):
    zeros without gravity; None when the fixed point does not converge (no static sag:
    the links buckle under their weight)."""
    N, nq = arm.N, arm.nq
    qf = np.zeros(nq - N)
    if arm.g == 0.0:
        return qf
    Kf = np.asarray(arm.K)[N:, N:]
    q_r = np.asarray(q_r, float)
    for _ in range(SAG_ITERATIONS):
        G = reference.gravity_vector(arm, np.concatenate([q_r, qf]))
        qn = -np.linalg.solve(Kf, G[N:])
        step = float(np.max(np.abs(qn - qf)))
        qf = qn
        if step <= SAG_RTOL * float(np.max(np.abs(qn))):
            return qf
    return None


def static_sag_scalar(c: scalar.Constants, t1: float, t2: float) -> tuple | None:
    """:func:`static_sag` in floats for the two-link, two-mode arm with the scalar-path
    constants ``c`` (its modal stiffness blocks, one per link): a tuple of the four modal
    coordinates, or None."""
    k00, k01, k10, k11, k22, k23, k32, k33 = c.stiffness[:8]
    dk1 = k00 * k11 - k01 * k10
    dk2 = k22 * k33 - k23 * k32
    s0 = s1 = s2 = s3 = 0.0
    if c.gravity.g == 0.0:
        return s0, s1, s2, s3
    for _ in range(SAG_ITERATIONS):
        h = scalar.mass_matrix_and_bias(c, [t1, t2, s0, s1, s2, s3], scalar.ZERO6)[21:]
        n0 = -(k11 * h[2] - k01 * h[3]) / dk1
        n1 = -(k00 * h[3] - k10 * h[2]) / dk1
        n2 = -(k33 * h[4] - k23 * h[5]) / dk2
        n3 = -(k22 * h[5] - k32 * h[4]) / dk2
        step = max(abs(n0 - s0), abs(n1 - s1), abs(n2 - s2), abs(n3 - s3))
        s0, s1, s2, s3 = n0, n1, n2, n3
        if step <= SAG_RTOL * max(abs(n0), abs(n1), abs(n2), abs(n3)):
            return s0, s1, s2, s3
    return None


def sag(arm: Arm, q_r) -> np.ndarray | None:
    """The static sag by the scalar path where the arm has it, else the readable form."""
    if arm.scalar is not None:
        s = static_sag_scalar(arm.scalar, float(q_r[0]), float(q_r[1]))
        return None if s is None else np.array(s)
    return static_sag(arm, q_r)


def holding_torque(arm: Arm, q) -> np.ndarray:
    """The joint torque that holds the arm at rest at q (no tip force): G_r(q)."""
    return reference.gravity_vector(arm, np.asarray(q, float))[:arm.N]


#: the rest pose (:func:`rest_pose`): at most this many iterations, each stopping once no
#: joint angle moves by more than this (rad)
POSE_ITERATIONS = 50
POSE_ATOL = 1e-14


def rest_pose(arm: Arm, x, rigid_ik) -> np.ndarray | None:
    """Joint angles q_r at which the arm at rest, sagged under gravity, has its tool at the
    world point ``x``: the fixed point q_r <- rigid_ik(x - d(q_r)), d(q_r) the tool's static
    deflection (the sagged tip minus the rigid tip at q_r), from the rigid pose
    ``rigid_ik(x)``. ``rigid_ik``: the rigid inverse kinematics of the wanted branch
    (point -> q_r, ValueError out of reach). The rigid pose without gravity; None when a
    sag or the iteration does not converge."""
    x = np.asarray(x, float)
    q_r = np.asarray(rigid_ik(x), float)
    if arm.g == 0.0:
        return q_r
    zeros = np.zeros(arm.nq - arm.N)
    for _ in range(POSE_ITERATIONS):
        q_f = sag(arm, q_r)
        if q_f is None:
            return None
        d = (reference.tip_position(arm, np.concatenate([q_r, q_f]))
             - reference.tip_position(arm, np.concatenate([q_r, zeros])))
        qn = np.asarray(rigid_ik(x - d), float)
        step = float(np.max(np.abs(qn - q_r)))
        q_r = qn
        if step <= POSE_ATOL:
            return q_r
    return None
