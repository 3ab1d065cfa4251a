/* Dense linear algebra for the controller's design: see linalg.h and readme.md. */
#include "fpcontract.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"

void la_mul(int n, int m, int p, const double *A, const double *B, double *C)
{
    int i, j, k;
    for (i = 0; i < n; i++)
        for (j = 0; j < p; j++) {
            double s = 0.0;
            for (k = 0; k < m; k++) s += A[i * m + k] * B[k * p + j];
            C[i * p + j] = s;
        }
}

/* LU with partial pivoting of a (n x n, in place), the row permutation in piv; the sign
 * of the permutation in *sign. 0 ok, -1 a zero pivot. */
static int lu(int n, double *a, int *piv, int *sign)
{
    int i, j, k;
    *sign = 1;
    for (k = 0; k < n; k++) {
        int p = k;
        double big = fabs(a[k * n + k]);
        for (i = k + 1; i < n; i++)
            if (fabs(a[i * n + k]) > big) { big = fabs(a[i * n + k]); p = i; }
        piv[k] = p;
        if (big == 0.0 || !isfinite(big)) return -1;
        if (p != k) {
            for (j = 0; j < n; j++) {
                double t = a[k * n + j];
                a[k * n + j] = a[p * n + j];
                a[p * n + j] = t;
            }
            *sign = -*sign;
        }
        for (i = k + 1; i < n; i++) {
            double f = a[i * n + k] / a[k * n + k];
            a[i * n + k] = f;
            if (f != 0.0)
                for (j = k + 1; j < n; j++) a[i * n + j] -= f * a[k * n + j];
        }
    }
    return 0;
}

static void lu_solve(int n, int m, const double *a, const int *piv, double *b)
{
    int i, j, k;
    for (k = 0; k < n; k++)
        if (piv[k] != k)
            for (j = 0; j < m; j++) {
                double t = b[k * m + j];
                b[k * m + j] = b[piv[k] * m + j];
                b[piv[k] * m + j] = t;
            }
    for (j = 0; j < m; j++) {
        for (i = 1; i < n; i++) {
            double s = b[i * m + j];
            for (k = 0; k < i; k++) s -= a[i * n + k] * b[k * m + j];
            b[i * m + j] = s;
        }
        for (i = n - 1; i >= 0; i--) {
            double s = b[i * m + j];
            for (k = i + 1; k < n; k++) s -= a[i * n + k] * b[k * m + j];
            b[i * m + j] = s / a[i * n + i];
        }
    }
}

int la_solve(int n, int m, const double *A, const double *B, double *X)
{
    double *a = malloc(sizeof(double) * (size_t)n * (size_t)n);
    int *piv = malloc(sizeof(int) * (size_t)n), sign, rc = -1;
    if (a && piv) {
        memcpy(a, A, sizeof(double) * (size_t)n * (size_t)n);
        if (X != B) memmove(X, B, sizeof(double) * (size_t)n * (size_t)m);
        rc = lu(n, a, piv, &sign);
        if (rc == 0) lu_solve(n, m, a, piv, X);
    }
    free(a);
    free(piv);
    return rc;
}

int la_inv(int n, const double *A, double *Ainv)
{
    int i;
    memset(Ainv, 0, sizeof(double) * (size_t)n * (size_t)n);
    for (i = 0; i < n; i++) Ainv[i * n + i] = 1.0;
    return la_solve(n, n, A, Ainv, Ainv);
}

/* log |det A| by LU (the determinant scaling of the sign iteration); -1 if singular */
static int log_abs_det(int n, const double *A, double *ld)
{
    double a[LA_MAX * LA_MAX];
    int piv[LA_MAX], sign, i;
    memcpy(a, A, sizeof(double) * (size_t)n * (size_t)n);
    if (lu(n, a, piv, &sign)) return -1;
    *ld = 0.0;
    for (i = 0; i < n; i++) *ld += log(fabs(a[i * n + i]));
    return 0;
}

int la_cholesky(int n, const double *A, double *L)
{
    int i, j, k;
    memset(L, 0, sizeof(double) * (size_t)n * (size_t)n);
    for (j = 0; j < n; j++) {
        double d = A[j * n + j];
        for (k = 0; k < j; k++) d -= L[j * n + k] * L[j * n + k];
        if (!(d > 0.0)) return -1;
        L[j * n + j] = sqrt(d);
        for (i = j + 1; i < n; i++) {
            double s = A[i * n + j];
            for (k = 0; k < j; k++) s -= L[i * n + k] * L[j * n + k];
            L[i * n + j] = s / L[j * n + j];
        }
    }
    return 0;
}

