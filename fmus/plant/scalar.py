"""The arm's equations in plain floats for two links with two modes each (the FMU's arm).

The same quantities as :mod:`.reference`, under the same names (``mass_matrix_and_bias``,
``forward_dynamics``, ``tip_position_and_velocity``, ``tip_jacobian``, ``kinetic_energy``,
...), for ``q = [t1, t2, d11, d12, d21, d22]`` in floats and :mod:`math`, tied to it by
``tests/plant/test_plant_scalar_path.py``. Everything constant is in a :class:`Constants`
record (``Arm.scalar``), made once by :func:`constants`. Readme, "Scalar path".
"""
from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np


class Kinematics(NamedTuple):
    """Lengths, and tip deflection and slope of each mode at the tip of its link."""
    link1_length: float       # l1
    link2_length: float       # l2
    link1_tip_phi1: float     # phi_11(l1)
    link1_tip_phi2: float     # phi_12(l1)
    link2_tip_phi1: float     # phi_21(l2)
    link2_tip_phi2: float     # phi_22(l2)
    link1_tip_slope1: float   # phi_11'(l1)
    link1_tip_slope2: float   # phi_12'(l1)


class Inertia(NamedTuple):
    """Entries of the Gram matrices (point masses folded in) and products of the rows t_1
    and a_2 of B that enter M and C q'."""
    cross_t1_d11: float       # l1 s1 + p1: entry (t1, d11) of t_1 a_2^T + a_2 t_1^T
    cross_t1_d12: float       # l1 s2 + p2
    cross_d11_d12: float      # p1 s2 + s1 p2
    slope_d11_d11: float      # s1 s1: entries of a_2 a_2^T
    slope_d11_d12: float      # s1 s2
    slope_d12_d12: float      # s2 s2
    link1_gram_d11_d11: float  # G1ff: link 1's modal Gram block
    link1_gram_d11_d12: float
    link1_gram_d12_d12: float
    link2_gram_1_1: float     # G2 over the basis [1, x, phi_21, phi_22]
    link2_gram_1_x: float
    link2_gram_1_d21: float
    link2_gram_1_d22: float
    link2_gram_d21_d21: float
    link2_gram_d21_d22: float
    link2_gram_d22_d22: float


class Gravity(NamedTuple):
    """First moments int rho b_k dx (point masses folded in) and the gravity acceleration."""
    link1_moment_x: float
    link1_moment_d11: float
    link1_moment_d12: float
    link2_moment_1: float
    link2_moment_x: float
    link2_moment_d21: float
    link2_moment_d22: float
    g: float                  # along -x2; 0 = off


#: the coordinates q, in order
COORDINATES = ("t1", "t2", "d11", "d12", "d21", "d22")
#: names of the entries of M's upper triangle, row by row: "t1_t1", "t1_t2", ...
MASS_ENTRIES = tuple(f"{a}_{b}" for i, a in enumerate(COORDINATES) for b in COORDINATES[i:])
#: M's upper triangle (21 floats, ``MASS_ENTRIES``)
MassMatrix = NamedTuple("MassMatrix", [(n, float) for n in MASS_ENTRIES])
#: M(q) (upper triangle, as MassMatrix) and h = C(q, q') q' + G(q) ("h_t1", ...): 27 floats
MassAndBias = NamedTuple("MassAndBias", [(n, float) for n in MASS_ENTRIES]
                         + [(f"h_{a}", float) for a in COORDINATES])


class StiffnessDamping(NamedTuple):
    """The modal blocks of K and the diagonal of D."""
    k_d11_d11: float
    k_d11_d12: float
    k_d12_d11: float
    k_d12_d12: float
    k_d21_d21: float
    k_d21_d22: float
    k_d22_d21: float
    k_d22_d22: float
    damping_d11: float
    damping_d12: float
    damping_d21: float
    damping_d22: float


class Strain(NamedTuple):
    """Half thickness and root curvature phi_ij''(0) of each mode, per link."""
    link1_half_thickness: float
    link1_root_curvature1: float
    link1_root_curvature2: float
    link2_half_thickness: float
    link2_root_curvature1: float
    link2_root_curvature2: float


class Factor(NamedTuple):
    """The constant entries of the Cholesky factor L of M in the order (d21, d22, t1, t2,
    d11, d12): its first two columns on the rows d21, d22 and t2."""
    inv_L_d21_d21: float      # 1 / L[d21, d21]
    L_d22_d21: float
    inv_L_d22_d22: float      # 1 / L[d22, d22]
    L_t2_d21: float
    L_t2_d22: float
    L_t2_squares: float       # L[t2, d21]^2 + L[t2, d22]^2


