/* ControllerNative: the functions the shared FMI layer calls (fmus/native/role.h), as
 * fmus/controller/slave.py implements the Python Controller FMU: the design once the
 * parameters are known (design.c), the samples of the law (law.c) at t0 + k T for any
 * communication step (fmus/sampling.py: a sample uses the inputs of the step its instant
 * falls in), the torque of sample k a direct function of its inputs, held until the next. */
#include "fpcontract.h"

#include <math.h>
#include <string.h>

#include "model.h"
#include "sampling.h"

/* fmus/controller/params.py ControllerParams: name, unit, meaning, default, valid range (in
 * declaration order, which is the value-reference order and the order the checks run in) */
const ParamInfo MODEL_PARAMS[N_PARAMS] = {
    {"T", "s",
     "sample period of the control law",
     1.0 / 300.0, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"K_r", "1/s",
     "K_r of eq. 26: s = de_t + K_r e_t",
     5.0, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"K_p", "N.s/m",
     "K_p of eq. 28: tangential feedback -K_p s",
     30.0, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"Gamma1_inv", "m2.s3",
     "Gamma_1^-1 of eq. 36 (scalar times identity); 0 freezes theta_hat1",
     10.0, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"Gamma2_inv", "kg.m2.s2",
     "Gamma_2^-1 of eq. 29 (scalar times identity); 0 freezes theta_hat2",
     300.0, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"sigma1", "1/(m2.s4)",
     "sigma of Remark 2 in the force adaptation eq. 36",
     0.0005, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"sigma2", "1/(kg.m2.s3)",
     "sigma of Remark 2 in the motion adaptation eq. 29",
     2e-05, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"lambda_d", "N",
     "desired contact normal force lambda_d of eq. 33",
     2.0, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"K_dn", "N.s/m",
     "added normal damping f_mn -= K_dn dr_n (deviation for the compliant contact; 0 = the paper's eq. 33)",
     0.0, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"v_reg", "m/s",
     "regularization speed of the cutting-force direction sgn(dr_td) -> clip(dr_td / v_reg, -1, 1)",
     0.001, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"fast_enabled", "1",
     "1: fast-subsystem law eq. 39 on; 0: tau_f = 0",
     1.0, 1, 0, 1, 0, 0.0, 1.0, "0", "1"},
    {"adaptive_enabled", "1",
     "1: adaptation eq. 29/36 on; 0: Gamma^-1 = 0 (theta_hat frozen at the nominal value)",
     1.0, 1, 0, 1, 0, 0.0, 1.0, "0", "1"},
    {"deflected_kinematics", "1",
     "1: r, dr and J_rq_r of the slow law from the measured deflections (eq. 8 with J_rq_f); 0: rigid kinematics q_f = 0 (the eps -> 0 slow variables)",
     1.0, 1, 0, 1, 0, 0.0, 1.0, "0", "1"},
    {"compute_delay", "1",
     "1: the torque computed from the samples at kT is applied from (k+1)T (a controller computing between samples); 0: from kT",
     0.0, 1, 0, 1, 0, 0.0, 1.0, "0", "1"},
    {"fast_E_max", "N.m",
     "LQR (eq. 39): vibration energy weighted as 1 (Bryson scale of eta)",
     0.0001, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"fast_tau_max", "N.m",
     "LQR (eq. 39): fast torque tau_f weighted as 1",
     0.5, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"fast_dtau_max", "N.m/s",
     "LQR (eq. 39): torque rate d tau_f/dt weighted as 1",
     50.0, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"fast_beta", "1/s",
     "LQR prescribed degree of stability: all poles of eq. 40 left of -fast_beta",
     1.0, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"ws_r_t_lo", "m",
     "workspace of the fast design (edge points r_n = 0): lowest r_t",
     -0.1, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"ws_r_t_hi", "m",
     "workspace of the fast design (edge points r_n = 0): highest r_t",
     0.1, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"elbow", "1",
     "inverse-kinematics branch for the design points: 1 = q2 > 0, -1 = q2 < 0",
     1.0, 1, 0, 1, 0, -1.0, 1.0, "-1", "1"},
    {"edge_kind", "1",
     "edge shape: 0 straight edge x1 = L, 1 circular arc, 2 contour (the table edge)",
     0.0, 1, 0, 1, 0, 0.0, 2.0, "0", "2"},
    {"L", "m",
     "straight edge position x1 = L",
     0.85, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"c1", "m",
     "arc centre, world x1",
     1.05, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"c2", "m",
     "arc centre, world x2",
     0.0, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"R", "m",
     "arc radius",
     0.2, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"nom_l1", "m",
     "nominal model: length of link 1",
     0.6, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"nom_l2", "m",
     "nominal model: length of link 2",
     0.6, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"nom_rho1", "kg/m",
     "nominal model: linear mass density of link 1",
     1.35, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"nom_rho2", "kg/m",
     "nominal model: linear mass density of link 2",
     0.864, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"nom_EI1", "N.m2",
     "nominal model: flexural rigidity of link 1",
     287.08333333333337, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"nom_EI2", "N.m2",
     "nominal model: flexural rigidity of link 2",
     117.58933333333334, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"nom_m_h2", "kg",
     "nominal model: mass of hub 2 (elbow drive), at the tip of link 1",
     1.3, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"nom_J_h1", "kg.m2",
     "nominal model: inertia of hub 1, rotating with link 1's root frame",
     0.00025, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"nom_J_h2", "kg.m2",
     "nominal model: inertia of hub 2, rotating with link 2's root frame",
     0.001, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"nom_m_p", "kg",
     "nominal model: payload (tool) mass at the tip of link 2",
     0.5, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"nom_J_p", "kg.m2",
     "nominal model: payload (tool) inertia about the tip of link 2",
     0.0002, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"nom_zeta", "1",
     "nominal model: modal viscous damping ratio of every flexible mode",
     0.01, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"nom_J_m1", "kg.m2",
     "nominal model: reflected rotor inertia of drive 1, n^2 J_rotor, on theta_1",
     0.7356416, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"nom_J_m2", "kg.m2",
     "nominal model: reflected rotor inertia of drive 2, n^2 J_rotor, on theta_2",
     0.449, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"nom_gravity", "1",
     "nominal model: 1: gravity 9.81 m/s2 along -x2; 0: none",
     0.0, 1, 0, 1, 0, 0.0, 1.0, "0", "1"},
};

