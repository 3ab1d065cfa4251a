/* The clamped-mass assumed modes of a link (fmus/plant/modes.py), shared by the native plant,
 * the native controller's nominal arm and the native sensors' gauge calibration: the
 * frequency equation and the mode shapes with their derivatives, in the Python model's
 * order of operations; and, for the controller and the sensors, the modes themselves as
 * modes.py builds them (arm.py build_chain's tip bodies, the roots by brentq's method, the
 * Gauss-Legendre quadrature of the unit generalized mass). Those agree with the Python
 * modes to rounding (a few units in the last place), not bit for bit: numpy's
 * Gauss-Legendre nodes, its BLAS sums and its vectorized exp round differently. */
#ifndef DEBURR_MODES_H
#define DEBURR_MODES_H

#include <float.h>
#include <math.h>

#include "role.h"

/* modes.frequency_function: zero at the eigenvalues lam = beta l of a clamped link with a
 * tip body of relative mass mbar = M / (rho l) and inertia jbar = J / (rho l^3) */
static inline double modes_frequency_function(double lam, double mbar, double jbar)
{
    double c = cos(lam), s = sin(lam), th = tanh(lam), ich = 1.0 / cosh(lam);
    double mu = mbar * lam, nu = jbar * pow(lam, 3.0);
    return ich + c + mu * (c * th - s) - nu * (s + c * th) + mu * nu * (ich - c);
}

/* Modes.eval for both modes at x: v[j] = phi_j^(der)(x), der = 0..3 */
static inline void modes_eval(const double beta[2], const double C1[2], const double C2[2],
                              const double S[2], const double D[2], double x, int der,
                              double v[2])
{
    int j;
    for (j = 0; j < 2; j++) {
        double b = beta[j], bx = b * x;
        double E = 0.5 * S[j] * exp(bx), e = 0.5 * D[j] * exp(-bx);
        double c = cos(bx), s = sin(bx), r;
        if (der == 0) r = E + e - C1[j] * c - C2[j] * s;
        else if (der == 1) r = E - e + C1[j] * s - C2[j] * c;
        else if (der == 2) r = E + e + C1[j] * c + C2[j] * s;
        else r = E - e - C1[j] * s + C2[j] * c;
        v[j] = r * pow(b, (double)der);
    }
}

/* ------------------------------------------------------------------ the modes of a link */

#define MODES_PI 3.141592653589793
/* the largest Gauss-Legendre order: modes.n_gauss(lam_max) + 8 for any two-mode link */
#define MODES_MAX_GAUSS 256

/* one link's two modes (modes.py Modes) */
typedef struct {
    double l, lam[2], beta[2], C1[2], C2[2], S[2], D[2];
} LinkModes;

/* Brent's root finder of the frequency equation on [xa, xb] (f(xa) f(xb) <= 0), the method
 * and stopping rule of scipy.optimize.brentq */
static inline double modes_brent(double xa, double xb, double mbar, double jbar, double xtol,
                                 double rtol, int iter)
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
 * (numpy.arange: lo + i ((lo + step) - lo)) and refined by modes_brent; -1 where there are
 * not n below n pi (a tip body or link out of the model's range) */
static inline int modes_roots(int n, double mbar, double jbar, double *out)
{
    const double dlam = 2e-3;
    double lo = 1e-9;
    int found = 0;
    while (found < n && lo < n * MODES_PI) {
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
                r = fa == 0.0 ? a : modes_brent(a, b, mbar, jbar, 1e-15, 4.0 * DBL_EPSILON, 200);
                if (found == 0 || r - out[found - 1] > 1e-9) out[found++] = r;
            }
            a = b;
            fa = fb;
        }
        lo = lo + (double)(m - 1) * delta;
    }
    return found == n ? 0 : -1;
}

/* modes.py Modes.eval for both modes of md at x: v[j] = phi_j^(der)(x) */
static inline void modes_link_eval(const LinkModes *md, double x, int der, double v[2])
{
    modes_eval(md->beta, md->C1, md->C2, md->S, md->D, x, der, v);
}

/* modes.py n_gauss */
static inline int modes_n_gauss(double lam_max) { return (int)(60 + 6 * (int)ceil(lam_max)); }

/* Gauss-Legendre points (ascending) and weights of order n on [0, l] (n <= MODES_MAX_GAUSS):
 * Newton's iteration on the three-term recurrence, then the symmetrization and weight
 * normalization of numpy's leggauss */
