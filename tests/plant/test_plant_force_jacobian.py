"""The plant's force_jacobian: F_tip linear in the tool's state over a step,
F = F_tip + dF_dx (x_tip - x_tip,0) + dF_dv (v_tip - v_tip,0) about the step's start. A
linear spring-damper at the tool is integrated as the monolithic model integrates it; zero
Jacobians give the held force bit for bit; force_jacobian = 0 ignores the inputs."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fmus.plant import model
from fmus.plant.params import PlantFmuParams
from fmus.plant.slave import Plant

T = 1.0 / 300.0
ARM = model.build(model.LAB_ARM)
#: a stiff contact in x1 with its damper and a cutting damper along x2, the paper's scale
A = (-2.0e4, 0.0, 0.0, 0.0)
B = (-200.0, 0.0, 0.0, -40.0)


def _state(rng) -> list:
    x = model.initial_state(ARM)
    x[:6] += rng.normal(0.0, [0.02, 0.02, 1e-3, 1e-4, 1e-3, 1e-4])
    x[6:] = rng.normal(0.0, [0.05, 0.05, 1e-2, 1e-3, 1e-2, 1e-3])
    return x.tolist()


def test_a_linear_tip_force_is_integrated_as_the_monolithic_model():
    """From random states, one step of T with the force linear in the tool's state
    converges to solve_ivp (rtol 1e-12) of the arm with that force as a spring-damper on
    the tip: RK4 at fourth order, within 1e-9 of the state at 160 substeps, DOP853 at 8;
    holding F_tip instead misses by far more (the contact's stiffness acts within the
    step)."""
    rng = np.random.default_rng(5)
    tau, F0 = [0.3, -0.1], np.array([-2.0, -0.45])
    for _ in range(3):
        x0 = _state(rng)
        lin = model.linear_force_of(ARM, x0, A, B)
        tip0 = np.array(lin.tip0)
        Am, Bm = np.reshape(A, (2, 2)), np.reshape(B, (2, 2))

        def rhs(t, x):
            q, dq = x[:ARM.nq], x[ARM.nq:]
            F = F0 + Am @ (model.tip_position(ARM, q) - tip0[:2]) \
                + Bm @ (model.tip_velocity(ARM, q, dq) - tip0[2:])
            return np.concatenate([dq, model.forward_dynamics(ARM, q, dq, tau, F)])
        ref = solve_ivp(rhs, (0.0, T), x0, method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1]
        scale = np.max(np.abs(ref))
        err = {n: np.max(np.abs(model.step(ARM, x0, tau, F0, T, n, "rk4", lin=lin) - ref))
               for n in (20, 40, 160)}
        assert err[20] / err[40] > 12.0                 # RK4's fourth order, to this solution
        assert err[160] < 1e-9 * scale
        x = model.step(ARM, x0, tau, F0, T, 8, "dop853", lin=lin)
        assert np.max(np.abs(x - ref)) < 1e-9 * scale
        held = model.step(ARM, x0, tau, F0, T, 20, "rk4")
        assert np.max(np.abs(held - ref)) > 1e-5 * scale


@pytest.mark.parametrize("method", ["rk4", "dop853"])
def test_zero_jacobians_give_the_held_force_bit_for_bit(method):
    """dF_dx = dF_dv = 0: the stage force is F_tip itself, the step that of the held force
    exactly (the linear form's arithmetic is the held form's plus zeros)."""
    rng = np.random.default_rng(6)
    x0 = _state(rng)
    lin = model.linear_force_of(ARM, x0, (0.0,) * 4, (0.0,) * 4)
    for F in ([-2.0, -0.45], [0.7, 1.3]):
        a = model.step_list(ARM, x0, [0.3, -0.1], F, T, 2, method, lin=lin)
        b = model.step_list(ARM, x0, [0.3, -0.1], F, T, 2, method)
        assert a == b


def _slave(**params):
    s = Plant(instance_name="p")
    s.setup_experiment(0.0, None, None)
    s.enter_initialization_mode()
    for k, v in params.items():
        s._set_param(k, v)
    s.exit_initialization_mode()
    return s


def test_the_slave_uses_the_jacobian_inputs_only_when_switched_on():
    """The FMU's step with force_jacobian = 1 is model.step_list with linear_force_of its
    state and the inputs dF_dx, dF_dv; with 0 the inputs change nothing."""
    for fj in (0, 1):
        s, ref = _slave(force_jacobian=fj, h_max=T / 2), _slave(h_max=T / 2)
        u = [0.3, -0.1, -2.0, -0.45]
        s.uv[:] = u + list(A) + list(B)
        ref.uv[:] = u + [0.0] * 8
        x0 = list(s.x)
        assert s.do_step(0.0, T) and ref.do_step(0.0, T)
        if fj:
            lin = model.linear_force_of(s.arm, x0, A, B)
            assert s.x == model.step_list(s.arm, x0, u[:2], u[2:], T, 2, "rk4", lin=lin)
            assert s.x != ref.x
        else:
            assert s.x == ref.x


def test_force_jacobian_must_be_0_or_1():
    with pytest.raises(ValueError, match="parameter force_jacobian = 0.5 must be 0 or 1"):
        model.build(dataclasses.replace(PlantFmuParams(), force_jacobian=0.5))
