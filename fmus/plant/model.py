"""The plant's public face: the planar flexible arm of Lin & Fu eq. 6-12 in the closed-form
assumed-mode model of De Luca & Siciliano (IEEE T-SMC 21(4), 1991), x = [q; q'].

What the Plant FMU calls (``step_list``, ``tip_state``, ``state_signals``, ``OUTPUTS``) with
their numpy forms (``step``, ``outputs``, ``rhs``, ``initial_state``), and the rest of the
plant under one name (``__all__``). Readme, "Files" and "Which function implements what".
"""
from __future__ import annotations

import numpy as np

from . import drives as drive_limits, integrators, reference, scalar, statics
from .integrators import LinearForce
from .arm import Arm, build, build_chain
from .dynamics import (as_floats, bias, forward_dynamics, generalized_tip_force,
                       kinetic_energy, mass_matrix, mass_matrix_and_bias22, potential_energy,
                       root_strain, tip_jacobian, tip_jacobian_dot, tip_position,
                       tip_velocity, total_energy)
from .gauges import (GAUGE_FIELDS, GAUGE_LINK, gauge_constants, gauge_positions,
                     gauge_strain, gauge_strain_floats, validate_gauges)
from .modes import Modes, clamped_mass_modes, clamped_mass_roots, frequency_function
from .params import (G_ACC, LAB_ARM, REFERENCE_DE_LUCA, REFERENCE_SOURCE, PlantFmuParams,
                     PlantParams, validate)
from .reference import (coriolis_matrix, damping, deflection, gravity_vector,
                        mode_frequencies, mode_shape, stiffness)

__all__ = [
    # parameters (params.py)
    "PlantParams", "PlantFmuParams", "LAB_ARM", "REFERENCE_DE_LUCA", "REFERENCE_SOURCE",
    "G_ACC", "validate",
    # the arm and its modes (arm.py, modes.py)
    "Arm", "build", "build_chain", "Modes", "clamped_mass_modes", "clamped_mass_roots",
    "frequency_function", "mode_frequencies", "mode_shape", "deflection",
    # equations of motion and kinematics, eq. 6-10 (dynamics.py, reference.py)
    "mass_matrix", "bias", "mass_matrix_and_bias22", "coriolis_matrix", "gravity_vector",
    "stiffness", "damping", "forward_dynamics", "tip_position", "tip_velocity",
    "tip_jacobian", "tip_jacobian_dot", "generalized_tip_force", "kinetic_energy",
    "potential_energy", "total_energy", "root_strain",
    # integration and the FMU's signals (this module)
    "rhs", "step", "step_list", "outputs", "tip_state", "state_signals", "initial_state",
    "OUTPUTS", "LinearForce", "linear_force_of",
    # the drives' limits (drives.py)
    "Drives", "drives_of", "applied_torque",
    # strain gauges along the links (gauges.py)
    "GAUGE_FIELDS", "GAUGE_LINK", "gauge_positions", "validate_gauges", "gauge_strain",
    "gauge_constants", "gauge_strain_floats",
]

Drives = drive_limits.Drives
drives_of = drive_limits.of

#: the plant FMU's outputs (two links, two modes each), in the order it declares them:
#: (name, size or None, unit, meaning)
OUTPUTS = (
    ("q_r", 2, "rad", "joint angles theta_1, theta_2 (theta_2 relative to link 1's tip frame)"),
    ("dq_r", 2, "rad/s", "joint rates"),
    ("q_f", 4, "1", "modal coordinates (link 1 mode 1, link 1 mode 2, link 2 mode 1, link 2 "
                    "mode 2), in m.kg^(1/2): the modes have unit generalized mass (FMI units "
                    "cannot express the half power)"),
    ("dq_f", 4, "1", "modal coordinate rates, in m.kg^(1/2)/s"),
    ("x_tip", 2, "m", "tool tip position, world frame"),
    ("v_tip", 2, "m/s", "tool tip velocity, world frame"),
    ("strain", 2, "1", "bending strain at the root surface of each link (strain gauges)"),
    ("tip_deflection", 2, "m", "tip position minus the rigid-arm tip position at the same "
                               "joint angles"),
    ("energy", None, "N.m", "kinetic + elastic (+ gravity) energy"),
    ("tau_applied", 2, "N.m", "joint torques the drives apply at the state: the input held over "
                              "the last step, clipped to +-tau_max (saturation = 1), less the "
                              "joint friction at dq_r (friction = 1)"),
    ("eps", 4, "1", "surface bending strain at the strain gauges x_g_1 .. x_g_4 (gauges 1, 2 "
                    "on link 1, 3, 4 on link 2; -thick/2 w''(x_g), +y surface)"),
)



