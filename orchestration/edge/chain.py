"""The pieces of an edge as one chain in the order of travel, and its corners: pieces that
meet end to end (within :data:`JOIN_TOL`) are chained; a branch, a gap or a second chain is
refused naming the entities and the point; a corner (the tangent turning by more than
:data:`~fmus.process.contour.KINK_TOL` where two pieces meet) is refused naming its position,
or, between two lines, rounded with a fillet of the radius asked for.
"""
from __future__ import annotations

import math

from fmus.process.contour import JOIN_TOL, KINK_TOL

from .pieces import EdgeError, Piece, line_fillet, turn


def _fmt(p) -> str:
    return f"({p[0]:.6g}, {p[1]:.6g}) m"


def chain(pieces: list[Piece], what: str) -> tuple[list[Piece], bool]:
    """The pieces (in any order and direction) as one chain: ``(ordered pieces, closed)``.
    The chain runs so that the first piece of the list keeps its own direction, from the
    free end behind it (an open chain) or from its start (a closed one)."""
    if not pieces:
        raise EdgeError(f"{what}: no line, arc or spline to deburr")
    n = len(pieces)
    if n == 1:
        p = pieces[0]
        return [p], math.hypot(p.end[0] - p.start[0], p.end[1] - p.start[1]) <= JOIN_TOL
    ends = [(i, k, p.start if k == 0 else p.end) for i, p in enumerate(pieces) for k in (0, 1)]
    near: dict[tuple[int, int], list[tuple[int, int]]] = {}
    for i, k, p in ends:
        near[(i, k)] = [(j, m) for j, m, q in ends
                        if j != i and math.hypot(p[0] - q[0], p[1] - q[1]) <= JOIN_TOL]
    for (i, k), others in near.items():
        if len(others) > 1:
            names = ", ".join(pieces[j].label for j in [i] + [j for j, _ in others])
            raise EdgeError(f"{what}: {len(others) + 1} entities meet at "
                            f"{_fmt(ends[2 * i + k][2])} ({names}): the edge must be one "
                            "chain without branches")
    # walk from piece 0 backwards to a free end (or all the way round), then forwards
    order = [(0, False)]                                 # (piece, reversed)
    seen = {0}
    closed = False
    cur = (0, 0)                                         # the end we leave from, backwards
    while near[cur]:
        j, m = near[cur][0]
        if j in seen:
            closed = True
            break
        seen.add(j)
        order.insert(0, (j, m == 0))                     # reached its start: run it reversed
        cur = (j, 1 - m)
    if not closed:
        cur = (0, 1)
        while near[cur]:
            j, m = near[cur][0]
            if j in seen:
                break
            seen.add(j)
            order.append((j, m == 1))
            cur = (j, 1 - m)
    if closed and order[0][0] != 0:                      # a loop: start at piece 0's start
        k = [j for j, _ in order].index(0)
        order = order[k:] + order[:k]
    if len(seen) < n:
        rest = [pieces[i] for i in range(n) if i not in seen]
        tail = order[-1]
        free = pieces[tail[0]].start if tail[1] else pieces[tail[0]].end
        raise EdgeError(f"{what}: the edge is more than one chain: {len(rest)} of its "
                        f"{n} entities ({rest[0].label}, ...) do not join the chain of "
                        f"{pieces[0].label}, which ends at {_fmt(free)}; put the edge to "
                        f"deburr on a layer of its own, or close the gap")
    return [pieces[i].reversed() if rev else pieces[i] for i, rev in order], closed


def reverse(pieces: list[Piece]) -> list[Piece]:
    """The chain run the other way."""
    return [p.reversed() for p in reversed(pieces)]


def smooth(pieces: list[Piece], closed: bool, side: int, corner_fillet: float,
           what: str) -> list[Piece]:
    """The chain with its corners checked: where the tangent turns by more than KINK_TOL, a
    fillet of radius ``corner_fillet`` (> 0) between two lines, else EdgeError naming the
    corner (outside or inside, given the material on the ``side``: +1 left, -1 right of the
    direction of travel), its angle, position and the two entities."""
    out = list(pieces)
    n = len(out)
    joints = range(n if closed else n - 1)
    for j in joints:
        a, b = out[j], out[(j + 1) % n]
        th = turn(a.t_end, b.t_start)
        if abs(th) <= KINK_TOL:
            continue
        # turning towards the material is an outside (convex) corner of the part
        kind = "an outside" if th * side > 0 else "an inside"
        where = (f"{what}: {kind} corner of {abs(math.degrees(th)):.4g} deg at "
                 f"{_fmt(a.end)} between {a.label} and {b.label}")
        if not corner_fillet > 0:
            raise EdgeError(f"{where}: the tool cannot follow a sharp corner; draw a fillet "
                            "there, or give [edge] corner_fillet (m) to round it")
        sa, sb = a.segments[-1], b.segments[0]
        if sa[0] != "line" or sb[0] != "line":
            raise EdgeError(f"{where}: corner_fillet rounds a corner between two lines only; "
                            "draw the fillet there")
        ta, arc, tb = line_fillet(sa, sb, corner_fillet, where)
        label = (f"fillet r = {corner_fillet * 1e3:.6g} mm at {kind.split()[1]} corner "
                 f"{_fmt(a.end)}")
        out[j] = Piece(a.label, a.kind, a.segments[:-1] + ((ta,) if ta else ()))
        out[(j + 1) % n] = Piece(b.label, b.kind, ((tb,) if tb else ()) + b.segments[1:])
        out.insert(j + 1, Piece(label, "fillet", (arc,)))
        return smooth([p for p in out if p.segments], closed, side, corner_fillet, what)
    return out
