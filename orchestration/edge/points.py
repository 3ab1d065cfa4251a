"""The edge through measured points: a CSV of x, y (a header naming the columns, optionally
with their unit, ``x [mm], y [mm]``), a cubic spline through them (scipy's
``make_interp_spline`` over the chord length) or near them (``make_splprep``, smoothing to an
RMS distance), then arcs within the tolerance (:mod:`.biarc`), one piece per interval between
two points. And the edge of a polyline with fillet radii at its vertices.
"""
from __future__ import annotations

import csv
import math
import re
from pathlib import Path

import numpy as np

from .biarc import fit
from .pieces import EdgeError, Piece, Placement, arc_through, turn
from fmus.process.contour import KINK_TOL

#: length units a header or [edge] units may name -> metres
LENGTH_UNITS = {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "um": 1e-6, "in": 0.0254, "ft": 0.3048}
_HEAD = re.compile(r"^\s*([A-Za-z_][A-Za-z_0-9]*)\s*(?:\[\s*([^\]]*?)\s*\])?\s*$")


def header_cell(cell: str, where: str) -> tuple[str, str | None]:
    """``'x [mm]'`` -> ``('x', 'mm')``; ``'x'`` -> ``('x', None)``."""
    m = _HEAD.match(cell)
    if not m:
        raise EdgeError(f"{where}: header cell {cell!r} is not a column name with an optional "
                        "unit, e.g. 'x [mm]'")
    return m.group(1).lower(), m.group(2)


def read_table(path: Path, what: str) -> tuple[list[tuple[str, str | None]], np.ndarray,
                                                list[int]]:
    """A CSV with a header row: ``(columns (name, unit), rows (n x k), the file's line number
    of each row)``; ``#`` comments and blank lines skipped. EdgeError naming the line."""
    if not Path(path).is_file():
        raise EdgeError(f"{what}: {path} does not exist")
    head, rows, lines = None, [], []
    with open(path, newline="", encoding="utf-8") as fh:
        for lineno, row in enumerate(csv.reader(fh), start=1):
            cells = [c.strip() for c in row]
            if not any(cells) or cells[0].startswith("#"):
                continue
            if head is None:
                head = [header_cell(c, f"{path} line {lineno}") for c in cells]
                continue
            if len(cells) != len(head):
                raise EdgeError(f"{path} line {lineno}: {len(cells)} values, the header has "
                                f"{len(head)} columns")
            try:
                vals = [float(c) for c in cells]
            except ValueError:
                raise EdgeError(f"{path} line {lineno}: not numeric: {','.join(cells)!r}") from None
            if not all(math.isfinite(v) for v in vals):
                raise EdgeError(f"{path} line {lineno}: a value is not finite")
            rows.append(vals)
            lines.append(lineno)
    if head is None:
        raise EdgeError(f"{what}: {path} is empty")
    return head, np.array(rows, float).reshape(-1, len(head)), lines


def _scale(unit: str | None, given: str | None, where: str) -> float:
    if unit is not None and given is not None and unit != given:
        raise EdgeError(f"{where}: the file says {unit!r}, [edge] units says {given!r}")
    u = unit or given
    if u is None:
        raise EdgeError(f"{where}: the points have no unit: name it in the header "
                        "('x [mm], y [mm]') or give [edge] units")
    if u not in LENGTH_UNITS:
        raise EdgeError(f"{where}: unit {u!r}: expected one of {', '.join(LENGTH_UNITS)}")
    return LENGTH_UNITS[u]


def read_points(path: Path, place_of, units: str | None, smoothing: float,
                tolerance: float) -> list[Piece]:
    """The pieces of the spline through (``smoothing`` = 0) or near (the RMS distance
    ``smoothing``, m) the points of the CSV ``path``, placed by ``place_of(scale)``."""
    head, rows, lines = read_table(path, "[edge] points")
    names = [n for n, _ in head]
    if names[:2] != ["x", "y"] or len(names) != 2:
        raise EdgeError(f"{path}: the header must name two columns, x and y (e.g. "
                        f"'x [mm], y [mm]'), not {', '.join(names)}")
    units_x, units_y = head[0][1], head[1][1]
    if units_x != units_y:
        raise EdgeError(f"{path}: x is in {units_x!r}, y in {units_y!r}: give both in one unit")
    place = place_of(_scale(units_x, units, str(path)))
    if len(rows) < 4:
        raise EdgeError(f"{path}: {len(rows)} points; a cubic spline needs at least 4")
    pts = np.array([place.point(x, y) for x, y in rows])
    chords = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    if np.any(chords == 0.0):
        k = int(np.argmax(chords == 0.0))
        raise EdgeError(f"{path} lines {lines[k]} and {lines[k + 1]}: the same point twice")
    if np.linalg.norm(pts[-1] - pts[0]) == 0.0:
        raise EdgeError(f"{path}: the first and the last point are the same: a closed set of "
                        "points is not supported; leave the last one out")
    u = np.concatenate([[0.0], np.cumsum(chords)])
    if smoothing > 0:
        from scipy.interpolate import make_splprep
        spl, u = make_splprep(pts.T, u=u / u[-1], s=len(pts) * smoothing ** 2, k=3)
        d, dd = spl.derivative(), spl.derivative(2)
        curve = (lambda us: (spl(us).T, d(us).T, dd(us).T))
    else:
        from scipy.interpolate import make_interp_spline
        spl = make_interp_spline(u, pts, k=3)
        d, dd = spl.derivative(), spl.derivative(2)
        curve = (lambda us: (spl(us), d(us), dd(us)))
    parts = fit(curve, float(u[0]), float(u[-1]), tolerance, breaks=u, what=f"the spline "
                f"through {path}")
    out = []
    for k, (a, b) in enumerate(zip(u[:-1], u[1:])):
        segs = tuple(s for ua, ub, ss in parts if ua >= a and ub <= b for s in ss)
        out.append(Piece(f"points {k + 1}-{k + 2} (lines {lines[k]}-{lines[k + 1]})",
                         "spline", segs))
    return out


