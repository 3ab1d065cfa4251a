/* The controller's design in C: fmus/controller/design.py, kinematics.py (workspace),
 * law.py (rigid_parameters). The scalar steps (validation, nominal theta, inverse
 * kinematics, the ZOH of the adaptation laws) are written in the Python code's operation
 * order and give its doubles; the matrix steps (inverse, Cholesky, Riccati, Lyapunov,
 * expm, eigenvalues: linalg.c) agree with numpy/scipy to rounding of their own
 * algorithms (tests/native/test_controller_native.py measures it). */
#include "fpcontract.h"

#include <math.h>
#include <string.h>

#include "design.h"
#include "linalg.h"
#include "role.h"

#define NF 4                    /* flexible coordinates */
#define NE 8                    /* eta */
#define NZ 10                   /* zeta = [eta; tau_f] */
#define N_WS 21                 /* design workspace points (kinematics.workspace_configurations) */

static const char *const SWITCH_NAMES[5] = {
    "fast_enabled", "adaptive_enabled", "deflected_kinematics", "compute_delay", "nom_gravity"};
static const int SWITCH_VR[5] = {
    VR_FAST_ENABLED, VR_ADAPTIVE_ENABLED, VR_DEFLECTED_KINEMATICS, VR_COMPUTE_DELAY,
    VR_NOM_GRAVITY};

/* the plant record's strain-gauge thicknesses (fmus/plant/params.py defaults), which the
 * nominal record keeps: plant validate requires them smaller than the link lengths */
static const double THICK[2] = {0.01, 0.008};

int ctl_validate(const double p[N_PARAMS], char *msg, size_t len)
{
    char v[40], w[40];
    int i;
    if (fmu_check_params(MODEL_PARAMS, p, N_PARAMS, msg, len)) return 1;
    for (i = 0; i < 5; i++) {
        double x = p[SWITCH_VR[i]];
        if (x != 0.0 && x != 1.0) {
            fmu_repr(x, v, sizeof v);
            fmu_say(msg, len, "parameter %s = %s must be 0 or 1", SWITCH_NAMES[i], v);
            return 1;
        }
    }
    {
        double x = p[VR_EDGE_KIND];
        if (x != 0.0 && x != 1.0 && x != 2.0) {
            fmu_repr(x, v, sizeof v);
            fmu_say(msg, len, "parameter edge_kind = %s must be 0, 1 or 2", v);
            return 1;
        }
    }
    if (p[VR_ELBOW] != 1.0 && p[VR_ELBOW] != -1.0) {
        fmu_repr(p[VR_ELBOW], v, sizeof v);
        fmu_say(msg, len, "parameter elbow = %s must be 1 or -1", v);
        return 1;
    }
    if (!(p[VR_WS_R_T_LO] <= p[VR_WS_R_T_HI])) {
        fmu_repr(p[VR_WS_R_T_LO], v, sizeof v);
        fmu_repr(p[VR_WS_R_T_HI], w, sizeof w);
        fmu_say(msg, len, "parameter ws_r_t_lo = %s m must be <= ws_r_t_hi = %s m", v, w);
        return 1;
    }
    for (i = 0; i < 2; i++) {
        if (THICK[i] >= p[i == 0 ? VR_NOM_L1 : VR_NOM_L2]) {
            fmu_repr(THICK[i], v, sizeof v);
            fmu_say(msg, len, "parameter thick%d = %s m must be smaller than l%d (slender beam)",
                    i + 1, v, i + 1);
            return 1;
        }
    }
    return 0;
}

/* law.py rigid_parameters */
static void rigid_parameters(const double p[N_PARAMS], double th[6])
{
    double l1 = p[VR_NOM_L1], l2 = p[VR_NOM_L2], rho1 = p[VR_NOM_RHO1], rho2 = p[VR_NOM_RHO2];
    double m_h2 = p[VR_NOM_M_H2], m_p = p[VR_NOM_M_P];
    double A = (rho1 * pow(l1, 3.0) / 3.0 + p[VR_NOM_J_H1] + (m_h2 + rho2 * l2 + m_p) * pow(l1, 2.0));
    double B = rho2 * pow(l2, 3.0) / 3.0 + p[VR_NOM_J_H2] + m_p * pow(l2, 2.0) + p[VR_NOM_J_P];
    double p6 = rho2 * pow(l2, 2.0) / 2.0 + m_p * l2;
    double p3 = l1 * p6;
    double p5 = rho1 * pow(l1, 2.0) / 2.0 + (m_h2 + rho2 * l2 + m_p) * l1;
    th[0] = A + B + p[VR_NOM_J_M1];
    th[1] = B;
    th[2] = p3;
    th[3] = p[VR_NOM_J_M2];
    th[4] = p5;
    th[5] = p6;
}

