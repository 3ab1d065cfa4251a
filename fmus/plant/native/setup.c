/* PlantNative: the arm built once from its parameters (fmus/plant/modes.py, arm.py
 * build_chain for two links with two modes, scalar.constants).
 *
 * The same construction as the Python plant, with its own numerics where Python uses
 * library routines: the roots of the frequency equation by bisection to adjacent doubles
 * (Python: scipy's brentq, xtol 1e-15), the Gauss-Legendre rules by Newton's iteration on
 * the Legendre recurrence (Python: numpy's leggauss), the quadrature sums in plain loops
 * (Python: numpy's BLAS) and tanh from the C library (Python: numpy's own). The constants
 * therefore agree with Python's to rounding, not bit for bit (readme.md, "Agreement").
 */
#include "fpcontract.h"

#include <math.h>
#include <string.h>

#include "model.h"
#include "modes.h"

#define PI 3.141592653589793
/* fmus/plant/params.py G_ACC: gravity (m/s2) along -x2 when gravity = 1 */
#define G_ACC 9.81
/* Gauss-Legendre orders: modes.n_gauss(lam_max) = 60 + 6 ceil(lam_max), + 8 for the Gram
 * matrices (arm.build_chain): below 100 for any two-mode link (b l < 4.8), at most MAX_GAUSS */
#define MAX_GAUSS 256

/* ------------------------------------------------------------------ modes (modes.py) */

double plant_frequency_function(double lam, double mbar, double jbar)
{
    return modes_frequency_function(lam, mbar, jbar);
}

static int sign_of(double v) { return (v > 0.0) - (v < 0.0); }

/* the root in [a, b] (f(a) f(b) < 0): bisection until a and b are adjacent doubles; the
 * end with the smaller |f| */
static double bisect(double a, double b, double fa, double fb, double mbar, double jbar)
{
    for (;;) {
        double m = 0.5 * (a + b), fm;
        if (!(m > a && m < b)) break;
        fm = plant_frequency_function(m, mbar, jbar);
        if (fm == 0.0) return m;
        if (sign_of(fm) == sign_of(fa)) {
            a = m;
            fa = fm;
        } else {
            b = m;
            fb = fm;
        }
    }
    return fabs(fa) <= fabs(fb) ? a : b;
}

/* modes.clamped_mass_roots(2, mbar, jbar): sign changes on the grid lo + k dlam, the
 * grid taken 20 wide at a time, roots closer than 1e-9 to the previous one skipped; -1
 * where there are not 2 below 2 pi (a tip body or link out of the model's range) */
int plant_roots(double mbar, double jbar, double root[2])
{
    const double dlam = 2e-3;
    double lo = 1e-9;
    int n = 0;
    while (n < 2) {
        if (lo >= 2.0 * PI) return -1;
        long long k, len = (long long)ceil((lo + 20.0 + 1e-12 - lo) / dlam);
        double a = lo, fa = plant_frequency_function(a, mbar, jbar), b = a, fb = fa;
        for (k = 1; k < len && n < 2; k++) {
            double r;
            b = lo + (double)k * dlam;
            fb = plant_frequency_function(b, mbar, jbar);
            if (!isnan(fa) && !isnan(fb) && sign_of(fa) * sign_of(fb) <= 0) {
                r = fa == 0.0 ? a : bisect(a, b, fa, fb, mbar, jbar);
                if (n == 0 || r - root[n - 1] > 1e-9) root[n++] = r;
            }
            a = b;
            fa = fb;
        }
        lo = b;
    }
    return 0;
}

