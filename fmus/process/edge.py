"""Workpiece edge geometry: the curved coordinates r = [r_n, r_t] of a point x (paper eq. 8),
their Jacobian and its rate, the frame (n, t), and the regularized sign of a speed.

r_n [m] is the signed distance normal to the edge, positive into the workpiece; r_t [m] the
arc length along it. Edges: ``kind = 0`` straight x1 = L, ``kind = 1`` circular arc (radius
R about c, workpiece = the disc), ``kind = 2`` a contour of lines and arcs (:mod:`.contour`,
its table the record's String ``edge``). :func:`local` and :func:`jacobian_rate` in plain floats
(what the step functions call); :func:`curved`, :func:`jacobian`, :func:`jacobian_dot`,
:func:`frame` on points and small arrays, built on them. The one copy the process and the
controller use; formulas: readme, "Module notes".
"""
from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from . import contour as _contour

STRAIGHT = 0
ARC = 1
CONTOUR = 2


@dataclass(frozen=True)
class Edge:
    """Edge geometry. ``kind``: 0 straight x1 = L, 1 arc (centre (c1, c2), radius R),
    2 the contour ``contour`` (:class:`.contour.Contour`)."""
    kind: int = STRAIGHT
    L: float = 0.85      # m, straight edge position x1 = L (paper section 4: 0.85 m)
    c1: float = 1.05     # m, arc centre x1
    c2: float = 0.0      # m, arc centre x2
    R: float = 0.2       # m, arc radius
    contour: _contour.Contour | None = None

    def __post_init__(self):
        if self.kind not in (STRAIGHT, ARC, CONTOUR):
            raise ValueError(f"edge kind = {self.kind!r}: must be 0 (straight), 1 (arc) or "
                             "2 (contour)")
        if self.kind == ARC and not (self.R > 0 and math.isfinite(self.R)):
            raise ValueError(f"edge radius R = {self.R!r} m must be > 0")
        if self.kind == CONTOUR and self.contour is None:
            raise ValueError("edge kind = 2 (contour) needs the contour table, parameter edge")


def of(record) -> Edge:
    """The edge of a parameter record with the fields ``edge_kind, L, c1, c2, R`` and the
    String ``edge`` (the process and the controller records both have them; the table is
    read for ``edge_kind = 2`` only)."""
    kind = int(record.edge_kind)
    table = getattr(record, "edge", "")
    c = _contour.parse(table) if kind == CONTOUR else None
    return Edge(kind=kind, L=record.L, c1=record.c1, c2=record.c2, R=record.R, contour=c)


def sgn_reg(v: float, v_reg: float) -> float:
    """Regularized sign clip(v / v_reg, -1, 1): sgn(v) for |v| >= v_reg, linear below (the
    direction of the cutting force along the edge, in the process and in the controller)."""
    return min(1.0, max(-1.0, v / v_reg))


# --------------------------------------------------------------------------- plain floats

def local(edge: Edge, x1: float, x2: float) -> tuple:
    """Everything eq. 8 needs at the point (x1, x2), as a tuple of floats::

        (r_n, r_t, E00, E01, E10, E11, n1, n2, t1, t2)

    r = (r_n, r_t); E = dr/dx (rows grad Phi, grad Psi), so dr = E v; n, t the unit normal
    (into the workpiece, along +r_n) and unit tangent (along +r_t) at the foot point."""
    if edge.kind == STRAIGHT:
        return x1 - edge.L, x2, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0
    if edge.kind == CONTOUR:
        # grad r_n = n, grad r_t = g t with g = 1 / (1 - k r_n) (readme, "Contour")
        r_n, r_t, n1, n2, t1, t2, k = _contour.locate(edge.contour, x1, x2)
        g = 1.0 / (1.0 - k * r_n)
        return r_n, r_t, n1, n2, g * t1, g * t2, n1, n2, t1, t2
    R = edge.R
    d1, d2 = x1 - edge.c1, x2 - edge.c2
    rho2 = d1 * d1 + d2 * d2
    rho = math.sqrt(rho2)
    hyp = math.hypot(d1, d2)
    return (R - hyp, R * math.atan2(d2, -d1),
            -d1 / rho, -d2 / rho, R * d2 / rho2, -R * d1 / rho2,
            -d1 / hyp, -d2 / hyp, d2 / hyp, -d1 / hyp)