def rhs(t, x, tau, F_tip, arm: Arm, drives: Drives | None = None) -> np.ndarray:
    """State derivative for scipy ``solve_ivp(rhs, ..., args=(tau, F_tip, arm))``.

    ``x = [q; q']``; ``tau`` and ``F_tip`` are arrays or callables of t; ``drives`` (two
    joints) the drives' limits: tau saturated and less the joint friction at x."""
    nq = arm.nq
    if callable(tau):
        tau = tau(t)
    if callable(F_tip):
        F_tip = F_tip(t)
    if drives is not None:
        tau = np.array(applied_torque(drives, tau, x[nq:]))
    return np.concatenate([x[nq:], forward_dynamics(arm, x[:nq], x[nq:], tau, F_tip)])


def applied_torque(drives: Drives | None, tau, dq) -> tuple:
    """tau_applied (two joints): tau clipped to +-tau_max (saturation on), less the joint
    friction at the joint rates dq[0], dq[1] (friction on)."""
    sat = drive_limits.saturate(drives, tau)
    return drive_limits.applied_torque(drives, sat, float(dq[0]), float(dq[1]))


def step(arm: Arm, x, tau, F_tip, h: float, n_sub: int = 1, method: str = "dop853",
         drives: Drives | None = None, lin: LinearForce | None = None) -> np.ndarray:
    """Advance the state x = [q; q'] by h (s) with tau and F_tip held constant.

    ``n_sub`` explicit Runge-Kutta substeps of exactly ``h / n_sub`` each: ``"dop853"``
    (default; Dormand-Prince 8th order on a fixed grid, 12 evaluations per substep) or
    ``"rk4"`` (classical, 4 evaluations). See the readme for the error against
    solve_ivp and the recommended internal step. ``drives`` (two joints; None: ideal):
    tau clipped once for the step, the joint friction at every stage (readme, "Drives").

    ``lin`` (:func:`linear_force_of`): F_tip not held but linear in the tool's state,
    F = F_tip + dF_dx (x_tip - x_tip,0) + dF_dv (v_tip - v_tip,0) at every stage (the
    plant's ``force_jacobian``; readme, "Force Jacobian")."""
    x = np.array(x, dtype=float)
    if drives is not None:
        if arm.N != 2:
            raise ValueError(f"the drives' limits are defined for two joints, not {arm.N}")
        tau = drive_limits.saturate(drives, np.broadcast_to(np.asarray(tau, float), (2,)))
    tau = np.asarray(tau, float)
    F_tip = np.asarray(F_tip, float)
    tab = integrators.tableau(method)
    hs = h / n_sub
    friction = drives is not None and drives.friction
    if (arm.scalar is not None and x.shape == (12,) and tau.shape == (2,)
            and F_tip.shape == (2,)):
        tl = tau.tolist()
        F0, F1 = F_tip.tolist()
        rhs22 = drive_limits.scalar_dynamics(drives) if friction else scalar.dynamics
        if method == "rk4":
            xs = integrators.rk4_scalar(arm.scalar, x.tolist(), tl, F0, F1, hs, n_sub,
                                        tab.b.tolist(), rhs22, lin=lin)
            xs = None if xs is None else np.array(xs)
        else:
            xs = integrators.runge_kutta_scalar(arm.scalar, x, tl, F0, F1, hs, n_sub, tab, rhs22,
                                                lin=lin)
        if xs is not None:
            return xs

    def torque(dq):
        if not friction:
            return tau
        return tau - np.array(drive_limits.friction_torque(drives, dq[0], dq[1]))
    if lin is None:
        return integrators.runge_kutta(
            lambda q, dq: forward_dynamics(arm, q, dq, torque(dq), F_tip), x, arm.nq, hs,
            n_sub, tab)
    A, B = np.reshape(lin.dF_dx, (2, 2)), np.reshape(lin.dF_dv, (2, 2))
    x0, v0 = np.asarray(lin.tip0[:2]), np.asarray(lin.tip0[2:])

    def acceleration(q, dq):
        F = F_tip + A @ (tip_position(arm, q) - x0) + B @ (tip_velocity(arm, q, dq) - v0)
        return forward_dynamics(arm, q, dq, torque(dq), F)
    return integrators.runge_kutta(acceleration, x, arm.nq, hs, n_sub, tab)


def linear_force_of(arm: Arm, x, dF_dx, dF_dv) -> LinearForce:
    """The linear force model of a step from state x: the Jacobians (4 floats each,
    row-major) about the tool's position and velocity at x (:func:`tip_state`)."""
    (px, py), (vx, vy) = tip_state(arm, x)
    return LinearForce(tuple(map(float, dF_dx)), tuple(map(float, dF_dv)),
                       (float(px), float(py), float(vx), float(vy)))


