"""Composite adaptive hybrid force/position controller (paper section 3, eq. 13-42).

Pure numpy/scipy functions; the FMU slave only moves values in and out.

* :func:`design` precomputes everything constant (the nominal arm, the edge, the
  linear parameterization, the fast-subsystem gains F, G of eq. 39 and their exact ZOH
  discretization at T, the Theorem 3.3 figures);
* :func:`step` is the law at one sample: ``(state, outputs) = step(state, inputs, d)``,
  with all controller state in one flat vector (``STATE_LAYOUT``) so the FMU can save
  and restore it.

Conventions (see readme.md for the full equation map)
-----------------------------------------------------
Curved coordinates r = [r_n, r_t] of ``process/edge.py``: r_n points INTO the workpiece,
r_t along the edge. The contact force on the tool is ``-lambda`` along r_n (lambda >= 0,
the force sensor's magnitude), the cutting force is ``-f_t sgn(dr_t)`` along r_t. With
these signs eq. 19-21 read::

    M_bar r'' + C_bar r' + G_bar = f + [-lambda; f_tc],   f_tc = -f_t sgn(dr_t)
    (20)  M12 r_t'' + C12 r_t' + G11 = f_mn - lambda
    (21)  M22 r_t'' + C22 r_t' + G21 = f_mt + f_tc

so the force law pushes with +lambda_d (eq. 33') and the force adaptation (eq. 36') is
``theta_hat1' = -Gamma1^-1 (w1 e_f + sigma1 theta_hat1)`` (the paper's stabilizing
sign, checked with eq. 37 in the readme).

Rigid-part linear parameterization (Proposition 3.3)
----------------------------------------------------
At q_f = 0 the two-link arm of ``plant/model.py`` (hub J_h2 and the payload rotating with
the absolute angle of link 2, rotor inertias J_m on the relative joint angles) has::

    M_rr = [[p1 + 2 p3 c2, p2 + p3 c2], [p2 + p3 c2, p2 + p4]]
    C_rr = p3 s2 [[-q2', -(q1' + q2')], [q1', 0]]
    G_r  = g [p5 c1 + p6 c12, p6 c12]
    p1 = rho1 l1^3/3 + J_h1 + (m_h2 + rho2 l2 + m_p) l1^2 + p2 + J_m1
    p2 = rho2 l2^3/3 + J_h2 + m_p l2^2 + J_p
    p3 = l1 (rho2 l2^2/2 + m_p l2)
    p4 = J_m2
    p5 = rho1 l1^2/2 + (m_h2 + rho2 l2 + m_p) l1
    p6 = rho2 l2^2/2 + m_p l2

theta = [p1, p2, p3, p4, p5, p6] in kg.m2 (p1..p4) and kg.m (p5, p6); both theta_1 and
theta_2 of eq. 23/24 equal this vector (two separate estimates, as in the paper).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import scipy.linalg as sla

from ..params import param, check, fields
from ..process import edge as _edge
from ..plant import model as arm_model

N_R = 2          # rigid coordinates (joint angles)
N_F = 4          # modal coordinates (2 links x 2 modes)
N_Q = N_R + N_F
N_THETA = 6      # parameters of the linear parameterization (p1..p6)

THETA_NAMES = ("p1", "p2", "p3", "p4", "p5", "p6")
THETA_UNITS = ("kg.m2", "kg.m2", "kg.m2", "kg.m2", "kg.m", "kg.m")

_PAPER = "Lin & Fu, section 3"
_CHOSEN = "chosen (readme: default gains)"

# --------------------------------------------------------------------------------------
# Parameter record
# --------------------------------------------------------------------------------------

#: plant fields the controller's nominal model does not need (initial angles, strain
#: gauge thickness)
_NOMINAL_SKIP = ("q_r0_1", "q_r0_2", "thick1", "thick2")

_CONTROL_FIELDS = [
    ("T", float, param(1.0 / 300.0, "s", "sample period of the control law",
                       source="paper section 4: 300 Hz", lo=0.0, lo_open=True)),
    ("K_r", float, param(5.0, "1/s", "K_r of eq. 26: s = de_t + K_r e_t",
                         source=_CHOSEN, lo=0.0, lo_open=True)),
    ("K_p", float, param(30.0, "N.s/m", "K_p of eq. 28: tangential feedback -K_p s",
                         source=_CHOSEN, lo=0.0, lo_open=True)),
    ("Gamma1_inv", float, param(10.0, "m2.s3",
                                "Gamma_1^-1 of eq. 36 (scalar times identity); "
                                "0 freezes theta_hat1", source=_CHOSEN, lo=0.0)),
    ("Gamma2_inv", float, param(300.0, "kg.m2.s2",
                                "Gamma_2^-1 of eq. 29 (scalar times identity); "
                                "0 freezes theta_hat2", source=_CHOSEN, lo=0.0)),
    ("sigma1", float, param(5.0e-4, "1/(m2.s4)",
                            "sigma of Remark 2 in the force adaptation eq. 36",
                            source=_CHOSEN, lo=0.0)),
    ("sigma2", float, param(2.0e-5, "1/(kg.m2.s3)",
                            "sigma of Remark 2 in the motion adaptation eq. 29",
                            source=_CHOSEN, lo=0.0)),
    ("lambda_d", float, param(2.0, "N", "desired contact normal force lambda_d of eq. 33",
                              source="paper section 4 (simulation: 2.0 N)", lo=0.0)),
    ("K_dn", float, param(0.0, "N.s/m",
                          "added normal damping f_mn -= K_dn dr_n (deviation for the "
                          "compliant contact; 0 = the paper's eq. 33)",
                          source="readme: deviations", lo=0.0)),
    ("v_reg", float, param(1.0e-3, "m/s",
                           "regularization speed of the cutting-force direction "
                           "sgn(dr_td) -> clip(dr_td / v_reg, -1, 1)",
                           source="as the process model (process v_reg)", lo=0.0,
                           lo_open=True)),
    ("fast_enabled", int, param(1, "1", "1: fast-subsystem law eq. 39 on; 0: tau_f = 0",
                                source="issue 4 (ablation switch)", lo=0, hi=1)),
    ("adaptive_enabled", int, param(1, "1",
                                    "1: adaptation eq. 29/36 on; 0: Gamma^-1 = 0 "
                                    "(theta_hat frozen at the nominal value)",
                                    source="issue 4 (ablation switch)", lo=0, hi=1)),
    ("deflected_kinematics", int, param(1, "1",
                                        "1: r, dr and J_rq_r of the slow law from the "
                                        "measured deflections (eq. 8 with J_rq_f); 0: rigid "
                                        "kinematics q_f = 0 (the eps -> 0 slow variables)",
                                        source="readme: slow variables", lo=0, hi=1)),
    ("fast_E_max", float, param(1.0e-4, "N.m",
                                "LQR (eq. 39): vibration energy weighted as 1 "
                                "(Bryson scale of eta)", source=_CHOSEN,
                                lo=0.0, lo_open=True)),
    ("fast_tau_max", float, param(0.5, "N.m",
                                  "LQR (eq. 39): fast torque tau_f weighted as 1",
                                  source=_CHOSEN, lo=0.0, lo_open=True)),
    ("fast_dtau_max", float, param(50.0, "N.m/s",
                                   "LQR (eq. 39): torque rate d tau_f/dt weighted as 1",
                                   source=_CHOSEN, lo=0.0, lo_open=True)),
    ("fast_beta", float, param(1.0, "1/s",
                               "LQR prescribed degree of stability: all poles of eq. 40 "
                               "left of -fast_beta", source=_CHOSEN, lo=0.0)),
    ("ws_r_t_lo", float, param(-0.1, "m",
                               "workspace of the fast design (edge points r_n = 0): lowest r_t",
                               source="scenarios: r_t in [-0.1, 0.1] m")),
    ("ws_r_t_hi", float, param(0.1, "m",
                               "workspace of the fast design (edge points r_n = 0): highest r_t",
                               source="scenarios: r_t in [-0.1, 0.1] m")),
    ("elbow", int, param(1, "1", "inverse-kinematics branch for the design points: "
                                 "1 = q2 > 0, -1 = q2 < 0", source="chosen", lo=-1, hi=1)),
    # edge (same names and meanings as the process FMU, edge.py)
    ("edge_kind", int, param(0, "1", "edge shape: 0 straight edge x1 = L, 1 circular arc",
                             source="as the process FMU", lo=0, hi=1)),
    ("L", float, param(0.85, "m", "straight edge position x1 = L",
                       source="paper section 4: L = 0.85 m")),
    ("c1", float, param(1.05, "m", "arc centre, world x1", source="as the process FMU")),
    ("c2", float, param(0.0, "m", "arc centre, world x2", source="as the process FMU")),
    ("R", float, param(0.2, "m", "arc radius", source="as the process FMU",
                       lo=0.0, lo_open=True)),
]


def _nominal_fields():
    out = []
    default = arm_model.LAB_ARM
    for f in fields(arm_model.PlantParams):
        if f.name in _NOMINAL_SKIP:
            continue
        m = dict(f.metadata)
        m["doc"] = "nominal model: " + m["doc"]
        m["source"] = "plant LAB_ARM (" + (m["source"] or "plant default") + ")"
        out.append(("nom_" + f.name, f.type,
                    dataclasses.field(default=getattr(default, f.name), metadata=m)))
    return out


ControllerParams = dataclasses.make_dataclass(
    "ControllerParams", _CONTROL_FIELDS + _nominal_fields(), frozen=True,
    namespace={"__module__": __name__})
ControllerParams.__doc__ = (
    "Flat parameter record of the controller: gains of section 3, switches, the edge, and "
    "the controller's own nominal copy of the arm parameters (``nom_*``, the plant "
    "record's fields).")


def nominal_plant_params(p) -> "arm_model.PlantParams":
    """The controller's nominal arm as a plant record (fields ``nom_*`` of ``p``)."""
    kw = {f.name[4:]: getattr(p, f.name) for f in fields(p) if f.name.startswith("nom_")}
    return arm_model.PlantParams(**kw)