@dataclasses.dataclass(frozen=True, slots=True)
class Constants:
    """Everything constant of the scalar path of one arm (:func:`constants`)."""
    kinematics: Kinematics
    inertia: Inertia
    gravity: Gravity
    mass: MassMatrix          # constant part of M: rotary inertias, link 1 undeflected,
                              # link 2's constant Q
    stiffness: StiffnessDamping
    strain: Strain
    factor: Factor
    #: (kinematics, inertia, gravity, mass, stiffness, factor) as plain tuples, derived here:
    #: what :func:`dynamics` unpacks into its local names at each call (a plain tuple unpacks
    #: faster than a NamedTuple, which matters there and nowhere else)
    plain: tuple = dataclasses.field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "plain", tuple(tuple(r) for r in (
            self.kinematics, self.inertia, self.gravity, self.mass, self.stiffness,
            self.factor)))


#: zero rates (q' = 0): mass_matrix_and_bias(c, q, ZERO6) gives M(q) and G(q)
ZERO6 = (0.0,) * 6


def constants(l, phiL, dphiL, ddphi0, thick, Gram, mom, m_pt, A, M_rot, K, D,
              g) -> Constants | None:
    """Constants of the scalar two-link, two-mode path from the arm's arrays (as
    :class:`~.arm.Arm` names them), or None if the arm does not have its structure (damping
    not modal-diagonal)."""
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
    # Cholesky factor of M in the order (d21, d22, t1, t2, d11, d12): its first two
    # columns on the rows d21, d22, t2 are constant (M[4:6, 4:6] and M[1, 4:6] are)
    L44 = math.sqrt(Mc[4, 4])
    L54 = Mc[4, 5] / L44
    L55 = math.sqrt(Mc[5, 5] - L54 * L54)
    L14 = Mc[1, 4] / L44
    L15 = (Mc[1, 5] - L14 * L54) / L55
    return Constants(
        kinematics=_floats(Kinematics, (l1, l2, p1, p2, P1, P2, s1, s2)),
        inertia=_floats(Inertia, (l1 * s1 + p1, l1 * s2 + p2, p1 * s2 + s1 * p2, s1 * s1,
                                  s1 * s2, s2 * s2, G1[2, 2], G1[2, 3], G1[3, 3], G2[0, 0],
                                  G2[0, 1], G2[0, 2], G2[0, 3], G2[2, 2], G2[2, 3], G2[3, 3])),
        gravity=_floats(Gravity, (mo1[1], mo1[2], mo1[3], mo2[0], mo2[1], mo2[2], mo2[3], g)),
        mass=_floats(MassMatrix, (Mc[i, j] for i in range(6) for j in range(i, 6))),
        stiffness=_floats(StiffnessDamping, (K[2, 2], K[2, 3], K[3, 2], K[3, 3], K[4, 4],
                                             K[4, 5], K[5, 4], K[5, 5],
                                             D[2, 2], D[3, 3], D[4, 4], D[5, 5])),
        strain=_floats(Strain, (0.5 * thick[0], ddphi0[0, 0], ddphi0[0, 1], 0.5 * thick[1],
                                ddphi0[1, 0], ddphi0[1, 1])),
        factor=_floats(Factor, (1.0 / L44, L54, 1.0 / L55, L14, L15, L14 * L14 + L15 * L15)))


def _floats(record, values):
    return record._make(float(v) for v in values)


def mass_matrix_and_bias(c: Constants, q, dq) -> MassAndBias:
    """M(q) (upper triangle, row by row) and h = C(q, q') q' + G(q) (eq. 6-7), as
    :func:`.reference.mass_matrix` and :func:`.reference.bias` (q, q': 6 floats each)."""
    return dynamics(c, q, dq, 0.0, 0.0)


def forward_dynamics(c: Constants, q, dq, tau, F0: float, F1: float):
    """q'' (6 floats) from M q'' = [tau; 0] + J^T F - C q' - G - D q' - K q (eq. 6-7), as
    :func:`.reference.forward_dynamics`, with F_tip = (F0, F1); None where rounding makes
    M not positive definite (a pivot of its factor <= 0), for the caller's LU solve."""
    return dynamics(c, q, dq, F0, F1, tau)


