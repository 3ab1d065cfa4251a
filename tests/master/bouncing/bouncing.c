/* A ball under gravity on a rigid floor, as a Model Exchange FMU (FMI 2.0, or FMI 3.0 with
 * FMI3): the test FMU of the master's event handling (tests/master/test_model_exchange.py).
 *
 * States x = [h, v], der(x) = [v, -g]. Event indicator z = h: when the ball reaches the
 * floor going down (state event), v := -e v and h := 0 (valuesOfContinuousStatesChanged).
 * A time event at t_kick (if > 0) adds kick to v. After a bounce leaving at less than
 * v_stop the FMU asks to end the simulation (terminateSimulation).
 *
 * Value references: 0 h, 1 v, 2 g, 3 e, 4 h0, 5 t_kick, 6 kick, 7 v_stop, 8 bounces,
 * 9 der(h), 10 der(v). */
#include <stdlib.h>
#include <string.h>
#ifdef FMI3
#include "fmi3Functions.h"
typedef fmi3Status Status;
typedef fmi3Float64 Real;
typedef fmi3Boolean Boolean;
typedef fmi3ValueReference VR;
#define OK fmi3OK
#define ERR fmi3Error
#define TRUE_ fmi3True
#define FALSE_ fmi3False
#else
#include "fmi2Functions.h"
typedef fmi2Status Status;
typedef fmi2Real Real;
typedef fmi2Boolean Boolean;
typedef fmi2ValueReference VR;
#define OK fmi2OK
#define ERR fmi2Error
#define TRUE_ fmi2True
#define FALSE_ fmi2False
#endif

#define NV 11

typedef struct { double v[NV]; double time; } Ball;

static Status get(Ball *b, const VR vr[], size_t n, Real out[])
{
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= NV) return ERR;
        if (vr[i] == 9) out[i] = b->v[1];
        else if (vr[i] == 10) out[i] = -b->v[2];
        else out[i] = b->v[vr[i]];
    }
    return OK;
}

static Status set(Ball *b, const VR vr[], size_t n, const Real in[])
{
    for (size_t i = 0; i < n; i++) {
        if (vr[i] < 2 || vr[i] > 7) return ERR;
        b->v[vr[i]] = in[i];
        if (vr[i] == 4) b->v[0] = in[i];
    }
    return OK;
}

static void init(Ball *b)
{
    memset(b, 0, sizeof *b);
    b->v[0] = 1.0; b->v[2] = 9.81; b->v[3] = 0.7; b->v[4] = 1.0; b->v[7] = 1e-3;
}

/* the event update: a bounce, the kick at t_kick; the next time event */
static void update(Ball *b, Boolean *values_changed, Boolean *terminate, Boolean *defined,
                   Real *next)
{
    *values_changed = FALSE_; *terminate = FALSE_;
    if (b->v[0] <= 0.0 && b->v[1] < 0.0) {
        b->v[1] = -b->v[3] * b->v[1];
        b->v[0] = 0.0;
        b->v[8] += 1.0;
        *values_changed = TRUE_;
        if (b->v[1] < b->v[7]) *terminate = TRUE_;
    }
    if (b->v[5] > 0.0 && b->time >= b->v[5]) {
        b->v[1] += b->v[6];
        b->v[5] = 0.0;
        *values_changed = TRUE_;
    }
    *defined = b->v[5] > 0.0 ? TRUE_ : FALSE_;
    *next = b->v[5];
}

