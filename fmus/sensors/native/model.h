/* SensorsNative: the measurement chain of the cell (fmus/sensors/model.py) as plain C
 * functions: strain gauges to modal coordinates, joint encoders behind the gears, the force
 * sensor, the rate filters and the noise, sampled at T.
 *
 * model.c is model.py's setup and sample in the same floating-point operation order (the
 * gauges' calibration G from the shared fmus/native/modes.h, to rounding); noise.c is
 * numpy's draws (bit for bit). Nothing here knows about FMI: the shared layer
 * fmus/native/fmi2.c moves values in and out through the functions of fmus/native/role.h.
 * readme.md maps them.
 */
#ifndef SENSORS_NATIVE_MODEL_H
#define SENSORS_NATIVE_MODEL_H

#include "role.h"

/* the noise channels of a sample: the four gauges, then lambda and f_t (model.N_NOISE) */
#define N_NOISE 6

/* A validated parameter set and what the samples need of it (model.py Setup). */
struct ModelSetup {
    double p[N_PARAMS];
    double G[2][2][2];        /* per link the 2 x 2 map from its two gauges' strains to its
                                 q_f: G_i = -(c_i K_i)^-1 */
    double counts[2];         /* encoder counts per joint revolution, per joint */
    double a_modal, a_joint, a_force;   /* poles exp(-2 pi f_c T) of the filters */
};

/* After sample k - 1 (model.py State and the slave's clock): the next sample's index k
 * (the slave's k_next), the previous sample's measured angles and filter outputs; the
 * grid's start t0, the communication point t_now and the last step's size h_last (T before
 * the first: the coming step's). */
struct ModelState {
    long long k;
    double q_f[4], dq_f[4], q_r[2], dq_r[2], force[2];
    double t0, t_now, h_last;
};

/* model.setup: validate p (the checks of model.py, in its order: the record's ranges, the
 * switches, the seed, the gauges on their links, the slender links, the modes, the gauge
 * pairs) and precompute. 0: ok; else the message naming what is wrong in msg. */
int sensors_setup(const double p[N_PARAMS], ModelSetup *m, char *msg, size_t len);

/* model.sample: sample x->k with the inputs u (INPUTS order): the next state in *next and
 * the outputs (OUTPUTS order) in y. 0: ok; else a message (Python's exception) in msg. */
int sensors_sample(const ModelSetup *m, const ModelState *x, const double u[N_INPUTS],
                   ModelState *next, double y[N_OUTPUTS], char *msg, size_t len);

#endif