/* kinematics.inverse_kinematics at the edge point (r_n, r_t) = (0, rt) (edge.point) */
static int workspace_point(const double p[N_PARAMS], const EdgeGeometry *e, double rt,
                           double q[2], char *msg, size_t len)
{
    double l1 = p[VR_NOM_L1], l2 = p[VR_NOM_L2], x0, x1, d2, c2, q2;
    if (e->kind == 0) {
        x0 = e->L + 0.0;
        x1 = rt;
    } else if (e->kind == 2) {            /* edge.point(edge, 0.0, rt) */
        double o[7];
        contour_at(&e->contour, rt, o);
        x0 = o[0] + 0.0 * o[4];
        x1 = o[1] + 0.0 * o[5];
    } else {
        double rho = e->R - 0.0, phi = rt / e->R;
        x0 = e->c1 - rho * cos(phi);
        x1 = e->c2 + rho * sin(phi);
    }
    d2 = pow(x0, 2.0) + pow(x1, 2.0);
    c2 = (d2 - pow(l1, 2.0) - pow(l2, 2.0)) / (2.0 * l1 * l2);
    if (!(-1.0 <= c2 && c2 <= 1.0)) {
        char a[40], b[40], c[40], d[40];
        fmu_repr(x0, a, sizeof a);
        fmu_repr(x1, b, sizeof b);
        fmu_repr(l1, c, sizeof c);
        fmu_repr(l2, d, sizeof d);
        fmu_say(msg, len, "point (%s, %s) is out of reach of the arm "
                "(l1 = %s, l2 = %s)", a, b, c, d);
        return 1;
    }
    q2 = p[VR_ELBOW] * acos(c2);
    q[0] = atan2(x1, x0) - atan2(l2 * sin(q2), l1 + l2 * cos(q2));
    q[1] = q2;
    return 0;
}

/* numpy's pairwise sum of n <= 128 doubles (8 accumulators), for numpy.mean */
static double np_sum(const double *a, int n)
{
    double r[8], res;
    int i, j;
    if (n < 8) {
        res = 0.0;
        for (i = 0; i < n; i++) res += a[i];
        return res;
    }
    for (j = 0; j < 8; j++) r[j] = a[j];
    for (i = 8; i < n - (n % 8); i += 8)
        for (j = 0; j < 8; j++) r[j] += a[i + j];
    res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; i++) res += a[i];
    return res;
}

/* design.fast_matrices: A (8 x 8), B (8 x 2) of eq. 38 at q = [q_r; 0]; Hff (4 x 4) too */
static int fast_matrices(const NominalArm *arm, const double Kf[16], const double Kfi[16],
                         const double q_r[2], double A[64], double B[16], double Hff[16])
{
    double q[6] = {q_r[0], q_r[1], 0.0, 0.0, 0.0, 0.0}, M[36], H[36], Dff[16], KH[16];
    double T1[16], T2[16], Hfr[8], KB[8];
    int i, j;
    ctl_mass_matrix(arm, q, M);
    if (la_inv(6, M, H)) return -1;
    for (i = 0; i < NF; i++)
        for (j = 0; j < NF; j++) {
            Hff[i * NF + j] = H[(2 + i) * 6 + 2 + j];
            Dff[i * NF + j] = arm->D[2 + i][2 + j];
        }
    for (i = 0; i < NF; i++)
        for (j = 0; j < 2; j++) Hfr[i * 2 + j] = H[(2 + i) * 6 + j];
    for (i = 0; i < 16; i++) T1[i] = -Kf[i];
    la_mul(NF, NF, NF, T1, Hff, KH);            /* -K H_ff */
    la_mul(NF, NF, NF, KH, Dff, T1);
    la_mul(NF, NF, NF, T1, Kfi, T2);            /* -K H_ff D K^-1 */
    la_mul(NF, NF, 2, Kf, Hfr, KB);             /* K H_fr */
    memset(A, 0, sizeof(double) * 64);
    memset(B, 0, sizeof(double) * 16);
    for (i = 0; i < NF; i++) {
        A[i * NE + NF + i] = 1.0;
        for (j = 0; j < NF; j++) {
            A[(NF + i) * NE + j] = KH[i * NF + j];
            A[(NF + i) * NE + NF + j] = T2[i * NF + j];
        }
        for (j = 0; j < 2; j++) B[(NF + i) * 2 + j] = KB[i * 2 + j];
    }
    return 0;
}

