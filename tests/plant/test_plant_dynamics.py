"""Structure of the equations of motion: M, C, G, K, D, tip kinematics, energy.

Derivatives are taken here by 4th-order central differences (an independent route to the
same quantities), never from the model's own closed forms.
"""
import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fmus.plant import model, reference

REF = model.REFERENCE_DE_LUCA
LAB = model.LAB_ARM
ARMS = {
    "reference": model.build(REF),
    "lab_gravity": model.build(dataclasses.replace(LAB, gravity=1)),
    "three_link_3modes": model.build_chain([0.4, 0.5, 0.3], [0.3, 0.2, 0.25], [2.0, 1.5, 1.0],
                                           [0.0, 0.8, 0.5], [0.1, 0.05, 0.02], 0.2, 0.001,
                                           J_m=[0.1, 0.0, 0.05], zeta=0.03, gravity=True,
                                           n_modes=3),
}


def d4(f, x, v, h):
    """d/ds f(x + s v) at s = 0, 4th-order central difference."""
    return (-f(x + 2 * h * v) + 8 * f(x + h * v) - 8 * f(x - h * v) + f(x - 2 * h * v)) / (12 * h)


def states(arm, n, seed):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        q = np.concatenate([rng.uniform(-np.pi, np.pi, arm.N), 0.05 * rng.normal(size=arm.nq - arm.N)])
        dq = np.concatenate([rng.normal(size=arm.N), 0.5 * rng.normal(size=arm.nq - arm.N)])
        yield q, dq


@pytest.mark.parametrize("name", ARMS)
def test_mass_matrix_spd_and_skew_symmetry(name):
    arm = ARMS[name]
    for q, dq in states(arm, 100, 1):
        M = model.mass_matrix(arm, q)
        assert np.array_equal(M, M.T) or np.abs(M - M.T).max() < 1e-15 * np.abs(M).max()
        assert np.linalg.eigvalsh(M).min() > 0
        Md = d4(lambda z: model.mass_matrix(arm, z), q, dq, 1e-3)
        S = Md - 2 * model.coriolis_matrix(arm, q, dq)
        scale = np.abs(Md).max() + np.abs(M).max()
        assert np.abs(S + S.T).max() < 1e-9 * scale


@pytest.mark.parametrize("name", ARMS)
def test_bias_equals_lagrangian_terms(name):
    """C q' = Mdot q' - dT/dq and G = dV_g/dq, from finite differences of the energies."""
    arm = ARMS[name]
    for q, dq in states(arm, 30, 2):
        Md = d4(lambda z: model.mass_matrix(arm, z), q, dq, 1e-3)
        eye = np.eye(arm.nq)
        dTdq = np.array([d4(lambda z: model.kinetic_energy(arm, z, dq), q, eye[k], 1e-3)
                         for k in range(arm.nq)])
        dVdq = np.array([d4(lambda z: model.potential_energy(arm, z), q, eye[k], 1e-3)
                         for k in range(arm.nq)])
        lag = Md @ dq - dTdq
        Cdq = model.coriolis_matrix(arm, q, dq) @ dq
        scale = np.abs(Md @ dq).max() + np.abs(dTdq).max()
        assert np.abs(Cdq - lag).max() < 1e-8 * scale
        G = model.gravity_vector(arm, q)
        np.testing.assert_allclose(G + arm.K @ q, dVdq, atol=1e-8 * (np.abs(dVdq).max() + 1))
        np.testing.assert_allclose(model.bias(arm, q, dq), Cdq + G,
                                   atol=1e-12 * (np.abs(Cdq).max() + np.abs(G).max()))


@pytest.mark.parametrize("name", ARMS)
def test_tip_kinematics(name):
    arm = ARMS[name]
    for q, dq in states(arm, 20, 3):
        J = model.tip_jacobian(arm, q)
        eye = np.eye(arm.nq)
        Jfd = np.column_stack([d4(lambda z: model.tip_position(arm, z), q, eye[k], 1e-3)
                               for k in range(arm.nq)])
        np.testing.assert_allclose(J, Jfd, atol=1e-10)
        Jd = d4(lambda z: model.tip_jacobian(arm, z), q, dq, 1e-3)
        np.testing.assert_allclose(model.tip_jacobian_dot(arm, q, dq), Jd, atol=1e-9)
        np.testing.assert_allclose(model.tip_velocity(arm, q, dq), J @ dq, atol=1e-14)


