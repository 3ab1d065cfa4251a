"""Reference form of the composite adaptive hybrid force/position law (paper section 3,
eq. 8-36, 42), in the matrix form of the paper.

Takes a :class:`constants.Design` and the inputs of ``INPUTS`` (rad, rad/s, m kg^0.5, N, m);
:func:`step_reference` gives the state at sample k + 1 (laid out as ``STATE_LAYOUT``) and
the outputs of sample k (``OUTPUTS``). Also the linear parameterization of Proposition 3.3
(theta = [p1..p6], kg.m2 and kg.m), the curved kinematics and the slow model.
``scalar.py`` computes the same sample in plain floats. Sign convention and theta: readme,
"Sign convention" and "Linear parameterization".
"""
from __future__ import annotations

import math

import numpy as np

from ..process import edge as _edge
from ..plant import model as arm_model
from ..plant import statics
from .constants import Design

N_R = 2          # rigid coordinates (joint angles)
N_F = 4          # modal coordinates (2 links x 2 modes)
N_Q = N_R + N_F
N_THETA = 6      # parameters of the linear parameterization (p1..p6)

THETA_NAMES = ("p1", "p2", "p3", "p4", "p5", "p6")
THETA_UNITS = ("kg.m2", "kg.m2", "kg.m2", "kg.m2", "kg.m", "kg.m")


# --------------------------------------------------------------------------------------
# Rigid part: linear parameterization (Proposition 3.3)
# --------------------------------------------------------------------------------------

def rigid_parameters(pp) -> np.ndarray:
    """theta = [p1..p6] of the rigid block M_rr, C_rr, G_r at q_f = 0 from a plant
    record ``pp`` (module docstring). p5, p6 are the gravity moments (kg.m)."""
    A = (pp.rho1 * pp.l1 ** 3 / 3.0 + pp.J_h1
         + (pp.m_h2 + pp.rho2 * pp.l2 + pp.m_p) * pp.l1 ** 2)
    B = pp.rho2 * pp.l2 ** 3 / 3.0 + pp.J_h2 + pp.m_p * pp.l2 ** 2 + pp.J_p
    p6 = pp.rho2 * pp.l2 ** 2 / 2.0 + pp.m_p * pp.l2
    p3 = pp.l1 * p6
    p5 = pp.rho1 * pp.l1 ** 2 / 2.0 + (pp.m_h2 + pp.rho2 * pp.l2 + pp.m_p) * pp.l1
    return np.array([A + B + pp.J_m1, B, p3, pp.J_m2, p5, p6])


def rigid_mass(theta, q_r) -> np.ndarray:
    """M_rr(q_r) at q_f = 0 (2x2) from theta."""
    p1, p2, p3, p4 = theta[:4]
    c2 = math.cos(q_r[1])
    return np.array([[p1 + 2 * p3 * c2, p2 + p3 * c2], [p2 + p3 * c2, p2 + p4]])


def rigid_coriolis(theta, q_r, dq_r) -> np.ndarray:
    """C_rr(q_r, q_r') at q_f = 0 (Christoffel form, Mdot - 2C skew)."""
    h = theta[2] * math.sin(q_r[1])
    return h * np.array([[-dq_r[1], -(dq_r[0] + dq_r[1])], [dq_r[0], 0.0]])


def rigid_gravity(theta, q_r, g: float) -> np.ndarray:
    """G_r(q_r) at q_f = 0 (gravity g along -x2)."""
    c1, c12 = math.cos(q_r[0]), math.cos(q_r[0] + q_r[1])
    return g * np.array([theta[4] * c1 + theta[5] * c12, theta[5] * c12])


