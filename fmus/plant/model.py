"""Planar N-link flexible manipulator: pure numpy physics (paper eq. 6-7).

Closed-form Lagrangian model in the assumed-mode formulation of De Luca & Siciliano,
"Closed-form dynamic model of planar multilink lightweight robots", IEEE T-SMC 21(4),
1991, written here as

    M(q) q'' + C(q, q') q' + D q' + K q + G(q) = [tau; 0] + J_tip(q)^T F_tip     (eq. 6-7)

with q = [q_r; q_f]: q_r the N joint angles theta_i (rad), q_f the N*n_e modal
coordinates delta_ij (m kg^0.5: the modes have unit generalized mass), ordered link 1 mode 1,
link 1 mode 2, ..., link 2 mode 1, ...

Kinematics (conventions of De Luca & Siciliano)
------------------------------------------------
* absolute angle of the root frame of link i:
  ``alpha_i = alpha_(i-1) + w'_(i-1)(l_(i-1)) + theta_i`` (alpha_1 = theta_1); it is
  linear in q, ``alpha = A q`` with a constant matrix A (``arm.A``);
* a point at abscissa x on link i: ``p = r_i + R(alpha_i) [x; w_i(x)]`` with
  ``w_i(x) = sum_j phi_ij(x) delta_ij``; ``r_1 = 0``; ``r_(i+1) = p_i(l_i)``;
* hub i (mass m_h_i, inertia J_h_i) sits at r_i and rotates with alpha_i (hub 1 at the
  base does not translate); the payload (m_p, J_p) sits at the tip of link N and rotates
  with ``alpha_N + w'_N(l_N)``; an optional reflected rotor inertia J_m_i acts on the
  relative joint angle theta_i (it is added to M[i, i]).

Exact evaluation of M and C
---------------------------
Every point of link i is ``p(x) = sum_k b_k(x) P_k(q)`` with the basis
``b = [1, x, phi_i1(x), ..., phi_in_e(x)]`` and ``P = [r_i, R_i e1, R_i e2 delta_i1, ...]``.
With the constant Gram matrix ``G_kl = int rho b_k b_l dx`` (Gauss-Legendre, exact to
rounding) the kinetic energy of the link is ``1/2 q'^T (sum_kl G_kl J_k^T J_l) q'``
where ``J_k = dP_k/dq``. All bodies (link bases, point masses, rotary inertias) are
stacked into one "row" Jacobian ``Jb`` (nb x nq) with a constant symmetric weight
matrix ``W`` (nb x nb), so that

    M = Jb^T W Jb,   C = Jb^T W Jb',   Mdot - 2 C = Jb'^T W Jb - Jb^T W Jb'  (skew)

``C q'`` is the exact velocity-product term (d'Alembert: the generalized inertia force
of each particle is J^T (J q'' + J' q')); rotary inertias have constant rows (planar
motion), so they add to M only.

Mode shapes: clamped-mass modes
-------------------------------
Link i is taken clamped at its joint and loaded at its tip by everything distal, as a
rigid body of mass ``M_tip`` and inertia ``J_tip`` about the tip, for the *extended*
(straight) distal arm; the static moment of the distal body about the tip is neglected
in the mode computation (as De Luca & Siciliano). The shapes are
``phi = C1 (cosh bx - cos bx) + C2 (sinh bx - sin bx)`` with the tip conditions
``EI phi''' + w^2 M_tip phi = 0`` and ``EI phi'' - w^2 J_tip phi' = 0`` at x = l; the
roots ``b l`` of the frequency equation are bracketed on a fine grid and refined with
brentq. Each mode is normalized to unit generalized mass
``int rho phi^2 dx + M_tip phi(l)^2 + J_tip phi'(l)^2 = 1``, so that in the
clamped-mass problem the modal stiffness is ``omega_j^2`` (1/s^2; delta in m kg^0.5).
These modes only span the deflection: the dynamics above is exact for the assumed field,
whatever the actual distal configuration.

Only numpy and scipy; only relative imports (the build bundles this tree).
"""
from __future__ import annotations

import dataclasses
import math
from typing import Sequence

import numpy as np
from scipy.optimize import brentq

from ..params import param, check

# --------------------------------------------------------------------------------------
# Parameter records
# --------------------------------------------------------------------------------------

# The defaults of the record are LAB_ARM, the default lab arm of the deburring scenarios.
# No published two-link flexible arm with reach >= 1.1 m and a complete parameter set was
# found; it is built from a chosen, documented geometry, handbook aluminium data and a
# published servo / harmonic-drive table (sources per field below).
_AL = "aluminium 6061-T6 handbook data (ASM Handbook vol. 2): E = 68.9 GPa, 2700 kg/m3"
_ROBOMECH = ("Njeri, Sasaki & Matsushita, ROBOMECH J. 5:28 (2018), Table 2: servo T511-012EL8 "
             "rotor 3.7e-5 kg m2, mass 0.95 kg; harmonic drive CSF-17-100 7.9e-6 kg m2")
_E_AL = 68.9e9
_RHO_AL = 2700.0
_B1, _H1 = 0.050, 0.010     # link 1 strip: 50 mm high (vertical), 10 mm thick (in plane)
_B2, _H2 = 0.040, 0.008     # link 2 strip: 40 mm high, 8 mm thick
_J_ROT = 3.7e-5 + 7.9e-6    # rotor + harmonic-drive inertia at the motor shaft (kg m2)
_GEO = "chosen: l1 = l2 = 0.6 m, reach 1.2 m (edges x1 = 0.85 and 0.96 m reachable bent)"


@dataclasses.dataclass(frozen=True)
class PlantParams:
    """Flat parameter record of the two-link flexible arm (the FMU contract).

    Defaults: LAB_ARM. ``REFERENCE_DE_LUCA`` is De Luca & Siciliano's example."""

    l1: float = param(0.6, "m", "length of link 1", source=_GEO, lo=0.0, lo_open=True)
    l2: float = param(0.6, "m", "length of link 2", source=_GEO, lo=0.0, lo_open=True)
    rho1: float = param(_RHO_AL * _B1 * _H1, "kg/m", "linear mass density of link 1",
                        source=f"{_AL}; 50 x 10 mm strip (chosen)", lo=0.0, lo_open=True)
    rho2: float = param(_RHO_AL * _B2 * _H2, "kg/m", "linear mass density of link 2",
                        source=f"{_AL}; 40 x 8 mm strip (chosen)", lo=0.0, lo_open=True)
    EI1: float = param(_E_AL * _B1 * _H1 ** 3 / 12.0, "N.m2", "flexural rigidity of link 1",
                       source=f"{_AL}; 50 x 10 mm strip, in-plane I = b h^3/12",
                       lo=0.0, lo_open=True)
    EI2: float = param(_E_AL * _B2 * _H2 ** 3 / 12.0, "N.m2", "flexural rigidity of link 2",
                       source=f"{_AL}; 40 x 8 mm strip, in-plane I = b h^3/12",
                       lo=0.0, lo_open=True)
    m_h2: float = param(1.3, "kg", "mass of hub 2 (elbow drive), at the tip of link 1",
                        source=f"0.95 kg motor ({_ROBOMECH}) + 0.35 kg gear and clamps (chosen)",
                        lo=0.0)
    J_h1: float = param(2.5e-4, "kg.m2", "inertia of hub 1, rotating with link 1's root frame",
                        source="chosen: 0.3 kg clamp at 40 mm radius", lo=0.0)
    J_h2: float = param(1.0e-3, "kg.m2", "inertia of hub 2, rotating with link 2's root frame",
                        source="chosen: 1.3 kg drive and clamp, radius 40 mm, m r^2/2", lo=0.0)
    m_p: float = param(0.5, "kg", "payload (tool) mass at the tip of link 2",
                       source="chosen: small spindle with grinding wheel", lo=0.0)
    J_p: float = param(2.0e-4, "kg.m2", "payload (tool) inertia about the tip of link 2",
                       source="chosen: 0.5 kg cylinder of radius 28 mm", lo=0.0)
    zeta: float = param(0.01, "1", "modal viscous damping ratio of every flexible mode",
                        source="chosen: typical of bolted aluminium strips (0.5-2 %)", lo=0.0)
    q_r0_1: float = param(-0.8411, "rad", "initial angle of joint 1",
                          source="chosen: tip at (0.80, 0.00) m, 5 cm before the 0.85 m edge")
    q_r0_2: float = param(1.6821, "rad", "initial angle of joint 2 (relative to link 1's tip)",
                          source="chosen: tip at (0.80, 0.00) m, elbow up")
    thick1: float = param(_H1, "m", "thickness of link 1 in the bending plane (for strain)",
                          source="chosen geometry (10 mm)", lo=0.0, lo_open=True)
    thick2: float = param(_H2, "m", "thickness of link 2 in the bending plane (for strain)",
                          source="chosen geometry (8 mm)", lo=0.0, lo_open=True)
    J_m1: float = param(128 ** 2 * _J_ROT, "kg.m2",
                        "reflected rotor inertia of drive 1, n^2 J_rotor, on theta_1",
                        source=f"128^2 x (rotor + gear) of {_ROBOMECH}; 128:1 as the paper's arm",
                        lo=0.0)
    J_m2: float = param(100 ** 2 * _J_ROT, "kg.m2",
                        "reflected rotor inertia of drive 2, n^2 J_rotor, on theta_2",
                        source=f"100^2 x (rotor + gear) of {_ROBOMECH}; 100:1 as the paper's arm",
                        lo=0.0)
    gravity: int = param(0, "1", "1: gravity 9.81 m/s2 along -x2; 0: none",
                         source="paper: gravity neglected (arm in a horizontal plane)",
                         lo=0, hi=1)