def test_forward_dynamics_solves_the_equation_of_motion():
    arm = ARMS["three_link_3modes"]
    rng = np.random.default_rng(4)
    for q, dq in states(arm, 20, 5):
        tau = rng.normal(size=arm.N)
        F = rng.normal(size=2)
        ddq = model.forward_dynamics(arm, q, dq, tau, F)
        lhs = (model.mass_matrix(arm, q) @ ddq + model.coriolis_matrix(arm, q, dq) @ dq
               + model.damping(arm) @ dq + model.stiffness(arm) @ q + model.gravity_vector(arm, q))
        rhs = np.concatenate([tau, np.zeros(arm.nq - arm.N)]) + model.tip_jacobian(arm, q).T @ F
        np.testing.assert_allclose(lhs, rhs, atol=1e-11 * np.abs(lhs).max())


def test_instantaneous_power_balance():
    """dE/dt along the dynamics = tau . dq_r + F . v_tip - dq^T D dq (E includes gravity)."""
    arm = ARMS["three_link_3modes"]
    rng = np.random.default_rng(6)
    for q, dq in states(arm, 30, 7):
        tau = rng.normal(size=arm.N)
        F = rng.normal(size=2)
        ddq = model.forward_dynamics(arm, q, dq, tau, F)
        x = np.concatenate([q, dq])
        dEdt = d4(lambda z: np.array(model.total_energy(arm, z)), x, np.concatenate([dq, ddq]), 1e-4)
        P = tau @ dq[:arm.N] + F @ model.tip_velocity(arm, q, dq) - dq @ arm.D @ dq
        assert abs(dEdt - P) < 1e-7 * (abs(P) + abs(dq @ arm.D @ dq) + 1)


def _deflected_start(arm):
    x0 = np.zeros(2 * arm.nq)
    x0[:arm.N] = [0.3, -0.6][:arm.N]
    x0[arm.N:arm.nq] = 0.02 / np.arange(1, arm.nq - arm.N + 1)
    x0[arm.nq] = 0.5
    return x0


def test_energy_conserved_solve_ivp():
    arm = model.build(REF)        # zeta = 0 in the reference set
    x0 = _deflected_start(arm)
    sol = solve_ivp(model.rhs, (0, 5), x0, args=(np.zeros(2), np.zeros(2), arm), method="DOP853",
                    rtol=1e-10, atol=1e-12)
    E = np.array([model.total_energy(arm, x) for x in sol.y.T])
    assert np.abs(E - E[0]).max() < 1e-6 * E[0]


def _pluck_start(arm, F=(-2.0, 1.0)):
    """Released from the static deflection under a tip force F (joints held), with joint
    rates: the way an arm is plucked."""
    N = arm.N
    q_r = arm.q0[:N].copy()
    q_f = np.zeros(arm.nq - N)
    for _ in range(30):
        J = model.tip_jacobian(arm, np.concatenate([q_r, q_f]))
        q_f = np.linalg.solve(arm.K[N:, N:], J[:, N:].T @ np.asarray(F))
    x0 = np.zeros(2 * arm.nq)
    x0[:N], x0[N:arm.nq] = q_r, q_f
    x0[arm.nq:arm.nq + N] = [0.5, -0.3]
    return x0


def _max_energy_error(arm, x, t_end, h, n_sub, every=50):
    E0 = model.total_energy(arm, x)
    err = 0.0
    for n in range(int(round(t_end / h))):
        x = model.step(arm, x, np.zeros(2), np.zeros(2), h, n_sub)
        if n % every == every - 1:
            err = max(err, abs(model.total_energy(arm, x) - E0))
    return err / E0


