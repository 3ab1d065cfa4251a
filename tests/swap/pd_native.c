/* The tutorial's PD/PI controller (docs/swap.md) as a native (C) co-simulation FMU, built
 * by tests/swap/native_pd.py (cc), not shipped. The same law, operation for operation:
 * the rigid arm's tip, PI force control normal to the straight edge x1 = L, PD position
 * control along it; the torque computed at each step's start and held over the step.
 * Value references: parameters 0-8, inputs 9-25, outputs tau[1], tau[2] 26-27. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

enum { L1, L2, EDGE_L, LAMBDA_D, K_F, K_I, D_N, K_T, D_T, N_PAR };
enum { Q1 = N_PAR, Q2, W1, W2, QF1, QF2, QF3, QF4, DQF1, DQF2, DQF3, DQF4,
       LAMBDA, F_T, R_TD, DR_TD, DDR_TD, TAU1, TAU2, N_VARS };
static const double DEFAULTS[N_PAR] = {0.6, 0.6, 0.85, 2.0, 0.5, 5.0, 20.0, 400.0, 40.0};

typedef struct { double v[N_VARS]; double integral; } Inst;

static void control(Inst *i, double h) {
    double *v = i->v;
    double s1 = sin(v[Q1]), c1 = cos(v[Q1]);
    double s12 = sin(v[Q1] + v[Q2]), c12 = cos(v[Q1] + v[Q2]);
    /* rigid-arm tip position along the edge, the Jacobian and the tip velocity */
    double x2 = v[L1] * s1 + v[L2] * s12;
    double J00 = -v[L1] * s1 - v[L2] * s12, J01 = -v[L2] * s12;
    double J10 = v[L1] * c1 + v[L2] * c12, J11 = v[L2] * c12;
    double v1 = J00 * v[W1] + J01 * v[W2], v2 = J10 * v[W1] + J11 * v[W2];
    /* normal (x1, into the workpiece): force PI plus damping */
    double e_f = v[LAMBDA_D] - v[LAMBDA];
    i->integral += e_f * h;
    double F1 = v[LAMBDA_D] + v[K_F] * e_f + v[K_I] * i->integral - v[D_N] * v1;
    /* tangential (x2, along the edge): PD on the reference, the cutting force cancelled */
    double F2 = v[K_T] * (v[R_TD] - x2) + v[D_T] * (v[DR_TD] - v2) + v[F_T];
    v[TAU1] = J00 * F1 + J10 * F2;
    v[TAU2] = J01 * F1 + J11 * F2;
}

#define OK_STUB(f, ...) fmi2Status f(__VA_ARGS__) { return fmi2OK; }
#define ERR_STUB(f, ...) fmi2Status f(__VA_ARGS__) { return fmi2Error; }

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }
OK_STUB(fmi2SetDebugLogging, fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[])

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions *cb, fmi2Boolean vis, fmi2Boolean log) {
    Inst *i = (Inst *)calloc(1, sizeof(Inst));
    memcpy(i->v, DEFAULTS, sizeof DEFAULTS);
    return i;
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
OK_STUB(fmi2SetupExperiment, fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real t0,
        fmi2Boolean sd, fmi2Real t1)
OK_STUB(fmi2EnterInitializationMode, fmi2Component c)
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { control((Inst *)c, 0.0); return fmi2OK; }
OK_STUB(fmi2Terminate, fmi2Component c)
ERR_STUB(fmi2Reset, fmi2Component c)

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    for (size_t k = 0; k < n; k++) {
        if (vr[k] >= N_VARS) return fmi2Error;
        v[k] = ((Inst *)c)->v[vr[k]];
    }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                       const fmi2Real v[]) {
    for (size_t k = 0; k < n; k++) {
        if (vr[k] >= TAU1) return fmi2Error;
        ((Inst *)c)->v[vr[k]] = v[k];
    }
    return fmi2OK;
}
ERR_STUB(fmi2GetInteger, fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[])
ERR_STUB(fmi2GetBoolean, fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[])
ERR_STUB(fmi2GetString, fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[])
ERR_STUB(fmi2SetInteger, fmi2Component c, const fmi2ValueReference vr[], size_t n,
         const fmi2Integer v[])
ERR_STUB(fmi2SetBoolean, fmi2Component c, const fmi2ValueReference vr[], size_t n,
         const fmi2Boolean v[])
ERR_STUB(fmi2SetString, fmi2Component c, const fmi2ValueReference vr[], size_t n,
         const fmi2String v[])
ERR_STUB(fmi2GetFMUstate, fmi2Component c, fmi2FMUstate *s)
ERR_STUB(fmi2SetFMUstate, fmi2Component c, fmi2FMUstate s)
ERR_STUB(fmi2FreeFMUstate, fmi2Component c, fmi2FMUstate *s)
ERR_STUB(fmi2SerializedFMUstateSize, fmi2Component c, fmi2FMUstate s, size_t *n)
ERR_STUB(fmi2SerializeFMUstate, fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n)
ERR_STUB(fmi2DeSerializeFMUstate, fmi2Component c, const fmi2Byte b[], size_t n,
         fmi2FMUstate *s)
ERR_STUB(fmi2GetDirectionalDerivative, fmi2Component c, const fmi2ValueReference u[], size_t nu,
         const fmi2ValueReference z[], size_t nz, const fmi2Real dv[], fmi2Real dz[])
ERR_STUB(fmi2SetRealInputDerivatives, fmi2Component c, const fmi2ValueReference vr[], size_t n,
         const fmi2Integer o[], const fmi2Real v[])
ERR_STUB(fmi2GetRealOutputDerivatives, fmi2Component c, const fmi2ValueReference vr[], size_t n,
         const fmi2Integer o[], fmi2Real v[])

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSet) {
    control((Inst *)c, h);
    return fmi2OK;
}
ERR_STUB(fmi2CancelStep, fmi2Component c)
ERR_STUB(fmi2GetStatus, fmi2Component c, const fmi2StatusKind s, fmi2Status *v)
ERR_STUB(fmi2GetRealStatus, fmi2Component c, const fmi2StatusKind s, fmi2Real *v)
ERR_STUB(fmi2GetIntegerStatus, fmi2Component c, const fmi2StatusKind s, fmi2Integer *v)
ERR_STUB(fmi2GetBooleanStatus, fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v)
ERR_STUB(fmi2GetStringStatus, fmi2Component c, const fmi2StatusKind s, fmi2String *v)
