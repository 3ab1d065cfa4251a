/* PlantNative: the arm's equations in scalars, two links with two modes each.
 *
 * Each function is the C form of the function of fmus/plant/scalar.py named in its comment,
 * written in the same floating-point operation order (Python evaluates a + b + c as
 * (a + b) + c, and a * b * c as (a * b) * c), so that both give the same doubles from the
 * same constants. cos and sin are the C library's, which is what Python's math module
 * calls. Compile without floating-point contraction (-ffp-contract=off).
 */
#include <math.h>

#include "model.h"

/* no fused multiply-add, whatever the build flags (fmpy's CMake build of the sources uses
 * gnu99, where GCC contracts a * b + c on targets with FMA, e.g. aarch64) */
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize ("fp-contract=off")
#endif

/* scalar.dynamics: M (upper triangle) and h = C q' + G - J^T F. Returns 1 where Python's
 * math.cos would raise (an infinite angle), as scalar.dynamics does for t1. */
int plant_mass_and_bias(const PlantConstants *c, const double q[6], const double dq[6],
                        double F0, double F1, double m[21], double h[6])
{
    const double l1 = c->l1, l2 = c->l2, p1 = c->p1, p2 = c->p2, P1 = c->P1, P2 = c->P2,
        s1 = c->s1, s2 = c->s2;
    const double c02 = c->c02, c03 = c->c03, c23 = c->c23, s11 = c->s11, s12 = c->s12,
        s22 = c->s22, a22 = c->a22, a23 = c->a23, a33 = c->a33;
    const double G00 = c->G00, G01 = c->G01, G02 = c->G02, G03 = c->G03, G22 = c->G22,
        G23 = c->G23, G33 = c->G33;
    const double n1 = c->n1, n2 = c->n2, n3 = c->n3, o0 = c->o0, o1 = c->o1, o2 = c->o2,
        o3 = c->o3, g = c->g;
    const double *M = c->mass;
    const double t1 = q[0], t2 = q[1], d11 = q[2], d12 = q[3], d21 = q[4], d22 = q[5];
    const double w1 = dq[0], w12 = dq[1], v11 = dq[2], v12 = dq[3], v21 = dq[4], v22 = dq[5];
    double e1, be, cb, sb, u1, u2, g2, q00, q02, q12, q03, q13, q04, q14, f1, f2, q22, qa;
    double w2, w1s, w2s, h0, h2, h3, arx, ary, bx0, by0, gx0, gy0, z0, z1, z2, z3, z4;

    if (isinf(t1)) return 1;
    e1 = p1 * d11 + p2 * d12;                 /* deflection at the tip of link 1 */
    be = t2 + s1 * d11 + s2 * d12;            /* beta = alpha_2 - alpha_1 */
    if (isinf(be)) return 1;
    cb = cos(be);
    sb = sin(be);
    /* M: link 1's variable term and the 8 variable entries of link 2's Q */
    u1 = a22 * d11 + a23 * d12;               /* G1ff d1 */
    u2 = a23 * d11 + a33 * d12;
    g2 = G02 * d21 + G03 * d22;
    q00 = G00 * e1 * e1;
    q02 = e1 * (G01 * sb + g2 * cb);
    q12 = G01 * cb - g2 * sb;
    q03 = G02 * sb * e1;
    q13 = G02 * cb;
    q04 = G03 * sb * e1;
    q14 = G03 * cb;
    f1 = G22 * d21 + G23 * d22;               /* G2ff d2 */
    f2 = G23 * d21 + G33 * d22;
    q22 = d21 * f1 + d22 * f2;
    qa = q22 + q02;
    m[0] = M[0] + d11 * u1 + d12 * u2 + q00 + qa + q02 + 2.0 * l1 * q12;   /* t1_t1 */
    m[1] = M[1] + qa + l1 * q12;
    m[2] = M[2] + qa * s1 + q12 * c02;
    m[3] = M[3] + qa * s2 + q12 * c03;
    m[4] = M[4] + q03 + l1 * q13;
    m[5] = M[5] + q04 + l1 * q14;
    m[6] = M[6] + q22;                                                   /* t2_t2 */
    m[7] = M[7] + q22 * s1 + q12 * p1;
    m[8] = M[8] + q22 * s2 + q12 * p2;
    m[9] = M[9];
    m[10] = M[10];
    m[11] = M[11] + q22 * s11 + 2.0 * q12 * p1 * s1;                     /* d11_d11 */
    m[12] = M[12] + q22 * s12 + q12 * c23;
    m[13] = M[13] + q13 * p1;
    m[14] = M[14] + q14 * p1;
    m[15] = M[15] + q22 * s22 + 2.0 * q12 * p2 * s2;                     /* d12_d12 */
    m[16] = M[16] + q13 * p2;
    m[17] = M[17] + q14 * p2;
    m[18] = M[18];                                                       /* d21_d21 */
    m[19] = M[19];
    m[20] = M[20];
    /* velocity products: link 1 (Coriolis and centrifugal terms of its modes) */
    w2 = w1 + w12 + s1 * v11 + s2 * v12;      /* alpha_2' */
    w1s = w1 * w1;
    w2s = w2 * w2;
    h0 = 2.0 * w1 * (u1 * v11 + u2 * v12);
    h2 = -w1s * u1;
    h3 = -w1s * u2;
    /* link 2: its base accelerating with link 1's tip, in link 2's frame */
    arx = -l1 * w1s - 2.0 * w1 * (p1 * v11 + p2 * v12);
    ary = -w1s * e1;
    bx0 = cb * arx + sb * ary;
    by0 = cb * ary - sb * arx;
    gx0 = G00 * bx0 - G01 * w2s - 2.0 * w2 * (G02 * v21 + G03 * v22);   /* (G2 bx)_0 */
    gy0 = G00 * by0 - w2s * g2;                                          /* (G2 by)_0 */
    z0 = e1 * (sb * gy0 - cb * gx0);          /* h_link2 = B^T z */
    z1 = sb * gx0 + cb * gy0;
    z2 = G01 * by0 - g2 * bx0 + 2.0 * w2 * (f1 * v21 + f2 * v22);
    z3 = G02 * by0 - w2s * f1;                /* centrifugal on link 2's modes */
    z4 = G03 * by0 - w2s * f2;
    /* tip force (-J^T F) and gravity, both in link 2's frame */
    if (g != 0.0 || F0 != 0.0 || F1 != 0.0) {
        double al2 = t1 + be, ca2, sa2, fx, fy, e2, gs, gc, hx, hy;
        if (isinf(al2)) return 1;
        ca2 = cos(al2);
        sa2 = sin(al2);
        fx = ca2 * F0 + sa2 * F1;
        fy = ca2 * F1 - sa2 * F0;
        e2 = P1 * d21 + P2 * d22;
        gs = g * sa2;
        gc = g * ca2;
        hx = fx - o0 * gs;
        hy = fy - o0 * gc;
        z0 += e1 * (cb * hx - sb * hy);
        z1 -= sb * hx + cb * hy;
        z2 += e2 * fx - l2 * fy + gc * o1 - gs * (o2 * d21 + o3 * d22);
        z3 += gc * o2 - P1 * fy;
        z4 += gc * o3 - P2 * fy;
        if (g != 0.0) {
            double ca1 = cos(t1), sa1 = sin(t1);
            h0 += g * (ca1 * n1 - sa1 * (n2 * d11 + n3 * d12));
            h2 += g * ca1 * n2;
            h3 += g * ca1 * n3;
        }
    }
    h0 += z0 + l1 * z1 + z2;                  /* B^T z, plus link 1's terms */
    h2 += p1 * z1 + s1 * z2;
    h3 += p2 * z1 + s2 * z2;
    h[0] = h0;
    h[1] = z2;
    h[2] = h2;
    h[3] = h3;
    h[4] = z3;
    h[5] = z4;
    return 0;
}

