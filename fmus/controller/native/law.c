/* The controller's law of one sample, in C: fmus/controller/scalar.py (_step_scalar), the
 * nominal arm's M and C q' + G at the slow point (fmus/plant/scalar.py, dynamics without
 * tau), the edge geometry (fmus/process/edge.py: local, jacobian_rate, sgn_reg). Written
 * in the Python code's floating-point operation order: compiled with -ffp-contract=off it
 * gives the same doubles (tests/native/test_controller_native.py). */
#include "fpcontract.h"

#include <math.h>

#include "law.h"
#include "pyhypot.h"
#include "pymax.h"

/* ------------------------------------------------------------------ edge geometry (edge.py) */

double ctl_hypot(double x, double y) { return py_hypot(x, y); }

void ctl_edge_local(const EdgeGeometry *e, double x1, double x2, double o[10])
{
    if (e->kind == 0) {
        o[0] = x1 - e->L; o[1] = x2;
        o[2] = 1.0; o[3] = 0.0; o[4] = 0.0; o[5] = 1.0;
        o[6] = 1.0; o[7] = 0.0; o[8] = 0.0; o[9] = 1.0;
    } else if (e->kind == 2) {
        /* grad r_n = n, grad r_t = g t, g = 1 / (1 - k r_n) */
        double c[7], g;
        contour_locate(&e->contour, x1, x2, c);
        g = 1.0 / (1.0 - c[6] * c[0]);
        o[0] = c[0]; o[1] = c[1];
        o[2] = c[2]; o[3] = c[3]; o[4] = g * c[4]; o[5] = g * c[5];
        o[6] = c[2]; o[7] = c[3]; o[8] = c[4]; o[9] = c[5];
    } else {
        double R = e->R, d1 = x1 - e->c1, d2 = x2 - e->c2;
        double rho2 = d1 * d1 + d2 * d2, rho = sqrt(rho2), hyp = ctl_hypot(d1, d2);
        o[0] = R - hyp; o[1] = R * atan2(d2, -d1);
        o[2] = -d1 / rho; o[3] = -d2 / rho; o[4] = R * d2 / rho2; o[5] = -R * d1 / rho2;
        o[6] = -d1 / hyp; o[7] = -d2 / hyp; o[8] = d2 / hyp; o[9] = -d1 / hyp;
    }
}

void ctl_edge_jacobian_rate(const EdgeGeometry *e, double x1, double x2, double v1, double v2,
                            double o[4])
{
    if (e->kind == 0) {
        o[0] = o[1] = o[2] = o[3] = 0.0;
    } else if (e->kind == 2) {
        /* dn/dt = -k g t (t.v), d(g t)/dt = k g^2 (t (n.v) + n (t.v)) */
        double c[7], g, tv, nv, a, b;
        contour_locate(&e->contour, x1, x2, c);
        g = 1.0 / (1.0 - c[6] * c[0]);
        tv = c[4] * v1 + c[5] * v2;
        nv = c[2] * v1 + c[3] * v2;
        a = -c[6] * g * tv;
        b = c[6] * g * g;
        o[0] = a * c[4]; o[1] = a * c[5];
        o[2] = b * (c[4] * nv + c[2] * tv);
        o[3] = b * (c[5] * nv + c[3] * tv);
    } else {
        double R = e->R, d1 = x1 - e->c1, d2 = x2 - e->c2;
        double rho2 = d1 * d1 + d2 * d2, rho = sqrt(rho2);
        double drho = (d1 * v1 + d2 * v2) / rho;
        o[0] = -(v1 * rho - d1 * drho) / rho2;
        o[1] = -(v2 * rho - d2 * drho) / rho2;
        o[2] = R * (v2 * rho2 - 2.0 * d2 * rho * drho) / pow(rho2, 2.0);
        o[3] = -R * (v1 * rho2 - 2.0 * d1 * rho * drho) / pow(rho2, 2.0);
    }
}

/* min(1.0, max(-1.0, v / v_reg)) as Python's min and max choose (NaN gives -1.0) */
static double sgn_reg(double v, double v_reg)
{
    double x = v / v_reg, m = (x > -1.0) ? x : -1.0;
    return (m < 1.0) ? m : 1.0;
}

