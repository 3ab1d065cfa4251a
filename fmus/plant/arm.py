"""The arm as data: ``Arm``, the immutable precomputed model of a planar N-link flexible
arm, and its construction from link data (``build_chain``) or from the two-link record
(``build``): clamped-mass modes, the constant matrix A of the absolute angles
(alpha = A q), Gram matrices and first moments, K and D (eq. 7), the stacked body weights
W of eq. 6 and, for two links with two modes, the constants of the scalar path
(:mod:`.scalar`). Readme, "Kinematics" and "Kinetic energy, M and C".
"""
from __future__ import annotations

import dataclasses
from typing import Sequence

import numpy as np

from . import scalar
from ..params import plain
from .modes import Modes, clamped_mass_modes, gauss_legendre, n_gauss
from .params import G_ACC, LAB_ARM, PlantParams, validate


@dataclasses.dataclass(frozen=True)
class Arm:
    """Immutable, precomputed model of a planar N-link flexible arm.

    Build it with :func:`build` (two-link record) or :func:`build_chain` (N links).
    Arrays are read-only."""

    N: int
    n_e: int
    nq: int
    l: np.ndarray
    rho: np.ndarray
    EI: np.ndarray
    m_h: np.ndarray      # hub masses, hub i at r_i (m_h[0] at the base: no effect)
    J_h: np.ndarray
    J_m: np.ndarray
    thick: np.ndarray
    m_p: float
    J_p: float
    zeta: float
    g: float             # gravity acceleration along -x2 (0 = off)
    modes: tuple[Modes, ...]   # per link
    A: np.ndarray        # (N, nq): alpha = A q
    a_p: np.ndarray      # (nq,): payload angle row
    phiL: np.ndarray     # (N, n_e): phi_ij(l_i)
    dphiL: np.ndarray    # (N, n_e): phi'_ij(l_i)
    ddphi0: np.ndarray   # (N, n_e): phi''_ij(0)
    Gram: np.ndarray     # (N, 2+n_e, 2+n_e)
    mom: np.ndarray      # (N, 2+n_e): int rho b_k dx
    W: np.ndarray        # (nb, nb) weight of the stacked body rows
    wg: np.ndarray       # (nb,) gravity weights (on the x2 rows)
    K: np.ndarray        # (nq, nq)
    D: np.ndarray        # (nq, nq)
    q0: np.ndarray       # default initial q
    M_rot: np.ndarray    # (nq, nq) constant rotary-inertia part of M (hubs, payload, rotors)
    Yc: np.ndarray       # (N, 2+n_e, nq) constant rows [0, a_i, u_ij] of the link-frame form
    tipY: np.ndarray     # (N, nq) l_i a_i + sum_j phi_ij(l_i) u_ij
    m_pt: np.ndarray     # (N,) point mass at the tip of link i (hub i+1, or payload)
    # constants of the closed-form scalar path for N = 2, n_e = 2 (:func:`.scalar.constants`);
    # None for any other arm, which takes the reference N-link path
    scalar: scalar.Constants | None = None