def test_energy_conserved_fixed_step():
    """LAB_ARM undamped, 5 s from a plucked start, step() at the recommended internal step
    (1 ms, default method)."""
    arm = model.build(dataclasses.replace(LAB, zeta=0.0))
    assert _max_energy_error(arm, _pluck_start(arm), 5.0, 1e-3, 1) < 1e-6


def test_energy_fixed_step_high_modes_excited():
    """A start with much energy in the 150 Hz coupled mode (0.02 m / k in every modal
    coordinate): the internal step must drop to 0.5 ms to keep 1e-6 (here over 1 s)."""
    arm = model.build(dataclasses.replace(LAB, zeta=0.0))
    assert _max_energy_error(arm, _deflected_start(arm), 1.0, 1e-3, 2) < 1e-6


def test_power_balance_over_time():
    """E(t) - E(0) = int (tau . dq_r + F . v_tip - dq^T D dq) dt under smooth inputs."""
    arm = model.build(dataclasses.replace(REF, zeta=0.05, gravity=1))
    nq = arm.nq

    def tau(t):
        return np.array([0.3 * np.sin(3 * t), -0.1 * np.cos(2 * t)])

    def F(t):
        return np.array([0.05 * np.cos(5 * t), 0.02 + 0.03 * np.sin(t)])

    def f(t, y):
        x = y[:-1]
        dx = model.rhs(t, x, tau, F, arm)
        q, dq = x[:nq], x[nq:]
        P = tau(t) @ dq[:arm.N] + F(t) @ model.tip_velocity(arm, q, dq) - dq @ arm.D @ dq
        return np.append(dx, P)

    y0 = np.append(_deflected_start(arm), 0.0)
    sol = solve_ivp(f, (0, 3), y0, method="DOP853", rtol=1e-10, atol=1e-12)
    E = np.array([model.total_energy(arm, y[:-1]) for y in sol.y.T])
    W = sol.y[-1]
    assert np.abs(W).max() > 0.1 * E[0]       # the inputs do matter
    assert np.abs(E - E[0] - W).max() < 1e-7 * (np.abs(W).max() + E[0])


def test_rotor_inertia_adds_to_the_joint_diagonal():
    p = dataclasses.replace(REF, J_m1=0.3, J_m2=0.2)
    a0, a1 = model.build(REF), model.build(p)
    q = np.array([0.3, 1.1, 0.01, -0.002, 0.02, 0.001])
    dM = model.mass_matrix(a1, q) - model.mass_matrix(a0, q)
    np.testing.assert_allclose(dM, np.diag([0.3, 0.2, 0, 0, 0, 0]), atol=1e-15)


@pytest.mark.parametrize("name", ARMS)
def test_link_frame_form_equals_stacked_body_form(name):
    """mass_matrix / bias / forward_dynamics (link-frame form, scalar path) against the stacked
    body-row form M = Jb^T W Jb, C = Jb^T W Jb' used by coriolis_matrix."""
    arm = ARMS[name]
    for q, dq in states(arm, 20, 8):
        _, Jb, Jbd, _, _, _ = reference.body_rows(arm, q, dq)
        M = Jb.T @ arm.W @ Jb
        np.testing.assert_allclose(model.mass_matrix(arm, q), M, atol=1e-13 * np.abs(M).max())
        h = model.coriolis_matrix(arm, q, dq) @ dq + model.gravity_vector(arm, q)
        np.testing.assert_allclose(model.bias(arm, q, dq), h, atol=1e-12 * (np.abs(h).max() + 1))
        # the tip Jacobian by the recursion over the links' tips: the stacked form's tip rows
        J = reference.tip_jacobian(arm, q)
        np.testing.assert_allclose(reference.tip_jacobian_by_links(arm, q), J,
                                   atol=1e-14 * np.abs(J).max())


def _zoh_tau(k):
    t = 0.01 * k
    return np.array([3 * np.sin(2 * np.pi * t), 1.5 * np.cos(3 * t)])


@pytest.mark.parametrize("params", [LAB, REF, dataclasses.replace(LAB, J_m1=0.0, J_m2=0.0)],
                         ids=["lab", "reference", "lab_without_rotors"])