def dynamics(c: Constants, q, dq, F0, F1, tau=None):
    """:func:`mass_matrix_and_bias` (without ``tau``) or :func:`forward_dynamics` (with it)
    in one body, the two share M and h; called directly by the scalar integrators.

    Two links, two modes, in scalars (q, q': 6 floats each; F_tip = (F0, F1)).

    Without ``tau``: M(q) and C(q, q') q' + G(q) - J^T F (:class:`MassAndBias`). With
    ``tau = (tau0, tau1)``: q'' (6 floats) from M q'' = [tau; 0] - (C q' + G - J^T F) - D q'
    - K q, by Cholesky, M = L L^T, in the order (d21, d22, t1, t2, d11, d12): link 2's modal
    block M[4:6, 4:6] and M[1, 4:6] are constant, so are L's first two columns on those rows
    (``c.factor``); what remains is the factor of the Schur complement of that block. None
    if a pivot of that factor is not positive."""
    kinematics, inertia, gravity, mass, stiffness, factor = c.plain
    l1, l2, p1, p2, P1, P2, s1, s2 = kinematics
    (c02, c03, c23, s11, s12, s22, a22, a23, a33,
     G00, G01, G02, G03, G22, G23, G33) = inertia
    n1, n2, n3, o0, o1, o2, o3, g = gravity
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
     M33, M34, M35, M44, M45, M55) = mass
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
        return MassAndBias(m00, m01, m02, m03, m04, m05, m11, m12, m13, M14, M15, m22, m23,
                           m24, m25, m33, m34, m35, M44, M45, M55, h0, z2, h2, h3, z3, z4)
    # --- q'': right-hand side, then the Cholesky solve
    k22, k23, k32, k33, k44, k45, k54, k55, D2, D3, D4, D5 = stiffness
    i4, L54, i5, L14, L15, S11 = factor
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
    # (a pivot <= 0: M is not numerically positive definite; the caller solves by LU)
    sqrt = math.sqrt
    piv = m00 - L04 * L04 - L05 * L05
    if piv <= 0.0:
        return None
    a00 = sqrt(piv)
    j0 = 1.0 / a00
    a10 = (m01 - L04 * L14 - L05 * L15) * j0
    a20 = (m02 - L04 * L24 - L05 * L25) * j0
    a30 = (m03 - L04 * L34 - L05 * L35) * j0
    piv = m11 - S11 - a10 * a10
    if piv <= 0.0:
        return None
    a11 = sqrt(piv)
    j1 = 1.0 / a11
    a21 = (m12 - L14 * L24 - L15 * L25 - a20 * a10) * j1
    a31 = (m13 - L14 * L34 - L15 * L35 - a30 * a10) * j1
    piv = m22 - L24 * L24 - L25 * L25 - a20 * a20 - a21 * a21
    if piv <= 0.0:
        return None
    a22 = sqrt(piv)
    j2 = 1.0 / a22
    a32 = (m23 - L24 * L34 - L25 * L35 - a30 * a20 - a31 * a21) * j2
    piv = m33 - L34 * L34 - L35 * L35 - a30 * a30 - a31 * a31 - a32 * a32
    if piv <= 0.0:
        return None
    a33 = sqrt(piv)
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


def tip_position_and_velocity(k: Kinematics, q, dq=None) -> tuple:
    """Tip position (x, y), world frame, as :func:`.reference.tip_position`; with dq also
    the tip velocity: (x, y, vx, vy)."""
    l1, l2, p1, p2, P1, P2, s1, s2 = k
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


def _world_rows(k: Kinematics, ca2, sa2, cx, cy) -> np.ndarray:
    """World rows R_2 [Jx; Jy] (2 x 6) from link-2-frame rows given by their coefficients on
    B's rows (e_t1, t_1, a_2) and on e_d21, e_d22: ``cx``, ``cy`` (5 floats each)."""
    l1, _, p1, p2, _, _, s1, s2 = k
    x0, x1, x2, x3, x4 = cx
    y0, y1, y2, y3, y4 = cy
    jx = (x0 + l1 * x1 + x2, x2, p1 * x1 + s1 * x2, p2 * x1 + s2 * x2, x3, x4)
    jy = (y0 + l1 * y1 + y2, y2, p1 * y1 + s1 * y2, p2 * y1 + s2 * y2, y3, y4)
    return np.array([[ca2 * a - sa2 * b for a, b in zip(jx, jy)],
                     [sa2 * a + ca2 * b for a, b in zip(jx, jy)]])


def tip_jacobian(k: Kinematics, q) -> np.ndarray:
    """d x_tip / dq (2 x 6), world frame, as :func:`.reference.tip_jacobian`."""
    return _tip_jacobian(k, q, None)


