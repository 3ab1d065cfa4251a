"""Fixed-step explicit Runge-Kutta schemes for x = [q; q'] with the inputs held over the
step: the tableaux (classical RK4; Dormand & Prince's 8th-order DOP853 taken from scipy,
used on a fixed grid without error control), the stage loop on any right-hand side, and the
same schemes in scalars on the two-link, two-mode right-hand side of :mod:`.scalar`.
``n_sub`` substeps of exactly ``h / n_sub`` each (no accumulated time). Readme,
"Integrator".
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple

import numpy as np

from .scalar import Constants, Kinematics, dynamics, tip_position_and_velocity


class Tableau(NamedTuple):
    """Butcher tableau of an explicit scheme: stage matrix A (s x s, strictly lower) and
    weights b (s,); read-only arrays."""
    A: np.ndarray
    b: np.ndarray


def _tableau(A, b) -> Tableau:
    A, b = np.array(A, float), np.array(b, float)
    A.setflags(write=False)
    b.setflags(write=False)
    return Tableau(A, b)


def _rk4() -> Tableau:
    return _tableau([[0, 0, 0, 0], [0.5, 0, 0, 0], [0, 0.5, 0, 0], [0, 0, 1.0, 0]],
                    np.array([1, 2, 2, 1], float) / 6.0)


def _dop853() -> Tableau:
    # scipy.integrate costs a fraction of a second to import: only a DOP853 plant pays it
    from scipy.integrate._ivp import dop853_coefficients as c
    return _tableau(c.A[:c.N_STAGES, :c.N_STAGES], c.B)


class _Tableaux(Mapping):
    """The schemes by name, each built on first use."""

    _MAKE = {"rk4": _rk4, "dop853": _dop853}

    def __init__(self):
        self._built: dict[str, Tableau] = {}

    def __getitem__(self, method: str) -> Tableau:
        if method not in self._built:
            self._built[method] = self._MAKE[method]()
        return self._built[method]

    def __iter__(self):
        return iter(self._MAKE)

    def __len__(self) -> int:
        return len(self._MAKE)


#: the schemes by name: "rk4" (4 stages) and "dop853" (12 stages;
#: ``scipy.integrate._ivp.dop853_coefficients``, present since scipy 1.4)
TABLEAUX = _Tableaux()
#: the RK4 weights as floats, for the scalar scheme
RK4_WEIGHTS = tuple(TABLEAUX["rk4"].b.tolist())


class LinearForce(NamedTuple):
    """F_tip linear in the tool's state over a step (the plant's ``force_jacobian``):
    F = F_tip + dF_dx (x_tip - tip0[:2]) + dF_dv (v_tip - tip0[2:]), the Jacobians row-major
    2x2 (world frame), tip0 = (x_tip, v_tip) at the step's start."""
    dF_dx: tuple        # 4 floats, N/m
    dF_dv: tuple        # 4 floats, N.s/m
    tip0: tuple         # 4 floats: x_tip[1..2], v_tip[1..2] at the step's start


def linear_force(k: Kinematics, lin: LinearForce, F0: float, F1: float, q, dq) -> tuple:
    """The force of ``lin`` at the stage (q, dq): (F0, F1) plus the linear terms, in the
    operation order of the C twin (``fmus/plant/native/model.c`` force_at)."""
    px, py, vx, vy = tip_position_and_velocity(k, q, dq)
    x0, y0, vx0, vy0 = lin.tip0
    d0, d1, d2, d3 = px - x0, py - y0, vx - vx0, vy - vy0
    A0, A1, A2, A3 = lin.dF_dx
    B0, B1, B2, B3 = lin.dF_dv
    return (F0 + (A0 * d0 + A1 * d1) + (B0 * d2 + B1 * d3),
            F1 + (A2 * d0 + A3 * d1) + (B2 * d2 + B3 * d3))


def tableau(method: str) -> Tableau:
    """The tableau of ``method`` ("dop853" or "rk4"); ValueError for any other name."""
    if method not in TABLEAUX:
        raise ValueError(f"unknown integration method {method!r} (dop853 or rk4)")
    return TABLEAUX[method]


