/* PlantNative: the parameter record, the integrators and the functions the shared FMI
 * layer calls (fmus/native/role.h).
 *
 * The integrators are fmus/plant/integrators.py's on the scalar right-hand side
 * (dynamics.c): rk4_scalar in its floating-point operation order (so the same doubles),
 * and DOP853 on the fixed grid (runge_kutta_scalar) with its stage sums in plain loops,
 * where Python sums them with numpy's BLAS in another order (readme.md, "Agreement").
 * The step is plant/slave.py's: ceil(h / h_max) equal substeps of exactly h / n_sub.
 * At the end, the hooks of the Model Exchange FMU (PlantNativeME): the state, der(x), the
 * outputs at an instant.
 */
#include "fpcontract.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model.h"
#include "dop853.h"
#include "drives.h"
#include "pymax.h"

/* more substeps in one communication step than this are refused, as the Python plant
 * refuses them (slave.py MAX_SUBSTEPS): such a step would run for minutes */
#define MAX_SUBSTEPS 10000.0

static int initial_state(const ModelSetup *m, ModelState *x);

/* ------------------------------------------------------------------ parameter record */

/* fmus/plant/params.py PlantFmuParams: name, unit, meaning, default, valid range (in
 * declaration order, which is the value-reference order and the order the checks run in) */
const ParamInfo MODEL_PARAMS[N_PARAMS] = {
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
    {"J_h1", "kg.m2",
     "inertia of hub 1, rotating with link 1's root frame",
     0.00025, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"J_h2", "kg.m2",
     "inertia of hub 2, rotating with link 2's root frame",
     0.001, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"m_p", "kg",
     "payload (tool) mass at the tip of link 2",
     0.5, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"J_p", "kg.m2",
     "payload (tool) inertia about the tip of link 2",
     0.0002, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"zeta", "1",
     "modal viscous damping ratio of every flexible mode",
     0.01, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"q_r0_1", "rad",
     "initial angle of joint 1",
     -0.8730586630652782, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"q_r0_2", "rad",
     "initial angle of joint 2 (relative to link 1's tip)",
     1.5584349008718834, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"thick1", "m",
     "thickness of link 1 in the bending plane (for strain)",
     0.01, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"thick2", "m",
     "thickness of link 2 in the bending plane (for strain)",
     0.008, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"J_m1", "kg.m2",
     "reflected rotor inertia of drive 1, n^2 J_rotor, on theta_1",
     0.7356416, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"J_m2", "kg.m2",
     "reflected rotor inertia of drive 2, n^2 J_rotor, on theta_2",
     0.449, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"gravity", "1",
     "1: gravity 9.81 m/s2 along -x2; 0: none",
     0.0, 1, 0, 1, 0, 0.0, 1.0, "0", "1"},
    {"h_max", "s",
     "largest internal integrator substep; a communication step h is split into "
     "ceil(h / h_max) equal substeps",
     0.001, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"integrator", "1",
     "internal integrator: 0 classical RK4 (4 evaluations per substep), 1 Dormand-Prince "
     "8th order on the fixed grid (12)",
     0.0, 1, 0, 1, 0, 0.0, 1.0, "0", "1"},
    {"saturation", "1",
     "1: each joint torque clipped to [-tau_max_i, tau_max_i]; 0: ideal drives",
     0.0, 1, 0, 1, 0, 0.0, 1.0, "0", "1"},
    {"tau_max1", "N.m",
     "torque limit of drive 1 at the joint, n x motor torque",
     43.52, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"tau_max2", "N.m",
     "torque limit of drive 2 at the joint, n x motor torque",
     34.0, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"friction", "1",
     "1: Coulomb and viscous joint friction f_c_i tanh(dq_r_i / dq_reg) + f_v_i dq_r_i "
     "opposes each joint; 0: none",
     0.0, 1, 0, 1, 0, 0.0, 1.0, "0", "1"},
    {"f_c1", "N.m",
     "Coulomb friction of joint 1 (joint side, n x motor side)",
     1.28, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"f_c2", "N.m",
     "Coulomb friction of joint 2 (joint side, n x motor side)",
     1.0, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"f_v1", "N.m.s/rad",
     "viscous friction of joint 1 (joint side, n^2 x motor side)",
     0.16384, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"f_v2", "N.m.s/rad",
     "viscous friction of joint 2 (joint side, n^2 x motor side)",
     0.1, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"dq_reg", "rad/s",
     "regularization rate of the Coulomb friction: sign(dq) -> tanh(dq / dq_reg)",
     0.001, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"x_g_1", "m", "strain gauge 1 on link 1: distance from joint 1",
     0.13, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"x_g_2", "m", "strain gauge 2 on link 1: distance from joint 1",
     0.46, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"x_g_3", "m", "strain gauge 3 on link 2: distance from joint 2",
     0.1, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"x_g_4", "m", "strain gauge 4 on link 2: distance from joint 2",
     0.37, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"force_jacobian", "1",
     "1: F_tip linear in the tool's state over a step, F_tip + dF_dx (x_tip - x_tip0) + "
     "dF_dv (v_tip - v_tip0) about the tool state the force was computed from (inputs "
     "dF_dx, dF_dv, and its time t_s); 0: F_tip held",
     0.0, 1, 0, 1, 0, 0.0, 1.0, "0", "1"},
};

