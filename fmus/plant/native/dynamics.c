/* PlantNative: the arm's equations in scalars, two links with two modes each.
 *
 * Each function is the C form of the function of fmus/plant/scalar.py named in its comment,
 * written in the same floating-point operation order (Python evaluates a + b + c as
 * (a + b) + c, and a * b * c as (a * b) * c), so that both give the same doubles from the
 * same constants. cos and sin are the C library's, which is what Python's math module
 * calls. Compile without floating-point contraction (-ffp-contract=off).
 */
#include "fpcontract.h"

#include <math.h>

#include "model.h"

/* scalar.dynamics with tau: q'' from M q'' = [tau; 0] - h - D q' - K q by the Cholesky
 * factor of M in the order (d21, d22, t1, t2, d11, d12), its constant part in c->i4 ...
 * (scalar.Factor). 2 where a pivot is not positive. */
TwoLinkStatus plant_forward_dynamics(const PlantConstants *c, const double q[6],
                                     const double dq[6], double F0, double F1,
                                     const double tau[2], double ddq[6])
{
    double m[21], h[6];
    const double i4 = c->i4, L54 = c->L54, i5 = c->i5, L14 = c->L14, L15 = c->L15,
        S11 = c->S11;
    const double d11 = q[2], d12 = q[3], d21 = q[4], d22 = q[5];
    const double v11 = dq[2], v12 = dq[3], v21 = dq[4], v22 = dq[5];
    double m00, m01, m02, m03, m04, m05, m11, m12, m13, m22, m23, m24, m25, m33, m34, m35;
    double r0, r1, r2, r3, r4, r5, L04, L05, L24, L25, L34, L35, piv;
    double a00, j0, a10, a20, a30, a11, j1, a21, a31, a22, j2, a32, a33, j3;
    double y0, y1, y2, y3, y4, y5, x0, x1, x2, x3, x4, x5;

    TwoLinkStatus rc = twolink_mass_and_bias(&c->arm, q, dq, F0, F1, m, h);
    if (rc != TWOLINK_OK) return rc;
    m00 = m[0]; m01 = m[1]; m02 = m[2]; m03 = m[3]; m04 = m[4]; m05 = m[5];
    m11 = m[6]; m12 = m[7]; m13 = m[8];
    m22 = m[11]; m23 = m[12]; m24 = m[13]; m25 = m[14];
    m33 = m[15]; m34 = m[16]; m35 = m[17];
    /* right-hand side */
    r0 = tau[0] - h[0];
    r1 = tau[1] - h[1];
    r2 = -h[2] - c->D2 * v11 - (c->k22 * d11 + c->k23 * d12);
    r3 = -h[3] - c->D3 * v12 - (c->k32 * d11 + c->k33 * d12);
    r4 = -h[4] - c->D4 * v21 - (c->k44 * d21 + c->k45 * d22);
    r5 = -h[5] - c->D5 * v22 - (c->k54 * d21 + c->k55 * d22);
    /* the first two columns of L on the rows t1, d11, d12 (row t2: constant) */
    L04 = m04 * i4;
    L05 = (m05 - L04 * L54) * i5;
    L24 = m24 * i4;
    L25 = (m25 - L24 * L54) * i5;
    L34 = m34 * i4;
    L35 = (m35 - L34 * L54) * i5;
    /* the factor a of the Schur complement M[:4, :4] - L[:4, 4:] L[:4, 4:]^T */
    piv = m00 - L04 * L04 - L05 * L05;
    if (piv <= 0.0) return TWOLINK_NOT_POSITIVE_DEFINITE;
    a00 = sqrt(piv);
    j0 = 1.0 / a00;
    a10 = (m01 - L04 * L14 - L05 * L15) * j0;
    a20 = (m02 - L04 * L24 - L05 * L25) * j0;
    a30 = (m03 - L04 * L34 - L05 * L35) * j0;
    piv = m11 - S11 - a10 * a10;
    if (piv <= 0.0) return TWOLINK_NOT_POSITIVE_DEFINITE;
    a11 = sqrt(piv);
    j1 = 1.0 / a11;
    a21 = (m12 - L14 * L24 - L15 * L25 - a20 * a10) * j1;
    a31 = (m13 - L14 * L34 - L15 * L35 - a30 * a10) * j1;
    piv = m22 - L24 * L24 - L25 * L25 - a20 * a20 - a21 * a21;
    if (piv <= 0.0) return TWOLINK_NOT_POSITIVE_DEFINITE;
    a22 = sqrt(piv);
    j2 = 1.0 / a22;
    a32 = (m23 - L24 * L34 - L25 * L35 - a30 * a20 - a31 * a21) * j2;
    piv = m33 - L34 * L34 - L35 * L35 - a30 * a30 - a31 * a31 - a32 * a32;
    if (piv <= 0.0) return TWOLINK_NOT_POSITIVE_DEFINITE;
    a33 = sqrt(piv);
    j3 = 1.0 / a33;
    /* forward substitution L y = r, back substitution L^T x = y */
    y4 = r4 * i4;
    y5 = (r5 - L54 * y4) * i5;
    y0 = (r0 - L04 * y4 - L05 * y5) * j0;
    y1 = (r1 - L14 * y4 - L15 * y5 - a10 * y0) * j1;
    y2 = (r2 - L24 * y4 - L25 * y5 - a20 * y0 - a21 * y1) * j2;
    y3 = (r3 - L34 * y4 - L35 * y5 - a30 * y0 - a31 * y1 - a32 * y2) * j3;
    x3 = y3 * j3;
    x2 = (y2 - a32 * x3) * j2;
    x1 = (y1 - a21 * x2 - a31 * x3) * j1;
    x0 = (y0 - a10 * x1 - a20 * x2 - a30 * x3) * j0;
    x5 = (y5 - L05 * x0 - L15 * x1 - L25 * x2 - L35 * x3) * i5;
    x4 = (y4 - L54 * x5 - L04 * x0 - L14 * x1 - L24 * x2 - L34 * x3) * i4;
    ddq[0] = x0; ddq[1] = x1; ddq[2] = x2; ddq[3] = x3; ddq[4] = x4; ddq[5] = x5;
    return 0;
}