def validate(p) -> None:
    """Range check (``params.check``) plus the checks a range cannot express."""
    check(p)
    for name in ("fast_enabled", "adaptive_enabled", "deflected_kinematics", "edge_kind",
                 "nom_gravity"):
        v = getattr(p, name)
        if v not in (0, 1):
            raise ValueError(f"parameter {name} = {v!r} must be 0 or 1")
    if p.elbow not in (-1, 1):
        raise ValueError(f"parameter elbow = {p.elbow!r} must be 1 or -1")
    if not p.ws_r_t_lo <= p.ws_r_t_hi:
        raise ValueError(f"parameter ws_r_t_lo = {p.ws_r_t_lo!r} m must be <= ws_r_t_hi = "
                         f"{p.ws_r_t_hi!r} m")
    arm_model.validate(nominal_plant_params(p))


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
# Design (everything constant)
# --------------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Design:
    """Everything :func:`step` needs that does not change: see :func:`design`."""
    p: object                 # ControllerParams
    arm: object               # nominal plant_model.Arm
    edge: _edge.Edge
    g: float                  # nominal gravity (m/s2)
    theta0: np.ndarray        # nominal theta (initial estimate)
    Kf: np.ndarray            # (4,4) modal stiffness of the nominal arm
    q_design: np.ndarray      # (2,) joint angles of the nominal configuration
    A0: np.ndarray            # (8,8) eq. 38 nominal
    B0: np.ndarray            # (8,2)
    S: np.ndarray             # (10,10) zeta = S xi (LQR / Theorem 3.3 coordinates)
    F: np.ndarray             # (2,8) eq. 39
    G: np.ndarray             # (2,2) eq. 39
    Ad: np.ndarray            # (2,2) ZOH: tau_f[k+1] = Ad tau_f[k] + Bd eta[k]
    Bd: np.ndarray            # (2,8)
    a1: float                 # ZOH of the adaptation: theta1[k+1] = a1 theta1 + b1 (...)
    b1: float
    a2: float
    b2: float
    figures: dict             # calculated figures (Theorem 3.3 margin, etc.)
    fast: tuple | None = None  # constants of the scalar path of step (_fast_constants)


