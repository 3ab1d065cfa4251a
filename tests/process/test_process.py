"""Process model (fmus/process/model.py): contact, cutting force (eq. 2), MRR (eq. 1)."""
import dataclasses
import math

import numpy as np
import pytest

from fmus.process import edge, model as pm
from fmus.process.params import ProcessParams
from fmus.params import fields, table

P0 = ProcessParams()
STRAIGHT = pm.setup(P0)
ARC = pm.setup(ProcessParams(edge_kind=1))
PEN = 1e-4  # m, chamfer depth used in the tests


def tool(m, r_n, r_t, dr_n=0.0, dr_t=0.0):
    """Inputs (x_tip, v_tip) of a tool at curved coordinates (r_n, r_t) moving with
    curved velocity (dr_n, dr_t): v = J^-1 dr."""
    x = edge.point(m.edge, r_n, r_t)
    v = np.linalg.solve(edge.jacobian(m.edge, x), [dr_n, dr_t])
    return [x[0], x[1], v[0], v[1]]


def out(m, u, V=0.0):
    return pm.outputs([V], u, m)


# ------------------------------------------------------------------ out of contact

@pytest.mark.parametrize("m", [STRAIGHT, ARC], ids=["straight", "arc"])
@pytest.mark.parametrize("r_n", [-1e-2, -1e-6, 0.0])
@pytest.mark.parametrize("dr", [(0.0, 0.0), (0.3, 0.01), (-0.2, -0.05)])
def test_no_force_out_of_contact(m, r_n, dr):
    o = out(m, tool(m, r_n, -0.02, *dr))
    if m is ARC and r_n == 0.0:
        # edge.point then edge.curved rounds: only test where r_n is certainly <= 0
        assert o["r_n"] <= 1e-15
        if o["r_n"] > 0:
            return
    assert o["F_tip[1]"] == 0.0 and o["F_tip[2]"] == 0.0
    assert o["lambda"] == 0.0 and o["f_t"] == 0.0 and o["MRR"] == 0.0
    assert o["in_contact"] == 0.0 and o["chamfer_depth"] == 0.0
    assert o["b1"] == pytest.approx(40.0)   # the burr is still there (section 2), it is just not cut


# ------------------------------------------------------------------ static contact

@pytest.mark.parametrize("m", [STRAIGHT, ARC], ids=["straight", "arc"])
@pytest.mark.parametrize("pen", [1e-6, 5e-5, 1e-4, 1e-3])
def test_static_contact_lambda_is_k_e_times_penetration(m, pen):
    u = tool(m, pen, 0.01)
    o = out(m, u)
    assert o["r_n"] == pytest.approx(pen, rel=1e-9)
    assert o["lambda"] == pytest.approx(m.p.k_e * pen, rel=1e-9)
    assert o["chamfer_depth"] == o["r_n"] and o["in_contact"] == 1.0
    # at rest: f_t = b3 (eq. 2), but no tangential force is applied (regularized sign)
    assert o["f_t"] == m.p.b3
    n, _ = edge.frame(m.edge, u[:2])
    np.testing.assert_allclose([o["F_tip[1]"], o["F_tip[2]"]], -o["lambda"] * n, rtol=0, atol=1e-15)


def test_default_contact_gives_a_tenth_of_a_millimetre_at_two_newtons():
    assert 2.0 / P0.k_e == pytest.approx(1e-4)
    f, zeta = pm.contact_frequency(P0, 1.0)
    assert f == pytest.approx(math.sqrt(2e4) / (2 * math.pi))   # 22.5 Hz
    assert zeta == pytest.approx(1 / math.sqrt(2), rel=1e-3)


# ------------------------------------------------------------------ no pulling

@pytest.mark.parametrize("m", [STRAIGHT, ARC], ids=["straight", "arc"])
def test_no_pulling_while_separating_quickly(m):
    for dr_n in np.linspace(-1.0, 0.5, 301):
        o = out(m, tool(m, PEN, 0.0, dr_n, 0.0))
        assert o["lambda"] >= 0.0
        expected = max(0.0, m.p.k_e * PEN + m.p.c_e * dr_n)
        assert o["lambda"] == pytest.approx(expected, rel=1e-9, abs=1e-12)
    o = out(m, tool(m, PEN, 0.0, -1.0, 0.0))        # k_e r_n + c_e dr_n = 2 - 200 < 0
    assert o["lambda"] == 0.0
    n, _ = edge.frame(m.edge, tool(m, PEN, 0.0)[:2])
    F = np.array([o["F_tip[1]"], o["F_tip[2]"]])
    assert F @ n <= 1e-15        # never pulls the tool into the workpiece