def polyline(vertices, fillets, place: Placement) -> list[Piece]:
    """The pieces of a polyline whose vertices (n x 2, placed by ``place``) are rounded with
    the fillet radii ``fillets`` (one number for every inner vertex, or one per inner vertex;
    metres, 0 = none): its lines, trimmed, and a fillet arc at each turning vertex. A closed
    polyline (its last vertex its first) has n - 1 vertices to round, the first one last."""
    v = [place.point(float(x), float(y)) for x, y in vertices]
    if len(v) < 2:
        raise EdgeError("[edge] polyline: needs at least 2 vertices")
    closed = len(v) > 3 and math.hypot(v[-1][0] - v[0][0], v[-1][1] - v[0][1]) == 0.0
    n_lines = len(v) - 1
    inner = n_lines if closed else n_lines - 1
    if isinstance(fillets, (int, float)):
        radii = [float(fillets)] * inner
    else:
        radii = [float(r) for r in fillets]
        if len(radii) != inner:
            raise EdgeError(f"[edge] fillets: {len(radii)} radii for the {inner} "
                            f"{'vertices' if closed else 'inner vertices'} of the polyline")
    if any(not (r >= 0 and math.isfinite(r)) for r in radii):
        raise EdgeError("[edge] fillets: every radius must be >= 0 m")
    u, lengths = [], []
    for k in range(n_lines):
        dx, dy = v[k + 1][0] - v[k][0], v[k + 1][1] - v[k][1]
        n = math.hypot(dx, dy)
        if n == 0.0:
            raise EdgeError(f"[edge] polyline: vertices {k + 1} and {k + 2} are the same point")
        u.append((dx / n, dy / n))
        lengths.append(n)
    # vertex j (0-based) joins line j - 1 and line j; its radius and tangent distance
    d = [0.0] * (n_lines + 1)
    fillet_at = {}
    for idx in range(inner):
        j = idx + 1 if not closed else (idx + 1) % n_lines
        a, b = u[j - 1], u[j]
        th = turn(a, b)
        r = radii[idx]
        if r == 0.0 or abs(th) <= KINK_TOL:
            continue
        if abs(th) >= math.pi - 1e-9:
            raise EdgeError(f"[edge] polyline vertex {j + 1}: the edge turns back on itself")
        d[j] = r * math.tan(0.5 * abs(th))
        fillet_at[j] = r
    if closed:
        d[n_lines] = d[0]
    for k in range(n_lines):
        if d[k] + d[k + 1] > lengths[k] * (1 + 1e-12):
            raise EdgeError(f"[edge] polyline line {k + 1}: its fillets need {d[k] + d[k + 1]:.6g} m "
                            f"of it, it is {lengths[k]:.6g} m long: smaller fillet radii")
    out = []
    for k in range(n_lines):
        if k in fillet_at and (k > 0 or closed):
            p = (v[k][0] - d[k] * u[k - 1][0], v[k][1] - d[k] * u[k - 1][1])
            q = (v[k][0] + d[k] * u[k][0], v[k][1] + d[k] * u[k][1])
            out.append(Piece(f"fillet r = {fillet_at[k] * 1e3:.6g} mm at vertex {k + 1}",
                             "fillet", (arc_through(p, u[k - 1], q),)))
        p = (v[k][0] + d[k] * u[k][0], v[k][1] + d[k] * u[k][1])
        q = (v[k + 1][0] - d[k + 1] * u[k][0], v[k + 1][1] - d[k + 1] * u[k][1])
        if math.hypot(q[0] - p[0], q[1] - p[1]) > 1e-12:
            out.append(Piece(f"line {k + 1} of the polyline", "line", (("line", *p, *q),)))
    if closed and 0 in fillet_at:
        out = out[1:] + out[:1]       # the fillet at vertex 1 last: the chain starts at line 1
    return out