static inline void modes_gauss_legendre(int n, double l, double *x, double *w)
{
    double xs[MODES_MAX_GAUSS], ws[MODES_MAX_GAUSS], sum = 0.0;
    int i, it, k;
    /* roots of P_n by Newton from Tricomi's estimates, descending from +1 */
    for (i = 0; i < n; i++) {
        double z = cos(MODES_PI * (i + 0.75) / (n + 0.5)), dp = 1.0;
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

/* arm.py build_chain's tip bodies of the two clamped-mass problems: everything distal, the
 * arm extended (link 1 carries hub 2, link 2 and the payload; link 2 the payload) */
static inline void modes_tip_bodies(double l2, double rho2, double m_h2, double J_h2,
                                    double m_p, double J_p, double Mt[2], double Jt[2])
{
    Mt[0] = m_p + (m_h2 + rho2 * l2);
    Jt[0] = J_p + (J_h2 + m_h2 * pow(0.0, 2.0) + rho2 * (pow(0.0 + l2, 3.0) - pow(0.0, 3.0)) / 3.0);
    Jt[0] += m_p * pow(0.0 + l2, 2.0);
    Mt[1] = m_p;
    Jt[1] = J_p + m_p * pow(0.0, 2.0);
}

/* the failure of modes_link: no 2 roots below 2 pi, or a quadrature beyond MODES_MAX_GAUSS */
#define MODES_NO_ROOTS (-2)
#define MODES_TOO_MANY_NODES (-1)

/* modes.py clamped_mass_modes(l, rho, EI, Mt, Jt, 2): unit generalized mass; omega (rad/s).
 * 0: ok; else MODES_NO_ROOTS or MODES_TOO_MANY_NODES */
static inline int modes_link(double l, double rho, double EI, double Mt, double Jt,
                             LinkModes *md, double omega[2])
{
    double mbar = Mt / (rho * l), jbar = Jt / (rho * pow(l, 3.0));
    double xg[MODES_MAX_GAUSS], wg[MODES_MAX_GAUSS], m[2] = {0.0, 0.0}, v[2], vl[2], dl[2];
    int j, i, ng;
    md->l = l;
    if (modes_roots(2, mbar, jbar, md->lam)) return MODES_NO_ROOTS;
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
    }
    ng = modes_n_gauss(md->lam[1]);
    if (ng > MODES_MAX_GAUSS) return MODES_TOO_MANY_NODES;
    modes_gauss_legendre(ng, l, xg, wg);
    for (i = 0; i < ng; i++) {
        modes_link_eval(md, xg[i], 0, v);
        for (j = 0; j < 2; j++) m[j] += wg[i] * pow(v[j], 2.0);
    }
    modes_link_eval(md, l, 0, vl);
    modes_link_eval(md, l, 1, dl);
    for (j = 0; j < 2; j++) {
        double mm = rho * m[j] + Mt * pow(vl[j], 2.0) + Jt * pow(dl[j], 2.0);
        double k = 1.0 / sqrt(mm);
        omega[j] = sqrt(EI / rho) * pow(md->beta[j], 2.0);
        md->C1[j] *= k; md->C2[j] *= k; md->S[j] *= k; md->D[j] *= k;
    }
    return 0;
}

/* arm.build's message for link `link` (1, 2) whose modes modes_link did not find (rc) */
static inline void modes_not_found(int link, int rc, double l, double rho, double EI,
                                   double Mt, double Jt, char *msg, size_t len)
{
    char x[6][40];
    if (rc != MODES_NO_ROOTS) {
        fmu_say(msg, len, "the clamped-mass modes of link %d were not found", link);
        return;
    }
    fmu_repr(l, x[0], sizeof x[0]);
    fmu_repr(rho, x[1], sizeof x[1]);
    fmu_repr(EI, x[2], sizeof x[2]);
    fmu_repr(2.0 * MODES_PI, x[3], sizeof x[3]);
    fmu_repr(Mt / (rho * l), x[4], sizeof x[4]);
    fmu_repr(Jt / (rho * pow(l, 3.0)), x[5], sizeof x[5]);
    fmu_say(msg, len, "the clamped-mass modes of link %d (l = %s m, rho = %s kg/m, EI = %s "
            "N.m2) were not found: its frequency equation has no 2 roots below b l = %s (tip "
            "body M/(rho l) = %s, J/(rho l^3) = %s)", link, x[0], x[1], x[2], x[3], x[4], x[5]);
}

#endif
