"""The drives' limits of the plant (fmus/plant/drives.py; readme, "Drives"): torque saturation
and Coulomb + viscous joint friction, against truths: the clip gives exactly the motion of
tau_max, the friction dissipates exactly the energy int (f_c tanh(dq/dq_reg) + f_v dq) dq dt
of a free motion, the switches off (or zero friction) change no bit, bad parameters are
refused by name."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fmus.plant import drives, model
from fmus.plant.params import REFERENCE_DE_LUCA, PlantFmuParams, validate
from fmus.plant.slave import Plant

LAB = PlantFmuParams()
H = 1.0 / 300.0


def _moving_start(arm) -> np.ndarray:
    """Slightly deflected links and joints turning both ways: a free motion with energy in
    every coordinate, mostly in the joints and the low modes."""
    x = model.initial_state(arm)
    x[2:6] = [4e-4, 0.0, 3e-4, 0.0]
    x[6:8] = [0.4, -0.7]
    return x


def _steps(arm, x, tau, n, h, n_sub, method, d):
    for _ in range(n):
        x = model.step_list(arm, x, tau, [0.0, 0.0], h, n_sub, method, d)
    return x


# ------------------------------------------------------------------ the switches

def test_defaults_are_ideal_drives():
    """Both switches off by default: no drives at all (the plant's equations as they are);
    the default limits are n x the cited servo's rated torque and friction."""
    assert drives.of(LAB) is None
    assert (LAB.saturation, LAB.friction) == (0, 0)
    assert LAB.tau_max1 == pytest.approx(128 * 0.34) and LAB.tau_max2 == pytest.approx(34.0)
    assert LAB.f_v1 == pytest.approx(128 ** 2 * LAB.f_v2 / 100 ** 2)
    assert LAB.f_c1 == pytest.approx(1.28 * LAB.f_c2)


@pytest.mark.parametrize("method", ["rk4", "dop853"])
def test_neutral_drives_change_no_bit(method):
    """saturation = 1 with torques inside the limits, and friction = 1 with zero friction,
    give the ideal plant's states bit for bit (the clip and tau - 0.0 are exact)."""
    arm = model.build(LAB)
    x0 = _moving_start(arm).tolist()
    tau = [3.0, -1.5]
    ideal = _steps(arm, x0, tau, 20, H, 2, method, None)
    for rec in (dataclasses.replace(LAB, saturation=1),
                dataclasses.replace(LAB, friction=1, f_c1=0.0, f_c2=0.0, f_v1=0.0, f_v2=0.0),
                dataclasses.replace(LAB, saturation=1, friction=1, f_c1=0.0, f_c2=0.0,
                                    f_v1=0.0, f_v2=0.0)):
        assert _steps(arm, x0, tau, 20, H, 2, method, drives.of(rec)) == ideal


def test_the_switches_off_ignore_the_limits():
    """The Plant FMU with both switches off and other limits steps exactly as the default."""
    runs = []
    for kw in ({}, {"tau_max1": 0.1, "tau_max2": 0.0, "f_c1": 5.0, "f_v2": 3.0, "dq_reg": 0.5}):
        s = Plant(instance_name="p")
        for k, v in kw.items():
            s._set_param(k, v)
        s.enter_initialization_mode()
        s.exit_initialization_mode()
        s.uv[s.in_slice("tau")] = [4.0, -2.0]
        for k in range(30):
            s.do_step(k * H, H)
        runs.append(list(s.x))
    assert runs[0] == runs[1]


# ------------------------------------------------------------------ saturation

@pytest.mark.parametrize("method", ["rk4", "dop853"])
def test_a_torque_above_the_limit_moves_the_arm_as_tau_max(method):
    """A constant torque 10x the limits (either sign) from rest: exactly the motion of
    +-tau_max without saturation; the first acceleration is M(q0)^-1 [tau_max; 0]."""
    rec = dataclasses.replace(LAB, saturation=1, tau_max1=2.0, tau_max2=0.5)
    arm = model.build(rec)
    x0 = model.initial_state(arm).tolist()
    d = drives.of(rec)
    big = [20.0, -5.0]
    clipped = _steps(arm, x0, big, 30, H, 2, method, d)
    assert clipped == _steps(arm, x0, [2.0, -0.5], 30, H, 2, method, None)
    assert clipped != _steps(arm, x0, big, 30, H, 2, method, None)
    a0 = model.rhs(0.0, np.array(x0), np.array(big), np.zeros(2), arm, d)[6:]
    M = model.mass_matrix(arm, arm.q0)
    np.testing.assert_allclose(a0, np.linalg.solve(M, [2.0, -0.5, 0, 0, 0, 0]), rtol=1e-12,
                               atol=1e-12 * np.abs(a0).max())


def test_tau_applied_is_the_clipped_torque_held_over_the_last_step():
    s = Plant(instance_name="p")
    s._set_param("saturation", 1)
    s.enter_initialization_mode()
    s.exit_initialization_mode()
    sl = s.out_slice("tau_applied")
    s.evaluate_lazy("drives")
    assert s.yv[sl] == [0.0, 0.0]                 # before the first step
    s.uv[s.in_slice("tau")] = [100.0, -1.0]
    s.do_step(0.0, H)
    s.evaluate_lazy("drives")
    assert s.yv[sl] == [LAB.tau_max1, -1.0]


# ------------------------------------------------------------------ friction: power balance

def _dissipation_run(rec, t_end):
    """A free motion (no torque, no tip force, no modal damping) with friction: solve_ivp
    on [x; W], W' = the friction's power, rtol 1e-11. Returns (arm, x0, sol)."""
    arm = model.build(rec)
    d = drives.of(rec)
    x0 = _moving_start(arm)

    def f(t, y):
        x = y[:-1]
        return np.append(model.rhs(t, x, np.zeros(2), np.zeros(2), arm, d),
                         drives.friction_power(d, x[6], x[7]))

    sol = solve_ivp(f, (0.0, t_end), np.append(x0, 0.0), method="DOP853", rtol=1e-11,
                    atol=1e-13, dense_output=True)
    return arm, x0, sol


@pytest.mark.parametrize("coulomb", [0.0, 1.0], ids=["viscous", "viscous and Coulomb"])
def test_friction_dissipates_its_power_integral(coulomb):
    """E(0) - E(t) = int (f_c tanh(dq/dq_reg) + f_v dq) . dq dt, the whole energy loss of a
    free motion without modal damping: along solve_ivp (relative 1e-8), and at the end of
    the plant's own fixed-step integrators to their energy error without friction (seen
    from this start without friction: DOP853 8e-10 of E at 1 ms, 1.5e-12 at 0.5 ms; RK4
    3.6e-6 at T/8, its numerical damping of the coupled modes)."""
    rec = dataclasses.replace(LAB, zeta=0.0, friction=1, f_c1=coulomb * LAB.f_c1,
                              f_c2=coulomb * LAB.f_c2, f_v1=0.5, f_v2=0.3, dq_reg=0.05)
    arm, x0, sol = _dissipation_run(rec, 1.0)
    E = np.array([model.total_energy(arm, y[:-1]) for y in sol.y.T])
    W = sol.y[-1]
    assert W[-1] > 0.3 * E[0]                     # the friction takes a good part
    assert np.abs(E[0] - E - W).max() < 1e-8 * E[0]
    d = drives.of(rec)
    for method, h, n_sub, tol in (("dop853", 1e-3, 1, 2e-9), ("dop853", 5e-4, 1, 1e-11),
                                  ("rk4", H, 8, 1e-5)):
        x = x0.tolist()
        for _ in range(round(1.0 / h)):
            x = model.step_list(arm, x, [0.0, 0.0], [0.0, 0.0], h, n_sub, method, d)
        assert abs(E[0] - model.total_energy(arm, x) - W[-1]) < tol * E[0], (method, h)


def test_the_plant_step_with_friction_follows_solve_ivp():
    """The fixed-step DOP853 at 1 ms with the friction in every stage against solve_ivp
    (the regularized Coulomb term is smooth: its slope f_c/dq_reg is resolved)."""
    rec = dataclasses.replace(LAB, friction=1)
    arm, x0, sol = _dissipation_run(rec, 0.5)
    d = drives.of(rec)
    x = x0
    for _ in range(500):
        x = model.step(arm, x, np.zeros(2), np.zeros(2), 1e-3, 1, "dop853", d)
    np.testing.assert_allclose(x, sol.y[:-1, -1], rtol=0, atol=1e-9)


def test_coulomb_friction_stops_a_joint_near_rest():
    """Friction alone brings a turning joint to (near) rest: the regularized Coulomb force
    leaves a creep rate below dq_reg under a torque below f_c. At the elbow angle this was
    measured at (tip at (0.80, 0.00) m): joint 1's inertia, and so how soon it creeps,
    depends on q_r0_2."""
    rec = dataclasses.replace(LAB, friction=1, q_r0_1=-0.8411, q_r0_2=1.6821)
    arm = model.build(rec)
    x = model.initial_state(arm).tolist()
    x[6] = 0.02                                   # rad/s, as the paper scenario's rates
    x = _steps(arm, x, [0.5, 0.0], 300, H, 2, "rk4", drives.of(rec))
    assert abs(x[6]) < rec.dq_reg * math.atanh(0.5 / rec.f_c1) * 1.01


def test_generic_path_with_friction_is_the_scalar_path():
    """An arm without the scalar path (scalar=None) steps the same with friction, to rounding."""
    rec = dataclasses.replace(PlantFmuParams(**dataclasses.asdict(REFERENCE_DE_LUCA)),
                              friction=1, saturation=1, tau_max1=0.2)
    arm = model.build(rec)
    generic = dataclasses.replace(arm, scalar=None)
    x0 = _moving_start(arm)
    d = drives.of(rec)
    a = model.step(arm, x0, [0.5, 0.01], [0.0, 0.0], 1e-3, 2, "dop853", d)
    b = model.step(generic, x0, [0.5, 0.01], [0.0, 0.0], 1e-3, 2, "dop853", d)
    np.testing.assert_allclose(a, b, rtol=1e-11, atol=1e-14)      # cond(M) about 1e4


# ------------------------------------------------------------------ bad parameters

@pytest.mark.parametrize("bad, words", [
    ({"tau_max1": -1.0}, "parameter tau_max1 = -1.0 N.m is out of range: it must be >= 0.0"),
    ({"tau_max2": float("nan")}, "parameter tau_max2 = nan is not a finite number"),
    ({"f_c2": -0.5}, "parameter f_c2 = -0.5 N.m is out of range: it must be >= 0.0"),
    ({"f_v1": -1e-3}, "parameter f_v1 = -0.001 N.m.s/rad is out of range: it must be >= 0.0"),
    ({"dq_reg": 0.0}, "parameter dq_reg = 0.0 rad/s is out of range: it must be > 0.0"),
    ({"saturation": 0.5}, "parameter saturation = 0.5 must be 0 or 1"),
    ({"friction": 2}, "parameter friction = 2 "),
])
def test_bad_drive_parameters_are_refused_by_name(bad, words):
    with pytest.raises(ValueError) as err:
        validate(dataclasses.replace(LAB, **bad))
    assert str(err.value).startswith(words)
