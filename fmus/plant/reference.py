"""The readable reference form of the N-link flexible arm (eq. 6-10), for any number of links
and modes: M, C q' + G, K, D, the forward dynamics, the tip kinematics and the energies.

``q = [q_r; q_f]``: the N joint angles (rad), then the N n_e modal coordinates (m kg^0.5),
link by link; forces in N, torques in N.m. :func:`body_rows` is the stacked body form,
:func:`mass_matrix_and_bias` the equivalent link-frame evaluation; :mod:`.scalar` is the
two-link, two-mode form of the same functions. Readme, "Kinetic energy, M and C".
"""
from __future__ import annotations

import math

import numpy as np

from .arm import Arm


def body_rows(arm: Arm, q, dq=None):
    """Stacked body rows: positions ``Pb`` (nb,), Jacobian ``Jb`` (nb, nq) and, with dq,
    ``Jbd`` = d/dt Jb (nb, nq). Also returns the tip position, Jacobian and its rate."""
    q = np.asarray(q, dtype=float)
    N, n_e, nq = arm.N, arm.n_e, arm.nq
    nk = 2 + n_e
    nb = arm.W.shape[0]
    Pb = np.zeros(nb)
    Jb = np.zeros((nb, nq))
    want_d = dq is not None
    if want_d:
        dq = np.asarray(dq, dtype=float)
        Jbd = np.zeros((nb, nq))
    alpha = arm.A @ q
    r = np.zeros(2)
    Jr = np.zeros((2, nq))
    Jrd = np.zeros((2, nq)) if want_d else None
    hub_rows = []
    for i in range(N):
        a = arm.A[i]
        ca, sa = math.cos(alpha[i]), math.sin(alpha[i])
        c = np.array([ca, sa])       # R e1
        n = np.array([-sa, ca])      # R e2
        o = 2 * nk * i
        f0 = N + i * n_e
        dl = q[f0:f0 + n_e]
        if i > 0:
            hub_rows.append((r.copy(), Jr.copy(), None if not want_d else Jrd.copy()))
        # P_1 = r_i
        Pb[o:o + 2] = r
        Jb[o:o + 2] = Jr
        # P_x = R e1
        Pb[o + 2:o + 4] = c
        Jx = np.outer(n, a)
        Jb[o + 2:o + 4] = Jx
        ca_ = np.outer(c, a)
        if want_d:
            w = a @ dq
            Jbd[o:o + 2] = Jrd
            Jbd[o + 2:o + 4] = -ca_ * w
            ddl = dq[f0:f0 + n_e]
            na_ = Jx
        r_next = r + arm.l[i] * c + (arm.phiL[i] @ dl) * n
        Jr_next = Jr + arm.l[i] * Jx
        if want_d:
            Jrd_next = Jrd + arm.l[i] * (-ca_ * w)
        for j in range(n_e):
            rr = o + 4 + 2 * j
            Pb[rr:rr + 2] = n * dl[j]
            Jj = -ca_ * dl[j]
            Jj[:, f0 + j] += n
            Jb[rr:rr + 2] = Jj
            Jr_next = Jr_next + arm.phiL[i, j] * Jj
            if want_d:
                Jjd = -na_ * (w * dl[j]) - ca_ * ddl[j]
                Jjd[:, f0 + j] -= c * w
                Jbd[rr:rr + 2] = Jjd
                Jrd_next = Jrd_next + arm.phiL[i, j] * Jjd
        r, Jr = r_next, Jr_next
        if want_d:
            Jrd = Jrd_next
    o = 2 * nk * N
    pts = hub_rows + [(r, Jr, Jrd)]
    for k, (rp, Jp, Jpd) in enumerate(pts):
        Pb[o + 2 * k:o + 2 * k + 2] = rp
        Jb[o + 2 * k:o + 2 * k + 2] = Jp
        if want_d:
            Jbd[o + 2 * k:o + 2 * k + 2] = Jpd
    o += 2 * len(pts)
    Jb[o:o + N] = arm.A
    Jb[o + N] = arm.a_p
    Jb[o + N + 1:o + 2 * N + 1, :N] = np.eye(N)
    if want_d:
        return Pb, Jb, Jbd, r, Jr, Jrd
    return Pb, Jb, None, r, Jr, None


