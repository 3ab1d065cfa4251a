/* Eigenvalues for the controller's design (see linalg.h and readme.md): cyclic Jacobi for
 * symmetric matrices (the norms), and for general ones balancing, reduction to Hessenberg
 * form by stabilized elimination and the Francis double-shift QR iteration (Wilkinson and
 * Reinsch, Handbook for Automatic Computation II: balance, elmhes, hqr). */
#include "fpcontract.h"

#include <math.h>
#include <string.h>

#include "linalg.h"

int la_sym_eig(int n, const double *A, double *w)
{
    double a[LA_MAX * LA_MAX];
    int sweep, p, q, k;
    memcpy(a, A, sizeof(double) * (size_t)n * (size_t)n);
    for (sweep = 0; sweep < 100; sweep++) {
        double off = 0.0, diag = 0.0;
        for (p = 0; p < n; p++) {
            diag += a[p * n + p] * a[p * n + p];
            for (q = p + 1; q < n; q++) off += a[p * n + q] * a[p * n + q];
        }
        if (off == 0.0 || sqrt(off) <= 1e-18 * sqrt(diag)) {
            for (p = 0; p < n; p++) w[p] = a[p * n + p];
            return 0;
        }
        for (p = 0; p < n; p++)
            for (q = p + 1; q < n; q++) {
                double apq = a[p * n + q], tau, t, c, s;
                if (apq == 0.0) continue;
                tau = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
                t = fabs(tau) > 1e150 ? 0.5 / tau
                    : (tau >= 0.0 ? 1.0 : -1.0) / (fabs(tau) + sqrt(1.0 + tau * tau));
                c = 1.0 / sqrt(1.0 + t * t);
                s = t * c;
                for (k = 0; k < n; k++) {
                    double akp = a[k * n + p], akq = a[k * n + q];
                    a[k * n + p] = c * akp - s * akq;
                    a[k * n + q] = s * akp + c * akq;
                }
                for (k = 0; k < n; k++) {
                    double apk = a[p * n + k], aqk = a[q * n + k];
                    a[p * n + k] = c * apk - s * aqk;
                    a[q * n + k] = s * apk + c * aqk;
                }
                a[p * n + q] = a[q * n + p] = 0.0;
            }
    }
    return -1;
}

double la_norm2(int n, int m, const double *A)
{
    double g[LA_MAX * LA_MAX] = {0}, w[LA_MAX], best = 0.0;
    int i, j, k;
    for (i = 0; i < m; i++)
        for (j = 0; j < m; j++) {
            double s = 0.0;
            for (k = 0; k < n; k++) s += A[k * m + i] * A[k * m + j];
            g[i * m + j] = s;
        }
    if (la_sym_eig(m, g, w)) return NAN;
    for (i = 0; i < m; i++) if (w[i] > best) best = w[i];
    return sqrt(best);
}

/* balance a (n x n, in place) by powers of 2 (Parlett and Reinsch) */
static void balance(int n, double *a)
{
    const double radix = 2.0, sqrdx = radix * radix;
    int last = 0, i, j;
    while (!last) {
        last = 1;
        for (i = 0; i < n; i++) {
            double r = 0.0, c = 0.0, f, g, s;
            for (j = 0; j < n; j++)
                if (j != i) { c += fabs(a[j * n + i]); r += fabs(a[i * n + j]); }
            if (c == 0.0 || r == 0.0) continue;
            g = r / radix;
            f = 1.0;
            s = c + r;
            while (c < g) { f *= radix; c *= sqrdx; }
            g = r * radix;
            while (c > g) { f /= radix; c /= sqrdx; }
            if ((c + r) / f < 0.95 * s) {
                last = 0;
                g = 1.0 / f;
                for (j = 0; j < n; j++) a[i * n + j] *= g;
                for (j = 0; j < n; j++) a[j * n + i] *= f;
            }
        }
    }
}

/* reduce a to upper Hessenberg form by stabilized elimination (similarity) */
static void hessenberg(int n, double *a)
{
    int m, i, j;
    for (m = 1; m < n - 1; m++) {
        double x = 0.0;
        int piv = m;
        for (j = m; j < n; j++)
            if (fabs(a[j * n + m - 1]) > fabs(x)) { x = a[j * n + m - 1]; piv = j; }
        if (piv != m) {
            for (j = m - 1; j < n; j++) {
                double t = a[piv * n + j]; a[piv * n + j] = a[m * n + j]; a[m * n + j] = t;
            }
            for (j = 0; j < n; j++) {
                double t = a[j * n + piv]; a[j * n + piv] = a[j * n + m]; a[j * n + m] = t;
            }
        }
        if (x == 0.0) continue;
        for (i = m + 1; i < n; i++) {
            double y = a[i * n + m - 1];
            if (y == 0.0) continue;
            y /= x;
            a[i * n + m - 1] = 0.0;
            for (j = m; j < n; j++) a[i * n + j] -= y * a[m * n + j];
            for (j = 0; j < n; j++) a[j * n + m] += y * a[j * n + i];
        }
    }
}

static double sign_of(double a, double b) { return b >= 0.0 ? fabs(a) : -fabs(a); }