#ifdef FMI3
const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token,
                                          fmi3String res, fmi3Boolean visible,
                                          fmi3Boolean loggingOn, fmi3InstanceEnvironment env,
                                          fmi3LogMessageCallback log)
{
    (void)name; (void)token; (void)res; (void)visible; (void)loggingOn; (void)env; (void)log;
    Ball *b = malloc(sizeof *b);
    if (b) init(b);
    return b;
}
void fmi3FreeInstance(fmi3Instance c) { free(c); }
fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean tolDef, fmi3Float64 tol,
                                       fmi3Float64 start, fmi3Boolean stopDef, fmi3Float64 stop)
{
    (void)tolDef; (void)tol; (void)stopDef; (void)stop;
    ((Ball *)c)->time = start;
    return OK;
}
fmi3Status fmi3ExitInitializationMode(fmi3Instance c) { (void)c; return OK; }
fmi3Status fmi3EnterEventMode(fmi3Instance c) { (void)c; return OK; }
fmi3Status fmi3Terminate(fmi3Instance c) { (void)c; return OK; }
fmi3Status fmi3Reset(fmi3Instance c) { init(c); return OK; }
fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                          fmi3Float64 values[], size_t nValues)
{
    (void)nValues;
    return get(c, vr, nvr, values);
}
fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues)
{
    (void)nValues;
    return set(c, vr, nvr, values);
}
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *needed, fmi3Boolean *terminate,
                                    fmi3Boolean *nominals, fmi3Boolean *values,
                                    fmi3Boolean *defined, fmi3Float64 *next)
{
    *needed = fmi3False; *nominals = fmi3False;
    update(c, values, terminate, defined, next);
    return OK;
}
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c) { (void)c; return OK; }
fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c, fmi3Boolean noPrior,
                                       fmi3Boolean *enter, fmi3Boolean *terminate)
{
    (void)c; (void)noPrior;
    *enter = fmi3False; *terminate = fmi3False;
    return OK;
}
fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 t) { ((Ball *)c)->time = t; return OK; }
fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 x[], size_t nx)
{
    if (nx != 2) return ERR;
    ((Ball *)c)->v[0] = x[0]; ((Ball *)c)->v[1] = x[1];
    return OK;
}
fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t nx)
{
    if (nx != 2) return ERR;
    x[0] = ((Ball *)c)->v[0]; x[1] = ((Ball *)c)->v[1];
    return OK;
}
fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 dx[], size_t nx)
{
    if (nx != 2) return ERR;
    dx[0] = ((Ball *)c)->v[1]; dx[1] = -((Ball *)c)->v[2];
    return OK;
}
fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 z[], size_t nz)
{
    if (nz != 1) return ERR;
    z[0] = ((Ball *)c)->v[0];
    return OK;
}
fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 n[], size_t nx)
{
    (void)c;
    for (size_t i = 0; i < nx; i++) n[i] = 1.0;
    return OK;
}
fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t *n) { (void)c; *n = 1; return OK; }
fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t *n) { (void)c; *n = 2; return OK; }
#else
const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[])
{
    (void)c; (void)on; (void)n; (void)cat;
    return OK;
}
fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible,
                              fmi2Boolean loggingOn)
{
    (void)name; (void)guid; (void)res; (void)cb; (void)visible; (void)loggingOn;
    if (type != fmi2ModelExchange) return NULL;
    Ball *b = malloc(sizeof *b);
    if (b) init(b);
    return b;
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stopDef, fmi2Real stop)
{
    (void)tolDef; (void)tol; (void)stopDef; (void)stop;
    ((Ball *)c)->time = start;
    return OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { (void)c; return OK; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return OK; }
fmi2Status fmi2Reset(fmi2Component c) { init(c); return OK; }
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[])
{
    return get(c, vr, n, v);
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[])
{
    return set(c, vr, n, v);
}
fmi2Status fmi2EnterEventMode(fmi2Component c) { (void)c; return OK; }
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info)
{
    info->newDiscreteStatesNeeded = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    update(c, &info->valuesOfContinuousStatesChanged, &info->terminateSimulation,
           &info->nextEventTimeDefined, &info->nextEventTime);
    return OK;
}
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { (void)c; return OK; }
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noPrior,
                                       fmi2Boolean *enter, fmi2Boolean *terminate)
{
    (void)c; (void)noPrior;
    *enter = fmi2False; *terminate = fmi2False;
    return OK;
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) { ((Ball *)c)->time = t; return OK; }
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    if (nx != 2) return ERR;
    ((Ball *)c)->v[0] = x[0]; ((Ball *)c)->v[1] = x[1];
    return OK;
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    if (nx != 2) return ERR;
    x[0] = ((Ball *)c)->v[0]; x[1] = ((Ball *)c)->v[1];
    return OK;
}
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx)
{
    if (nx != 2) return ERR;
    dx[0] = ((Ball *)c)->v[1]; dx[1] = -((Ball *)c)->v[2];
    return OK;
}
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz)
{
    if (nz != 1) return ERR;
    z[0] = ((Ball *)c)->v[0];
    return OK;
}
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real n[], size_t nx)
{
    (void)c;
    for (size_t i = 0; i < nx; i++) n[i] = 1.0;
    return OK;
}
#endif