#: the default lab arm (the record's defaults)
LAB_ARM = PlantParams()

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
)

REFERENCE_SOURCE = ("De Luca & Siciliano, IEEE T-SMC 21(4):826-839, 1991, numerical example "
                    "(the issue's reference set); zeta, thickness, rotor inertia and initial "
                    "angles are not part of it")
#: De Luca & Siciliano's reference example, exactly
REFERENCE_DE_LUCA = PlantParams(l1=0.5, l2=0.5, rho1=0.2, rho2=0.2, EI1=1.0, EI2=1.0,
                                m_h2=1.0, J_h1=0.1, J_h2=0.1, m_p=0.1, J_p=0.0005, zeta=0.0,
                                q_r0_1=0.0, q_r0_2=0.0, thick1=0.001, thick2=0.001,
                                J_m1=0.0, J_m2=0.0, gravity=0)

G_ACC = 9.81  # m/s2


def validate(p: PlantParams) -> None:
    """Range check of every field (``params.check``) plus geometric checks.

    Raises ``ValueError`` naming the parameter."""
    check(p)
    for name in ("gravity",):
        v = getattr(p, name)
        if v not in (0, 1):
            raise ValueError(f"parameter {name} = {v!r} must be 0 or 1")
    for i in (1, 2):
        if getattr(p, f"thick{i}") >= getattr(p, f"l{i}"):
            raise ValueError(f"parameter thick{i} = {getattr(p, f'thick{i}')!r} m must be "
                             f"smaller than l{i} (slender beam)")


# --------------------------------------------------------------------------------------
# Clamped-mass modes of one link
# --------------------------------------------------------------------------------------

def frequency_function(lam, mbar: float, jbar: float):
    """Frequency equation of a clamped beam with a tip body, divided by cosh(lam).

    ``lam = b l``, ``mbar = M_tip / (rho l)``, ``jbar = J_tip / (rho l^3)``. Its roots are
    the eigenvalues b l. It is ``f / cosh`` with
    ``f = 1 + c ch + mbar lam (c sh - s ch) - jbar lam^3 (s ch + c sh)
    + mbar jbar lam^4 (1 - c ch)`` (expanded determinant of the two tip conditions,
    derived in the readme), bounded for large lam."""
    lam = np.asarray(lam, dtype=float)
    c, s = np.cos(lam), np.sin(lam)
    th = np.tanh(lam)
    ich = 1.0 / np.cosh(lam)
    mu = mbar * lam
    nu = jbar * lam ** 3
    return ich + c + mu * (c * th - s) - nu * (s + c * th) + mu * nu * (ich - c)


def clamped_mass_roots(n: int, mbar: float, jbar: float, dlam: float = 2e-3) -> np.ndarray:
    """The first ``n`` roots b l of :func:`frequency_function`, by bracketing on a grid of
    step ``dlam`` and brentq (xtol 1e-15)."""
    roots: list[float] = []
    lo = 1e-9
    while len(roots) < n:
        grid = np.arange(lo, lo + 20.0 + 1e-12, dlam)
        f = frequency_function(grid, mbar, jbar)
        idx = np.nonzero(np.sign(f[:-1]) * np.sign(f[1:]) <= 0)[0]
        for k in idx:
            a, b = grid[k], grid[k + 1]
            if f[k] == 0.0:
                r = a
            else:
                r = brentq(frequency_function, a, b, args=(mbar, jbar), xtol=1e-15,
                           rtol=4 * np.finfo(float).eps, maxiter=200)
            if not roots or r - roots[-1] > 1e-9:
                roots.append(r)
            if len(roots) == n:
                break
        lo = grid[-1]
    return np.array(roots)


@dataclasses.dataclass(frozen=True)
class Modes:
    """Clamped-mass mode shapes of one link (unit generalized mass).

    ``phi_j(x) = S_j/2 e^{b_j x} + D_j/2 e^{-b_j x} - C1_j cos b_j x - C2_j sin b_j x``,
    the numerically stable form of ``C1 (cosh - cos) + C2 (sinh - sin)`` with
    ``S = C1 + C2``, ``D = C1 - C2`` computed without cancellation."""

    l: float
    rho: float
    EI: float
    M_tip: float
    J_tip: float
    lam: np.ndarray    # b_j l
    beta: np.ndarray   # b_j (1/m)
    omega: np.ndarray  # clamped-mass natural frequencies (rad/s)
    C1: np.ndarray
    C2: np.ndarray
    S: np.ndarray
    D: np.ndarray

    def eval(self, x, der: int = 0) -> np.ndarray:
        """``phi_j^(der)(x)`` for all modes: array of shape ``x.shape + (n_e,)``."""
        x = np.asarray(x, dtype=float)[..., None]
        b = self.beta
        bx = b * x
        # exp(b x) is large only where S is correspondingly small (S ~ e^{-b l})
        E = 0.5 * self.S * np.exp(bx)
        e = 0.5 * self.D * np.exp(-bx)
        c, s = np.cos(bx), np.sin(bx)
        if der == 0:
            v = E + e - self.C1 * c - self.C2 * s
        elif der == 1:
            v = E - e + self.C1 * s - self.C2 * c
        elif der == 2:
            v = E + e + self.C1 * c + self.C2 * s
        elif der == 3:
            v = E - e - self.C1 * s + self.C2 * c
        else:
            raise ValueError("der must be 0..3")
        return v * b ** der


def _gauss(n: int, l: float):
    xg, wg = np.polynomial.legendre.leggauss(n)
    return 0.5 * l * (xg + 1.0), 0.5 * l * wg


def _n_gauss(lam_max: float) -> int:
    return int(60 + 6 * math.ceil(lam_max))


