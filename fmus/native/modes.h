/* The clamped-mass assumed modes of a link (fmus/plant/modes.py), shared by the native plant
 * and the native controller's nominal arm: the frequency equation and the mode shapes
 *
 *     phi_j(x) = S_j/2 e^{b_j x} + D_j/2 e^{-b_j x} - C1_j cos(b_j x) - C2_j sin(b_j x)
 *
 * and their derivatives, in the Python model's order of operations. */
#ifndef DEBURR_MODES_H
#define DEBURR_MODES_H

#include <math.h>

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

#endif
