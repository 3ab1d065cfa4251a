"""Draws ``bracket.dxf``, the part of ``scenarios/part_contour.toml``, with ezdxf: the edge of a
bracket plate to deburr, in millimetres ($INSUNITS = 4) on the layer DEBURR, the plate's
other edges and a title on layers of their own.

Along the edge, in the drawing's direction (material on the right): a line up, an outside
corner with a 15 mm fillet, a line across, an inside corner with a 15 mm fillet, a line up,
a 40 mm arc bending into the part (an ARC entity), a line. Run ``python
scenarios/parts/draw_bracket.py`` to draw it again."""
from __future__ import annotations

import math
from pathlib import Path

import ezdxf

#: the edge's vertices (mm) and the fillet radius at each inner one; the bulge of a fillet
#: of sweep phi is tan(phi / 4), < 0 clockwise
VERTICES = [(0.0, 0.0), (0.0, 70.0), (40.0, 70.0), (40.0, 140.0)]
FILLET = 15.0
ARC_RADIUS = 40.0
ARC_SWEEP = 45.0            # deg, clockwise: bending into the part
TAIL = 50.0                 # mm of line after the arc


def edge_polyline() -> list[tuple[float, float, float]]:
    """The LWPOLYLINE's (x, y, bulge) rows: the lines trimmed by the fillets."""
    (x0, y0), (x1, y1), (x2, y2), (x3, y3) = VERTICES
    r = FILLET
    return [(x0, y0, 0.0),
            (x1, y1 - r, math.tan(-math.pi / 8)),         # the outside corner: turn right
            (x1 + r, y1, 0.0),
            (x2 - r, y2, math.tan(math.pi / 8)),          # the inside corner: turn left
            (x2, y2 + r, 0.0),
            (x3, y3, 0.0)]


def draw(path: Path) -> Path:
    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = 4                       # millimetres
    for name, color in (("DEBURR", 1), ("OUTLINE", 7), ("TEXT", 3)):
        doc.layers.add(name, color=color)
    msp = doc.modelspace()
    msp.add_lwpolyline(edge_polyline(), format="xyb", dxfattribs={"layer": "DEBURR"})
    # the arc from the polyline's end, turning clockwise about a centre on its right
    x3, y3 = VERTICES[3]
    cx, cy = x3 + ARC_RADIUS, y3
    msp.add_arc((cx, cy), ARC_RADIUS, 180.0 - ARC_SWEEP, 180.0, dxfattribs={"layer": "DEBURR"})
    a = math.radians(180.0 - ARC_SWEEP)
    ex, ey = cx + ARC_RADIUS * math.cos(a), cy + ARC_RADIUS * math.sin(a)
    tx, ty = math.sin(a), -math.cos(a)                # the tangent there, clockwise
    msp.add_line((ex, ey), (ex + TAIL * tx, ey + TAIL * ty), dxfattribs={"layer": "DEBURR"})
    # the rest of the plate, which the cut does not touch
    far = (ex + TAIL * tx, ey + TAIL * ty)
    msp.add_lwpolyline([far, (far[0] + 120.0, far[1]), (120.0, 0.0), (0.0, 0.0)],
                       dxfattribs={"layer": "OUTLINE"})
    msp.add_text("BRACKET 2 mm, DEBURR THE LEFT EDGE", height=4.0,
                 dxfattribs={"layer": "TEXT"}).set_placement((60.0, 20.0))
    doc.saveas(path)
    return path


if __name__ == "__main__":
    print(draw(Path(__file__).with_name("bracket.dxf")))
