/* Dense linear algebra for the controller's design (design.c): small real matrices, row
 * major, n <= LA_MAX (the Kronecker form of a 10 x 10 Lyapunov equation is 100 x 100).
 * The algorithms are the textbook ones, chosen for accuracy at these sizes (readme.md);
 * linalg.c holds the solvers, eigen.c the eigenvalue routines. */
#ifndef DEBURR_CONTROLLER_LINALG_H
#define DEBURR_CONTROLLER_LINALG_H

#define LA_MAX 20           /* largest n of a dense matrix (the 20 x 20 Hamiltonian) */

/* C = A B, A n x m, B m x p (C may not alias A or B) */
void la_mul(int n, int m, int p, const double *A, const double *B, double *C);
/* Solve A X = B (A n x n, B n x m, n <= 100) by LU with partial pivoting; X may alias B.
 * 0: ok; -1: A singular (a zero pivot). */
int la_solve(int n, int m, const double *A, const double *B, double *X);
/* inverse of A (n x n); 0 ok, -1 singular */
int la_inv(int n, const double *A, double *Ainv);
/* lower Cholesky factor L of A = L L' (numpy.linalg.cholesky); 0 ok, -1 not positive definite */
int la_cholesky(int n, const double *A, double *L);
/* expm(A) by scaling and squaring with the [13/13] Pade approximant (Higham 2005) */
int la_expm(int n, const double *A, double *E);
/* X of A' X + X A = C (n <= 10) by its Kronecker form and LU; 0 ok, -1 singular */
int la_lyap(int n, const double *A, const double *C, double *X);
/* eigenvalues of a symmetric A (cyclic Jacobi), unordered; 0 ok, -1 no convergence */
int la_sym_eig(int n, const double *A, double *w);
/* spectral norm ||A||_2 of A (n x m): sqrt of the largest eigenvalue of A' A */
double la_norm2(int n, int m, const double *A);
/* eigenvalues wr + i wi of a general A (Hessenberg reduction, Francis double-shift QR);
 * 0 ok, -1 no convergence */
int la_eig(int n, const double *A, double *wr, double *wi);
/* the stabilizing X of A' X + X A - X B R^-1 B' X + Q = 0 (n <= 10, m <= n): the matrix
 * sign function of the Hamiltonian for a stabilizing start, then Newton-Kleinman steps to
 * convergence; R symmetric positive definite. 0 ok, -1 failed (no stabilizing solution
 * found) */
int la_care(int n, int m, const double *A, const double *B, const double *Q, const double *R,
            double *X);

#endif
