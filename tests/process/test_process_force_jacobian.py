"""The process's force Jacobians dF_dx, dF_dv (model.force_jacobians, the outputs
dF_dx[1..4], dF_dv[1..4]) are the derivatives of F_tip: against central finite differences of
the outputs F_tip[1..2] on both edges, a burr table, with b2 > 0, above and below the sign
regularization; against the closed forms of the straight edge; 0 out of contact."""
from __future__ import annotations

import numpy as np
import pytest

from fmus.process import edge as E
from fmus.process import model as pm
from fmus.process.params import ProcessParams

IJ = pm.OUTPUT_NAMES.index("dF_dx[1]")


def _jacobians(m, u) -> tuple[np.ndarray, np.ndarray]:
    J = pm.outputs_flat([0.0], u, m)[IJ:IJ + 8]
    return np.reshape(J[:4], (2, 2)), np.reshape(J[4:], (2, 2))


def _central(m, u, j, e) -> np.ndarray:
    up, um = list(u), list(u)
    up[j] += e
    um[j] -= e
    Fp, Fm = (np.array(pm.outputs_flat([0.0], w, m)[:2]) for w in (up, um))
    return (Fp - Fm) / (2.0 * e)


@pytest.fixture(params=["straight", "arc", "table"])
def setup(request, tmp_path):
    if request.param == "straight":
        return pm.setup(ProcessParams(b2=3.0))
    if request.param == "arc":
        return pm.setup(ProcessParams(edge_kind=1, b2=3.0))
    f = tmp_path / "burr.csv"
    f.write_text("r_t,h\n-0.1,0.0005\n0.0,0.002\n0.1,0.001\n")
    return pm.setup(ProcessParams(burr_table=str(f), b2=3.0))


def test_the_jacobians_are_the_derivatives_of_F_tip(setup):
    """At 300 random points in contact (0.02-0.2 mm deep, r_t across the profile but away
    from a section's jump by more than the difference step), velocities of 1-30 mm/s, a
    fifth of them inside the sign regularization |dr_t| < v_reg: each column equals the
    central difference of F_tip to 1e-6 of the largest entry of its Jacobian (the
    difference's truncation and rounding: about 1e-8 here)."""
    rng = np.random.default_rng(3)
    bounds = np.array(setup.bounds)
    checked = 0
    while checked < 300:
        r_n = rng.uniform(2e-5, 2e-4)
        r_t = rng.uniform(-0.12, 0.12)
        if not setup.table and np.min(np.abs(bounds - r_t)) < 1e-5:
            continue
        x = E.point(setup.edge, r_n, r_t)
        v = rng.normal(0.0, 0.01, 2)
        if rng.random() < 0.2:
            v *= 0.02                                   # |dr_t| below v_reg = 1 mm/s
        u = [*x, *v]
        if pm.outputs_flat([0.0], u, setup)[2] <= 0.0:  # lambda clamped: checked below
            continue
        if setup.table and np.min(np.abs(bounds - pm.outputs_flat([0.0], u, setup)[5])) < 1e-5:
            continue                                    # a knot: the slope jumps
        if abs(abs(pm.outputs_flat([0.0], u, setup)[7]) - setup.p.v_reg) < 1e-6:
            continue                                    # the kink of sgn_reg
        A, B = _jacobians(setup, u)
        for j in range(4):
            fd = _central(setup, u, j, 1e-9 if j < 2 else 1e-8)
            col = (A if j < 2 else B)[:, j % 2]
            scale = np.max(np.abs(A if j < 2 else B))
            np.testing.assert_allclose(col, fd, rtol=0, atol=1e-6 * scale)
        checked += 1


def test_the_straight_edge_has_the_closed_forms():
    """Straight edge, in contact, pushing in: dF_dx = [-k_e, 0; 0, 0]; beyond v_reg
    dF_dv = [-c_e, 0; -b2 sgn(dr_n) sgn(dr_t), -b1] (the cutting force a damper b1 along
    the edge), below it -(b1 s sgn(dr_t) + f_t / v_reg) along the edge."""
    p = ProcessParams(b2=3.0)
    m = pm.setup(p)
    for r_t, b1 in ((-0.06, 20.0), (-0.02, 40.0), (0.01, 80.0)):
        for v1, v2 in ((0.002, 0.01), (0.002, -0.015), (-0.001, 0.02)):
            u = [p.L + 1e-4, r_t, v1, v2]
            A, B = _jacobians(m, u)
            assert A.tolist() == [[-p.k_e, 0.0], [0.0, 0.0]]
            s = np.sign(v2)
            np.testing.assert_allclose(B, [[-p.c_e, 0.0], [-p.b2 * np.sign(v1) * s, -b1]],
                                       rtol=1e-14, atol=0)
        u = [p.L + 1e-4, 0.01, 0.002, 4e-4]                    # below v_reg
        f_t = 80.0 * 4e-4 + p.b2 * 0.002 + p.b3
        _, B = _jacobians(m, u)
        assert B[1, 1] == pytest.approx(-(80.0 * 0.4 + f_t / p.v_reg), rel=1e-14)


def test_out_of_contact_and_clamped_the_jacobians_hold_no_pull():
    """Out of contact both Jacobians are 0 (F_tip = 0 around the point); where the damper
    would pull (k_e r_n + c_e dr_n < 0, lambda clamped at 0) the normal rows carry nothing
    of k_e or c_e: a plant extrapolating with them never makes the normal force adhesive
    from a point where it is 0."""
    p = ProcessParams()
    m = pm.setup(p)
    A, B = _jacobians(m, [p.L - 1e-5, -0.06, 0.01, 0.01])
    assert not A.any() and not B.any()
    u = [p.L + 1e-5, -0.06, -0.01, 0.01]                        # leaving quickly
    assert pm.outputs_flat([0.0], u, m)[2] == 0.0
    A, B = _jacobians(m, u)
    assert A[0].tolist() == [0.0, 0.0] and B[0].tolist() == [0.0, 0.0]
    assert B[1, 1] == -20.0                                      # the cut goes on
