"""The rigid arm's inverse kinematics, for the start pose on the edge and the design's
workspace: numpy and the edge geometry only, so a scenario's start pose is computed without
the controller's design (scipy)."""
from __future__ import annotations

import math

import numpy as np

from ..params import plain
from ..process import edge as _edge


def inverse_kinematics(l1: float, l2: float, x, elbow: int = 1) -> np.ndarray:
    """Rigid two-link inverse kinematics: q_r with tip (q_f = 0) at x; ``elbow`` = sign q2."""
    d2 = x[0] ** 2 + x[1] ** 2
    c2 = (d2 - l1 ** 2 - l2 ** 2) / (2 * l1 * l2)
    if not -1.0 <= c2 <= 1.0:
        raise ValueError(f"point ({plain(x[0])}, {plain(x[1])}) is out of reach of the arm "
                         f"(l1 = {plain(l1)}, l2 = {plain(l2)})")
    q2 = elbow * math.acos(c2)
    q1 = math.atan2(x[1], x[0]) - math.atan2(l2 * math.sin(q2), l1 + l2 * math.cos(q2))
    return np.array([q1, q2])


def workspace_configurations(p, edge: _edge.Edge | None = None, n: int = 21,
                             r_t_lo: float | None = None, r_t_hi: float | None = None):
    """Joint angles (n x 2) of the edge points r_n = 0, r_t in [r_t_lo, r_t_hi] (rigid IK)."""
    edge = _edge.of(p) if edge is None else edge
    lo = p.ws_r_t_lo if r_t_lo is None else r_t_lo
    hi = p.ws_r_t_hi if r_t_hi is None else r_t_hi
    return np.array([inverse_kinematics(p.nom_l1, p.nom_l2, _edge.point(edge, 0.0, rt),
                                        int(p.elbow)) for rt in np.linspace(lo, hi, n)])