# ------------------------------------------------------------------ cutting force, eq. 2

SECTIONS = [(-0.1, -0.04, 0.5e-3), (-0.04, 0.0, 1.0e-3), (0.0, 0.03, 2.0e-3), (0.03, 0.1, 0.8e-3)]


@pytest.mark.parametrize("m", [STRAIGHT, ARC], ids=["straight", "arc"])
@pytest.mark.parametrize("speed", [0.002, 0.01, -0.015])
def test_cutting_force_in_each_burr_section_at_constant_speed(m, speed):
    p = m.p
    for a, b, h in SECTIONS:
        for r_t in np.linspace(a, b, 7)[:-1]:           # [a, b): the section's own points
            r_t = float(r_t)
            o = out(m, tool(m, PEN, r_t, 0.0, speed))
            if abs(o["r_t"] - a) < 1e-12 and o["r_t"] < a:   # rounding put it before a
                continue
            b1 = p.k_b * h * p.burr_thickness
            assert o["burr_height"] == h
            assert o["b1"] == pytest.approx(b1, rel=1e-12)
            assert o["f_t"] == pytest.approx(b1 * abs(speed) + p.b3, rel=1e-9)
            # the cutting force opposes the motion along the tangent
            _, t = edge.frame(m.edge, tool(m, PEN, r_t)[:2])
            F = np.array([o["F_tip[1]"], o["F_tip[2]"]])
            assert F @ t == pytest.approx(-math.copysign(o["f_t"], speed), rel=1e-9)


def test_default_b1_of_the_sections():
    assert [b1 for _, _, b1, _ in pm.feed_rates(STRAIGHT, 0.5)] == pytest.approx([20, 40, 80, 32])
    assert [f for *_, f in pm.feed_rates(STRAIGHT, 0.5)] == pytest.approx(
        [0.02, 0.01, 0.005, 0.0125])


def test_cutting_force_b2_term_and_no_burr_outside_the_profile():
    m = pm.setup(ProcessParams(b2=3.0))
    o = out(m, tool(m, PEN, -0.02, 0.004, 0.01))
    assert o["f_t"] == pytest.approx(40.0 * 0.01 + 3.0 * 0.004 + 0.1, rel=1e-12)
    o = out(m, tool(m, PEN, -0.02, -0.004, -0.01))
    assert o["f_t"] == pytest.approx(40.0 * 0.01 + 3.0 * 0.004 + 0.1, rel=1e-12)
    for r_t in (-0.2, -0.1000001, 0.1, 0.3):             # before burr_start, from the last end
        o = out(m, tool(m, PEN, r_t, 0.0, 0.01))
        assert o["burr_height"] == 0.0 and o["b1"] == 0.0 and o["f_t"] == pytest.approx(0.1)


def test_tangential_force_direction_is_regularized_near_zero_speed():
    p = P0
    for speed in (0.0, 1e-4, -5e-4, 0.999e-3, 1e-3, 2e-3):
        o = out(STRAIGHT, tool(STRAIGHT, PEN, -0.02, 0.0, speed))
        assert o["f_t"] == pytest.approx(40.0 * abs(speed) + p.b3)   # reported: eq. 2
        s = max(-1.0, min(1.0, speed / p.v_reg))
        assert o["F_tip[2]"] == pytest.approx(-o["f_t"] * s, abs=1e-15)
    # continuous through zero speed
    f = [out(STRAIGHT, tool(STRAIGHT, PEN, -0.02, 0.0, v))["F_tip[2]"] for v in (-1e-9, 0.0, 1e-9)]
    assert max(f) - min(f) < 1e-6


# ------------------------------------------------------------------ arc: hand-computed geometry