/* the inputs' start values, those of the modelDescription: the cell's start pose
 * (fmus/startpose.py INPUTS["Plant"]) */
const double MODEL_INPUT_START[N_INPUTS] = {
    0.1621249999999998, -0.7583959275098768, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    0.0, 0.0};

const char *const MODEL_INPUT_NAMES[N_INPUTS] = {
    "tau[1]", "tau[2]", "F_tip[1]", "F_tip[2]", "dF_dx[1]", "dF_dx[2]", "dF_dx[3]", "dF_dx[4]",
    "dF_dv[1]", "dF_dv[2]", "dF_dv[3]", "dF_dv[4]", "t_s"};

const char *const MODEL_OUTPUT_NAMES[N_OUTPUTS] = {
    "q_r", "q_r", "dq_r", "dq_r", "q_f", "q_f", "q_f", "q_f", "dq_f", "dq_f", "dq_f", "dq_f",
    "x_tip", "x_tip", "v_tip", "v_tip", "strain", "strain", "tip_deflection",
    "tip_deflection", "energy", "tau_applied", "tau_applied", "eps", "eps", "eps", "eps",
    "t_x",
};

const char *const MODEL_CALCULATED_NAMES[N_CALCULATED] = {
    "mode_freq[1]", "mode_freq[2]", "mode_freq[3]", "mode_freq[4]",
};

/* params.validate: the range checks, the switches gravity, saturation, friction 0 or 1,
 * slender links */
static int validate(const double p[N_PARAMS], char *msg, size_t len)
{
    static const int switches[4] = {VR_GRAVITY, VR_FORCE_JACOBIAN, VR_SATURATION, VR_FRICTION};
    char v[40];
    int i;
    if (fmu_check_params(MODEL_PARAMS, p, N_PARAMS, msg, len)) return 1;
    for (i = 0; i < 4; i++)
        if (p[switches[i]] != 0.0 && p[switches[i]] != 1.0) {
            fmu_repr(p[switches[i]], v, sizeof v);
            fmu_say(msg, len, "parameter %s = %s must be 0 or 1",
                    MODEL_PARAMS[switches[i]].name, v);
            return 1;
        }
    for (i = 0; i < 2; i++) {
        const int thick = i ? VR_THICK2 : VR_THICK1, l = i ? VR_L2 : VR_L1;
        if (p[thick] >= p[l]) {
            fmu_repr(p[thick], v, sizeof v);
            fmu_say(msg, len, "parameter thick%d = %s m must be smaller than l%d (slender "
                    "beam)", i + 1, v, i + 1);
            return 1;
        }
    }
    return 0;
}

/* ------------------------------------------------------------------ integrators */

