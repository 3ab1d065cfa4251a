/* The controller's nominal arm: fmus/plant/modes.py and fmus/plant/arm.py (build_chain,
 * two links, two modes each) and the constants of fmus/plant/scalar.py. The mode roots are
 * bracketed on the grid of modes.py and refined by Brent's method with its tolerances; the
 * quadratures are Gauss-Legendre of the orders of modes.py. The results agree with the
 * Python arm to rounding (a few units in the last place), not bit for bit: numpy's
 * Gauss-Legendre nodes and BLAS sums round differently (tests/native/test_controller_native.py). */
#include "fpcontract.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "arm.h"
#include "modes.h"
#include "role.h"

#define PI 3.141592653589793
#define MAX_GAUSS 256

/* one link's modes (modes.py Modes) */
typedef struct {
    double l, lam[2], beta[2], C1[2], C2[2], S[2], D[2];
} LinkModes;


/* Brent's root finder on [xa, xb] (f(xa) f(xb) <= 0), the method and stopping rule of
 * scipy.optimize.brentq */
static double brent(double xa, double xb, double mbar, double jbar, double xtol, double rtol,
                    int iter)
{
    double xpre = xa, xcur = xb, xblk = 0.0, fpre, fcur, fblk = 0.0, spre = 0.0, scur = 0.0;
    double sbis, stry, dpre, dblk, delta;
    int i;
    fpre = modes_frequency_function(xpre, mbar, jbar);
    fcur = modes_frequency_function(xcur, mbar, jbar);
    if (fpre == 0.0) return xpre;
    if (fcur == 0.0) return xcur;
    for (i = 0; i < iter; i++) {
        if (fpre != 0.0 && fcur != 0.0 && (signbit(fpre) != signbit(fcur))) {
            xblk = xpre;
            fblk = fpre;
            spre = scur = xcur - xpre;
        }
        if (fabs(fblk) < fabs(fcur)) {
            xpre = xcur; xcur = xblk; xblk = xpre;
            fpre = fcur; fcur = fblk; fblk = fpre;
        }
        delta = (xtol + rtol * fabs(xcur)) / 2.0;
        sbis = (xblk - xcur) / 2.0;
        if (fcur == 0.0 || fabs(sbis) < delta) return xcur;
        if (fabs(spre) > delta && fabs(fcur) < fabs(fpre)) {
            if (xpre == xblk) {
                stry = -fcur * (xcur - xpre) / (fcur - fpre);
            } else {
                dpre = (fpre - fcur) / (xpre - xcur);
                dblk = (fblk - fcur) / (xblk - xcur);
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre));
            }
            if (2.0 * fabs(stry) < fmin(fabs(spre), 3.0 * fabs(sbis) - delta)) {
                spre = scur;
                scur = stry;
            } else {
                spre = sbis;
                scur = sbis;
            }
        } else {
            spre = sbis;
            scur = sbis;
        }
        xpre = xcur;
        fpre = fcur;
        if (fabs(scur) > delta) xcur += scur;
        else xcur += (sbis > 0.0 ? delta : -delta);
        fcur = modes_frequency_function(xcur, mbar, jbar);
    }
    return xcur;
}

/* modes.py clamped_mass_roots: the first n roots, bracketed on a grid of step 2e-3
 * (numpy.arange: lo + i ((lo + step) - lo)) and refined by brent; -1 where there are not n
 * below n pi (a tip body or link out of the model's range) */
static int roots(int n, double mbar, double jbar, double *out)
{
    const double dlam = 2e-3;
    double lo = 1e-9;
    int found = 0;
    while (found < n && lo < n * PI) {
        double stop = lo + 20.0 + 1e-12, delta = (lo + dlam) - lo, fa, a, b, fb;
        long m = (long)ceil((stop - lo) / dlam), k;
        a = lo;
        fa = modes_frequency_function(a, mbar, jbar);
        for (k = 0; k + 1 < m && found < n; k++) {
            double r;
            b = lo + (double)(k + 1) * delta;
            fb = modes_frequency_function(b, mbar, jbar);
            /* numpy: the sign of nan is nan, and no bracket */
            if (!isnan(fa) && !isnan(fb)
                && ((fa > 0) - (fa < 0)) * ((fb > 0) - (fb < 0)) <= 0) {
                r = fa == 0.0 ? a : brent(a, b, mbar, jbar, 1e-15, 4.0 * DBL_EPSILON, 200);
                if (found == 0 || r - out[found - 1] > 1e-9) out[found++] = r;
            }
            a = b;
            fa = fb;
        }
        lo = lo + (double)(m - 1) * delta;
    }
    return found == n ? 0 : -1;
}