def runge_kutta(acceleration, x: np.ndarray, nq: int, hs: float, n_sub: int,
                tab: Tableau) -> np.ndarray:
    """``n_sub`` substeps of ``hs`` of the scheme ``tab`` for x = [q; q'] (nq each), with
    ``acceleration(q, dq)`` giving q''."""
    A, b = tab
    s = len(b)
    k = np.zeros((s, x.size))
    for _ in range(n_sub):
        for i in range(s):
            y = x + hs * (A[i, :i] @ k[:i]) if i else x
            k[i, :nq] = y[nq:]
            k[i, nq:] = acceleration(y[:nq], y[nq:])
        x = x + hs * (b @ k)
    return x


def rk4_scalar(c: Constants, x, tau, F0: float, F1: float, hs: float, n_sub: int,
               b=RK4_WEIGHTS, dynamics=dynamics, lin: LinearForce | None = None
               ) -> list | None:
    """n_sub classical RK4 substeps of hs in scalars on :func:`.scalar.dynamics`, or on a
    right-hand side of its signature (``dynamics``: with the joint friction,
    :func:`.drives.scalar_dynamics`) (x: 12 floats; tau: 2; b: the 4 weights); None where
    that gives None (M not numerically positive definite at a stage). ``lin``: the force
    of each stage by :func:`linear_force` (None: (F0, F1) held)."""
    if lin is not None:
        return _rk4_linear(c, x, tau, F0, F1, hs, n_sub, b, lin, dynamics)
    b0, b1, b2, b3 = b
    hh = 0.5 * hs
    q0, q1, q2, q3, q4, q5, v0, v1, v2, v3, v4, v5 = x
    for _ in range(n_sub):
        q = (q0, q1, q2, q3, q4, q5)
        v = (v0, v1, v2, v3, v4, v5)
        k = dynamics(c, q, v, F0, F1, tau)
        if k is None:
            return None
        a0, a1, a2, a3, a4, a5 = k
        # stage 2 at x + hs/2 k1
        y = (q0 + hh * v0, q1 + hh * v1, q2 + hh * v2, q3 + hh * v3, q4 + hh * v4, q5 + hh * v5)
        w = (v0 + hh * a0, v1 + hh * a1, v2 + hh * a2, v3 + hh * a3, v4 + hh * a4, v5 + hh * a5)
        k = dynamics(c, y, w, F0, F1, tau)
        if k is None:
            return None
        c0, c1, c2, c3, c4, c5 = k
        u0, u1, u2, u3, u4, u5 = w
        # stage 3 at x + hs/2 k2
        y = (q0 + hh * u0, q1 + hh * u1, q2 + hh * u2, q3 + hh * u3, q4 + hh * u4, q5 + hh * u5)
        w = (v0 + hh * c0, v1 + hh * c1, v2 + hh * c2, v3 + hh * c3, v4 + hh * c4, v5 + hh * c5)
        k = dynamics(c, y, w, F0, F1, tau)
        if k is None:
            return None
        e0, e1, e2, e3, e4, e5 = k
        s0, s1, s2, s3, s4, s5 = w
        # stage 4 at x + hs k3
        y = (q0 + hs * s0, q1 + hs * s1, q2 + hs * s2, q3 + hs * s3, q4 + hs * s4, q5 + hs * s5)
        w = (v0 + hs * e0, v1 + hs * e1, v2 + hs * e2, v3 + hs * e3, v4 + hs * e4, v5 + hs * e5)
        k = dynamics(c, y, w, F0, F1, tau)
        if k is None:
            return None
        f0, f1, f2, f3, f4, f5 = k
        p0, p1, p2, p3, p4, p5 = w
        # x + hs (b0 k1 + b1 k2 + b2 k3 + b3 k4)
        q0 += hs * (b0 * v0 + b1 * u0 + b2 * s0 + b3 * p0)
        q1 += hs * (b0 * v1 + b1 * u1 + b2 * s1 + b3 * p1)
        q2 += hs * (b0 * v2 + b1 * u2 + b2 * s2 + b3 * p2)
        q3 += hs * (b0 * v3 + b1 * u3 + b2 * s3 + b3 * p3)
        q4 += hs * (b0 * v4 + b1 * u4 + b2 * s4 + b3 * p4)
        q5 += hs * (b0 * v5 + b1 * u5 + b2 * s5 + b3 * p5)
        v0 += hs * (b0 * a0 + b1 * c0 + b2 * e0 + b3 * f0)
        v1 += hs * (b0 * a1 + b1 * c1 + b2 * e1 + b3 * f1)
        v2 += hs * (b0 * a2 + b1 * c2 + b2 * e2 + b3 * f2)
        v3 += hs * (b0 * a3 + b1 * c3 + b2 * e3 + b3 * f3)
        v4 += hs * (b0 * a4 + b1 * c4 + b2 * e4 + b3 * f4)
        v5 += hs * (b0 * a5 + b1 * c5 + b2 * e5 + b3 * f5)
    return [q0, q1, q2, q3, q4, q5, v0, v1, v2, v3, v4, v5]