/* integrators.linear_force: the force at the stage (q, dq), (F0, F1) if lin is NULL */
static void force_at(const PlantConstants *c, const PlantLinearForce *lin, double F0,
                     double F1, const double q[6], const double dq[6], double F[2])
{
    double tip[4], d0, d1, d2, d3;
    const double *A, *B;
    if (lin == NULL) {
        F[0] = F0;
        F[1] = F1;
        return;
    }
    plant_tip(c, q, dq, tip);
    d0 = tip[0] - lin->tip0[0];
    d1 = tip[1] - lin->tip0[1];
    d2 = tip[2] - lin->tip0[2];
    d3 = tip[3] - lin->tip0[3];
    A = lin->dF_dx;
    B = lin->dF_dv;
    F[0] = F0 + (A[0] * d0 + A[1] * d1) + (B[0] * d2 + B[1] * d3);
    F[1] = F1 + (A[2] * d0 + A[3] * d1) + (B[2] * d2 + B[3] * d3);
}

int plant_rk4(const PlantConstants *c, double x[12], const double tau[2], double F0,
              double F1, double hs, long long n_sub, const PlantLinearForce *lin)
{
    return plant_rk4_drives(c, NULL, x, tau, F0, F1, hs, n_sub, lin);
}

int plant_dop853(const PlantConstants *c, double x[12], const double tau[2], double F0,
                 double F1, double hs, long long n_sub, const PlantLinearForce *lin)
{
    return plant_dop853_drives(c, NULL, x, tau, F0, F1, hs, n_sub, lin);
}

int plant_rk4_drives(const PlantConstants *c, const PlantDrives *d, double x[12],
                     const double tau[2], double F0, double F1, double hs, long long n_sub,
                     const PlantLinearForce *lin)
{
    /* integrators.RK4_WEIGHTS: [1, 2, 2, 1] / 6 as numpy divides them */
    const double b0 = 1.0 / 6.0, b1 = 2.0 / 6.0, b2 = 2.0 / 6.0, b3 = 1.0 / 6.0;
    const double hh = 0.5 * hs;
    double q[6], v[6], y[6], w[6], k1[6], k2[6], k3[6], k4[6], u[6], s[6], pp[6], F[2];
    long long n;
    int i, rc;
    memcpy(q, x, sizeof q);
    memcpy(v, x + 6, sizeof v);
    for (n = 0; n < n_sub; n++) {
        force_at(c, lin, F0, F1, q, v, F);
        if ((rc = plant_drive_dynamics(c, d, q, v, F[0], F[1], tau, k1))) return rc;
        /* stage 2 at x + hs/2 k1 */
        for (i = 0; i < 6; i++) {
            y[i] = q[i] + hh * v[i];
            w[i] = v[i] + hh * k1[i];
        }
        force_at(c, lin, F0, F1, y, w, F);
        if ((rc = plant_drive_dynamics(c, d, y, w, F[0], F[1], tau, k2))) return rc;
        memcpy(u, w, sizeof u);
        /* stage 3 at x + hs/2 k2 */
        for (i = 0; i < 6; i++) {
            y[i] = q[i] + hh * u[i];
            w[i] = v[i] + hh * k2[i];
        }
        force_at(c, lin, F0, F1, y, w, F);
        if ((rc = plant_drive_dynamics(c, d, y, w, F[0], F[1], tau, k3))) return rc;
        memcpy(s, w, sizeof s);
        /* stage 4 at x + hs k3 */
        for (i = 0; i < 6; i++) {
            y[i] = q[i] + hs * s[i];
            w[i] = v[i] + hs * k3[i];
        }
        force_at(c, lin, F0, F1, y, w, F);
        if ((rc = plant_drive_dynamics(c, d, y, w, F[0], F[1], tau, k4))) return rc;
        memcpy(pp, w, sizeof pp);
        /* x + hs (b0 k1 + b1 k2 + b2 k3 + b3 k4) */
        for (i = 0; i < 6; i++) {
            q[i] += hs * (b0 * v[i] + b1 * u[i] + b2 * s[i] + b3 * pp[i]);
            v[i] += hs * (b0 * k1[i] + b1 * k2[i] + b2 * k3[i] + b3 * k4[i]);
        }
    }
    memcpy(x, q, sizeof q);
    memcpy(x + 6, v, sizeof v);
    return 0;
}