/* design._scaling: S (10 x 10) with zeta = S xi */
static int scaling(const double Kfi[16], const double Hff[16], double E_max, double tau_max,
                   double S[100])
{
    double W1[16], W2[16], Hi[16], T[16], L[16], U[16], Si[16];
    int i, j, b;
    if (la_inv(NF, Hff, Hi)) return -1;
    la_mul(NF, NF, NF, Kfi, Hi, T);
    la_mul(NF, NF, NF, T, Kfi, W2);
    for (i = 0; i < 16; i++) {
        W1[i] = Kfi[i] / (2.0 * E_max);
        W2[i] = W2[i] / (2.0 * E_max);
    }
    memset(S, 0, sizeof(double) * 100);
    for (b = 0; b < 2; b++) {
        const double *W = b ? W2 : W1;
        for (i = 0; i < NF; i++)
            for (j = 0; j < NF; j++) T[i * NF + j] = 0.5 * (W[i * NF + j] + W[j * NF + i]);
        if (la_cholesky(NF, T, L)) return -1;
        for (i = 0; i < NF; i++)
            for (j = 0; j < NF; j++) U[i * NF + j] = L[j * NF + i];   /* C = L' */
        if (la_inv(NF, U, Si)) return -1;
        for (i = 0; i < NF; i++)
            for (j = 0; j < NF; j++) S[(b * NF + i) * NZ + b * NF + j] = Si[i * NF + j];
    }
    S[8 * NZ + 8] = S[9 * NZ + 9] = tau_max;
    return 0;
}

/* design.closed_loop_matrix [[A, B], [F, G]] (10 x 10) */
static void closed_loop(const double A[64], const double B[16], const double F[16],
                        const double G[4], double Z[100])
{
    int i, j;
    for (i = 0; i < NE; i++) {
        for (j = 0; j < NE; j++) Z[i * NZ + j] = A[i * NE + j];
        for (j = 0; j < 2; j++) Z[i * NZ + NE + j] = B[i * 2 + j];
    }
    for (i = 0; i < 2; i++) {
        for (j = 0; j < NE; j++) Z[(NE + i) * NZ + j] = F[i * NE + j];
        for (j = 0; j < 2; j++) Z[(NE + i) * NZ + NE + j] = G[i * 2 + j];
    }
}

static double max_real(const double Z[100], int *rc)
{
    double wr[NZ], wi[NZ], m = -INFINITY;
    int i;
    if (la_eig(NZ, Z, wr, wi)) { *rc = -1; return NAN; }
    for (i = 0; i < NZ; i++) if (wr[i] > m) m = wr[i];
    return m;
}

/* design._zoh_scalar: x' = gain (u - sigma x) -> x[k+1] = a x[k] + b u[k] */
static void zoh_scalar(double gain, double sigma, double T, double *a, double *b)
{
    if (gain == 0.0) { *a = 1.0; *b = 0.0; }
    else if (sigma == 0.0) { *a = 1.0; *b = gain * T; }
    else { *a = exp(-gain * sigma * T); *b = -expm1(-gain * sigma * T) / sigma; }
}

#define FAIL(text) do { fmu_say(msg, len, "%s", text); return 1; } while (0)

void ctl_design_free(Design *d)
{
    contour_free(&d->law.edge.contour);
}