def _ro(a):
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def build_chain(l: Sequence[float], rho: Sequence[float], EI: Sequence[float],
                m_h: Sequence[float], J_h: Sequence[float], m_p: float, J_p: float, *,
                J_m: Sequence[float] | None = None, thick: Sequence[float] | None = None,
                zeta: float = 0.0, gravity: bool = False, n_modes: int = 2,
                q_r0: Sequence[float] | None = None) -> Arm:
    """Precompute an N-link arm (N = len(l)).

    ``m_h[i]``, ``J_h[i]``: hub of joint i+1 (``m_h[0]`` sits at the fixed base).
    ``J_m[i]``: reflected rotor inertia on theta_(i+1) (default 0).
    ``thick[i]``: link thickness for the root strain (default 1 mm)."""
    N = len(l)
    l = np.asarray(l, float)
    rho = np.asarray(rho, float)
    EI = np.asarray(EI, float)
    m_h = np.asarray(m_h, float)
    J_h = np.asarray(J_h, float)
    J_m = np.zeros(N) if J_m is None else np.asarray(J_m, float)
    thick = np.full(N, 1e-3) if thick is None else np.asarray(thick, float)
    for name, arr in (("l", l), ("rho", rho), ("EI", EI)):
        if arr.shape != (N,) or not np.all(np.isfinite(arr)) or np.any(arr <= 0):
            raise ValueError(f"parameter {name} = {arr!r} must be {N} positive numbers")
    for name, arr in (("m_h", m_h), ("J_h", J_h), ("J_m", J_m)):
        if arr.shape != (N,) or not np.all(np.isfinite(arr)) or np.any(arr < 0):
            raise ValueError(f"parameter {name} = {arr!r} must be {N} numbers >= 0")
    if not (m_p >= 0 and J_p >= 0 and zeta >= 0):
        raise ValueError("parameters m_p, J_p, zeta must be >= 0")
    n_e = int(n_modes)
    if n_e < 1:
        raise ValueError("n_modes must be >= 1")
    nq = N + N * n_e

    # tip bodies of the clamped-mass problems: everything distal, arm extended
    modes = []
    for i in range(N):
        Mt = m_p
        Jt = J_p
        d = 0.0   # distance from the tip of link i (joint i+2 seen from it)
        for k in range(i + 1, N):
            Mt += m_h[k] + rho[k] * l[k]
            Jt += J_h[k] + m_h[k] * d ** 2 + rho[k] * ((d + l[k]) ** 3 - d ** 3) / 3.0
            d += l[k]
        Jt += m_p * d ** 2
        try:
            modes.append(clamped_mass_modes(l[i], rho[i], EI[i], Mt, Jt, n_e))
        except ValueError as exc:
            raise ValueError(f"the clamped-mass modes of link {i + 1} (l = {plain(l[i])} m, "
                             f"rho = {plain(rho[i])} kg/m, EI = {plain(EI[i])} N.m2) were not "
                             f"found: {exc}") from None

    phiL = np.array([md.eval(md.l) for md in modes])
    dphiL = np.array([md.eval(md.l, 1) for md in modes])
    ddphi0 = np.array([md.eval(0.0, 2) for md in modes])

    def fidx(i, j):
        return N + i * n_e + j

    A = np.zeros((N, nq))
    for i in range(N):
        if i > 0:
            A[i] = A[i - 1]
            for j in range(n_e):
                A[i, fidx(i - 1, j)] += dphiL[i - 1, j]
        A[i, i] += 1.0
    a_p = A[N - 1].copy()
    for j in range(n_e):
        a_p[fidx(N - 1, j)] += dphiL[N - 1, j]

    nk = 2 + n_e
    Gram = np.zeros((N, nk, nk))
    mom = np.zeros((N, nk))
    Kmat = np.zeros((nq, nq))
    Dmat = np.zeros((nq, nq))
    for i, md in enumerate(modes):
        xg, wg = gauss_legendre(n_gauss(md.lam[-1]) + 8, md.l)
        B = np.column_stack([np.ones_like(xg), xg, md.eval(xg)])
        Gram[i] = rho[i] * (B.T * wg) @ B
        mom[i] = rho[i] * wg @ B
        d2 = md.eval(xg, 2)
        sl = slice(fidx(i, 0), fidx(i, 0) + n_e)
        Kmat[sl, sl] = EI[i] * (d2.T * wg) @ d2
        # modal viscous damping 2 zeta omega_j m_j with unit modal mass m_j = 1
        Dmat[sl, sl] = np.diag(2.0 * zeta * md.omega)

    # stacked body rows: per link 2*nk rows (P_k, x1 and x2), then point masses
    # (hubs 2..N, payload: 2 rows each), then rotary rows (hubs 1..N, payload, rotors)
    npt = (N - 1) + 1
    nb = 2 * nk * N + 2 * npt + N + 1 + N
    W = np.zeros((nb, nb))
    wgv = np.zeros(nb)
    for i in range(N):
        o = 2 * nk * i
        W[o:o + 2 * nk, o:o + 2 * nk] = np.kron(Gram[i], np.eye(2))
        wgv[o + 1:o + 2 * nk:2] = mom[i]
    o = 2 * nk * N
    pm = list(m_h[1:]) + [m_p]
    for k, m in enumerate(pm):
        W[o + 2 * k, o + 2 * k] = W[o + 2 * k + 1, o + 2 * k + 1] = m
        wgv[o + 2 * k + 1] = m
    o += 2 * npt
    rot = list(J_h) + [J_p] + list(J_m)
    for k, Jr in enumerate(rot):
        W[o + k, o + k] = Jr

    M_rot = np.diag(np.concatenate([J_m, np.zeros(nq - N)]))
    for i in range(N):
        M_rot += J_h[i] * np.outer(A[i], A[i])
    M_rot += J_p * np.outer(a_p, a_p)
    Yc = np.zeros((N, nk, nq))
    tipY = np.zeros((N, nq))
    for i in range(N):
        Yc[i, 1] = A[i]
        tipY[i] = l[i] * A[i]
        for j in range(n_e):
            Yc[i, 2 + j, fidx(i, j)] = 1.0
            tipY[i, fidx(i, j)] += phiL[i, j]
    m_pt = np.array(list(m_h[1:]) + [m_p], float)

    q0 = np.zeros(nq)
    if q_r0 is not None:
        q0[:N] = q_r0
    g = G_ACC if gravity else 0.0
    consts = None
    if N == 2 and n_e == 2:
        consts = scalar.constants(l, phiL, dphiL, ddphi0, thick, Gram, mom, m_pt, A, M_rot,
                                  Kmat, Dmat, g)
    return Arm(N=N, n_e=n_e, nq=nq, l=_ro(l), rho=_ro(rho), EI=_ro(EI), m_h=_ro(m_h),
               J_h=_ro(J_h), J_m=_ro(J_m), thick=_ro(thick), m_p=float(m_p),
               J_p=float(J_p), zeta=float(zeta), g=g,
               modes=tuple(modes), A=_ro(A), a_p=_ro(a_p), phiL=_ro(phiL),
               dphiL=_ro(dphiL), ddphi0=_ro(ddphi0), Gram=_ro(Gram), mom=_ro(mom),
               W=_ro(W), wg=_ro(wgv), K=_ro(Kmat), D=_ro(Dmat), q0=_ro(q0),
               M_rot=_ro(M_rot), Yc=_ro(Yc), tipY=_ro(tipY), m_pt=_ro(m_pt), scalar=consts)


def build(p: PlantParams = None, n_modes: int = 2) -> Arm:
    """Validate a two-link record and precompute the arm."""
    if p is None:
        p = LAB_ARM
    validate(p)
    return build_chain([p.l1, p.l2], [p.rho1, p.rho2], [p.EI1, p.EI2],
                       [0.0, p.m_h2], [p.J_h1, p.J_h2], p.m_p, p.J_p,
                       J_m=[p.J_m1, p.J_m2], thick=[p.thick1, p.thick2], zeta=p.zeta,
                       gravity=bool(p.gravity), n_modes=n_modes,
                       q_r0=[p.q_r0_1, p.q_r0_2])
