"""The contour edge (fmus/process/contour.py, edge_kind = 2): arc length, foot points and
curvature of lines and arcs against their closed forms, eq. 8's Jacobian and its rate against
finite differences, the process's force Jacobians on it, and the table's refusals."""
import dataclasses
import math

import numpy as np
import pytest

from fmus.process import contour as C
from fmus.process import edge
from fmus.process import model as pm
from fmus.process.params import ProcessParams

#: up 0.13 m, a quarter arc of 20 mm turning right (material on the right: an outside
#: corner), 80 mm along +x1, then a quarter arc of 30 mm turning left (an inside corner)
TABLE = C.text("right", [
    ("line", 0.85, -0.1, 0.85, 0.03),
    ("arc", 0.87, 0.03, 0.02, math.pi, -math.pi / 2),
    ("line", 0.87, 0.05, 0.95, 0.05),
    ("arc", 0.95, 0.08, 0.03, -math.pi / 2, math.pi / 2),
])
LENGTH = 0.13 + 0.01 * math.pi + 0.08 + 0.015 * math.pi


@pytest.fixture(scope="module")
def c():
    return C.parse(TABLE)


def test_length_and_joints_are_those_of_the_pieces(c):
    assert c.length == pytest.approx(LENGTH, rel=1e-15)
    np.testing.assert_allclose(C.joints(c), [0.13, 0.13 + 0.01 * math.pi,
                                             0.21 + 0.01 * math.pi], rtol=1e-15)


def test_position_tangent_normal_curvature_by_arc_length(c):
    # on the first line: x1 = 0.85, tangent +x2, material (normal) +x1, straight
    np.testing.assert_allclose(C.at(c, 0.05), (0.85, -0.05, 0, 1, 1, 0, 0), atol=1e-15)
    # half way round the outside fillet: 45 deg, bending towards the material, k = 1/R
    s = 0.13 + 0.005 * math.pi
    x, y, t1, t2, n1, n2, k = C.at(c, s)
    r = math.sqrt(0.5)
    np.testing.assert_allclose((x, y), (0.87 - 0.02 * r, 0.03 + 0.02 * r), atol=1e-15)
    np.testing.assert_allclose((t1, t2), (r, r), atol=1e-15)
    np.testing.assert_allclose((n1, n2), (r, -r), atol=1e-15)      # towards the centre
    assert k == pytest.approx(50.0)
    # the inside fillet bends away from the material: k = -1/R
    assert C.at(c, LENGTH - 1e-3)[6] == pytest.approx(-1 / 0.03)


def test_locate_is_the_inverse_of_at(c):
    rng = np.random.default_rng(3)
    for s in rng.uniform(0, LENGTH, 200):
        r_n = rng.uniform(-2e-3, 2e-3)
        x = edge.point(edge.Edge(kind=2, contour=c), r_n, s)
        got = C.locate(c, *x)
        assert got[0] == pytest.approx(r_n, abs=1e-14)
        assert got[1] == pytest.approx(s, abs=1e-14)
        np.testing.assert_allclose(got[2:], C.at(c, s)[4:6] + C.at(c, s)[2:4] + (C.at(c, s)[6],),
                                   atol=1e-12)


def test_the_ends_go_on_along_the_first_and_last_segment(c):
    r_n, r_t = C.locate(c, 0.851, -0.2)[:2]          # 0.1 m before the start, 1 mm inside
    assert (r_n, r_t) == pytest.approx((1e-3, -0.1), abs=1e-15)


E = edge.Edge(kind=2, contour=C.parse(TABLE))


def near_points(n=60, seed=5):
    rng = np.random.default_rng(seed)
    s = rng.uniform(0.01, LENGTH - 0.01, n)
    s = s[np.min(np.abs(s[:, None] - np.array(C.joints(E.contour))[None]), axis=1) > 3e-3]
    return [edge.point(E, rng.uniform(-2e-3, 2e-3), si) for si in s]


def test_jacobian_against_central_differences():
    eps = 1e-7
    for x in near_points():
        J = edge.jacobian(E, x)
        for j in range(2):
            dx = np.zeros(2)
            dx[j] = eps
            fd = (np.array(edge.curved(E, x + dx)) - np.array(edge.curved(E, x - dx))) / (2 * eps)
            np.testing.assert_allclose(J[:, j], fd, rtol=1e-6, atol=1e-8)


