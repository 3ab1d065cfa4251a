/* PDNative: the tutorial's law (docs/swap.md), operation for operation: the rigid arm's
 * tip, PI force control normal to the straight edge x1 = L, PD position control along it. */
#ifndef PD_NATIVE_MODEL_H
#define PD_NATIVE_MODEL_H

#include "role.h"

struct ModelSetup {
    double p[N_PARAMS];
};

/* the integrals of the force error and of the position error along the edge */
struct ModelState {
    double integral;
    double integral_t;
};

#endif