int plant_dop853_drives(const PlantConstants *c, const PlantDrives *d, double x[12],
                        const double tau[2], double F0, double F1, double hs, long long n_sub,
                        const PlantLinearForce *lin)
{
    double k[DOP853_STAGES][12], y[12], F[2];
    long long n;
    int i, j, m, rc;
    for (n = 0; n < n_sub; n++) {
        for (i = 0; i < DOP853_STAGES; i++) {
            for (m = 0; m < 12; m++) {
                double acc = 0.0;
                for (j = 0; j < i; j++) acc += DOP853_A[i][j] * k[j][m];
                y[m] = i ? x[m] + hs * acc : x[m];
            }
            memcpy(k[i], y + 6, 6 * sizeof(double));
            force_at(c, lin, F0, F1, y, y + 6, F);
            if ((rc = plant_drive_dynamics(c, d, y, y + 6, F[0], F[1], tau, k[i] + 6))) return rc;
        }
        for (m = 0; m < 12; m++) {
            double acc = 0.0;
            for (i = 0; i < DOP853_STAGES; i++) acc += DOP853_B[i] * k[i][m];
            x[m] = x[m] + hs * acc;
        }
    }
    return 0;
}

/* ------------------------------------------------------------------ outputs */

/* the outputs of the state up to energy (tau_applied: drive_outputs below) */
int plant_outputs(const PlantConstants *c, const double x[12], double y[N_OUTPUTS])
{
    const double rigid[6] = {x[0], x[1], 0.0, 0.0, 0.0, 0.0};
    double tip[4], tip_rigid[4];
    memcpy(y + OUT_Q_R, x, 2 * sizeof(double));
    memcpy(y + OUT_Q_F, x + 2, 4 * sizeof(double));
    memcpy(y + OUT_DQ_R, x + 6, 2 * sizeof(double));
    memcpy(y + OUT_DQ_F, x + 8, 4 * sizeof(double));
    plant_tip(c, x, x + 6, tip);
    memcpy(y + OUT_X_TIP, tip, 4 * sizeof(double));
    plant_root_strain(c, x, y + OUT_STRAIN);
    plant_tip(c, rigid, NULL, tip_rigid);
    y[OUT_TIP_DEFLECTION] = tip[0] - tip_rigid[0];
    y[OUT_TIP_DEFLECTION + 1] = tip[1] - tip_rigid[1];
    return plant_energy(c, x, x + 6, &y[OUT_ENERGY]);
}

/* slave.Plant._publish_drives: tau_applied, the torque held over the last step saturated,
 * less the friction at the joint rates (model.applied_torque) */
static void drive_outputs(const PlantDrives *d, const ModelState *x, double y[N_OUTPUTS])
{
    double sat[2], f[2];
    plant_saturate(d, x->tau_held, sat);
    plant_friction(d, x->x[6], x->x[7], f);
    y[OUT_TAU_APPLIED] = sat[0] - f[0];
    y[OUT_TAU_APPLIED + 1] = sat[1] - f[1];
}

/* plant_outputs, the strain gauges' eps and the state's time t_x: every output of the
 * setup m at state x */
static int outputs(const ModelSetup *m, const ModelState *x, double y[N_OUTPUTS])
{
    y[OUT_T_X] = x->t_x;
    plant_gauge_strain(&m->gauges, x->x, y + OUT_EPS);
    return plant_outputs(&m->c, x->x, y);
}

/* ------------------------------------------------------------------ the role (role.h) */

int model_setup(ModelSetup *m, const double p[N_PARAMS], const char *const s[], char *msg,
                size_t len)
{
    (void)s;
    ModelState x0;
    if (validate(p, msg, len)) return 1;
    if (plant_build(p, m, msg, len)) return 1;
    if (initial_state(m, &x0)) {        /* model.initial_state's ValueError */
        char a[40], b[40];
        fmu_repr(p[VR_Q_R0_1], a, sizeof a);
        fmu_repr(p[VR_Q_R0_2], b, sizeof b);
        fmu_say(msg, len, "the arm has no static sag under gravity at q_r = "
                "[%s, %s] rad (the fixed point K q_f = -G_f(q_r, q_f) does not converge: "
                "the links buckle under their weight)", a, b);
        return 1;
    }
    plant_drives_of(p, &m->d);
    if (plant_validate_gauges(p, msg, len)) return 1;
    return 0;
}