/* Gauss-Legendre points and weights of order n on [0, l] */
static void gauss_legendre(int n, double l, double *x, double *w)
{
    int i, j, it;
    for (i = 0; i < n; i++) {
        double z = cos(PI * (i + 0.75) / (n + 0.5)), dp = 1.0;
        for (it = 0; it < 100; it++) {
            double p0 = 1.0, p1 = z, z1;
            for (j = 2; j <= n; j++) {
                double p2 = ((2.0 * j - 1.0) * z * p1 - (j - 1.0) * p0) / j;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1.0);
            z1 = z;
            z = z1 - p1 / dp;
            if (fabs(z - z1) <= 1e-16 * fabs(z) + 1e-300) break;
        }
        x[n - 1 - i] = 0.5 * l * (z + 1.0);
        w[n - 1 - i] = 0.5 * l * (2.0 / ((1.0 - z * z) * dp * dp));
    }
}

/* one link's modes: phi_j = S_j/2 e^{b_j x} + D_j/2 e^{-b_j x} - C1_j cos - C2_j sin */
typedef struct {
    double lam[2], beta[2], omega[2], C1[2], C2[2], S[2], D[2];
} Modes;

/* Modes.eval: phi_j^(der)(x), j = 0, 1 */
static void mode_eval(const Modes *md, double x, int der, double v[2])
{
    modes_eval(md->beta, md->C1, md->C2, md->S, md->D, x, der, v);
}

static int n_gauss(double lam_max)
{
    int n = (int)(60 + 6 * ceil(lam_max));
    return n + 8 > MAX_GAUSS ? MAX_GAUSS - 8 : n;
}

/* modes.clamped_mass_modes(l, rho, EI, M_tip, J_tip, 2): unit generalized mass; -1 with
 * arm.build's message for link `link` where its modes are not found */
static int clamped_mass_modes(int link, double l, double rho, double EI, double M_tip,
                              double J_tip, Modes *md, double xg[], double wg[], char *msg,
                              size_t len)
{
    double mbar = M_tip / (rho * l), jbar = J_tip / (rho * pow(l, 3.0)), m[2], v[2], vl[2],
        dl[2];
    int j, k, ng;
    if (plant_roots(mbar, jbar, md->lam)) {
        char a[40], b[40], c[40], d[40], e[40], f[40];
        fmu_repr(l, a, sizeof a);
        fmu_repr(rho, b, sizeof b);
        fmu_repr(EI, c, sizeof c);
        fmu_repr(2.0 * PI, d, sizeof d);
        fmu_repr(mbar, e, sizeof e);
        fmu_repr(jbar, f, sizeof f);
        fmu_say(msg, len, "the clamped-mass modes of link %d (l = %s m, rho = %s kg/m, EI = %s "
                "N.m2) were not found: its frequency equation has no 2 roots below b l = %s "
                "(tip body M/(rho l) = %s, J/(rho l^3) = %s)", link, a, b, c, d, e, f);
        return -1;
    }
    for (j = 0; j < 2; j++) {
        double lam = md->lam[j], mu = mbar * lam, e1 = exp(-lam), e2 = e1 * e1;
        double c = cos(lam), s = sin(lam);
        /* from the shear condition, scaled by 2 e^{-lam}: C1 = B', C2 = -A' */
        double Bp = (1 + e2) + 2 * c * e1 + mu * (1 - e2 - 2 * s * e1);
        double Ap = (1 - e2) - 2 * s * e1 + mu * (1 + e2 - 2 * c * e1);
        md->beta[j] = lam / l;
        md->C1[j] = Bp;
        md->C2[j] = -Ap;
        md->S[j] = 2 * e2 + 2 * (c + s) * e1 + mu * (-2 * e2 + 2 * (c - s) * e1);
        md->D[j] = md->C1[j] - md->C2[j];
        m[j] = 0.0;
    }
    ng = n_gauss(md->lam[1]);
    gauss_legendre(ng, l, xg, wg);
    for (k = 0; k < ng; k++) {
        mode_eval(md, xg[k], 0, v);
        for (j = 0; j < 2; j++) m[j] += wg[k] * (v[j] * v[j]);
    }
    mode_eval(md, l, 0, vl);
    mode_eval(md, l, 1, dl);
    for (j = 0; j < 2; j++) {
        double kk = 1.0 / sqrt(rho * m[j] + M_tip * (vl[j] * vl[j]) + J_tip * (dl[j] * dl[j]));
        md->omega[j] = sqrt(EI / rho) * (md->beta[j] * md->beta[j]);
        md->C1[j] *= kk;
        md->C2[j] *= kk;
        md->S[j] *= kk;
        md->D[j] *= kk;
    }
    return 0;
}