def clamped_mass_modes(l: float, rho: float, EI: float, M_tip: float, J_tip: float,
                       n: int) -> Modes:
    """The first ``n`` clamped-mass modes of a uniform Euler-Bernoulli link, normalized to
    unit generalized mass ``int rho phi^2 + M_tip phi(l)^2 + J_tip phi'(l)^2 = 1``."""
    mbar = M_tip / (rho * l)
    jbar = J_tip / (rho * l ** 3)
    lam = clamped_mass_roots(n, mbar, jbar)
    beta = lam / l
    mu = mbar * lam
    # coefficients from the shear condition, scaled by 2 e^{-lam}: C1 = B', C2 = -A'
    e1 = np.exp(-lam)
    e2 = e1 * e1
    c, s = np.cos(lam), np.sin(lam)
    Bp = (1 + e2) + 2 * c * e1 + mu * (1 - e2 - 2 * s * e1)
    Ap = (1 - e2) - 2 * s * e1 + mu * (1 + e2 - 2 * c * e1)
    C1, C2 = Bp, -Ap
    S = 2 * e2 + 2 * (c + s) * e1 + mu * (-2 * e2 + 2 * (c - s) * e1)   # = C1 + C2
    D = C1 - C2
    md = Modes(l, rho, EI, M_tip, J_tip, lam, beta, np.zeros(n), C1, C2, S, D)
    xg, wg = _gauss(_n_gauss(lam[-1]), l)
    ph = md.eval(xg)
    m = rho * (wg @ ph ** 2) + M_tip * md.eval(l) ** 2 + J_tip * md.eval(l, 1) ** 2
    k = 1.0 / np.sqrt(m)
    omega = np.sqrt(EI / rho) * beta ** 2
    return Modes(l, rho, EI, M_tip, J_tip, lam, beta, omega, C1 * k, C2 * k, S * k, D * k)


# --------------------------------------------------------------------------------------
# The arm
# --------------------------------------------------------------------------------------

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
    modes: tuple         # Modes per link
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
    Yc: np.ndarray       # (N, 2+n_e, nq) constant rows [0, a_i, u_ij] of the fast path
    tipY: np.ndarray     # (N, nq) l_i a_i + sum_j phi_ij(l_i) u_ij
    m_pt: np.ndarray     # (N,) point mass at the tip of link i (hub i+1, or payload)
    # constants of the closed-form scalar path for N = 2, n_e = 2 (:func:`_fast22_constants`);
    # None for any other arm, which takes the generic N-link path
    fast: tuple | None = None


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
        modes.append(clamped_mass_modes(l[i], rho[i], EI[i], Mt, Jt, n_e))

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
        xg, wg = _gauss(_n_gauss(md.lam[-1]) + 8, md.l)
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
    fast = None
    if N == 2 and n_e == 2:
        fast = _fast22_constants(l, phiL, dphiL, ddphi0, thick, Gram, mom, m_pt, A, M_rot,
                                 Kmat, Dmat, g)
    return Arm(N=N, n_e=n_e, nq=nq, l=_ro(l), rho=_ro(rho), EI=_ro(EI), m_h=_ro(m_h),
               J_h=_ro(J_h), J_m=_ro(J_m), thick=_ro(thick), m_p=float(m_p),
               J_p=float(J_p), zeta=float(zeta), g=g,
               modes=tuple(modes), A=_ro(A), a_p=_ro(a_p), phiL=_ro(phiL),
               dphiL=_ro(dphiL), ddphi0=_ro(ddphi0), Gram=_ro(Gram), mom=_ro(mom),
               W=_ro(W), wg=_ro(wgv), K=_ro(Kmat), D=_ro(Dmat), q0=_ro(q0),
               M_rot=_ro(M_rot), Yc=_ro(Yc), tipY=_ro(tipY), m_pt=_ro(m_pt), fast=fast)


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


# --------------------------------------------------------------------------------------
# Kinematics of all bodies
# --------------------------------------------------------------------------------------

def _bodies(arm: Arm, q, dq=None):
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


def _m_and_h(arm: Arm, q, dq, want_h: bool = True):
    """Fast evaluation of M(q) and h = C(q, q') q' + G(q), in each link's own frame.

    With V_k = R_i^T J_k: V_1 = R^T J_(r_i), V_x = [0; a_i], V_j = [-delta_j a_i; u_j], so
    the link's contribution is ``X^T G X + Y^T G Y`` (X, Y: the two rows of all V_k) and
    ``X^T G bx + Y^T G by`` with ``b_k = R^T J_k' q'``: b_1 = R^T a_(r_i),
    b_x = [-w^2; 0], b_j = [-2 w delta_j'; -w^2 delta_j]. Equal to the stacked form of
    :func:`_bodies` (tested); rotary inertias contribute the constant ``arm.M_rot``."""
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
# Closed-form scalar path: two links, two modes each (the FMU's arm)
# --------------------------------------------------------------------------------------
#
# For N = 2, n_e = 2 the link-frame form of _m_and_h collapses to a few dozen scalar
# products (see the readme, "Fast path"). Coordinates q = [t1, t2, d11, d12, d21, d22].
#
# * Point masses are folded into the Gram matrix of the link that carries them: a point
#   at abscissa l of link i is the combination b(l) = [1, l, phi_i1(l), phi_i2(l)] of
#   that link's P_k, so hub 2 adds m_h2 bL1 bL1^T to link 1's Gram ("G1") and the
#   payload m_p bL2 bL2^T to link 2's ("G2"); the same for the first moments (gravity).
# * Link 1 (its root r_1 = 0 is fixed): only the terms d1^T G1ff d1 (on M[0, 0]),
#   2 w1 d1^T G1ff d1' (Coriolis, h[0]) and -w1^2 G1ff d1 (centrifugal, h[2:4]) vary.
# * Link 2, in its own frame, rotated by beta = alpha_2 - alpha_1 = t2 + phi1'(l1) . d1
#   against link 1's: every Jacobian row lies in the span of five constant vectors,
#   the rows of B = [e_t1; t_1; a_2; e_d21; e_d22] with t_1 = l1 e_t1 + phi1(l1) . e_d1
#   (the tip of link 1 in link 1's frame, y row) and a_2 = A[1] (alpha_2 = a_2 q). So
#   M_link2 = B^T Q B and h_link2 = B^T z with a 5 x 5 Q and a 5-vector z of scalars;
#   only 8 entries of Q depend on q. Tip force and gravity enter z the same way.
# * M q'' = r is solved by an unrolled Cholesky factorization (M is SPD), in the order
#   (d21, d22, t1, t2, d11, d12): link 2's modal block M[4:6, 4:6] and M[1, 4:6] are
#   constant, so the first two columns of the factor on those rows are precomputed.
# Everything constant (M_rot, the constant parts of both links' M, K, D, the constant
# part of the factor) is in arm.fast; the functions take and return Python floats.