void model_release(ModelSetup *m) { (void)m; }

int model_copy(ModelSetup *dst, const ModelSetup *src)
{
    *dst = *src;
    return 0;
}

void model_calculated(const ModelSetup *m, double c[N_CALCULATED])
{
    memcpy(c, m->mode_freq, sizeof m->mode_freq);
}

/* statics.static_sag_scalar: q_f with K q_f + G_f(q_r, q_f) = 0 by the fixed point
 * q_f <- -K^-1 G_f(q_r, q_f), each link's 2 x 2 stiffness block, G the bias at rest.
 * 0: converged (q[2..5]); 1: not converged (statics.SAG_ITERATIONS, SAG_RTOL). */
static int static_sag(const PlantConstants *c, double q[6])
{
    const double dk1 = c->k22 * c->k33 - c->k23 * c->k32;
    const double dk2 = c->k44 * c->k55 - c->k45 * c->k54;
    double rest[6] = {0.0}, M[21], h[6], n0, n1, n2, n3, step;
    int it;
    q[2] = q[3] = q[4] = q[5] = 0.0;
    if (c->arm.g == 0.0) return 0;
    for (it = 0; it < 40; it++) {
        if (twolink_mass_and_bias(&c->arm, q, rest, 0.0, 0.0, M, h)) return 1;
        n0 = -(c->k33 * h[2] - c->k23 * h[3]) / dk1;
        n1 = -(c->k22 * h[3] - c->k32 * h[2]) / dk1;
        n2 = -(c->k55 * h[4] - c->k45 * h[5]) / dk2;
        n3 = -(c->k44 * h[5] - c->k54 * h[4]) / dk2;
        step = py_max4(fabs(n0 - q[2]), fabs(n1 - q[3]), fabs(n2 - q[4]), fabs(n3 - q[5]));
        q[2] = n0; q[3] = n1; q[4] = n2; q[5] = n3;
        if (step <= 1e-13 * py_max4(fabs(n0), fabs(n1), fabs(n2), fabs(n3))) return 0;
    }
    return 1;
}

/* model.initial_state: at rest in static equilibrium at the initial joint angles (the
 * links' static sag under gravity, undeflected without) */
static int initial_state(const ModelSetup *m, ModelState *x)
{
    memset(x, 0, sizeof *x);
    x->x[0] = m->p[VR_Q_R0_1];
    x->x[1] = m->p[VR_Q_R0_2];
    return static_sag(&m->c, x->x);
}

void model_configure(const ModelSetup *m, double t, const double u[N_INPUTS], ModelState *x,
                     double y[N_OUTPUTS])
{
    (void)u;
    initial_state(m, x);
    x->t_x = t;                         /* the start time (slave.setup_experiment) */
    if (outputs(m, x, y))
        for (int i = 0; i < N_OUTPUTS; i++) y[i] = NAN;
    else
        drive_outputs(&m->d, x, y);
}

int model_evaluate(const ModelSetup *m, double t, const double u[N_INPUTS], ModelState *x,
                   double y[N_OUTPUTS], char *msg, size_t len)
{
    (void)t;
    (void)u;
    if (outputs(m, x, y)) {
        fmu_say(msg, len, "ValueError: math domain error");
        return 1;
    }
    drive_outputs(&m->d, x, y);
    return 0;
}

/* slave.Plant._diverged, for a mass matrix positive definite at the step's start (where it
 * is not, the step fails at its first stage instead): the message of a step whose
 * integration failed, naming what happened and the largest rate at the step's start x0 */
static void diverged(const ModelSetup *m, double t, const double x0[12], const char *what,
                     char *msg, size_t len)
{
    char from[40];
    double rates = fabs(x0[6]);
    int i;
    for (i = 7; i < 12; i++)
        if (fabs(x0[i]) > rates)
            rates = fabs(x0[i]);
    fmu_repr(t, from, sizeof from);
    fmu_say(msg, len, "ModelError: the integration diverged in the step from t = %s s (%s; "
            "the largest joint or modal rate at its start %.3g): the closed loop is unstable "
            "(e.g. the controller's gains) or Plant.h_max = %g s is too long for the arm's "
            "fastest mode", from, what, rates, m->p[VR_H_MAX]);
}