def test_arc_geometry_and_force_direction_by_hand():
    m = ARC                       # centre (1.05, 0), R = 0.2, workpiece = the disc
    p = m.p
    # tool at 30 degrees on a circle of radius 0.1999 about the centre (0.1 mm inside)
    phi, rho = math.pi / 6, 0.1999
    x = [1.05 - rho * math.cos(phi), rho * math.sin(phi)]
    # moving tangentially (along +r_t) with world speed 0.01 m/s and inwards with 1 mm/s
    t_hand = np.array([math.sin(phi), math.cos(phi)])
    n_hand = np.array([math.cos(phi), -math.sin(phi)])      # towards the centre
    v = 0.01 * t_hand + 0.001 * n_hand
    o = pm.outputs([0.0], [*x, *v], m)
    assert o["r_n"] == pytest.approx(1e-4, rel=1e-9)
    assert o["r_t"] == pytest.approx(0.2 * math.pi / 6, rel=1e-12)   # = 0.10472 m
    assert o["dr_n"] == pytest.approx(0.001, rel=1e-12)
    assert o["dr_t"] == pytest.approx(0.01 * 0.2 / 0.1999, rel=1e-12)  # angular rate * R
    lam = p.k_e * 1e-4 + p.c_e * 0.001                                 # 2 + 0.2 N
    assert o["lambda"] == pytest.approx(lam, rel=1e-9)
    # r_t = 0.10472 is past the last section end 0.1: no burr, f_t = b3
    assert o["f_t"] == pytest.approx(p.b3)
    F = np.array([o["F_tip[1]"], o["F_tip[2]"]])
    np.testing.assert_allclose(F, -lam * n_hand - p.b3 * t_hand, rtol=1e-9, atol=1e-14)
    # at 90 degrees: n = (0, -1), t = (1, 0); inside burr? r_t = 0.314: no
    o = pm.outputs([0.0], [1.05, 0.1999, 0.02, 0.0], m)
    assert o["r_t"] == pytest.approx(0.1 * math.pi) and o["dr_t"] == pytest.approx(0.02 * 0.2 / 0.1999)
    np.testing.assert_allclose([o["F_tip[1]"], o["F_tip[2]"]],
                               [-p.b3, o["lambda"]], rtol=1e-9)
    # inside a burr section: r_t = -0.02 (section 2), phi = -0.1 rad
    phi = -0.1
    x = [1.05 - rho * math.cos(phi), rho * math.sin(phi)]
    t_hand = np.array([math.sin(phi), math.cos(phi)])
    n_hand = np.array([math.cos(phi), -math.sin(phi)])
    o = pm.outputs([0.0], [*x, *(-0.01 * t_hand)], m)                   # moving towards -r_t
    assert o["r_t"] == pytest.approx(-0.02, rel=1e-12)
    f_t = 40.0 * 0.01 * 0.2 / 0.1999 + p.b3
    assert o["f_t"] == pytest.approx(f_t, rel=1e-9)
    F = np.array([o["F_tip[1]"], o["F_tip[2]"]])
    np.testing.assert_allclose(F, -p.k_e * 1e-4 * n_hand + f_t * t_hand, rtol=1e-9, atol=1e-14)


# ------------------------------------------------------------------ MRR and removed volume

def test_mrr_eq1_with_45_degree_chamfer():
    o = out(STRAIGHT, tool(STRAIGHT, 2e-4, 0.01, 0.0, 0.005))          # section 3
    A_c = 0.5 * 2e-4 ** 2
    A_b = 2e-3 * P0.burr_thickness
    assert o["MRR"] == pytest.approx((A_c + A_b) * 0.005, rel=1e-9)


@pytest.mark.parametrize("m", [STRAIGHT, ARC], ids=["straight", "arc"])
def test_removed_volume_at_constant_speed_in_a_section(m):
    speed, h, n = 0.01, 1e-3, 2000                    # 20 mm inside section 2
    state = pm.initial_state()
    for k in range(n):
        u = tool(m, PEN, -0.035 + speed * (k * h), 0.0, speed)
        state, o = pm.step(state, u, k * h, h, m)
    V = (0.5 * PEN ** 2 + 1e-3 * P0.burr_thickness) * speed * n * h
    assert state[0] == pytest.approx(V, rel=1e-9)
    assert o["removed_volume"] == state[0]