def inverse_kinematics(l1: float, l2: float, x, elbow: int = 1) -> np.ndarray:
    """Rigid two-link inverse kinematics: q_r with tip (q_f = 0) at x; ``elbow`` = sign q2."""
    d2 = x[0] ** 2 + x[1] ** 2
    c2 = (d2 - l1 ** 2 - l2 ** 2) / (2 * l1 * l2)
    if not -1.0 <= c2 <= 1.0:
        raise ValueError(f"point {tuple(x)} is out of reach of the arm (l1 = {l1}, l2 = {l2})")
    q2 = elbow * math.acos(c2)
    q1 = math.atan2(x[1], x[0]) - math.atan2(l2 * math.sin(q2), l1 + l2 * math.cos(q2))
    return np.array([q1, q2])


def edge_of(p) -> _edge.Edge:
    """The edge of the record (straight x1 = L or arc)."""
    return _edge.Edge(kind=int(p.edge_kind), L=p.L, c1=p.c1, c2=p.c2, R=p.R)


def workspace_configurations(p, edge: _edge.Edge | None = None, n: int = 21,
                             r_t_lo: float | None = None, r_t_hi: float | None = None):
    """Joint angles (n x 2) of the edge points r_n = 0, r_t in [r_t_lo, r_t_hi] (rigid IK)."""
    edge = edge_of(p) if edge is None else edge
    lo = p.ws_r_t_lo if r_t_lo is None else r_t_lo
    hi = p.ws_r_t_hi if r_t_hi is None else r_t_hi
    return np.array([inverse_kinematics(p.nom_l1, p.nom_l2, _edge.point(edge, 0.0, rt),
                                        int(p.elbow)) for rt in np.linspace(lo, hi, n)])


def fast_matrices(arm, Kf, q_r) -> tuple[np.ndarray, np.ndarray]:
    """A, B of eq. 38 (real time) at the slow point q = [q_r; 0]::

        A = [[0, I], [-K H_ff, -K H_ff D K^-1]],   B = [[0], [K H_fr]],   H = M^-1

    for eta = [z - z_bar; z'], z = K q_f (eq. 22 with K~ H22 -> K H_ff, K~ H21 -> K H_fr).
    The damping block (nominal modal damping D, zero for zeta = 0) is an addition to
    eq. 22, which is undamped (readme: deviations)."""
    q = np.concatenate([q_r, np.zeros(N_F)])
    H = np.linalg.inv(arm_model.mass_matrix(arm, q))
    Hff = H[N_R:, N_R:]
    Dff = arm_model.damping(arm)[N_R:, N_R:]
    A = np.zeros((2 * N_F, 2 * N_F))
    A[:N_F, N_F:] = np.eye(N_F)
    A[N_F:, :N_F] = -Kf @ Hff
    A[N_F:, N_F:] = -Kf @ Hff @ Dff @ np.linalg.inv(Kf)
    B = np.zeros((2 * N_F, N_R))
    B[N_F:] = Kf @ H[N_R:, :N_R]
    return A, B


def _scaling(arm, Kf, q_r, p) -> np.ndarray:
    """S with zeta = S xi such that |xi|^2 = E_vib / E_max + |tau_f|^2 / tau_max^2 with
    E_vib = 1/2 eta1' K^-1 eta1 + 1/2 eta2' K^-1 H_ff^-1 K^-1 eta2 (strain plus kinetic
    energy of the deflection about its quasi-static value)."""
    q = np.concatenate([q_r, np.zeros(N_F)])
    H = np.linalg.inv(arm_model.mass_matrix(arm, q))
    Kinv = np.linalg.inv(Kf)
    W1 = Kinv / (2 * p.fast_E_max)
    W2 = Kinv @ np.linalg.inv(H[N_R:, N_R:]) @ Kinv / (2 * p.fast_E_max)
    # xi_i = C_i eta_i with C_i' C_i = W_i  ->  S_i = C_i^-1
    C1 = np.linalg.cholesky(0.5 * (W1 + W1.T)).T
    C2 = np.linalg.cholesky(0.5 * (W2 + W2.T)).T
    S = np.zeros((2 * N_F + N_R, 2 * N_F + N_R))
    S[:N_F, :N_F] = np.linalg.inv(C1)
    S[N_F:2 * N_F, N_F:2 * N_F] = np.linalg.inv(C2)
    S[2 * N_F:, 2 * N_F:] = p.fast_tau_max * np.eye(N_R)
    return S


def closed_loop_matrix(A, B, F, G) -> np.ndarray:
    """The matrix of eq. 40, [[A, B], [F, G]] (script A)."""
    return np.block([[A, B], [F, G]])


def lyapunov_margin(Acl_xi) -> tuple[float, np.ndarray]:
    """Eq. 41 with Q = I: P from A'P + PA = -I; returns lambda_min(Q)/(2 ||P||) and P."""
    n = Acl_xi.shape[0]
    P = sla.solve_continuous_lyapunov(Acl_xi.T, -np.eye(n))
    P = 0.5 * (P + P.T)
    return 1.0 / (2.0 * np.linalg.norm(P, 2)), P


def model_variation(d: Design, q_r) -> float:
    """||script B|| of eq. 40 at q_r, in the design coordinates xi: the change of A, B of
    eq. 38 from the nominal A0, B0."""
    A, B = fast_matrices(d.arm, d.Kf, q_r)
    nz = 2 * N_F + N_R
    Bs = np.zeros((nz, nz))
    Bs[:2 * N_F, :2 * N_F] = A - d.A0
    Bs[:2 * N_F, 2 * N_F:] = B - d.B0
    Sinv = np.linalg.inv(d.S)
    return float(np.linalg.norm(Sinv @ Bs @ d.S, 2))


def sampled_spectral_radius(d: Design, q_r) -> float:
    """Spectral radius of the sampled fast loop at q_r: the fast subsystem eq. 38 with
    tau_f held over each period T, and the ZOH controller (Ad, Bd). < 1: stable."""
    A, B = fast_matrices(d.arm, d.Kf, q_r)
    n = 2 * N_F
    Z = np.zeros((n + N_R, n + N_R))
    Z[:n, :n] = A
    Z[:n, n:] = B
    E = sla.expm(Z * d.p.T)
    Phi, Gam = E[:n, :n], E[:n, n:]
    Acl = np.block([[Phi, Gam], [d.Bd, d.Ad]])
    return float(np.max(np.abs(np.linalg.eigvals(Acl))))