/* ------------------------------------------------------------------ the arm (arm.py) */

/* Gram matrix over the basis [1, x, phi_1, phi_2] (4 x 4), first moments (4) and the
 * modal stiffness block int EI phi_j'' phi_k'' dx (2 x 2) of one link */
static void link_integrals(const Modes *md, double l, double rho, double EI, double G[4][4],
                           double mom[4], double K[2][2], double xg[], double wg[])
{
    int n = n_gauss(md->lam[1]) + 8, i, j, k;
    memset(G, 0, 16 * sizeof(double));
    memset(mom, 0, 4 * sizeof(double));
    memset(K, 0, 4 * sizeof(double));
    gauss_legendre(n, l, xg, wg);
    for (k = 0; k < n; k++) {
        double b[4], d2[2];
        b[0] = 1.0;
        b[1] = xg[k];
        mode_eval(md, xg[k], 0, b + 2);
        mode_eval(md, xg[k], 2, d2);
        for (i = 0; i < 4; i++) {
            mom[i] += wg[k] * b[i];
            for (j = 0; j < 4; j++) G[i][j] += wg[k] * b[i] * b[j];
        }
        for (i = 0; i < 2; i++)
            for (j = 0; j < 2; j++) K[i][j] += wg[k] * d2[i] * d2[j];
    }
    for (i = 0; i < 4; i++) {
        mom[i] *= rho;
        for (j = 0; j < 4; j++) G[i][j] *= rho;
    }
    for (i = 0; i < 2; i++)
        for (j = 0; j < 2; j++) K[i][j] *= EI;
}

