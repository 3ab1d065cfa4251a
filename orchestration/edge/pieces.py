"""The pieces an edge is made of before it is one contour: each drawn element (a line, an
arc, a spline, a fillet) with its segments in the order of travel, and the plane geometry
they need (an arc from a point, its tangent and an end point; reversing; moving a drawing
into the arm's frame; the fillet of two lines).

A segment is a row of the contour table (``fmus/process/contour.py``): ``("line", x0, y0,
x1, y1)`` or ``("arc", cx, cy, R, a0, phi)``, metres and radians, phi > 0 counter-clockwise.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

#: an arc of a larger radius (m) is taken as its chord (its curvature below 1e-4 1/m: over
#: a chord of 1 m its sagitta is 12.5 um and its end tangents within 5e-5 rad of the chord);
#: the contour's r_n = R - rho then keeps its precision
STRAIGHT_RADIUS = 1e4


class EdgeError(ValueError):
    """An edge that cannot be built from its source; the message names the entity, point or
    row and what is wrong with it."""


@dataclass(frozen=True)
class Piece:
    """One drawn element of the edge: ``label`` names it as its source does (``"LINE #2A
    on layer 'EDGE'"``, ``"fillet at vertex 3"``), ``kind`` is ``line``, ``arc``, ``spline``
    or ``fillet``, ``segments`` are its contour rows in the order of travel."""
    label: str
    kind: str
    segments: tuple

    @property
    def start(self) -> tuple[float, float]:
        return seg_start(self.segments[0])

    @property
    def end(self) -> tuple[float, float]:
        return seg_end(self.segments[-1])

    @property
    def t_start(self) -> tuple[float, float]:
        return seg_tangent(self.segments[0], 0.0)

    @property
    def t_end(self) -> tuple[float, float]:
        return seg_tangent(self.segments[-1], 1.0)

    def reversed(self) -> "Piece":
        return replace(self, segments=tuple(reverse_segment(s) for s in reversed(self.segments)))

    @property
    def length(self) -> float:
        return sum(seg_length(s) for s in self.segments)


def seg_length(s) -> float:
    if s[0] == "line":
        return math.hypot(s[3] - s[1], s[4] - s[2])
    return s[3] * abs(s[5])


def seg_point(s, f: float) -> tuple[float, float]:
    """The point at the fraction f of the segment's length."""
    if s[0] == "line":
        return s[1] + f * (s[3] - s[1]), s[2] + f * (s[4] - s[2])
    a = s[4] + f * s[5]
    return s[1] + s[3] * math.cos(a), s[2] + s[3] * math.sin(a)


def seg_start(s) -> tuple[float, float]:
    return (s[1], s[2]) if s[0] == "line" else seg_point(s, 0.0)


def seg_end(s) -> tuple[float, float]:
    return (s[3], s[4]) if s[0] == "line" else seg_point(s, 1.0)


def seg_tangent(s, f: float) -> tuple[float, float]:
    """The unit tangent (direction of travel) at the fraction f."""
    if s[0] == "line":
        dx, dy = s[3] - s[1], s[4] - s[2]
        n = math.hypot(dx, dy)
        return dx / n, dy / n
    a = s[4] + f * s[5]
    sg = 1.0 if s[5] > 0 else -1.0
    return -sg * math.sin(a), sg * math.cos(a)


def reverse_segment(s):
    if s[0] == "line":
        return ("line", s[3], s[4], s[1], s[2])
    return ("arc", s[1], s[2], s[3], s[4] + s[5], -s[5])


def arc_through(p, t, q):
    """The segment from the point p with the unit tangent t to the point q: an arc, or the
    line pq when its radius would exceed :data:`STRAIGHT_RADIUS`."""
    cx_, cy_ = q[0] - p[0], q[1] - p[1]
    cross = t[0] * cy_ - t[1] * cx_
    dot = t[0] * cx_ + t[1] * cy_
    phi = 2.0 * math.atan2(cross, dot)
    chord = math.hypot(cx_, cy_)
    half = abs(math.sin(0.5 * phi))
    if chord >= 2.0 * STRAIGHT_RADIUS * half:
        return ("line", p[0], p[1], q[0], q[1])
    R = chord / (2.0 * half)
    sg = 1.0 if phi > 0 else -1.0
    c = (p[0] - sg * R * t[1], p[1] + sg * R * t[0])
    return ("arc", c[0], c[1], R, math.atan2(p[1] - c[1], p[0] - c[0]), phi)


def turn(a, b) -> float:
    """The signed angle (rad, > 0 to the left) from the unit vector a to the unit vector b."""
    return math.atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1])


@dataclass(frozen=True)
class Placement:
    """Where a drawing lies in the arm's frame: its coordinates times ``scale`` (its unit
    in metres), turned by ``rotation`` (rad, counter-clockwise), shifted by ``origin`` (m)."""
    scale: float = 1.0
    rotation: float = 0.0
    origin: tuple[float, float] = (0.0, 0.0)

    def point(self, x: float, y: float) -> tuple[float, float]:
        c, s = math.cos(self.rotation), math.sin(self.rotation)
        x, y = x * self.scale, y * self.scale
        return self.origin[0] + c * x - s * y, self.origin[1] + s * x + c * y

    def segment(self, seg):
        if seg[0] == "line":
            return ("line", *self.point(seg[1], seg[2]), *self.point(seg[3], seg[4]))
        return ("arc", *self.point(seg[1], seg[2]), seg[3] * self.scale, seg[4] + self.rotation,
                seg[5])


def line_fillet(a, b, radius: float, where: str):
    """The fillet of radius ``radius`` between the line segment ``a`` and the line segment
    ``b`` that starts where ``a`` ends: ``(a trimmed, the arc, b trimmed)``. EdgeError
    (naming ``where``) when the fillet's tangent points do not fit on the two lines."""
    ta, tb = seg_tangent(a, 1.0), seg_tangent(b, 0.0)
    th = turn(ta, tb)
    if abs(th) >= math.pi - 1e-9:
        raise EdgeError(f"{where}: the edge turns back on itself (by 180 deg): no fillet fits")
    d = radius * math.tan(0.5 * abs(th))        # corner to each tangent point
    la, lb = seg_length(a), seg_length(b)
    if d > la * (1 + 1e-12) or d > lb * (1 + 1e-12):
        raise EdgeError(f"{where}: a fillet of radius {radius:.6g} m needs {d:.6g} m of each "
                        f"line beside the corner, the lines are {la:.6g} m and {lb:.6g} m long")
    cx, cy = a[3], a[4]
    p = (cx - d * ta[0], cy - d * ta[1])
    q = (cx + d * tb[0], cy + d * tb[1])
    arc = arc_through(p, ta, q)
    a2 = None if d >= la * (1 - 1e-12) else ("line", a[1], a[2], p[0], p[1])
    b2 = None if d >= lb * (1 - 1e-12) else ("line", q[0], q[1], b[3], b[4])
    return a2, arc, b2
