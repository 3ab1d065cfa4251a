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


#: the elbow's least distance (rad) from the stretched (q2 = 0) and folded (|q2| = pi) poses
#: along a cut: the paper cell fed on along its straight edge diverges at |q2| = 15 deg
#: (t = 165.8 s of a 200 s run without an end of the cut); 20 deg keeps 5 deg from it
REACH_MARGIN = math.radians(20.0)


def reach_problem(l1: float, l2: float, x, elbow: int, margin: float) -> str | None:
    """Why the rigid arm cannot hold its tip at x with the elbow ``elbow`` (the sign of q2)
    ``margin`` (rad) away from the stretched and the folded pose, or None when it can."""
    d = math.hypot(x[0], x[1])
    c2 = (x[0] ** 2 + x[1] ** 2 - l1 ** 2 - l2 ** 2) / (2 * l1 * l2)
    if c2 > 1.0:
        return f"beyond the arm's reach: {d:.4g} m from its base, l1 + l2 = {l1 + l2:.4g} m"
    if c2 < -1.0:
        return (f"too near the arm's base: {d:.4g} m from it, |l1 - l2| = "
                f"{abs(l1 - l2):.4g} m")
    q2 = math.acos(c2)
    if q2 < margin:
        return (f"the elbow would be at {elbow * math.degrees(q2):.3g} deg, within "
                f"{math.degrees(margin):.3g} deg of the stretched pose (a singular pose: the arm "
                f"straightens)")
    if q2 > math.pi - margin:
        return (f"the elbow would be at {elbow * math.degrees(q2):.3g} deg, within "
                f"{math.degrees(margin):.3g} deg of the folded pose (a singular pose)")
    return None


def first_unreachable(l1: float, l2: float, points, elbow: int, margin: float):
    """The first of the points (in order) the arm cannot reach as :func:`reach_problem`
    says: ``(index, why)``, or None. With one elbow sign and every point away from the two
    singular poses, the inverse kinematics along the points has no elbow flip: the elbow
    cannot change its sign without passing through one of them."""
    for i, x in enumerate(points):
        why = reach_problem(l1, l2, x, elbow, margin)
        if why is not None:
            return i, why
    return None


#: the points of a cut the reach check looks at are at most this far apart (m)
REACH_STEP = 1e-3


def cut_points(edge: _edge.Edge, r_t0: float, r_t1: float,
               step: float = REACH_STEP) -> list[tuple[float, tuple[float, float]]]:
    """(r_t, point) of the cut from r_t0 to r_t1 on the edge (r_n = 0): at most ``step``
    apart, the ends and every joint of a contour's segments among them."""
    n = max(1, math.ceil((r_t1 - r_t0) / step))
    ss = {r_t0 + (r_t1 - r_t0) * k / n for k in range(n + 1)}
    if edge.kind == _edge.CONTOUR:
        ss |= {s for s in edge.contour.starts if r_t0 < s < r_t1}
    return [(s, tuple(float(v) for v in _edge.point(edge, 0.0, s))) for s in sorted(ss)]


def unreachable_cut(l1: float, l2: float, edge: _edge.Edge, r_t0: float, r_t1: float,
                    elbow: int, margin: float = REACH_MARGIN) -> str | None:
    """What is wrong with the cut from r_t0 to r_t1 for the arm (l1, l2) with the elbow
    ``elbow``, ``margin`` from its singular poses, naming its first point out of reach; None
    when every point is within reach."""
    pts = cut_points(edge, r_t0, r_t1)
    bad = first_unreachable(l1, l2, [p for _, p in pts], elbow, margin)
    if bad is None:
        return None
    s, x = pts[bad[0]]
    return (f"the cut from r_t = {r_t0:g} m to {r_t1:g} m cannot be reached: its first point "
            f"out of reach is r_t = {s:.6g} m, ({x[0]:.6g}, {x[1]:.6g}) m: {bad[1]}")
