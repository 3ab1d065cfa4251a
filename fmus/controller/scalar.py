"""The sampled law in plain floats: the sample of ``law.step_reference`` (paper eq. 8-9, 15,
25-29, 33-36, 39, 42) written out for the two-link, two-mode arm, equal to it to 1e-12
(``tests/controller/test_controller_scalar.py``).

:func:`step` ``(state, inputs, d) -> (state at k + 1, outputs)``: the state one flat vector
(``law.STATE_LAYOUT``), the inputs a mapping of ``INPUTS``; :func:`step_flat` the same in
tuples of floats (what the FMU calls), None at a singular configuration (J_rq_r not
invertible); :func:`constants` the :class:`ScalarConstants` of a design. The tip
kinematics written out: readme, "Module notes".
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..process import edge as _edge
from ..plant import model as arm_model
from ..plant.statics import static_sag_scalar
from .constants import Design, ScalarConstants
from .law import (INPUTS, N_F, N_Q, N_STATE, N_THETA, OUTPUTS, NoStaticSag,
                  no_sag_message)


def _rows(a) -> tuple:
    return tuple(map(tuple, np.asarray(a, float).tolist()))


def constants(d: Design) -> ScalarConstants:
    """The constants of :func:`step` from a design. Raises ``ValueError`` unless the
    nominal arm is the two-link, two-mode arm whose kinematics :func:`step` is written for
    (every arm of a ``ControllerParams`` record is)."""
    arm = d.arm
    A = np.asarray(arm.A, float)
    S8 = np.asarray(d.S[:2 * N_F, :2 * N_F], float)
    if arm.N != 2 or arm.n_e != 2 or A.shape != (2, N_Q):
        raise ValueError(f"the scalar law needs a two-link arm with two modes per link, not "
                         f"N = {arm.N}, n_e = {arm.n_e}")
    s11, s12 = (float(v) for v in arm.dphiL[0])
    if (A[0].tolist() != [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
            or A[1].tolist() != [1.0, 1.0, s11, s12, 0.0, 0.0]):
        raise ValueError("the scalar law needs the absolute link angles alpha_1 = theta_1, "
                         "alpha_2 = theta_1 + theta_2 + phi_1'(l_1) . d_1")
    if np.any(S8[:N_F, N_F:]) or np.any(S8[N_F:, :N_F]):
        raise ValueError("the scalar law needs a block-diagonal design scaling S")
    p = d.p
    (p11, p12), (p21, p22) = (tuple(float(v) for v in arm.phiL[i]) for i in (0, 1))
    return ScalarConstants(
        arm=arm, l1=float(arm.l[0]), l2=float(arm.l[1]), phi11=p11, phi12=p12, phi21=p21,
        phi22=p22, dphi11=s11, dphi12=s12, edge=d.edge, K_r=float(p.K_r), K_p=float(p.K_p),
        lambda_d=float(p.lambda_d), K_dn=float(p.K_dn), v_reg=float(p.v_reg),
        fast_on=bool(p.fast_enabled), deflected=bool(p.deflected_kinematics), g=float(d.g),
        Kf=_rows(d.Kf), Ad=_rows(d.Ad), Bd=_rows(d.Bd), Si1=_rows(np.linalg.inv(S8[:N_F, :N_F])),
        Si2=_rows(np.linalg.inv(S8[N_F:, N_F:])), a1=float(d.a1), b1=float(d.b1),
        a2=float(d.a2), b2=float(d.b2), delayed=bool(p.compute_delay))


class SlowPointDynamics(NamedTuple):
    """M(q) and C(q, q') q' + G(q) of the nominal arm at the slow point q = [q_r; 0],
    q' = [q_r'; 0], the parts eq. 15 needs."""
    m00: float             # M_rr = [[m00, m01], [m01, m11]]
    m01: float
    m11: float
    Mf0: tuple             # M_fr column 1: M[2 + j][0], j = 0..3
    Mf1: tuple             # M_fr column 2: M[2 + j][1]
    h: tuple               # C q' + G (6)


#: where mass_matrix_and_bias22 puts them: M's upper triangle row by row (M[0][0..5],
#: M[1][1..5], ...: 21 floats), then C q' + G (6 floats)
_M00, _M01, _M11 = 0, 1, 6
_M0F, _M1F, _BIAS = slice(2, 6), slice(7, 11), slice(21, 27)


def slow_point_dynamics(arm, qs: list, dqs: list) -> SlowPointDynamics:
    """:class:`SlowPointDynamics` at q = ``qs``, q' = ``dqs`` (the slow point)."""
    mh = arm_model.mass_matrix_and_bias22(arm, qs, dqs)   # M and C q' + G in one call
    if mh is not None:
        return SlowPointDynamics(mh[_M00], mh[_M01], mh[_M11], mh[_M0F], mh[_M1F], mh[_BIAS])
    M = arm_model.mass_matrix(arm, qs).tolist()
    return SlowPointDynamics(M[0][0], M[0][1], M[1][1], [M[2 + j][0] for j in range(N_F)],
                             [M[2 + j][1] for j in range(N_F)],
                             arm_model.bias(arm, qs, dqs).tolist())