def joint_regressor(q_r, dq_r, v, a, g: float) -> np.ndarray:
    """Y (2 x 6) with ``Y theta = M_rr(q_r) a + C_rr(q_r, q_r') v - G_r(q_r)``."""
    c2, s2 = math.cos(q_r[1]), math.sin(q_r[1])
    c1, c12 = math.cos(q_r[0]), math.cos(q_r[0] + q_r[1])
    d1, d2 = dq_r
    cor1 = s2 * (-d2 * v[0] - (d1 + d2) * v[1])
    cor2 = s2 * d1 * v[0]
    return np.array([
        [a[0], a[1], c2 * (2 * a[0] + a[1]) + cor1, 0.0, -g * c1, -g * c12],
        [0.0, a[0] + a[1], c2 * a[0] + cor2, a[1], 0.0, -g * c12],
    ])


# --------------------------------------------------------------------------------------
# Kinematics in curved coordinates (eq. 8-10) and the slow model (eq. 16-21)
# --------------------------------------------------------------------------------------

def curved_kinematics(d: Design, q, dq) -> dict:
    """Tool tip in curved coordinates with the deflections (eq. 8-9).

    Returns x (world), r, dr, J (2 x 6: [J_rq_r, J_rq_f] = (dr/dx) J_tip) and Jdot."""
    q = np.asarray(q, float)
    dq = np.asarray(dq, float)
    x = arm_model.tip_position(d.arm, q)
    Jx = arm_model.tip_jacobian(d.arm, q)
    Jxd = arm_model.tip_jacobian_dot(d.arm, q, dq)
    v = Jx @ dq
    E = _edge.jacobian(d.edge, x)
    Ed = _edge.jacobian_dot(d.edge, x, v)
    r = np.array(_edge.curved(d.edge, x))
    J = E @ Jx
    return {"x": x, "v": v, "r": r, "dr": J @ dq, "J": J, "Jdot": Ed @ Jx + E @ Jxd}


def slow_jacobian(d: Design, q, dq) -> tuple[np.ndarray, np.ndarray]:
    """J = J_rq_r and its rate at (q, dq) (2x2): the Jacobian of the slow model."""
    k = curved_kinematics(d, q, dq)
    return k["J"][:, :N_R], k["Jdot"][:, :N_R]


def slow_matrices(theta, g: float, q_r, dq_r, J, Jdot) -> tuple:
    """M_bar, C_bar, G_bar of eq. 17-19 from the rigid block (theta) and J = J_rq_r::

        M_bar = J^-T M_rr J^-1,  C_bar = J^-T (C_rr - M_rr J^-1 Jdot) J^-1,  G_bar = J^-T G_r
    """
    Ji = np.linalg.inv(J)
    M = rigid_mass(theta, q_r)
    C = rigid_coriolis(theta, q_r, dq_r)
    Mb = Ji.T @ M @ Ji
    Cb = Ji.T @ (C - M @ Ji @ Jdot) @ Ji
    Gb = Ji.T @ rigid_gravity(theta, q_r, g)
    return Mb, Cb, Gb


def regressors(q_r, dq_r, J, Jdot, u: float, du: float, g: float) -> np.ndarray:
    """W (2 x 6), rows w1', w2' of Proposition 3.3 (eq. 23/24)::

        [w1' theta; w2' theta] = M_bar[:, t] du + C_bar[:, t] u - G_bar
                               = J^-T (M_rr a + C_rr v - G_r),
        v = J^-1 [0; u],  a = J^-1 ([0; du] - Jdot v)
    """
    Ji = np.linalg.inv(J)
    v = Ji @ np.array([0.0, u])
    a = Ji @ (np.array([0.0, du]) - Jdot @ v)
    return Ji.T @ joint_regressor(q_r, dq_r, v, a, g)


class NoStaticSag(ValueError):
    """The links' static sag under gravity does not converge at a configuration."""


def no_sag_message(t1: float, t2: float) -> str:
    """The words of :class:`NoStaticSag` at q_r = [t1, t2] (the C twin's too)."""
    return statics.no_sag_message("the nominal arm", (t1, t2))


def gravity_torque(arm, q) -> np.ndarray:
    """G_r(q): the rigid rows of the nominal arm's gravity generalized force at q, the joint
    torque that holds the arm there at rest."""
    return arm_model.gravity_vector(arm, np.asarray(q, float))[:N_R]


