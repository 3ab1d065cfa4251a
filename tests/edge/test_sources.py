"""The edge from data (orchestration/edge/): a DXF drawing read with ezdxf (LINE, ARC,
LWPOLYLINE with bulges, SPLINE, $INSUNITS, layers), points through a scipy spline, a polyline
with fillets; lengths, curvatures and distances against closed forms, corners refused naming
their position or rounded, entities that cannot be read named."""
import math

import ezdxf
import numpy as np
import pytest
from scipy.interpolate import make_interp_spline

from fmus.process import contour as C
from orchestration.edge import section
from orchestration.edge.pieces import EdgeError


def make(tmp_path, **table):
    return section.make(table, tmp_path, {})


def drawing(tmp_path, name="part.dxf", units=4, build=None):
    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = units
    doc.layers.add("EDGE")
    build(doc.modelspace())
    doc.saveas(tmp_path / name)
    return name


def outline(msp, layer="EDGE"):
    """mm: up 50, a bulge fillet R 10 (outside corner for material on the right), 20 along
    +x, a LINE of 20, an ARC R 10 turning left (inside corner), entities out of order."""
    a = {"layer": layer}
    msp.add_arc((50, 70), 10, 270, 360, dxfattribs=a)
    msp.add_lwpolyline([(0, 0, 0), (0, 50, math.tan(-math.pi / 8)), (10, 60, 0), (30, 60, 0)],
                       format="xyb", dxfattribs=a)
    msp.add_line((50, 60), (30, 60), dxfattribs=a)          # drawn against the travel


LENGTH_MM = 50 + 5 * math.pi + 20 + 20 + 5 * math.pi


def test_a_dxf_outline_in_millimetres_is_chained_in_metres(tmp_path):
    e = make(tmp_path, dxf=drawing(tmp_path, build=outline), material="right",
             origin=[0.8, -0.1])
    assert e.length == pytest.approx(LENGTH_MM * 1e-3, rel=1e-14)
    kinds = [(p.kind, p.curvature[0]) for p in e.parts]
    # the LWPOLYLINE's pieces first (the arc was drawn first but the chain starts behind it)
    assert [k for k, _ in kinds] == ["line", "arc", "line", "line", "arc"]
    assert kinds[1][1] == pytest.approx(100.0) and kinds[4][1] == pytest.approx(-100.0)
    np.testing.assert_allclose(C.at(e.contour, 0.0)[:2], (0.8, -0.1), atol=1e-15)
    np.testing.assert_allclose(C.at(e.contour, e.length)[:2], (0.86, -0.03), atol=1e-15)
    assert "LINE #" in e.parts[3].label and "on layer 'EDGE'" in e.parts[3].label


@pytest.mark.parametrize("units, scale", [(1, 0.0254), (2, 0.3048), (6, 1.0)])
def test_the_drawing_unit_scales_the_edge(tmp_path, units, scale):
    e = make(tmp_path, dxf=drawing(tmp_path, units=units, build=outline), material="right")
    assert e.length == pytest.approx(LENGTH_MM * scale, rel=1e-14)


def test_a_unitless_drawing_needs_its_unit(tmp_path):
    name = drawing(tmp_path, units=0, build=outline)
    with pytest.raises(EdgeError, match=r"no unit \(\$INSUNITS = 0"):
        make(tmp_path, dxf=name, material="right")
    assert make(tmp_path, dxf=name, material="right", units="mm").length == \
        pytest.approx(LENGTH_MM * 1e-3)
    with pytest.raises(EdgeError, match="the drawing's unit is 'mm'.*says 'in'"):
        make(tmp_path, dxf=drawing(tmp_path, build=outline), material="right", units="in")


def test_the_layer_selects_and_other_entities_are_named(tmp_path):
    def build(msp):
        outline(msp)
        msp.add_text("PART 42", dxfattribs={"layer": "TEXT"})
        msp.add_line((0, 0), (0, -30), dxfattribs={"layer": "DIM"})
    name = drawing(tmp_path, build=build)
    with pytest.raises(EdgeError, match=r"TEXT #\w+ on layer 'TEXT' cannot be read.*give "
                                        r"\[edge\] layer"):
        make(tmp_path, dxf=name, material="right")
    assert make(tmp_path, dxf=name, layer="edge", material="right").length == \
        pytest.approx(LENGTH_MM * 1e-3)
    with pytest.raises(EdgeError, match="no entity on layer 'EDGES'; its layers: 'DIM', "
                                        "'EDGE', 'TEXT'"):
        make(tmp_path, dxf=name, layer="EDGES", material="right")