int plant_build(const double p[N_PARAMS], ModelSetup *m, char *msg, size_t len)
{
    double xg[MAX_GAUSS], wg[MAX_GAUSS];
    const double l[2] = {p[VR_L1], p[VR_L2]}, rho[2] = {p[VR_RHO1], p[VR_RHO2]},
        EI[2] = {p[VR_EI1], p[VR_EI2]};
    const double m_h2 = p[VR_M_H2], J_h1 = p[VR_J_H1], J_h2 = p[VR_J_H2], m_p = p[VR_M_P],
        J_p = p[VR_J_P], zeta = p[VR_ZETA];
    double Mt, Jt, d, phiL[2][2], dphiL[2][2], ddphi0[2][2], Gram[2][4][4], mom[2][4],
        K[2][2][2], A[2][6], a_p[6], Mc[6][6], B[5][6], Q[5][5], G1[4][4], G2[4][4], bL[2][4],
        mo1[4], mo2[4], m_pt[2] = {m_h2, m_p};
    Modes md[2];
    PlantConstants *c = &m->c;
    int i, j, k, r, s, idx;

    memcpy(m->p, p, sizeof m->p);
    /* the tip bodies of the clamped-mass problems: everything distal, arm extended */
    Mt = m_p + (m_h2 + rho[1] * l[1]);
    d = l[1];
    Jt = J_p + (J_h2 + m_h2 * 0.0 + rho[1] * (pow(l[1], 3.0) - 0.0) / 3.0);
    Jt += m_p * (d * d);
    if (clamped_mass_modes(1, l[0], rho[0], EI[0], Mt, Jt, &md[0], xg, wg, msg, len)
        || clamped_mass_modes(2, l[1], rho[1], EI[1], m_p, J_p + m_p * 0.0, &md[1], xg, wg,
                              msg, len))
        return 1;
    for (i = 0; i < 2; i++) {
        mode_eval(&md[i], l[i], 0, phiL[i]);
        mode_eval(&md[i], l[i], 1, dphiL[i]);
        mode_eval(&md[i], 0.0, 2, ddphi0[i]);
        link_integrals(&md[i], l[i], rho[i], EI[i], Gram[i], mom[i], K[i], xg, wg);
        for (j = 0; j < 2; j++) {
            m->root[i][j] = md[i].lam[j];
            m->mode_freq[2 * i + j] = md[i].omega[j] / (2 * PI);
        }
    }
    /* alpha = A q: alpha_1 = t1, alpha_2 = t1 + t2 + phi_1'(l1) . d1; the payload's angle */
    memset(A, 0, sizeof A);
    A[0][0] = 1.0;
    A[1][0] = 1.0;
    A[1][1] = 1.0;
    A[1][2] = dphiL[0][0];
    A[1][3] = dphiL[0][1];
    memcpy(a_p, A[1], sizeof a_p);
    a_p[4] = dphiL[1][0];
    a_p[5] = dphiL[1][1];
    /* the point masses folded into the Gram matrix of the link that carries them */
    for (i = 0; i < 2; i++) {
        bL[i][0] = 1.0;
        bL[i][1] = l[i];
        bL[i][2] = phiL[i][0];
        bL[i][3] = phiL[i][1];
    }
    for (r = 0; r < 4; r++) {
        for (s = 0; s < 4; s++) {
            G1[r][s] = Gram[0][r][s] + m_pt[0] * bL[0][r] * bL[0][s];
            G2[r][s] = Gram[1][r][s] + m_pt[1] * bL[1][r] * bL[1][s];
        }
        mo1[r] = mom[0][r] + m_pt[0] * bL[0][r];
        mo2[r] = mom[1][r] + m_pt[1] * bL[1][r];
    }
    for (r = 0; r < 4; r++)
        for (s = r + 1; s < 4; s++) {
            G1[r][s] = G1[s][r] = 0.5 * (G1[r][s] + G1[s][r]);
            G2[r][s] = G2[s][r] = 0.5 * (G2[r][s] + G2[s][r]);
        }
    /* the constant part of M: rotor and rotary inertias, link 1 undeflected (rows
     * [x, phi_11, phi_12] of G1 on (t1, d11, d12)), link 2's constant Q on the rows of B */
    memset(Mc, 0, sizeof Mc);
    Mc[0][0] = p[VR_J_M1];
    Mc[1][1] = p[VR_J_M2];
    for (r = 0; r < 6; r++)
        for (s = 0; s < 6; s++)
            Mc[r][s] += J_h1 * A[0][r] * A[0][s] + J_h2 * A[1][r] * A[1][s]
                + J_p * a_p[r] * a_p[s];
    {
        const int y1[3] = {0, 2, 3};       /* coordinate of G1's rows 1, 2, 3 */
        for (r = 0; r < 3; r++)
            for (s = 0; s < 3; s++) Mc[y1[r]][y1[s]] += G1[r + 1][s + 1];
    }
    memset(B, 0, sizeof B);
    B[0][0] = 1.0;
    B[1][0] = l[0];
    B[1][2] = phiL[0][0];
    B[1][3] = phiL[0][1];
    memcpy(B[2], A[1], sizeof B[2]);
    B[3][4] = 1.0;
    B[4][5] = 1.0;
    memset(Q, 0, sizeof Q);
    Q[1][1] = G2[0][0];
    for (k = 0; k < 3; k++) Q[2][2 + k] = Q[2 + k][2] = G2[1][1 + k];
    for (r = 0; r < 2; r++)
        for (s = 0; s < 2; s++) Q[3 + r][3 + s] = G2[2 + r][2 + s];
    for (r = 0; r < 6; r++)
        for (s = 0; s < 6; s++) {
            double acc = 0.0;
            for (i = 0; i < 5; i++)
                for (j = 0; j < 5; j++) acc += B[i][r] * Q[i][j] * B[j][s];
            Mc[r][s] += acc;
        }
    for (r = 0; r < 6; r++)
        for (s = r + 1; s < 6; s++) Mc[r][s] = Mc[s][r] = 0.5 * (Mc[r][s] + Mc[s][r]);

    c->arm.l1 = l[0];
    c->arm.l2 = l[1];
    c->arm.p1 = phiL[0][0];
    c->arm.p2 = phiL[0][1];
    c->arm.P1 = phiL[1][0];
    c->arm.P2 = phiL[1][1];
    c->arm.s1 = dphiL[0][0];
    c->arm.s2 = dphiL[0][1];
    c->arm.c02 = c->arm.l1 * c->arm.s1 + c->arm.p1;
    c->arm.c03 = c->arm.l1 * c->arm.s2 + c->arm.p2;
    c->arm.c23 = c->arm.p1 * c->arm.s2 + c->arm.s1 * c->arm.p2;
    c->arm.s11 = c->arm.s1 * c->arm.s1;
    c->arm.s12 = c->arm.s1 * c->arm.s2;
    c->arm.s22 = c->arm.s2 * c->arm.s2;
    c->arm.a22 = G1[2][2];
    c->arm.a23 = G1[2][3];
    c->arm.a33 = G1[3][3];
    c->arm.G00 = G2[0][0];
    c->arm.G01 = G2[0][1];
    c->arm.G02 = G2[0][2];
    c->arm.G03 = G2[0][3];
    c->arm.G22 = G2[2][2];
    c->arm.G23 = G2[2][3];
    c->arm.G33 = G2[3][3];
    c->arm.n1 = mo1[1];
    c->arm.n2 = mo1[2];
    c->arm.n3 = mo1[3];
    c->arm.o0 = mo2[0];
    c->arm.o1 = mo2[1];
    c->arm.o2 = mo2[2];
    c->arm.o3 = mo2[3];
    c->arm.g = p[VR_GRAVITY] != 0.0 ? G_ACC : 0.0;
    for (r = 0, idx = 0; r < 6; r++)
        for (s = r; s < 6; s++) c->arm.mass[idx++] = Mc[r][s];
    c->k22 = K[0][0][0];
    c->k23 = K[0][0][1];
    c->k32 = K[0][1][0];
    c->k33 = K[0][1][1];
    c->k44 = K[1][0][0];
    c->k45 = K[1][0][1];
    c->k54 = K[1][1][0];
    c->k55 = K[1][1][1];
    /* modal viscous damping 2 zeta omega_j with unit modal mass */
    c->D2 = 2.0 * zeta * md[0].omega[0];
    c->D3 = 2.0 * zeta * md[0].omega[1];
    c->D4 = 2.0 * zeta * md[1].omega[0];
    c->D5 = 2.0 * zeta * md[1].omega[1];
    c->half_thick1 = 0.5 * p[VR_THICK1];
    c->dd11 = ddphi0[0][0];
    c->dd12 = ddphi0[0][1];
    c->half_thick2 = 0.5 * p[VR_THICK2];
    c->dd21 = ddphi0[1][0];
    c->dd22 = ddphi0[1][1];
    {
        /* the Cholesky factor's constant first two columns (order d21, d22, t1, t2, ...) */
        double L44 = sqrt(Mc[4][4]), L54 = Mc[4][5] / L44;
        double L55 = sqrt(Mc[5][5] - L54 * L54), L14 = Mc[1][4] / L44;
        double L15 = (Mc[1][5] - L14 * L54) / L55;
        c->i4 = 1.0 / L44;
        c->L54 = L54;
        c->i5 = 1.0 / L55;
        c->L14 = L14;
        c->L15 = L15;
        c->S11 = L14 * L14 + L15 * L15;
    }
    for (i = 0; i < 2; i++)     /* the strain gauges (gauges.c) */
        plant_gauge_curvatures(md[i].beta, md[i].C1, md[i].C2, md[i].S, md[i].D, i, p,
                               &m->gauges);
    return 0;
}