/* scalar.dynamics with tau: q'' from M q'' = [tau; 0] - h - D q' - K q by the Cholesky
 * factor of M in the order (d21, d22, t1, t2, d11, d12), its constant part in c->i4 ...
 * (scalar.Factor). 2 where a pivot is not positive. */
int plant_forward_dynamics(const PlantConstants *c, const double q[6], const double dq[6],
                           double F0, double F1, const double tau[2], double ddq[6])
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

    if (plant_mass_and_bias(c, q, dq, F0, F1, m, h)) return 1;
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
    if (piv <= 0.0) return 2;
    a00 = sqrt(piv);
    j0 = 1.0 / a00;
    a10 = (m01 - L04 * L14 - L05 * L15) * j0;
    a20 = (m02 - L04 * L24 - L05 * L25) * j0;
    a30 = (m03 - L04 * L34 - L05 * L35) * j0;
    piv = m11 - S11 - a10 * a10;
    if (piv <= 0.0) return 2;
    a11 = sqrt(piv);
    j1 = 1.0 / a11;
    a21 = (m12 - L14 * L24 - L15 * L25 - a20 * a10) * j1;
    a31 = (m13 - L14 * L34 - L15 * L35 - a30 * a10) * j1;
    piv = m22 - L24 * L24 - L25 * L25 - a20 * a20 - a21 * a21;
    if (piv <= 0.0) return 2;
    a22 = sqrt(piv);
    j2 = 1.0 / a22;
    a32 = (m23 - L24 * L34 - L25 * L35 - a30 * a20 - a31 * a21) * j2;
    piv = m33 - L34 * L34 - L35 * L35 - a30 * a30 - a31 * a31 - a32 * a32;
    if (piv <= 0.0) return 2;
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
    const double l1 = c->l1, l2 = c->l2, p1 = c->p1, p2 = c->p2, P1 = c->P1, P2 = c->P2,
        s1 = c->s1, s2 = c->s2;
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
    if (plant_mass_and_bias(c, q, zero, 0.0, 0.0, m, h)) return 1;
    T = (0.5 * (m[0] * w0 * w0 + m[6] * w1 * w1 + m[11] * w2 * w2 + m[15] * w3 * w3
                + m[18] * w4 * w4 + m[20] * w5 * w5)
         + w0 * (m[1] * w1 + m[2] * w2 + m[3] * w3 + m[4] * w4 + m[5] * w5)
         + w1 * (m[7] * w2 + m[8] * w3 + m[9] * w4 + m[10] * w5)
         + w2 * (m[12] * w3 + m[13] * w4 + m[14] * w5) + w3 * (m[16] * w4 + m[17] * w5)
         + w4 * m[19] * w5);
    V = 0.5 * (d11 * (c->k22 * d11 + c->k23 * d12) + d12 * (c->k32 * d11 + c->k33 * d12)
               + d21 * (c->k44 * d21 + c->k45 * d22) + d22 * (c->k54 * d21 + c->k55 * d22));
    if (c->g != 0.0) {
        double e1 = c->p1 * d11 + c->p2 * d12;
        double al2 = t1 + (t2 + c->s1 * d11 + c->s2 * d12);
        double ca1 = cos(t1), sa1 = sin(t1), ca2 = cos(al2), sa2 = sin(al2);
        /* first moments (with the point masses folded in) times the heights of P_k */
        V += c->g * (c->n1 * sa1 + (c->n2 * d11 + c->n3 * d12) * ca1
                     + c->o0 * (sa1 * c->l1 + ca1 * e1) + c->o1 * sa2
                     + (c->o2 * d21 + c->o3 * d22) * ca2);
    }
    *E = T + V;
    return 0;
}
