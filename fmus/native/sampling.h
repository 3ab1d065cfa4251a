/* The sample instants of a sampled role (fmus/sampling.py), for the native trajectory and
 * controller: sample k at exactly t0 + k T (never accumulated); a communication step
 * [t, t + h) takes the samples before t + h, an instant within SAMPLE_TOL T of a
 * communication point counting as on it. Static functions, included by each role that
 * samples. */
#ifndef DEBURR_NATIVE_SAMPLING_H
#define DEBURR_NATIVE_SAMPLING_H

#include <math.h>

/* fmus/sampling.py: an instant within SAMPLE_TOL * T of a communication point counts as
 * on it */
#define SAMPLE_TOL 1e-9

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
