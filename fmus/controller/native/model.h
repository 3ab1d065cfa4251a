/* ControllerNative: the composite adaptive hybrid force/position controller (Lin & Fu
 * eq. 25-42), sampled at T, on the shared FMI layer (fmus/native/role.h).
 *
 * The setup is the design (design.c: fmus/controller/design.py); the state is the
 * controller's state vector (fmus/controller/law.py STATE_LAYOUT) plus the start time of
 * the sample grid. Nothing here knows about FMI.
 */
#ifndef CONTROLLER_NATIVE_MODEL_H
#define CONTROLLER_NATIVE_MODEL_H

#include "role.h"
#include "design.h"

struct ModelSetup {
    double p[N_PARAMS];
    Design d;
};

/* [k, theta_hat1[6], theta_hat2[6], tau_f[2]]; the sample grid (slave.py STATE_ATTRS):
 * its start time t0, the next sample to take k_next (at t0 + k_next T), the communication
 * point t_now and the size of the last step h_last (T before the first: the coming step's);
 * whether the FMU is in initialization mode (set by the layer: MODEL_TRACKS_INIT) */
struct ModelState {
    double x[CTL_N_STATE];
    double t0;
    long long k_next;
    double t_now;
    double h_last;
    int in_init;
};

#endif
