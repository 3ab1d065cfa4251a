"""Design of the controller: everything constant, made once from the parameter record
(paper section 3, eq. 38-41 and Theorem 3.3; scipy).

:func:`design` builds the controller's nominal arm and edge, the nominal parameter vector
of Proposition 3.3, the fast-subsystem gains F, G of eq. 39 by LQR (Riccati) with the
exact ZOH of eq. 39 and of the adaptation laws at T, and the Theorem 3.3 figures (the
Lyapunov margin of eq. 41 against the model variation over the workspace). The result,
:class:`Design`, is what the law (``law.step_reference``, ``scalar.step``) reads.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import scipy.linalg as sla

from ..params import check
from ..process import edge as _edge
from ..plant import model as arm_model
from ..plant.statics import static_sag_scalar
from .constants import Design
from .kinematics import workspace_configurations
from .scalar import constants as scalar_constants
from .law import N_F, N_Q, N_R, no_sag_message, rigid_parameters
from .params import SWITCHES, ControllerParams


def nominal_plant_params(p: ControllerParams) -> arm_model.PlantParams:
    """The controller's nominal arm as a plant record (fields ``nom_*`` of ``p``)."""
    kw = {f.name[4:]: getattr(p, f.name) for f in dataclasses.fields(p)
          if f.name.startswith("nom_")}
    return arm_model.PlantParams(**kw)


def validate(p: ControllerParams) -> None:
    """Range check (``params.check``) plus the checks a range cannot express."""
    check(p)
    for name in SWITCHES:
        v = getattr(p, name)
        if v not in (0, 1):
            raise ValueError(f"parameter {name} = {v!r} must be 0 or 1")
    if p.edge_kind not in (0, 1, 2):
        raise ValueError(f"parameter edge_kind = {p.edge_kind!r} must be 0, 1 or 2")
    if not isinstance(p.edge, str):
        raise ValueError(f"parameter edge = {p.edge!r} must be a string")
    if p.elbow not in (-1, 1):
        raise ValueError(f"parameter elbow = {p.elbow!r} must be 1 or -1")
    if not p.ws_r_t_lo <= p.ws_r_t_hi:
        raise ValueError(f"parameter ws_r_t_lo = {p.ws_r_t_lo!r} m must be <= ws_r_t_hi = "
                         f"{p.ws_r_t_hi!r} m")
    arm_model.validate(nominal_plant_params(p))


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
    edge = _edge.of(p)
    g = arm.g
    theta0 = rigid_parameters(pp)
    Kf = arm_model.stiffness(arm)[N_R:, N_R:]
    # nominal configuration: A, B depend on q2 only (planar arm); take the middle of the
    # q2 range of the workspace, which halves the variation ||script B|| of Theorem 3.3
    ws = configurations = workspace_configurations(p, edge)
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
    d = dataclasses.replace(d, scalar=scalar_constants(d))
    if g:                     # the law needs the links' static sag (readme: gravity)
        for t1, t2 in configurations.tolist():
            if static_sag_scalar(arm.scalar, t1, t2) is None:
                raise ValueError(no_sag_message(t1, t2))
    return d


