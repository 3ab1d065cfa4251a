/* NativeFault: a first-order lag y' = u - y (explicit Euler over the step) whose step
 * returns fmi2Error from t >= fail_at on (pythonfmu FMUs cannot return fmi2Error: a Python
 * exception is fmi2Fatal, False is fmi2Discard), and whose first step from t >= slow_at
 * takes slow_for seconds of wall time in native code (where no Python signal handler runs). */
#ifndef NATIVE_FAULT_MODEL_H
#define NATIVE_FAULT_MODEL_H

#include "role.h"

struct ModelSetup {
    double fail_at, slow_at, slow_for;
};

struct ModelState {
    double y;
    int slowed;               /* the slow step was taken */
};

#endif
