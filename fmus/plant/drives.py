"""The drives' limits at the joints (readme, "Drives"): torque saturation and joint friction.

``tau_applied = clip(tau, -tau_max, tau_max) - f_c tanh(dq_r / dq_reg) - f_v dq_r`` [N.m],
the clip with ``saturation = 1`` (once per step, on the held input), the friction with
``friction = 1`` (at every stage of the integrator). Standard library only; the C twin
computes the same in the same order (fmus/plant/native/drives.c).
"""
from __future__ import annotations

import math
from typing import NamedTuple

from .scalar import dynamics


class Drives(NamedTuple):
    """The drives' limits of one parameter set, at the joint side (two joints)."""
    saturation: bool
    tau_max: tuple            # (N m, N m)
    friction: bool
    f_c: tuple                # Coulomb (N m, N m)
    f_v: tuple                # viscous (N m s/rad, N m s/rad)
    dq_reg: float             # rad/s: tanh(dq / dq_reg) in place of sign(dq)


def of(p) -> Drives | None:
    """The drives of a parameter record (``PlantFmuParams``), or None where both switches are
    off (ideal torque sources: the plant's equations exactly as without drives)."""
    sat, fric = bool(getattr(p, "saturation", 0)), bool(getattr(p, "friction", 0))
    if not (sat or fric):
        return None
    return Drives(sat, (float(p.tau_max1), float(p.tau_max2)), fric,
                  (float(p.f_c1), float(p.f_c2)), (float(p.f_v1), float(p.f_v2)),
                  float(p.dq_reg))


def saturate(d: Drives | None, tau) -> list:
    """The commanded torques after the saturation: clip(tau_i, -tau_max_i, tau_max_i) where
    ``saturation`` is on, else tau unchanged (as a list of two floats)."""
    t0, t1 = float(tau[0]), float(tau[1])
    if d is None or not d.saturation:
        return [t0, t1]
    m0, m1 = d.tau_max
    return [min(max(t0, -m0), m0), min(max(t1, -m1), m1)]


def friction_torque(d: Drives | None, dq0: float, dq1: float) -> tuple:
    """The joint friction torques (f_c tanh(dq / dq_reg) + f_v dq per joint) at the joint
    rates dq0, dq1; zeros where ``friction`` is off."""
    if d is None or not d.friction:
        return 0.0, 0.0
    (c0, c1), (v0, v1), s = d.f_c, d.f_v, d.dq_reg
    return (c0 * math.tanh(dq0 / s) + v0 * dq0, c1 * math.tanh(dq1 / s) + v1 * dq1)


def applied_torque(d: Drives | None, tau_sat, dq0: float, dq1: float) -> tuple:
    """tau_applied: the saturated torques less the friction at the joint rates."""
    f0, f1 = friction_torque(d, dq0, dq1)
    return tau_sat[0] - f0, tau_sat[1] - f1


def friction_power(d: Drives | None, dq0: float, dq1: float) -> float:
    """The power the joint friction dissipates (W, >= 0): sum_i friction_i dq_i."""
    f0, f1 = friction_torque(d, dq0, dq1)
    return f0 * dq0 + f1 * dq1


def scalar_dynamics(d: Drives):
    """:func:`.scalar.dynamics` with the joint friction of ``d`` taken from tau at every call
    (the right-hand side the scalar integrators call, same arguments)."""
    (c0, c1), (v0, v1), s = d.f_c, d.f_v, d.dq_reg
    tanh = math.tanh

    def rhs(c, q, dq, F0, F1, tau):
        w0, w1 = dq[0], dq[1]
        return dynamics(c, q, dq, F0, F1, (tau[0] - (c0 * tanh(w0 / s) + v0 * w0),
                                           tau[1] - (c1 * tanh(w1 / s) + v1 * w1)))
    return rhs