def quasi_static_z(d: Design, q_r, dq_r, tau_bar, F_tip, q_sag=None) -> np.ndarray:
    """z_bar of eq. 15 from the nominal model: K q_f with q_f'' = 0 at the slow point
    q = [q_r; q_sag], dq = [q_r'; 0], torque tau_bar and tip force F_tip (world)::

        q'' = H (Q - [0; z]),  Q = [tau_bar; 0] + J_tip' F_tip - C q' - G
        q_f'' = 0  ->  z_bar = Q_f + H_ff^-1 H_fr Q_r

    ``q_sag``: the links' static sag under gravity (``plant.statics``; zero, the paper's
    slow point, by default). At rest without contact and with the holding torque
    tau_bar = G_r(q) it gives z_bar = -G_f(q) = K q_sag: the sag itself."""
    q = np.concatenate([q_r, np.zeros(N_F) if q_sag is None else q_sag])
    dq = np.concatenate([dq_r, np.zeros(N_F)])
    M = arm_model.mass_matrix(d.arm, q)
    H = np.linalg.inv(M)
    Q = arm_model.generalized_tip_force(d.arm, q, F_tip) - arm_model.bias(d.arm, q, dq)
    Q[:N_R] += tau_bar
    return Q[N_R:] + np.linalg.solve(H[N_R:, N_R:], H[N_R:, :N_R] @ Q[:N_R])


# --------------------------------------------------------------------------------------
# The sampled law
# --------------------------------------------------------------------------------------

#: controller state vector layout (name -> slice); float vector, the FMU saves it whole
STATE_LAYOUT = {
    "k": slice(0, 1),                             # sample counter (float, integral)
    "theta_hat1": slice(1, 1 + N_THETA),          # eq. 36 estimate
    "theta_hat2": slice(1 + N_THETA, 1 + 2 * N_THETA),   # eq. 29 estimate
    "tau_f": slice(1 + 2 * N_THETA, 3 + 2 * N_THETA),    # eq. 39 controller state
    # compute_delay = 1: tau, tau_bar, tau_f computed at the last sample, applied at this one
    "tau_held": slice(3 + 2 * N_THETA, 9 + 2 * N_THETA),
}
N_STATE = 9 + 2 * N_THETA

#: input names, sizes, units and meanings (keys of the ``inputs`` mapping of
#: :func:`step_reference`)
INPUTS = (
    ("q_r", 2, "rad", "joint angles theta_1, theta_2 (encoders)"),
    ("dq_r", 2, "rad/s", "joint rates (encoders)"),
    ("q_f", 4, "1", "modal coordinates (strain gauges; m.kg^1/2, unit-generalized-mass "
                    "modes): link1 mode1, link1 mode2, link2 mode1, link2 mode2"),
    ("dq_f", 4, "1", "modal coordinate rates (m.kg^1/2/s)"),
    ("lambda", None, "N", "contact normal force magnitude (force sensor, >= 0)"),
    ("f_t", None, "N", "tangential cutting force magnitude (force sensor, >= 0)"),
    ("r_td", None, "m", "desired tangential position"),
    ("dr_td", None, "m/s", "desired tangential velocity"),
    ("ddr_td", None, "m/s2", "desired tangential acceleration"),
)

#: inputs of the Controller role that the law does not use: the measured tool tip, for a
#: controller without a model of the arm (the law has the tip from q_r, q_f: eq. 8-10)
TIP_INPUTS = (
    ("x_tip", 2, "m", "measured tool tip position, world frame (the plant's x_tip; not used "
                      "by this law)"),
    ("v_tip", 2, "m/s", "measured tool tip velocity, world frame (the plant's v_tip; not "
                        "used by this law)"),
)

