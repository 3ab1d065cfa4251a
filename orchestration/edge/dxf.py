"""The edge of a DXF drawing, read with ezdxf: its LINE, ARC, CIRCLE, LWPOLYLINE (with
bulges) and SPLINE entities in model space, on one layer or on all, in the drawing's own
unit (``$INSUNITS``), placed in the arm's frame. An entity that cannot be read is refused
naming its type, handle and layer.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .biarc import fit
from .pieces import EdgeError, Piece, Placement, arc_through

#: the entity types an edge is made of
SUPPORTED = ("LINE", "ARC", "CIRCLE", "LWPOLYLINE", "SPLINE")
#: the unit names a scenario may give -> the DXF $INSUNITS code
UNIT_CODES = {"in": 1, "ft": 2, "mm": 4, "cm": 5, "m": 6, "um": 13, "dm": 14}


#: metres per drawing unit of each $INSUNITS code that is a length (the DXF reference's
#: units, the inch and its kin exact by their definitions)
METRES = {1: 0.0254, 2: 0.3048, 3: 1609.344, 4: 1e-3, 5: 1e-2, 6: 1.0, 7: 1e3, 8: 2.54e-8,
          9: 2.54e-5, 10: 0.9144, 11: 1e-10, 12: 1e-9, 13: 1e-6, 14: 0.1, 15: 10.0, 16: 100.0}


def drawing_unit(doc, given: str | None, path: Path) -> float:
    """Metres per drawing unit: the drawing's $INSUNITS, or ``given`` (a key of
    :data:`UNIT_CODES`) when the drawing has none. EdgeError when neither says, when they
    disagree, or for a unit that is not a length."""
    import ezdxf.units as units
    code = int(doc.header.get("$INSUNITS", 0))
    if given is not None and given not in UNIT_CODES:
        raise EdgeError(f"[edge] units = {given!r}: expected one of {', '.join(UNIT_CODES)}")
    if code == 0:
        if given is None:
            raise EdgeError(f"{path}: the drawing has no unit ($INSUNITS = 0, unitless): give "
                            "it as [edge] units, e.g. units = \"mm\"")
        code = UNIT_CODES[given]
    elif given is not None and UNIT_CODES[given] != code:
        raise EdgeError(f"{path}: the drawing's unit is {units.decode(code) or code!r} "
                        f"($INSUNITS = {code}), [edge] units says {given!r}")
    if code not in METRES:
        raise EdgeError(f"{path}: the drawing's unit ($INSUNITS = {code}, "
                        f"{units.decode(code)!r}) is not a length unit of a part's drawing")
    return METRES[code]


def label(e) -> str:
    return f"{e.dxftype()} #{e.dxf.handle} on layer '{e.dxf.layer}'"


def _planar(e):
    ext = e.dxf.get("extrusion", (0.0, 0.0, 1.0))
    if not (abs(ext[0]) < 1e-12 and abs(ext[1]) < 1e-12 and ext[2] > 0):
        raise EdgeError(f"{label(e)}: its plane is not the drawing's x-y plane (extrusion "
                        f"{tuple(round(float(v), 6) for v in ext)}): mirror or flatten it in CAD")


def read(path: Path, placement_of, layer: str | None, units: str | None,
         tolerance: float) -> list[Piece]:
    """The pieces of the drawing ``path`` (in its entities' order and directions), placed by
    ``placement_of(scale)`` (the drawing's metres per unit -> a :class:`Placement`)."""
    import ezdxf
    if not Path(path).is_file():
        raise EdgeError(f"[edge] dxf: {path} does not exist")
    try:
        doc = ezdxf.readfile(str(path))
    except (IOError, ezdxf.DXFStructureError) as exc:
        raise EdgeError(f"{path}: not a readable DXF file: {exc}") from None
    place = placement_of(drawing_unit(doc, units, path))
    msp = doc.modelspace()
    layers = sorted({e.dxf.layer for e in msp})
    if layer is not None:
        chosen = [e for e in msp if e.dxf.layer.lower() == layer.lower()]
        if not chosen:
            raise EdgeError(f"{path}: no entity on layer {layer!r}; its layers: "
                            + ", ".join(repr(n) for n in layers))
    else:
        chosen = list(msp)
    pieces = []
    for e in chosen:
        t = e.dxftype()
        if t not in SUPPORTED:
            hint = "" if layer else (f" (its layers: {', '.join(repr(n) for n in layers)}; "
                                     "give [edge] layer)")
            raise EdgeError(f"{path}: {label(e)} cannot be read as an edge: only "
                            f"{', '.join(SUPPORTED)} are{hint}")
        pieces.extend(_pieces(e, place, tolerance))
    if not pieces:
        raise EdgeError(f"{path}: no LINE, ARC, LWPOLYLINE or SPLINE to deburr"
                        + (f" on layer {layer!r}" if layer else ""))
    return pieces


def _pieces(e, place: Placement, tol: float) -> list[Piece]:
    t = e.dxftype()
    if t == "LINE":
        a, b = e.dxf.start, e.dxf.end
        if math.hypot(b[0] - a[0], b[1] - a[1]) == 0.0:
            return []
        return [Piece(label(e), "line", (place.segment(("line", a[0], a[1], b[0], b[1])),))]
    if t in ("ARC", "CIRCLE"):
        _planar(e)
        c, R = e.dxf.center, float(e.dxf.radius)
        if not R > 0:
            raise EdgeError(f"{label(e)}: radius {R!r}: must be > 0")
        if t == "CIRCLE":
            a0, phi = 0.0, 2.0 * math.pi
        else:
            a0 = math.radians(e.dxf.start_angle)
            sweep = (e.dxf.end_angle - e.dxf.start_angle) % 360.0
            phi = math.radians(sweep if sweep > 0 else 360.0)
        return [Piece(label(e), "arc", (place.segment(("arc", c[0], c[1], R, a0, phi)),))]
    if t == "LWPOLYLINE":
        _planar(e)
        pts = [tuple(p) for p in e.get_points("xyb")]
        if e.closed:
            pts = pts + [pts[0]]
        out = []
        for k, (p, q) in enumerate(zip(pts[:-1], pts[1:]), start=1):
            chord = (q[0] - p[0], q[1] - p[1])
            if math.hypot(*chord) == 0.0:
                continue
            bulge = float(p[2])
            name = f"{label(e)} segment {k}"
            if bulge == 0.0:
                out.append(Piece(name, "line", (place.segment(("line", p[0], p[1], q[0], q[1])),)))
                continue
            phi = 4.0 * math.atan(bulge)              # sweep, > 0 counter-clockwise
            n = math.hypot(*chord)
            ca, sa = math.cos(-0.5 * phi), math.sin(-0.5 * phi)
            t0 = ((chord[0] * ca - chord[1] * sa) / n, (chord[0] * sa + chord[1] * ca) / n)
            seg = arc_through((p[0], p[1]), t0, (q[0], q[1]))
            out.append(Piece(name, "arc", (place.segment(seg),)))
        return out
    # SPLINE: arcs within the tolerance, broken at its knots
    try:
        bs = e.construction_tool()
    except Exception as exc:                       # noqa: BLE001 - ezdxf's own words
        raise EdgeError(f"{label(e)}: cannot be read: {exc}") from None
    c, s = math.cos(place.rotation), math.sin(place.rotation)
    rot = np.array([[c, -s], [s, c]]) * place.scale

    def curve(us):
        rows = [bs.derivative(float(u), n=2) for u in us]
        p, d, dd = (np.array([[r[k][0], r[k][1]] for r in rows]) for k in range(3))
        return p @ rot.T + np.array(place.origin), d @ rot.T, dd @ rot.T
    knots = np.unique(np.asarray(bs.knots(), float))
    pieces = fit(curve, 0.0, float(bs.max_t), tol, breaks=knots, what=label(e))
    return [Piece(label(e), "spline", tuple(seg for _, _, segs in pieces for seg in segs))]
