"""Tests of the controller's pure law (fmus/controller/model.py) against truths nobody here
chose: the arm model's own mass, Coriolis and gravity terms, the skew-symmetry of
Mdot - 2C, the exact solution of the controller ODE, eigenvalues and the Lyapunov
equation, and closed-loop convergence on an exactly known rigid plant (Theorems 3.1-3.2).
"""
from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fmus.controller import model as c
from fmus.plant import model as arm_model
from fmus.process import edge as _edge

sys.path.insert(0, str(Path(__file__).parent))
from rigid_plant import RigidConstrainedArm  # noqa: E402

RNG = np.random.default_rng(20260214)

#: the scenarios' workspaces: straight edges x1 = 0.85 m and 0.96 m, and the arc
EDGES = {"straight 0.85": dict(edge_kind=0, L=0.85),
         "straight 0.96": dict(edge_kind=0, L=0.96),
         "arc": dict(edge_kind=1, c1=1.05, c2=0.0, R=0.2)}

PLANTS = {"LAB_ARM": arm_model.LAB_ARM, "REFERENCE_DE_LUCA": arm_model.REFERENCE_DE_LUCA,
          "LAB_ARM with gravity": dataclasses.replace(arm_model.LAB_ARM, gravity=1)}


def nominal_kw(pp):
    return {"nom_" + f.name: getattr(pp, f.name) for f in dataclasses.fields(pp)
            if "nom_" + f.name in {g.name for g in dataclasses.fields(c.ControllerParams)}}


def random_state(d, n_edge_points=True, deflect=1e-3):
    """A random configuration near the edge (r_t in [-0.1, 0.1]), random deflections and
    rates."""
    p = d.p
    rt = RNG.uniform(-0.1, 0.1)
    q_r = c.inverse_kinematics(p.nom_l1, p.nom_l2, _edge.point(d.edge, RNG.uniform(-0.01, 0.01), rt),
                               int(p.elbow)) + RNG.normal(0, 0.02, 2)
    q = np.concatenate([q_r, RNG.normal(0, deflect, 4)])
    dq = np.concatenate([RNG.normal(0, 0.5, 2), RNG.normal(0, 0.05, 4)])
    return q, dq


def model_slow_matrices(d, q, dq):
    """M_bar, C_bar, G_bar of eq. 17-19 computed directly from the plant model's rigid block
    (mass_matrix, coriolis_matrix, gravity_vector at q_f = 0) and the plant's tip Jacobian
    with the edge Jacobian (eq. 8-9) -- not from the controller's linear parameterization."""
    a = d.arm
    q0 = np.concatenate([q[:2], np.zeros(4)])
    dq0 = np.concatenate([dq[:2], np.zeros(4)])
    M = arm_model.mass_matrix(a, q0)[:2, :2]
    C = arm_model.coriolis_matrix(a, q0, dq0)[:2, :2]
    G = arm_model.gravity_vector(a, q0)[:2]
    x = arm_model.tip_position(a, q)
    Jx = arm_model.tip_jacobian(a, q)
    v = Jx @ dq
    E = _edge.jacobian(d.edge, x)
    J = (E @ Jx)[:, :2]
    Jd = (_edge.jacobian_dot(d.edge, x, v) @ Jx + E @ arm_model.tip_jacobian_dot(a, q, dq))[:, :2]
    Ji = np.linalg.inv(J)
    return Ji.T @ M @ Ji, Ji.T @ (C - M @ Ji @ Jd) @ Ji, Ji.T @ G, J, Jd


# ------------------------------------------------------------------ parameter record

def test_record_defaults_are_valid_and_documented():
    p = c.ControllerParams()
    c.validate(p)
    from fmus.params import fields, table
    for f in fields(p):
        assert f.metadata["doc"] and f.metadata["unit"] is not None, f.name
    assert "Gamma1_inv" in table(c.ControllerParams)
    # the nominal copy is the plant record's default (LAB_ARM), field by field
    for f in dataclasses.fields(arm_model.PlantParams):
        if f.name not in c.NOMINAL_SKIP:
            assert getattr(p, "nom_" + f.name) == getattr(arm_model.LAB_ARM, f.name)