def test_a_gap_a_branch_and_a_corner_are_refused_naming_where(tmp_path):
    def gap(msp):
        msp.add_line((0, 0), (0, 50))
        msp.add_line((0, 50.1), (0, 80))
    with pytest.raises(EdgeError, match="more than one chain.*ends at"):
        make(tmp_path, dxf=drawing(tmp_path, "gap.dxf", build=gap), material="right")

    def branch(msp):
        msp.add_line((0, 0), (0, 50))
        msp.add_line((0, 50), (0, 80))
        msp.add_line((0, 50), (20, 50))
    with pytest.raises(EdgeError, match=r"3 entities meet at \(0, 0.05\) m"):
        make(tmp_path, dxf=drawing(tmp_path, "branch.dxf", build=branch), material="right")

    def corner(msp):
        msp.add_lwpolyline([(0, 0), (0, 50), (30, 50)])
    name = drawing(tmp_path, "corner.dxf", build=corner)
    with pytest.raises(EdgeError, match=r"an outside corner of 90 deg at \(0, 0.05\) m between "
                                        r"LWPOLYLINE #\w+ on layer '0' segment 1 and"):
        make(tmp_path, dxf=name, material="right")
    with pytest.raises(EdgeError, match="an inside corner of 90 deg"):
        make(tmp_path, dxf=name, material="left")
    # handled: a fillet of 5 mm replaces 2 x 5 mm of line by a quarter circle
    e = make(tmp_path, dxf=name, material="right", corner_fillet=0.005)
    assert e.length == pytest.approx(0.08 - 0.01 + 0.0025 * math.pi, rel=1e-14)
    assert [p.kind for p in e.parts] == ["line", "fillet", "line"]
    assert e.parts[1].curvature == pytest.approx((200.0, 200.0))


def test_a_dxf_spline_becomes_arcs_within_the_tolerance(tmp_path):
    fit = [(0, 0), (20, 5), (40, 2), (60, 10), (80, 8)]
    name = drawing(tmp_path, build=lambda msp: msp.add_spline(fit))
    e = make(tmp_path, dxf=name, material="left", tolerance=1e-6)
    bs = ezdxf.readfile(tmp_path / name).modelspace().query("SPLINE")[0].construction_tool()
    pts = np.array([[p[0], p[1]] for p in bs.points(np.linspace(0, bs.max_t, 1500))]) * 1e-3
    dev = max(abs(C.locate(e.contour, *p)[0]) for p in pts)
    assert dev <= 1e-6
    assert e.length == pytest.approx(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)),
                                     rel=1e-5)
    np.testing.assert_allclose(C.at(e.contour, 0.0)[:2], (0, 0), atol=1e-15)
    np.testing.assert_allclose(C.at(e.contour, e.length)[:2], (0.08, 0.008), atol=1e-12)


def test_points_give_a_spline_through_them_within_the_tolerance(tmp_path):
    x = np.linspace(0, 100, 12)
    y = 10 * np.sin(x / 30)
    (tmp_path / "p.csv").write_text("x [mm], y [mm]\n" + "".join(f"{float(a)!r},{float(b)!r}\n"
                                                                 for a, b in zip(x, y)))
    e = make(tmp_path, points="p.csv", material="left")
    pts = np.c_[x, y] * 1e-3
    u = np.r_[0, np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))]
    spl = make_interp_spline(u, pts, k=3)
    dev = max(abs(C.locate(e.contour, *p)[0]) for p in spl(np.linspace(0, u[-1], 2000)))
    assert dev <= 1e-6
    # through every point, one piece between two points
    assert max(abs(C.locate(e.contour, *p)[0]) for p in pts) <= 1e-12
    assert len(e.parts) == 11 and e.parts[0].label == "points 1-2 (lines 2-3)"
    # the arcs' curvature follows the spline's, k = (x' y'' - y' x'') / |x'|^3 (material on
    # the left: k > 0 to the left), at the same arc length
    ud = np.linspace(0, u[-1], 20001)
    d1, d2 = spl(ud, 1), spl(ud, 2)
    k_spline = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / np.linalg.norm(d1, axis=1) ** 3
    s_spline = np.r_[0, np.cumsum(np.linalg.norm(np.diff(spl(ud), axis=0), axis=1))]
    s = np.linspace(0.0, e.length, 400)
    k_max = np.max(np.abs(k_spline))
    np.testing.assert_allclose([C.at(e.contour, si)[6] for si in s],
                               np.interp(s, s_spline, k_spline), atol=0.1 * k_max + 0.1 + 0.01)