def _fast22_constants(l, phiL, dphiL, ddphi0, thick, Gram, mom, m_pt, A, M_rot, K, D, g):
    """Constants of the scalar two-link, two-mode path (tuples of floats), or None if the
    arm does not have its structure (damping not modal-diagonal)."""
    if np.any(D - np.diag(np.diag(D))):
        return None
    l1, l2 = (float(v) for v in l)
    p1, p2 = (float(v) for v in phiL[0])
    P1, P2 = (float(v) for v in phiL[1])
    s1, s2 = (float(v) for v in dphiL[0])
    bL1 = np.array([1.0, l1, p1, p2])
    bL2 = np.array([1.0, l2, P1, P2])
    G1 = Gram[0] + m_pt[0] * np.outer(bL1, bL1)
    G2 = Gram[1] + m_pt[1] * np.outer(bL2, bL2)
    G1 = 0.5 * (G1 + G1.T)
    G2 = 0.5 * (G2 + G2.T)
    mo1 = mom[0] + m_pt[0] * bL1
    mo2 = mom[1] + m_pt[1] * bL2
    # constant part of M: rotary inertias, link 1 at zero deflection, link 2's constant Q
    Y1 = np.zeros((4, 6))
    Y1[1, 0] = Y1[2, 2] = Y1[3, 3] = 1.0
    B = np.zeros((5, 6))
    B[0, 0] = 1.0
    B[1, [0, 2, 3]] = l1, p1, p2
    B[2] = A[1]
    B[3, 4] = B[4, 5] = 1.0
    Qc = np.zeros((5, 5))
    Qc[1, 1] = G2[0, 0]
    Qc[2, 2:5] = Qc[2:5, 2] = G2[1, 1:4]
    Qc[3:5, 3:5] = G2[2:4, 2:4]
    Mc = M_rot + Y1.T @ G1 @ Y1 + B.T @ Qc @ B
    Mc = 0.5 * (Mc + Mc.T)
    ck = (l1, l2, p1, p2, P1, P2, s1, s2,
          l1 * s1 + p1, l1 * s2 + p2, p1 * s2 + s1 * p2, s1 * s1, s1 * s2, s2 * s2,
          G1[2, 2], G1[2, 3], G1[3, 3],
          G2[0, 0], G2[0, 1], G2[0, 2], G2[0, 3], G2[2, 2], G2[2, 3], G2[3, 3], mo1[1], mo1[2], mo1[3], mo2[0], mo2[1], mo2[2], mo2[3], g)
    cm = tuple(Mc[i, j] for i in range(6) for j in range(i, 6))
    cs = (K[2, 2], K[2, 3], K[3, 2], K[3, 3], K[4, 4], K[4, 5], K[5, 4], K[5, 5],
          D[2, 2], D[3, 3], D[4, 4], D[5, 5])
    cr = (0.5 * thick[0], ddphi0[0, 0], ddphi0[0, 1], 0.5 * thick[1], ddphi0[1, 0],
          ddphi0[1, 1])
    # Cholesky factor of M in the order (d21, d22, t1, t2, d11, d12): its first two
    # columns on the rows d21, d22, t2 are constant (M[4:6, 4:6] and M[1, 4:6] are)
    L44 = math.sqrt(Mc[4, 4])
    L54 = Mc[4, 5] / L44
    L55 = math.sqrt(Mc[5, 5] - L54 * L54)
    L14 = Mc[1, 4] / L44
    L15 = (Mc[1, 5] - L14 * L54) / L55
    cl = (1.0 / L44, L54, 1.0 / L55, L14, L15, L14 * L14 + L15 * L15)
    return tuple(tuple(float(v) for v in c) for c in (ck, cm, cs, cr, cl))


def _dyn22(fast, q, dq, F0, F1, tau=None):
    """Two links, two modes, in scalars (q, q': 6 floats each; F_tip = (F0, F1)).

    Without ``tau``: M(q) (upper triangle, row by row: 21 numbers) and
    C(q, q') q' + G(q) - J^T F (6 numbers). With ``tau = (tau0, tau1)``: q'' (6 numbers)
    from M q'' = [tau; 0] - (C q' + G - J^T F) - D q' - K q, by Cholesky, M = L L^T, in
    the order (d21, d22, t1, t2, d11, d12): link 2's modal block M[4:6, 4:6] and
    M[1, 4:6] are constant, so are L's first two columns on those rows (``cl``); what
    remains is the factor of the Schur complement of that block."""
    ck, cm, cs, _, cl = fast
    (l1, l2, p1, p2, P1, P2, s1, s2, c02, c03, c23, s11, s12, s22, a22, a23, a33,
     G00, G01, G02, G03, G22, G23, G33, n1, n2, n3, o0, o1, o2, o3, g) = ck
    t1, t2, d11, d12, d21, d22 = q
    w1, w12, v11, v12, v21, v22 = dq
    if math.isinf(t1):                  # as math.cos(t1) on the generic path (t1 may not
        raise ValueError("math domain error")   # enter below: no gravity, no tip force)
    e1 = p1 * d11 + p2 * d12            # deflection at the tip of link 1
    be = t2 + s1 * d11 + s2 * d12       # beta = alpha_2 - alpha_1
    cb = math.cos(be)
    sb = math.sin(be)
    # --- M: link 1's variable term and the 8 variable entries of link 2's Q
    u1 = a22 * d11 + a23 * d12          # G1ff d1
    u2 = a23 * d11 + a33 * d12
    g2 = G02 * d21 + G03 * d22
    q00 = G00 * e1 * e1
    q02 = e1 * (G01 * sb + g2 * cb)
    q12 = G01 * cb - g2 * sb
    q03 = G02 * sb * e1
    q13 = G02 * cb
    q04 = G03 * sb * e1
    q14 = G03 * cb
    f1 = G22 * d21 + G23 * d22          # G2ff d2
    f2 = G23 * d21 + G33 * d22
    q22 = d21 * f1 + d22 * f2
    qa = q22 + q02
    (M00, M01, M02, M03, M04, M05, M11, M12, M13, M14, M15, M22, M23, M24, M25,
     M33, M34, M35, M44, M45, M55) = cm
    m00 = M00 + d11 * u1 + d12 * u2 + q00 + qa + q02 + 2.0 * l1 * q12
    m01 = M01 + qa + l1 * q12
    m02 = M02 + qa * s1 + q12 * c02
    m03 = M03 + qa * s2 + q12 * c03
    m04 = M04 + q03 + l1 * q13
    m05 = M05 + q04 + l1 * q14
    m11 = M11 + q22
    m12 = M12 + q22 * s1 + q12 * p1
    m13 = M13 + q22 * s2 + q12 * p2
    m22 = M22 + q22 * s11 + 2.0 * q12 * p1 * s1
    m23 = M23 + q22 * s12 + q12 * c23
    m24 = M24 + q13 * p1
    m25 = M25 + q14 * p1
    m33 = M33 + q22 * s22 + 2.0 * q12 * p2 * s2
    m34 = M34 + q13 * p2
    m35 = M35 + q14 * p2
    # --- velocity products: link 1 (Coriolis and centrifugal terms of its modes)
    w2 = w1 + w12 + s1 * v11 + s2 * v12   # alpha_2'
    w1s = w1 * w1
    w2s = w2 * w2
    h0 = 2.0 * w1 * (u1 * v11 + u2 * v12)
    h2 = -w1s * u1
    h3 = -w1s * u2
    # link 2: b = R_2^T J_k' q' (x and y rows), its base accelerating with link 1's tip
    arx = -l1 * w1s - 2.0 * w1 * (p1 * v11 + p2 * v12)
    ary = -w1s * e1
    bx0 = cb * arx + sb * ary
    by0 = cb * ary - sb * arx
    # with bx = [bx0, -w2^2, -2 w2 d2'], by = [by0, 0, -w2^2 d2] (link 2's own rotation)
    gx0 = G00 * bx0 - G01 * w2s - 2.0 * w2 * (G02 * v21 + G03 * v22)     # (G2 bx)_0
    gy0 = G00 * by0 - w2s * g2                                         # (G2 by)_0
    z0 = e1 * (sb * gy0 - cb * gx0)       # h_link2 = B^T z
    z1 = sb * gx0 + cb * gy0
    # (G2 by)_1 - d2 . (G2 bx)_2:3; the -w2^2 terms cancel (G2 symmetric): what stays is
    # link 2's Coriolis term 2 w2 d2^T G2ff d2' and the coupling with its base
    z2 = G01 * by0 - g2 * bx0 + 2.0 * w2 * (f1 * v21 + f2 * v22)
    z3 = G02 * by0 - w2s * f1             # (G2 by)_2:3: centrifugal on link 2's modes
    z4 = G03 * by0 - w2s * f2
    # --- tip force (-J^T F) and gravity, both in link 2's frame
    if g or F0 or F1:
        al2 = t1 + be
        ca2 = math.cos(al2)
        sa2 = math.sin(al2)
        fx = ca2 * F0 + sa2 * F1
        fy = ca2 * F1 - sa2 * F0
        e2 = P1 * d21 + P2 * d22
        gs = g * sa2
        gc = g * ca2
        hx = fx - o0 * gs
        hy = fy - o0 * gc
        z0 += e1 * (cb * hx - sb * hy)
        z1 -= sb * hx + cb * hy
        z2 += e2 * fx - l2 * fy + gc * o1 - gs * (o2 * d21 + o3 * d22)
        z3 += gc * o2 - P1 * fy
        z4 += gc * o3 - P2 * fy
        if g:
            ca1 = math.cos(t1)
            sa1 = math.sin(t1)
            h0 += g * (ca1 * n1 - sa1 * (n2 * d11 + n3 * d12))
            h2 += g * ca1 * n2
            h3 += g * ca1 * n3
    h0 += z0 + l1 * z1 + z2               # B^T z, plus link 1's terms
    h2 += p1 * z1 + s1 * z2
    h3 += p2 * z1 + s2 * z2
    if tau is None:
        return (m00, m01, m02, m03, m04, m05, m11, m12, m13, M14, M15, m22, m23, m24, m25,
                m33, m34, m35, M44, M45, M55, h0, z2, h2, h3, z3, z4)
    # --- q'': right-hand side, then the Cholesky solve
    k22, k23, k32, k33, k44, k45, k54, k55, D2, D3, D4, D5 = cs
    i4, L54, i5, L14, L15, S11 = cl
    h1, h4, h5 = z2, z3, z4
    r0 = tau[0] - h0
    r1 = tau[1] - h1
    r2 = -h2 - D2 * v11 - (k22 * d11 + k23 * d12)
    r3 = -h3 - D3 * v12 - (k32 * d11 + k33 * d12)
    r4 = -h4 - D4 * v21 - (k44 * d21 + k45 * d22)
    r5 = -h5 - D5 * v22 - (k54 * d21 + k55 * d22)
    # the first two columns of L on the rows t1, d11, d12 (row t2: constant)
    L04 = m04 * i4
    L05 = (m05 - L04 * L54) * i5
    L24 = m24 * i4
    L25 = (m25 - L24 * L54) * i5
    L34 = m34 * i4
    L35 = (m35 - L34 * L54) * i5
    # the factor a of the Schur complement M[:4, :4] - L[:4, 4:] L[:4, 4:]^T
    sqrt = math.sqrt
    a00 = sqrt(m00 - L04 * L04 - L05 * L05)
    j0 = 1.0 / a00
    a10 = (m01 - L04 * L14 - L05 * L15) * j0
    a20 = (m02 - L04 * L24 - L05 * L25) * j0
    a30 = (m03 - L04 * L34 - L05 * L35) * j0
    a11 = sqrt(m11 - S11 - a10 * a10)
    j1 = 1.0 / a11
    a21 = (m12 - L14 * L24 - L15 * L25 - a20 * a10) * j1
    a31 = (m13 - L14 * L34 - L15 * L35 - a30 * a10) * j1
    a22 = sqrt(m22 - L24 * L24 - L25 * L25 - a20 * a20 - a21 * a21)
    j2 = 1.0 / a22
    a32 = (m23 - L24 * L34 - L25 * L35 - a30 * a20 - a31 * a21) * j2
    a33 = sqrt(m33 - L34 * L34 - L35 * L35 - a30 * a30 - a31 * a31 - a32 * a32)
    j3 = 1.0 / a33
    # forward substitution L y = r, back substitution L^T x = y
    y4 = r4 * i4
    y5 = (r5 - L54 * y4) * i5
    y0 = (r0 - L04 * y4 - L05 * y5) * j0
    y1 = (r1 - L14 * y4 - L15 * y5 - a10 * y0) * j1
    y2 = (r2 - L24 * y4 - L25 * y5 - a20 * y0 - a21 * y1) * j2
    y3 = (r3 - L34 * y4 - L35 * y5 - a30 * y0 - a31 * y1 - a32 * y2) * j3
    x3 = y3 * j3
    x2 = (y2 - a32 * x3) * j2
    x1 = (y1 - a21 * x2 - a31 * x3) * j1
    x0 = (y0 - a10 * x1 - a20 * x2 - a30 * x3) * j0
    x5 = (y5 - L05 * x0 - L15 * x1 - L25 * x2 - L35 * x3) * i5
    x4 = (y4 - L54 * x5 - L04 * x0 - L14 * x1 - L24 * x2 - L34 * x3) * i4
    return x0, x1, x2, x3, x4, x5