def test_integrator_against_solve_ivp(params):
    """Torques held over 10 ms, a constant tip force, 0.5 s: step() at 1 ms macro steps with
    one internal step (the recommended setting) against solve_ivp(DOP853, rtol 1e-11)
    restarted at every input change."""
    arm = model.build(params)
    F = np.array([-1.0, 0.5])
    x_ref = x = model.initial_state(arm)
    err_q = err_tip = 0.0
    for k in range(50):
        s = solve_ivp(model.rhs, (0, 0.01), x_ref, args=(_zoh_tau(k), F, arm), method="DOP853",
                      rtol=1e-11, atol=1e-13)
        x_ref = s.y[:, -1]
        for _ in range(10):
            x = model.step(arm, x, _zoh_tau(k), F, 1e-3, 1)
        err_q = max(err_q, np.abs(x[:arm.N] - x_ref[:arm.N]).max())
        err_tip = max(err_tip, np.abs(model.tip_position(arm, x[:arm.nq])
                                      - model.tip_position(arm, x_ref[:arm.nq])).max())
    assert np.abs(x_ref[:2] - arm.q0[:2]).max() > 0.1        # it did move
    assert err_q < 1e-8        # rad
    assert err_tip < 1e-8      # m


def test_substeps_are_an_exact_grid():
    arm = model.build(LAB)
    x0 = model.initial_state(arm)
    tau, F = np.array([1.0, -0.5]), np.array([0.3, 0.0])
    x1 = model.step(arm, x0, tau, F, 1e-3, 4)
    x2 = x0
    for _ in range(4):
        x2 = model.step(arm, x2, tau, F, 1e-3 / 4, 1)
    assert np.array_equal(x1, x2)



def test_rk4_local_error_is_fifth_order():
    arm = model.build(REF)
    x0 = _deflected_start(arm)
    tau, F = np.array([0.2, -0.1]), np.array([0.01, 0.0])
    errs = []
    for h in (4e-3, 2e-3):
        exact = model.step(arm, x0, tau, F, h, 8)               # dop853, converged
        errs.append(np.abs(model.step(arm, x0, tau, F, h, 1, method="rk4") - exact).max())
    assert 25 < errs[0] / errs[1] < 40                          # 2^5 = 32


@pytest.mark.parametrize("name,value", [("l1", 0.0), ("l2", -0.5), ("rho1", 0.0), ("rho2", -1.0),
                                        ("EI1", 0.0), ("EI2", -2.0), ("zeta", -0.01),
                                        ("m_p", -0.1), ("J_m2", -1.0), ("gravity", 2),
                                        ("thick1", 0.7), ("EI1", float("nan"))])
def test_bad_parameters_are_rejected_by_name(name, value):
    with pytest.raises(ValueError, match=name):
        model.build(dataclasses.replace(LAB, **{name: value}))


def test_outputs_and_defaults():
    arm = model.build()                       # LAB_ARM
    assert model.PlantParams() == model.LAB_ARM
    y = model.outputs(arm, model.initial_state(arm))
    # the start pose: the tool on the 0.85 m edge at r_t = -0.08 m (fmus/startpose.py)
    np.testing.assert_allclose(y["x_tip"], [0.85, -0.08], rtol=0, atol=1e-15)
    assert set(y) == {"q_r", "dq_r", "q_f", "dq_f", "x_tip", "v_tip", "strain"}
    assert y["q_f"].shape == (4,) and y["strain"].shape == (2,)
    # both edges of the paper's scenarios are reachable with the elbow bent
    assert LAB.l1 + LAB.l2 > 0.96 + 0.1


def test_readme_parameter_table_is_current():
    from pathlib import Path
    from fmus.params import table
    readme = (Path(model.__file__).parent / "readme.md").read_text()
    assert table(model.PlantParams) in readme
    for f in dataclasses.fields(model.PlantParams):
        assert f.metadata["doc"] and f.metadata["unit"] and f.metadata["source"], f.name