@pytest.mark.parametrize("bad", [dict(T=0.0), dict(K_p=-1.0), dict(fast_enabled=2), dict(elbow=0),
                                 dict(nom_l1=-0.1), dict(ws_r_t_lo=0.2)])
def test_invalid_parameters_are_named(bad):
    name = next(iter(bad))
    with pytest.raises(ValueError, match=name):
        c.design(c.ControllerParams(**bad))


# ------------------------------------------------------------------ rigid block, Prop. 3.3

@pytest.mark.parametrize("plant", PLANTS)
def test_rigid_plant_is_the_arm_models_rigid_block(plant):
    """The closed-form test plant equals plant/model.py at q_f = 0."""
    pp = PLANTS[plant]
    arm = arm_model.build(pp)
    tp = RigidConstrainedArm(pp, 0.85)
    for _ in range(20):
        q_r = RNG.uniform(-np.pi, np.pi, 2)
        dq_r = RNG.normal(0, 1, 2)
        q = np.concatenate([q_r, np.zeros(4)])
        dq = np.concatenate([dq_r, np.zeros(4)])
        M = arm_model.mass_matrix(arm, q)
        np.testing.assert_allclose(tp.mass(q_r), M[:2, :2], rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(tp.coriolis_vector(q_r, dq_r),
                                   arm_model.bias(arm, q, dq)[:2] - arm_model.gravity_vector(arm, q)[:2],
                                   rtol=1e-11, atol=1e-13)
        np.testing.assert_allclose(tp.gravity(q_r), arm_model.gravity_vector(arm, q)[:2],
                                   rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(tp.tip(q_r), arm_model.tip_position(arm, q), atol=1e-14)
        np.testing.assert_allclose(tp.jac(q_r), arm_model.tip_jacobian(arm, q)[:, :2], atol=1e-14)
        np.testing.assert_allclose(tp.jac_dot(q_r, dq_r),
                                   arm_model.tip_jacobian_dot(arm, q, dq)[:, :2], atol=1e-13)


@pytest.mark.parametrize("plant", PLANTS)
def test_linear_parameterization_is_the_rigid_block(plant):
    """M_rr, C_rr, G_r from theta (rigid_parameters) equal the arm model at q_f = 0."""
    pp = PLANTS[plant]
    arm = arm_model.build(pp)
    th = c.rigid_parameters(pp)
    for _ in range(20):
        q_r = RNG.uniform(-np.pi, np.pi, 2)
        dq_r = RNG.normal(0, 1, 2)
        q = np.concatenate([q_r, np.zeros(4)])
        dq = np.concatenate([dq_r, np.zeros(4)])
        np.testing.assert_allclose(c.rigid_mass(th, q_r), arm_model.mass_matrix(arm, q)[:2, :2],
                                   rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(c.rigid_coriolis(th, q_r, dq_r),
                                   arm_model.coriolis_matrix(arm, q, dq)[:2, :2],
                                   rtol=1e-11, atol=1e-13)
        np.testing.assert_allclose(c.rigid_gravity(th, q_r, arm.g),
                                   arm_model.gravity_vector(arm, q)[:2], rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("plant", PLANTS)
@pytest.mark.parametrize("edge", EDGES)
def test_regressor_identity(plant, edge):
    """Proposition 3.3: [w1' theta; w2' theta] = M_bar[:, t] u' + C_bar[:, t] u - G_bar
    (eq. 23/24), with M_bar, C_bar, G_bar from the arm model (not from theta)."""
    pp = PLANTS[plant]
    d = c.design(c.ControllerParams(**EDGES[edge], **nominal_kw(pp)))
    th = c.rigid_parameters(pp)
    for _ in range(25):
        q, dq = random_state(d)
        u, du = RNG.normal(0, 0.1), RNG.normal(0, 1.0)
        Mb, Cb, Gb, J, Jd = model_slow_matrices(d, q, dq)
        lhs = Mb[:, 1] * du + Cb[:, 1] * u - Gb
        Jc, Jdc = c.slow_jacobian(d, q, dq)
        W = c.regressors(q[:2], dq[:2], Jc, Jdc, u, du, d.g)
        np.testing.assert_allclose(W @ th, lhs, rtol=1e-10, atol=1e-12 * np.abs(lhs).max())
        # and the controller's own slow matrices agree with the model's
        Mc, Cc, Gc = c.slow_matrices(th, d.g, q[:2], dq[:2], Jc, Jdc)
        np.testing.assert_allclose(Mc, Mb, rtol=1e-11)
        np.testing.assert_allclose(Cc, Cb, rtol=1e-10, atol=1e-12 * np.abs(Cb).max())


# ------------------------------------------------------------------ Prop. 3.1 / 3.2

def _mbar_along(d, th, q, dq, t):
    qt = q + t * dq
    J, _ = c.slow_jacobian(d, qt, dq)
    Mb, _, _ = c.slow_matrices(th, d.g, qt[:2], dq[:2], J, np.zeros((2, 2)))
    return Mb


@pytest.mark.parametrize("edge", EDGES)
def test_prop31_prop32(edge):
    """M_bar (and M22_bar) symmetric positive definite; Mbar_dot - 2 C_bar skew-symmetric,
    hence M22_bar_dot = 2 C22_bar, along random motions (Mbar_dot by a 4th-order central
    difference along q(t) = q + t q')."""
    d = c.design(c.ControllerParams(**EDGES[edge]))
    th = d.theta0
    for _ in range(25):
        q, dq = random_state(d)
        J, Jd = c.slow_jacobian(d, q, dq)
        Mb, Cb, _ = c.slow_matrices(th, d.g, q[:2], dq[:2], J, Jd)
        np.testing.assert_allclose(Mb, Mb.T, rtol=1e-14, atol=1e-14 * np.abs(Mb).max())
        assert np.all(np.linalg.eigvalsh(Mb) > 0) and Mb[1, 1] > 0
        h = 1e-4
        Md = (-_mbar_along(d, th, q, dq, 2 * h) + 8 * _mbar_along(d, th, q, dq, h)
              - 8 * _mbar_along(d, th, q, dq, -h) + _mbar_along(d, th, q, dq, -2 * h)) / (12 * h)
        N = Md - 2 * Cb
        scale = np.abs(Md).max() + 2 * np.abs(Cb).max()
        np.testing.assert_allclose(N + N.T, 0.0, atol=1e-9 * scale)
        assert abs(Md[1, 1] - 2 * Cb[1, 1]) <= 1e-9 * scale


# ------------------------------------------------------------------ fast subsystem

@pytest.mark.parametrize("edge", EDGES)
def test_fast_design_hurwitz_and_theorem33(edge):
    """Eq. 40 Hurwitz at the nominal configuration and across the workspace (r_t in
    [-0.1, 0.1] m on the edge); eq. 41 with Q = I: lambda_min(Q)/(2||P||) > max ||B||;
    the sampled loop (ZOH at T) is stable too."""
    p = c.ControllerParams(**EDGES[edge])
    d = c.design(p)
    Acl = c.closed_loop_matrix(d.A0, d.B0, d.F, d.G)
    assert np.max(np.linalg.eigvals(Acl).real) < 0
    # P of eq. 41 in the design coordinates: a solution, positive definite
    Axi = np.linalg.solve(d.S, Acl @ d.S)
    margin, P = c.lyapunov_margin(Axi)
    np.testing.assert_allclose(Axi.T @ P + P @ Axi, -np.eye(10), atol=1e-9)
    assert np.all(np.linalg.eigvalsh(P) > 0)
    qs = c.workspace_configurations(p, n=41)
    fig = c.theorem33(d, qs)
    assert fig["max_real"] < 0
    assert fig["condition"] and fig["margin"] > fig["alpha"], fig
    assert fig["max_spectral_radius"] < 1.0
    # the design's own calculated figures agree
    assert d.figures["condition"] and d.figures["margin"] == pytest.approx(margin, rel=1e-12)


def test_fast_matrices_are_eq22_of_the_arm_model():
    """eta'' = -K H_ff eta1 + K H_fr tau_f - K H_ff D K^-1 eta2: the fast model is the
    arm model's modal acceleration with the torque increment (finite change of forward
    dynamics at the same state)."""
    d = c.design()
    q_r = d.q_design
    A, B = c.fast_matrices(d.arm, d.Kf, q_r)
    q = np.concatenate([q_r, RNG.normal(0, 1e-3, 4)])
    dq = np.concatenate([np.zeros(2), RNG.normal(0, 1e-2, 4)])
    tau = np.array([0.3, -0.2])
    dtau = np.array([0.05, 0.02])
    a0 = arm_model.forward_dynamics(d.arm, np.concatenate([q_r, np.zeros(4)]),
                                    np.zeros(6), tau)
    a1 = arm_model.forward_dynamics(d.arm, np.concatenate([q_r, np.zeros(4)]),
                                    np.zeros(6), tau + dtau)
    np.testing.assert_allclose(d.Kf @ (a1 - a0)[2:], B[4:] @ dtau, rtol=1e-10)
    # the stiffness and damping parts at rest-torque: q'' linear in (q_f, q_f')
    b0 = arm_model.forward_dynamics(d.arm, np.concatenate([q_r, np.zeros(4)]), np.zeros(6),
                                    np.zeros(2))
    b1 = arm_model.forward_dynamics(d.arm, q, dq, np.zeros(2))
    eta = np.concatenate([d.Kf @ q[2:], d.Kf @ dq[2:]])
    np.testing.assert_allclose(d.Kf @ (b1 - b0)[2:], A[4:] @ eta, rtol=2e-3,
                               atol=2e-3 * np.abs(A[4:] @ eta).max())


def test_zoh_of_eq39_is_exact():
    """(Ad, Bd) is the exact solution of d tau_f/dt = F eta + G tau_f over T with eta held."""
    d = c.design()
    eta = RNG.normal(0, 1, 8)
    tau0 = RNG.normal(0, 0.1, 2)
    sol = solve_ivp(lambda t, x: d.F @ eta + d.G @ x, (0.0, d.p.T), tau0, rtol=1e-12,
                    atol=1e-14, method="DOP853")
    np.testing.assert_allclose(d.Ad @ tau0 + d.Bd @ eta, sol.y[:, -1], rtol=1e-9, atol=1e-12)


def test_quasi_static_z_makes_flexible_acceleration_zero():
    """Eq. 15: with q_f = K^-1 z_bar, q_f' = 0 and tau_bar, the arm model's q_f'' = 0."""
    d = c.design()
    q_r = d.q_design
    dq_r = np.array([0.2, -0.1])
    tau = np.array([0.4, -0.3])
    F = np.array([-1.5, 0.4])
    zb = c.quasi_static_z(d, q_r, dq_r, tau, F)
    # linear in q_f: evaluate forward dynamics at the slow point with stiffness force z_bar
    q = np.concatenate([q_r, np.zeros(4)])
    dq = np.concatenate([dq_r, np.zeros(4)])
    M = arm_model.mass_matrix(d.arm, q)
    rhs = arm_model.generalized_tip_force(d.arm, q, F) - arm_model.bias(d.arm, q, dq)
    rhs[:2] += tau
    rhs[2:] -= zb
    acc = np.linalg.solve(M, rhs)
    np.testing.assert_allclose(acc[2:], 0.0, atol=1e-12 * np.abs(np.linalg.solve(M, rhs + np.r_[0, 0, zb])).max())


# ------------------------------------------------------------------ the sampled law

def _inputs(d, q, dq, lam=1.0, f_t=0.3, r_td=0.0, dr_td=0.01, ddr_td=0.0):
    return {"q_r": q[:2], "dq_r": dq[:2], "q_f": q[2:], "dq_f": dq[2:], "lambda": lam,
            "f_t": f_t, "r_td": r_td, "dr_td": dr_td, "ddr_td": ddr_td}


def test_step_is_pure_and_state_is_complete():
    """Stepping from a saved copy of the state reproduces the run exactly (the FMU's
    get/set state), the counter counts, outputs carry the declared names and sizes."""
    d = c.design()
    x0 = c.initial_state(d)
    seq = [_inputs(d, *random_state(d), lam=RNG.uniform(0, 3)) for _ in range(6)]
    xa = x0.copy()
    for u in seq[:3]:
        xa, _ = c.step(xa, u, d)
    saved = xa.copy()
    outs_a = []
    for u in seq[3:]:
        xa, y = c.step(xa, u, d)
        outs_a.append(y)
    xb = saved.copy()
    for u, ya in zip(seq[3:], outs_a):
        xb, yb = c.step(xb, u, d)
        for k in ya:
            np.testing.assert_array_equal(ya[k], yb[k])
    np.testing.assert_array_equal(xa, xb)
    assert xa[c.STATE_LAYOUT["k"]][0] == 6.0
    assert xa.shape == (c.N_STATE,)
    for name, size, unit, doc in c.OUTPUTS:
        assert np.shape(outs_a[0][name]) == (() if size is None else (size,)), name
    assert set(outs_a[0]) == {o[0] for o in c.OUTPUTS}
    assert {i[0] for i in c.INPUTS} == set(seq[0])


def test_switches():
    """adaptive_enabled = 0 freezes theta_hat (Gamma^-1 = 0); fast_enabled = 0 gives tau_f = 0
    and tau = tau_bar."""
    d_off = c.design(c.ControllerParams(adaptive_enabled=0, fast_enabled=0))
    x = c.initial_state(d_off)
    for _ in range(5):
        x, y = c.step(x, _inputs(d_off, *random_state(d_off), lam=0.2), d_off)
        np.testing.assert_array_equal(y["tau_f"], 0.0)
        np.testing.assert_array_equal(y["tau"], y["tau_bar"])
    np.testing.assert_array_equal(x[c.STATE_LAYOUT["theta_hat1"]], d_off.theta0)
    np.testing.assert_array_equal(x[c.STATE_LAYOUT["theta_hat2"]], d_off.theta0)
    d_on = c.design()
    x = c.initial_state(d_on)
    x, _ = c.step(x, _inputs(d_on, *random_state(d_on), lam=0.2), d_on)
    x, y = c.step(x, _inputs(d_on, *random_state(d_on), lam=0.2), d_on)
    assert np.any(y["tau_f"] != 0.0)
    assert np.any(x[c.STATE_LAYOUT["theta_hat2"]] != d_on.theta0)


def test_adaptation_is_the_exact_zoh_of_eq29_eq36():
    """theta_hat[k+1] from step equals the solution of eq. 29 / eq. 36' with sigma over T
    (w s and w1 e_f held)."""
    p = c.ControllerParams(sigma1=3.0, sigma2=2.0, Gamma1_inv=5.0, Gamma2_inv=70.0)
    d = c.design(p)
    q, dq = random_state(d)
    u = _inputs(d, q, dq, lam=0.7, r_td=0.01, dr_td=0.02, ddr_td=0.3)
    x0 = c.initial_state(d)
    x1, y = c.step(x0, u, d)
    J, Jd = c.slow_jacobian(d, q, dq)
    W = c.regressors(q[:2], dq[:2], J, Jd, p.K_r * y["e_t"] - u["dr_td"],
                     p.K_r * (y["dr_t"] - u["dr_td"]) - u["ddr_td"], d.g)
    for row, g, sig, drive, key in ((1, p.Gamma2_inv, p.sigma2, W[1] * y["s"], "theta_hat2"),
                                    (0, p.Gamma1_inv, p.sigma1, -W[0] * y["e_f"], "theta_hat1")):
        th0 = x0[c.STATE_LAYOUT[key]]
        sol = solve_ivp(lambda t, th: g * (drive - sig * th), (0, p.T), th0, rtol=1e-12,
                        atol=1e-15, method="DOP853")
        np.testing.assert_allclose(x1[c.STATE_LAYOUT[key]], sol.y[:, -1], rtol=1e-10)


# ------------------------------------------------------------------ signs on the rigid plant

def test_force_law_pushes_into_the_workpiece():
    """At rest on the edge, exact theta: the torque of the law holds the tool against the
    rigid edge with lambda = lambda_d and no acceleration (project sign convention:
    r_n into the workpiece, contact force -lambda along r_n)."""
    p = c.ControllerParams(fast_enabled=0, lambda_d=2.0)
    d = c.design(p)
    pp = c.nominal_plant_params(p)
    plant = RigidConstrainedArm(pp, p.L)
    q_r = c.inverse_kinematics(pp.l1, pp.l2, (p.L, 0.02), 1)
    x = np.concatenate([q_r, [0.0, 0.0]])
    inp = {"q_r": q_r, "dq_r": np.zeros(2), "q_f": np.zeros(4), "dq_f": np.zeros(4),
           "lambda": 2.0, "f_t": 0.0, "r_td": 0.02, "dr_td": 0.0, "ddr_td": 0.0}
    _, y = c.step(c.initial_state(d), inp, d)
    ddq, lam, *_ = plant.solve(x, y["tau"])
    assert lam == pytest.approx(2.0, rel=1e-12)
    np.testing.assert_allclose(ddq, 0.0, atol=1e-12)


# ------------------------------------------------------------------ closed loop (Thm 3.1, 3.2)

def _sines(t, parts=((0.03, 0.5), (0.015, 1.3))):
    r = sum(a * math.sin(2 * math.pi * f * t) for a, f in parts)
    dr = sum(a * 2 * math.pi * f * math.cos(2 * math.pi * f * t) for a, f in parts)
    ddr = sum(-a * (2 * math.pi * f) ** 2 * math.sin(2 * math.pi * f * t) for a, f in parts)
    return r, dr, ddr


def closed_loop(p, t_end, theta0, traj=_sines, cutting=None, f_dist=None):
    """The law on the rigid test plant, sampled at T (torque held), force sensor lambda at
    the sample instant. Returns arrays t, e_t, s, e_f, lambda, theta_hat1, theta_hat2."""
    d = c.design(p)
    pp = c.nominal_plant_params(p)
    plant = RigidConstrainedArm(pp, p.L, cutting)
    r0, _, _ = traj(0.0)
    q_r = c.inverse_kinematics(pp.l1, pp.l2, (p.L, r0), int(p.elbow))
    x = np.concatenate([q_r, [0.0, 0.0]])
    st = c.initial_state(d, theta0, theta0)
    tau = np.zeros(2)
    n = int(round(t_end / p.T))
    out = {k: np.zeros(n) for k in ("t", "e_t", "s", "e_f", "lambda")}
    out["th1"] = np.zeros((n, c.N_THETA))
    out["th2"] = np.zeros((n, c.N_THETA))
    for k in range(n):
        t = k * p.T
        fd = f_dist(t) if f_dist else 0.0
        _, lam, f_t, _, _ = plant.solve(x, tau, fd)
        r_td, dr_td, ddr_td = traj(t)
        inp = {"q_r": x[:2], "dq_r": x[2:], "q_f": np.zeros(4), "dq_f": np.zeros(4),
               "lambda": lam, "f_t": f_t, "r_td": r_td, "dr_td": dr_td, "ddr_td": ddr_td}
        out["th1"][k] = st[c.STATE_LAYOUT["theta_hat1"]]
        out["th2"][k] = st[c.STATE_LAYOUT["theta_hat2"]]
        st, y = c.step(st, inp, d)
        tau = y["tau"]
        for key, v in (("t", t), ("e_t", y["e_t"]), ("s", y["s"]), ("e_f", y["e_f"]),
                       ("lambda", lam)):
            out[key][k] = v
        x = plant.step(x, tau, p.T, 1, fd)
    return out, d


def _window_max(run, key, a, b):
    i = (run["t"] >= a) & (run["t"] < b)
    return float(np.abs(run[key][i]).max())


@pytest.fixture(scope="module")
def convergence_runs():
    """Same plant, same persistently exciting trajectory (Remark 1): exact theta (the
    sampling residual of the law at T), theta_hat = theta/2 frozen, theta_hat = theta/2
    adapting (sigma = 0)."""
    base = dict(fast_enabled=0, sigma1=0.0, sigma2=0.0, Gamma1_inv=10.0, Gamma2_inv=300.0)
    p = c.ControllerParams(**base)
    d = c.design(p)
    th = d.theta0
    exact, _ = closed_loop(c.ControllerParams(**base, adaptive_enabled=0), 20.0, th)
    frozen, _ = closed_loop(c.ControllerParams(**base, adaptive_enabled=0), 20.0, 0.5 * th)
    adapt, _ = closed_loop(p, 20.0, 0.5 * th)
    return exact, frozen, adapt


def test_theorem31_tracking_error_converges(convergence_runs):
    """Theorem 3.1: with theta_hat2 adapting from theta/2 the tangential errors s and e_t
    shrink to the level of the exact-parameter law (its residual is the sampling at T),
    far below the frozen-estimate law."""
    exact, frozen, adapt = convergence_runs
    for key in ("s", "e_t"):
        late = _window_max(adapt, key, 15.0, 20.0)
        assert late < 0.05 * _window_max(frozen, key, 15.0, 20.0), key
        assert late < 2.0 * _window_max(exact, key, 15.0, 20.0), key
        assert late < _window_max(adapt, key, 1.0, 5.0), key


def test_theorem32_force_error_converges(convergence_runs):
    """Theorem 3.2 (with the PE trajectory of Remark 1): the force error e_f = lambda_d -
    lambda shrinks to the level of the exact-parameter law, far below the frozen law, and
    the contact force stays compressive."""
    exact, frozen, adapt = convergence_runs
    late = _window_max(adapt, "e_f", 15.0, 20.0)
    assert late < 0.05 * _window_max(frozen, "e_f", 15.0, 20.0)
    assert late < 2.0 * _window_max(exact, "e_f", 15.0, 20.0)
    assert late < 0.5 * _window_max(adapt, "e_f", 1.0, 5.0)
    assert np.all(adapt["lambda"][adapt["t"] > 0.5] > 0.0)


def test_sigma_modification_keeps_theta_hat_bounded():
    """Remark 2/3: with sigma > 0, a cutting force and an unmodeled tangential disturbance
    (no PE), theta_hat stays bounded and settles (its magnitude over the last 10 s exceeds
    the first 10 s by less than 5 % of theta) and the errors stay in a residual set."""
    p = c.ControllerParams(fast_enabled=0, Gamma1_inv=10.0, Gamma2_inv=300.0, sigma1=0.05,
                           sigma2=1e-3)
    d = c.design(p)
    run, _ = closed_loop(p, 20.0, d.theta0, f_dist=lambda t: 0.5 * math.sin(2 * math.pi * 3.0 * t),
                         cutting=lambda v: 20.0 * abs(v) + 0.1)
    for key in ("th1", "th2"):
        th = run[key]
        first = np.abs(th[run["t"] < 10.0]).max(axis=0)
        last = np.abs(th[run["t"] >= 10.0]).max(axis=0)
        assert np.all(np.isfinite(th))
        assert np.all(last <= first * 1.0 + 1e-12 + 0.05 * np.abs(d.theta0)), key
    assert _window_max(run, "e_t", 10.0, 20.0) < 5e-3
    assert _window_max(run, "e_f", 10.0, 20.0) < 0.5 * p.lambda_d


def test_readme_parameter_table_is_current():
    from fmus.params import table
    text = (Path(c.__file__).parent / "readme.md").read_text()
    assert table(c.ControllerParams) in text
    for name in ("eq. 15", "eq. 23-24", "eq. 29", "eq. 33", "eq. 36", "eq. 39", "eq. 41", "eq. 42"):
        assert name in text, name