def test_jacobian_rate_against_central_differences():
    rng = np.random.default_rng(9)
    eps = 1e-7
    for x in near_points():
        v = rng.normal(size=2)
        fd = (edge.jacobian(E, x + eps * v) - edge.jacobian(E, x - eps * v)) / (2 * eps)
        np.testing.assert_allclose(edge.jacobian_dot(E, x, v), fd, rtol=1e-5, atol=1e-6)


def test_the_process_force_jacobians_against_central_differences():
    m = pm.setup(ProcessParams(edge_kind=2, edge=TABLE, burr_profile="0 0.5e-3; 0.3 2e-3",
                               b2=3.0))
    rng = np.random.default_rng(11)
    eps = 1e-8
    for x in near_points(20):
        n = np.array(edge.frame(E, x)[0])
        x = x + (1e-4 - edge.curved(E, x)[0]) * n            # 0.1 mm inside the material
        u = np.array([*x, *rng.normal(scale=0.01, size=2)])
        J = pm.force_jacobians(m, *u)
        dF = np.column_stack([np.reshape(J[:4], (2, 2)), np.reshape(J[4:], (2, 2))])
        for j in range(4):
            du = np.zeros(4)
            du[j] = eps
            fd = (np.array(pm.signals(m, u + du)[0][:2])
                  - np.array(pm.signals(m, u - du)[0][:2])) / (2 * eps)
            np.testing.assert_allclose(dF[:, j], fd, rtol=1e-5, atol=1e-3)


@pytest.mark.parametrize("table, words", [
    ("", "starts with the side"),
    ("up; line 0 0 1 0", "starts with the side"),
    ("left", "no segment"),
    ("left; line 0 0 0 0", "segment 1: the line has no length"),
    ("left; line 0 0 1 x", "segment 1: 'x' is not a number"),
    ("left; arc 0 0 -1 0 1", "radius"),
    ("left; arc 0 0 1 0 7", "sweep"),
    ("left; curve 0 0 1 0", "expected 'line"),
    ("left; line 0 0 1 0; line 1.1 0 2 0", "segment 2 starts 0.1 m from where segment 1 ends"),
    ("right; line 0.85 -0.1 0.85 0.05; line 0.85 0.05 0.95 0.05",
     "a corner of -90 deg between segments 1 and 2, at (0.85, 0.05) m"),
    ("left closed; line 0 0 1 0; line 1 0 1 1; line 1 1 0 0", "a corner of 90 deg"),
])
def test_a_bad_table_is_refused_naming_the_segment(table, words):
    with pytest.raises(ValueError, match="parameter edge") as err:
        C.parse(table)
    assert words in str(err.value)


def test_a_closed_contour_jumps_from_its_length_to_0_where_it_closes():
    circle = C.parse("left closed; arc 0 0 0.1 0 6.283185307179586")
    assert circle.closed and circle.length == pytest.approx(0.2 * math.pi)
    assert C.locate(circle, 0.1, -1e-6)[1] == pytest.approx(0.2 * math.pi, abs=2e-5)
    assert C.locate(circle, 0.1, 1e-6)[1] == pytest.approx(0.0, abs=2e-5)
    # the material inside the circle travelled counter-clockwise: r_n = R - rho
    assert C.locate(circle, 0.0, 0.099)[0] == pytest.approx(1e-3)


def test_the_index_of_near_segments_changes_no_value():
    """locate with the index of near segments equals the scan of every segment, bit for bit,
    also on a contour much longer than its cells and before and after its ends."""
    rng = np.random.default_rng(17)
    segs = [("line", 0.0, 0.0, 0.0, 0.05)]
    x, y, a = 0.0, 0.05, math.pi / 2
    for k in range(60):                       # a wiggly chain of tangent arcs and lines
        R, phi = rng.uniform(0.004, 0.05), rng.uniform(-1.2, 1.2)
        sg = 1.0 if phi > 0 else -1.0
        cx, cy = x - sg * R * math.sin(a), y + sg * R * math.cos(a)
        a0 = math.atan2(y - cy, x - cx)
        segs.append(("arc", cx, cy, R, a0, phi))
        x, y, a = cx + R * math.cos(a0 + phi), cy + R * math.sin(a0 + phi), a + phi
    c = C.parse(C.text("left", segs))
    plain = dataclasses.replace(c, index={})
    assert c.index
    pts = [C.at(c, s)[:2] for s in rng.uniform(-0.05, c.length + 0.05, 400)]
    for p in pts:
        for q in (p, p + rng.normal(scale=3e-3, size=2), p + rng.normal(scale=0.03, size=2)):
            assert C.locate(c, *q) == C.locate(plain, *q)
