"""A smooth plane curve as arcs: biarcs (two tangent arcs between two points with given
tangents, equal tangent lengths; Bolton 1975, "Biarc curves", Computer-Aided Design 7(2)
89-92), halved where they stray from the curve by more than the tolerance. What CNC controls
do with a spline; the arcs join with the curve's tangent at every break (G1), so the contour
is smooth, and its curvature is constant on each arc.
"""
from __future__ import annotations

import math

import numpy as np

from .pieces import EdgeError, arc_through, seg_length

#: interior points of each biarc compared with the curve
N_CHECK = 16
#: each arc's curvature within this fraction of the curve's largest |curvature| on it, plus
#: :data:`CURVATURE_SLACK` (1/m): the contour's curvature follows the curve's, in steps
CURVATURE_REL = 0.1
CURVATURE_SLACK = 0.1
#: the deepest halving of a parameter interval
MAX_DEPTH = 30


def biarc(p0, t0, p1, t1) -> list:
    """The biarc from p0 (unit tangent t0) to p1 (unit tangent t1): two segments (an arc or,
    when straight, a line each), or the line p0 p1 when both tangents lie along it."""
    vx, vy = p1[0] - p0[0], p1[1] - p0[1]
    vv = vx * vx + vy * vy
    if vv == 0.0:
        raise EdgeError("a biarc between two equal points")
    tx, ty = t0[0] + t1[0], t0[1] + t1[1]
    a = 2.0 * (1.0 - (t0[0] * t1[0] + t0[1] * t1[1]))
    b = vx * tx + vy * ty
    root = b * b + a * vv
    den = b + math.sqrt(max(root, 0.0))
    if not den > 0.0:
        raise EdgeError("the curve's tangents point away from each other: no biarc")
    d = vv / den                   # tangent length: |p0 + d t0 - (p1 - d t1)| = 2 d
    q0 = (p0[0] + d * t0[0], p0[1] + d * t0[1])
    q1 = (p1[0] - d * t1[0], p1[1] - d * t1[1])
    pm = (0.5 * (q0[0] + q1[0]), 0.5 * (q0[1] + q1[1]))
    gx, gy = q1[0] - q0[0], q1[1] - q0[1]
    g = math.hypot(gx, gy)
    if g == 0.0:
        return [arc_through(p0, t0, p1)]
    tm = (gx / g, gy / g)
    return [arc_through(p0, t0, pm), arc_through(pm, tm, p1)]


def distance(points: np.ndarray, seg) -> np.ndarray:
    """The distance of each point (n x 2) from the segment (its ends included)."""
    if seg[0] == "line":
        a = np.array(seg[1:3])
        b = np.array(seg[3:5])
        ab = b - a
        u = np.clip(((points - a) @ ab) / (ab @ ab), 0.0, 1.0)
        return np.linalg.norm(points - (a + u[:, None] * ab), axis=1)
    _, cx, cy, R, a0, phi = seg
    d = points - np.array([cx, cy])
    ang = np.arctan2(d[:, 1], d[:, 0])
    mid = a0 + 0.5 * phi
    w = np.remainder(ang - mid + np.pi, 2.0 * np.pi) - np.pi      # from the middle, [-pi, pi)
    inside = np.abs(w) <= 0.5 * abs(phi)
    ends = np.array([[cx + R * math.cos(a0), cy + R * math.sin(a0)],
                     [cx + R * math.cos(a0 + phi), cy + R * math.sin(a0 + phi)]])
    to_ends = np.min(np.linalg.norm(points[:, None, :] - ends[None], axis=2), axis=1)
    return np.where(inside, np.abs(np.linalg.norm(d, axis=1) - R), to_ends)


def fit(curve, u0: float, u1: float, tol: float, breaks=(), what: str = "the curve") -> list:
    """Arcs within ``tol`` (m) of the curve ``curve(u) -> (points, first derivatives, second
    derivatives)`` (each n x 2) over [u0, u1], their curvature within CURVATURE_REL of the
    curve's (and CURVATURE_SLACK), breaking at least at ``breaks``: a list of ``(u_a, u_b,
    segments)``, one per parameter interval, the segments in order. EdgeError naming
    ``what`` where the curve has no tangent (a cusp or a corner) or cannot be fitted."""
    knots = np.unique(np.concatenate([[u0, u1], np.asarray(breaks, float)]))
    knots = knots[(knots >= u0) & (knots <= u1)]
    out = []
    for a, b in zip(knots[:-1], knots[1:]):
        out.extend(_fit(curve, float(a), float(b), tol, what, 0))
    return out


def _unit(d, u, what):
    n = math.hypot(d[0], d[1])
    if not n > 0.0:
        raise EdgeError(f"{what} has no tangent at its parameter {u:.6g} (a cusp): split it "
                        "there, or draw a fillet")
    return d[0] / n, d[1] / n


def _fit(curve, a: float, b: float, tol: float, what: str, depth: int) -> list:
    us = np.linspace(a, b, N_CHECK + 2)
    pts, ders, ders2 = curve(us)
    t0, t1 = _unit(ders[0], a, what), _unit(ders[-1], b, what)
    segs = None
    try:
        segs = biarc(tuple(pts[0]), t0, tuple(pts[-1]), t1)
    except EdgeError:
        pass
    if segs is not None:
        inner = pts[1:-1]
        dists = np.stack([distance(inner, s) for s in segs])
        dev = np.min(dists, axis=0).max()
        sweeps_ok = all(s[0] == "line" or abs(s[5]) < math.pi for s in segs)
        length_ok = abs(sum(seg_length(s) for s in segs) - _polyline_length(pts)) <= \
            max(10 * tol, 0.01 * _polyline_length(pts))
        # curvature, > 0 to the left: the curve's at each point, the arc's nearest to it
        d1, d2 = ders[1:-1], ders2[1:-1]
        k_curve = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / np.linalg.norm(d1, axis=1) ** 3
        k_arcs = np.array([0.0 if s[0] == "line" else math.copysign(1.0 / s[3], s[5])
                           for s in segs])[np.argmin(dists, axis=0)]
        k_ok = np.all(np.abs(k_arcs - k_curve) <= CURVATURE_REL * np.max(np.abs(k_curve))
                      + CURVATURE_SLACK)
        if dev <= tol and sweeps_ok and length_ok and k_ok:
            return [(a, b, segs)]
    if depth >= MAX_DEPTH:
        raise EdgeError(f"{what} cannot be followed by arcs within {tol:g} m near its "
                        f"parameter {a:.6g}: it has a corner or a cusp there")
    m = 0.5 * (a + b)
    return _fit(curve, a, m, tol, what, depth + 1) + _fit(curve, m, b, tol, what, depth + 1)


def _polyline_length(pts) -> float:
    return float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
