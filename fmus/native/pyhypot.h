/* Python's math.hypot in C, for the native FMUs whose Python twins call it (the edge
 * geometry of fmus/process/edge.py, in the process and the controller): static functions,
 * included by each model that needs them. */
#ifndef DEBURR_NATIVE_PYHYPOT_H
#define DEBURR_NATIVE_PYHYPOT_H

#include <math.h>

/* Error-free transformations (Dekker 1971; Knuth, TAOCP vol. 2, 4.2.2) */
static void two_prod(double a, double b, double *p, double *e)
{
    const double split = 134217729.0;          /* 2^27 + 1 (Veltkamp) */
    double t, ah, al, bh, bl;
    *p = a * b;
    t = split * a; ah = t - (t - a); al = a - ah;
    t = split * b; bh = t - (t - b); bl = b - bh;
    *e = ((ah * bh - *p) + ah * bl + al * bh) + al * bl;
}

static void two_sum(double a, double b, double *s, double *e)
{
    double bb;
    *s = a + b;
    bb = *s - a;
    *e = (a - (*s - bb)) + (b - bb);
}

/* sqrt(x^2 + y^2), correctly rounded except within ~2^-100 of a rounding midpoint:
 * the value Python's math.hypot (edge.py) returns, which glibc's hypot does not always
 * (it is within 1 ulp). The sum of squares is formed in double-double, then one Newton
 * step corrects the square root; a power-of-two scaling keeps it free of overflow. */
static double py_hypot(double x, double y)
{
    double a = fabs(x), b = fabs(y), t, p1, e1, p2, e2, s, lo, h, hh, hl, r;
    int ex;
    if (isinf(a) || isinf(b)) return INFINITY;
    if (isnan(a) || isnan(b)) return NAN;
    if (a < b) { t = a; a = b; b = t; }
    if (b == 0.0) return a;
    frexp(a, &ex);
    a = ldexp(a, 1 - ex);                       /* a in [1, 2) */
    b = ldexp(b, 1 - ex);
    two_prod(a, a, &p1, &e1);
    two_prod(b, b, &p2, &e2);
    two_sum(p1, p2, &s, &t);
    lo = t + (e1 + e2);                         /* s + lo = a^2 + b^2 */
    h = sqrt(s);
    two_prod(h, h, &hh, &hl);
    r = ((s - hh) - hl) + lo;                   /* a^2 + b^2 - h^2 */
    h = h + r / (2.0 * h);
    return ldexp(h, ex - 1);
}

#endif
