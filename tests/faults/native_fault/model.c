/* NativeFault's hooks (fmus/native/role.h): the equations and the injected fault. The
 * layer (fmus/native/fmi2.c) does the rest: the FMI state machine, the checks of the
 * arguments, the logging. The fault is a status the hooks return: model_step's
 * MODEL_STEP_REFUSED, which the layer turns into fmi2Error, logged with the time. */
#define _POSIX_C_SOURCE 199309L    /* nanosleep */

#include "fpcontract.h"

#include <time.h>

#include "model.h"

const ParamInfo MODEL_PARAMS[N_PARAMS] = {
    {"fail_at", "s", "the first step with t >= fail_at returns fmi2Error",
     1e300, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"slow_at", "s", "the first step with t >= slow_at takes slow_for seconds of wall time",
     1e300, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"slow_for", "s", "how long the slow step takes", 0.0, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
};
const double MODEL_INPUT_START[N_INPUTS] = {0.0};
const char *const MODEL_INPUT_NAMES[N_INPUTS] = {"u"};
const char *const MODEL_OUTPUT_NAMES[N_OUTPUTS] = {"y"};

int model_setup(ModelSetup *m, const double p[N_PARAMS], const char *const s[], char *msg,
                size_t len)
{
    (void)s;
    if (fmu_check_params(MODEL_PARAMS, p, N_PARAMS, msg, len)) return 1;
    m->fail_at = p[VR_FAIL_AT];
    m->slow_at = p[VR_SLOW_AT];
    m->slow_for = p[VR_SLOW_FOR];
    return 0;
}

void model_release(ModelSetup *m) { (void)m; }

int model_copy(ModelSetup *dst, const ModelSetup *src)
{
    *dst = *src;
    return 0;
}

void model_configure(const ModelSetup *m, double t, const double u[N_INPUTS], ModelState *x,
                     double y[N_OUTPUTS])
{
    (void)m; (void)t; (void)u;
    x->y = 0.0;
    x->slowed = 0;
    y[OUT_Y] = x->y;
}

int model_evaluate(const ModelSetup *m, double t, const double u[N_INPUTS], ModelState *x,
                   double y[N_OUTPUTS], char *msg, size_t len)
{
    (void)m; (void)t; (void)u; (void)msg; (void)len;
    y[OUT_Y] = x->y;
    return 0;
}

int model_step(const ModelSetup *m, double t, double h, const double u[N_INPUTS],
               ModelState *x, double y[N_OUTPUTS], char *msg, size_t len)
{
    if (t >= m->slow_at - 1e-12 && !x->slowed) {
        struct timespec ts = {(time_t)m->slow_for,
                              (long)((m->slow_for - (double)(time_t)m->slow_for) * 1e9)};
        x->slowed = 1;
        nanosleep(&ts, NULL);
    }
    if (t >= m->fail_at - 1e-12) {
        char at[40];
        fmu_repr(m->fail_at, at, sizeof at);
        fmu_say(msg, len, "injected fault: doStep returns fmi2Error from fail_at = %s s on", at);
        return MODEL_STEP_REFUSED;
    }
    x->y += h * (u[IN_U] - x->y);
    y[OUT_Y] = x->y;
    return 0;
}