/* eigenvalues of an upper Hessenberg matrix by the Francis double-shift QR iteration */
static int hqr(int n, double *a, double *wr, double *wi)
{
#define H(i, j) a[(i) * n + (j)]
    int nn, m, l, k, j, its, i, mmin;
    double z = 0.0, y, x, w, v, u, t = 0.0, s, r = 0.0, q = 0.0, p = 0.0, anorm = 0.0;
    for (i = 0; i < n; i++)
        for (j = (i > 0 ? i - 1 : 0); j < n; j++) anorm += fabs(H(i, j));
    nn = n - 1;
    while (nn >= 0) {
        its = 0;
        do {
            for (l = nn; l >= 1; l--) {
                s = fabs(H(l - 1, l - 1)) + fabs(H(l, l));
                if (s == 0.0) s = anorm;
                if (fabs(H(l, l - 1)) + s == s) { H(l, l - 1) = 0.0; break; }
            }
            x = H(nn, nn);
            if (l == nn) {                      /* one root */
                wr[nn] = x + t;
                wi[nn--] = 0.0;
            } else {
                y = H(nn - 1, nn - 1);
                w = H(nn, nn - 1) * H(nn - 1, nn);
                if (l == nn - 1) {              /* two roots */
                    p = 0.5 * (y - x);
                    q = p * p + w;
                    z = sqrt(fabs(q));
                    x += t;
                    if (q >= 0.0) {
                        z = p + sign_of(z, p);
                        wr[nn - 1] = wr[nn] = x + z;
                        if (z != 0.0) wr[nn] = x - w / z;
                        wi[nn - 1] = wi[nn] = 0.0;
                    } else {
                        wr[nn - 1] = wr[nn] = x + p;
                        wi[nn - 1] = -(wi[nn] = z);
                    }
                    nn -= 2;
                } else {
                    if (its == 60) return -1;
                    if (its == 10 || its == 20) {   /* exceptional shift */
                        t += x;
                        for (i = 0; i <= nn; i++) H(i, i) -= x;
                        s = fabs(H(nn, nn - 1)) + fabs(H(nn - 1, nn - 2));
                        y = x = 0.75 * s;
                        w = -0.4375 * s * s;
                    }
                    ++its;
                    for (m = nn - 2; m >= l; m--) {
                        z = H(m, m);
                        r = x - z;
                        s = y - z;
                        p = (r * s - w) / H(m + 1, m) + H(m, m + 1);
                        q = H(m + 1, m + 1) - z - r - s;
                        r = H(m + 2, m + 1);
                        s = fabs(p) + fabs(q) + fabs(r);
                        p /= s; q /= s; r /= s;
                        if (m == l) break;
                        u = fabs(H(m, m - 1)) * (fabs(q) + fabs(r));
                        v = fabs(p) * (fabs(H(m - 1, m - 1)) + fabs(z) + fabs(H(m + 1, m + 1)));
                        if (u + v == v) break;
                    }
                    for (i = m + 2; i <= nn; i++) {
                        H(i, i - 2) = 0.0;
                        if (i != m + 2) H(i, i - 3) = 0.0;
                    }
                    for (k = m; k <= nn - 1; k++) {
                        if (k != m) {
                            p = H(k, k - 1);
                            q = H(k + 1, k - 1);
                            r = 0.0;
                            if (k != nn - 1) r = H(k + 2, k - 1);
                            if ((x = fabs(p) + fabs(q) + fabs(r)) != 0.0) {
                                p /= x; q /= x; r /= x;
                            }
                        }
                        if ((s = sign_of(sqrt(p * p + q * q + r * r), p)) != 0.0) {
                            if (k == m) {
                                if (l != m) H(k, k - 1) = -H(k, k - 1);
                            } else {
                                H(k, k - 1) = -s * x;
                            }
                            p += s;
                            x = p / s; y = q / s; z = r / s;
                            q /= p; r /= p;
                            for (j = k; j <= nn; j++) {
                                p = H(k, j) + q * H(k + 1, j);
                                if (k != nn - 1) {
                                    p += r * H(k + 2, j);
                                    H(k + 2, j) -= p * z;
                                }
                                H(k + 1, j) -= p * y;
                                H(k, j) -= p * x;
                            }
                            mmin = nn < k + 3 ? nn : k + 3;
                            for (i = l; i <= mmin; i++) {
                                p = x * H(i, k) + y * H(i, k + 1);
                                if (k != nn - 1) {
                                    p += z * H(i, k + 2);
                                    H(i, k + 2) -= p * r;
                                }
                                H(i, k + 1) -= p * q;
                                H(i, k) -= p;
                            }
                        }
                    }
                }
            }
        } while (l < nn - 1);
    }
    return 0;
#undef H
}

int la_eig(int n, const double *A, double *wr, double *wi)
{
    double a[LA_MAX * LA_MAX];
    int i;
    for (i = 0; i < n * n; i++) if (!isfinite(A[i])) return -1;
    memcpy(a, A, sizeof(double) * (size_t)n * (size_t)n);
    balance(n, a);
    hessenberg(n, a);
    return hqr(n, a, wr, wi);
}