const char *const MODEL_CALCULATED_NAMES[N_CALCULATED] = {
    "lyapunov_margin", "model_variation", "margin_ratio", "max_real_eig", "max_spectral_radius"};

/* the inputs' start values, those of the modelDescription: the cell's start pose
 * (fmus/startpose.py INPUTS["Controller"]) */
const double MODEL_INPUT_START[N_INPUTS] = {
    -0.8730586630652782, 1.5584349008718834, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    0.0, 0.0, 0.0, -0.07998333333333335, 0.0, 0.0,
    0.8499999999999999, -0.08000000000000002, 0.0, 0.0};

const char *const MODEL_OUTPUT_NAMES[N_OUTPUTS] = {
    "tau", "tau", "tau_bar", "tau_bar", "tau_f", "tau_f",
    "theta_hat1", "theta_hat1", "theta_hat1", "theta_hat1", "theta_hat1", "theta_hat1",
    "theta_hat2", "theta_hat2", "theta_hat2", "theta_hat2", "theta_hat2", "theta_hat2",
    "s", "e_t", "e_f", "f_mn", "f_mt", "r_n", "r_t", "dr_n", "dr_t", "eta_norm"};

const char *const MODEL_STRING_NAMES[N_STRINGS] = {"edge"};

int model_setup(ModelSetup *m, const double p[N_PARAMS], const char *const s[], char *msg,
                size_t len)
{
    memcpy(m->p, p, sizeof m->p);
    if (ctl_design(p, s[0], &m->d, msg, len)) {
        ctl_design_free(&m->d);
        return 1;
    }
    return 0;
}

void model_release(ModelSetup *m)
{
    ctl_design_free(&m->d);
}

int model_copy(ModelSetup *dst, const ModelSetup *src)
{
    memcpy(dst, src, sizeof *dst);
    return contour_copy(&dst->d.law.edge.contour, &src->d.law.edge.contour);
}

void model_calculated(const ModelSetup *m, double c[N_CALCULATED])
{
    memcpy(c, m->d.calc, sizeof m->d.calc);
}

void model_set_init(ModelState *x, int in_init) { x->in_init = in_init; }

/* law.initial_state: k = 0, theta_hat = the nominal theta, tau_f = 0; the grid from t */
void model_configure(const ModelSetup *m, double t, const double u[N_INPUTS], ModelState *x,
                     double y[N_OUTPUTS])
{
    int i;
    (void)u;
    memset(x, 0, sizeof *x);                    /* padding too: the state is serialized */
    for (i = 0; i < CTL_N_THETA; i++) x->x[1 + i] = x->x[1 + CTL_N_THETA + i] = m->d.theta0[i];
    x->t0 = x->t_now = t;
    x->k_next = 0;
    x->h_last = m->p[VR_T];
    x->in_init = 1;
    for (i = 0; i < N_OUTPUTS; i++) y[i] = 0.0;
}