def _floats(v, n: int) -> list:
    t = type(v)
    if t is tuple or t is list:
        out = [*map(float, v)]
    else:
        out = v.tolist() if isinstance(v, np.ndarray) else [float(x) for x in v]
    if len(out) != n:
        raise ValueError(f"expected {n} values, got {len(out)}")
    return out


#: number of input values (INPUTS element by element)
N_INPUTS = sum(size or 1 for _, size, _, _ in INPUTS)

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
    Raises ``numpy.linalg.LinAlgError`` at a singular configuration (J_rq_r not
    invertible), as ``law.step_reference`` does."""
    res = step_flat(state, inputs, d)
    if res is None:
        raise np.linalg.LinAlgError("Singular matrix: J_rq_r is not invertible")
    xn, vals = res
    return np.array(xn), {n: (vals[j] if size is None else np.array(vals[j:j + size]))
                          for n, j, size in _OUT_SLOTS}


def step_flat(state, inputs, d: Design) -> tuple[tuple, tuple] | None:
    """:func:`step` in plain floats: (the state at k + 1, the outputs of sample k in the
    order of ``OUTPUTS``, array outputs element by element: tau[1], tau[2], tau_bar[1],
    ...), both tuples; None at a singular configuration. ``inputs``: a mapping as for
    :func:`step`, or a list of the 17 input values in the order of ``INPUTS`` element by
    element (the FMU's)."""
    if d.scalar is None:
        raise ValueError("the design has no scalar constants: make it with design.design()")
    x = _floats(state, N_STATE)
    if type(inputs) is list:
        if len(inputs) != N_INPUTS:
            raise ValueError(f"expected {N_INPUTS} input values, got {len(inputs)}")
        v = [*map(float, inputs)]
        t1, t2, w1, w12 = v[:4]
        qf, dqf = v[4:8], v[8:12]
        lam, f_t, r_td, dr_td, ddr_td = v[12:]
    else:
        t1, t2 = _floats(inputs["q_r"], 2)
        w1, w12 = _floats(inputs["dq_r"], 2)
        qf = _floats(inputs["q_f"], 4)
        dqf = _floats(inputs["dq_f"], 4)
        lam = float(inputs["lambda"])
        f_t = float(inputs["f_t"])
        r_td, dr_td, ddr_td = (float(inputs["r_td"]), float(inputs["dr_td"]),
                               float(inputs["ddr_td"]))
    return _step_scalar(d.scalar, x, t1, t2, w1, w12, qf, dqf, lam, f_t, r_td, dr_td, ddr_td)


def _step_scalar(fc: ScalarConstants, x, t1, t2, w1, w12, qf, dqf, lam, f_t, r_td, dr_td,
                 ddr_td):
    """The body of :func:`step_flat` (plain floats in, the state and outputs out)."""
    # the constants as locals, in the order of ScalarConstants' fields
    (arm, l1, l2, p11, p12, p21, p22, s11, s12, edge, K_r, K_p, lambda_d, K_dn, v_reg,
     fast_on, deflected, g, Kf, Ad, Bd, Si1, Si2, a1, b1, a2, b2, delayed) = fc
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
    r_n, r_t, E00, E01, E10, E11, n1, n2, tw1, tw2 = _edge.local(edge, xt1, xt2)
    F00, F01, F10, F11 = _edge.jacobian_rate(edge, xt1, xt2, vt1, vt2)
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
        return None                                   # J_rq_r singular
    i00, i01, i10, i11 = J11 / det, -J01 / det, -J10 / det, J00 / det
    # regressors (Proposition 3.3): v = J^-1 [0; u], a = J^-1 ([0; du] - Jdot v)
    va0, va1 = i01 * u, i11 * u
    g0 = -(Jd00 * va0 + Jd01 * va1)
    g1 = du - (Jd10 * va0 + Jd11 * va1)
    aa0, aa1 = i00 * g0 + i01 * g1, i10 * g0 + i11 * g1
    c2, s2 = math.cos(t2), math.sin(t2)
    cor1 = s2 * (-w12 * va0 - (w1 + w12) * va1)
    cor2 = s2 * w1 * va0
    # gravity is known (readme: gravity): the regressors without their gravity columns,
    # G_bar = J^-T G_r(q) of the nominal arm fed forward, at the measured deflections (the
    # sag with the rigid kinematics)
    gc1 = gc12 = 0.0
    if g:
        sag = static_sag_scalar(arm.scalar, t1, t2)
        if sag is None:
            raise NoStaticSag(no_sag_message(t1, t2))
        qg = [t1, t2, d11, d12, d21, d22] if deflected else [t1, t2, *sag]
        hg = slow_point_dynamics(arm, qg, [0.0] * 6).h
        Gn = i00 * hg[0] + i10 * hg[1]
        Gt = i01 * hg[0] + i11 * hg[1]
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
    f_tc = -f_t * _edge.sgn_reg(dr_td, v_reg)
    e_f = lambda_d - lam
    if g:
        f_mt = -(w20 * B0 + w21 * B1 + w22 * B2 + w23 * B3 + w24 * B4
                 + w25 * B5) + Gt - f_tc - K_p * s                        # eq. 28
        f_mn = -(w10 * A0 + w11 * A1 + w12_ * A2 + w13 * A3 + w14 * A4
                 + w15 * A5) + Gn + lambda_d - K_dn * dr_n
    else:
        f_mt = -(w20 * B0 + w21 * B1 + w22 * B2 + w23 * B3 + w24 * B4
                 + w25 * B5) - f_tc - K_p * s                             # eq. 28
        f_mn = -(w10 * A0 + w11 * A1 + w12_ * A2 + w13 * A3 + w14 * A4
                 + w15 * A5) + lambda_d - K_dn * dr_n
    tb0 = J00 * f_mn + J10 * f_mt                     # tau_bar = J' [f_mn; f_mt]
    tb1 = J01 * f_mn + J11 * f_mt

    # --- fast part, eq. 15, 22, 39: z_bar at the slow point (q_f = the static sag, zero
    # without gravity; dq_f = 0)
    F1, F2 = -lam * n1 + f_tc * tw1, -lam * n2 + f_tc * tw2
    dqs = [w1, w12, 0.0, 0.0, 0.0, 0.0]
    if g:
        qs = [t1, t2, *sag]
        m00, m01, m11, Mf0, Mf1, h = slow_point_dynamics(arm, qs, dqs)
        # J_tip' F at the sagged arm: perp(X1) + perp(X2), perp(X2), phi_1j n_1 +
        # phi_1j' perp(X2), phi_2j n_2 (module docstring)
        se1 = p11 * sag[0] + p12 * sag[1]
        se2 = p21 * sag[2] + p22 * sag[3]
        sal2 = t1 + (t2 + s11 * sag[0] + s12 * sag[1])
        c12, s12_ = math.cos(sal2), math.sin(sal2)
        P2x, P2y = -(s12_ * l2 + c12 * se2), c12 * l2 - s12_ * se2
        P1x, P1y = -(sa1 * l1 + ca1 * se1), ca1 * l1 - sa1 * se1
    else:
        qs = [t1, t2, 0.0, 0.0, 0.0, 0.0]
        m00, m01, m11, Mf0, Mf1, h = slow_point_dynamics(arm, qs, dqs)
        # J_tip' F at q_f = 0: X1 = l1 [c1; s1], X2 = l2 [c12; s12]
        c12, s12_ = math.cos(t1 + t2), math.sin(t1 + t2)
        P2x, P2y = -l2 * s12_, l2 * c12                  # perp(X2)
        P1x, P1y = -l1 * sa1, l1 * ca1                   # perp(X1)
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

    # --- adaptation, eq. 29 and eq. 36' with sigma (Remark 2), exact ZOH over T; with
    # gravity the gravity moments p5, p6 are known and held
    if g:
        A4n, A5n, B4n, B5n = A4, A5, B4, B5
    else:
        A4n, A5n = a1 * A4 + b1 * (-w14 * e_f), a1 * A5 + b1 * (-w15 * e_f)
        B4n, B5n = a2 * B4 + b2 * (w24 * s), a2 * B5 + b2 * (w25 * s)
    xn = (x[0] + 1.0,
          a1 * A0 + b1 * (-w10 * e_f), a1 * A1 + b1 * (-w11 * e_f), a1 * A2 + b1 * (-w12_ * e_f),
          a1 * A3 + b1 * (-w13 * e_f), A4n, A5n,
          a2 * B0 + b2 * (w20 * s), a2 * B1 + b2 * (w21 * s), a2 * B2 + b2 * (w22 * s),
          a2 * B3 + b2 * (w23 * s), B4n, B5n,
          tn0, tn1)
    torque = (tb0 + to0, tb1 + to1, tb0, tb1, to0, to1)      # tau, tau_bar, tau_f
    if delayed:       # apply the torque of the last sample, hold this one's until the next
        xn += torque
        torque = tuple(x[3 + 2 * N_THETA:9 + 2 * N_THETA])
    else:
        xn += (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    # the outputs in the order of OUTPUTS
    return xn, (*torque, *th1, *th2, s, e, e_f, f_mn, f_mt, r_n, r_t, dr_n, dr_t,
                math.sqrt(xi2))
