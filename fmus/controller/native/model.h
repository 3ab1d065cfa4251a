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

/* [k, theta_hat1[6], theta_hat2[6], tau_f[2]], the grid's start time t0, and whether the
 * FMU is in initialization mode (set by the layer: MODEL_TRACKS_INIT) */
struct ModelState {
    double x[CTL_N_STATE];
    double t0;
    int in_init;
};

#endif
