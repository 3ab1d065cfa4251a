/* TrajectoryNative: on-line cutting trajectory modification (Lin & Fu eq. 4) and the
 * modified first-order hold (eq. 5, Remark 1) as plain C functions.
 *
 * The same equations, in the same floating-point operation order, as the Python model
 * fmus/trajectory/model.py (readme.md maps them). Nothing here knows about FMI; the
 * shared layer fmus/native/fmi2.c moves values in and out through the functions of
 * fmus/native/role.h.
 */
#ifndef TRAJECTORY_NATIVE_MODEL_H
#define TRAJECTORY_NATIVE_MODEL_H

#include "role.h"

/* A validated parameter set (model.py's TrajectoryParams), indexed by value reference. */
struct ModelSetup {
    double p[N_PARAMS];
};

/* The state of the sampled law (model.py's TrajectoryState): k, the index of the last
 * sample taken (-1: none yet); the hold on [t0 + kT, t0 + (k+1)T) runs from r_td_k =
 * r_td(kT) to r_tc = r_tc(kT); v_c and adapting describe the last sample (outputs only);
 * stopping: the stop at the end of the cut has begun (model.py bounded_stop);
 * t0 the start time, sample k's instant is t0 + k T (the Python slave's t0). */
struct ModelState {
    long long k;
    double r_td_k, r_tc, v_c;
    int adapting;
    int stopping;           /* 1 from the first sample the end of the cut bounded */
    double t0;
};

/* Validate p (the checks of params.validate, in its order). 0: valid; else a message naming
 * the first invalid parameter in msg. */
int trajectory_validate(const double p[N_PARAMS], char *msg, size_t len);

/* The state before any sample (model.initial_state). */
void trajectory_initial_state(ModelState *x);

/* Remark 1: pe_amp sin(2 pi pe_freq t) and its two time derivatives, in w[0..2]. */
void trajectory_pe_term(const double p[N_PARAMS], double t, double w[3]);

/* Eq. 4: the position command r_tc(kT); *adapting: the force-adaptive branch was used. */
double trajectory_command(const double p[N_PARAMS], double r_t, double dr_t, double f_t,
                          int *adapting);

/* The age of inputs stamped t_s at the sample instant t_k (model.stamped_age): t_k - t_s,
 * 0 within SAMPLE_TOL T. 0: ok (*age); MODEL_STEP_REFUSED (an age beyond [-T, 2T]): a
 * message in msg. */
int trajectory_stamped_age(const double p[N_PARAMS], double t_k, double t_s, double *age,
                           char *msg, size_t len);

/* Take sample k (at t0 + kT) with the inputs u (eq. 4 anchored on model.anchor with the
 * inputs' age: input_age, or the stamp's with stamped = 1, then the start of the hold
 * interval of eq. 5). 0: ok; MODEL_STEP_REFUSED (the stamp's age out of range, x
 * unchanged): a message in msg. */
int trajectory_sample(const double p[N_PARAMS], ModelState *x, const double u[N_INPUTS],
                      long long k, char *msg, size_t len);

/* Eq. 5 without the PE term: r_td(t) and dr_td(t) for t in [t0 + kT, t0 + (k+1)T]. */
void trajectory_hold(const double p[N_PARAMS], const ModelState *x, double t, double *r,
                     double *dr);

/* The outputs (OUT_* order) at time t (after the samples due at t). */
void trajectory_outputs(const double p[N_PARAMS], const ModelState *x, double t,
                        double y[N_OUTPUTS]);

/* The first sample (k = 0) at the start time t0 (model.init). 0: ok; MODEL_STEP_REFUSED
 * (a non-finite input or t0): a message in msg. */
int trajectory_init(const double p[N_PARAMS], ModelState *x, const double u[N_INPUTS],
                    double t0, char *msg, size_t len);

/* Advance over the communication step [t, t+h), any h >= 0 (model.step_flat): every
 * sample due in it, with the inputs of time t; the outputs at t + h.
 * 0: ok; MODEL_STEP_REFUSED (h < 0, t, h or an input not finite, the stamp's age out of
 * range at a sample; x unchanged): a message in msg. */
int trajectory_step(const double p[N_PARAMS], ModelState *x, const double u[N_INPUTS],
                    double t, double h, double y[N_OUTPUTS], char *msg, size_t len);

#endif