/* scalar.tip_position_and_velocity */
void plant_tip(const PlantConstants *c, const double q[6], const double dq[6], double xv[4])
{
    const TwoLinkConstants *a = &c->arm;
    const double l1 = a->l1, l2 = a->l2, p1 = a->p1, p2 = a->p2, P1 = a->P1, P2 = a->P2,
        s1 = a->s1, s2 = a->s2;
    const double t1 = q[0], t2 = q[1], d11 = q[2], d12 = q[3], d21 = q[4], d22 = q[5];
    double e1 = p1 * d11 + p2 * d12, e2 = P1 * d21 + P2 * d22;
    double al2 = t1 + (t2 + s1 * d11 + s2 * d12);
    double ca1 = cos(t1), sa1 = sin(t1), ca2 = cos(al2), sa2 = sin(al2);
    double w2, ux, uy, vx, vy;
    xv[0] = ca1 * l1 - sa1 * e1 + ca2 * l2 - sa2 * e2;
    xv[1] = sa1 * l1 + ca1 * e1 + sa2 * l2 + ca2 * e2;
    if (dq == NULL) return;
    w2 = dq[0] + dq[1] + s1 * dq[2] + s2 * dq[3];
    /* link-frame velocities: of link 1's tip in frame 1, of link 2's tip relative to it */
    ux = -dq[0] * e1;
    uy = dq[0] * l1 + p1 * dq[2] + p2 * dq[3];
    vx = -w2 * e2;
    vy = w2 * l2 + P1 * dq[4] + P2 * dq[5];
    xv[2] = ca1 * ux - sa1 * uy + ca2 * vx - sa2 * vy;
    xv[3] = sa1 * ux + ca1 * uy + sa2 * vx + ca2 * vy;
}

/* scalar.root_strain */
void plant_root_strain(const PlantConstants *c, const double q[6], double strain[2])
{
    strain[0] = c->half_thick1 * (c->dd11 * q[2] + c->dd12 * q[3]);
    strain[1] = c->half_thick2 * (c->dd21 * q[4] + c->dd22 * q[5]);
}

/* scalar.kinetic_energy + scalar.potential_energy; 1 where an angle is infinite */
int plant_energy(const PlantConstants *c, const double q[6], const double dq[6], double *E)
{
    static const double zero[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    double m[21], h[6], T, V;
    const double w0 = dq[0], w1 = dq[1], w2 = dq[2], w3 = dq[3], w4 = dq[4], w5 = dq[5];
    const double t1 = q[0], t2 = q[1], d11 = q[2], d12 = q[3], d21 = q[4], d22 = q[5];
    if (twolink_mass_and_bias(&c->arm, q, zero, 0.0, 0.0, m, h) != TWOLINK_OK) return 1;
    T = (0.5 * (m[0] * w0 * w0 + m[6] * w1 * w1 + m[11] * w2 * w2 + m[15] * w3 * w3
                + m[18] * w4 * w4 + m[20] * w5 * w5)
         + w0 * (m[1] * w1 + m[2] * w2 + m[3] * w3 + m[4] * w4 + m[5] * w5)
         + w1 * (m[7] * w2 + m[8] * w3 + m[9] * w4 + m[10] * w5)
         + w2 * (m[12] * w3 + m[13] * w4 + m[14] * w5) + w3 * (m[16] * w4 + m[17] * w5)
         + w4 * m[19] * w5);
    V = 0.5 * (d11 * (c->k22 * d11 + c->k23 * d12) + d12 * (c->k32 * d11 + c->k33 * d12)
               + d21 * (c->k44 * d21 + c->k45 * d22) + d22 * (c->k54 * d21 + c->k55 * d22));
    if (c->arm.g != 0.0) {
        double e1 = c->arm.p1 * d11 + c->arm.p2 * d12;
        double al2 = t1 + (t2 + c->arm.s1 * d11 + c->arm.s2 * d12);
        double ca1 = cos(t1), sa1 = sin(t1), ca2 = cos(al2), sa2 = sin(al2);
        /* first moments (with the point masses folded in) times the heights of P_k */
        V += c->arm.g * (c->arm.n1 * sa1 + (c->arm.n2 * d11 + c->arm.n3 * d12) * ca1
                     + c->arm.o0 * (sa1 * c->arm.l1 + ca1 * e1) + c->arm.o1 * sa2
                     + (c->arm.o2 * d21 + c->arm.o3 * d22) * ca2);
    }
    *E = T + V;
    return 0;
}
