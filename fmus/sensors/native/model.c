/* SensorsNative: the measurement chain, the math only (no FMI here).
 *
 * Each function is the C form of the Python function of the same name in
 * fmus/sensors/model.py, written in the same floating-point operation order so that both
 * give the same doubles from the same calibration G (readme.md). The calibration itself is
 * built from the shared modes (fmus/native/modes.h) and agrees with Python's to rounding.
 * Sample times are t0 + k T from the integer counter k, never accumulated. The functions
 * the shared FMI layer calls (fmus/native/role.h) are at the end.
 */
#include "fpcontract.h"

#include <math.h>
#include <string.h>

#include "model.h"
#include "modes.h"
#include "noise.h"
#include "sampling.h"

/* math.pi (M_PI is not C99) */
#define PI 3.141592653589793

/* ------------------------------------------------------------------ parameter record */

/* params.py SensorsParams: name, unit, meaning, default, valid range (in declaration order,
 * which is the value-reference order and the order the checks run in) */
const ParamInfo MODEL_PARAMS[N_PARAMS] = {
    {"T", "s",
     "sample period of the measurement (the controller's T)",
     0.0033333333333333335, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"seed", "1",
     "seed of every noise source (the same seed: the same noise)",
     0.0, 1, 0, 0, 0, 0.0, 0.0, "0", NULL},
    {"noise", "1",
     "1: gauge and force-sensor noise on; 0: off",
     1.0, 1, 0, 1, 0, 0.0, 1.0, "0", "1"},
    {"quantization", "1",
     "1: encoder quantization on; 0: exact joint angles",
     1.0, 1, 0, 1, 0, 0.0, 1.0, "0", "1"},
    {"force_filter", "1",
     "1: the force sensor's first-order low-pass on; 0: off",
     1.0, 1, 0, 1, 0, 0.0, 1.0, "0", "1"},
    {"stamped", "1",
     "1: a sample whose force signals (stamp t_s, the time of the tool state they describe) are older than the sample instant is refused (a Jacobi-type host: readme, hosts); 0: no check",
     0.0, 1, 0, 1, 0, 0.0, 1.0, "0", "1"},
    {"sigma_eps", "1",
     "strain noise of each gauge channel, 1 sigma",
     2.3331848941179939e-07, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"f_c_modal", "Hz",
     "cut-off of the first-order low-pass of the modal rates (backward difference of q_f)",
     10.0, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"counts_per_rev", "1",
     "encoder lines per motor revolution",
     500.0, 1, 0, 0, 0, 1.0, 0.0, "1.0", NULL},
    {"decoding", "1",
     "quadrature decoding factor (x4: both edges of both channels)",
     4.0, 1, 0, 0, 0, 1.0, 0.0, "1.0", NULL},
    {"gear_1", "1",
     "gear ratio of joint 1 (motor turns per joint turn)",
     128.0, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"gear_2", "1",
     "gear ratio of joint 2",
     100.0, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"f_c_joint", "Hz",
     "cut-off of the first-order low-pass of the joint rates (backward difference of the encoder angle)",
     100.0, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"sigma_force", "N",
     "force-sensor noise of each component, 1 sigma",
     0.003125, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"f_c_force", "Hz",
     "cut-off of the force sensor's first-order low-pass (its anti-alias filter)",
     100.0, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"offset_lambda", "N",
     "offset of the normal force reading",
     0.0, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"offset_f_t", "N",
     "offset of the cutting force reading",
     0.0, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"l1", "m",
     "length of link 1",
     0.6, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"l2", "m",
     "length of link 2",
     0.6, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"rho1", "kg/m",
     "linear mass density of link 1",
     1.35, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"rho2", "kg/m",
     "linear mass density of link 2",
     0.864, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"EI1", "N.m2",
     "flexural rigidity of link 1",
     287.08333333333337, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"EI2", "N.m2",
     "flexural rigidity of link 2",
     117.58933333333334, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"m_h2", "kg",
     "mass of hub 2 (elbow drive), at the tip of link 1",
     1.3, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"J_h2", "kg.m2",
     "inertia of hub 2, rotating with link 2's root frame",
     0.001, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"m_p", "kg",
     "payload (tool) mass at the tip of link 2",
     0.5, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"J_p", "kg.m2",
     "payload (tool) inertia about the tip of link 2",
     0.0002, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"thick1", "m",
     "thickness of link 1 in the bending plane (for strain)",
     0.01, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"thick2", "m",
     "thickness of link 2 in the bending plane (for strain)",
     0.008, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"x_g_1", "m",
     "strain gauge 1 on link 1: distance from joint 1",
     0.13, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"x_g_2", "m",
     "strain gauge 2 on link 1: distance from joint 1",
     0.46, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"x_g_3", "m",
     "strain gauge 3 on link 2: distance from joint 2",
     0.1, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"x_g_4", "m",
     "strain gauge 4 on link 2: distance from joint 2",
     0.37, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
};

/* ------------------------------------------------------------------ setup (model.setup) */

/* gauges.GAUGE_LINK: gauges 1, 2 on link 1; 3, 4 on link 2 */
static const int GAUGE_LINK[4] = {0, 0, 1, 1};

/* the 2-norm condition number of the 2 x 2 matrix [[a, b], [c, d]] (numpy.linalg.cond):
 * the ratio of its singular values, from its Frobenius norm and determinant */
static double cond2(double a, double b, double c, double d)
{
    const double f = a * a + b * b + c * c + d * d, det = fabs(a * d - b * c);
    double s1;
    if (det == 0.0) return INFINITY;
    /* s1 + s2 = sqrt(f + 2 det), s1 - s2 = sqrt(f - 2 det) */
    s1 = 0.5 * (sqrt(f + 2.0 * det) + sqrt(fmax(f - 2.0 * det, 0.0)));
    return s1 * s1 / det;
}

/* numpy.linalg.inv of a 2 x 2 matrix as LAPACK's gesv computes it (OpenBLAS: partial
 * pivoting, the pivots applied as reciprocals): A[r][c] -> X[r][c] */
static void inv2(const double A[2][2], double X[2][2])
{
    int swap = fabs(A[1][0]) > fabs(A[0][0]), j;
    const double a = swap ? A[1][0] : A[0][0], b = swap ? A[1][1] : A[0][1];
    const double c = swap ? A[0][0] : A[1][0], d = swap ? A[0][1] : A[1][1];
    const double ia = 1.0 / a, l = c * ia, u = d - l * b, iu = 1.0 / u;
    for (j = 0; j < 2; j++) {
        /* column j of the identity, its rows permuted as A's */
        const double e1 = (swap ? j == 1 : j == 0) ? 1.0 : 0.0;
        const double e2 = (swap ? j == 0 : j == 1) ? 1.0 : 0.0;
        const double y2 = e2 - l * e1, x2 = y2 * iu;
        X[0][j] = (e1 - b * x2) * ia;
        X[1][j] = x2;
    }
}

/* gauges.validate_gauges: each gauge on its link, x_g <= l */
static int validate_gauges(const double p[N_PARAMS], char *msg, size_t len)
{
    int k;
    for (k = 0; k < 4; k++) {
        const int link = GAUGE_LINK[k];
        const double x = p[VR_X_G_1 + k], l = p[link ? VR_L2 : VR_L1];
        if (x > l) {
            char xv[40], lv[40];
            fmu_repr(x, xv, sizeof xv);
            fmu_repr(l, lv, sizeof lv);
            fmu_say(msg, len, "parameter x_g_%d = %s m must be <= l%d = %s m (the gauge lies "
                    "on link %d)", k + 1, xv, link + 1, lv, link + 1);
            return 1;
        }
    }
    return 0;
}

/* strain_to_modes: per link G_i = -(c_i K_i)^-1 with K_i[g][j] = phi_ij''(x_g) of its two
 * gauges; refused where the column-scaled K_i has a condition number of 1e6 or more */
static int strain_to_modes(const double p[N_PARAMS], const LinkModes md[2], double G[2][2][2],
                           char *msg, size_t len)
{
    int i, g, j;
    for (i = 0; i < 2; i++) {
        const double x[2] = {p[VR_X_G_1 + 2 * i], p[VR_X_G_1 + 2 * i + 1]};
        const double c = 0.5 * p[i ? VR_THICK2 : VR_THICK1];
        double K[2][2], root[2], cK[2][2], X[2][2], cond;
        for (g = 0; g < 2; g++) modes_link_eval(&md[i], x[g], 2, K[g]);
        modes_link_eval(&md[i], 0.0, 2, root);
        cond = cond2(K[0][0] / fabs(root[0]), K[0][1] / fabs(root[1]),
                     K[1][0] / fabs(root[0]), K[1][1] / fabs(root[1]));
        if (!(cond < 1e6)) {
            char a[40], b[40], cv[40];
            fmu_repr(x[0], a, sizeof a);
            fmu_repr(x[1], b, sizeof b);
            if (isfinite(cond)) fmu_say(cv, sizeof cv, "%.3g", cond);
            else fmu_repr(cond, cv, sizeof cv);     /* Python's format: nan, inf */
            fmu_say(msg, len, "the gauges x_g_%d = %s m and x_g_%d = %s m cannot tell link "
                    "%d's two modes apart (condition number %s of their curvatures)",
                    2 * i + 1, a, 2 * i + 2, b, i + 1, cv);
            return 1;
        }
        for (g = 0; g < 2; g++)
            for (j = 0; j < 2; j++) cK[g][j] = c * K[g][j];
        inv2((const double (*)[2])cK, X);
        for (g = 0; g < 2; g++)
            for (j = 0; j < 2; j++) G[i][g][j] = -X[g][j];
    }
    return 0;
}

int sensors_setup(const double p[N_PARAMS], ModelSetup *m, char *msg, size_t len)
{
    static const char *const SWITCHES[3] = {"noise", "quantization", "force_filter"};
    static const int SWITCH_VR[3] = {VR_NOISE, VR_QUANTIZATION, VR_FORCE_FILTER};
    double Mt[2], Jt[2], omega[2];
    LinkModes md[2];
    char v[40];
    int i, rc;
    if (fmu_check_params(MODEL_PARAMS, p, N_PARAMS, msg, len)) return 1;
    for (i = 0; i < 3; i++)
        if (p[SWITCH_VR[i]] != 0.0 && p[SWITCH_VR[i]] != 1.0) {
            fmu_repr(p[SWITCH_VR[i]], v, sizeof v);
            fmu_say(msg, len, "parameter %s = %s must be 0 or 1", SWITCHES[i], v);
            return 1;
        }
    if (p[VR_SEED] != floor(p[VR_SEED])) {
        fmu_repr(p[VR_SEED], v, sizeof v);
        fmu_say(msg, len, "parameter seed = %s must be an integer", v);
        return 1;
    }
    if (validate_gauges(p, msg, len)) return 1;
    /* arm.build: validate (the range checks are the record's, passed above), the slender
     * links, then the modes */
    for (i = 0; i < 2; i++) {
        const double thick = p[i ? VR_THICK2 : VR_THICK1], l = p[i ? VR_L2 : VR_L1];
        if (thick >= l) {
            fmu_repr(thick, v, sizeof v);
            fmu_say(msg, len, "parameter thick%d = %s m must be smaller than l%d (slender "
                    "beam)", i + 1, v, i + 1);
            return 1;
        }
    }
    modes_tip_bodies(p[VR_L2], p[VR_RHO2], p[VR_M_H2], p[VR_J_H2], p[VR_M_P], p[VR_J_P], Mt,
                     Jt);
    for (i = 0; i < 2; i++) {
        const double l = p[i ? VR_L2 : VR_L1], rho = p[i ? VR_RHO2 : VR_RHO1],
            EI = p[i ? VR_EI2 : VR_EI1];
        if ((rc = modes_link(l, rho, EI, Mt[i], Jt[i], &md[i], omega))) {
            modes_not_found(i + 1, rc, l, rho, EI, Mt[i], Jt[i], msg, len);
            return 1;
        }
    }
    if (strain_to_modes(p, md, m->G, msg, len)) return 1;
    memcpy(m->p, p, sizeof m->p);
    m->counts[0] = p[VR_COUNTS_PER_REV] * p[VR_DECODING] * p[VR_GEAR_1];
    m->counts[1] = p[VR_COUNTS_PER_REV] * p[VR_DECODING] * p[VR_GEAR_2];
    m->a_modal = exp(-2 * PI * p[VR_F_C_MODAL] * p[VR_T]);
    m->a_joint = exp(-2 * PI * p[VR_F_C_JOINT] * p[VR_T]);
    m->a_force = exp(-2 * PI * p[VR_F_C_FORCE] * p[VR_T]);
    return 0;
}

/* ------------------------------------------------------------------ the parts */

/* quantize: the angle an encoder of `counts` per joint revolution reports, the nearest count
 * (Python's round: half to even, which rint is in the default rounding mode); -1 where
 * Python's round meets an infinite quotient (OverflowError) */
static int quantize(double q, double counts, double *out)
{
    const double step = 2.0 * PI / counts, n = q / step;
    if (!isfinite(n)) return -1;
    *out = step * rint(n);
    return 0;
}

/* rate_filter: y_k = a y_(k-1) + (1 - a) (u_k - u_(k-1)) / T */
static double rate_filter(double a, double T, double y_prev, double u, double u_prev)
{
    return a * y_prev + (1.0 - a) * (u - u_prev) / T;
}

/* lowpass: y_k = a y_(k-1) + (1 - a) u_k */
static double lowpass(double a, double y_prev, double u)
{
    return a * y_prev + (1.0 - a) * u;
}

/* ------------------------------------------------------------------ one sample */

int sensors_sample(const ModelSetup *m, const ModelState *x, const double u[N_INPUTS],
                   ModelState *next, double y[N_OUTPUTS], char *msg, size_t len)
{
    const double *p = m->p, T = p[VR_T];
    double z[N_NOISE] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, eps_m[4], forces[2];
    int i, first = x->k == 0;
    if (p[VR_NOISE] != 0.0) noise_normals(p[VR_SEED], x->k, N_NOISE, z);
    *next = *x;
    for (i = 0; i < 4; i++) eps_m[i] = u[IN_EPS + i] + p[VR_SIGMA_EPS] * z[i];
    /* modes_from_strain: link i's two q_f from its two gauges */
    for (i = 0; i < 2; i++) {
        const double e1 = eps_m[2 * i], e2 = eps_m[2 * i + 1];
        next->q_f[2 * i] = m->G[i][0][0] * e1 + m->G[i][0][1] * e2;
        next->q_f[2 * i + 1] = m->G[i][1][0] * e1 + m->G[i][1][1] * e2;
    }
    for (i = 0; i < 2; i++) {
        next->q_r[i] = u[IN_Q_R_TRUE + i];
        if (p[VR_QUANTIZATION] != 0.0
            && quantize(u[IN_Q_R_TRUE + i], m->counts[i], &next->q_r[i])) {
            fmu_say(msg, len, "OverflowError: cannot convert float infinity to integer");
            return 1;
        }
    }
    forces[0] = u[IN_LAMBDA_TRUE];
    forces[1] = u[IN_F_T_TRUE];
    if (first) {
        for (i = 0; i < 4; i++) next->dq_f[i] = 0.0;
        for (i = 0; i < 2; i++) {
            next->dq_r[i] = 0.0;
            next->force[i] = forces[i];
        }
    } else {
        for (i = 0; i < 4; i++)
            next->dq_f[i] = rate_filter(m->a_modal, T, x->dq_f[i], next->q_f[i], x->q_f[i]);
        for (i = 0; i < 2; i++) {
            next->dq_r[i] = rate_filter(m->a_joint, T, x->dq_r[i], next->q_r[i], x->q_r[i]);
            next->force[i] = p[VR_FORCE_FILTER] != 0.0
                ? lowpass(m->a_force, x->force[i], forces[i]) : forces[i];
        }
    }
    next->k = x->k + 1;
    for (i = 0; i < 2; i++) {
        y[OUT_Q_R + i] = next->q_r[i];
        y[OUT_DQ_R + i] = next->dq_r[i];
    }
    for (i = 0; i < 4; i++) {
        y[OUT_Q_F + i] = next->q_f[i];
        y[OUT_DQ_F + i] = next->dq_f[i];
    }
    y[OUT_LAMBDA] = next->force[0] + p[VR_OFFSET_LAMBDA] + p[VR_SIGMA_FORCE] * z[4];
    y[OUT_F_T] = next->force[1] + p[VR_OFFSET_F_T] + p[VR_SIGMA_FORCE] * z[5];
    return 0;
}

/* ------------------------------------------------------------------ the role (fmus/native/role.h) */

/* the inputs' start values, those of the modelDescription: the cell's start pose
 * (fmus/startpose.py INPUTS["Sensors"]) */
const double MODEL_INPUT_START[N_INPUTS] = {
    0.0, 0.0, 0.0, 0.0, -0.8730586630652782, 1.5584349008718834, 0.0, 0.0, 0.0};

/* the inputs as slave.py names them (fmus/sampling.check_step's messages: the first
 * N_SAMPLE_INPUTS) */
const char *const MODEL_INPUT_NAMES[N_INPUTS] = {
    "eps[1]", "eps[2]", "eps[3]", "eps[4]", "q_r_true[1]", "q_r_true[2]", "lambda_true",
    "f_t_true", "t_s"};

const char *const MODEL_OUTPUT_NAMES[N_OUTPUTS] = {
    "q_r", "q_r", "dq_r", "dq_r", "q_f", "q_f", "q_f", "q_f", "dq_f", "dq_f", "dq_f", "dq_f",
    "lambda", "f_t"};

int model_setup(ModelSetup *m, const double p[N_PARAMS], const char *const s[], char *msg,
                size_t len)
{
    (void)s;
    return sensors_setup(p, m, msg, len);
}

void model_release(ModelSetup *m) { (void)m; }

int model_copy(ModelSetup *dst, const ModelSetup *src)
{
    memcpy(dst, src, sizeof *dst);
    return 0;
}

/* slave.py configure: model.initial_state, the grid from t (the coming step's size T) */
void model_configure(const ModelSetup *m, double t, const double u[N_INPUTS], ModelState *x,
                     double y[N_OUTPUTS])
{
    int i;
    (void)u;
    memset(x, 0, sizeof *x);
    x->k = 0;
    x->t0 = x->t_now = t;
    x->h_last = m->p[VR_T];
    for (i = 0; i < N_OUTPUTS; i++) y[i] = 0.0;
}

/* the first sample the step [t, t + h) does not take, from x->k (sampling.h) */
static long long step_end(const ModelSetup *m, const ModelState *x, double t, double h)
{
    return samples_end(x->t0, m->p[VR_T], x->k, t, h);
}

/* slave.py evaluate: the outputs of the sample the coming step (of the last step's size)
 * takes, from the state and the inputs; if it takes none, the last sample's are held */
int model_evaluate(const ModelSetup *m, double t, const double u[N_INPUTS], ModelState *x,
                   double y[N_OUTPUTS], char *msg, size_t len)
{
    ModelState next;
    (void)t;
    if (step_end(m, x, x->t_now, x->h_last) == x->k) return 0;
    return sensors_sample(m, x, u, &next, y, msg, len);
}

/* slave.py _check_stamp (stamped = 1): the first sample of the step [t, t + h) refuses force
 * signals older than its instant (a Jacobi-type host: readme, hosts) */
static int check_stamp(const ModelSetup *m, const ModelState *x, const double u[N_INPUTS],
                       double t, double h, char *msg, size_t len)
{
    const double T = m->p[VR_T];
    double t_k, t_s;
    if (step_end(m, x, t, h) == x->k) return 0;
    t_k = sample_time(x->t0, T, x->k);
    t_s = u[IN_T_S];
    if (t_k - t_s > SAMPLE_TOL * T) {
        char a[40], b[40], d[40];
        fmu_repr(t_k, a, sizeof a);
        fmu_repr(t_s, b, sizeof b);
        fmu_say(d, sizeof d, "%.6g", t_k - t_s);
        fmu_say(msg, len, "StepError: the force signals of the sample at t = %s s describe the "
                "tool at t_s = %s s, %s s earlier: the host steps every FMU on the outputs of "
                "the previous exchange (a Jacobi-type host), so these measurements reach the "
                "controller one more exchange late, a delay the sensed cell's loop does not "
                "tolerate (it diverges); run this system in a Gauss-Seidel host (deburr "
                "simulate), or the standard DeburringSystem.ssp in this host "
                "(fmus/sensors/readme.md, hosts)", a, b, d);
        return MODEL_STEP_REFUSED;
    }
    return 0;
}

/* slave.py step: the stamp's check, then every sample t0 + k T in [t, t + h) with the
 * inputs held, each committing the state and setting the outputs held until the next */
int model_step(const ModelSetup *m, double t, double h, const double u[N_INPUTS],
               ModelState *x, double y[N_OUTPUTS], char *msg, size_t len)
{
    long long k, stop;
    int rc;
    /* a step that cannot be taken at all (t, h not finite, h < 0) is refused before the
     * stamp is looked at (fmus/sampling.check_step's words) */
    if (!(isfinite(t) && isfinite(h) && h >= 0.0))
        return fmu_check_step(t, h, u, MODEL_INPUT_NAMES, N_SAMPLE_INPUTS, msg, len);
    /* a step of more samples than one step may take, or whose samples cannot be counted,
     * is refused before they are counted (sampling.check_span, where slave.py's samples_in
     * refuses it: in the stamp's check first) */
    if (m->p[VR_STAMPED] != 0.0) {
        if (check_span(x->t0, m->p[VR_T], x->k, t, h, msg, len)) return MODEL_STEP_REFUSED;
        if ((rc = check_stamp(m, x, u, t, h, msg, len))) return rc;
    }
    if ((rc = fmu_check_step(t, h, u, MODEL_INPUT_NAMES, N_SAMPLE_INPUTS, msg, len))) return rc;
    if (check_span(x->t0, m->p[VR_T], x->k, t, h, msg, len)) return MODEL_STEP_REFUSED;
    stop = step_end(m, x, t, h);
    for (k = x->k; k < stop; k++) {
        ModelState next;
        if (sensors_sample(m, x, u, &next, y, msg, len)) return 1;
        *x = next;
    }
    x->t_now = t + h;
    if (h > 0.0) x->h_last = h;
    return 0;
}
