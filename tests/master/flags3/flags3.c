/* Flags3: a small FMI 3.0 co-simulation FMU whose fmi3DoStep returns what its parameter
   mode asks, from the time `at` on: 1 terminateSimulation, 2 earlyReturn (with
   lastSuccessfulTime halfway through the step), 3 eventHandlingNeeded. Its outputs, computed
   by each step from the inputs at the step's start: y = u32 (Float32 -> double), y32 = u
   (double -> Float32, rounded), t = the step's end. */
#include <stdlib.h>
#include <string.h>
#include "fmi3Functions.h"

enum { VR_MODE, VR_AT, VR_U, VR_U32, VR_Y, VR_Y32, VR_T, N_VARS };

typedef struct {
    double f64[N_VARS];     /* mode, at, u, y, t (by value reference) */
    float f32[N_VARS];      /* u32, y32 */
} Instance;

static int is32(fmi3ValueReference vr) { return vr == VR_U32 || vr == VR_Y32; }

fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String res,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference req[], size_t nReq,
    fmi3InstanceEnvironment env, fmi3LogMessageCallback log, fmi3IntermediateUpdateCallback iu)
{
    Instance *c = calloc(1, sizeof(Instance));
    return c;
}

void fmi3FreeInstance(fmi3Instance c) { free(c); }
const char *fmi3GetVersion(void) { return fmi3Version; }
fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean on, size_t n, const fmi3String cat[])
{ return fmi3OK; }
fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean tolDefined, fmi3Float64 tol,
    fmi3Float64 start, fmi3Boolean stopDefined, fmi3Float64 stop)
{ ((Instance *)c)->f64[VR_T] = start; return fmi3OK; }
fmi3Status fmi3ExitInitializationMode(fmi3Instance c) { return fmi3OK; }
fmi3Status fmi3Terminate(fmi3Instance c) { return fmi3OK; }
fmi3Status fmi3Reset(fmi3Instance c) { return fmi3OK; }

fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                          fmi3Float64 v[], size_t nv)
{
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= N_VARS || is32(vr[i])) return fmi3Error;
        v[i] = ((Instance *)c)->f64[vr[i]];
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                          const fmi3Float64 v[], size_t nv)
{
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= N_VARS || is32(vr[i])) return fmi3Error;
        ((Instance *)c)->f64[vr[i]] = v[i];
    }
    return fmi3OK;
}

fmi3Status fmi3GetFloat32(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                          fmi3Float32 v[], size_t nv)
{
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= N_VARS || !is32(vr[i])) return fmi3Error;
        v[i] = ((Instance *)c)->f32[vr[i]];
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat32(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                          const fmi3Float32 v[], size_t nv)
{
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= N_VARS || !is32(vr[i])) return fmi3Error;
        ((Instance *)c)->f32[vr[i]] = v[i];
    }
    return fmi3OK;
}

fmi3Status fmi3DoStep(fmi3Instance inst, fmi3Float64 t, fmi3Float64 h, fmi3Boolean noPrior,
    fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
    fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    Instance *c = inst;
    int mode = (int)c->f64[VR_MODE], due = t >= c->f64[VR_AT];
    c->f64[VR_Y] = (double)c->f32[VR_U32];
    c->f32[VR_Y32] = (float)c->f64[VR_U];
    c->f64[VR_T] = t + h;
    *eventHandlingNeeded = due && mode == 3;
    *terminateSimulation = due && mode == 1;
    *earlyReturn = due && mode == 2;
    *lastSuccessfulTime = *earlyReturn ? t + h / 2 : t + h;
    return fmi3OK;
}
