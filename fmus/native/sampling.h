/* The sample instants of a sampled role (fmus/sampling.py), for the native trajectory and
 * controller: sample k at exactly t0 + k T (never accumulated); a communication step
 * [t, t + h) takes the samples before t + h, an instant within SAMPLE_TOL T of a
 * communication point counting as on it. Static functions, included by each role that
 * samples. */
#ifndef DEBURR_NATIVE_SAMPLING_H
#define DEBURR_NATIVE_SAMPLING_H

#include <math.h>

#include "role.h"

/* fmus/sampling.py: an instant within SAMPLE_TOL * T of a communication point counts as
 * on it */
#define SAMPLE_TOL 1e-9

/* sampling.MAX_SAMPLES, MAX_PERIODS: the most samples one communication step may take, the
 * farthest (in periods) a step may end from the start time */
#define MAX_SAMPLES 10000
#define MAX_PERIODS 9007199254740992.0   /* 2**53 */

/* sampling.check_span: MODEL_STEP_REFUSED with the Python message if the step [t, t + h)
 * ends more than MAX_PERIODS periods from t0, or takes more than MAX_SAMPLES samples from
 * k on (k < 0: not known yet, the first check only); 0 if it can be taken. Checked
 * before a sample index is computed from t (a cast of a double out of range is undefined) */
static inline int check_span(double t0, double T, long long k, double t, double h, char *msg,
                             size_t len)
{
    const double end = t + h - SAMPLE_TOL * T;
    char a[40], b[40], c[40], d[40];
    if (!(fabs(end - t0) < MAX_PERIODS * T)) {
        fmu_repr(t, a, sizeof a);
        fmu_repr(h, b, sizeof b);
        fmu_repr(T, c, sizeof c);
        fmu_repr(t0, d, sizeof d);
        fmu_say(msg, len, "StepError: communication step doStep(%s, %s) ends more than 2**53 "
                "periods T = %s s from the start time %s s: its samples cannot be counted",
                a, b, c, d);
        return MODEL_STEP_REFUSED;
    }
    if (k >= 0 && end - (t0 + (double)k * T) > MAX_SAMPLES * T) {
        fmu_repr(t, a, sizeof a);
        fmu_repr(h, b, sizeof b);
        fmu_repr(T, c, sizeof c);
        fmu_say(msg, len, "StepError: communication step doStep(%s, %s) would take more than "
                "10000 samples of T = %s s: take shorter steps", a, b, c);
        return MODEL_STEP_REFUSED;
    }
    return 0;
}

/* sampling.sample_time: t0 + k T */
static inline double sample_time(double t0, double T, long long k)
{
    return t0 + (double)k * T;
}

/* sampling.first_sample: the first sample at or after t (less the tolerance) */
static inline long long first_sample(double t0, double T, double t)
{
    return (long long)ceil((t - t0 - SAMPLE_TOL * T) / T);
}

/* sampling.samples_in: the first sample from k on that the step [t, t + h) does not take,
 * i.e. the first k' >= k with t0 + k' T >= t + h - SAMPLE_TOL T (one at t + h is left to
 * the next step) */
static inline long long samples_end(double t0, double T, long long k, double t, double h)
{
    const double end = t + h - SAMPLE_TOL * T;
    while (sample_time(t0, T, k) < end) k++;
    return k;
}

#endif