static double norm1(int n, const double *A)
{
    double best = 0.0;
    int i, j;
    for (j = 0; j < n; j++) {
        double s = 0.0;
        for (i = 0; i < n; i++) s += fabs(A[i * n + j]);
        if (s > best) best = s;
    }
    return best;
}

int la_expm(int n, const double *A, double *E)
{
    static const double b[14] = {
        64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
        129060195264000.0, 10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0,
        40840800.0, 960960.0, 16380.0, 182.0, 1.0};
    const double theta13 = 5.371920351148152;
    double a[LA_MAX * LA_MAX] = {0}, a2[LA_MAX * LA_MAX], a4[LA_MAX * LA_MAX], a6[LA_MAX * LA_MAX];
    double t[LA_MAX * LA_MAX] = {0}, u[LA_MAX * LA_MAX], v[LA_MAX * LA_MAX], p[LA_MAX * LA_MAX];
    double nrm = norm1(n, A), scale;
    int s = 0, i, nn = n * n;
    if (!isfinite(nrm)) return -1;
    if (nrm > theta13) s = (int)ceil(log2(nrm / theta13));
    scale = ldexp(1.0, -s);
    for (i = 0; i < nn; i++) a[i] = A[i] * scale;
    la_mul(n, n, n, a, a, a2);
    la_mul(n, n, n, a2, a2, a4);
    la_mul(n, n, n, a4, a2, a6);
    /* U = A [A6 (b13 A6 + b11 A4 + b9 A2) + b7 A6 + b5 A4 + b3 A2 + b1 I] */
    for (i = 0; i < nn; i++) t[i] = b[13] * a6[i] + b[11] * a4[i] + b[9] * a2[i];
    la_mul(n, n, n, a6, t, p);
    for (i = 0; i < nn; i++) p[i] += b[7] * a6[i] + b[5] * a4[i] + b[3] * a2[i];
    for (i = 0; i < n; i++) p[i * n + i] += b[1];
    la_mul(n, n, n, a, p, u);
    /* V = A6 (b12 A6 + b10 A4 + b8 A2) + b6 A6 + b4 A4 + b2 A2 + b0 I */
    for (i = 0; i < nn; i++) t[i] = b[12] * a6[i] + b[10] * a4[i] + b[8] * a2[i];
    la_mul(n, n, n, a6, t, v);
    for (i = 0; i < nn; i++) v[i] += b[6] * a6[i] + b[4] * a4[i] + b[2] * a2[i];
    for (i = 0; i < n; i++) v[i * n + i] += b[0];
    /* (V - U) E = V + U */
    for (i = 0; i < nn; i++) { t[i] = v[i] - u[i]; p[i] = v[i] + u[i]; }
    if (la_solve(n, n, t, p, E)) return -1;
    for (; s > 0; s--) {
        la_mul(n, n, n, E, E, t);
        memcpy(E, t, sizeof(double) * (size_t)nn);
    }
    return 0;
}

int la_lyap(int n, const double *A, const double *C, double *X)
{
    int N = n * n, i, j, k, rc;
    double *K = calloc((size_t)N * (size_t)N, sizeof(double));
    if (!K) return -1;
    /* row (i, j) of A' X + X A: sum_k A[k][i] X[k][j] + sum_k X[i][k] A[k][j] */
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double *row = K + (size_t)(i * n + j) * (size_t)N;
            for (k = 0; k < n; k++) {
                row[k * n + j] += A[k * n + i];
                row[i * n + k] += A[k * n + j];
            }
        }
    rc = la_solve(N, 1, K, C, X);
    free(K);
    if (rc == 0)                                /* X is symmetric when C is */
        for (i = 0; i < n; i++)
            for (j = 0; j < i; j++) {
                double m = 0.5 * (X[i * n + j] + X[j * n + i]);
                X[i * n + j] = X[j * n + i] = m;
            }
    return rc;
}