def _tip22(ck, q, dq=None):
    """Tip position (x, y) and, with dq, tip velocity (vx, vy), world frame, in scalars."""
    l1, l2, p1, p2, P1, P2, s1, s2 = ck[:8]
    t1, t2, d11, d12, d21, d22 = q
    e1 = p1 * d11 + p2 * d12
    e2 = P1 * d21 + P2 * d22
    al2 = t1 + (t2 + s1 * d11 + s2 * d12)
    ca1 = math.cos(t1)
    sa1 = math.sin(t1)
    ca2 = math.cos(al2)
    sa2 = math.sin(al2)
    x = ca1 * l1 - sa1 * e1 + ca2 * l2 - sa2 * e2
    y = sa1 * l1 + ca1 * e1 + sa2 * l2 + ca2 * e2
    if dq is None:
        return x, y
    w1, w12, v11, v12, v21, v22 = dq
    w2 = w1 + w12 + s1 * v11 + s2 * v12
    # link-frame velocities: of link 1's tip in frame 1, of link 2's tip relative to it
    ux = -w1 * e1
    uy = w1 * l1 + p1 * v11 + p2 * v12
    vx = -w2 * e2
    vy = w2 * l2 + P1 * v21 + P2 * v22
    return (x, y, ca1 * ux - sa1 * uy + ca2 * vx - sa2 * vy,
            sa1 * ux + ca1 * uy + sa2 * vx + ca2 * vy)


def _tip_rows22(ck, ca2, sa2, cx, cy) -> np.ndarray:
    """World rows R_2 [Jx; Jy] (2 x 6) from link-2-frame rows given by their coefficients on
    B's rows (e_t1, t_1, a_2) and on e_d21, e_d22: ``cx``, ``cy`` (5 floats each)."""
    l1, _, p1, p2, _, _, s1, s2 = ck[:8]
    x0, x1, x2, x3, x4 = cx
    y0, y1, y2, y3, y4 = cy
    jx = (x0 + l1 * x1 + x2, x2, p1 * x1 + s1 * x2, p2 * x1 + s2 * x2, x3, x4)
    jy = (y0 + l1 * y1 + y2, y2, p1 * y1 + s1 * y2, p2 * y1 + s2 * y2, y3, y4)
    return np.array([[ca2 * a - sa2 * b for a, b in zip(jx, jy)],
                     [sa2 * a + ca2 * b for a, b in zip(jx, jy)]])


def _tip_jacobian22(ck, q, dq=None) -> np.ndarray:
    """d x_tip / dq (2 x 6), world frame, or with dq its time derivative.

    In link 2's frame ``Jx = -cos(beta) e1 e_t1 + sin(beta) t_1 - e2 a_2`` and
    ``Jy = sin(beta) e1 e_t1 + cos(beta) t_1 + l2 a_2 + phi2(l2) . e_d2`` (e1, e2: the tips'
    deflections); the world rows are R_2 [Jx; Jy], and their rate
    ``R_2 ([Jx'; Jy'] + w2 [-Jy; Jx])``."""
    l1, l2, p1, p2, P1, P2, s1, s2 = ck[:8]
    t1, t2, d11, d12, d21, d22 = q
    e1 = p1 * d11 + p2 * d12
    e2 = P1 * d21 + P2 * d22
    be = t2 + s1 * d11 + s2 * d12
    cb = math.cos(be)
    sb = math.sin(be)
    al2 = t1 + be
    ca2 = math.cos(al2)
    sa2 = math.sin(al2)
    if dq is None:
        return _tip_rows22(ck, ca2, sa2, (-cb * e1, sb, -e2, 0.0, 0.0),
                           (sb * e1, cb, l2, P1, P2))
    w1, w12, v11, v12, v21, v22 = dq
    bd = w12 + s1 * v11 + s2 * v12      # beta'
    w2 = w1 + bd
    de1 = p1 * v11 + p2 * v12
    de2 = P1 * v21 + P2 * v22
    return _tip_rows22(ck, ca2, sa2,
                       (sb * bd * e1 - cb * de1 - w2 * sb * e1, cb * bd - w2 * cb,
                        -de2 - w2 * l2, -w2 * P1, -w2 * P2),
                       (cb * bd * e1 + sb * de1 - w2 * cb * e1, -sb * bd + w2 * sb,
                        -w2 * e2, 0.0, 0.0))