def _rk4_linear(c: Constants, x, tau, F0: float, F1: float, hs: float, n_sub: int, b,
                lin: LinearForce, dynamics=dynamics) -> list | None:
    """:func:`rk4_scalar` with the force of ``lin`` at each stage (the stages in lists:
    the same operations as rk4_scalar's unrolled form, element by element)."""
    b0, b1, b2, b3 = b
    hh = 0.5 * hs
    k = c.kinematics
    q, v = list(x[:6]), list(x[6:])
    for _ in range(n_sub):
        k1 = dynamics(c, q, v, *linear_force(k, lin, F0, F1, q, v), tau)
        if k1 is None:
            return None
        y = [qi + hh * vi for qi, vi in zip(q, v)]
        u = [vi + hh * ai for vi, ai in zip(v, k1)]
        k2 = dynamics(c, y, u, *linear_force(k, lin, F0, F1, y, u), tau)
        if k2 is None:
            return None
        y = [qi + hh * ui for qi, ui in zip(q, u)]
        s = [vi + hh * ai for vi, ai in zip(v, k2)]
        k3 = dynamics(c, y, s, *linear_force(k, lin, F0, F1, y, s), tau)
        if k3 is None:
            return None
        y = [qi + hs * si for qi, si in zip(q, s)]
        p = [vi + hs * ai for vi, ai in zip(v, k3)]
        k4 = dynamics(c, y, p, *linear_force(k, lin, F0, F1, y, p), tau)
        if k4 is None:
            return None
        q = [qi + hs * (b0 * vi + b1 * ui + b2 * si + b3 * pi)
             for qi, vi, ui, si, pi in zip(q, v, u, s, p)]
        v = [vi + hs * (b0 * a + b1 * c2 + b2 * c3 + b3 * c4)
             for vi, a, c2, c3, c4 in zip(v, k1, k2, k3, k4)]
    return q + v


def runge_kutta_scalar(c: Constants, x: np.ndarray, tau, F0: float, F1: float, hs: float,
                       n_sub: int, tab: Tableau, dynamics=dynamics,
                       lin: LinearForce | None = None) -> np.ndarray | None:
    """n_sub explicit Runge-Kutta substeps (any tableau): stage sums in numpy, the
    right-hand side in scalars (:func:`.scalar.dynamics`, or ``dynamics`` as in
    :func:`rk4_scalar`); None where that gives None. ``lin``: the force of each stage by
    :func:`linear_force` (None: held)."""
    A, b = tab
    s = len(b)
    k = np.zeros((s, 12))
    for _ in range(n_sub):
        for i in range(s):
            y = (x + hs * (A[i, :i] @ k[:i])).tolist() if i else x.tolist()
            v = y[6:]
            F = (F0, F1) if lin is None else linear_force(c.kinematics, lin, F0, F1, y[:6], v)
            a = dynamics(c, y[:6], v, F[0], F[1], tau)
            if a is None:
                return None
            k[i] = v + list(a)
        x = x + hs * (b @ k)
    return x