#: output names, sizes, units and meanings (keys of the dict returned by
#: :func:`step_reference`)
OUTPUTS = (
    ("tau", 2, "N.m", "joint torques tau = tau_bar + tau_f (eq. 42)"),
    ("tau_bar", 2, "N.m", "slow torque J_rq_r' [f_mn; f_mt] (eq. 17)"),
    ("tau_f", 2, "N.m", "fast torque, state of eq. 39"),
    ("theta_hat1", N_THETA, "", "force-law estimate (eq. 36), p1..p6"),
    ("theta_hat2", N_THETA, "", "motion-law estimate (eq. 29), p1..p6"),
    ("s", None, "m/s", "sliding variable s = de_t + K_r e_t (eq. 26)"),
    ("e_t", None, "m", "tangential tracking error r_t - r_td (eq. 25)"),
    ("e_f", None, "N", "force error lambda_d - lambda (eq. 34)"),
    ("f_mn", None, "N", "normal generalized force of the slow law (eq. 33')"),
    ("f_mt", None, "N", "tangential generalized force of the slow law (eq. 28)"),
    ("r_n", None, "m", "controller's r_n of the tool (eq. 8, with deflections)"),
    ("r_t", None, "m", "controller's r_t of the tool (eq. 8, with deflections)"),
    ("dr_n", None, "m/s", "controller's dr_n (eq. 8)"),
    ("dr_t", None, "m/s", "controller's dr_t (eq. 8)"),
    ("eta_norm", None, "1", "|xi_eta|: vibration energy about z_bar over fast_E_max, sqrt"),
)


def initial_state(d: Design, theta_hat1=None, theta_hat2=None) -> np.ndarray:
    """State at k = 0: theta_hat = the nominal theta (or the given), tau_f = 0."""
    x = np.zeros(N_STATE)
    x[STATE_LAYOUT["theta_hat1"]] = d.theta0 if theta_hat1 is None else theta_hat1
    x[STATE_LAYOUT["theta_hat2"]] = d.theta0 if theta_hat2 is None else theta_hat2
    return x


def unpack(state) -> dict:
    """The state vector as a dict of named parts (copies)."""
    state = np.asarray(state, float)
    return {k: state[s].copy() for k, s in STATE_LAYOUT.items()}