/* slave.Plant._state_at: the state the force inputs were computed from, by their stamp
 * t_s: the current one (a host passing the outputs of this communication point, e.g.
 * Gauss-Seidel) or the one before the last step (the previous point's, Jacobi); NULL with
 * the message if t_s is neither (the stamp unconnected, or older than one step) */
static const double *state_at(const ModelState *x, double t_s, char *msg, size_t len)
{
    char now[40], before[40], ts[40];
    if (t_s == x->t_x) return x->x;
    if (x->has_prev != 0.0 && t_s == x->t_prev) return x->x_prev;
    fmu_repr(x->t_x, now, sizeof now);
    fmu_repr(x->t_prev, before, sizeof before);
    fmu_repr(t_s, ts, sizeof ts);
    fmu_say(msg, len, "ModelError: with force_jacobian = 1 the force inputs must describe the "
            "tool state at the current or the previous communication point (%s s%s%s%s), but "
            "their stamp t_s is %s s: connect the process's t_s to the plant's t_s", now,
            x->has_prev != 0.0 ? " and " : "", x->has_prev != 0.0 ? before : "",
            x->has_prev != 0.0 ? " s" : "", ts);
    return NULL;
}

/* slave.Plant.step: ceil(h / h_max) substeps (at least one) of the chosen scheme, the
 * inputs held; a state that is not finite, or a link deflection longer than the link, is
 * an error and the state before the step is kept */
int model_step(const ModelSetup *m, double t, double h, const double u[N_INPUTS],
               ModelState *x, double y[N_OUTPUTS], char *msg, size_t len)
{
    char when[40];
    double n = ceil(h / m->p[VR_H_MAX] - 1e-9), xs[12], tau[2];
    PlantLinearForce lin;
    long long n_sub = n > 1.0 ? (long long)n : 1;
    int i, rc;
    if (n > MAX_SUBSTEPS) {
        char hv[40], hm[40];
        fmu_repr(h, hv, sizeof hv);
        fmu_repr(m->p[VR_H_MAX], hm, sizeof hm);
        fmu_say(msg, len, "ValueError: communication step h = %s s would take more than 10000 "
                "substeps of h_max = %s s: take shorter steps (or a larger h_max)", hv, hm);
        return 1;
    }
    memcpy(xs, x->x, sizeof xs);
    plant_saturate(&m->d, u + IN_TAU1, tau);      /* the clip: once, the input is held */
    if (m->p[VR_FORCE_JACOBIAN] != 0.0) {
        /* model.linear_force_of: about the tool state of the force's stamp */
        const double *x_s = state_at(x, u[IN_T_S], msg, len);
        if (x_s == NULL) return 1;
        memcpy(lin.dF_dx, u + IN_DF_DX, sizeof lin.dF_dx);
        memcpy(lin.dF_dv, u + IN_DF_DV, sizeof lin.dF_dv);
        plant_tip(&m->c, x_s, x_s + 6, lin.tip0);
    }
    if (m->p[VR_INTEGRATOR] != 0.0)
        rc = plant_dop853_drives(&m->c, &m->d, xs, tau, u[IN_F_TIP1], u[IN_F_TIP2], h / n_sub,
                                 n_sub, m->p[VR_FORCE_JACOBIAN] != 0.0 ? &lin : NULL);
    else
        rc = plant_rk4_drives(&m->c, &m->d, xs, tau, u[IN_F_TIP1], u[IN_F_TIP2], h / n_sub,
                              n_sub, m->p[VR_FORCE_JACOBIAN] != 0.0 ? &lin : NULL);
    if (rc == TWOLINK_INFINITE_ANGLE) {
        fmu_say(msg, len, "ValueError: math domain error");
        return 1;
    }
    if (rc == TWOLINK_NOT_POSITIVE_DEFINITE) {
        fmu_say(msg, len, "the mass matrix is not numerically positive definite (a pivot of "
                "its Cholesky factor <= 0): outside what PlantNative computes (the Python "
                "plant solves by LU there)");
        return 1;
    }
    for (i = 0; i < 12; i++)
        if (!isfinite(xs[i])) {
            char what[80];
            fmu_repr(t + h, when, sizeof when);
            snprintf(what, sizeof what, "the state is not finite at t = %s s", when);
            diverged(m, t, x->x, what, msg, len);
            return 1;
        }
    {   /* slave.Plant._beyond_reach: a link deflection phi_i(l_i) q_f,i longer than the link */
        const double w[2] = {m->c.arm.p1 * xs[2] + m->c.arm.p2 * xs[3],
                             m->c.arm.P1 * xs[4] + m->c.arm.P2 * xs[5]};
        const double l[2] = {m->c.arm.l1, m->c.arm.l2};
        for (i = 0; i < 2; i++)
            if (fabs(w[i]) > l[i]) {
                char what[160];
                fmu_repr(t + h, when, sizeof when);
                snprintf(what, sizeof what, "the deflection of link %d (%.3g m) exceeds its "
                         "length (%.3g m) at t = %s s", i + 1, w[i], l[i], when);
                diverged(m, t, x->x, what, msg, len);
                return 1;
            }
    }
    memcpy(x->x_prev, x->x, sizeof x->x_prev);
    x->t_prev = x->t_x;
    x->has_prev = 1.0;
    memcpy(x->x, xs, sizeof xs);
    x->t_x = t + h;
    x->tau_held[0] = u[IN_TAU1];
    x->tau_held[1] = u[IN_TAU2];
    if (outputs(m, x, y)) {
        fmu_say(msg, len, "ValueError: math domain error");
        return 1;
    }
    drive_outputs(&m->d, x, y);
    return 0;
}

