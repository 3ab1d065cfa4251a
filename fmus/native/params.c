/* Parameter checks and numbers in messages, worded as the Python FMUs word them
 * (fmus/params.py check_value, Python's repr of a float), for every native role. */
#include "fpcontract.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "role.h"

void fmu_say(char *msg, size_t len, const char *fmt, ...)
{
    va_list ap;
    if (msg == NULL || len == 0) return;
    va_start(ap, fmt);
    vsnprintf(msg, len, fmt, ap);
    va_end(ap);
}

void fmu_repr(double v, char *buf, size_t len)
{
    char tmp[40], digits[20], out[64];
    int prec, exp10, nd = 0, neg, i;
    const char *p;
    size_t k = 0;

    if (isnan(v)) { snprintf(buf, len, "nan"); return; }
    if (isinf(v)) { snprintf(buf, len, v > 0 ? "inf" : "-inf"); return; }
    /* shortest %e form that reads back as v */
    for (prec = 1; prec <= 17; prec++) {
        snprintf(tmp, sizeof tmp, "%.*e", prec - 1, v);
        if (strtod(tmp, NULL) == v) break;
    }
    p = tmp;
    neg = (*p == '-');
    if (neg) p++;
    for (; *p && *p != 'e'; p++)
        if (*p >= '0' && *p <= '9' && nd < (int)sizeof digits - 1) digits[nd++] = *p;
    digits[nd] = '\0';
    while (nd > 1 && digits[nd - 1] == '0') digits[--nd] = '\0';
    exp10 = (*p == 'e') ? atoi(p + 1) : 0;
    if (neg) out[k++] = '-';
    if (exp10 >= -4 && exp10 < 16) {            /* fixed notation, at least one decimal */
        if (exp10 >= 0) {
            for (i = 0; i <= exp10; i++) out[k++] = (i < nd) ? digits[i] : '0';
            out[k++] = '.';
            if (nd > exp10 + 1) for (i = exp10 + 1; i < nd; i++) out[k++] = digits[i];
            else out[k++] = '0';
        } else {
            out[k++] = '0';
            out[k++] = '.';
            for (i = 0; i < -exp10 - 1; i++) out[k++] = '0';
            for (i = 0; i < nd; i++) out[k++] = digits[i];
        }
        out[k] = '\0';
    } else {                                    /* d[.ddd]e+XX */
        out[k++] = digits[0];
        if (nd > 1) {
            out[k++] = '.';
            for (i = 1; i < nd; i++) out[k++] = digits[i];
        }
        snprintf(out + k, sizeof out - k, "e%c%02d", exp10 < 0 ? '-' : '+', abs(exp10));
    }
    snprintf(buf, len, "%s", out);
}

int fmu_check_params(const ParamInfo info[], const double p[], int n, char *msg, size_t len)
{
    char v[40];
    int i;
    for (i = 0; i < n; i++) {
        const ParamInfo *f = &info[i];
        fmu_repr(p[i], v, sizeof v);
        if (!isfinite(p[i])) {
            fmu_say(msg, len, "parameter %s = %s is not a finite number", f->name, v);
            return 1;
        }
        if (f->has_lo && (p[i] < f->lo || (f->lo_open && p[i] == f->lo))) {
            fmu_say(msg, len, "parameter %s = %s %s is out of range: it must be %s %s (%s)",
                    f->name, v, f->unit, f->lo_open ? ">" : ">=", f->lo_txt, f->doc);
            return 1;
        }
        if (f->has_hi && (p[i] > f->hi || (f->hi_open && p[i] == f->hi))) {
            fmu_say(msg, len, "parameter %s = %s %s is out of range: it must be %s %s (%s)",
                    f->name, v, f->unit, f->hi_open ? "<" : "<=", f->hi_txt, f->doc);
            return 1;
        }
    }
    return 0;
}

/* fmus/sampling.py check_step, in its words (role.h) */
int fmu_check_step(double t, double h, const double u[], const char *const names[], int n,
                   char *msg, size_t len)
{
    char a[40], b[40];
    int i;
    if (!(isfinite(t) && isfinite(h) && h >= 0.0)) {
        fmu_repr(t, a, sizeof a);
        fmu_repr(h, b, sizeof b);
        fmu_say(msg, len, "StepError: communication step doStep(%s, %s) cannot be taken: the "
                "time and the step size must be finite and the step size >= 0", a, b);
        return MODEL_STEP_REFUSED;
    }
    for (i = 0; i < n; i++)
        if (!isfinite(u[i])) {
            fmu_repr(u[i], a, sizeof a);
            fmu_repr(t, b, sizeof b);
            fmu_say(msg, len, "StepError: input %s = %s is not finite at t = %s s: no sample "
                    "can be taken from it", names[i], a, b);
            return MODEL_STEP_REFUSED;
        }
    return 0;
}