def theorem33(d: Design, configurations) -> dict:
    """Theorem 3.3 figures over a set of joint configurations (rows q_r): the margin
    lambda_min(Q)/(2||P||) of the nominal design, the largest model variation
    alpha = max ||script B||, their ratio, whether the condition holds, the largest real
    part of the eigenvalues of eq. 40 at each point, and the sampled spectral radius."""
    margin = d.figures["margin"]
    alphas, re_max, rho = [], [], []
    for q_r in configurations:
        alphas.append(model_variation(d, q_r))
        A, B = fast_matrices(d.arm, d.Kf, q_r)
        re_max.append(float(np.max(np.linalg.eigvals(closed_loop_matrix(A, B, d.F, d.G)).real)))
        rho.append(sampled_spectral_radius(d, q_r))
    alpha = max(alphas)
    return {"margin": float(margin), "alpha": float(alpha),
            "ratio": float(margin / alpha) if alpha > 0 else math.inf,
            "condition": bool(margin > alpha), "max_real": float(max(re_max)),
            "max_spectral_radius": float(max(rho))}


def _zoh_scalar(gain: float, sigma: float, T: float) -> tuple[float, float]:
    """Exact ZOH of x' = gain (u - sigma x): x[k+1] = a x[k] + b u[k]."""
    if gain == 0.0:
        return 1.0, 0.0
    if sigma == 0.0:
        return 1.0, gain * T
    return math.exp(-gain * sigma * T), -math.expm1(-gain * sigma * T) / sigma


def design(p=None) -> Design:
    """Precompute the controller for the record ``p`` (default ``ControllerParams()``).

    Fast subsystem (eq. 38-41): LQR on the augmented system zeta = [eta; tau_f] with
    input v = d tau_f/dt (scipy.linalg.solve_continuous_are), in the coordinates xi of
    :func:`_scaling`, cost ``int |xi|^2 + |v|^2 / dtau_max^2 dt``, shifted by fast_beta
    (all poles left of -fast_beta); then [F G] = -K_lqr S^-1. The controller ODE eq. 39
    is discretized exactly (ZOH, eta held over T): ``expm([[G, F], [0, 0]] T)``."""
    p = ControllerParams() if p is None else p
    validate(p)
    pp = nominal_plant_params(p)
    arm = arm_model.build(pp)
    if arm.nq != N_Q:
        raise ValueError(f"the nominal arm has nq = {arm.nq}, expected {N_Q}")
    edge = edge_of(p)
    g = arm.g
    theta0 = rigid_parameters(pp)
    Kf = arm_model.stiffness(arm)[N_R:, N_R:]
    # nominal configuration: A, B depend on q2 only (planar arm); take the middle of the
    # q2 range of the workspace, which halves the variation ||script B|| of Theorem 3.3
    ws = workspace_configurations(p, edge)
    qd = np.array([float(np.mean(ws[:, 0])), 0.5 * float(ws[:, 1].min() + ws[:, 1].max())])
    A0, B0 = fast_matrices(arm, Kf, qd)
    S = _scaling(arm, Kf, qd, p)
    n = 2 * N_F
    nz = n + N_R
    Aaug = np.zeros((nz, nz))
    Aaug[:n, :n] = A0
    Aaug[:n, n:] = B0
    Baug = np.zeros((nz, N_R))
    Baug[n:] = np.eye(N_R)
    Sinv = np.linalg.inv(S)
    Axi = Sinv @ Aaug @ S
    Bxi = Sinv @ Baug
    Rw = np.eye(N_R) / p.fast_dtau_max ** 2
    X = sla.solve_continuous_are(Axi + p.fast_beta * np.eye(nz), Bxi, np.eye(nz), Rw)
    Klqr = np.linalg.solve(Rw, Bxi.T @ X)
    FG = -Klqr @ Sinv
    F, G = FG[:, :n], FG[:, n:]
    Acl_xi = Sinv @ closed_loop_matrix(A0, B0, F, G) @ S
    margin, P = lyapunov_margin(Acl_xi)
    # exact ZOH of eq. 39
    Z = np.zeros((N_R + n, N_R + n))
    Z[:N_R, :N_R] = G
    Z[:N_R, N_R:] = F
    E = sla.expm(Z * p.T)
    Ad, Bd = E[:N_R, :N_R], E[:N_R, N_R:]
    on = bool(p.adaptive_enabled)
    a1, b1 = _zoh_scalar(p.Gamma1_inv if on else 0.0, p.sigma1, p.T)
    a2, b2 = _zoh_scalar(p.Gamma2_inv if on else 0.0, p.sigma2, p.T)
    eig = np.linalg.eigvals(closed_loop_matrix(A0, B0, F, G))
    modes = np.sort(np.sqrt(np.abs(np.linalg.eigvals(-A0[N_F:, :N_F])))) / (2 * np.pi)
    figures = {"margin": float(margin), "max_real_nominal": float(np.max(eig.real)),
               "fast_modes_hz": modes}
    d = Design(p=p, arm=arm, edge=edge, g=g, theta0=theta0, Kf=Kf, q_design=qd, A0=A0, B0=B0,
               S=S, F=F, G=G, Ad=Ad, Bd=Bd, a1=a1, b1=b1, a2=a2, b2=b2, figures=figures)
    ws = theorem33(d, ws)
    figures.update({"alpha": ws["alpha"], "ratio": ws["ratio"], "condition": ws["condition"],
                    "max_real_workspace": ws["max_real"],
                    "max_spectral_radius": ws["max_spectral_radius"]})
    return dataclasses.replace(d, fast=_fast_constants(d))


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