int ctl_design(const double p[N_PARAMS], const char *edge_text, Design *d, char *msg,
               size_t len)
{
    ArmRecord rec;
    NominalArm arm;
    EdgeGeometry edge;
    FastDesign *fd = &d->fast;
    LawConstants *lc = &d->law;
    double ws[N_WS][2], col[N_WS], q2lo, q2hi, Kf[16], Kfi[16], Hff[16];
    double Aaug[100], Baug[20], Si[100], T1[100], Axi[100], Bxi[20], Q[100], Rw[4], X[100];
    double Kl[20], FG[20], Z[100], E[100], Acl[100], P[100], w[NZ], Pn = 0.0;
    double delta, step, alpha = -INFINITY, re_ws = -INFINITY, rho_ws = -INFINITY;
    double T = p[VR_T];
    int i, j, k, rc = 0, on;

    if (ctl_validate(p, msg, len)) return 1;
    memset(d, 0, sizeof *d);
    rec.l1 = p[VR_NOM_L1]; rec.l2 = p[VR_NOM_L2]; rec.rho1 = p[VR_NOM_RHO1];
    rec.rho2 = p[VR_NOM_RHO2]; rec.EI1 = p[VR_NOM_EI1]; rec.EI2 = p[VR_NOM_EI2];
    rec.m_h2 = p[VR_NOM_M_H2]; rec.J_h1 = p[VR_NOM_J_H1]; rec.J_h2 = p[VR_NOM_J_H2];
    rec.m_p = p[VR_NOM_M_P]; rec.J_p = p[VR_NOM_J_P]; rec.zeta = p[VR_NOM_ZETA];
    rec.J_m1 = p[VR_NOM_J_M1]; rec.J_m2 = p[VR_NOM_J_M2]; rec.gravity = p[VR_NOM_GRAVITY] != 0.0;
    if (ctl_arm_build(&rec, &arm, msg, len)) return 1;
    memset(&edge, 0, sizeof edge);
    edge.kind = (int)p[VR_EDGE_KIND];
    edge.L = p[VR_L]; edge.c1 = p[VR_C1]; edge.c2 = p[VR_C2]; edge.R = p[VR_R];
    if (edge.kind == 2 && contour_parse(edge_text ? edge_text : "", "edge", &edge.contour,
                                        msg, len))
        return 1;
    /* the design owns the contour from here: every later failure frees it */
    lc->edge = edge;
    rigid_parameters(p, d->theta0);
    for (i = 0; i < NF; i++)
        for (j = 0; j < NF; j++) Kf[i * NF + j] = arm.K[2 + i][2 + j];
    if (la_inv(NF, Kf, Kfi)) FAIL("the nominal modal stiffness is singular");

    /* workspace: numpy.linspace(ws_r_t_lo, ws_r_t_hi, 21), the rigid IK at r_n = 0 */
    delta = p[VR_WS_R_T_HI] - p[VR_WS_R_T_LO];
    step = delta / (N_WS - 1);
    for (k = 0; k < N_WS; k++) {
        double rt = step == 0.0 ? (double)k / (N_WS - 1) * delta + p[VR_WS_R_T_LO]
                                : (double)k * step + p[VR_WS_R_T_LO];
        if (k == N_WS - 1) rt = p[VR_WS_R_T_HI];
        if (workspace_point(p, &edge, rt, ws[k], msg, len)) return 1;
    }
    for (k = 0; k < N_WS; k++) col[k] = ws[k][0];
    q2lo = q2hi = ws[0][1];
    for (k = 1; k < N_WS; k++) {
        if (ws[k][1] < q2lo || isnan(ws[k][1])) q2lo = ws[k][1];
        if (ws[k][1] > q2hi || isnan(ws[k][1])) q2hi = ws[k][1];
    }
    fd->q_design[0] = np_sum(col, N_WS) / N_WS;
    fd->q_design[1] = 0.5 * (q2lo + q2hi);

    /* eq. 38 at the nominal configuration, the scaling S and the LQR of eq. 39 */
    if (fast_matrices(&arm, Kf, Kfi, fd->q_design, fd->A0, fd->B0, Hff))
        FAIL("the nominal mass matrix is singular");
    if (scaling(Kfi, Hff, p[VR_FAST_E_MAX], p[VR_FAST_TAU_MAX], fd->S))
        FAIL("the fast design's energy weights are not positive definite");
    memset(Aaug, 0, sizeof Aaug);
    memset(Baug, 0, sizeof Baug);
    for (i = 0; i < NE; i++) {
        for (j = 0; j < NE; j++) Aaug[i * NZ + j] = fd->A0[i * NE + j];
        for (j = 0; j < 2; j++) Aaug[i * NZ + NE + j] = fd->B0[i * 2 + j];
    }
    Baug[NE * 2 + 0] = Baug[(NE + 1) * 2 + 1] = 1.0;
    if (la_inv(NZ, fd->S, Si)) FAIL("the fast design's scaling is singular");
    la_mul(NZ, NZ, NZ, Si, Aaug, T1);
    la_mul(NZ, NZ, NZ, T1, fd->S, Axi);
    la_mul(NZ, NZ, 2, Si, Baug, Bxi);
    memset(Q, 0, sizeof Q);
    for (i = 0; i < NZ; i++) {
        Q[i * NZ + i] = 1.0;
        Axi[i * NZ + i] += p[VR_FAST_BETA];
    }
    Rw[0] = Rw[3] = 1.0 / pow(p[VR_FAST_DTAU_MAX], 2.0);
    Rw[1] = Rw[2] = 0.0;
    if (la_care(NZ, 2, Axi, Bxi, Q, Rw, X))
        FAIL("the LQR of the fast subsystem (eq. 39) has no stabilizing Riccati solution");
    /* K_lqr = Rw^-1 Bxi' X; [F G] = -K_lqr S^-1 */
    for (i = 0; i < 2; i++)
        for (j = 0; j < NZ; j++) {
            double s = 0.0;
            for (k = 0; k < NZ; k++) s += Bxi[k * 2 + i] * X[k * NZ + j];
            T1[i * NZ + j] = s;
        }
    if (la_solve(2, NZ, Rw, T1, Kl)) FAIL("the LQR torque-rate weight is singular");
    la_mul(2, NZ, NZ, Kl, Si, FG);
    for (i = 0; i < 2; i++) {
        for (j = 0; j < NE; j++) fd->F[i * NE + j] = -FG[i * NZ + j];
        for (j = 0; j < 2; j++) fd->G[i * 2 + j] = -FG[i * NZ + NE + j];
    }
    /* eq. 41: the Lyapunov margin 1 / (2 ||P||) in the coordinates xi */
    closed_loop(fd->A0, fd->B0, fd->F, fd->G, Z);
    d->max_real_nominal = max_real(Z, &rc);
    la_mul(NZ, NZ, NZ, Si, Z, T1);
    la_mul(NZ, NZ, NZ, T1, fd->S, Acl);
    for (i = 0; i < NZ * NZ; i++) Q[i] = -Q[i];
    if (la_lyap(NZ, Acl, Q, P)) FAIL("the Lyapunov equation of eq. 41 is singular");
    if (la_sym_eig(NZ, P, w)) FAIL("the eigenvalues of the Lyapunov matrix P did not converge");
    for (i = 0; i < NZ; i++) if (fabs(w[i]) > Pn) Pn = fabs(w[i]);
    d->calc[CALC_MARGIN] = 1.0 / (2.0 * Pn);
    /* exact ZOH of eq. 39: expm([[G, F], [0, 0]] T) */
    memset(Z, 0, sizeof Z);
    for (i = 0; i < 2; i++) {
        for (j = 0; j < 2; j++) Z[i * NZ + j] = fd->G[i * 2 + j] * T;
        for (j = 0; j < NE; j++) Z[i * NZ + 2 + j] = fd->F[i * NE + j] * T;
    }
    if (la_expm(NZ, Z, E)) FAIL("the ZOH of eq. 39 (matrix exponential) failed");
    for (i = 0; i < 2; i++) {
        for (j = 0; j < 2; j++) fd->Ad[i * 2 + j] = E[i * NZ + j];
        for (j = 0; j < NE; j++) fd->Bd[i * NE + j] = E[i * NZ + 2 + j];
    }

    /* Theorem 3.3 over the workspace: the model variation, eq. 40's eigenvalues, the
     * sampled fast loop */
    for (k = 0; k < N_WS && rc == 0; k++) {
        double A[64], B[16], H4[16], Bs[100], Phi[100], Ac[100], wr[NZ], wi[NZ], r = 0.0, a;
        if (fast_matrices(&arm, Kf, Kfi, ws[k], A, B, H4)) FAIL("a workspace mass matrix is singular");
        memset(Bs, 0, sizeof Bs);
        for (i = 0; i < NE; i++) {
            for (j = 0; j < NE; j++) Bs[i * NZ + j] = A[i * NE + j] - fd->A0[i * NE + j];
            for (j = 0; j < 2; j++) Bs[i * NZ + NE + j] = B[i * 2 + j] - fd->B0[i * 2 + j];
        }
        la_mul(NZ, NZ, NZ, Si, Bs, T1);
        la_mul(NZ, NZ, NZ, T1, fd->S, Ac);
        a = la_norm2(NZ, NZ, Ac);
        if (a > alpha || isnan(a)) alpha = a;
        closed_loop(A, B, fd->F, fd->G, Z);
        a = max_real(Z, &rc);
        if (a > re_ws || isnan(a)) re_ws = a;
        memset(Z, 0, sizeof Z);
        for (i = 0; i < NE; i++) {
            for (j = 0; j < NE; j++) Z[i * NZ + j] = A[i * NE + j] * T;
            for (j = 0; j < 2; j++) Z[i * NZ + NE + j] = B[i * 2 + j] * T;
        }
        if (la_expm(NZ, Z, Phi)) FAIL("the sampled fast loop (matrix exponential) failed");
        for (i = 0; i < NE; i++)
            for (j = 0; j < NZ; j++) Ac[i * NZ + j] = Phi[i * NZ + j];
        for (i = 0; i < 2; i++) {
            for (j = 0; j < NE; j++) Ac[(NE + i) * NZ + j] = fd->Bd[i * NE + j];
            for (j = 0; j < 2; j++) Ac[(NE + i) * NZ + NE + j] = fd->Ad[i * 2 + j];
        }
        if (la_eig(NZ, Ac, wr, wi)) { rc = -1; break; }
        for (i = 0; i < NZ; i++) r = fmax(r, hypot(wr[i], wi[i]));
        if (r > rho_ws) rho_ws = r;
    }
    if (rc) FAIL("the eigenvalues of the fast loop did not converge");
    d->calc[CALC_VARIATION] = alpha;
    d->calc[CALC_RATIO] = alpha > 0.0 ? d->calc[CALC_MARGIN] / alpha : INFINITY;
    d->calc[CALC_MAX_REAL] = re_ws;
    d->calc[CALC_MAX_RHO] = rho_ws;

    /* scalar.constants: what the law reads */
    lc->arm = arm.scalar;
    lc->l1 = p[VR_NOM_L1]; lc->l2 = p[VR_NOM_L2];
    lc->phi11 = arm.phiL[0][0]; lc->phi12 = arm.phiL[0][1];
    lc->phi21 = arm.phiL[1][0]; lc->phi22 = arm.phiL[1][1];
    lc->dphi11 = arm.dphiL[0][0]; lc->dphi12 = arm.dphiL[0][1];
    lc->edge = edge;
    lc->K_r = p[VR_K_R]; lc->K_p = p[VR_K_P]; lc->lambda_d = p[VR_LAMBDA_D];
    lc->K_dn = p[VR_K_DN]; lc->v_reg = p[VR_V_REG];
    lc->fast_on = p[VR_FAST_ENABLED] != 0.0;
    lc->deflected = p[VR_DEFLECTED_KINEMATICS] != 0.0;
    lc->delayed = p[VR_COMPUTE_DELAY] != 0.0;
    lc->g = arm.g;
    memcpy(lc->Kf, Kf, sizeof Kf);
    memcpy(lc->Ad, fd->Ad, sizeof lc->Ad);
    memcpy(lc->Bd, fd->Bd, sizeof lc->Bd);
    for (i = 0; i < NF; i++)
        for (j = 0; j < NF; j++) {
            T1[i * NF + j] = fd->S[i * NZ + j];
            Z[i * NF + j] = fd->S[(NF + i) * NZ + NF + j];
        }
    if (la_inv(NF, T1, lc->Si1) || la_inv(NF, Z, lc->Si2)) FAIL("the fast design's scaling is singular");
    on = p[VR_ADAPTIVE_ENABLED] != 0.0;
    zoh_scalar(on ? p[VR_GAMMA1_INV] : 0.0, p[VR_SIGMA1], T, &lc->a1, &lc->b1);
    zoh_scalar(on ? p[VR_GAMMA2_INV] : 0.0, p[VR_SIGMA2], T, &lc->a2, &lc->b2);
    /* the law needs the links' static sag over the workspace (design.py) */
    for (k = 0; lc->g != 0.0 && k < N_WS; k++) {
        double sag[4];
        if (ctl_static_sag(lc, ws[k][0], ws[k][1], sag)) {
            char a[40], b[40];
            fmu_repr(ws[k][0], a, sizeof a);
            fmu_repr(ws[k][1], b, sizeof b);
            fmu_say(msg, len, "the nominal arm has no static sag under gravity at q_r = [%s, %s] "
                    "rad (the fixed point K q_f = -G_f(q_r, q_f) does not converge: the links "
                    "buckle under their weight)", a, b);
            return 1;
        }
    }
    return 0;
}