def test_points_need_their_unit_and_distinct_points(tmp_path):
    (tmp_path / "p.csv").write_text("x, y\n0, 0\n1, 1\n2, 0\n3, 1\n")
    with pytest.raises(EdgeError, match="no unit"):
        make(tmp_path, points="p.csv", material="left")
    assert make(tmp_path, points="p.csv", material="left", units="mm").length < 0.01
    (tmp_path / "q.csv").write_text("x [mm], y [mm]\n0, 0\n1, 1\n1, 1\n3, 1\n")
    with pytest.raises(EdgeError, match="q.csv lines 3 and 4: the same point twice"):
        make(tmp_path, points="q.csv", material="left")


def test_a_polyline_with_fillets_has_the_closed_form_length(tmp_path):
    e = make(tmp_path, polyline=[[0, 0], [0, 100], [80, 100], [80, 150]], units="mm",
             fillets=[20, 10], material="right")
    # each 90 deg fillet of radius r replaces 2 r of line by (pi / 2) r
    assert e.length == pytest.approx((230 - 40 - 20 + math.pi / 2 * 30) * 1e-3, rel=1e-14)
    assert [p.kind for p in e.parts] == ["line", "fillet", "line", "fillet", "line"]
    assert e.parts[1].curvature[0] == pytest.approx(50.0)     # outside: towards the material
    assert e.parts[3].curvature[0] == pytest.approx(-100.0)   # inside
    with pytest.raises(EdgeError, match="polyline line 2: its fillets need 0.12 m of it, it is "
                                        "0.08 m long"):
        make(tmp_path, polyline=[[0, 0], [0, 100], [80, 100], [80, 150]], units="mm",
             fillets=60, material="right")


@pytest.mark.parametrize("table, words", [
    (dict(material="right"), "needs one source"),
    (dict(polyline=[[0, 0], [0, 1]], dxf="a.dxf", material="right"), "got dxf, polyline"),
    (dict(polyline=[[0, 0], [0, 1]]), "material"),
    (dict(polyline=[[0, 0], [0, 1]], material="up"), "'left' or 'right'"),
    (dict(polyline=[[0, 0], [0, 1]], material="right", tolerence=1e-6), "did you mean"),
    (dict(polyline=[[0, 0], [0, 1]], material="right", layer="A"), "layer applies to dxf"),
    (dict(polyline=[[0, 0], [0, 1]], material="right", end=2.0), "end = 2.0 m"),
    (dict(dxf="missing.dxf", material="right"), "does not exist"),
])
def test_bad_edge_tables_are_refused_naming_the_key(tmp_path, table, words):
    with pytest.raises(EdgeError, match=words):
        make(tmp_path, **table)


def test_the_burr_profile_in_heights_or_in_b1(tmp_path):
    (tmp_path / "h.csv").write_text("s [mm], h [mm]\n0, 0.5\n100, 2\n")
    e = make(tmp_path, polyline=[[0, 0], [0, 0.2]], material="right", burr="h.csv")
    assert e.burr_profile == "0.0 0.0005; 0.1 0.002"
    (tmp_path / "b.csv").write_text("s [m], b1 [N.s/m]\n0, 20\n0.1, 80\n")
    e = section.make(dict(polyline=[[0, 0], [0, 0.2]], material="right", burr="b.csv"),
                     tmp_path, {"k_b": 8e8, "burr_thickness": 5e-5})
    rows = [[float(v) for v in r.split()] for r in e.burr_profile.split(";")]
    np.testing.assert_allclose(rows, [[0, 5e-4], [0.1, 2e-3]], rtol=1e-15)


def test_a_circle_is_a_closed_contour(tmp_path):
    name = drawing(tmp_path, "c.dxf", build=lambda msp: msp.add_circle((100, 0), 20))
    e = make(tmp_path, dxf=name, material="left")          # the disc: left of counter-clockwise
    assert e.contour.closed and e.length == pytest.approx(0.04 * math.pi, rel=1e-15)
    assert e.end == pytest.approx(e.length - section.CLOSED_GAP)
    assert C.locate(e.contour, 0.105, 0.0)[0] == pytest.approx(0.015)   # 15 mm inside
    assert all(math.isnan(v) for v in C.locate(e.contour, 0.1, 0.0))    # at the centre: none


def test_the_placement_turns_and_moves_the_source_and_reverse_runs_it_back(tmp_path):
    e = make(tmp_path, polyline=[[0, 0], [100, 0], [100, 50]], units="mm", fillets=10,
             material="left", rotation=90.0, origin=[0.8, -0.1], reverse=True)
    # turned by 90 deg: (x, y) -> (-y, x); reversed: the chain starts at the last vertex
    np.testing.assert_allclose(C.at(e.contour, 0.0)[:2], (0.8 - 0.05, -0.1 + 0.1), atol=1e-15)
    np.testing.assert_allclose(C.at(e.contour, e.length)[:2], (0.8, -0.1), atol=1e-15)
    assert [p.kind for p in e.parts] == ["line", "fillet", "line"]
