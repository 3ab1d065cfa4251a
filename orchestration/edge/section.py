"""A scenario's ``[edge]``: the edge from a DXF drawing, measured points or a polyline with
fillets, placed in the arm's frame, with the side of the material, as one contour
(``fmus/process/contour.py``): its table (the String parameter ``edge`` of the process and the
controller), its pieces by arc length (for the figures per segment), the end of the cut and
the burr profile. Every key: docs/scenarios.md, ``[edge]``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from fmus.process import contour as C

from . import burr as _burr
from . import chain as _chain
from . import dxf as _dxf
from . import points as _points
from .pieces import EdgeError, Placement

#: [edge] key -> (TOML type(s), unit, default, meaning)
KEYS = {
    "dxf": (str, "", None, "DXF drawing of the edge (LINE, ARC, CIRCLE, LWPOLYLINE, SPLINE)"),
    "layer": (str, "", None, "the drawing's layer holding the edge (default: every layer)"),
    "points": (str, "", None, "CSV of points x, y along the edge (a spline through them)"),
    "polyline": (list, "", None, "vertices [[x, y], ...] of a polyline"),
    "fillets": ((float, list), "m", 0.0, "fillet radius at each inner vertex of the polyline"),
    "units": (str, "", None, "the source's length unit where it does not say (mm, m, in, ...)"),
    "material": (str, "", None, "the side of the material along the direction of travel: "
                                "left or right"),
    "origin": (list, "m", [0.0, 0.0], "where the source's origin lies in the arm's frame"),
    "rotation": (float, "deg", 0.0, "the source turned counter-clockwise by this angle"),
    "reverse": (bool, "", False, "travel the edge against the source's direction"),
    "tolerance": (float, "m", 1e-6, "largest distance of the arcs from a spline"),
    "smoothing": (float, "m", 0.0, "points: RMS distance of the spline from them (0: through)"),
    "corner_fillet": (float, "m", 0.0, "round each sharp corner between two lines with this "
                                       "radius (0: a corner is refused)"),
    "end": (float, "m", None, "arc length where the cut stops (default: the edge's end)"),
    "burr": (str, "", None, "CSV of the burr profile: s and h, or s and b1"),
}
#: a cut on a closed contour keeps this far from the point where the contour closes (m):
#: there the nearest edge point, and with it r_t, jumps from the length to 0
CLOSED_GAP = 1e-3


@dataclass(frozen=True)
class Part:
    """One drawn element along the cut, for the figures per segment."""
    label: str
    kind: str               # line, arc, fillet, spline
    s_from: float           # m
    s_to: float             # m
    curvature: tuple[float, float]   # 1/m, the least and the largest k on it (dt/ds = k n)


@dataclass(frozen=True)
class EdgeData:
    """What an ``[edge]`` gives the run: the contour's ``table`` (and its ``contour``), the
    ``parts`` in the order of travel, where the cut may start and must end (m of arc length),
    and the burr profile table (``''``: the process's sections)."""
    table: str
    contour: C.Contour
    parts: tuple[Part, ...]
    end: float
    burr_profile: str
    source: str

    @property
    def length(self) -> float:
        return self.contour.length


def _typed(key, value):
    types, unit, _, _ = KEYS[key]
    types = types if isinstance(types, tuple) else (types,)
    if float in types and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if not isinstance(value, types) or (bool not in types and isinstance(value, bool)):
        names = " or ".join(t.__name__ for t in types)
        raise EdgeError(f"[edge] {key} = {value!r} has the wrong type: expected {names}")
    if isinstance(value, float) and not math.isfinite(value):
        raise EdgeError(f"[edge] {key} = {value!r} is not a finite number")
    return value


def _pair(key, value):
    if (not isinstance(value, list) or len(value) != 2
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
        raise EdgeError(f"[edge] {key} = {value!r}: expected [x, y]")
    return float(value[0]), float(value[1])


def make(table: dict, base: Path, process: dict) -> EdgeData:
    """The edge of the ``[edge]`` table ``table`` (files relative to ``base``); ``process``:
    the process's parameter values (k_b and burr_thickness, for a b1 profile). EdgeError
    naming the key, file, entity or point."""
    from fmus.process.params import ProcessParams
    unknown = [k for k in table if k not in KEYS]
    if unknown:
        from ..suggest import did_you_mean
        raise EdgeError(f"[edge] {unknown[0]}: unknown key; known: {sorted(KEYS)}"
                        + did_you_mean(unknown[0], KEYS))
    t = {k: _typed(k, v) for k, v in table.items()}
    sources = [k for k in ("dxf", "points", "polyline") if k in t]
    if len(sources) != 1:
        raise EdgeError("[edge] needs one source of the edge: dxf, points or polyline"
                        + (f" (got {', '.join(sources)})" if sources else ""))
    source = sources[0]
    side = t.get("material")
    if side not in C.SIDES:
        raise EdgeError("[edge] material: the side of the material along the direction of "
                        f"travel must be given, 'left' or 'right' (got {side!r})")
    for k in ("tolerance",):
        if k in t and not t[k] > 0:
            raise EdgeError(f"[edge] {k} = {t[k]!r} m must be > 0")
    for k in ("smoothing", "corner_fillet"):
        if k in t and not t[k] >= 0:
            raise EdgeError(f"[edge] {k} = {t[k]!r} m must be >= 0")
    for k, allowed in (("layer", ("dxf",)), ("smoothing", ("points",)),
                       ("fillets", ("polyline",))):
        if k in t and source not in allowed:
            raise EdgeError(f"[edge] {k} applies to {' or '.join(allowed)} only")
    origin = _pair("origin", t.get("origin", [0.0, 0.0]))
    rotation = math.radians(t.get("rotation", 0.0))
    tol = t.get("tolerance", KEYS["tolerance"][2])

    def place(scale):
        return Placement(scale, rotation, origin)
    if source == "dxf":
        path = base / t["dxf"]
        what = str(path) + (f" layer {t['layer']!r}" if "layer" in t else "")
        pieces = _dxf.read(path, place, t.get("layer"), t.get("units"), tol)
        pieces, closed = _chain.chain(pieces, what)
    elif source == "points":
        path = base / t["points"]
        what = str(path)
        pieces = _points.read_points(path, place, t.get("units"), t.get("smoothing", 0.0), tol)
        closed = False
    else:
        what = "[edge] polyline"
        verts = [_pair(f"polyline[{i}]", v) for i, v in enumerate(t["polyline"])]
        scale = _points.LENGTH_UNITS.get(t.get("units", "m"))
        if scale is None:
            raise EdgeError(f"[edge] units = {t['units']!r}: expected one of "
                            f"{', '.join(_points.LENGTH_UNITS)}")
        fillets = t.get("fillets", 0.0)
        if isinstance(fillets, list):
            fillets = [f * scale for f in fillets]
        else:
            fillets *= scale
        pieces = _points.polyline(verts, fillets, place(scale))
        closed = len(verts) > 3 and verts[0] == verts[-1]
    if t.get("reverse", False):
        pieces = _chain.reverse(pieces)
    sign = C.SIDES[side]
    pieces = _chain.smooth(pieces, closed, sign, t.get("corner_fillet", 0.0), what)
    text = C.text(side, [s for p in pieces for s in p.segments], closed=closed)
    try:
        contour = C.parse(text)
    except ValueError as exc:
        raise EdgeError(f"{what}: {exc}") from None
    parts, i = [], 0
    for p in pieces:
        n = len(p.segments)
        ks = [sign * (s[5] / abs(s[5])) / s[3] if s[0] == "arc" else 0.0 for s in p.segments]
        s_to = contour.starts[i + n] if i + n < len(contour.starts) else contour.length
        parts.append(Part(p.label, p.kind, contour.starts[i], s_to, (min(ks), max(ks))))
        i += n
    L = contour.length
    end = t.get("end", L - CLOSED_GAP if closed else L)
    limit = L - CLOSED_GAP if closed else L
    if not 0.0 < end <= limit * (1 + 1e-12):
        raise EdgeError(f"[edge] end = {end!r} m: the cut ends within the edge, 0 < end <= "
                        f"{limit:.6g} m" + (f" (a closed contour's cut keeps {CLOSED_GAP * 1e3:g}"
                                            " mm from where it closes)" if closed else ""))
    profile = ""
    if "burr" in t:
        pp = ProcessParams(**{k: v for k, v in process.items()
                              if k in ("k_b", "burr_thickness")})
        profile = _burr.read(base / t["burr"], pp.k_b, pp.burr_thickness)[0]
    return EdgeData(text, contour, tuple(parts), float(min(end, limit)), profile, what)