def test_removed_volume_across_all_sections_equals_the_integral():
    """Dyadic section ends, start, speed and step: every step of the tool lies in one
    section, so the held-input integral must equal the analytic one."""
    p = ProcessParams(burr_start=-0.125, section_end_1=-0.0625, section_end_2=0.0,
                         section_end_3=0.03125, section_end_4=0.125)
    m = pm.setup(p)
    h, speed, d = 2.0 ** -8, 2.0 ** -4, 2.0 ** -13     # s, m/s, m (chamfer 0.12 mm)
    a, b = -0.125, 0.125 + 0.0625                       # run past the end of the burr
    n = int(round((b - a) / (speed * h)))
    state = pm.initial_state()
    for k in range(n):
        x2 = a + k * (speed * h)
        state, _ = pm.step(state, [P0.L + d, x2, 0.0, speed], k * h, h, m)
    w = p.burr_thickness
    burr = w * (0.0625 * 0.5e-3 + 0.0625 * 1e-3 + 0.03125 * 2e-3 + 0.09375 * 0.8e-3)
    V = 0.5 * d * d * (b - a) + burr
    assert state[0] == pytest.approx(V, rel=1e-12)


# ------------------------------------------------------------------ burr table (CSV)

def test_burr_table_csv(tmp_path):
    f = tmp_path / "burr.csv"
    f.write_text("# measured burr\nr_t,h\n-0.1,0.001\n0.0,0.002\n0.1,0.0\n")
    m = pm.setup(ProcessParams(burr_table=str(f)))
    assert pm.burr_height(m, -0.05) == pytest.approx(0.0015)
    assert pm.burr_height(m, 0.05) == pytest.approx(0.001)
    assert pm.burr_height(m, -0.2) == 0.0 and pm.burr_height(m, 0.1) == 0.0
    o = out(m, tool(m, PEN, -0.05, 0.0, 0.01))
    assert o["b1"] == pytest.approx(P0.k_b * 0.0015 * P0.burr_thickness)


@pytest.mark.parametrize("text", ["r_t,h\n0.0,0.001\n", "0,1\n0,2\n", "0,1\n1,-1\n",
                                  "0,1,2\n1,2,3\n", "0,1\nx,y\n"])
def test_bad_burr_table_names_the_parameter(tmp_path, text):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(ValueError, match="burr_table"):
        pm.setup(ProcessParams(burr_table=str(f)))
    with pytest.raises(ValueError, match="burr_table"):
        pm.setup(ProcessParams(burr_table=str(tmp_path / "missing.csv")))


# ------------------------------------------------------------------ validation

@pytest.mark.parametrize("change, name", [
    (dict(k_e=-1.0), "k_e"), (dict(k_e=0.0), "k_e"), (dict(c_e=-1.0), "c_e"),
    (dict(k_b=-1.0), "k_b"), (dict(burr_thickness=-1e-5), "burr_thickness"),
    (dict(b2=-1.0), "b2"), (dict(b3=-0.1), "b3"), (dict(v_reg=0.0), "v_reg"),
    (dict(R=0.0), "R"), (dict(edge_kind=3), "edge_kind"), (dict(edge_kind=0.5), "edge_kind"),
    (dict(edge_kind=2), "edge"), (dict(edge_kind=2, edge="right; line 0 0 0 0"), "edge"),
    (dict(n_sections=0), "n_sections"), (dict(n_sections=5), "n_sections"),
    (dict(n_sections=2.5), "n_sections"),
    (dict(section_end_2=-0.04), "section_end_2"), (dict(section_end_3=-0.01), "section_end_3"),
    (dict(section_end_1=-0.2), "section_end_1"),
    (dict(burr_height_3=-1e-3), "burr_height_3"), (dict(L=float("nan")), "L"),
])
def test_bad_parameters_raise_naming_the_parameter(change, name):
    with pytest.raises(ValueError, match=rf"\b{name}\b"):
        pm.setup(dataclasses.replace(P0, **change))


def test_unused_sections_are_not_checked():
    m = pm.setup(ProcessParams(n_sections=2, section_end_3=-1.0, section_end_4=-2.0))
    assert m.bounds == (-0.1, -0.04, 0.0)
    assert pm.burr_height(m, 0.01) == 0.0


def test_every_parameter_is_documented_and_the_readme_table_is_current():
    from pathlib import Path
    for f in fields(ProcessParams):
        assert f.metadata["doc"] and f.metadata["unit"] and f.metadata["source"], f.name
    readme = (Path(pm.__file__).parent / "readme.md").read_text()
    assert table(ProcessParams) in readme
    for name, unit, doc in pm.OUTPUTS + pm.INPUTS:
        assert f"`{name}`" in readme, name