int la_care(int n, int m, const double *A, const double *B, const double *Q, const double *R,
            double *X)
{
    int N = 2 * n, i, j, it;
    double G[LA_MAX * LA_MAX], Ri[LA_MAX * LA_MAX], T1[LA_MAX * LA_MAX];
    double Z[4 * LA_MAX * LA_MAX], Zi[4 * LA_MAX * LA_MAX], M[2 * LA_MAX * LA_MAX];
    double rhs[2 * LA_MAX * LA_MAX], MtM[LA_MAX * LA_MAX], Mtr[LA_MAX * LA_MAX];
    double Ak[LA_MAX * LA_MAX], C[LA_MAX * LA_MAX], Xn[LA_MAX * LA_MAX];
    double wr[LA_MAX], wi[LA_MAX], prev = INFINITY;
    int scaling = 1, k;
    if (n > LA_MAX / 2 || m > n) return -1;
    /* G = B R^-1 B' */
    if (la_inv(m, R, Ri)) return -1;
    la_mul(n, m, m, B, Ri, T1);
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double s = 0.0;
            for (k = 0; k < m; k++) s += T1[i * m + k] * B[j * m + k];
            G[i * n + j] = s;
        }
    /* the Hamiltonian [[A, -G], [-Q, -A']] and its sign function (Newton iteration with
     * determinant scaling); the stable invariant subspace [I; X] is the kernel of sign + I */
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            Z[i * N + j] = A[i * n + j];
            Z[i * N + n + j] = -G[i * n + j];
            Z[(n + i) * N + j] = -Q[i * n + j];
            Z[(n + i) * N + n + j] = -A[j * n + i];
        }
    for (it = 0; it < 100; it++) {
        double c = 1.0, d = 0.0, z = 0.0, ld;
        if (la_inv(N, Z, Zi)) return -1;
        if (scaling) {
            if (log_abs_det(N, Z, &ld)) return -1;
            c = exp(-ld / N);
        }
        for (i = 0; i < N * N; i++) {
            double zn = 0.5 * (c * Z[i] + Zi[i] / c);
            d += fabs(zn - Z[i]);
            z += fabs(zn);
            Z[i] = zn;
        }
        if (d <= 1e-2 * z) scaling = 0;
        if (d <= 1e-13 * z) break;
    }
    if (it == 100) return -1;
    /* [W12; W22 + I] X = -[W11 + I; W21], by the normal equations */
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            M[i * n + j] = Z[i * N + n + j];
            M[(n + i) * n + j] = Z[(n + i) * N + n + j] + (i == j);
            rhs[i * n + j] = -(Z[i * N + j] + (i == j));
            rhs[(n + i) * n + j] = -Z[(n + i) * N + j];
        }
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double s = 0.0, r = 0.0;
            for (k = 0; k < N; k++) {
                s += M[k * n + i] * M[k * n + j];
                r += M[k * n + i] * rhs[k * n + j];
            }
            MtM[i * n + j] = s;
            Mtr[i * n + j] = r;
        }
    if (la_solve(n, n, MtM, Mtr, X)) return -1;
    /* Newton-Kleinman: (A - G X)' Xn + Xn (A - G X) = -(Q + X G X), to convergence */
    for (it = 0; it < 50; it++) {
        double d = 0.0, x = 0.0;
        for (i = 0; i < n; i++)
            for (j = 0; j < i; j++) X[i * n + j] = X[j * n + i] = 0.5 * (X[i * n + j] + X[j * n + i]);
        la_mul(n, n, n, G, X, T1);
        for (i = 0; i < n * n; i++) Ak[i] = A[i] - T1[i];
        la_mul(n, n, n, X, T1, C);
        for (i = 0; i < n * n; i++) C[i] = -(Q[i] + C[i]);
        if (la_lyap(n, Ak, C, Xn)) return -1;
        for (i = 0; i < n * n; i++) {
            d = fmax(d, fabs(Xn[i] - X[i]));
            x = fmax(x, fabs(Xn[i]));
        }
        memcpy(X, Xn, sizeof(double) * (size_t)n * (size_t)n);
        if (d <= 8.0 * DBL_EPSILON * x || (d <= 1e-10 * x && d >= prev)) break;
        prev = d;
    }
    /* the solution must stabilize: A - G X Hurwitz */
    la_mul(n, n, n, G, X, T1);
    for (i = 0; i < n * n; i++) Ak[i] = A[i] - T1[i];
    if (la_eig(n, Ak, wr, wi)) return -1;
    for (i = 0; i < n; i++) if (!(wr[i] < 0.0)) return -1;
    return 0;
}