/* ------------------------------------------------------------------ the static sag (controller scalar.py) */

/* plant statics.static_sag_scalar: the fixed point q_f <- -K^-1 G_f(q_r, q_f) with each link's 2 x 2
 * stiffness block, G the bias at rest. 0: converged (sag); 1: not converged. */
int ctl_static_sag(const LawConstants *c, double t1, double t2, double sag[4])
{
    const double *K = c->Kf;
    const double k00 = K[0], k01 = K[1], k10 = K[4], k11 = K[5];
    const double k22 = K[10], k23 = K[11], k32 = K[14], k33 = K[15];
    const double dk1 = k00 * k11 - k01 * k10, dk2 = k22 * k33 - k23 * k32;
    double q[6] = {0.0}, rest[6] = {0.0}, mh[27], n0, n1, n2, n3, step;
    const double *h = mh + 21;
    int it;
    q[0] = t1; q[1] = t2;
    for (it = 0; it < CTL_SAG_ITERATIONS; it++) {
        if (twolink_mass_and_bias(&c->arm, q, rest, 0.0, 0.0, mh, mh + 21) != TWOLINK_OK)
            return 1;
        n0 = -(k11 * h[2] - k01 * h[3]) / dk1;
        n1 = -(k00 * h[3] - k10 * h[2]) / dk1;
        n2 = -(k33 * h[4] - k23 * h[5]) / dk2;
        n3 = -(k22 * h[5] - k32 * h[4]) / dk2;
        step = py_max4(fabs(n0 - q[2]), fabs(n1 - q[3]), fabs(n2 - q[4]), fabs(n3 - q[5]));
        q[2] = n0; q[3] = n1; q[4] = n2; q[5] = n3;
        if (step <= CTL_SAG_RTOL * py_max4(fabs(n0), fabs(n1), fabs(n2), fabs(n3))) {
            sag[0] = n0; sag[1] = n1; sag[2] = n2; sag[3] = n3;
            return 0;
        }
    }
    return 1;
}

/* ------------------------------------------------------------------ the sample (controller scalar.py) */

