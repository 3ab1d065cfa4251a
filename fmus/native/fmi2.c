/* The FMI 2.0 co-simulation interface shared by every native role.
 *
 * The FMI state machine, logging, status handling, get/set of the variables and the FMU
 * state live here once; a role supplies its value references (config.h) and its
 * equations (model.c, through the functions of role.h). Semantics follow the Python FMUs
 * (fmus/slavebase.py):
 *
 * - every function checks the state of the instance against the table of the standard
 *   (FMI 2.0, section 4.2.4: STATE_TABLE below); a call in a state it does not allow is
 *   logged as "fmi2DoStep: not allowed in state initializationMode" and returns fmi2Error;
 * - a function that returns fmi2Error leaves the instance in the state error, in which
 *   only fmi2Reset, fmi2FreeInstance, the getters, the FMU state and fmi2SetDebugLogging
 *   are allowed; after fmi2Fatal (out of memory in fmi2Reset) only fmi2FreeInstance;
 * - parameters are validated (model_setup) lazily: when an output is first read, at
 *   fmi2ExitInitializationMode, or at the first step; an invalid parameter is logged with
 *   its name (status fmi2Error);
 * - model_evaluate gives the outputs from the inputs set last and the state: on a read
 *   after an input was set, always for a feedthrough role (MODEL_FEEDTHROUGH), in
 *   initialization mode for every role;
 * - fmi2DoStep calls model_step with the inputs held over the step; a failed step or a
 *   non-finite output gives fmi2Discard with a log message and the state stepFailed, from
 *   which the FMU cannot step on (fmi2GetBooleanStatus(fmi2Terminated) is true); a step the
 *   role refuses (MODEL_STEP_REFUSED: it cannot be taken at all) gives fmi2Error;
 * - an input that is not a finite number is refused (fmi2Error, its name and value logged)
 *   wherever an output would be computed from it, at fmi2ExitInitializationMode and at
 *   fmi2DoStep (a sampled role's model_step refuses it itself: MODEL_STEP_CHECKS_INPUTS);
 * - errors and discards are always logged, whatever loggingOn says (as the Reference-FMUs
 *   do: logErrors = true); loggingOn switches the other messages.
 *
 * Unlike the Python FMUs, parameters (variability fixed) cannot be set after
 * fmi2ExitInitializationMode (fmi2Error), as the standard says.
 */
#include "fpcontract.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "role.h"
#include "model.h"

/* ------------------------------------------------------------------ the state table */

/* The states of a co-simulation instance (FMI 2.0, figure and table of section 4.2.4),
 * one bit each. stepInProgress and stepCanceled are never entered: steps are synchronous. */
typedef enum {
    STATE_INSTANTIATED = 1 << 0,
    STATE_INITIALIZATION_MODE = 1 << 1,
    STATE_STEP_COMPLETE = 1 << 2,
    STATE_STEP_IN_PROGRESS = 1 << 3,
    STATE_STEP_FAILED = 1 << 4,
    STATE_STEP_CANCELED = 1 << 5,
    STATE_TERMINATED = 1 << 6,
    STATE_ERROR = 1 << 7,
    STATE_FATAL = 1 << 8
} State;

/* the standard's names of the states, for the messages */
static const char *state_name(State s)
{
    switch (s) {
    case STATE_INSTANTIATED: return "instantiated";
    case STATE_INITIALIZATION_MODE: return "initializationMode";
    case STATE_STEP_COMPLETE: return "stepComplete";
    case STATE_STEP_IN_PROGRESS: return "stepInProgress";
    case STATE_STEP_FAILED: return "stepFailed";
    case STATE_STEP_CANCELED: return "stepCanceled";
    case STATE_TERMINATED: return "terminated";
    case STATE_ERROR: return "error";
    case STATE_FATAL: return "fatal";
    }
    return "unknown";
}

/* the slave is initialized: stepComplete, stepInProgress, stepFailed, stepCanceled */
#define SLAVE_INITIALIZED (STATE_STEP_COMPLETE | STATE_STEP_IN_PROGRESS | STATE_STEP_FAILED \
                           | STATE_STEP_CANCELED)
/* every state of an instance but fatal, and but stepInProgress as well */
#define NOT_FATAL (STATE_INSTANTIATED | STATE_INITIALIZATION_MODE | SLAVE_INITIALIZED \
                   | STATE_TERMINATED | STATE_ERROR)
#define AT_REST (NOT_FATAL & ~STATE_STEP_IN_PROGRESS)
/* where the variables can be read: from initialization mode on (the values in error only
 * for debugging) */