def tip_jacobian_dot(k: Kinematics, q, dq) -> np.ndarray:
    """d/dt of :func:`tip_jacobian` (2 x 6), as :func:`.reference.tip_jacobian_dot`."""
    return _tip_jacobian(k, q, dq)


def _tip_jacobian(k: Kinematics, q, dq) -> np.ndarray:
    """The tip Jacobian (dq None) or its time derivative.

    In link 2's frame ``Jx = -cos(beta) e1 e_t1 + sin(beta) t_1 - e2 a_2`` and
    ``Jy = sin(beta) e1 e_t1 + cos(beta) t_1 + l2 a_2 + phi2(l2) . e_d2`` (e1, e2: the tips'
    deflections); the world rows are R_2 [Jx; Jy], and their rate
    ``R_2 ([Jx'; Jy'] + w2 [-Jy; Jx])``."""
    l1, l2, p1, p2, P1, P2, s1, s2 = k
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
        return _world_rows(k, ca2, sa2, (-cb * e1, sb, -e2, 0.0, 0.0),
                           (sb * e1, cb, l2, P1, P2))
    w1, w12, v11, v12, v21, v22 = dq
    bd = w12 + s1 * v11 + s2 * v12      # beta'
    w2 = w1 + bd
    de1 = p1 * v11 + p2 * v12
    de2 = P1 * v21 + P2 * v22
    return _world_rows(k, ca2, sa2,
                       (sb * bd * e1 - cb * de1 - w2 * sb * e1, cb * bd - w2 * cb,
                        -de2 - w2 * l2, -w2 * P1, -w2 * P2),
                       (cb * bd * e1 + sb * de1 - w2 * cb * e1, -sb * bd + w2 * sb,
                        -w2 * e2, 0.0, 0.0))


def kinetic_energy(c: Constants, q, dq) -> float:
    """T = 1/2 q'^T M q', as :func:`.reference.kinetic_energy`."""
    (m00, m01, m02, m03, m04, m05, m11, m12, m13, m14, m15, m22, m23, m24, m25,
     m33, m34, m35, m44, m45, m55) = dynamics(c, q, ZERO6, 0.0, 0.0)[:21]
    w0, w1, w2, w3, w4, w5 = dq
    return (0.5 * (m00 * w0 * w0 + m11 * w1 * w1 + m22 * w2 * w2 + m33 * w3 * w3
                   + m44 * w4 * w4 + m55 * w5 * w5)
            + w0 * (m01 * w1 + m02 * w2 + m03 * w3 + m04 * w4 + m05 * w5)
            + w1 * (m12 * w2 + m13 * w3 + m14 * w4 + m15 * w5)
            + w2 * (m23 * w3 + m24 * w4 + m25 * w5) + w3 * (m34 * w4 + m35 * w5)
            + w4 * m45 * w5)


def root_strain(s: Strain, q) -> tuple:
    """Root strains thick_i/2 * w_i''(0) of both links (q: at least 6 floats), as
    :func:`.reference.root_strain`."""
    t1, dd11, dd12, t2, dd21, dd22 = s
    return t1 * (dd11 * q[2] + dd12 * q[3]), t2 * (dd21 * q[4] + dd22 * q[5])


def potential_energy(c: Constants, q) -> float:
    """V = 1/2 q^T K q + gravity energy, as :func:`.reference.potential_energy`."""
    k22, k23, k32, k33, k44, k45, k54, k55 = c.stiffness[:8]
    t1, t2, d11, d12, d21, d22 = q
    V = 0.5 * (d11 * (k22 * d11 + k23 * d12) + d12 * (k32 * d11 + k33 * d12)
               + d21 * (k44 * d21 + k45 * d22) + d22 * (k54 * d21 + k55 * d22))
    n1, n2, n3, o0, o1, o2, o3, g = c.gravity
    if g:
        l1, _, p1, p2, _, _, s1, s2 = c.kinematics
        e1 = p1 * d11 + p2 * d12
        al2 = t1 + (t2 + s1 * d11 + s2 * d12)
        ca1, sa1 = math.cos(t1), math.sin(t1)
        ca2, sa2 = math.cos(al2), math.sin(al2)
        # first moments (with the point masses folded in) times the heights of P_k
        V += g * (n1 * sa1 + (n2 * d11 + n3 * d12) * ca1 + o0 * (sa1 * l1 + ca1 * e1)
                  + o1 * sa2 + (o2 * d21 + o3 * d22) * ca2)
    return V