def quasi_static_z(d: Design, q_r, dq_r, tau_bar, F_tip) -> np.ndarray:
    """z_bar of eq. 15 from the nominal model: K q_f with q_f'' = 0 at the slow point
    q = [q_r; 0], dq = [q_r'; 0], torque tau_bar and tip force F_tip (world)::

        q'' = H (Q - [0; z]),  Q = [tau_bar; 0] + J_tip' F_tip - C q' - G
        q_f'' = 0  ->  z_bar = Q_f + H_ff^-1 H_fr Q_r
    """
    q = np.concatenate([q_r, np.zeros(N_F)])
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
}
N_STATE = 3 + 2 * N_THETA

#: input names, sizes, units and meanings (keys of the ``inputs`` mapping of :func:`step`)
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

#: output names, sizes, units and meanings (keys of the dict returned by :func:`step`)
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


def sgn_reg(v: float, v_reg: float) -> float:
    """Regularized sign clip(v / v_reg, -1, 1) (as the process model)."""
    return min(1.0, max(-1.0, v / v_reg))


def step_reference(state, inputs, d: Design) -> tuple[np.ndarray, dict]:
    """One sample of the composite law (eq. 25-29, 33-36, 15, 39, 42), in the matrix form
    of the paper; :func:`step` computes the same in scalars (faster; equal to 1e-12,
    ``tests/controller/test_controller_fast.py``).

    ``inputs``: mapping with the names of ``INPUTS`` (measured at t_k = k T). Returns the
    state at k + 1 and the outputs of sample k (the torque ``tau`` is to be held over
    [kT, (k+1)T)). The torque uses theta_hat[k] and tau_f[k]; the updates are the exact
    ZOH of eq. 29/36 (with sigma, Remark 2) and of eq. 39 with the sample's signals held.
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
    W = regressors(q_r, dq_r, J, Jd, u, du, d.g)
    w1, w2 = W[0], W[1]
    f_tc = -f_t * sgn_reg(dr_td, p.v_reg)          # cutting force along +r_t (estimate)
    f_mt = -w2 @ th2 - f_tc - p.K_p * s              # eq. 28
    # force part, eq. 33 with the project's sign (+lambda_d) and the added damping
    e_f = p.lambda_d - lam
    f_mn = -w1 @ th1 + p.lambda_d - p.K_dn * dr[0]
    tau_bar = J.T @ np.array([f_mn, f_mt])           # f = J^-T tau_bar

    # fast part, eq. 15, 22, 39
    n_w, t_w = _edge.frame(d.edge, kin["x"])
    F_tip = -lam * n_w + f_tc * t_w
    z_bar = quasi_static_z(d, q_r, dq_r, tau_bar, F_tip)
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

    xn = np.empty(N_STATE)
    xn[STATE_LAYOUT["k"]] = x[0] + 1.0
    xn[STATE_LAYOUT["theta_hat1"]] = th1_next
    xn[STATE_LAYOUT["theta_hat2"]] = th2_next
    xn[STATE_LAYOUT["tau_f"]] = tau_f_next
    xi = np.linalg.solve(d.S[:2 * N_F, :2 * N_F], eta)
    out = {"tau": tau, "tau_bar": tau_bar, "tau_f": tau_f_out, "theta_hat1": th1.copy(),
           "theta_hat2": th2.copy(), "s": s, "e_t": e, "e_f": e_f, "f_mn": f_mn,
           "f_mt": f_mt, "r_n": float(r[0]), "r_t": float(r[1]), "dr_n": float(dr[0]),
           "dr_t": float(dr[1]), "eta_norm": float(np.linalg.norm(xi))}
    return xn, out


# --------------------------------------------------------------------------------------
# The sampled law in scalars (the same as step_reference, about 5x faster)
# --------------------------------------------------------------------------------------
#
# Tip of the two-link arm with two modes per link (plant/model.py): with
# e_i = phi_i(l_i) . d_i (tip deflection of link i), alpha_1 = theta_1 and
# alpha_2 = theta_1 + theta_2 + phi_1'(l_1) . d_1,
#     x = X1 + X2,  X1 = R(alpha_1) [l_1; e_1],  X2 = R(alpha_2) [l_2; e_2]
# so with perp(X) = [-X_y; X_x] and n_i = R(alpha_i) e_2 the tip Jacobian columns are
#     theta_1: perp(X1) + perp(X2),   theta_2: perp(X2),
#     d_1j: phi_1j(l_1) n_1 + phi'_1j(l_1) perp(X2),   d_2j: phi_2j(l_2) n_2,
# and their rates follow from X_i' = w_i perp(X_i) + e_i' n_i, n_i' = -w_i R(alpha_i) e_1.
# The quasi-static deflection of eq. 15 needs no inverse of M: with H = M^-1 the block
# identity H_ff^-1 H_fr = -M_fr M_rr^-1 gives z_bar = Q_f - M_fr M_rr^-1 Q_r.

def _fast_constants(d: Design):
    """Constants of :func:`step` as plain floats, or None if the nominal arm is not the
    two-link, two-mode arm whose kinematics the scalar path is written for."""
    arm = d.arm
    A = np.asarray(arm.A, float)
    if arm.N != 2 or arm.n_e != 2 or A.shape != (2, N_Q):
        return None
    s11, s12 = (float(v) for v in arm.dphiL[0])
    if (A[0].tolist() != [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
            or A[1].tolist() != [1.0, 1.0, s11, s12, 0.0, 0.0]):
        return None
    S8 = np.asarray(d.S[:2 * N_F, :2 * N_F], float)
    if np.any(S8[:N_F, N_F:]) or np.any(S8[N_F:, :N_F]):
        return None
    p = d.p
    e = d.edge
    geo = (float(arm.l[0]), float(arm.l[1]), *(float(v) for v in arm.phiL[0]),
           *(float(v) for v in arm.phiL[1]), s11, s12)
    edge = (int(e.kind), float(e.L), float(e.c1), float(e.c2), float(e.R))
    gains = (float(p.K_r), float(p.K_p), float(p.lambda_d), float(p.K_dn), float(p.v_reg),
             bool(p.fast_enabled), bool(p.deflected_kinematics), float(d.g))
    lin = (tuple(map(tuple, np.asarray(d.Kf, float).tolist())),
           tuple(map(tuple, np.asarray(d.Ad, float).tolist())),
           tuple(map(tuple, np.asarray(d.Bd, float).tolist())),
           tuple(map(tuple, np.linalg.inv(S8[:N_F, :N_F]).tolist())),
           tuple(map(tuple, np.linalg.inv(S8[N_F:, N_F:]).tolist())),
           float(d.a1), float(d.b1), float(d.a2), float(d.b2))
    return geo, edge, gains, lin


def _floats(v, n: int) -> list:
    t = type(v)
    if t is tuple or t is list:
        out = [*map(float, v)]
    else:
        out = v.tolist() if isinstance(v, np.ndarray) else [float(x) for x in v]
    if len(out) != n:
        raise ValueError(f"expected {n} values, got {len(out)}")
    return out


def _edge_terms(edge, x1, x2, v1, v2):
    """r_n, r_t, dr/dx (E) and its rate (Ed) along v, and the frame (n, t), in scalars
    (the same as process/edge.py: curved, jacobian, jacobian_dot, frame)."""
    kind, L, c1, c2, R = edge
    if kind == 0:
        return (x1 - L, x2, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0,
                1.0, 0.0, 0.0, 1.0)
    d1, d2 = x1 - c1, x2 - c2
    rho2 = d1 * d1 + d2 * d2
    rho = math.sqrt(rho2)
    drho = (d1 * v1 + d2 * v2) / rho
    hyp = math.hypot(d1, d2)
    return (R - hyp, R * math.atan2(d2, -d1),
            -d1 / rho, -d2 / rho, R * d2 / rho2, -R * d1 / rho2,
            -(v1 * rho - d1 * drho) / rho2, -(v2 * rho - d2 * drho) / rho2,
            R * (v2 * rho2 - 2.0 * d2 * rho * drho) / rho2 ** 2,
            -R * (v1 * rho2 - 2.0 * d1 * rho * drho) / rho2 ** 2,
            -d1 / hyp, -d2 / hyp, d2 / hyp, -d1 / hyp)


#: number of input values (INPUTS element by element)
N_INPUTS = sum(size or 1 for _, size, _, _ in INPUTS)


def _input_dict(values: list) -> dict:
    """The inputs by name (as :func:`step` takes them) from the flat list of ``INPUTS``."""
    out, j = {}, 0
    for n, size, _, _ in INPUTS:
        out[n] = float(values[j]) if size is None else np.array(values[j:j + size], float)
        j += size or 1
    return out


#: the last call of :func:`step_flat`: (design, state and inputs as floats, its result)
_LAST: list = [None, None, None]

#: (name, first index, size or None) of each output in the tuples of :func:`step_flat`
_OUT_SLOTS = []
for _n, _size, _, _ in OUTPUTS:
    _j = _OUT_SLOTS[-1][1] + (_OUT_SLOTS[-1][2] or 1) if _OUT_SLOTS else 0
    _OUT_SLOTS.append((_n, _j, _size))
del _n, _size, _j


def step(state, inputs, d: Design) -> tuple[np.ndarray, dict]:
    """One sample of the composite law (eq. 25-29, 33-36, 15, 39, 42).

    ``inputs``: mapping with the names of ``INPUTS`` (measured at t_k = k T). Returns the
    state at k + 1 and the outputs of sample k (the torque ``tau`` is to be held over
    [kT, (k+1)T)). The torque uses theta_hat[k] and tau_f[k]; the updates are the exact
    ZOH of eq. 29/36 (with sigma, Remark 2) and of eq. 39 with the sample's signals held.

    The same law as :func:`step_reference` (the matrix form), in scalars: see the
    comment above :func:`_fast_constants` for the kinematics and eq. 15. A call with the
    same design, state and inputs as the previous one returns (copies of) its result
    without computing it again (a host that evaluates the law twice at one sample pays
    once; the controller FMU itself commits the state its torque read computed)."""
    xn, vals = step_flat(state, inputs, d)
    return np.array(xn), {n: (vals[j] if size is None else np.array(vals[j:j + size]))
                          for n, j, size in _OUT_SLOTS}


def step_flat(state, inputs, d: Design) -> tuple[tuple, tuple]:
    """:func:`step` in plain floats: (the state at k + 1, the outputs of sample k in the
    order of ``OUTPUTS``, array outputs element by element: tau[1], tau[2], tau_bar[1],
    ...), both tuples. ``inputs``: a mapping as for :func:`step`, or a list of the 17
    input values in the order of ``INPUTS`` element by element (the FMU's)."""
    flat = type(inputs) is list
    if flat and len(inputs) != N_INPUTS:
        raise ValueError(f"expected {N_INPUTS} input values, got {len(inputs)}")
    fc = d.fast if d.fast is not None else _fast_constants(d)
    if fc is None:
        xn, out = step_reference(state, _input_dict(inputs) if flat else inputs, d)
        vals = []
        for n, _, size in _OUT_SLOTS:
            vals += np.asarray(out[n], float).tolist() if size else [float(out[n])]
        return tuple(np.asarray(xn, float).tolist()), tuple(vals)
    x = _floats(state, N_STATE)
    if flat:
        v = [*map(float, inputs)]
        t1, t2, w1, w12 = v[:4]
        qf, dqf = v[4:8], v[8:12]
        lam, f_t, r_td, dr_td, ddr_td = v[12:]
        key = (*x, *v)
    else:
        t1, t2 = _floats(inputs["q_r"], 2)
        w1, w12 = _floats(inputs["dq_r"], 2)
        qf = _floats(inputs["q_f"], 4)
        dqf = _floats(inputs["dq_f"], 4)
        lam = float(inputs["lambda"])
        f_t = float(inputs["f_t"])
        r_td, dr_td, ddr_td = (float(inputs["r_td"]), float(inputs["dr_td"]),
                               float(inputs["ddr_td"]))
        key = (*x, t1, t2, w1, w12, *qf, *dqf, lam, f_t, r_td, dr_td, ddr_td)
    if _LAST[0] is d and _LAST[1] == key:
        return _LAST[2]
    res = _step_scalar(fc, x, t1, t2, w1, w12, qf, dqf, lam, f_t, r_td, dr_td, ddr_td, d)
    _LAST[:] = [d, key, res]
    return res


def _step_scalar(fc, x, t1, t2, w1, w12, qf, dqf, lam, f_t, r_td, dr_td, ddr_td, d):
    """The body of :func:`step` (plain floats in, the state and outputs out)."""
    (l1, l2, p11, p12, p21, p22, s11, s12), edge, gains, lin = fc
    K_r, K_p, lambda_d, K_dn, v_reg, fast_on, deflected, g = gains
    Kf, Ad, Bd, Si1, Si2, a1, b1, a2, b2 = lin
    th1 = x[1:1 + N_THETA]
    th2 = x[1 + N_THETA:1 + 2 * N_THETA]
    tf0, tf1 = x[1 + 2 * N_THETA], x[2 + 2 * N_THETA]

    # --- tip kinematics (eq. 8-9), deflected or rigid
    if deflected:
        d11, d12, d21, d22 = qf
        v11, v12, v21, v22 = dqf
    else:
        d11 = d12 = d21 = d22 = v11 = v12 = v21 = v22 = 0.0
    e1 = p11 * d11 + p12 * d12
    e2 = p21 * d21 + p22 * d22
    de1 = p11 * v11 + p12 * v12
    de2 = p21 * v21 + p22 * v22
    al2 = t1 + (t2 + s11 * d11 + s12 * d12)
    w2 = w1 + w12 + s11 * v11 + s12 * v12
    ca1, sa1 = math.cos(t1), math.sin(t1)
    ca2, sa2 = math.cos(al2), math.sin(al2)
    X1x, X1y = ca1 * l1 - sa1 * e1, sa1 * l1 + ca1 * e1
    X2x, X2y = ca2 * l2 - sa2 * e2, sa2 * l2 + ca2 * e2
    # X' = w perp(X) + e' n
    V1x, V1y = -w1 * X1y - de1 * sa1, w1 * X1x + de1 * ca1
    V2x, V2y = -w2 * X2y - de2 * sa2, w2 * X2x + de2 * ca2
    xt1, xt2 = X1x + X2x, X1y + X2y
    vt1, vt2 = V1x + V2x, V1y + V2y
    # world-frame Jacobian columns theta_1, theta_2 and their rates
    j10, j20 = -X1y - X2y, X1x + X2x
    j11, j21 = -X2y, X2x
    jd10, jd20 = -V1y - V2y, V1x + V2x
    jd11, jd21 = -V2y, V2x
    # --- curved coordinates: r, dr = E v, J = E Jx, Jdot = Ed Jx + E Jxd
    (r_n, r_t, E00, E01, E10, E11, F00, F01, F10, F11,
     n1, n2, tw1, tw2) = _edge_terms(edge, xt1, xt2, vt1, vt2)
    dr_n = E00 * vt1 + E01 * vt2
    dr_t = E10 * vt1 + E11 * vt2
    J00, J01 = E00 * j10 + E01 * j20, E00 * j11 + E01 * j21
    J10, J11 = E10 * j10 + E11 * j20, E10 * j11 + E11 * j21
    Jd00 = F00 * j10 + F01 * j20 + E00 * jd10 + E01 * jd20
    Jd01 = F00 * j11 + F01 * j21 + E00 * jd11 + E01 * jd21
    Jd10 = F10 * j10 + F11 * j20 + E10 * jd10 + E11 * jd20
    Jd11 = F10 * j11 + F11 * j21 + E10 * jd11 + E11 * jd21

    # --- motion part, eq. 25-28
    e = r_t - r_td
    de = dr_t - dr_td
    s = de + K_r * e
    u = K_r * e - dr_td
    du = K_r * de - ddr_td
    det = J00 * J11 - J01 * J10
    if det == 0.0 or not math.isfinite(det):
        raise np.linalg.LinAlgError("Singular matrix")
    i00, i01, i10, i11 = J11 / det, -J01 / det, -J10 / det, J00 / det
    # regressors (Proposition 3.3): v = J^-1 [0; u], a = J^-1 ([0; du] - Jdot v)
    va0, va1 = i01 * u, i11 * u
    g0 = -(Jd00 * va0 + Jd01 * va1)
    g1 = du - (Jd10 * va0 + Jd11 * va1)
    aa0, aa1 = i00 * g0 + i01 * g1, i10 * g0 + i11 * g1
    c2, s2 = math.cos(t2), math.sin(t2)
    cor1 = s2 * (-w12 * va0 - (w1 + w12) * va1)
    cor2 = s2 * w1 * va0
    if g:
        gc1, gc12 = g * math.cos(t1), g * math.cos(t1 + t2)
    else:
        gc1 = gc12 = 0.0
    # the regressor Y (2 x 6): rows Y0 = (y00..y05), Y1 = (y10..y15); W1, W2: the rows
    # of J^-T Y, (w10..w15) and (w20..w25)
    y00, y01, y02, y03, y04, y05 = aa0, aa1, c2 * (2 * aa0 + aa1) + cor1, 0.0, -gc1, -gc12
    y10, y11, y12, y13, y14, y15 = 0.0, aa0 + aa1, c2 * aa0 + cor2, aa1, 0.0, -gc12
    w10, w11, w12_, w13, w14, w15 = (i00 * y00 + i10 * y10, i00 * y01 + i10 * y11,
                                     i00 * y02 + i10 * y12, i00 * y03 + i10 * y13,
                                     i00 * y04 + i10 * y14, i00 * y05 + i10 * y15)
    w20, w21, w22, w23, w24, w25 = (i01 * y00 + i11 * y10, i01 * y01 + i11 * y11,
                                    i01 * y02 + i11 * y12, i01 * y03 + i11 * y13,
                                    i01 * y04 + i11 * y14, i01 * y05 + i11 * y15)
    A0, A1, A2, A3, A4, A5 = th1
    B0, B1, B2, B3, B4, B5 = th2
    f_tc = -f_t * min(1.0, max(-1.0, dr_td / v_reg))
    f_mt = -(w20 * B0 + w21 * B1 + w22 * B2 + w23 * B3 + w24 * B4
             + w25 * B5) - f_tc - K_p * s                                 # eq. 28
    e_f = lambda_d - lam
    f_mn = -(w10 * A0 + w11 * A1 + w12_ * A2 + w13 * A3 + w14 * A4
             + w15 * A5) + lambda_d - K_dn * dr_n
    tb0 = J00 * f_mn + J10 * f_mt                     # tau_bar = J' [f_mn; f_mt]
    tb1 = J01 * f_mn + J11 * f_mt

    # --- fast part, eq. 15, 22, 39: z_bar at the slow point (q_f = 0, dq_f = 0)
    F1, F2 = -lam * n1 + f_tc * tw1, -lam * n2 + f_tc * tw2
    qs = [t1, t2, 0.0, 0.0, 0.0, 0.0]
    dqs = [w1, w12, 0.0, 0.0, 0.0, 0.0]
    arm = d.arm
    mh = arm_model.mass_matrix_and_bias22(arm, qs, dqs)   # M and C q' + G in one call
    if mh is not None:
        m00, m01, m11 = mh[0], mh[1], mh[6]
        Mf0, Mf1 = mh[2:6], mh[7:11]            # M[2 + j][0], M[2 + j][1]
        h = mh[21:27]
    else:
        M = arm_model.mass_matrix(arm, qs).tolist()
        h = arm_model.bias(arm, qs, dqs).tolist()
        m00, m01, m11 = M[0][0], M[0][1], M[1][1]
        Mf0, Mf1 = [M[2 + j][0] for j in range(N_F)], [M[2 + j][1] for j in range(N_F)]
    # J_tip' F at q_f = 0: X1 = l1 [c1; s1], X2 = l2 [c12; s12]
    c12, s12_ = math.cos(t1 + t2), math.sin(t1 + t2)
    P2x, P2y = -l2 * s12_, l2 * c12                      # perp(X2)
    P1x, P1y = -l1 * sa1, l1 * ca1                       # perp(X1)
    gP2 = P2x * F1 + P2y * F2
    gn1 = -sa1 * F1 + ca1 * F2
    gn2 = -s12_ * F1 + c12 * F2
    Q0 = P1x * F1 + P1y * F2 + gP2 - h[0] + tb0
    Q1 = gP2 - h[1] + tb1
    dm = m00 * m11 - m01 * m01
    ar0 = (m11 * Q0 - m01 * Q1) / dm                     # M_rr^-1 Q_r
    ar1 = (m00 * Q1 - m01 * Q0) / dm
    # z = Q_f - M_fr M_rr^-1 Q_r (Q_f = Q[2:6])
    z0 = (p11 * gn1 + s11 * gP2 - h[2]) - (Mf0[0] * ar0 + Mf1[0] * ar1)
    z1 = (p12 * gn1 + s12 * gP2 - h[3]) - (Mf0[1] * ar0 + Mf1[1] * ar1)
    z2 = (p21 * gn2 - h[4]) - (Mf0[2] * ar0 + Mf1[2] * ar1)
    z3 = (p22 * gn2 - h[5]) - (Mf0[3] * ar0 + Mf1[3] * ar1)
    q0, q1, q2, q3 = qf
    u0, u1, u2, u3 = dqf
    # eta = (K q_f - z, K dq_f), K = Kf (4 x 4)
    (k00, k01, k02, k03), (k10, k11, k12, k13), (k20, k21, k22, k23), \
        (k30, k31, k32, k33) = Kf
    y0 = k00 * q0 + k01 * q1 + k02 * q2 + k03 * q3 - z0
    y1 = k10 * q0 + k11 * q1 + k12 * q2 + k13 * q3 - z1
    y2 = k20 * q0 + k21 * q1 + k22 * q2 + k23 * q3 - z2
    y3 = k30 * q0 + k31 * q1 + k32 * q2 + k33 * q3 - z3
    y4 = k00 * u0 + k01 * u1 + k02 * u2 + k03 * u3
    y5 = k10 * u0 + k11 * u1 + k12 * u2 + k13 * u3
    y6 = k20 * u0 + k21 * u1 + k22 * u2 + k23 * u3
    y7 = k30 * u0 + k31 * u1 + k32 * u2 + k33 * u3
    if fast_on:
        to0, to1 = tf0, tf1
        bd0, bd1 = (c0 * y0 + c1 * y1 + c2 * y2 + c3 * y3 + c4 * y4 + c5 * y5 + c6 * y6
                    + c7 * y7 for c0, c1, c2, c3, c4, c5, c6, c7 in Bd)
        tn0 = Ad[0][0] * tf0 + Ad[0][1] * tf1 + bd0
        tn1 = Ad[1][0] * tf0 + Ad[1][1] * tf1 + bd1
    else:
        to0 = to1 = tn0 = tn1 = 0.0
    # |xi_eta|^2 = |Si1 eta[:4]|^2 + |Si2 eta[4:]|^2
    xi2 = 0.0
    for k0, k1, k2, k3 in Si1:
        v = k0 * y0 + k1 * y1 + k2 * y2 + k3 * y3
        xi2 += v * v
    for k0, k1, k2, k3 in Si2:
        v = k0 * y4 + k1 * y5 + k2 * y6 + k3 * y7
        xi2 += v * v

    # --- adaptation, eq. 29 and eq. 36' with sigma (Remark 2), exact ZOH over T
    xn = (x[0] + 1.0,
          a1 * A0 + b1 * (-w10 * e_f), a1 * A1 + b1 * (-w11 * e_f), a1 * A2 + b1 * (-w12_ * e_f),
          a1 * A3 + b1 * (-w13 * e_f), a1 * A4 + b1 * (-w14 * e_f), a1 * A5 + b1 * (-w15 * e_f),
          a2 * B0 + b2 * (w20 * s), a2 * B1 + b2 * (w21 * s), a2 * B2 + b2 * (w22 * s),
          a2 * B3 + b2 * (w23 * s), a2 * B4 + b2 * (w24 * s), a2 * B5 + b2 * (w25 * s),
          tn0, tn1)
    # the outputs in the order of OUTPUTS
    return xn, (tb0 + to0, tb1 + to1, tb0, tb1, to0, to1, *th1, *th2, s, e, e_f, f_mn, f_mt,
                r_n, r_t, dr_n, dr_t, math.sqrt(xi2))