#define READABLE (STATE_INITIALIZATION_MODE | (SLAVE_INITIALIZED & ~STATE_STEP_IN_PROGRESS) \
                  | STATE_TERMINATED | STATE_ERROR)
/* where the variables can be set (the causality and variability decide further) */
#define SETTABLE (STATE_INSTANTIATED | STATE_INITIALIZATION_MODE | STATE_STEP_COMPLETE)

/* The states in which each function may be called (FMI 2.0, section 4.2.4: the table of
 * the co-simulation calling sequence). fmi2GetTypesPlatform, fmi2GetVersion and
 * fmi2Instantiate have no instance; fmi2FreeInstance releases one in any state, fatal
 * included (its memory is intact: only freeing it is left). */
enum {
    ALLOWED_fmi2SetDebugLogging = NOT_FATAL,
    ALLOWED_fmi2FreeInstance = NOT_FATAL | STATE_FATAL,
    ALLOWED_fmi2SetupExperiment = STATE_INSTANTIATED,
    ALLOWED_fmi2EnterInitializationMode = STATE_INSTANTIATED,
    ALLOWED_fmi2ExitInitializationMode = STATE_INITIALIZATION_MODE,
    ALLOWED_fmi2Terminate = STATE_STEP_COMPLETE | STATE_STEP_FAILED,
    ALLOWED_fmi2Reset = AT_REST,
    ALLOWED_fmi2GetReal = READABLE,
    ALLOWED_fmi2GetInteger = READABLE,
    ALLOWED_fmi2GetBoolean = READABLE,
    ALLOWED_fmi2GetString = READABLE,
    ALLOWED_fmi2SetReal = SETTABLE,
    ALLOWED_fmi2SetInteger = SETTABLE,
    ALLOWED_fmi2SetBoolean = SETTABLE,
    ALLOWED_fmi2SetString = SETTABLE,
    ALLOWED_fmi2GetFMUstate = AT_REST,
    ALLOWED_fmi2SetFMUstate = AT_REST,
    ALLOWED_fmi2FreeFMUstate = AT_REST,
    ALLOWED_fmi2SerializedFMUstateSize = AT_REST,
    ALLOWED_fmi2SerializeFMUstate = AT_REST,
    ALLOWED_fmi2DeSerializeFMUstate = AT_REST,
    ALLOWED_fmi2GetDirectionalDerivative = READABLE,
    ALLOWED_fmi2SetRealInputDerivatives = SETTABLE,
    ALLOWED_fmi2GetRealOutputDerivatives = READABLE & ~STATE_INITIALIZATION_MODE,
    ALLOWED_fmi2DoStep = STATE_STEP_COMPLETE,
    ALLOWED_fmi2CancelStep = STATE_STEP_IN_PROGRESS,
    ALLOWED_fmi2GetStatus = (SLAVE_INITIALIZED & ~STATE_STEP_CANCELED) | STATE_TERMINATED,
    ALLOWED_fmi2GetRealStatus = ALLOWED_fmi2GetStatus,
    ALLOWED_fmi2GetIntegerStatus = ALLOWED_fmi2GetStatus,
    ALLOWED_fmi2GetBooleanStatus = ALLOWED_fmi2GetStatus,
    ALLOWED_fmi2GetStringStatus = ALLOWED_fmi2GetStatus
};

/* ------------------------------------------------------------------ the instance */

/* one element at least: a role may have no String parameter */
#define N_STRING_SLOTS (N_STRINGS > 0 ? N_STRINGS : 1)

/* What an FMU state holds of an instance besides its Strings and its setup: plain
 * numbers, copied (fmi2GetFMUstate, fmi2SetFMUstate) and serialized as one block, so that
 * a field added here is saved and restored everywhere. */
typedef struct {
    State state;
    double p[N_PARAMS];          /* Real parameters (vr order) */
    double u[N_INPUTS];          /* inputs */
    double y[N_OUTPUTS];         /* outputs */
    ModelState x;                /* the state */
    double time;
    int stale;                   /* an input was set since the outputs were evaluated */
} Values;

/* an FMU state: the values, the Strings, the setup if the parameters were validated */
typedef struct {
    Values v;
    char *s[N_STRING_SLOTS];     /* String parameters (from VR_STRING0) */
    int configured;              /* setup is valid for p and s (slavebase: not _dirty) */
    ModelSetup setup;
} Snapshot;

