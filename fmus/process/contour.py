"""A contour edge: one planar curve of line and arc segments, parameterized by arc length s,
with the side of the material explicit (``edge_kind = 2``).

The contour travels as its table (:func:`parse`, :func:`text`): a String parameter of the
process and the controller, ``"right; line x0 y0 x1 y1; arc cx cy R a0 phi; ..."`` (metres,
radians; an arc of centre (cx, cy), radius R, from the angle a0 through the signed sweep phi,
> 0 counter-clockwise), the segments in the order of travel, each starting where the one
before ends with the same tangent (a corner is refused, naming its position). ``left`` or
``right``: the side of the direction of travel the material is on; ``left closed`` or
``right closed``: a closed contour, whose last segment ends where the first begins.

:func:`locate` gives the curved coordinates of a point (eq. 8): the foot point on the nearest
segment, ``r_t`` = s there, ``r_n`` = the signed distance, > 0 into the material, the unit
normal n (into the material) and tangent t (along +s), and the curvature k there, signed so
that dt/ds = k n (k > 0: the edge bends towards the material). Beyond an open contour's ends
its first and last segments go on (a line as its line, an arc as its circle); on a closed one
r_t jumps from its length to 0 where it closes. :func:`at` gives
position, tangent, normal and curvature at an arc length. Plain floats, in the operation order
of the C twin (``fmus/native/contour.c``): the same doubles. Formulas: readme, "Contour".
"""
from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field

LINE = 0
ARC = 1
#: endpoints of consecutive segments meet within this distance (m)
JOIN_TOL = 1e-6
#: the tangents of consecutive segments agree within this angle (rad, 0.057 deg)
KINK_TOL = 1e-3
#: the most segments a table holds
N_SEGMENTS_MAX = 100000
#: the cells of the index that finds the segments near a point (m): a point within this of
#: the contour is located among the segments listed for its cell (:func:`_index`)
CELL = 1e-3
SIDES = {"left": 1, "right": -1}


@dataclass(frozen=True)
class Contour:
    """A parsed contour table. ``side``: +1 material left of the direction of travel, -1
    right. ``segs``: per segment a tuple, line ``(LINE, x0, y0, x1, y1, ux, uy, l, s0)``, arc
    ``(ARC, cx, cy, R, a0, phi, a_mid, half, sg, l, s0, xs, ys, xe, ye)`` (u the unit
    direction, l the length, s0 the arc length at the start, a_mid the middle angle, half
    = |phi| / 2, sg = sign of phi, (xs, ys), (xe, ye) the ends). ``starts``: s0 of each."""
    side: int
    segs: tuple
    starts: tuple
    length: float
    closed: bool = False
    #: cell -> the segments within CELL of it, in order (:func:`_index`); speed only
    index: dict = field(default=None, compare=False, hash=False, repr=False)


def _num(word: str, what: str) -> float:
    try:
        v = float(word)
    except ValueError:
        raise ValueError(f"{what}: {word!r} is not a number") from None
    if not math.isfinite(v):
        raise ValueError(f"{what}: {word!r} is not a finite number")
    return v


def _ends(seg) -> tuple:
    """(x_start, y_start, t_start, x_end, y_end, t_end) of a segment (t: unit tangents)."""
    if seg[0] == LINE:
        _, x0, y0, x1, y1, ux, uy = seg[:7]
        return x0, y0, (ux, uy), x1, y1, (ux, uy)
    _, cx, cy, R, a0, phi, _, _, sg = seg[:9]
    a1 = a0 + phi
    xs, ys, xe, ye = seg[11:15]
    return (xs, ys, (-sg * math.sin(a0), sg * math.cos(a0)),
            xe, ye, (-sg * math.sin(a1), sg * math.cos(a1)))


