/* PDNative's hooks (fmus/native/role.h): the tutorial's PD/PI law; the shared layer
 * (fmus/native/fmi2.c) does the FMI state machine, the checks and the logging. */
#include "fpcontract.h"

#include <math.h>
#include <string.h>

#include "model.h"

#define FREE(name, unit, start) {name, unit, "", start, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL}
const ParamInfo MODEL_PARAMS[N_PARAMS] = {
    FREE("l1", "m", 0.6), FREE("l2", "m", 0.6), FREE("L", "m", 0.85),
    FREE("lambda_d", "N", 2.0), FREE("K_f", "", 0.5), FREE("K_i", "1/s", 5.0),
    FREE("D_n", "N.s/m", 20.0), FREE("K_t", "N/m", 4000.0), FREE("D_t", "N.s/m", 200.0),
    FREE("K_ti", "", 20000.0),
};
const double MODEL_INPUT_START[N_INPUTS] = {0.0};
const char *const MODEL_INPUT_NAMES[N_INPUTS] = {
    "q_r[1]", "q_r[2]", "dq_r[1]", "dq_r[2]", "q_f[1]", "q_f[2]", "q_f[3]", "q_f[4]",
    "dq_f[1]", "dq_f[2]", "dq_f[3]", "dq_f[4]", "lambda", "f_t", "r_td", "dr_td", "ddr_td",
    "x_tip[1]", "x_tip[2]", "v_tip[1]", "v_tip[2]"};
const char *const MODEL_OUTPUT_NAMES[N_OUTPUTS] = {"tau[1]", "tau[2]"};

/* the torque from the inputs u, the force error and the position error along the edge
 * integrated over h */
static void control(const double *p, const double u[N_INPUTS], double h, ModelState *x,
                    double tau[N_OUTPUTS])
{
    double s1 = sin(u[IN_Q1]), c1 = cos(u[IN_Q1]);
    double s12 = sin(u[IN_Q1] + u[IN_Q2]), c12 = cos(u[IN_Q1] + u[IN_Q2]);
    /* the rigid arm's Jacobian and the damping velocity from the joint rates; the measured
     * tool tip along the edge */
    double J00 = -p[VR_L1] * s1 - p[VR_L2] * s12, J01 = -p[VR_L2] * s12;
    double J10 = p[VR_L1] * c1 + p[VR_L2] * c12, J11 = p[VR_L2] * c12;
    double v1 = J00 * u[IN_W1] + J01 * u[IN_W2], v2 = J10 * u[IN_W1] + J11 * u[IN_W2];
    double x2 = u[IN_X2];
    /* normal (x1, into the workpiece): force PI plus damping */
    double e_f = p[VR_LAMBDA_D] - u[IN_LAMBDA];
    double e_t, F1, F2;
    x->integral += e_f * h;
    F1 = p[VR_LAMBDA_D] + p[VR_K_F] * e_f + p[VR_K_I] * x->integral - p[VR_D_N] * v1;
    /* tangential (x2, along the edge): PID on the reference, the cutting force cancelled */
    e_t = u[IN_R_TD] - x2;
    x->integral_t += e_t * h;
    F2 = p[VR_K_T] * e_t + p[VR_K_TI] * x->integral_t + p[VR_D_T] * (u[IN_DR_TD] - v2)
         + u[IN_F_T];
    tau[OUT_TAU1] = J00 * F1 + J10 * F2;
    tau[OUT_TAU2] = J01 * F1 + J11 * F2;
}

int model_setup(ModelSetup *m, const double p[N_PARAMS], const char *const s[], char *msg,
                size_t len)
{
    (void)s;
    if (fmu_check_params(MODEL_PARAMS, p, N_PARAMS, msg, len)) return 1;
    memcpy(m->p, p, sizeof m->p);
    return 0;
}

void model_release(ModelSetup *m) { (void)m; }

int model_copy(ModelSetup *dst, const ModelSetup *src)
{
    *dst = *src;
    return 0;
}

/* no torque before the first evaluation */
void model_configure(const ModelSetup *m, double t, const double u[N_INPUTS], ModelState *x,
                     double y[N_OUTPUTS])
{
    (void)m; (void)t; (void)u;
    x->integral = 0.0;
    x->integral_t = 0.0;
    y[OUT_TAU1] = y[OUT_TAU2] = 0.0;
}

/* in initialization mode only (MODEL_FEEDTHROUGH 0): the torque of the initial inputs, as
 * the tutorial's exit_initialization_mode computes it (h = 0) */
int model_evaluate(const ModelSetup *m, double t, const double u[N_INPUTS], ModelState *x,
                   double y[N_OUTPUTS], char *msg, size_t len)
{
    (void)t; (void)msg; (void)len;
    control(m->p, u, 0.0, x, y);
    return 0;
}

/* the torque of the inputs at t, held over the step */
int model_step(const ModelSetup *m, double t, double h, const double u[N_INPUTS],
               ModelState *x, double y[N_OUTPUTS], char *msg, size_t len)
{
    (void)t; (void)msg; (void)len;
    control(m->p, u, h, x, y);
    return 0;
}