typedef struct {
    Snapshot now;                /* first: what an FMU state copies */
    char *name;
    fmi2CallbackFunctions cb;
    int logging_on;
} Instance;

/* before fmi2ExitInitializationMode */
#define IN_INIT(c) (((c)->now.v.state & (STATE_INSTANTIATED | STATE_INITIALIZATION_MODE)) != 0)

/* a role that needs to know whether it is in initialization mode is told before each
 * evaluation (role.h: MODEL_TRACKS_INIT) */
#ifdef MODEL_TRACKS_INIT
#define TELL_INIT(c) model_set_init(&(c)->now.v.x, IN_INIT(c))
#else
#define TELL_INIT(c) ((void)0)
#endif

/* ------------------------------------------------------------------ logging */

static void vlog(const fmi2CallbackFunctions *cb, const char *name, int logging_on,
                 fmi2Status status, const char *fmt, va_list ap)
{
    static const char *const CATEGORY[] = {"logAll", "logStatusWarning", "logStatusDiscard",
                                           "logStatusError", "logStatusFatal", "logAll"};
    char msg[2048], esc[4096];
    size_t i, k = 0;
    if (cb == NULL || cb->logger == NULL) return;
    if (status < fmi2Discard && !logging_on) return;     /* errors and discards: always */
    vsnprintf(msg, sizeof msg, fmt, ap);
    /* the logger treats the message as a printf format: escape '%' */
    for (i = 0; msg[i] && k + 2 < sizeof esc; i++) {
        if (msg[i] == '%') esc[k++] = '%';
        esc[k++] = msg[i];
    }
    esc[k] = '\0';
    cb->logger(cb->componentEnvironment, name ? name : MODEL_IDENTIFIER, status,
               CATEGORY[status <= fmi2Pending ? status : fmi2Pending], esc);
}

/* enter the state error (fatal stays fatal) */
static void enter_error(Instance *c)
{
    if (c->now.v.state != STATE_FATAL) c->now.v.state = STATE_ERROR;
}

/* log an error, enter the state error; fmi2Error */
static fmi2Status fail(Instance *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog(&c->cb, c->name, c->logging_on, fmi2Error, fmt, ap);
    va_end(ap);
    enter_error(c);
    return fmi2Error;
}

/* log a discarded step, enter the state stepFailed; fmi2Discard */
static fmi2Status discard(Instance *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog(&c->cb, c->name, c->logging_on, fmi2Error, fmt, ap);
    va_end(ap);
    c->now.v.state = STATE_STEP_FAILED;
    return fmi2Discard;
}

/* 1 if the state of c is one of allowed; else log the refusal, naming the function */
static int allowed(Instance *c, int allowed_states, const char *fn)
{
    if (c->now.v.state & allowed_states) return 1;
    {
        State was = c->now.v.state;
        fail(c, "%s: not allowed in state %s", fn, state_name(was));
    }
    return 0;
}

/* The entry of every function of an instance (its argument `comp`): the instance `c`,
 * NULL refused, the state checked against the table (ALLOWED_<function>). The function's
 * name in messages is __func__. */
