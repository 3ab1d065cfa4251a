"""The composite law under gravity (fmus/controller/readme.md, "Gravity") against truths
nobody here chose: the plant's own gravity generalized force (its reference form, not the
scalar path the controller evaluates), the plant's static equilibrium found by integrating
it, and the arm held at rest by the sampled law on the flexible plant."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fmus.controller import model as ctl
from fmus.controller.law import NoStaticSag
from fmus.plant import model as arm_model
from fmus.plant import reference, statics
from fmus.process import edge as _edge

#: the paper scenario's controller in a vertical plane (scenarios/paper_vertical.toml)
VERTICAL = dict(nom_gravity=1, K_r=20.0, K_p=200.0)
PLANT = dataclasses.replace(arm_model.LAB_ARM, gravity=1)


@pytest.fixture(scope="module")
def d():
    return ctl.design(ctl.ControllerParams(**VERTICAL))


@pytest.fixture(scope="module")
def plant():
    return arm_model.build(PLANT)


def _poses(d, n=7):
    return ctl.workspace_configurations(d.p, n=n)


def _at_rest_inputs(q_r, q_sag, r_t, lam=0.0):
    return {"q_r": q_r, "dq_r": np.zeros(2), "q_f": q_sag, "dq_f": np.zeros(4),
            "lambda": lam, "f_t": 0.0, "r_td": r_t, "dr_td": 0.0, "ddr_td": 0.0}


def test_sag_is_the_fixed_point_and_both_forms_agree(plant):
    """K q_f + G_f(q_r, q_f) = 0 at the sag (the plant's reference G), the scalar form equal
    to the readable one, zero without gravity."""
    Kf = np.asarray(plant.K)[2:, 2:]
    for q_r in ([-0.873, 1.558], [-0.6, 1.3], [0.2, 0.9]):
        s = statics.static_sag(plant, q_r)
        G = reference.gravity_vector(plant, np.r_[q_r, s])
        assert np.max(np.abs(Kf @ s + G[2:])) <= 1e-11 * np.max(np.abs(G[2:]))
        np.testing.assert_allclose(statics.sag(plant, q_r), s, rtol=1e-12, atol=1e-18)
        assert np.max(np.abs(s)) > 1e-4                    # the sag is there (mm at the tip)
    flat = arm_model.build(arm_model.LAB_ARM)
    assert np.all(statics.sag(flat, [-0.873, 1.558]) == 0.0)


def test_gravity_term_is_the_plants_generalized_force(d, plant):
    """The law's torque at rest without contact (lambda_d = 0) is the gravity term alone,
    and equals the plant's gravity generalized force G_r(q) at the measured q (its
    reference form) to 1e-12: at the sag, the steady-state holding torque, where the fast
    law sees no deviation; at other deflections too; with the rigid kinematics G_r at the
    sag."""
    dz = ctl.design(dataclasses.replace(d.p, lambda_d=0.0))
    dr = ctl.design(dataclasses.replace(d.p, lambda_d=0.0, deflected_kinematics=0))
    rng = np.random.default_rng(7)
    for q_r in _poses(d):
        s = statics.static_sag(plant, q_r)
        r_t = float(ctl.curved_kinematics(dz, np.r_[q_r, s], np.zeros(6))["r"][1])
        G = reference.gravity_vector(plant, np.r_[q_r, s])[:2]
        q_f = s + 1e-3 * rng.normal(size=4)
        G_off = reference.gravity_vector(plant, np.r_[q_r, q_f])[:2]
        r_t_off = float(ctl.curved_kinematics(dz, np.r_[q_r, q_f], np.zeros(6))["r"][1])
        for step in (ctl.step_reference, ctl.step):
            _, y = step(ctl.initial_state(dz), _at_rest_inputs(q_r, s, r_t), dz)
            np.testing.assert_allclose(y["tau"], G, rtol=1e-12, atol=0)
            assert y["eta_norm"] <= 1e-6        # q_f is its quasi-static value: no fast torque
            _, y = step(ctl.initial_state(dz), _at_rest_inputs(q_r, q_f, r_t_off), dz)
            np.testing.assert_allclose(y["tau_bar"], G_off, rtol=1e-12, atol=0)
            r_t0 = float(ctl.curved_kinematics(dr, np.r_[q_r, 0, 0, 0, 0], np.zeros(6))["r"][1])
            _, y = step(ctl.initial_state(dr), _at_rest_inputs(q_r, q_f, r_t0), dr)
            np.testing.assert_allclose(y["tau_bar"], G, rtol=1e-12, atol=0)
        assert np.max(np.abs(G_off - G)) > 1e-4 * np.max(np.abs(G))   # the cases differ


def test_sag_is_the_plants_static_equilibrium(plant):
    """The plant held by the holding torque G_r and a joint PD about q_r, started
    undeflected, settles to the sag the controller computes (modal damping raised so it
    settles in seconds; the sag does not depend on it), to the integrator's tolerance."""
    arm = arm_model.build(dataclasses.replace(PLANT, zeta=0.3))
    q_r = np.array([-0.873, 1.558])
    s = statics.sag(arm, q_r)
    tau0 = statics.holding_torque(arm, np.r_[q_r, s])
    kp, kd = 400.0, 40.0

    def f(t, x):
        q, dq = x[:6], x[6:]
        tau = tau0 - kp * (q[:2] - q_r) - kd * dq[:2]
        return np.r_[dq, arm_model.forward_dynamics(arm, q, dq, tau)]

    sol = solve_ivp(f, (0.0, 3.0), np.r_[q_r, np.zeros(10)], method="DOP853", rtol=1e-11,
                    atol=1e-13)
    q_end = sol.y[:6, -1]
    np.testing.assert_allclose(q_end[2:], s, rtol=1e-10, atol=0)   # measured 5e-13
    np.testing.assert_allclose(q_end[:2], q_r, rtol=0, atol=1e-11)
    assert np.max(np.abs(s)) > 1e-3            # a real sag, 13 mm.kg^1/2 on link 1


