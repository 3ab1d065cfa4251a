/* TrajectoryNative: the sampled trajectory law, the math only (no FMI here).
 *
 * Each function is the C form of the Python function of the same name in
 * fmus/trajectory/model.py, written in the same floating-point operation order so that
 * both give the same doubles (readme.md). Times are computed as k T from the integer
 * sample counter k, never accumulated. Compile without floating-point contraction
 * (-ffp-contract=off): a fused multiply-add rounds once where Python rounds twice. The
 * functions the shared FMI layer calls (fmus/native/role.h) are at the end.
 */
#include "fpcontract.h"

#include <math.h>
#include <string.h>

#include "model.h"
#include "sampling.h"

/* math.pi (M_PI is not C99) */
#define PI 3.141592653589793

/* ------------------------------------------------------------------ parameter record */

/* model.py TrajectoryParams: name, unit, meaning, default, valid range (in declaration
 * order, which is the value-reference order and the order the checks run in). */
const ParamInfo MODEL_PARAMS[N_PARAMS] = {
    {"f_td", "N", "desired tangential cutting force",
     0.5, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"b3", "N", "threshold force b3 of eq. 3 (known to the trajectory law)",
     0.1, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"v0", "m/s", "default feed rate of eq. 4 (when f_t - b3 <= v_e)",
     0.005, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"v_e", "N", "offset v_e > 0 of eq. 4: the force-adaptive branch needs f_t - b3 > v_e",
     0.02, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"T", "s", "sample period",
     1.0 / 300.0, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"pe_amp", "m", "amplitude alpha of the persistently exciting term (Remark 1); 0 = off",
     0.0, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"pe_freq", "Hz", "frequency of the persistently exciting term",
     2.0, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"r_t0", "m", "r_td reported before the first sample (initialization)",
     -0.08, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"modify", "1", "1 = on-line modification (eq. 4); 0 = constant feed v0 (ablation)",
     1.0, 1, 0, 1, 0, 0.0, 1.0, "0", "1"},
    {"input_age", "s", "age of the inputs r_t, dr_t, f_t at a sample (<= T): eq. 4 anchors "
     "on r_t + input_age dr_td; 0 where the host passes the process outputs of the sample "
     "instant (Gauss-Seidel), the process's communication step in a Jacobi-type host "
     "(e.g. libcosim)",
     0.0, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"stamped", "1", "1: the inputs' age at a sample is the sample instant less their stamp "
     "t_s (any host's coupling order); 0: input_age",
     0.0, 1, 0, 1, 0, 0.0, 1.0, "0", "1"},
    {"v_max", "m/s", "largest feed the hold commands, abs(dr_td) <= v_max (the end of eq. 5's "
     "interval moved back to it)",
     0.1, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"e_max", "m", "largest lead or lag of the tool on its reference that eq. 4 anchors on, "
     "abs(r_t - r_td) <= e_max at a sample",
     5e-4, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"r_t_end", "m", "r_t where the cut ends: the hold brings the tool to rest there and "
     "holds it (readme: the end of the cut)",
     0.1, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"a_stop", "m/s2", "deceleration of the feed before r_t_end",
     0.05, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"tau_stop", "s", "time constant of the last approach to r_t_end: the feed there about "
     "the distance left / tau_stop",
     0.1, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
};

/* ------------------------------------------------------------------ validation (params.validate) */

int trajectory_validate(const double p[N_PARAMS], char *msg, size_t len)
{
    char v[40], w[40];
    if (fmu_check_params(MODEL_PARAMS, p, N_PARAMS, msg, len)) return 1;
    if (p[VR_MODIFY] != floor(p[VR_MODIFY])) {
        fmu_repr(p[VR_MODIFY], v, sizeof v);
        fmu_say(msg, len, "parameter modify = %s must be 0 or 1", v);
        return 1;
    }
    if (p[VR_STAMPED] != floor(p[VR_STAMPED])) {
        fmu_repr(p[VR_STAMPED], v, sizeof v);
        fmu_say(msg, len, "parameter stamped = %s must be 0 or 1", v);
        return 1;
    }
    if (p[VR_STAMPED] != 0.0 && p[VR_INPUT_AGE] != 0.0) {
        fmu_repr(p[VR_INPUT_AGE], v, sizeof v);
        fmu_say(msg, len, "parameter input_age = %s s must be 0 with stamped = 1 (the stamp "
                "gives the inputs' age)", v);
        return 1;
    }
    if (!(p[VR_INPUT_AGE] <= p[VR_T])) {
        fmu_repr(p[VR_INPUT_AGE], v, sizeof v);
        fmu_repr(p[VR_T], w, sizeof w);
        fmu_say(msg, len, "parameter input_age = %s s must be <= T = %s s (the hold reaches "
                "back one period)", v, w);
        return 1;
    }
    if (!(p[VR_F_TD] > p[VR_B3])) {
        fmu_repr(p[VR_F_TD], v, sizeof v);
        fmu_repr(p[VR_B3], w, sizeof w);
        fmu_say(msg, len, "parameter f_td = %s N must be > b3 = %s N (eq. 4 would command no "
                "or a backward feed)", v, w);
        return 1;
    }
    return 0;
}

/* ------------------------------------------------------------------ the law */

void trajectory_initial_state(ModelState *x)
{
    memset(x, 0, sizeof *x);
    x->k = -1;
}

/* fmus/sampling.check_step: MODEL_STEP_REFUSED with the message if [t, t + h) cannot be
 * taken (t or h not finite, h < 0, an input not finite) */
const char *const MODEL_INPUT_NAMES[N_INPUTS] = {"r_t", "dr_t", "f_t", "t_s"};

static int check_step(double t, double h, const double u[N_INPUTS], char *msg, size_t len)
{
    return fmu_check_step(t, h, u, MODEL_INPUT_NAMES, N_INPUTS, msg, len);
}

int trajectory_stamped_age(const double p[N_PARAMS], double t_k, double t_s, double *age,
                           char *msg, size_t len)
{
    const double T = p[VR_T], a = t_k - t_s;
    if (fabs(a) <= SAMPLE_TOL * T) {        /* the sample instant, as a rounded host meets it */
        *age = 0.0;
        return 0;
    }
    if (!(-T <= a && a <= 2.0 * T)) {
        char tk[40], ts[40], av[40], tv[40];
        fmu_repr(t_k, tk, sizeof tk);
        fmu_repr(t_s, ts, sizeof ts);
        fmu_repr(a, av, sizeof av);
        fmu_repr(T, tv, sizeof tv);
        fmu_say(msg, len, "StepError: the inputs r_t, dr_t, f_t at the sample t = %s s are "
                "stamped t_s = %s s: their age %s s lies beyond [-T, 2T] (T = %s s); is the "
                "process's t_s connected to the trajectory's t_s?", tk, ts, av, tv);
        return MODEL_STEP_REFUSED;
    }
    *age = a;
    return 0;
}

/* model.anchor: the tool position at the sample instant from r_t measured age earlier,
 * r_t + age dr_td (the slope of the running hold interval); r_t itself for age 0 and
 * before the first sample */
static double anchor(const double p[N_PARAMS], const ModelState *x, double r_t, double age)
{
    if (age == 0.0 || x->k < 0) return r_t;
    return r_t + age * ((x->r_tc - x->r_td_k) / p[VR_T]);
}

void trajectory_pe_term(const double p[N_PARAMS], double t, double w[3])
{
    double om, s, c;
    if (p[VR_PE_AMP] == 0.0) {
        w[0] = w[1] = w[2] = 0.0;
        return;
    }
    om = 2.0 * PI * p[VR_PE_FREQ];
    s = sin(om * t);
    c = cos(om * t);
    w[0] = p[VR_PE_AMP] * s;
    w[1] = p[VR_PE_AMP] * om * c;
    w[2] = -p[VR_PE_AMP] * om * om * s;
}

double trajectory_command(const double p[N_PARAMS], double r_t, double dr_t, double f_t,
                          int *adapting)
{
    if (p[VR_MODIFY] != 0.0 && f_t - p[VR_B3] > p[VR_V_E]) {
        *adapting = 1;
        return r_t + dr_t * (p[VR_F_TD] - p[VR_B3]) * p[VR_T] / (f_t - p[VR_B3]);
    }
    *adapting = 0;
    return r_t + p[VR_V0] * p[VR_T];
}

/* model.py bounded_anchor: r_t at most e_max from the reference r_td(kT) = x->r_tc */
static double bounded_anchor(const double p[N_PARAMS], const ModelState *x, double r_t)
{
    if (x->k < 0) return r_t;
    if (r_t - x->r_tc > p[VR_E_MAX]) return x->r_tc + p[VR_E_MAX];
    if (r_t - x->r_tc < -p[VR_E_MAX]) return x->r_tc - p[VR_E_MAX];
    return r_t;
}

/* model.py bounded_end: the end of the hold from r_td_k, its slope at most v_max */
static double bounded_end(const double p[N_PARAMS], double r_td_k, double r_tc)
{
    if (r_tc - r_td_k > p[VR_V_MAX] * p[VR_T]) return r_td_k + p[VR_V_MAX] * p[VR_T];
    if (r_tc - r_td_k < -p[VR_V_MAX] * p[VR_T]) return r_td_k - p[VR_V_MAX] * p[VR_T];
    return r_tc;
}

/* model.py bounded_stop: eq. 4's command (anchored on r_a) with its feed bounded by the end
 * of the cut; *stopping: the stop has begun */
static double bounded_stop(const double p[N_PARAMS], double r_a, double r_tc, int *stopping)
{
    double room = p[VR_R_T_END] - r_a, d = fabs(room), c = p[VR_A_STOP] * p[VR_TAU_STOP];
    double v = sqrt(2.0 * p[VR_A_STOP] * d + c * c) - c, step;
    step = (room >= 0.0 ? v : -v) * p[VR_T];
    if (*stopping || r_tc - r_a > step) {
        *stopping = 1;
        return r_a + step;
    }
    return r_tc;
}

int trajectory_sample(const double p[N_PARAMS], ModelState *x, const double u[N_INPUTS],
                      long long k, char *msg, size_t len)
{
    const double t_k = sample_time(x->t0, p[VR_T], k);
    double w[3], r_t_base, r_a, r_tc, age;
    int adapting, rc;
    /* the inputs' age at the sample instant: none at the first sample, else the stamp's
     * (stamped) or input_age */
    if (x->k < 0)
        age = 0.0;
    else if (p[VR_STAMPED] != 0.0) {
        if ((rc = trajectory_stamped_age(p, t_k, u[IN_T_S], &age, msg, len))) return rc;
    } else
        age = p[VR_INPUT_AGE];
    /* the excitation the tool follows is removed from the measured r_t before eq. 4 */
    trajectory_pe_term(p, t_k, w);
    r_t_base = anchor(p, x, u[IN_R_T], age) - w[0];
    r_a = bounded_anchor(p, x, r_t_base);
    r_tc = trajectory_command(p, r_a, u[IN_DR_T], u[IN_F_T], &adapting);
    r_tc = bounded_stop(p, r_a, r_tc, &x->stopping);
    if (x->k < 0)
        x->r_td_k = r_tc;
    else {
        x->r_td_k = x->r_tc;
        r_tc = bounded_end(p, x->r_td_k, r_tc);
    }
    x->k = k;
    x->r_tc = r_tc;
    x->v_c = (r_tc - r_t_base) / p[VR_T];
    x->adapting = adapting;
    return 0;
}

void trajectory_hold(const double p[N_PARAMS], const ModelState *x, double t, double *r,
                     double *dr)
{
    double s;
    if (x->k < 0) {
        *r = p[VR_R_T0];
        *dr = 0.0;
        return;
    }
    s = (t - sample_time(x->t0, p[VR_T], x->k)) / p[VR_T];
    *r = x->r_td_k + (x->r_tc - x->r_td_k) * s;
    *dr = (x->r_tc - x->r_td_k) / p[VR_T];
}

void trajectory_outputs(const double p[N_PARAMS], const ModelState *x, double t,
                        double y[N_OUTPUTS])
{
    double r, dr, w[3];
    trajectory_hold(p, x, t, &r, &dr);
    trajectory_pe_term(p, t, w);
    y[OUT_R_TD] = r + w[0];
    y[OUT_DR_TD] = dr + w[1];
    y[OUT_DDR_TD] = 0.0 + w[2];
    y[OUT_R_TC] = x->k >= 0 ? x->r_tc : p[VR_R_T0];
    y[OUT_V_C] = x->v_c;
    y[OUT_ADAPTING] = (double)x->adapting;
}

int trajectory_init(const double p[N_PARAMS], ModelState *x, const double u[N_INPUTS],
                    double t0, char *msg, size_t len)
{
    if (check_step(t0, 0.0, u, msg, len)) return MODEL_STEP_REFUSED;
    trajectory_initial_state(x);
    x->t0 = t0;
    return trajectory_sample(p, x, u, 0, msg, len);     /* the first: no age, no refusal */
}

int trajectory_step(const double p[N_PARAMS], ModelState *x, const double u[N_INPUTS],
                    double t, double h, double y[N_OUTPUTS], char *msg, size_t len)
{
    const double T = p[VR_T];
    ModelState next = *x;       /* the samples of the step, kept only if all are taken */
    long long k, stop;
    int rc;
    if (check_step(t, h, u, msg, len)) return MODEL_STEP_REFUSED;
    /* the samples of the step: from the one after the last (the first at or after t if
     * none was taken), every t0 + k T before t + h; not too many (sampling.check_span) */
    if (check_span(x->t0, T, -1, t, h, msg, len)) return MODEL_STEP_REFUSED;
    k = x->k >= 0 ? x->k + 1 : first_sample(x->t0, T, t);
    if (check_span(x->t0, T, k, t, h, msg, len)) return MODEL_STEP_REFUSED;
    stop = samples_end(x->t0, T, k, t, h);
    for (; k < stop; k++)
        if ((rc = trajectory_sample(p, &next, u, k, msg, len))) return rc;
    *x = next;
    trajectory_outputs(p, x, t + h, y);
    return 0;
}

/* ------------------------------------------------------------------ the role (fmus/native/role.h) */

/* the inputs' start values, those of the modelDescription: the cell's start pose
 * (fmus/startpose.py INPUTS["Trajectory"]) */
const double MODEL_INPUT_START[N_INPUTS] = {
    -0.08000000000000002, 0.0, 0.0, 0.0};

const char *const MODEL_OUTPUT_NAMES[N_OUTPUTS] = {
    "r_td", "dr_td", "ddr_td", "r_tc", "v_c", "adapting"};

int model_setup(ModelSetup *m, const double p[N_PARAMS], const char *const s[], char *msg,
                size_t len)
{
    (void)s;
    if (trajectory_validate(p, msg, len)) return 1;
    memcpy(m->p, p, sizeof m->p);
    return 0;
}

void model_release(ModelSetup *m)
{
    (void)m;
}

int model_copy(ModelSetup *dst, const ModelSetup *src)
{
    *dst = *src;
    return 0;
}

/* the slave's configure: no sample yet, r_td = r_t0 */
void model_configure(const ModelSetup *m, double t, const double u[N_INPUTS], ModelState *x,
                     double y[N_OUTPUTS])
{
    (void)u;
    trajectory_initial_state(x);
    x->t0 = t;
    trajectory_outputs(m->p, x, t, y);
}

/* initialization: the first sample r_td(t0) = r_tc(t0) from the initial inputs */
int model_evaluate(const ModelSetup *m, double t, const double u[N_INPUTS], ModelState *x,
                   double y[N_OUTPUTS], char *msg, size_t len)
{
    if (trajectory_init(m->p, x, u, t, msg, len)) return -1;
    trajectory_outputs(m->p, x, t, y);
    return 0;
}

int model_step(const ModelSetup *m, double t, double h, const double u[N_INPUTS],
               ModelState *x, double y[N_OUTPUTS], char *msg, size_t len)
{
    return trajectory_step(m->p, x, u, t, h, y, msg, len);
}