#define BEGIN_FUNCTION(F) \
    Instance *c = (Instance *)comp; \
    if (c == NULL) return fmi2Error; \
    if (!allowed(c, ALLOWED_##F, __func__)) return fmi2Error

/* an argument that must not be NULL */
#define NOT_NULL(p) do { \
        if ((p) == NULL) return fail(c, "%s: argument %s must not be NULL", __func__, #p); \
    } while (0)

/* an array argument of n elements: NULL only if n is 0 */
#define ARRAY(p, n) do { \
        if ((n) > 0 && (p) == NULL) \
            return fail(c, "%s: argument %s must not be NULL", __func__, #p); \
    } while (0)

/* ------------------------------------------------------------------ model glue */

static char *dup_string(const char *s)
{
    size_t n = strlen(s ? s : "");
    char *d = (char *)malloc(n + 1);
    if (d) memcpy(d, s ? s : "", n + 1);
    return d;
}

static void release(Snapshot *s)
{
    if (s->configured) model_release(&s->setup);
    s->configured = 0;
}

static void unconfigure(Instance *c) { release(&c->now); }

/* the defaults of a fresh instance (the Strings are set by the caller) */
static void defaults(Instance *c)
{
    Values *v = &c->now.v;
    int i;
    for (i = 0; i < N_PARAMS; i++) v->p[i] = MODEL_PARAMS[i].start;
    for (i = 0; i < N_INPUTS; i++) v->u[i] = MODEL_INPUT_START[i];
    for (i = 0; i < N_OUTPUTS; i++) v->y[i] = 0.0;
    memset(&v->x, 0, sizeof v->x);
    v->time = 0.0;
    v->stale = 1;
    v->state = STATE_INSTANTIATED;
    unconfigure(c);
}

static void free_strings(char *s[N_STRING_SLOTS])
{
    int i;
    for (i = 0; i < N_STRINGS; i++) {
        free(s[i]);
        s[i] = NULL;
    }
}

/* the Strings of src (NULL: empty ones) into dst, duplicated; 0: ok, -1: out of memory
 * (dst unchanged) */
static int copy_strings(char *dst[N_STRING_SLOTS], char *const src[N_STRING_SLOTS])
{
    char *tmp[N_STRING_SLOTS] = {NULL};
    int i;
    for (i = 0; i < N_STRINGS; i++) {
        tmp[i] = dup_string(src ? src[i] : "");
        if (tmp[i] == NULL) {
            free_strings(tmp);
            return -1;
        }
    }
    free_strings(dst);
    for (i = 0; i < N_STRINGS; i++) dst[i] = tmp[i];
    return 0;
}

/* validate and set up once the parameters are known (slavebase._configure): the initial
 * state and outputs */
static int configure(Instance *c)
{
    Snapshot *n = &c->now;
    char msg[1024];
    if (n->configured) return 0;
    if (model_setup(&n->setup, n->v.p, (const char *const *)n->s, msg, sizeof msg)) {
        fail(c, "%s '%s': invalid parameters: %s", MODEL_IDENTIFIER, c->name, msg);
        return 1;
    }
    n->configured = 1;
    model_configure(&n->setup, n->v.time, n->v.u, &n->v.x, n->v.y);
    return 0;
}

/* slavebase._bad_input: the first input that is not a finite number, in words in msg;
 * 0 if every input is finite */
static int bad_input(const Instance *c, char *msg, size_t len)
{
    char v[40];
    int i;
    for (i = 0; i < N_INPUTS; i++)
        if (!isfinite(c->now.v.u[i])) {
            fmu_repr(c->now.v.u[i], v, sizeof v);
            fmu_say(msg, len, "input %s = %s is not a finite number", MODEL_INPUT_NAMES[i], v);
            return 1;
        }
    return 0;
}

/* slavebase._refresh: configure if parameters changed; the outputs from the inputs if an
 * input was set (a feedthrough role, or initialization mode) */
static int refresh(Instance *c)
{
    Values *v = &c->now.v;
    char msg[1024];
    if (configure(c)) return 1;
    if (v->stale && (MODEL_FEEDTHROUGH || IN_INIT(c))) {
        if (bad_input(c, msg, sizeof msg)) {
            fail(c, "%s '%s': %s", MODEL_IDENTIFIER, c->name, msg);
            return 1;
        }
        TELL_INIT(c);
        if (model_evaluate(&c->now.setup, v->time, v->u, &v->x, v->y, msg, sizeof msg)) {
            fail(c, "%s '%s': %s", MODEL_IDENTIFIER, c->name, msg);
            return 1;
        }
        v->stale = 0;
    }
    return 0;
}

/* ------------------------------------------------------------------ common functions */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    BEGIN_FUNCTION(fmi2SetDebugLogging);
    (void)nCategories;
    (void)categories;
    c->logging_on = loggingOn ? 1 : 0;
    return fmi2OK;
}

static void early_error(const fmi2CallbackFunctions *functions, fmi2String instanceName,
                        const char *msg)
{
    if (functions && functions->logger)
        functions->logger(functions->componentEnvironment, instanceName ? instanceName : "",
                          fmi2Error, "logStatusError", msg);
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn)
{
    Instance *c;
    (void)fmuResourceLocation;
    (void)visible;
    if (fmuType != fmi2CoSimulation) {
        early_error(functions, instanceName, MODEL_IDENTIFIER " supports co-simulation only");
        return NULL;
    }
    if (fmuGUID == NULL || strcmp(fmuGUID, MODEL_GUID) != 0) {
        early_error(functions, instanceName,
                    MODEL_IDENTIFIER ": wrong GUID (expected " MODEL_GUID ")");
        return NULL;
    }
    c = (Instance *)calloc(1, sizeof *c);
    if (c == NULL) return NULL;
    c->name = dup_string(instanceName);
    if (c->name == NULL || copy_strings(c->now.s, NULL)) {
        free(c->name);
        free(c);
        return NULL;
    }
    if (functions) c->cb = *functions;
    c->logging_on = loggingOn ? 1 : 0;
    defaults(c);
    return c;
}

void fmi2FreeInstance(fmi2Component comp)
{
    Instance *c = (Instance *)comp;
    if (c == NULL || !allowed(c, ALLOWED_fmi2FreeInstance, __func__)) return;
    unconfigure(c);
    free(c->name);
    free_strings(c->now.s);
    free(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    BEGIN_FUNCTION(fmi2SetupExperiment);
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    c->now.v.time = startTime;          /* no output can have been read before */
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp)
{
    BEGIN_FUNCTION(fmi2EnterInitializationMode);
    c->now.v.state = STATE_INITIALIZATION_MODE;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp)
{
    char msg[1024];
    BEGIN_FUNCTION(fmi2ExitInitializationMode);
    if (refresh(c)) return fmi2Error;
    if (bad_input(c, msg, sizeof msg))          /* a start value no output read has used */
        return fail(c, "%s '%s': %s", MODEL_IDENTIFIER, c->name, msg);
    c->now.v.state = STATE_STEP_COMPLETE;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp)
{
    BEGIN_FUNCTION(fmi2Terminate);
    c->now.v.state = STATE_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp)
{
    BEGIN_FUNCTION(fmi2Reset);
    if (copy_strings(c->now.s, NULL)) {
        c->now.v.state = STATE_FATAL;
        return fmi2Fatal;
    }
    defaults(c);
    return fmi2OK;
}

/* ------------------------------------------------------------------ get / set */

static int is_param(fmi2ValueReference r) { return r < N_PARAMS; }
static int is_calculated(fmi2ValueReference r)
{
#if N_CALCULATED > 0
    return r >= VR_CALCULATED0 && r < VR_CALCULATED0 + N_CALCULATED;
#else
    (void)r;
    return 0;
#endif
}
/* the index in u of the input r, -1 if r is none (role.h: the inputs from VR_INPUT0, the
 * last N_INPUTS_TAIL from VR_INPUT_TAIL) */
static long input_index(fmi2ValueReference r)
{
    if (r >= VR_INPUT0 && r < VR_INPUT0 + (N_INPUTS - N_INPUTS_TAIL)) return (long)(r - VR_INPUT0);
#if N_INPUTS_TAIL > 0
    if (r >= VR_INPUT_TAIL && r < VR_INPUT_TAIL + N_INPUTS_TAIL)
        return (long)(N_INPUTS - N_INPUTS_TAIL) + (long)(r - VR_INPUT_TAIL);
#endif
    return -1;
}
/* the index in y of the output r, -1 if r is none */
static long output_index(fmi2ValueReference r)
{
    if (r >= VR_OUTPUT0 && r < VR_OUTPUT0 + (N_OUTPUTS - N_OUTPUTS_TAIL))
        return (long)(r - VR_OUTPUT0);
#if N_OUTPUTS_TAIL > 0
    if (r >= VR_OUTPUT_TAIL && r < VR_OUTPUT_TAIL + N_OUTPUTS_TAIL)
        return (long)(N_OUTPUTS - N_OUTPUTS_TAIL) + (long)(r - VR_OUTPUT_TAIL);
#endif
    return -1;
}
static int is_string(fmi2ValueReference r)
{
#if N_STRINGS > 0
    return r >= VR_STRING0 && r < VR_STRING0 + N_STRINGS;
#else
    (void)r;
    return 0;
#endif
}

/* a parameter (variability fixed) can be set until fmi2ExitInitializationMode */
static int settable_param(Instance *c, const char *fn, const char *name)
{
    if (IN_INIT(c)) return 1;
    fail(c, "%s: parameter %s has variability fixed: it can only be set before "
         "fmi2ExitInitializationMode", fn, name);
    return 0;
}

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[])
{
    Values *v;
    size_t i;
    int refreshed = 0;
    BEGIN_FUNCTION(fmi2GetReal);
    ARRAY(vr, nvr);
    ARRAY(value, nvr);
    v = &c->now.v;
    for (i = 0; i < nvr; i++) {
        fmi2ValueReference r = vr[i];
        if (is_param(r)) {
            value[i] = v->p[r];
        } else if (is_calculated(r)) {
#if N_CALCULATED > 0
            double calc[N_CALCULATED];
            if (configure(c)) return fmi2Error;
            model_calculated(&c->now.setup, calc);
            value[i] = calc[r - VR_CALCULATED0];
#endif
        } else if (input_index(r) >= 0) {
            value[i] = v->u[input_index(r)];
        } else if (output_index(r) >= 0) {
            if (!refreshed) {
                if (refresh(c)) return fmi2Error;
                refreshed = 1;
            }
            value[i] = v->y[output_index(r)];
        } else {
            return fail(c, "%s: unknown value reference %u", __func__, r);
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[])
{
    Values *v;
    size_t i;
    BEGIN_FUNCTION(fmi2SetReal);
    ARRAY(vr, nvr);
    ARRAY(value, nvr);
    v = &c->now.v;
    for (i = 0; i < nvr; i++) {
        fmi2ValueReference r = vr[i];
        if (is_param(r)) {
            if (!settable_param(c, __func__, MODEL_PARAMS[r].name)) return fmi2Error;
            if (v->p[r] != value[i] || isnan(value[i])) {
                v->p[r] = value[i];
                unconfigure(c);
            }
        } else if (input_index(r) >= 0) {
            v->u[input_index(r)] = value[i];
            v->stale = 1;
        } else if (is_calculated(r)) {
#if N_CALCULATED > 0
            return fail(c, "%s: value reference %u is the calculated parameter %s: it "
                        "cannot be set", __func__, r, MODEL_CALCULATED_NAMES[r - VR_CALCULATED0]);
#endif
        } else if (output_index(r) >= 0) {
            return fail(c, "%s: value reference %u is the output %s: it cannot be set",
                        __func__, r, MODEL_OUTPUT_NAMES[output_index(r)]);
        } else {
            return fail(c, "%s: unknown value reference %u", __func__, r);
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[])
{
    size_t i;
    BEGIN_FUNCTION(fmi2GetString);
    ARRAY(vr, nvr);
    ARRAY(value, nvr);
    for (i = 0; i < nvr; i++) {
        if (!is_string(vr[i])) return fail(c, "%s: unknown value reference %u", __func__, vr[i]);
        value[i] = c->now.s[vr[i] - VR_STRING0];
    }
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[])
{
    size_t i;
    BEGIN_FUNCTION(fmi2SetString);
    ARRAY(vr, nvr);
    ARRAY(value, nvr);
    for (i = 0; i < nvr; i++) {
        char *s;
        size_t j;
        if (!is_string(vr[i])) return fail(c, "%s: unknown value reference %u", __func__, vr[i]);
        j = vr[i] - VR_STRING0;
#if N_STRINGS > 0
        if (!settable_param(c, __func__, MODEL_STRING_NAMES[j])) return fmi2Error;
#endif
        s = dup_string(value[i]);
        if (s == NULL) return fail(c, "%s: out of memory", __func__);
        free(c->now.s[j]);
        c->now.s[j] = s;
        unconfigure(c);
    }
    return fmi2OK;
}

/* the roles have no Integer and no Boolean variable: nothing to get or set */
#define NO_VARIABLES(F, T) \
    fmi2Status F(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, T value[]) \
    { \
        BEGIN_FUNCTION(F); \
        (void)vr; (void)value; \
        if (nvr == 0) return fmi2OK; \
        return fail(c, "%s: the FMU has no variables of this type", __func__); \
    }
NO_VARIABLES(fmi2GetInteger, fmi2Integer)
NO_VARIABLES(fmi2GetBoolean, fmi2Boolean)
NO_VARIABLES(fmi2SetInteger, const fmi2Integer)
NO_VARIABLES(fmi2SetBoolean, const fmi2Boolean)

/* ------------------------------------------------------------------ FMU state */

static void free_snapshot(Snapshot *s)
{
    if (s == NULL) return;
    release(s);
    free_strings(s->s);
    free(s);
}

/* src into dst (the values, the Strings, the setup through model_copy); 0: ok, -1: out of
 * memory (dst's Strings and values unchanged, its setup released) */
static int copy_snapshot(Snapshot *dst, const Snapshot *src)
{
    if (copy_strings(dst->s, src->s)) return -1;
    release(dst);
    memcpy(&dst->v, &src->v, sizeof dst->v);
    /* copied in place: a setup may point into itself */
    if (src->configured) {
        if (model_copy(&dst->setup, &src->setup)) return -1;
        dst->configured = 1;
    }
    return 0;
}

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *state)
{
    Snapshot *s;
    BEGIN_FUNCTION(fmi2GetFMUstate);
    NOT_NULL(state);
    s = (Snapshot *)calloc(1, sizeof *s);
    if (s == NULL || copy_snapshot(s, &c->now)) {
        free_snapshot(s);
        return fail(c, "%s: out of memory", __func__);
    }
    if (*state) free_snapshot((Snapshot *)*state);
    *state = s;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state)
{
    BEGIN_FUNCTION(fmi2SetFMUstate);
    NOT_NULL(state);
    if (copy_snapshot(&c->now, (const Snapshot *)state)) return fail(c, "%s: out of memory", __func__);
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *state)
{
    BEGIN_FUNCTION(fmi2FreeFMUstate);
    if (state == NULL) return fmi2OK;
    free_snapshot((Snapshot *)*state);
    *state = NULL;
    return fmi2OK;
}

/* Serialized form: a header (a tag, the values as one block, whether the parameters were
 * validated), then the Strings, each NUL-terminated. The setup is built again from the
 * parameters on deserialization (a table read again). */
#define STATE_MAGIC "deburr-" MODEL_IDENTIFIER "-state-2"
typedef struct {
    char magic[48];
    Values v;
    int configured;
    size_t strings_len;          /* bytes of the Strings, NULs included */
} Header;

static size_t strings_len(char *const s[N_STRING_SLOTS])
{
    size_t n = 0;
    int i;
    for (i = 0; i < N_STRINGS; i++) n += strlen(s[i]) + 1;
    return n;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate state, size_t *size)
{
    BEGIN_FUNCTION(fmi2SerializedFMUstateSize);
    NOT_NULL(state);
    NOT_NULL(size);
    *size = sizeof(Header) + strings_len(((Snapshot *)state)->s);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate state, fmi2Byte bytes[],
                                 size_t size)
{
    Snapshot *s = (Snapshot *)state;
    Header hd;
    size_t k;
    int i;
    BEGIN_FUNCTION(fmi2SerializeFMUstate);
    NOT_NULL(state);
    NOT_NULL(bytes);
    if (size < sizeof hd + strings_len(s->s)) return fail(c, "%s: buffer too small", __func__);
    memset(&hd, 0, sizeof hd);
    strncpy(hd.magic, STATE_MAGIC, sizeof hd.magic - 1);
    memcpy(&hd.v, &s->v, sizeof hd.v);
    hd.configured = s->configured;
    hd.strings_len = strings_len(s->s);
    memcpy(bytes, &hd, sizeof hd);
    k = sizeof hd;
    for (i = 0; i < N_STRINGS; i++) {
        size_t n = strlen(s->s[i]) + 1;
        memcpy(bytes + k, s->s[i], n);
        k += n;
    }
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte bytes[], size_t size,
                                   fmi2FMUstate *state)
{
    Snapshot *s;
    Header hd;
    char msg[1024];
    size_t k;
    int i;
    BEGIN_FUNCTION(fmi2DeSerializeFMUstate);
    NOT_NULL(bytes);
    NOT_NULL(state);
    if (size < sizeof hd) return fail(c, "%s: not a " MODEL_IDENTIFIER " state", __func__);
    memcpy(&hd, bytes, sizeof hd);
    if (strncmp(hd.magic, STATE_MAGIC, sizeof hd.magic) != 0 || hd.strings_len > size - sizeof hd
        || (N_STRINGS > 0 && bytes[sizeof hd + hd.strings_len - 1] != '\0'))
        return fail(c, "%s: not a " MODEL_IDENTIFIER " state", __func__);
    s = (Snapshot *)calloc(1, sizeof *s);
    if (s == NULL) return fail(c, "%s: out of memory", __func__);
    memcpy(&s->v, &hd.v, sizeof s->v);
    for (i = 0, k = sizeof hd; i < N_STRINGS; i++) {
        if (k >= sizeof hd + hd.strings_len) {
            free_snapshot(s);
            return fail(c, "%s: not a " MODEL_IDENTIFIER " state", __func__);
        }
        s->s[i] = dup_string(bytes + k);
        if (s->s[i] == NULL) {
            free_snapshot(s);
            return fail(c, "%s: out of memory", __func__);
        }
        k += strlen(s->s[i]) + 1;
    }
    if (hd.configured) {
        if (model_setup(&s->setup, s->v.p, (const char *const *)s->s, msg, sizeof msg)) {
            free_snapshot(s);
            return fail(c, "%s: %s", __func__, msg);
        }
        s->configured = 1;
    }
    if (*state) free_snapshot((Snapshot *)*state);
    *state = s;
    return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[], fmi2Real dvUnknown[])
{
    BEGIN_FUNCTION(fmi2GetDirectionalDerivative);
    (void)vUnknown_ref; (void)nUnknown; (void)vKnown_ref; (void)nKnown; (void)dvKnown; (void)dvUnknown;
    return fail(c, "%s: not provided (providesDirectionalDerivative = false)", __func__);
}

/* ------------------------------------------------------------------ co-simulation */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    BEGIN_FUNCTION(fmi2SetRealInputDerivatives);
    (void)vr; (void)order; (void)value;
    if (nvr == 0) return fmi2OK;
    return fail(c, "%s: canInterpolateInputs = false", __func__);
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    BEGIN_FUNCTION(fmi2GetRealOutputDerivatives);
    (void)vr; (void)order; (void)value;
    if (nvr == 0) return fmi2OK;
    return fail(c, "%s: maxOutputDerivativeOrder = 0", __func__);
}

/* Python's repr of the time t, in buf (for the messages) */
static const char *repr_time(double t, char buf[40])
{
    fmu_repr(t, buf, 40);
    return buf;
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    const double t0 = currentCommunicationPoint;
    Values *v;
    char msg[1024], t[40];
    int i, rc, bad;
    BEGIN_FUNCTION(fmi2DoStep);
    (void)noSetFMUStatePriorToCurrentPoint;
    if (configure(c)) return fmi2Error;
    v = &c->now.v;
    bad = bad_input(c, msg, sizeof msg);
#ifndef MODEL_STEP_CHECKS_INPUTS
    if (bad)                                    /* the step cannot be taken at all */
        return fail(c, "%s '%s' cannot step at t = %s s: %s", MODEL_IDENTIFIER, c->name,
                    repr_time(t0, t), msg);
#endif
    /* a feedthrough role's outputs at the start of the step, as a host reading them sees
     * (not from an input that is not finite: model_step refuses the step) */
    if (MODEL_FEEDTHROUGH && v->stale && !bad) {
        TELL_INIT(c);
        if (model_evaluate(&c->now.setup, v->time, v->u, &v->x, v->y, msg, sizeof msg))
            return discard(c, "%s '%s' failed at t = %s s: %s", MODEL_IDENTIFIER, c->name,
                           repr_time(t0, t), msg);
    }
    rc = model_step(&c->now.setup, t0, communicationStepSize, v->u, &v->x, v->y, msg,
                    sizeof msg);
    if (rc == MODEL_STEP_REFUSED)
        return fail(c, "%s '%s' failed at t = %s s: %s", MODEL_IDENTIFIER, c->name,
                    repr_time(t0, t), msg);
    if (rc)
        return discard(c, "%s '%s' failed at t = %s s: %s", MODEL_IDENTIFIER, c->name,
                       repr_time(t0, t), msg);
    v->stale = MODEL_REEVALUATE_AFTER_STEP;
    v->time = t0 + communicationStepSize;
    for (i = 0; i < N_OUTPUTS; i++)
        if (!isfinite(v->y[i]))
            return discard(c, "%s '%s': output %s is not finite at t = %s s", MODEL_IDENTIFIER,
                           c->name, MODEL_OUTPUT_NAMES[i], repr_time(v->time, t));
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component comp)
{
    BEGIN_FUNCTION(fmi2CancelStep);     /* never in progress: steps are synchronous */
    return fail(c, "%s: steps are not asynchronous", __func__);
}

fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Status *value)
{
    BEGIN_FUNCTION(fmi2GetStatus);
    (void)s; (void)value;
    return fail(c, "%s: steps are not asynchronous", __func__);
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *value)
{
    BEGIN_FUNCTION(fmi2GetRealStatus);
    NOT_NULL(value);
    if (s != fmi2LastSuccessfulTime) return fail(c, "%s: only fmi2LastSuccessfulTime", __func__);
    *value = c->now.v.time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Integer *value)
{
    BEGIN_FUNCTION(fmi2GetIntegerStatus);
    (void)s; (void)value;
    return fail(c, "%s: no integer status", __func__);
}

fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Boolean *value)
{
    BEGIN_FUNCTION(fmi2GetBooleanStatus);
    NOT_NULL(value);
    if (s != fmi2Terminated) return fail(c, "%s: only fmi2Terminated", __func__);
    /* after a discarded step the FMU cannot go on (a host such as fmpy then stops) */
    *value = c->now.v.state == STATE_STEP_FAILED ? fmi2True : fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind s, fmi2String *value)
{
    BEGIN_FUNCTION(fmi2GetStringStatus);
    (void)s; (void)value;
    return fail(c, "%s: no string status", __func__);
}