def test_plant_starts_at_rest_in_its_static_equilibrium(plant):
    """The plant's initial state under gravity: q'' = 0 with the holding torque (the
    plant's reference forward dynamics), the same state without gravity undeflected."""
    arm = arm_model.build(dataclasses.replace(PLANT, q_r0_1=-0.873, q_r0_2=1.558))
    x0 = arm_model.initial_state(arm)
    q = x0[:6]
    acc = reference.forward_dynamics(arm, q, np.zeros(6), statics.holding_torque(arm, q))
    assert np.max(np.abs(acc)) <= 1e-9
    assert np.max(np.abs(q[2:])) > 1e-3
    flat = arm_model.build(dataclasses.replace(arm_model.LAB_ARM, q_r0_1=-0.873, q_r0_2=1.558))
    assert np.all(arm_model.initial_state(flat)[2:] == 0.0)


def test_rest_pose_puts_the_sagged_tool_on_the_point(plant):
    edge = _edge.Edge(kind=0, L=0.85, c1=1.05, c2=0.0, R=0.2)
    x = _edge.point(edge, 0.0, -0.08)
    q_r = statics.rest_pose(plant, x, lambda p: ctl.inverse_kinematics(0.6, 0.6, p, 1))
    tip = reference.tip_position(plant, np.r_[q_r, statics.sag(plant, q_r)])
    np.testing.assert_allclose(tip, x, rtol=0, atol=1e-12)


def test_the_arm_is_held_at_rest_by_the_sampled_law(d, plant):
    """The composite law (sampled at T, torque held) on the flexible plant under gravity,
    no contact, lambda_d = 0, the desired tool position held: the arm stays at rest and the
    torque is the plant's gravity generalized force. The default gains with the normal
    damping K_dn: in free space the hybrid law has no normal position feedback (the normal
    direction is a free mass), and the paper scenario's K_p = 200 is for the arm in contact
    (free, it is unstable with or without gravity)."""
    dz = ctl.design(ctl.ControllerParams(nom_gravity=1, lambda_d=0.0, K_dn=40.0))
    q_r = _poses(d, 3)[1]
    s = statics.sag(plant, q_r)
    x = np.r_[q_r, s, np.zeros(6)].tolist()
    r_t = float(ctl.curved_kinematics(dz, np.r_[q_r, s], np.zeros(6))["r"][1])
    xc = ctl.initial_state(dz)
    for _ in range(300):                                     # 1 s
        u = _at_rest_inputs(np.array(x[:2]), np.array(x[2:6]), r_t)
        u["dq_r"], u["dq_f"] = np.array(x[6:8]), np.array(x[8:12])
        xc, y = ctl.step(xc, u, dz)
        x = arm_model.step_list(plant, x, y["tau"].tolist(), [0.0, 0.0], dz.p.T, 4, "rk4")
    np.testing.assert_allclose(x[:6], np.r_[q_r, s], rtol=0, atol=1e-9)
    G = reference.gravity_vector(plant, np.array(x[:6]))[:2]
    np.testing.assert_allclose(y["tau"], G, rtol=1e-9)


def test_gravity_moments_are_held_not_adapted(d):
    """With gravity the estimates of p5, p6 keep their nominal value (the gravity term is
    known); the inertial ones adapt."""
    rng = np.random.default_rng(5)
    q_r = _poses(d)[2]
    u = {"q_r": q_r, "dq_r": rng.normal(size=2), "q_f": 1e-3 * rng.normal(size=4),
         "dq_f": 1e-2 * rng.normal(size=4), "lambda": 1.0, "f_t": 0.3, "r_td": 0.0,
         "dr_td": 0.01, "ddr_td": 0.5}
    x0 = ctl.initial_state(d)
    for step in (ctl.step_reference, ctl.step):
        x1, _ = step(x0, u, d)
        for part in ("theta_hat1", "theta_hat2"):
            sl = ctl.STATE_LAYOUT[part]
            assert np.all(x1[sl][4:] == x0[sl][4:])
            assert np.any(x1[sl][:4] != x0[sl][:4])


BUCKLING = dict(nom_gravity=1, nom_EI1=287.08333333333337 / 100, nom_EI2=117.58933333333334 / 100)


def test_an_arm_without_static_sag_is_refused_by_the_design():
    with pytest.raises(ValueError, match="no static sag under gravity at q_r = .* buckle"):
        ctl.design(ctl.ControllerParams(**BUCKLING))
    ctl.design(ctl.ControllerParams(**{**BUCKLING, "nom_gravity": 0}))    # fine without


def test_no_static_sag_at_run_time_is_an_error_naming_it(d):
    """Outside the design's check (a nominal arm swapped in) the law raises NoStaticSag."""
    soft = arm_model.build(dataclasses.replace(PLANT, EI1=PLANT.EI1 / 100, EI2=PLANT.EI2 / 100))
    fc = d.scalar._replace(arm=soft, Kf=tuple(map(tuple, np.asarray(soft.K)[2:, 2:].tolist())))
    ds = dataclasses.replace(d, scalar=fc)
    q_r = _poses(d)[0]
    with pytest.raises(NoStaticSag, match="no static sag"):
        ctl.step_flat(ctl.initial_state(d), _at_rest_inputs(q_r, np.zeros(4), 0.0), ds)