def _kinetic22(fast, q, dq) -> float:
    """T = 1/2 q'^T M q' of the two-link, two-mode arm, in scalars."""
    (m00, m01, m02, m03, m04, m05, m11, m12, m13, m14, m15, m22, m23, m24, m25,
     m33, m34, m35, m44, m45, m55) = _dyn22(fast, q, _ZERO6, 0.0, 0.0)[:21]
    w0, w1, w2, w3, w4, w5 = dq
    return (0.5 * (m00 * w0 * w0 + m11 * w1 * w1 + m22 * w2 * w2 + m33 * w3 * w3
                   + m44 * w4 * w4 + m55 * w5 * w5)
            + w0 * (m01 * w1 + m02 * w2 + m03 * w3 + m04 * w4 + m05 * w5)
            + w1 * (m12 * w2 + m13 * w3 + m14 * w4 + m15 * w5)
            + w2 * (m23 * w3 + m24 * w4 + m25 * w5) + w3 * (m34 * w4 + m35 * w5)
            + w4 * m45 * w5)


def _strain22(cr, q):
    """Root strains thick_i/2 * w_i''(0) of both links (q: at least 6 floats)."""
    t1, dd11, dd12, t2, dd21, dd22 = cr
    return t1 * (dd11 * q[2] + dd12 * q[3]), t2 * (dd21 * q[4] + dd22 * q[5])


def _potential22(fast, q) -> float:
    """V = 1/2 q^T K q + gravity energy of the two-link, two-mode arm, in scalars."""
    ck, _, cs = fast[:3]
    k22, k23, k32, k33, k44, k45, k54, k55 = cs[:8]
    t1, t2, d11, d12, d21, d22 = q
    V = 0.5 * (d11 * (k22 * d11 + k23 * d12) + d12 * (k32 * d11 + k33 * d12)
               + d21 * (k44 * d21 + k45 * d22) + d22 * (k54 * d21 + k55 * d22))
    g = ck[-1]
    if g:
        l1, _, p1, p2, _, _, s1, s2 = ck[:8]
        n1, n2, n3, o0, o1, o2, o3 = ck[-8:-1]
        e1 = p1 * d11 + p2 * d12
        al2 = t1 + (t2 + s1 * d11 + s2 * d12)
        ca1, sa1 = math.cos(t1), math.sin(t1)
        ca2, sa2 = math.cos(al2), math.sin(al2)
        # first moments (with the point masses folded in) times the heights of P_k
        V += g * (n1 * sa1 + (n2 * d11 + n3 * d12) * ca1 + o0 * (sa1 * l1 + ca1 * e1)
                  + o1 * sa2 + (o2 * d21 + o3 * d22) * ca2)
    return V


def _rk4_22(fast, x, tau, F0, F1, hs: float, n_sub: int, b) -> list:
    """n_sub classical RK4 substeps of hs in scalars (x: 12 floats; tau: 2; b: the 4
    weights)."""
    b0, b1, b2, b3 = b
    hh = 0.5 * hs
    q0, q1, q2, q3, q4, q5, v0, v1, v2, v3, v4, v5 = x
    for _ in range(n_sub):
        q = (q0, q1, q2, q3, q4, q5)
        v = (v0, v1, v2, v3, v4, v5)
        a0, a1, a2, a3, a4, a5 = _dyn22(fast, q, v, F0, F1, tau)
        # stage 2 at x + hs/2 k1
        y = (q0 + hh * v0, q1 + hh * v1, q2 + hh * v2, q3 + hh * v3, q4 + hh * v4, q5 + hh * v5)
        w = (v0 + hh * a0, v1 + hh * a1, v2 + hh * a2, v3 + hh * a3, v4 + hh * a4, v5 + hh * a5)
        c0, c1, c2, c3, c4, c5 = _dyn22(fast, y, w, F0, F1, tau)
        u0, u1, u2, u3, u4, u5 = w
        # stage 3 at x + hs/2 k2
        y = (q0 + hh * u0, q1 + hh * u1, q2 + hh * u2, q3 + hh * u3, q4 + hh * u4, q5 + hh * u5)
        w = (v0 + hh * c0, v1 + hh * c1, v2 + hh * c2, v3 + hh * c3, v4 + hh * c4, v5 + hh * c5)
        e0, e1, e2, e3, e4, e5 = _dyn22(fast, y, w, F0, F1, tau)
        s0, s1, s2, s3, s4, s5 = w
        # stage 4 at x + hs k3
        y = (q0 + hs * s0, q1 + hs * s1, q2 + hs * s2, q3 + hs * s3, q4 + hs * s4, q5 + hs * s5)
        w = (v0 + hs * e0, v1 + hs * e1, v2 + hs * e2, v3 + hs * e3, v4 + hs * e4, v5 + hs * e5)
        f0, f1, f2, f3, f4, f5 = _dyn22(fast, y, w, F0, F1, tau)
        p0, p1, p2, p3, p4, p5 = w
        # x + hs (b0 k1 + b1 k2 + b2 k3 + b3 k4)
        q0 += hs * (b0 * v0 + b1 * u0 + b2 * s0 + b3 * p0)
        q1 += hs * (b0 * v1 + b1 * u1 + b2 * s1 + b3 * p1)
        q2 += hs * (b0 * v2 + b1 * u2 + b2 * s2 + b3 * p2)
        q3 += hs * (b0 * v3 + b1 * u3 + b2 * s3 + b3 * p3)
        q4 += hs * (b0 * v4 + b1 * u4 + b2 * s4 + b3 * p4)
        q5 += hs * (b0 * v5 + b1 * u5 + b2 * s5 + b3 * p5)
        v0 += hs * (b0 * a0 + b1 * c0 + b2 * e0 + b3 * f0)
        v1 += hs * (b0 * a1 + b1 * c1 + b2 * e1 + b3 * f1)
        v2 += hs * (b0 * a2 + b1 * c2 + b2 * e2 + b3 * f2)
        v3 += hs * (b0 * a3 + b1 * c3 + b2 * e3 + b3 * f3)
        v4 += hs * (b0 * a4 + b1 * c4 + b2 * e4 + b3 * f4)
        v5 += hs * (b0 * a5 + b1 * c5 + b2 * e5 + b3 * f5)
    return [q0, q1, q2, q3, q4, q5, v0, v1, v2, v3, v4, v5]


def _rk_22(fast, x: np.ndarray, tau, F0, F1, hs: float, n_sub: int, A, b):
    """n_sub explicit Runge-Kutta substeps (any tableau): stage sums in numpy, the
    right-hand side in scalars."""
    s = len(b)
    k = np.zeros((s, 12))
    for _ in range(n_sub):
        for i in range(s):
            y = (x + hs * (A[i, :i] @ k[:i])).tolist() if i else x.tolist()
            v = y[6:]
            k[i] = v + list(_dyn22(fast, y[:6], v, F0, F1, tau))
        x = x + hs * (b @ k)
    return x


_SYM6 = np.array([[0, 1, 2, 3, 4, 5], [1, 6, 7, 8, 9, 10], [2, 7, 11, 12, 13, 14],
                  [3, 8, 12, 15, 16, 17], [4, 9, 13, 16, 18, 19], [5, 10, 14, 17, 19, 20]])
_ZERO6 = (0.0,) * 6