def mass_matrix_and_bias(arm: Arm, q, dq, want_h: bool = True):
    """M(q) and h = C(q, q') q' + G(q) (eq. 6-7), evaluated in each link's own frame
    (h is zeros without ``want_h``).

    With V_k = R_i^T J_k: V_1 = R^T J_(r_i), V_x = [0; a_i], V_j = [-delta_j a_i; u_j], so
    the link's contribution is ``X^T G X + Y^T G Y`` (X, Y: the two rows of all V_k) and
    ``X^T G bx + Y^T G by`` with ``b_k = R^T J_k' q'``: b_1 = R^T a_(r_i),
    b_x = [-w^2; 0], b_j = [-2 w delta_j'; -w^2 delta_j]. Equal to the stacked form of
    :func:`body_rows` (tested); rotary inertias contribute the constant ``arm.M_rot``."""
    q = np.asarray(q, dtype=float)
    N, n_e, nq = arm.N, arm.n_e, arm.nq
    M = np.array(arm.M_rot)
    h = np.zeros(nq)
    alpha = arm.A @ q
    if want_h:
        dq = np.asarray(dq, dtype=float)
        omega = arm.A @ dq
    Jr = np.zeros((2, nq))
    ar = np.zeros(2)
    g = arm.g
    for i in range(N):
        ca, sa = math.cos(alpha[i]), math.sin(alpha[i])
        f0 = N + i * n_e
        dl = q[f0:f0 + n_e]
        a = arm.A[i]
        X = np.empty((2 + n_e, nq))
        Y = arm.Yc[i].copy()
        X[0] = ca * Jr[0] + sa * Jr[1]
        Y[0] = -sa * Jr[0] + ca * Jr[1]
        X[1] = 0.0
        X[2:] = -dl[:, None] * a[None, :]
        G = arm.Gram[i]
        GX = G @ X
        GY = G @ Y
        M += X.T @ GX + Y.T @ GY
        if want_h:
            w = omega[i]
            ddl = dq[f0:f0 + n_e]
            bx = np.empty(2 + n_e)
            by = np.empty(2 + n_e)
            bx[0] = ca * ar[0] + sa * ar[1]
            by[0] = -sa * ar[0] + ca * ar[1]
            bx[1] = -w * w
            by[1] = 0.0
            bx[2:] = -2.0 * w * ddl
            by[2:] = -w * w * dl
            h += X.T @ (G @ bx) + Y.T @ (G @ by)
            if g != 0.0:
                mom = arm.mom[i]
                h += g * (sa * (mom @ X) + ca * (mom @ Y))
        # tip of link i: r_(i+1); Jacobian and velocity-product acceleration
        c = np.array([ca, sa])
        n = np.array([-sa, ca])
        e = float(arm.phiL[i] @ dl)
        Jr = Jr + np.outer(n, arm.tipY[i]) - e * np.outer(c, a)
        if want_h:
            ed = float(arm.phiL[i] @ ddl)
            ar = ar + c * (-arm.l[i] * w * w - 2.0 * w * ed) - n * (w * w * e)
        m = arm.m_pt[i]
        if m != 0.0:
            M += m * (Jr.T @ Jr)
            if want_h:
                h += m * (Jr.T @ ar)
                if g != 0.0:
                    h += (m * g) * Jr[1]
    return M, h


# --------------------------------------------------------------------------------------
# Structure of the equations of motion (eq. 6-7)
# --------------------------------------------------------------------------------------

def mass_matrix(arm: Arm, q) -> np.ndarray:
    """Inertia matrix M(q) (nq x nq), symmetric positive definite (eq. 6-7)."""
    return mass_matrix_and_bias(arm, q, None, want_h=False)[0]


def bias(arm: Arm, q, dq) -> np.ndarray:
    """C(q, q') q' + G(q) (without damping and stiffness)."""
    return mass_matrix_and_bias(arm, q, dq)[1]


def coriolis_matrix(arm: Arm, q, dq) -> np.ndarray:
    """Velocity-product matrix C(q, q') with C q' the exact centrifugal/Coriolis term and
    Mdot - 2C skew-symmetric (eq. 6-7)."""
    _, Jb, Jbd, _, _, _ = body_rows(arm, q, dq)
    return Jb.T @ arm.W @ Jbd


def gravity_vector(arm: Arm, q) -> np.ndarray:
    """G(q) = dV_g/dq (zero with gravity off); g acts along -x2."""
    if arm.g == 0.0:
        return np.zeros(arm.nq)
    _, Jb, _, _, _, _ = body_rows(arm, q)
    return arm.g * (arm.wg @ Jb)


def stiffness(arm: Arm) -> np.ndarray:
    """K (nq x nq): zero rigid block, K_jk = int EI phi_j'' phi_k'' dx per link."""
    return np.array(arm.K)


def damping(arm: Arm) -> np.ndarray:
    """D (nq x nq): zero rigid block, diag(2 zeta omega_j) on the flexible coordinates."""
    return np.array(arm.D)


def forward_dynamics(arm: Arm, q, dq, tau, F_tip=(0.0, 0.0)) -> np.ndarray:
    """q'' from M q'' + C q' + D q' + K q + G = [tau; 0] + J_tip^T F_tip (eq. 6-7): M and
    C q' + G by :func:`mass_matrix_and_bias`, LU solve."""
    q = np.asarray(q, float)
    dq = np.asarray(dq, float)
    M, h = mass_matrix_and_bias(arm, q, dq)
    r = -h - arm.D @ dq - arm.K @ q
    r[:arm.N] += np.asarray(tau, float)
    F_tip = np.asarray(F_tip, float)
    if F_tip.any():
        r += tip_jacobian_by_links(arm, q).T @ F_tip
    return np.linalg.solve(M, r)