def step_list(arm: Arm, x: list, tau, F_tip, h: float, n_sub: int = 1,
              method: str = "dop853", drives: Drives | None = None,
              lin: LinearForce | None = None) -> list:
    """:func:`step` on a list of floats, giving a list (the plant FMU's state): on the
    two-link, two-mode arm with rk4 the scalar substeps directly, without step's array
    round trips (the same arithmetic, so the same numbers); otherwise step's."""
    if method == "rk4" and arm.scalar is not None and len(x) == 12:
        tl, Fl = as_floats(arm, tau, 2), as_floats(arm, F_tip, 2)
        if tl is not None and Fl is not None:
            if drives is None:
                xs = integrators.rk4_scalar(arm.scalar, x, tl, Fl[0], Fl[1], h / n_sub, n_sub,
                                            lin=lin)
            else:
                xs = integrators.rk4_scalar(
                    arm.scalar, x, drive_limits.saturate(drives, tl), Fl[0], Fl[1], h / n_sub,
                    n_sub, integrators.RK4_WEIGHTS,
                    drive_limits.scalar_dynamics(drives) if drives.friction else scalar.dynamics,
                    lin=lin)
            if xs is not None:
                return xs
    return step(arm, x, tau, F_tip, h, n_sub, method, drives, lin).tolist()


def outputs(arm: Arm, x) -> dict:
    """The FMU's output signals at state x: q_r, dq_r, q_f, dq_f, x_tip, v_tip (world frame),
    strain (root bending strain of each link)."""
    x = np.asarray(x, float)
    nq, N = arm.nq, arm.N
    q, dq = x[:nq], x[nq:]
    xl = as_floats(arm, x, 12)
    if xl is not None:
        px, py, vx, vy = scalar.tip_position_and_velocity(arm.scalar.kinematics, xl[:6], xl[6:])
        return {"q_r": q[:N].copy(), "dq_r": dq[:N].copy(), "q_f": q[N:].copy(),
                "dq_f": dq[N:].copy(), "x_tip": np.array([px, py]),
                "v_tip": np.array([vx, vy]),
                "strain": np.array(scalar.root_strain(arm.scalar.strain, xl))}
    J = reference.tip_jacobian_by_links(arm, q)
    return {"q_r": q[:N].copy(), "dq_r": dq[:N].copy(), "q_f": q[N:].copy(),
            "dq_f": dq[N:].copy(), "x_tip": tip_position(arm, q), "v_tip": J @ dq,
            "strain": root_strain(arm, q)}


def state_signals(arm: Arm, x) -> tuple:
    """Root strains, the rigid-arm tip position at the same joint angles, and the total
    energy at state x, as plain floats: ``(strain, tip_rigid, energy)``, the values of
    ``root_strain(arm, q)``, ``tip_position(arm, [q_r; 0])`` and ``total_energy(arm, x)``
    (the same functions, without their array round trips on the two-link path)."""
    xl = as_floats(arm, x, 12)
    if xl is None:
        x = np.asarray(x, float)
        q_rigid = np.concatenate([x[:arm.N], np.zeros(arm.nq - arm.N)])
        return (tuple(root_strain(arm, x[:arm.nq]).tolist()),
                tuple(tip_position(arm, q_rigid).tolist()), float(total_energy(arm, x)))
    c = arm.scalar
    q, dq = xl[:6], xl[6:]
    return (scalar.root_strain(c.strain, xl),
            scalar.tip_position_and_velocity(c.kinematics, [q[0], q[1], 0.0, 0.0, 0.0, 0.0]),
            scalar.kinetic_energy(c, q, dq) + scalar.potential_energy(c, q))


def tip_state(arm: Arm, x) -> tuple:
    """Tip position and velocity (world frame) at state x: the values of ``outputs``'s
    ``x_tip`` and ``v_tip``, without its other signals."""
    xl = as_floats(arm, x, 12)
    if xl is None:
        out = outputs(arm, x)
        return tuple(out["x_tip"]), tuple(out["v_tip"])
    px, py, vx, vy = scalar.tip_position_and_velocity(arm.scalar.kinematics, xl[:6], xl[6:])
    return (px, py), (vx, vy)


def initial_state(arm: Arm) -> np.ndarray:
    """x0 = [q_r0, q_f0; 0...]: at rest in static equilibrium, q_f0 the links' static sag
    under gravity at q_r0 (:func:`.statics.sag`; undeflected without gravity). Raises
    ``ValueError`` where the arm has no static sag (the links buckle under their weight)."""
    q0 = np.array(arm.q0)
    if arm.g != 0.0:
        q_f0 = statics.sag(arm, q0[:arm.N])
        if q_f0 is None:
            raise ValueError(statics.no_sag_message("the arm", q0[:arm.N]))
        q0[arm.N:] = q_f0
    return np.concatenate([q0, np.zeros(arm.nq)])