def _vec(arm: Arm, v, n: int):
    """``v`` as a list of n floats if the arm has the scalar path and v has shape (n,);
    otherwise None (the caller takes the generic path, with its own broadcasting and
    errors). A list of n values whose first and last are floats is taken as it is (the
    FMU's state and inputs, made by ``tolist``; checking every element cost more than
    the conversion it saves)."""
    if arm.fast is None:
        return None
    if type(v) is list and len(v) == n and type(v[0]) is float and type(v[-1]) is float:
        return v                # already one (the FMU's state, its inputs): read only
    v = np.asarray(v, dtype=float)
    return v.tolist() if v.shape == (n,) else None


# --------------------------------------------------------------------------------------
# Structure of the equations of motion
# --------------------------------------------------------------------------------------

def mass_matrix(arm: Arm, q) -> np.ndarray:
    """Inertia matrix M(q) (nq x nq), symmetric positive definite (eq. 6-7)."""
    ql = _vec(arm, q, 6)
    if ql is not None:
        return np.array(_dyn22(arm.fast, ql, _ZERO6, 0.0, 0.0)[:21])[_SYM6]
    return _m_and_h(arm, q, None, want_h=False)[0]


def coriolis_matrix(arm: Arm, q, dq) -> np.ndarray:
    """Velocity-product matrix C(q, q') with C q' the exact centrifugal/Coriolis term and
    Mdot - 2C skew-symmetric (eq. 6-7)."""
    _, Jb, Jbd, _, _, _ = _bodies(arm, q, dq)
    return Jb.T @ arm.W @ Jbd


def gravity_vector(arm: Arm, q) -> np.ndarray:
    """G(q) = dV_g/dq (zero with gravity off); g acts along -x2."""
    if arm.g == 0.0:
        return np.zeros(arm.nq)
    _, Jb, _, _, _, _ = _bodies(arm, q)
    return arm.g * (arm.wg @ Jb)


def bias(arm: Arm, q, dq) -> np.ndarray:
    """C(q, q') q' + G(q) (without damping and stiffness)."""
    ql, dql = _vec(arm, q, 6), _vec(arm, dq, 6)
    if ql is not None and dql is not None:
        return np.array(_dyn22(arm.fast, ql, dql, 0.0, 0.0)[21:])
    return _m_and_h(arm, q, dq)[1]


def mass_matrix_and_bias22(arm: Arm, q, dq):
    """The two-link, two-mode path's M(q) (upper triangle, row by row: 21 floats) and
    C(q, q') q' + G(q) (6 floats) in one evaluation, as a tuple of 27 floats: the values of
    :func:`mass_matrix` and :func:`bias` (the same function); None without that path."""
    ql, dql = _vec(arm, q, 6), _vec(arm, dq, 6)
    if ql is None or dql is None:
        return None
    return _dyn22(arm.fast, ql, dql, 0.0, 0.0)


def stiffness(arm: Arm) -> np.ndarray:
    """K (nq x nq): zero rigid block, K_jk = int EI phi_j'' phi_k'' dx per link."""
    return np.array(arm.K)


def damping(arm: Arm) -> np.ndarray:
    """D (nq x nq): zero rigid block, diag(2 zeta omega_j) on the flexible coordinates."""
    return np.array(arm.D)


def tip_position(arm: Arm, q) -> np.ndarray:
    """Tool tip position (2,) in the world frame, deflections included."""
    ql = _vec(arm, q, 6)
    if ql is not None:
        return np.array(_tip22(arm.fast[0], ql))
    return _bodies(arm, q)[3].copy()


def tip_jacobian(arm: Arm, q) -> np.ndarray:
    """d x_tip / dq (2 x nq) = [J_rq_r, J_rq_f] of eq. 8 (in world coordinates)."""
    ql = _vec(arm, q, 6)
    if ql is not None:
        return _tip_jacobian22(arm.fast[0], ql)
    return _bodies(arm, q)[4].copy()


def tip_jacobian_dot(arm: Arm, q, dq) -> np.ndarray:
    """d/dt of :func:`tip_jacobian` (2 x nq) (eq. 9)."""
    ql, dql = _vec(arm, q, 6), _vec(arm, dq, 6)
    if ql is not None and dql is not None:
        return _tip_jacobian22(arm.fast[0], ql, dql)
    return _bodies(arm, q, dq)[5].copy()


def tip_velocity(arm: Arm, q, dq) -> np.ndarray:
    """Tool tip velocity (2,) in the world frame."""
    ql, dql = _vec(arm, q, 6), _vec(arm, dq, 6)
    if ql is not None and dql is not None:
        return np.array(_tip22(arm.fast[0], ql, dql)[2:])
    return tip_jacobian(arm, q) @ np.asarray(dq, float)


def generalized_tip_force(arm: Arm, q, F_tip) -> np.ndarray:
    """J_tip^T F_tip (nq,): the generalized force of a world-frame tip force (eq. 10)."""
    return tip_jacobian(arm, q).T @ np.asarray(F_tip, float)


def kinetic_energy(arm: Arm, q, dq) -> float:
    """T = 1/2 q'^T M(q) q' (J)."""
    ql, dql = _vec(arm, q, 6), _vec(arm, dq, 6)
    if ql is not None and dql is not None:
        return _kinetic22(arm.fast, ql, dql)
    dq = np.asarray(dq, float)
    _, Jb, _, _, _, _ = _bodies(arm, q)
    v = Jb @ dq
    return 0.5 * float(v @ arm.W @ v)


def potential_energy(arm: Arm, q) -> float:
    """Elastic energy 1/2 q^T K q plus gravity energy (J; zero height at the base)."""
    ql = _vec(arm, q, 6)
    if ql is not None:
        return _potential22(arm.fast, ql)
    q = np.asarray(q, float)
    V = 0.5 * float(q @ arm.K @ q)
    if arm.g != 0.0:
        Pb = _bodies(arm, q)[0]
        V += arm.g * float(arm.wg @ Pb)
    return V


def total_energy(arm: Arm, x) -> float:
    """T + V at the state x = [q; q']."""
    xl = _vec(arm, x, 12)
    if xl is not None:
        return _kinetic22(arm.fast, xl[:6], xl[6:]) + _potential22(arm.fast, xl[:6])
    x = np.asarray(x, float)
    return kinetic_energy(arm, x[:arm.nq], x[arm.nq:]) + potential_energy(arm, x[:arm.nq])


def root_strain(arm: Arm, q) -> np.ndarray:
    """Bending strain at the root surface of each link, ``thick_i/2 * w_i''(0)`` (N,).

    Positive = tension on the surface on the -y side of the link frame (the side towards
    which a positive root curvature bends); what a strain gauge at the root measures."""
    ql = _vec(arm, q, 6)
    if ql is not None:
        return np.array(_strain22(arm.fast[3], ql))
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


# --------------------------------------------------------------------------------------
# Forward dynamics and integration
# --------------------------------------------------------------------------------------

def forward_dynamics(arm: Arm, q, dq, tau, F_tip=(0.0, 0.0)) -> np.ndarray:
    """q'' from M q'' + C q' + D q' + K q + G = [tau; 0] + J_tip^T F_tip (eq. 6-7).

    Two links with two modes each take the closed-form scalar path (:func:`_dyn22`),
    any other arm the generic N-link path (:func:`_forward_dynamics_generic`)."""
    ql, dql = _vec(arm, q, 6), _vec(arm, dq, 6)
    tl, Fl = _vec(arm, tau, 2), _vec(arm, F_tip, 2)
    if ql is not None and dql is not None and tl is not None and Fl is not None:
        try:
            return np.array(_dyn22(arm.fast, ql, dql, Fl[0], Fl[1], tl))
        except ValueError:      # a non-positive Cholesky pivot: let LU decide
            pass
    return _forward_dynamics_generic(arm, q, dq, tau, F_tip)