/* modes.py Modes.eval for both modes at x: v[j] = phi_j^(der)(x) */
static void mode_eval(const LinkModes *md, double x, int der, double v[2])
{
    modes_eval(md->beta, md->C1, md->C2, md->S, md->D, x, der, v);
}

static int n_gauss(double lam_max) { return (int)(60 + 6 * (int)ceil(lam_max)); }

void ctl_gauss_legendre(int n, double l, double *x, double *w)
{
    double xs[MAX_GAUSS], ws[MAX_GAUSS], sum = 0.0;
    int i, it, k;
    /* roots of P_n by Newton from Tricomi's estimates, descending from +1 */
    for (i = 0; i < n; i++) {
        double z = cos(PI * (i + 0.75) / (n + 0.5)), dp = 1.0;
        for (it = 0; it < 100; it++) {
            double p0 = 1.0, p1 = z, z1;
            for (k = 2; k <= n; k++) {
                double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            if (n == 1) p0 = 1.0;
            dp = n * (z * p1 - p0) / (z * z - 1.0);
            z1 = z;
            z = z1 - p1 / dp;
            if (fabs(z - z1) <= 1e-16 && it > 1) break;
        }
        xs[n - 1 - i] = z;
        ws[n - 1 - i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    /* symmetric, weights summing to 2, as numpy's leggauss */
    for (i = 0; i < n; i++) {
        double xa = 0.5 * (xs[i] - xs[n - 1 - i]), wa = 0.5 * (ws[i] + ws[n - 1 - i]);
        x[i] = xa;
        w[i] = wa;
    }
    for (i = 0; i < n; i++) sum += w[i];
    for (i = 0; i < n; i++) {
        w[i] *= 2.0 / sum;
        x[i] = 0.5 * l * (x[i] + 1.0);
        w[i] = 0.5 * l * w[i];
    }
}

/* modes.py clamped_mass_modes (n = 2) */
static int link_modes(double l, double rho, double EI, double Mt, double Jt, LinkModes *md,
                      double omega[2])
{
    double mbar = Mt / (rho * l), jbar = Jt / (rho * pow(l, 3.0));
    double xg[MAX_GAUSS], wg[MAX_GAUSS], m[2] = {0.0, 0.0}, v[2], vl[2], dl[2];
    int j, i, ng;
    md->l = l;
    if (roots(2, mbar, jbar, md->lam)) return -2;
    for (j = 0; j < 2; j++) {
        double lam = md->lam[j], mu = mbar * lam, e1 = exp(-lam), e2 = e1 * e1;
        double c = cos(lam), s = sin(lam);
        double Bp = (1 + e2) + 2 * c * e1 + mu * (1 - e2 - 2 * s * e1);
        double Ap = (1 - e2) - 2 * s * e1 + mu * (1 + e2 - 2 * c * e1);
        md->beta[j] = lam / l;
        md->C1[j] = Bp;
        md->C2[j] = -Ap;
        md->S[j] = 2 * e2 + 2 * (c + s) * e1 + mu * (-2 * e2 + 2 * (c - s) * e1);
        md->D[j] = md->C1[j] - md->C2[j];
    }
    ng = n_gauss(md->lam[1]);
    if (ng > MAX_GAUSS) return -1;
    ctl_gauss_legendre(ng, l, xg, wg);
    for (i = 0; i < ng; i++) {
        mode_eval(md, xg[i], 0, v);
        for (j = 0; j < 2; j++) m[j] += wg[i] * pow(v[j], 2.0);
    }
    mode_eval(md, l, 0, vl);
    mode_eval(md, l, 1, dl);
    for (j = 0; j < 2; j++) {
        double mm = rho * m[j] + Mt * pow(vl[j], 2.0) + Jt * pow(dl[j], 2.0);
        double k = 1.0 / sqrt(mm);
        omega[j] = sqrt(EI / rho) * pow(md->beta[j], 2.0);
        md->C1[j] *= k; md->C2[j] *= k; md->S[j] *= k; md->D[j] *= k;
    }
    return 0;
}

void ctl_mass_matrix(const NominalArm *a, const double q[6], double M[36])
{
    static const double zero[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    double mh[27];
    int i, j, k = 0;
    twolink_mass_and_bias(&a->scalar, q, zero, 0.0, 0.0, mh, mh + 21);
    for (i = 0; i < 6; i++)
        for (j = i; j < 6; j++, k++) M[i * 6 + j] = M[j * 6 + i] = mh[k];
}

int ctl_arm_build(const ArmRecord *p, NominalArm *a, char *msg, size_t len)
{
    const double l[2] = {p->l1, p->l2}, rho[2] = {p->rho1, p->rho2}, EI[2] = {p->EI1, p->EI2};
    const double J_h[2] = {p->J_h1, p->J_h2}, J_m[2] = {p->J_m1, p->J_m2};
    const double m_pt[2] = {p->m_h2, p->m_p};
    double Mt[2], Jt[2], Gram[2][4][4], mom[2][4], A[2][6], a_p[6], Mrot[6][6];
    double G1[4][4], G2[4][4], mo1[4], mo2[4], bL[2][4], Y[5][6], Qc[5][5], Mc[6][6];
    LinkModes md[2];
    int i, j, k, r, c;
    memset(a, 0, sizeof *a);
    /* tip bodies of the clamped-mass problems: everything distal, arm extended */
    Mt[0] = p->m_p + (p->m_h2 + p->rho2 * p->l2);
    Jt[0] = p->J_p + (p->J_h2 + p->m_h2 * pow(0.0, 2.0)
                      + p->rho2 * (pow(0.0 + p->l2, 3.0) - pow(0.0, 3.0)) / 3.0);
    Jt[0] += p->m_p * pow(0.0 + p->l2, 2.0);
    Mt[1] = p->m_p;
    Jt[1] = p->J_p + p->m_p * pow(0.0, 2.0);
    for (i = 0; i < 2; i++) {
        int rc = link_modes(l[i], rho[i], EI[i], Mt[i], Jt[i], &md[i], a->omega[i]);
        if (rc == -2) {         /* arm.build's words */
            char x[6][40];
            fmu_repr(l[i], x[0], sizeof x[0]);
            fmu_repr(rho[i], x[1], sizeof x[1]);
            fmu_repr(EI[i], x[2], sizeof x[2]);
            fmu_repr(2.0 * PI, x[3], sizeof x[3]);
            fmu_repr(Mt[i] / (rho[i] * l[i]), x[4], sizeof x[4]);
            fmu_repr(Jt[i] / (rho[i] * pow(l[i], 3.0)), x[5], sizeof x[5]);
            fmu_say(msg, len, "the clamped-mass modes of link %d (l = %s m, rho = %s kg/m, "
                    "EI = %s N.m2) were not found: its frequency equation has no 2 roots below "
                    "b l = %s (tip body M/(rho l) = %s, J/(rho l^3) = %s)", i + 1, x[0], x[1],
                    x[2], x[3], x[4], x[5]);
            return -1;
        }
        if (rc) {
            snprintf(msg, len, "the clamped-mass modes of link %d were not found", i + 1);
            return -1;
        }
    }
    for (i = 0; i < 2; i++) {
        double xg[MAX_GAUSS], wg[MAX_GAUSS], v[2];
        int ng = n_gauss(md[i].lam[1]) + 8, q;
        mode_eval(&md[i], l[i], 0, a->phiL[i]);
        mode_eval(&md[i], l[i], 1, a->dphiL[i]);
        ctl_gauss_legendre(ng, l[i], xg, wg);
        memset(Gram[i], 0, sizeof Gram[i]);
        memset(mom[i], 0, sizeof mom[i]);
        for (q = 0; q < ng; q++) {
            double b[4], d2[2];
            mode_eval(&md[i], xg[q], 0, v);
            b[0] = 1.0; b[1] = xg[q]; b[2] = v[0]; b[3] = v[1];
            for (r = 0; r < 4; r++) {
                mom[i][r] += wg[q] * b[r];
                for (c = 0; c < 4; c++) Gram[i][r][c] += b[r] * wg[q] * b[c];
            }
            mode_eval(&md[i], xg[q], 2, d2);
            for (r = 0; r < 2; r++)
                for (c = 0; c < 2; c++) a->K[2 + 2 * i + r][2 + 2 * i + c] += d2[r] * wg[q] * d2[c];
        }
        for (r = 0; r < 4; r++) {
            mom[i][r] *= rho[i];
            for (c = 0; c < 4; c++) Gram[i][r][c] *= rho[i];
        }
        for (r = 0; r < 2; r++) {
            for (c = 0; c < 2; c++) a->K[2 + 2 * i + r][2 + 2 * i + c] *= EI[i];
            a->D[2 + 2 * i + r][2 + 2 * i + r] = 2.0 * p->zeta * a->omega[i][r];
        }
    }
    /* absolute angles alpha = A q, payload angle a_p */
    memset(A, 0, sizeof A);
    A[0][0] = 1.0;
    for (j = 0; j < 6; j++) A[1][j] = A[0][j];
    A[1][2] += a->dphiL[0][0];
    A[1][3] += a->dphiL[0][1];
    A[1][1] += 1.0;
    for (j = 0; j < 6; j++) a_p[j] = A[1][j];
    a_p[4] += a->dphiL[1][0];
    a_p[5] += a->dphiL[1][1];
    /* constant rotary part of M: rotors, hubs, payload */
    memset(Mrot, 0, sizeof Mrot);
    Mrot[0][0] = J_m[0];
    Mrot[1][1] = J_m[1];
    for (i = 0; i < 2; i++)
        for (r = 0; r < 6; r++)
            for (c = 0; c < 6; c++) Mrot[r][c] += J_h[i] * (A[i][r] * A[i][c]);
    for (r = 0; r < 6; r++)
        for (c = 0; c < 6; c++) Mrot[r][c] += p->J_p * (a_p[r] * a_p[c]);
    /* scalar.py constants: point masses folded into the Gram matrices */
    bL[0][0] = 1.0; bL[0][1] = l[0]; bL[0][2] = a->phiL[0][0]; bL[0][3] = a->phiL[0][1];
    bL[1][0] = 1.0; bL[1][1] = l[1]; bL[1][2] = a->phiL[1][0]; bL[1][3] = a->phiL[1][1];
    for (r = 0; r < 4; r++)
        for (c = 0; c < 4; c++) {
            G1[r][c] = Gram[0][r][c] + m_pt[0] * (bL[0][r] * bL[0][c]);
            G2[r][c] = Gram[1][r][c] + m_pt[1] * (bL[1][r] * bL[1][c]);
        }
    for (r = 0; r < 4; r++)
        for (c = 0; c < r; c++) {
            G1[r][c] = G1[c][r] = 0.5 * (G1[r][c] + G1[c][r]);
            G2[r][c] = G2[c][r] = 0.5 * (G2[r][c] + G2[c][r]);
        }
    for (r = 0; r < 4; r++) {
        mo1[r] = mom[0][r] + m_pt[0] * bL[0][r];
        mo2[r] = mom[1][r] + m_pt[1] * bL[1][r];
    }
    memset(Y, 0, sizeof Y);
    Y[0][0] = 1.0;
    Y[1][0] = l[0]; Y[1][2] = a->phiL[0][0]; Y[1][3] = a->phiL[0][1];
    for (j = 0; j < 6; j++) Y[2][j] = A[1][j];
    Y[3][4] = 1.0;
    Y[4][5] = 1.0;
    memset(Qc, 0, sizeof Qc);
    Qc[1][1] = G2[0][0];
    for (k = 0; k < 3; k++) Qc[2][2 + k] = Qc[2 + k][2] = G2[1][1 + k];
    for (r = 0; r < 2; r++)
        for (c = 0; c < 2; c++) Qc[3 + r][3 + c] = G2[2 + r][2 + c];
    for (r = 0; r < 6; r++)
        for (c = 0; c < 6; c++) {
            /* Y1' G1 Y1 with Y1 rows (1 -> t1, 2 -> d11, 3 -> d12): link 1 undeflected */
            static const int y1[6] = {1, -1, 2, 3, -1, -1};
            double s = Mrot[r][c], t = 0.0;
            if (y1[r] >= 0 && y1[c] >= 0) s += G1[y1[r]][y1[c]];
            for (i = 0; i < 5; i++)
                for (j = 0; j < 5; j++) t += Y[i][r] * Qc[i][j] * Y[j][c];
            Mc[r][c] = s + t;
        }
    for (r = 0; r < 6; r++)
        for (c = 0; c < r; c++) Mc[r][c] = Mc[c][r] = 0.5 * (Mc[r][c] + Mc[c][r]);
    {
        double s1 = a->dphiL[0][0], s2 = a->dphiL[0][1], p1 = a->phiL[0][0], p2 = a->phiL[0][1];
        TwoLinkConstants *f = &a->scalar;
        f->l1 = l[0]; f->l2 = l[1]; f->p1 = p1; f->p2 = p2;
        f->P1 = a->phiL[1][0]; f->P2 = a->phiL[1][1]; f->s1 = s1; f->s2 = s2;
        f->c02 = l[0] * s1 + p1; f->c03 = l[0] * s2 + p2; f->c23 = p1 * s2 + s1 * p2;
        f->s11 = s1 * s1; f->s12 = s1 * s2; f->s22 = s2 * s2;
        f->a22 = G1[2][2]; f->a23 = G1[2][3]; f->a33 = G1[3][3];
        f->G00 = G2[0][0]; f->G01 = G2[0][1]; f->G02 = G2[0][2]; f->G03 = G2[0][3];
        f->G22 = G2[2][2]; f->G23 = G2[2][3]; f->G33 = G2[3][3];
        f->n1 = mo1[1]; f->n2 = mo1[2]; f->n3 = mo1[3];
        f->o0 = mo2[0]; f->o1 = mo2[1]; f->o2 = mo2[2]; f->o3 = mo2[3];
        a->g = p->gravity ? 9.81 : 0.0;
        f->g = a->g;
        k = 0;
        for (r = 0; r < 6; r++)
            for (c = r; c < 6; c++) a->scalar.mass[k++] = Mc[r][c];
    }
    return 0;
}
