/* The two-link flexible arm with two clamped-mass modes per link in scalars: M(q) and
 * C(q, q') q' + G(q) - J^T F (fmus/plant/scalar.py dynamics), shared by the native plant and
 * the native controller's nominal arm.
 *
 * Written in scalar.py's floating-point operation order (Python evaluates a + b + c as
 * (a + b) + c, and a * b * c as (a * b) * c), so that both give the same doubles from the
 * same constants. cos and sin are the C library's, which is what Python's math module
 * calls. */
#include "fpcontract.h"

#include <math.h>

#include "twolink.h"

TwoLinkStatus twolink_mass_and_bias(const TwoLinkConstants *c, const double q[6],
                                    const double dq[6], double F0, double F1, double m[21],
                                    double h[6])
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

    if (isinf(t1)) return TWOLINK_INFINITE_ANGLE;
    e1 = p1 * d11 + p2 * d12;                 /* deflection at the tip of link 1 */
    be = t2 + s1 * d11 + s2 * d12;            /* beta = alpha_2 - alpha_1 */
    if (isinf(be)) return TWOLINK_INFINITE_ANGLE;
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
        if (isinf(al2)) return TWOLINK_INFINITE_ANGLE;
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
    return TWOLINK_OK;
}