/* the first sample the step [t, t + h) does not take, from k_next (sampling.h) */
static long long step_end(const ModelSetup *m, const ModelState *x, double t, double h)
{
    return samples_end(x->t0, m->p[VR_T], x->k_next, t, h);
}

/* fmus/sampling.check_step: MODEL_STEP_REFUSED with the message if [t, t + h) cannot be
 * taken (t or h not finite, h < 0, an input not finite); the inputs as slave.py names them */
const char *const MODEL_INPUT_NAMES[N_INPUTS] = {
    "q_r[1]", "q_r[2]", "dq_r[1]", "dq_r[2]", "q_f[1]", "q_f[2]", "q_f[3]", "q_f[4]",
    "dq_f[1]", "dq_f[2]", "dq_f[3]", "dq_f[4]", "lambda", "f_t", "r_td", "dr_td", "ddr_td",
    "x_tip[1]", "x_tip[2]", "v_tip[1]", "v_tip[2]"};

static int check_step(double t, double h, const double u[N_INPUTS], char *msg, size_t len)
{
    return fmu_check_step(t, h, u, MODEL_INPUT_NAMES, N_INPUTS, msg, len);
}

/* the message of slave.py _singular */
static void singular(const double u[N_INPUTS], char *msg, size_t len)
{
    char a[40], b[40];
    fmu_repr(u[0], a, sizeof a);
    fmu_repr(u[1], b, sizeof b);
    fmu_say(msg, len, "ModelError: the arm is at a singular configuration (q_r = "
            "[%s, %s] rad): J_rq_r is not invertible", a, b);
}

/* the message of law.no_sag_message */
static void no_sag(const double u[N_INPUTS], char *msg, size_t len)
{
    char a[40], b[40];
    fmu_repr(u[0], a, sizeof a);
    fmu_repr(u[1], b, sizeof b);
    fmu_say(msg, len, "NoStaticSag: the nominal arm has no static sag under gravity at q_r = "
            "[%s, %s] rad (the fixed point K q_f = -G_f(q_r, q_f) does not converge: the "
            "links buckle under their weight)", a, b);
}

/* slave.py evaluate: the torque of the sample the coming step (of the last step's size)
 * takes, from the state and the inputs; if it takes none, the last sample's is held */
int model_evaluate(const ModelSetup *m, double t, const double u[N_INPUTS], ModelState *x,
                   double y[N_OUTPUTS], char *msg, size_t len)
{
    double xn[CTL_N_STATE], yn[N_OUTPUTS];
    LawResult rc;
    (void)t;
    if (step_end(m, x, x->t_now, x->h_last) == x->k_next) return 0;
    rc = ctl_law(&m->d.law, x->x, u, xn, yn);
    if (rc == LAW_MATH_DOMAIN) {
        fmu_say(msg, len, "ValueError: math domain error");
        return 1;
    }
    if (rc == LAW_NO_STATIC_SAG) {
        no_sag(u, msg, len);
        return 1;
    }
    if (rc == LAW_SINGULAR) {
        int i;
        if (!x->in_init) {
            singular(u, msg, len);
            return 1;
        }
        /* initialization before the inputs are connected: zero torque until they are set */
        for (i = 0; i < N_OUTPUTS; i++) y[i] = 0.0;
        return 0;
    }
    memcpy(y, yn, sizeof yn);
    return 0;
}

/* slave.py step: every sample t0 + k T in [t, t + h) with the inputs held, each committing
 * the state to the next and setting the torque held until the next sample */
int model_step(const ModelSetup *m, double t, double h, const double u[N_INPUTS],
               ModelState *x, double y[N_OUTPUTS], char *msg, size_t len)
{
    double xn[CTL_N_STATE], yn[N_OUTPUTS];
    long long k, stop;
    LawResult rc;
    x->in_init = 0;
    if (check_step(t, h, u, msg, len)) return MODEL_STEP_REFUSED;
    if (check_span(x->t0, m->p[VR_T], x->k_next, t, h, msg, len)) return MODEL_STEP_REFUSED;
    stop = step_end(m, x, t, h);
    for (k = x->k_next; k < stop; k++) {
        rc = ctl_law(&m->d.law, x->x, u, xn, yn);
        if (rc == LAW_MATH_DOMAIN) {
            fmu_say(msg, len, "ValueError: math domain error");
            return 1;
        }
        if (rc == LAW_SINGULAR) {
            singular(u, msg, len);
            return 1;
        }
        if (rc == LAW_NO_STATIC_SAG) {
            no_sag(u, msg, len);
            return 1;
        }
        memcpy(x->x, xn, sizeof xn);
        memcpy(y, yn, sizeof yn);
    }
    x->k_next = stop;
    x->t_now = t + h;
    if (h > 0.0) x->h_last = h;
    return 0;
}