/* ------------------------------------------------------------------ Model Exchange (role.h) */

/* The plant as a continuous-time model: the state x = [q; q'], der(x) = [q'; q''] with q''
 * from the drives' dynamics (the torque saturated, the joint friction at the rates q'): the
 * right-hand side the integrators above evaluate at every stage with the force held, so a
 * host's RK4 on it with this plant's substeps gives the same doubles. The force Jacobian
 * (force_jacobian) is a co-simulation device (a force held over a step, corrected for the
 * tool's motion): here F_tip is the input at each instant. */

void model_get_states(const ModelState *s, double x[N_STATES])
{
    memcpy(x, s->x, sizeof s->x);
}

void model_set_states(ModelState *s, const double x[N_STATES])
{
    memcpy(s->x, x, sizeof s->x);
}

int model_derivatives(const ModelSetup *m, double t, const double u[N_INPUTS],
                      const ModelState *s, double dx[N_STATES], char *msg, size_t len)
{
    double tau[2];
    int rc;
    (void)t;
    plant_saturate(&m->d, u + IN_TAU1, tau);
    memcpy(dx, s->x + 6, 6 * sizeof(double));
    rc = plant_drive_dynamics(&m->c, &m->d, s->x, s->x + 6, u[IN_F_TIP1], u[IN_F_TIP2], tau,
                              dx + 6);
    if (rc == TWOLINK_INFINITE_ANGLE) {
        fmu_say(msg, len, "ValueError: math domain error");
        return 1;
    }
    if (rc == TWOLINK_NOT_POSITIVE_DEFINITE) {
        fmu_say(msg, len, "the mass matrix is not numerically positive definite (a pivot of "
                "its Cholesky factor <= 0)");
        return 1;
    }
    return 0;
}

/* the state describes the time t, and the torque is the input at t (the co-simulation
 * plant's t_x and tau_held), then the outputs as model_evaluate gives them */
int model_continuous_outputs(const ModelSetup *m, double t, const double u[N_INPUTS],
                             ModelState *s, double y[N_OUTPUTS], char *msg, size_t len)
{
    s->t_x = t;
    s->tau_held[0] = u[IN_TAU1];
    s->tau_held[1] = u[IN_TAU2];
    return model_evaluate(m, t, u, s, y, msg, len);
}