def step_reference(state, inputs, d: Design) -> tuple[np.ndarray, dict]:
    """One sample of the composite law (eq. 25-29, 33-36, 15, 39, 42), in the matrix form
    of the paper; :func:`scalar.step` computes the same in scalars (equal to 1e-12,
    ``tests/controller/test_controller_scalar.py``).

    ``inputs``: mapping with the names of ``INPUTS`` (measured at t_k = k T). Returns the
    state at k + 1 and the outputs of sample k (the torque ``tau`` is to be held over
    [kT, (k+1)T)). The torque uses theta_hat[k] and tau_f[k]; the updates are the exact
    ZOH of eq. 29/36 (with sigma, Remark 2) and of eq. 39 with the sample's signals held.
    With ``compute_delay = 1`` the outputs tau, tau_bar, tau_f are those computed at
    sample k - 1 (0 at k = 0) and sample k's are held in the state until k + 1.
    """
    p = d.p
    x = np.asarray(state, float)
    th1 = x[STATE_LAYOUT["theta_hat1"]]
    th2 = x[STATE_LAYOUT["theta_hat2"]]
    tau_f = x[STATE_LAYOUT["tau_f"]]
    q_r = np.asarray(inputs["q_r"], float)
    dq_r = np.asarray(inputs["dq_r"], float)
    q_f = np.asarray(inputs["q_f"], float)
    dq_f = np.asarray(inputs["dq_f"], float)
    lam = float(inputs["lambda"])
    f_t = float(inputs["f_t"])
    r_td, dr_td, ddr_td = float(inputs["r_td"]), float(inputs["dr_td"]), float(inputs["ddr_td"])

    if p.deflected_kinematics:                 # eq. 8-9 with the measured deflections
        q = np.concatenate([q_r, q_f])
        dq = np.concatenate([dq_r, dq_f])
    else:                                      # rigid kinematics (q_f = 0)
        q = np.concatenate([q_r, np.zeros(N_F)])
        dq = np.concatenate([dq_r, np.zeros(N_F)])
    kin = curved_kinematics(d, q, dq)
    r, dr = kin["r"], kin["dr"]
    J, Jd = kin["J"][:, :N_R], kin["Jdot"][:, :N_R]

    # motion part, eq. 25-28
    e = r[1] - r_td
    de = dr[1] - dr_td
    s = de + p.K_r * e
    u = p.K_r * e - dr_td
    du = p.K_r * de - ddr_td
    # gravity (readme: gravity): known, not adapted; the regressors without their gravity
    # columns and G_bar = J^-T G_r(q) of the nominal arm fed forward, at the measured
    # deflections (at the static sag with the rigid kinematics)
    if d.g:
        q_sag = statics.static_sag(d.arm, q_r)
        if q_sag is None:
            raise NoStaticSag(no_sag_message(float(q_r[0]), float(q_r[1])))
        q_g = q if p.deflected_kinematics else np.concatenate([q_r, q_sag])
        G_bar = np.linalg.solve(J.T, gravity_torque(d.arm, q_g))
    else:
        q_sag, G_bar = None, np.zeros(N_R)
    W = regressors(q_r, dq_r, J, Jd, u, du, 0.0)
    w1, w2 = W[0], W[1]
    f_tc = -f_t * _edge.sgn_reg(dr_td, p.v_reg)          # cutting force along +r_t (estimate)
    f_mt = -w2 @ th2 + G_bar[1] - f_tc - p.K_p * s   # eq. 28
    # force part, eq. 33 with the project's sign (+lambda_d) and the added damping
    e_f = p.lambda_d - lam
    f_mn = -w1 @ th1 + G_bar[0] + p.lambda_d - p.K_dn * dr[0]
    tau_bar = J.T @ np.array([f_mn, f_mt])           # f = J^-T tau_bar

    # fast part, eq. 15, 22, 39
    n_w, t_w = _edge.frame(d.edge, kin["x"])
    F_tip = -lam * n_w + f_tc * t_w
    z_bar = quasi_static_z(d, q_r, dq_r, tau_bar, F_tip, q_sag)
    eta = np.concatenate([d.Kf @ q_f - z_bar, d.Kf @ dq_f])
    if p.fast_enabled:
        tau_f_out = tau_f
        tau_f_next = d.Ad @ tau_f + d.Bd @ eta
    else:
        tau_f_out = np.zeros(N_R)
        tau_f_next = np.zeros(N_R)
    tau = tau_bar + tau_f_out                        # eq. 42

    # adaptation, eq. 29 and eq. 36' with sigma (Remark 2), exact ZOH over T
    th2_next = d.a2 * th2 + d.b2 * (w2 * s)
    th1_next = d.a1 * th1 + d.b1 * (-w1 * e_f)
    if d.g:          # the gravity moments p5, p6: known, held at their nominal value
        th1_next[4:], th2_next[4:] = th1[4:], th2[4:]

    xn = np.empty(N_STATE)
    xn[STATE_LAYOUT["k"]] = x[0] + 1.0
    xn[STATE_LAYOUT["theta_hat1"]] = th1_next
    xn[STATE_LAYOUT["theta_hat2"]] = th2_next
    xn[STATE_LAYOUT["tau_f"]] = tau_f_next
    xn[STATE_LAYOUT["tau_held"]] = 0.0
    if p.compute_delay:        # apply the torque of the last sample, hold this one's
        xn[STATE_LAYOUT["tau_held"]] = np.concatenate([tau, tau_bar, tau_f_out])
        tau, tau_bar, tau_f_out = np.split(x[STATE_LAYOUT["tau_held"]], 3)
    xi = np.linalg.solve(d.S[:2 * N_F, :2 * N_F], eta)
    out = {"tau": tau, "tau_bar": tau_bar, "tau_f": tau_f_out, "theta_hat1": th1.copy(),
           "theta_hat2": th2.copy(), "s": s, "e_t": e, "e_f": e_f, "f_mn": f_mn,
           "f_mt": f_mt, "r_n": float(r[0]), "r_t": float(r[1]), "dr_n": float(dr[0]),
           "dr_t": float(dr[1]), "eta_norm": float(np.linalg.norm(xi))}
    return xn, out