def jacobian_rate(edge: Edge, x1: float, x2: float, v1: float, v2: float) -> tuple:
    """d/dt of E = dr/dx along the velocity (v1, v2): ``(Ed00, Ed01, Ed10, Ed11)``."""
    if edge.kind == STRAIGHT:
        return 0.0, 0.0, 0.0, 0.0
    if edge.kind == CONTOUR:
        # dn/dt = -k g t (t.v), d(g t)/dt = k g^2 (t (n.v) + n (t.v)) (readme, "Contour")
        r_n, _, n1, n2, t1, t2, k = _contour.locate(edge.contour, x1, x2)
        g = 1.0 / (1.0 - k * r_n)
        tv, nv = t1 * v1 + t2 * v2, n1 * v1 + n2 * v2
        a, b = -k * g * tv, k * g * g
        return a * t1, a * t2, b * (t1 * nv + n1 * tv), b * (t2 * nv + n2 * tv)
    R = edge.R
    d1, d2 = x1 - edge.c1, x2 - edge.c2
    rho2 = d1 * d1 + d2 * d2
    rho = math.sqrt(rho2)
    drho = (d1 * v1 + d2 * v2) / rho
    # d/dt(-d/rho) = -(v rho - d drho)/rho^2;  d/dt(R d2/rho2) = R (v2 rho2 - 2 d2 rho drho)/rho2^2
    return (-(v1 * rho - d1 * drho) / rho2, -(v2 * rho - d2 * drho) / rho2,
            R * (v2 * rho2 - 2.0 * d2 * rho * drho) / rho2 ** 2,
            -R * (v1 * rho2 - 2.0 * d1 * rho * drho) / rho2 ** 2)


# --------------------------------------------------------------------------- arrays

def curved(edge: Edge, x) -> tuple[float, float]:
    """Curved coordinates (r_n, r_t) of the point x = (x1, x2) (eq. 8: r = [Phi(x); Psi(x)])."""
    r_n, r_t = local(edge, float(x[0]), float(x[1]))[:2]
    return r_n, r_t


def jacobian(edge: Edge, x) -> np.ndarray:
    """dr/dx (2x2): rows grad Phi and grad Psi."""
    E00, E01, E10, E11 = local(edge, float(x[0]), float(x[1]))[2:6]
    return np.array([[E00, E01], [E10, E11]])


def jacobian_dot(edge: Edge, x, v) -> np.ndarray:
    """d/dt (dr/dx) along the velocity v (2x2)."""
    F00, F01, F10, F11 = jacobian_rate(edge, float(x[0]), float(x[1]), float(v[0]),
                                       float(v[1]))
    return np.array([[F00, F01], [F10, F11]])


def frame(edge: Edge, x) -> tuple[np.ndarray, np.ndarray]:
    """Unit normal n (pointing into the workpiece, along +r_n) and unit tangent t
    (along +r_t) at the foot point of x on the edge, world frame."""
    n1, n2, t1, t2 = local(edge, float(x[0]), float(x[1]))[6:]
    return np.array([n1, n2]), np.array([t1, t2])


def point(edge: Edge, r_n: float, r_t: float) -> np.ndarray:
    """Inverse map: the world point with curved coordinates (r_n, r_t)."""
    if edge.kind == STRAIGHT:
        return np.array([edge.L + r_n, r_t])
    if edge.kind == CONTOUR:
        x, y, _, _, n1, n2, _ = _contour.at(edge.contour, r_t)
        return np.array([x + r_n * n1, y + r_n * n2])
    rho = edge.R - r_n
    phi = r_t / edge.R
    return np.array([edge.c1 - rho * math.cos(phi), edge.c2 + rho * math.sin(phi)])