def parse(value: str, name: str = "edge") -> Contour:
    """The contour of the table ``value`` (module docstring). ValueError naming the parameter
    ``name`` and the row: a word that is not a number, a row of the wrong length, a segment
    of no length, two segments that do not meet or meet at a corner."""
    what = f"parameter {name}"
    rows = [r.split() for r in value.split(";")]
    rows = [r for r in rows if r]
    if (not rows or rows[0][0] not in SIDES or len(rows[0]) > 2
            or rows[0][1:] not in ([], ["closed"])):
        raise ValueError(f"{what}: the table starts with the side of the material, 'left' "
                         f"or 'right' of the direction of travel (and 'closed' for a closed "
                         f"contour), then '; ' and the segments")
    if len(rows) < 2:
        raise ValueError(f"{what}: the table has no segment")
    if len(rows) - 1 > N_SEGMENTS_MAX:
        raise ValueError(f"{what}: {len(rows) - 1} segments, at most {N_SEGMENTS_MAX}")
    side = SIDES[rows[0][0]]
    segs, starts = [], []
    s0 = 0.0
    for i, row in enumerate(rows[1:], start=1):
        where = f"{what}: segment {i}"
        if row[0] == "line" and len(row) == 5:
            x0, y0, x1, y1 = (_num(w, where) for w in row[1:])
            dx, dy = x1 - x0, y1 - y0
            l = math.hypot(dx, dy)
            if not l > 0.0:
                raise ValueError(f"{where}: the line has no length")
            seg = (LINE, x0, y0, x1, y1, dx / l, dy / l, l, s0)
        elif row[0] == "arc" and len(row) == 6:
            cx, cy, R, a0, phi = (_num(w, where) for w in row[1:])
            if not R > 0.0:
                raise ValueError(f"{where}: the radius {R!r} m must be > 0")
            if not (phi != 0.0 and abs(phi) <= math.tau):
                raise ValueError(f"{where}: the sweep {phi!r} rad must be nonzero and at "
                                 "most 2 pi")
            l = R * abs(phi)
            a1 = a0 + phi
            seg = (ARC, cx, cy, R, a0, phi, a0 + 0.5 * phi, 0.5 * abs(phi),
                   1.0 if phi > 0.0 else -1.0, l, s0,
                   cx + R * math.cos(a0), cy + R * math.sin(a0),
                   cx + R * math.cos(a1), cy + R * math.sin(a1))
        else:
            raise ValueError(f"{where}: expected 'line x0 y0 x1 y1' or 'arc cx cy R a0 phi', "
                             f"got {' '.join(row)!r}")
        if segs:
            _check_join(segs[-1], seg, i, what)
        segs.append(seg)
        starts.append(s0)
        s0 = s0 + l
    closed = len(rows[0]) == 2
    if closed:
        _check_join(segs[-1], segs[0], 1, what, closing=len(segs))
    return Contour(side, tuple(segs), tuple(starts), s0, closed, _index(segs))


def _index(segs) -> dict:
    """Cell (i, j) of the grid of pitch CELL -> the indices of the segments that come within
    CELL of some point of the cell (a bounding box of each segment, grown by 1.25 CELL). A point
    whose nearest listed segment is within CELL has no nearer one elsewhere: every segment
    not listed is farther than CELL from the whole cell. Only :func:`locate`'s speed depends
    on it, never its value."""
    index: dict = {}
    for k, seg in enumerate(segs):
        if seg[0] == LINE:
            xs, ys = (seg[1], seg[3]), (seg[2], seg[4])
        else:
            _, cx, cy, R, a0, phi = seg[:6]
            n = max(2, int(abs(phi) * R / CELL) + 2)
            xs = [cx + R * math.cos(a0 + phi * i / n) for i in range(n + 1)]
            ys = [cy + R * math.sin(a0 + phi * i / n) for i in range(n + 1)]
            # the chords between these points stay within R (1 - cos(phi / 2n)) < CELL / 8
        grow = 1.25 * CELL
        i0, i1 = math.floor((min(xs) - grow) / CELL), math.floor((max(xs) + grow) / CELL)
        j0, j1 = math.floor((min(ys) - grow) / CELL), math.floor((max(ys) + grow) / CELL)
        if (i1 - i0) * (j1 - j0) > 4_000_000:
            return {}                  # a contour far larger than its cells: no index
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                index.setdefault((i, j), []).append(k)
    return {key: tuple(v) for key, v in index.items()}


def _check_join(a, b, i: int, what: str, closing: int = 0) -> None:
    """Segment ``i`` (``b``) starts where segment i - 1 (``closing``, if given: the last
    segment of a closed contour; ``a``) ends, with its tangent."""
    prev = closing or i - 1
    _, _, _, xe, ye, ta = _ends(a)
    xs, ys, tb, _, _, _ = _ends(b)
    gap = math.hypot(xs - xe, ys - ye)
    if not gap <= JOIN_TOL:
        raise ValueError(f"{what}: segment {i} starts {gap:.3g} m from where segment {prev} "
                         f"ends, at ({xe:.6g}, {ye:.6g}) m (at most {JOIN_TOL:g} m)")
    turn = math.atan2(ta[0] * tb[1] - ta[1] * tb[0], ta[0] * tb[0] + ta[1] * tb[1])
    if not abs(turn) <= KINK_TOL:
        raise ValueError(f"{what}: a corner of {math.degrees(turn):.4g} deg between segments "
                         f"{prev} and {i}, at ({xe:.6g}, {ye:.6g}) m: the edge must be smooth "
                         f"(round it with a fillet)")


def text(side: str, segments, closed: bool = False) -> str:
    """The table of a contour: ``side`` 'left' or 'right', ``segments`` a sequence of
    ``("line", x0, y0, x1, y1)`` and ``("arc", cx, cy, R, a0, phi)`` (every number as
    Python's repr: the C twin reads the same doubles back)."""
    if side not in SIDES:
        raise ValueError(f"side {side!r}: must be 'left' or 'right'")
    rows = [side + (" closed" if closed else "")] + [
        " ".join([s[0]] + [repr(float(v)) for v in s[1:]]) for s in segments]
    return "; ".join(rows)