LawResult ctl_law(const LawConstants *c, const double x[CTL_N_STATE], const double u[CTL_N_IN],
                  double xn[CTL_N_STATE], double y[CTL_N_OUT])
{
    const double l1 = c->l1, l2 = c->l2, p11 = c->phi11, p12 = c->phi12, p21 = c->phi21;
    const double p22 = c->phi22, s11 = c->dphi11, s12 = c->dphi12;
    const double K_r = c->K_r, K_p = c->K_p, lambda_d = c->lambda_d, K_dn = c->K_dn;
    const double g = c->g, a1 = c->a1, b1 = c->b1, a2 = c->a2, b2 = c->b2;
    const double *th1 = x + 1, *th2 = x + 1 + CTL_N_THETA, *Kf = c->Kf;
    const double tf0 = x[1 + 2 * CTL_N_THETA], tf1 = x[2 + 2 * CTL_N_THETA];
    const double t1 = u[0], t2 = u[1], w1 = u[2], w12 = u[3];
    const double *qf = u + 4, *dqf = u + 8;
    const double lam = u[12], f_t = u[13], r_td = u[14], dr_td = u[15], ddr_td = u[16];
    double d11, d12, d21, d22, v11, v12, v21, v22, e1, e2, de1, de2, al2, w2;
    double ca1, sa1, ca2, sa2, X1x, X1y, X2x, X2y, V1x, V1y, V2x, V2y, xt1, xt2, vt1, vt2;
    double j10, j20, j11, j21, jd10, jd20, jd11, jd21, L[10], F[4];
    double r_n, r_t, E00, E01, E10, E11, n1, n2, tw1, tw2, dr_n, dr_t;
    double J00, J01, J10, J11, Jd00, Jd01, Jd10, Jd11;
    double e, de, s, uu, du, det, i00, i01, i10, i11, va0, va1, g0, g1, aa0, aa1;
    double c2, s2, cor1, cor2, gc1, gc12, Y0[6], Y1[6], W1[6], W2[6];
    double f_tc, f_mt, e_f, f_mn, tb0, tb1, sum;
    double Fx, Fy, qs[6], dqs[6], mh[27], c12, s12_, P2x, P2y, P1x, P1y, gP2, gn1, gn2;
    double Q0, Q1, dm, ar0, ar1, z[4], eta[8], to0, to1, tn0, tn1, xi2;
    double sag[4] = {0.0}, Gn = 0.0, Gt = 0.0;
    int i, j;

    if (isinf(t1)) return LAW_MATH_DOMAIN;      /* math.cos(t1) raises */
    if (c->deflected) {
        d11 = qf[0]; d12 = qf[1]; d21 = qf[2]; d22 = qf[3];
        v11 = dqf[0]; v12 = dqf[1]; v21 = dqf[2]; v22 = dqf[3];
    } else {
        d11 = d12 = d21 = d22 = v11 = v12 = v21 = v22 = 0.0;
    }
    e1 = p11 * d11 + p12 * d12;
    e2 = p21 * d21 + p22 * d22;
    de1 = p11 * v11 + p12 * v12;
    de2 = p21 * v21 + p22 * v22;
    al2 = t1 + (t2 + s11 * d11 + s12 * d12);
    w2 = w1 + w12 + s11 * v11 + s12 * v12;
    if (isinf(al2)) return LAW_MATH_DOMAIN;
    ca1 = cos(t1); sa1 = sin(t1);
    ca2 = cos(al2); sa2 = sin(al2);
    X1x = ca1 * l1 - sa1 * e1; X1y = sa1 * l1 + ca1 * e1;
    X2x = ca2 * l2 - sa2 * e2; X2y = sa2 * l2 + ca2 * e2;
    V1x = -w1 * X1y - de1 * sa1; V1y = w1 * X1x + de1 * ca1;
    V2x = -w2 * X2y - de2 * sa2; V2y = w2 * X2x + de2 * ca2;
    xt1 = X1x + X2x; xt2 = X1y + X2y;
    vt1 = V1x + V2x; vt2 = V1y + V2y;
    j10 = -X1y - X2y; j20 = X1x + X2x;
    j11 = -X2y; j21 = X2x;
    jd10 = -V1y - V2y; jd20 = V1x + V2x;
    jd11 = -V2y; jd21 = V2x;
    ctl_edge_local(&c->edge, xt1, xt2, L);
    r_n = L[0]; r_t = L[1]; E00 = L[2]; E01 = L[3]; E10 = L[4]; E11 = L[5];
    n1 = L[6]; n2 = L[7]; tw1 = L[8]; tw2 = L[9];
    ctl_edge_jacobian_rate(&c->edge, xt1, xt2, vt1, vt2, F);
    dr_n = E00 * vt1 + E01 * vt2;
    dr_t = E10 * vt1 + E11 * vt2;
    J00 = E00 * j10 + E01 * j20; J01 = E00 * j11 + E01 * j21;
    J10 = E10 * j10 + E11 * j20; J11 = E10 * j11 + E11 * j21;
    Jd00 = F[0] * j10 + F[1] * j20 + E00 * jd10 + E01 * jd20;
    Jd01 = F[0] * j11 + F[1] * j21 + E00 * jd11 + E01 * jd21;
    Jd10 = F[2] * j10 + F[3] * j20 + E10 * jd10 + E11 * jd20;
    Jd11 = F[2] * j11 + F[3] * j21 + E10 * jd11 + E11 * jd21;

    /* motion part, eq. 25-28 */
    e = r_t - r_td;
    de = dr_t - dr_td;
    s = de + K_r * e;
    uu = K_r * e - dr_td;
    du = K_r * de - ddr_td;
    det = J00 * J11 - J01 * J10;
    if (det == 0.0 || !isfinite(det)) return LAW_SINGULAR;
    i00 = J11 / det; i01 = -J01 / det; i10 = -J10 / det; i11 = J00 / det;
    va0 = i01 * uu; va1 = i11 * uu;
    g0 = -(Jd00 * va0 + Jd01 * va1);
    g1 = du - (Jd10 * va0 + Jd11 * va1);
    aa0 = i00 * g0 + i01 * g1; aa1 = i10 * g0 + i11 * g1;
    if (isinf(t2)) return LAW_MATH_DOMAIN;
    c2 = cos(t2); s2 = sin(t2);
    cor1 = s2 * (-w12 * va0 - (w1 + w12) * va1);
    cor2 = s2 * w1 * va0;
    /* gravity is known (readme: gravity): the regressors without their gravity columns,
     * G_bar = J^-T G_r(q) of the nominal arm fed forward, at the measured deflections (the
     * sag with the rigid kinematics) */
    gc1 = gc12 = 0.0;
    if (g != 0.0) {
        double rest[6] = {0.0};
        if (ctl_static_sag(c, t1, t2, sag)) return LAW_NO_STATIC_SAG;
        qs[0] = t1; qs[1] = t2;
        if (c->deflected) {
            qs[2] = d11; qs[3] = d12; qs[4] = d21; qs[5] = d22;
        } else {
            for (i = 0; i < 4; i++) qs[2 + i] = sag[i];
        }
        if (twolink_mass_and_bias(&c->arm, qs, rest, 0.0, 0.0, mh, mh + 21) != TWOLINK_OK)
            return LAW_MATH_DOMAIN;
        Gn = i00 * mh[21] + i10 * mh[22];
        Gt = i01 * mh[21] + i11 * mh[22];
    }
    Y0[0] = aa0; Y0[1] = aa1; Y0[2] = c2 * (2.0 * aa0 + aa1) + cor1; Y0[3] = 0.0;
    Y0[4] = -gc1; Y0[5] = -gc12;
    Y1[0] = 0.0; Y1[1] = aa0 + aa1; Y1[2] = c2 * aa0 + cor2; Y1[3] = aa1; Y1[4] = 0.0;
    Y1[5] = -gc12;
    for (i = 0; i < 6; i++) {
        W1[i] = i00 * Y0[i] + i10 * Y1[i];
        W2[i] = i01 * Y0[i] + i11 * Y1[i];
    }
    f_tc = -f_t * sgn_reg(dr_td, c->v_reg);
    e_f = lambda_d - lam;
    sum = W2[0] * th2[0];
    for (i = 1; i < 6; i++) sum += W2[i] * th2[i];
    if (g != 0.0) f_mt = -sum + Gt - f_tc - K_p * s;     /* eq. 28 */
    else f_mt = -sum - f_tc - K_p * s;
    sum = W1[0] * th1[0];
    for (i = 1; i < 6; i++) sum += W1[i] * th1[i];
    if (g != 0.0) f_mn = -sum + Gn + lambda_d - K_dn * dr_n;   /* eq. 33 */
    else f_mn = -sum + lambda_d - K_dn * dr_n;
    tb0 = J00 * f_mn + J10 * f_mt;
    tb1 = J01 * f_mn + J11 * f_mt;

    /* fast part, eq. 15, 22, 39: z_bar at the slow point (q_f = the static sag, zero
     * without gravity; dq_f = 0) */
    Fx = -lam * n1 + f_tc * tw1;
    Fy = -lam * n2 + f_tc * tw2;
    qs[0] = t1; qs[1] = t2; dqs[0] = w1; dqs[1] = w12;
    for (i = 2; i < 6; i++) { qs[i] = sag[i - 2]; dqs[i] = 0.0; }
    if (twolink_mass_and_bias(&c->arm, qs, dqs, 0.0, 0.0, mh, mh + 21) != TWOLINK_OK)
        return LAW_MATH_DOMAIN;
    if (g != 0.0) {
        /* J_tip' F at the sagged arm (scalar.py) */
        double se1 = p11 * sag[0] + p12 * sag[1], se2 = p21 * sag[2] + p22 * sag[3];
        double sal2 = t1 + (t2 + s11 * sag[0] + s12 * sag[1]);
        c12 = cos(sal2); s12_ = sin(sal2);
        P2x = -(s12_ * l2 + c12 * se2); P2y = c12 * l2 - s12_ * se2;
        P1x = -(sa1 * l1 + ca1 * se1); P1y = ca1 * l1 - sa1 * se1;
    } else {
        if (isinf(t1 + t2)) return LAW_MATH_DOMAIN;
        c12 = cos(t1 + t2); s12_ = sin(t1 + t2);
        P2x = -l2 * s12_; P2y = l2 * c12;
        P1x = -l1 * sa1; P1y = l1 * ca1;
    }
    gP2 = P2x * Fx + P2y * Fy;
    gn1 = -sa1 * Fx + ca1 * Fy;
    gn2 = -s12_ * Fx + c12 * Fy;
    Q0 = P1x * Fx + P1y * Fy + gP2 - mh[21] + tb0;
    Q1 = gP2 - mh[22] + tb1;
    dm = mh[0] * mh[6] - mh[1] * mh[1];
    ar0 = (mh[6] * Q0 - mh[1] * Q1) / dm;
    ar1 = (mh[0] * Q1 - mh[1] * Q0) / dm;
    /* M_fr columns: M[2 + j][0] = mh[2 + j], M[2 + j][1] = mh[7 + j] */
    z[0] = (p11 * gn1 + s11 * gP2 - mh[23]) - (mh[2] * ar0 + mh[7] * ar1);
    z[1] = (p12 * gn1 + s12 * gP2 - mh[24]) - (mh[3] * ar0 + mh[8] * ar1);
    z[2] = (p21 * gn2 - mh[25]) - (mh[4] * ar0 + mh[9] * ar1);
    z[3] = (p22 * gn2 - mh[26]) - (mh[5] * ar0 + mh[10] * ar1);
    for (i = 0; i < 4; i++) {
        const double *r = Kf + 4 * i;
        eta[i] = r[0] * qf[0] + r[1] * qf[1] + r[2] * qf[2] + r[3] * qf[3] - z[i];
        eta[4 + i] = r[0] * dqf[0] + r[1] * dqf[1] + r[2] * dqf[2] + r[3] * dqf[3];
    }
    if (c->fast_on) {
        double bd[2];
        to0 = tf0; to1 = tf1;
        for (i = 0; i < 2; i++) {
            const double *r = c->Bd + 8 * i;
            bd[i] = r[0] * eta[0];
            for (j = 1; j < 8; j++) bd[i] += r[j] * eta[j];
        }
        tn0 = c->Ad[0] * tf0 + c->Ad[1] * tf1 + bd[0];
        tn1 = c->Ad[2] * tf0 + c->Ad[3] * tf1 + bd[1];
    } else {
        to0 = to1 = tn0 = tn1 = 0.0;
    }
    xi2 = 0.0;
    for (i = 0; i < 4; i++) {
        const double *r = c->Si1 + 4 * i;
        double v = r[0] * eta[0] + r[1] * eta[1] + r[2] * eta[2] + r[3] * eta[3];
        xi2 += v * v;
    }
    for (i = 0; i < 4; i++) {
        const double *r = c->Si2 + 4 * i;
        double v = r[0] * eta[4] + r[1] * eta[5] + r[2] * eta[6] + r[3] * eta[7];
        xi2 += v * v;
    }

    /* adaptation, eq. 29 and 36' with sigma (Remark 2), exact ZOH over T */
    xn[0] = x[0] + 1.0;
    for (i = 0; i < 6; i++) {
        xn[1 + i] = a1 * th1[i] + b1 * (-W1[i] * e_f);
        xn[7 + i] = a2 * th2[i] + b2 * (W2[i] * s);
    }
    if (g != 0.0) {             /* the gravity moments p5, p6: known, held */
        xn[5] = th1[4]; xn[6] = th1[5]; xn[11] = th2[4]; xn[12] = th2[5];
    }
    xn[13] = tn0;
    xn[14] = tn1;
    y[0] = tb0 + to0; y[1] = tb1 + to1; y[2] = tb0; y[3] = tb1; y[4] = to0; y[5] = to1;
    for (i = 0; i < 6; i++) { y[6 + i] = th1[i]; y[12 + i] = th2[i]; }
    y[18] = s; y[19] = e; y[20] = e_f; y[21] = f_mn; y[22] = f_mt;
    y[23] = r_n; y[24] = r_t; y[25] = dr_n; y[26] = dr_t; y[27] = sqrt(xi2);
    /* compute_delay: apply the torque of the last sample (tau, tau_bar, tau_f), hold this
     * one's until the next */
    for (i = 0; i < 6; i++) {
        if (c->delayed) {
            xn[15 + i] = y[i];
            y[i] = x[15 + i];
        } else {
            xn[15 + i] = 0.0;
        }
    }
    return LAW_OK;
}