# --------------------------------------------------------------------------------------
# Tip kinematics (eq. 8-10)
# --------------------------------------------------------------------------------------

def tip_position(arm: Arm, q) -> np.ndarray:
    """Tool tip position (2,) in the world frame, deflections included."""
    return body_rows(arm, q)[3].copy()


def tip_jacobian(arm: Arm, q) -> np.ndarray:
    """d x_tip / dq (2 x nq) = [J_rq_r, J_rq_f] of eq. 8 (in world coordinates)."""
    return body_rows(arm, q)[4].copy()


def tip_jacobian_by_links(arm: Arm, q) -> np.ndarray:
    """:func:`tip_jacobian` by the recursion over the links' tips alone (without the other
    body rows): ``J_(i+1) = J_i + R_i e2 tipY_i - w_i(l_i) R_i e1 a_i``."""
    q = np.asarray(q, float)
    alpha = arm.A @ q
    Jr = np.zeros((2, arm.nq))
    for i in range(arm.N):
        ca, sa = math.cos(alpha[i]), math.sin(alpha[i])
        f0 = arm.N + i * arm.n_e
        e = float(arm.phiL[i] @ q[f0:f0 + arm.n_e])
        Jr += np.outer([-sa, ca], arm.tipY[i]) - e * np.outer([ca, sa], arm.A[i])
    return Jr


def tip_jacobian_dot(arm: Arm, q, dq) -> np.ndarray:
    """d/dt of :func:`tip_jacobian` (2 x nq) (eq. 9)."""
    return body_rows(arm, q, dq)[5].copy()


def tip_velocity(arm: Arm, q, dq) -> np.ndarray:
    """Tool tip velocity (2,) in the world frame."""
    return tip_jacobian(arm, q) @ np.asarray(dq, float)


def generalized_tip_force(arm: Arm, q, F_tip) -> np.ndarray:
    """J_tip^T F_tip (nq,): the generalized force of a world-frame tip force (eq. 10)."""
    return tip_jacobian(arm, q).T @ np.asarray(F_tip, float)


# --------------------------------------------------------------------------------------
# Energies, strain, modes
# --------------------------------------------------------------------------------------

def kinetic_energy(arm: Arm, q, dq) -> float:
    """T = 1/2 q'^T M(q) q' (J)."""
    dq = np.asarray(dq, float)
    _, Jb, _, _, _, _ = body_rows(arm, q)
    v = Jb @ dq
    return 0.5 * float(v @ arm.W @ v)


def potential_energy(arm: Arm, q) -> float:
    """Elastic energy 1/2 q^T K q plus gravity energy (J; zero height at the base)."""
    q = np.asarray(q, float)
    V = 0.5 * float(q @ arm.K @ q)
    if arm.g != 0.0:
        Pb = body_rows(arm, q)[0]
        V += arm.g * float(arm.wg @ Pb)
    return V


def total_energy(arm: Arm, x) -> float:
    """T + V at the state x = [q; q']."""
    x = np.asarray(x, float)
    return kinetic_energy(arm, x[:arm.nq], x[arm.nq:]) + potential_energy(arm, x[:arm.nq])


def root_strain(arm: Arm, q) -> np.ndarray:
    """Bending strain at the root surface of each link, ``thick_i/2 * w_i''(0)`` (N,).

    Positive = tension on the surface on the -y side of the link frame (the side towards
    which a positive root curvature bends); what a strain gauge at the root measures."""
    q = np.asarray(q, float)
    qf = q[arm.N:].reshape(arm.N, arm.n_e)
    return 0.5 * arm.thick * np.sum(arm.ddphi0 * qf, axis=1)


def mode_frequencies(arm: Arm) -> np.ndarray:
    """Clamped-mass natural frequencies (Hz), ordered as q_f (link 1 mode 1, ...)."""
    return np.concatenate([md.omega for md in arm.modes]) / (2 * np.pi)


def mode_shape(arm: Arm, link: int, x, der: int = 0) -> np.ndarray:
    """phi_(link, j)^(der)(x) for j = 1..n_e (link is 0-based): shape x.shape + (n_e,)."""
    return arm.modes[link].eval(x, der)


def deflection(arm: Arm, q, link: int, x) -> np.ndarray:
    """w_link(x) (m) at abscissae x on link ``link`` (0-based)."""
    q = np.asarray(q, float)
    f0 = arm.N + link * arm.n_e
    return arm.modes[link].eval(x) @ q[f0:f0 + arm.n_e]