# --------------------------------------------------------------------------- geometry

def locate(c: Contour, x: float, y: float) -> tuple:
    """The curved coordinates of the point (x, y): ``(r_n, r_t, n1, n2, t1, t2, k)`` (module
    docstring) on the nearest segment (the first of equals), NaNs at the centre of an arc
    that is the only candidate."""
    segs = c.segs
    # the ends that go on: the first segment before its start, the last after its end
    first, last = (-1, len(segs)) if c.closed else (0, len(segs) - 1)
    if c.index:
        near = c.index.get((math.floor(x / CELL), math.floor(y / CELL)))
        if near:
            if not c.closed:           # the ends that go on are near wherever they go
                near = sorted({0, last, *near})
            found = _nearest(c, x, y, near, first, last)
            if found[0] <= CELL:
                return _coordinates(c, x, y, *found[1:])
    return _coordinates(c, x, y, *_nearest(c, x, y, range(len(segs)), first, last)[1:])


def _nearest(c: Contour, x: float, y: float, candidates, first: int, last: int) -> tuple:
    """``(distance, segment, u, o)`` of the nearest of the ``candidates`` (the first of
    equals): u the position along it (m along a line, the angle travelled on an arc), o the
    offset to the left of a line or the distance rho from an arc's centre."""
    segs = c.segs
    best, bi, bu, bo = math.inf, -1, 0.0, 0.0
    for i in candidates:
        seg = segs[i]
        if seg[0] == LINE:
            _, x0, y0, x1, y1, ux, uy, l = seg[:8]
            dx, dy = x - x0, y - y0
            u = ux * dx + uy * dy                  # along the line from its start
            o = ux * dy - uy * dx                  # to the left of it
            if u < 0.0 and i > first:
                dist = math.hypot(dx, dy)
            elif u > l and i < last:
                dist = math.hypot(x - x1, y - y1)
            else:
                dist = abs(o)
        else:
            _, cx, cy, R, a0, phi, a_mid, half, sg = seg[:9]
            dx, dy = x - cx, y - cy
            rho = math.hypot(dx, dy)
            if rho == 0.0:
                continue
            u = half + sg * math.remainder(math.atan2(dy, dx) - a_mid, math.tau)
            o = rho
            if u < 0.0 and i > first:
                dist = math.hypot(x - seg[11], y - seg[12])
            elif u > 2.0 * half and i < last:
                dist = math.hypot(x - seg[13], y - seg[14])
            else:
                dist = abs(rho - R)
        if dist < best:
            best, bi, bu, bo = dist, i, u, o
    return best, bi, bu, bo


def _coordinates(c: Contour, x: float, y: float, bi: int, bu: float, bo: float) -> tuple:
    """:func:`locate`'s result on the segment ``bi`` (NaNs for none)."""
    if bi < 0:
        nan = math.nan
        return nan, nan, nan, nan, nan, nan, nan
    seg = c.segs[bi]
    side = c.side
    if seg[0] == LINE:
        ux, uy, s0 = seg[5], seg[6], seg[8]
        # n = side * (left normal (-uy, ux)), r_n = n . (x - x0)
        return side * bo, s0 + bu, -side * uy, side * ux, ux, uy, 0.0
    _, cx, cy, R, _, _, _, _, sg, _, s0 = seg[:11]
    rho = bo
    c1, c2 = (x - cx) / rho, (y - cy) / rho
    # left normal -sg (x - c) / rho; r_n = n . (x - foot) = side sg (R - rho)
    return (side * sg * (R - rho), s0 + R * bu, -side * sg * c1, -side * sg * c2,
            -sg * c2, sg * c1, side * sg / R)


def index_at(c: Contour, s: float) -> int:
    """The segment of the arc length s (the first before the contour, the last after it)."""
    i = bisect.bisect_right(c.starts, s) - 1
    return min(max(i, 0), len(c.segs) - 1)


def at(c: Contour, s: float) -> tuple:
    """``(x, y, t1, t2, n1, n2, k)`` at the arc length s (beyond the ends on the first or
    last segment continued): position, unit tangent, unit normal into the material,
    curvature signed as in :func:`locate`."""
    seg = c.segs[index_at(c, s)]
    side = c.side
    if seg[0] == LINE:
        _, x0, y0, _, _, ux, uy, _, s0 = seg
        u = s - s0
        return x0 + u * ux, y0 + u * uy, ux, uy, -side * uy, side * ux, 0.0
    _, cx, cy, R, a0, _, _, _, sg, _, s0 = seg[:11]
    a = a0 + sg * (s - s0) / R
    ca, sa = math.cos(a), math.sin(a)
    return (cx + R * ca, cy + R * sa, -sg * sa, sg * ca, -side * sg * ca, -side * sg * sa,
            side * sg / R)


def joints(c: Contour) -> tuple:
    """The arc lengths where one segment ends and the next begins."""
    return c.starts[1:]