def _forward_dynamics_generic(arm: Arm, q, dq, tau, F_tip=(0.0, 0.0)) -> np.ndarray:
    """forward_dynamics for any N and n_e: M and C q' + G by :func:`_m_and_h`, LU solve."""
    q = np.asarray(q, float)
    dq = np.asarray(dq, float)
    M, h = _m_and_h(arm, q, dq)
    r = -h - arm.D @ dq - arm.K @ q
    r[:arm.N] += np.asarray(tau, float)
    F_tip = np.asarray(F_tip, float)
    if F_tip.any():
        r += _tip_jacobian_fast(arm, q).T @ F_tip
    return np.linalg.solve(M, r)


def _tip_jacobian_fast(arm: Arm, q) -> np.ndarray:
    q = np.asarray(q, float)
    alpha = arm.A @ q
    Jr = np.zeros((2, arm.nq))
    for i in range(arm.N):
        ca, sa = math.cos(alpha[i]), math.sin(alpha[i])
        f0 = arm.N + i * arm.n_e
        e = float(arm.phiL[i] @ q[f0:f0 + arm.n_e])
        Jr += np.outer([-sa, ca], arm.tipY[i]) - e * np.outer([ca, sa], arm.A[i])
    return Jr


def rhs(t, x, tau, F_tip, arm: Arm) -> np.ndarray:
    """State derivative for scipy ``solve_ivp(rhs, ..., args=(tau, F_tip, arm))``.

    ``x = [q; q']``; ``tau`` and ``F_tip`` are arrays or callables of t."""
    nq = arm.nq
    if callable(tau):
        tau = tau(t)
    if callable(F_tip):
        F_tip = F_tip(t)
    return np.concatenate([x[nq:], forward_dynamics(arm, x[:nq], x[nq:], tau, F_tip)])


def _dop853_tableau():
    """Butcher tableau of Dormand & Prince's 8th-order method (12 stages), taken from scipy
    (``scipy.integrate._ivp.dop853_coefficients``, present since scipy 1.4); used here on
    a fixed grid without error control."""
    from scipy.integrate._ivp import dop853_coefficients as dc
    n = dc.N_STAGES
    return np.array(dc.A[:n, :n], float), np.array(dc.B, float)


_TABLEAUX = {
    "rk4": (np.array([[0, 0, 0, 0], [0.5, 0, 0, 0], [0, 0.5, 0, 0], [0, 0, 1.0, 0]], float),
            np.array([1, 2, 2, 1], float) / 6.0),
}


_RK4_B = _TABLEAUX["rk4"][1].tolist()


def _tableau(method: str):
    if method not in _TABLEAUX:
        if method != "dop853":
            raise ValueError(f"unknown integration method {method!r} (dop853 or rk4)")
        _TABLEAUX["dop853"] = _dop853_tableau()
    return _TABLEAUX[method]


def step(arm: Arm, x, tau, F_tip, h: float, n_sub: int = 1, method: str = "dop853") -> np.ndarray:
    """Advance the state x = [q; q'] by h (s) with tau and F_tip held constant.

    ``n_sub`` explicit Runge-Kutta substeps of exactly ``h / n_sub`` each: ``"dop853"``
    (default; Dormand-Prince 8th order on a fixed grid, 12 evaluations per substep) or
    ``"rk4"`` (classical, 4 evaluations). See the readme for the error against
    solve_ivp and the recommended internal step."""
    x = np.array(x, dtype=float)
    nq = arm.nq
    tau = np.asarray(tau, float)
    F_tip = np.asarray(F_tip, float)
    A, b = _tableau(method)
    s = len(b)
    hs = h / n_sub
    if (arm.fast is not None and x.shape == (12,) and tau.shape == (2,)
            and F_tip.shape == (2,)):
        tl = tau.tolist()
        F0, F1 = F_tip.tolist()
        try:
            if method == "rk4":
                return np.array(_rk4_22(arm.fast, x.tolist(), tl, F0, F1, hs, n_sub,
                                        b.tolist()))
            return _rk_22(arm.fast, x, tl, F0, F1, hs, n_sub, A, b)
        except ValueError:      # a non-positive Cholesky pivot: the generic path below
            pass
    k = np.zeros((s, x.size))
    for _ in range(n_sub):
        for i in range(s):
            y = x + hs * (A[i, :i] @ k[:i]) if i else x
            k[i, :nq] = y[nq:]
            k[i, nq:] = forward_dynamics(arm, y[:nq], y[nq:], tau, F_tip)
        x = x + hs * (b @ k)
    return x


def step_list(arm: Arm, x: list, tau, F_tip, h: float, n_sub: int = 1,
              method: str = "dop853") -> list:
    """:func:`step` on a list of floats, giving a list (the plant FMU's state): on the
    two-link, two-mode arm with rk4 the scalar substeps directly, without step's array
    round trips (the same arithmetic, so the same numbers); otherwise step's."""
    if method == "rk4" and arm.fast is not None and len(x) == 12:
        tl, Fl = _vec(arm, tau, 2), _vec(arm, F_tip, 2)
        if tl is not None and Fl is not None:
            try:
                return _rk4_22(arm.fast, x, tl, Fl[0], Fl[1], h / n_sub, n_sub, _RK4_B)
            except ValueError:      # a non-positive Cholesky pivot: step's generic path
                pass
    return step(arm, x, tau, F_tip, h, n_sub, method).tolist()


def outputs(arm: Arm, x) -> dict:
    """The FMU's output signals at state x: q_r, dq_r, q_f, dq_f, x_tip, v_tip (world frame),
    strain (root bending strain of each link)."""
    x = np.asarray(x, float)
    nq, N = arm.nq, arm.N
    q, dq = x[:nq], x[nq:]
    xl = _vec(arm, x, 12)
    if xl is not None:
        px, py, vx, vy = _tip22(arm.fast[0], xl[:6], xl[6:])
        return {"q_r": q[:N].copy(), "dq_r": dq[:N].copy(), "q_f": q[N:].copy(),
                "dq_f": dq[N:].copy(), "x_tip": np.array([px, py]),
                "v_tip": np.array([vx, vy]), "strain": np.array(_strain22(arm.fast[3], xl))}
    J = _tip_jacobian_fast(arm, q)
    return {"q_r": q[:N].copy(), "dq_r": dq[:N].copy(), "q_f": q[N:].copy(),
            "dq_f": dq[N:].copy(), "x_tip": tip_position(arm, q), "v_tip": J @ dq,
            "strain": root_strain(arm, q)}


def state_signals(arm: Arm, x) -> tuple:
    """Root strains, the rigid-arm tip position at the same joint angles, and the total
    energy at state x, as plain floats: ``(strain, tip_rigid, energy)``, the values of
    ``root_strain(arm, q)``, ``tip_position(arm, [q_r; 0])`` and ``total_energy(arm, x)``
    (the same functions, without their array round trips on the two-link path)."""
    xl = _vec(arm, x, 12)
    if xl is None:
        x = np.asarray(x, float)
        q_rigid = np.concatenate([x[:arm.N], np.zeros(arm.nq - arm.N)])
        return (tuple(root_strain(arm, x[:arm.nq]).tolist()),
                tuple(tip_position(arm, q_rigid).tolist()), float(total_energy(arm, x)))
    fast = arm.fast
    q, dq = xl[:6], xl[6:]
    return (_strain22(fast[3], xl), _tip22(fast[0], [q[0], q[1], 0.0, 0.0, 0.0, 0.0]),
            _kinetic22(fast, q, dq) + _potential22(fast, q))


def tip_state(arm: Arm, x) -> tuple:
    """Tip position and velocity (world frame) at state x: the values of ``outputs``'s
    ``x_tip`` and ``v_tip``, without its other signals."""
    xl = _vec(arm, x, 12)
    if xl is None:
        out = outputs(arm, x)
        return tuple(out["x_tip"]), tuple(out["v_tip"])
    px, py, vx, vy = _tip22(arm.fast[0], xl[:6], xl[6:])
    return (px, py), (vx, vy)


def initial_state(arm: Arm) -> np.ndarray:
    """x0 = [q_r0, 0...; 0...] (at rest, undeflected)."""
    return np.concatenate([arm.q0, np.zeros(arm.nq)])
