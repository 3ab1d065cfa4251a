/* The FMI 2.0 co-simulation interface shared by every native role.
 *
 * The FMI state machine, logging, status handling, get/set of the variables and the FMU
 * state live here once; a role supplies its value references (config.h) and its
 * equations (model.c, through the functions of role.h). Semantics follow the Python FMUs
 * (fmus/slavebase.py):
 *
 * - parameters are validated (model_setup) lazily: when an output is first read, at
 *   fmi2ExitInitializationMode, or at the first step; an invalid parameter is logged with
 *   its name (status fmi2Error);
 * - model_evaluate gives the outputs from the inputs set last and the state: on a read
 *   after an input was set, always for a feedthrough role (MODEL_FEEDTHROUGH), in
 *   initialization mode for every role;
 * - fmi2DoStep calls model_step with the inputs held over the step; a failed step or a
 *   non-finite output gives fmi2Discard with a log message, after which the FMU reports
 *   fmi2Terminated (it cannot go on from there); a step the role refuses
 *   (MODEL_STEP_REFUSED: it cannot be taken at all) gives fmi2Error and the error state;
 * - an input that is not a finite number is refused (fmi2Error, its name and value logged)
 *   wherever an output would be computed from it, at fmi2ExitInitializationMode and at
 *   fmi2DoStep (a sampled role's model_step refuses it itself: MODEL_STEP_CHECKS_INPUTS);
 * - errors and discards are always logged, whatever loggingOn says (as the Reference-FMUs
 *   do: logErrors = true); loggingOn switches the other messages.
 *
 * Unlike the Python FMUs, parameters (variability fixed) cannot be set after
 * fmi2ExitInitializationMode (fmi2Error), as the standard says.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "role.h"
#include "model.h"

typedef enum { M_INSTANTIATED, M_INIT, M_STEP, M_TERMINATED, M_ERROR } Mode;

/* one element at least: a role may have no String parameter */
#define N_STRING_SLOTS (N_STRINGS > 0 ? N_STRINGS : 1)

typedef struct {
    char *name;
    fmi2CallbackFunctions cb;
    int logging_on;
    Mode mode;
    double p[N_PARAMS];          /* Real parameters (vr order) */
    char *s[N_STRING_SLOTS];     /* String parameters (from VR_STRING0) */
    double u[N_INPUTS];          /* inputs */
    double y[N_OUTPUTS];         /* outputs */
    ModelState x;                /* the state */
    double time;
    int configured;              /* setup is valid for p and s (slavebase: not _dirty) */
    int stale;                   /* an input was set since the outputs were evaluated */
    int in_init;                 /* before fmi2ExitInitializationMode */
    int terminated;              /* a step was discarded: the FMU cannot go on */
    ModelSetup setup;
} Instance;

/* a role that needs to know whether it is in initialization mode is told before each
 * evaluation (role.h: MODEL_TRACKS_INIT) */
#ifdef MODEL_TRACKS_INIT
#define TELL_INIT(c) model_set_init(&(c)->x, (c)->in_init)
#else
#define TELL_INIT(c) ((void)0)
#endif

/* ------------------------------------------------------------------ logging */

static void vlog(const fmi2CallbackFunctions *cb, const char *name, int logging_on,
                 fmi2Status status, const char *category, const char *fmt, va_list ap)
{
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
    cb->logger(cb->componentEnvironment, name ? name : MODEL_IDENTIFIER, status, category, esc);
}

static void logf_(Instance *c, fmi2Status status, const char *fmt, ...)
{
    const char *cat = status == fmi2OK ? "logAll" : status == fmi2Warning ? "logStatusWarning"
        : status == fmi2Discard ? "logStatusDiscard" : status == fmi2Error ? "logStatusError"
        : "logStatusFatal";
    va_list ap;
    va_start(ap, fmt);
    vlog(&c->cb, c->name, c->logging_on, status, cat, fmt, ap);
    va_end(ap);
}

static fmi2Status fail(Instance *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog(&c->cb, c->name, c->logging_on, fmi2Error, "logStatusError", fmt, ap);
    va_end(ap);
    return fmi2Error;
}

static int wrong_mode(Instance *c, const char *fn, int allowed)
{
    if (allowed & (1 << c->mode)) return 0;
    fail(c, "%s: not allowed in the current state of the FMU", fn);
    return 1;
}

#define IN_MODES(...) (mode_bits(__VA_ARGS__, -1))
static int mode_bits(int first, ...)
{
    int bits = 0, m = first;
    va_list ap;
    va_start(ap, first);
    while (m >= 0) {
        bits |= 1 << m;
        m = va_arg(ap, int);
    }
    va_end(ap);
    return bits;
}

/* ------------------------------------------------------------------ model glue */

static char *dup_string(const char *s)
{
    size_t n = strlen(s ? s : "");
    char *d = (char *)malloc(n + 1);
    if (d) memcpy(d, s ? s : "", n + 1);
    return d;
}

static void unconfigure(Instance *c)
{
    if (c->configured) model_release(&c->setup);
    c->configured = 0;
}

/* the defaults of a fresh instance (the Strings are set by the caller) */
static void defaults(Instance *c)
{
    int i;
    for (i = 0; i < N_PARAMS; i++) c->p[i] = MODEL_PARAMS[i].start;
    for (i = 0; i < N_INPUTS; i++) c->u[i] = MODEL_INPUT_START[i];
    for (i = 0; i < N_OUTPUTS; i++) c->y[i] = 0.0;
    memset(&c->x, 0, sizeof c->x);
    c->time = 0.0;
    c->stale = 1;
    c->in_init = 1;
    c->terminated = 0;
    unconfigure(c);
}

/* empty Strings (their default); 0: ok, -1: out of memory */
static int empty_strings(char *s[N_STRING_SLOTS])
{
    int i;
    for (i = 0; i < N_STRINGS; i++) {
        char *e = dup_string("");
        if (e == NULL) return -1;
        free(s[i]);
        s[i] = e;
    }
    return 0;
}

static void free_strings(char *s[N_STRING_SLOTS])
{
    int i;
    for (i = 0; i < N_STRINGS; i++) {
        free(s[i]);
        s[i] = NULL;
    }
}

/* validate and set up once the parameters are known (slavebase._configure): the initial
 * state and outputs */
static int configure(Instance *c)
{
    char msg[1024];
    if (c->configured) return 0;
    if (model_setup(&c->setup, c->p, (const char *const *)c->s, msg, sizeof msg)) {
        fail(c, "%s '%s': invalid parameters: %s", MODEL_IDENTIFIER, c->name, msg);
        return 1;
    }
    c->configured = 1;
    model_configure(&c->setup, c->time, c->u, &c->x, c->y);
    return 0;
}

/* slavebase._bad_input: the first input that is not a finite number, in words in msg;
 * 0 if every input is finite */
static int bad_input(const Instance *c, char *msg, size_t len)
{
    char v[40];
    int i;
    for (i = 0; i < N_INPUTS; i++)
        if (!isfinite(c->u[i])) {
            fmu_repr(c->u[i], v, sizeof v);
            fmu_say(msg, len, "input %s = %s is not a finite number", MODEL_INPUT_NAMES[i], v);
            return 1;
        }
    return 0;
}

/* slavebase._refresh: configure if parameters changed; with evaluate, the outputs from the
 * inputs if an input was set (a feedthrough role, or initialization mode) */
static int refresh(Instance *c, int evaluate)
{
    char msg[1024];
    if (configure(c)) return 1;
    if (evaluate && c->stale && (MODEL_FEEDTHROUGH || c->in_init)) {
        if (bad_input(c, msg, sizeof msg)) {
            fail(c, "%s '%s': %s", MODEL_IDENTIFIER, c->name, msg);
            return 1;
        }
        TELL_INIT(c);
        if (model_evaluate(&c->setup, c->time, c->u, &c->x, c->y, msg, sizeof msg)) {
            fail(c, "%s '%s': %s", MODEL_IDENTIFIER, c->name, msg);
            return 1;
        }
        c->stale = 0;
    }
    return 0;
}

/* ------------------------------------------------------------------ common functions */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    Instance *c = (Instance *)comp;
    (void)nCategories;
    (void)categories;
    if (c == NULL) return fmi2Error;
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
    if (c->name == NULL || empty_strings(c->s)) {
        free(c->name);
        free_strings(c->s);
        free(c);
        return NULL;
    }
    if (functions) c->cb = *functions;
    c->logging_on = loggingOn ? 1 : 0;
    c->mode = M_INSTANTIATED;
    defaults(c);
    return c;
}

void fmi2FreeInstance(fmi2Component comp)
{
    Instance *c = (Instance *)comp;
    if (c == NULL) return;
    unconfigure(c);
    free(c->name);
    free_strings(c->s);
    free(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    Instance *c = (Instance *)comp;
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    if (c == NULL) return fmi2Error;
    if (wrong_mode(c, "fmi2SetupExperiment", IN_MODES(M_INSTANTIATED))) return fmi2Error;
    c->time = startTime;
#ifdef MODEL_TRACKS_START
    if (c->configured) model_set_start(&c->setup, startTime, &c->x, c->y);
#endif
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp)
{
    Instance *c = (Instance *)comp;
    if (c == NULL) return fmi2Error;
    if (wrong_mode(c, "fmi2EnterInitializationMode", IN_MODES(M_INSTANTIATED))) return fmi2Error;
    c->mode = M_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp)
{
    Instance *c = (Instance *)comp;
    char msg[1024];
    if (c == NULL) return fmi2Error;
    if (wrong_mode(c, "fmi2ExitInitializationMode", IN_MODES(M_INIT))) return fmi2Error;
    if (refresh(c, 1)) return fmi2Error;
    if (bad_input(c, msg, sizeof msg))          /* a start value no output read has used */
        return fail(c, "%s '%s': %s", MODEL_IDENTIFIER, c->name, msg);
    c->in_init = 0;
    c->mode = M_STEP;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp)
{
    Instance *c = (Instance *)comp;
    if (c == NULL) return fmi2Error;
    if (wrong_mode(c, "fmi2Terminate", IN_MODES(M_STEP, M_ERROR))) return fmi2Error;
    c->mode = M_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp)
{
    Instance *c = (Instance *)comp;
    if (c == NULL) return fmi2Error;
    if (empty_strings(c->s)) return fmi2Fatal;
    defaults(c);
    c->mode = M_INSTANTIATED;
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

static int settable_param(Instance *c, const char *fn, const char *name)
{
    if (c->mode == M_INSTANTIATED || c->mode == M_INIT) return 1;
    fail(c, "%s: parameter %s has variability fixed: it can only be set before "
         "fmi2ExitInitializationMode", fn, name);
    return 0;
}

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[])
{
    Instance *c = (Instance *)comp;
    size_t i;
    int refreshed = 0;
    if (c == NULL) return fmi2Error;
    if (nvr > 0 && (vr == NULL || value == NULL)) return fail(c, "fmi2GetReal: NULL argument");
    for (i = 0; i < nvr; i++) {
        fmi2ValueReference r = vr[i];
        if (is_param(r)) {
            value[i] = c->p[r];
        } else if (is_calculated(r)) {
#if N_CALCULATED > 0
            double calc[N_CALCULATED];
            if (configure(c)) return fmi2Error;
            model_calculated(&c->setup, calc);
            value[i] = calc[r - VR_CALCULATED0];
#endif
        } else if (input_index(r) >= 0) {
            value[i] = c->u[input_index(r)];
        } else if (output_index(r) >= 0) {
            if (!refreshed) {
                if (refresh(c, 1)) return fmi2Error;
                refreshed = 1;
            }
            value[i] = c->y[output_index(r)];
        } else {
            return fail(c, "fmi2GetReal: unknown value reference %u", r);
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[])
{
    Instance *c = (Instance *)comp;
    size_t i;
    if (c == NULL) return fmi2Error;
    if (nvr > 0 && (vr == NULL || value == NULL)) return fail(c, "fmi2SetReal: NULL argument");
    for (i = 0; i < nvr; i++) {
        fmi2ValueReference r = vr[i];
        if (is_param(r)) {
            if (!settable_param(c, "fmi2SetReal", MODEL_PARAMS[r].name)) return fmi2Error;
            if (c->p[r] != value[i] || isnan(value[i])) {
                c->p[r] = value[i];
                unconfigure(c);
            }
        } else if (input_index(r) >= 0) {
            if (c->mode == M_TERMINATED || c->mode == M_ERROR)
                return fail(c, "fmi2SetReal: not allowed in the current state of the FMU");
            c->u[input_index(r)] = value[i];
            c->stale = 1;
        } else if (is_calculated(r)) {
#if N_CALCULATED > 0
            return fail(c, "fmi2SetReal: value reference %u is the calculated parameter %s: it "
                        "cannot be set", r, MODEL_CALCULATED_NAMES[r - VR_CALCULATED0]);
#endif
        } else if (output_index(r) >= 0) {
            return fail(c, "fmi2SetReal: value reference %u is the output %s: it cannot be set",
                        r, MODEL_OUTPUT_NAMES[output_index(r)]);
        } else {
            return fail(c, "fmi2SetReal: unknown value reference %u", r);
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[])
{
    Instance *c = (Instance *)comp;
    size_t i;
    if (c == NULL) return fmi2Error;
    if (nvr > 0 && (vr == NULL || value == NULL)) return fail(c, "fmi2GetString: NULL argument");
    for (i = 0; i < nvr; i++) {
        if (!is_string(vr[i])) return fail(c, "fmi2GetString: unknown value reference %u", vr[i]);
        value[i] = c->s[vr[i] - VR_STRING0];
    }
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[])
{
    Instance *c = (Instance *)comp;
    size_t i;
    if (c == NULL) return fmi2Error;
    if (nvr > 0 && (vr == NULL || value == NULL)) return fail(c, "fmi2SetString: NULL argument");
    for (i = 0; i < nvr; i++) {
        char *s;
        size_t j;
        if (!is_string(vr[i])) return fail(c, "fmi2SetString: unknown value reference %u", vr[i]);
        j = vr[i] - VR_STRING0;
#if N_STRINGS > 0
        if (!settable_param(c, "fmi2SetString", MODEL_STRING_NAMES[j])) return fmi2Error;
#endif
        s = dup_string(value[i]);
        if (s == NULL) return fail(c, "fmi2SetString: out of memory");
        free(c->s[j]);
        c->s[j] = s;
        unconfigure(c);
    }
    return fmi2OK;
}

static fmi2Status no_variables(Instance *c, const char *fn, size_t nvr)
{
    if (c == NULL) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    return fail(c, "%s: the FMU has no variables of this type", fn);
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{ (void)vr; (void)value; return no_variables((Instance *)c, "fmi2GetInteger", nvr); }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{ (void)vr; (void)value; return no_variables((Instance *)c, "fmi2GetBoolean", nvr); }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[])
{ (void)vr; (void)value; return no_variables((Instance *)c, "fmi2SetInteger", nvr); }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[])
{ (void)vr; (void)value; return no_variables((Instance *)c, "fmi2SetBoolean", nvr); }

/* ------------------------------------------------------------------ FMU state */

/* Everything of an instance but its name and callbacks. */
typedef struct {
    Mode mode;
    double p[N_PARAMS];
    char *s[N_STRING_SLOTS];
    double u[N_INPUTS];
    double y[N_OUTPUTS];
    ModelState x;
    double time;
    int configured, stale, in_init, terminated;
    ModelSetup setup;
} Snapshot;

static void free_snapshot(Snapshot *s)
{
    if (s == NULL) return;
    if (s->configured) model_release(&s->setup);
    free_strings(s->s);
    free(s);
}

/* the Strings of src into dst (duplicated); 0: ok, -1: out of memory (dst unchanged) */
static int copy_strings(char *dst[N_STRING_SLOTS], char *const src[N_STRING_SLOTS])
{
    char *tmp[N_STRING_SLOTS] = {NULL};
    int i;
    for (i = 0; i < N_STRINGS; i++) {
        tmp[i] = dup_string(src[i]);
        if (tmp[i] == NULL) {
            free_strings(tmp);
            return -1;
        }
    }
    free_strings(dst);
    for (i = 0; i < N_STRINGS; i++) dst[i] = tmp[i];
    return 0;
}

#define COPY_NUMBERS(dst, src) do { \
        (dst)->mode = (src)->mode; \
        memcpy((dst)->p, (src)->p, sizeof (dst)->p); \
        memcpy((dst)->u, (src)->u, sizeof (dst)->u); \
        memcpy((dst)->y, (src)->y, sizeof (dst)->y); \
        (dst)->x = (src)->x; \
        (dst)->time = (src)->time; \
        (dst)->stale = (src)->stale; \
        (dst)->in_init = (src)->in_init; \
        (dst)->terminated = (src)->terminated; \
    } while (0)

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *state)
{
    Instance *c = (Instance *)comp;
    Snapshot *s;
    if (c == NULL || state == NULL) return fmi2Error;
    s = (Snapshot *)calloc(1, sizeof *s);
    if (s == NULL) return fail(c, "fmi2GetFMUstate: out of memory");
    COPY_NUMBERS(s, c);
    if (copy_strings(s->s, c->s)) {
        free(s);
        return fail(c, "fmi2GetFMUstate: out of memory");
    }
    if (c->configured) {
        if (model_copy(&s->setup, &c->setup)) {
            free_snapshot(s);
            return fail(c, "fmi2GetFMUstate: out of memory");
        }
        s->configured = 1;
    }
    if (*state) free_snapshot((Snapshot *)*state);
    *state = s;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state)
{
    Instance *c = (Instance *)comp;
    Snapshot *s = (Snapshot *)state;
    if (c == NULL || s == NULL) return fmi2Error;
    if (copy_strings(c->s, s->s)) return fail(c, "fmi2SetFMUstate: out of memory");
    unconfigure(c);
    COPY_NUMBERS(c, s);
    /* copied in place: a setup may point into itself */
    if (s->configured) {
        if (model_copy(&c->setup, &s->setup)) return fail(c, "fmi2SetFMUstate: out of memory");
        c->configured = 1;
    }
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *state)
{
    (void)comp;
    if (state == NULL) return fmi2OK;
    free_snapshot((Snapshot *)*state);
    *state = NULL;
    return fmi2OK;
}

/* Serialized form: a header with the numbers, then the Strings, each NUL-terminated. The
 * setup is built again from the parameters on deserialization (a table read again). */
#define STATE_MAGIC "deburr-" MODEL_IDENTIFIER "-state-1"
typedef struct {
    char magic[48];
    int mode, configured, stale, in_init, terminated;
    double p[N_PARAMS];
    double u[N_INPUTS];
    double y[N_OUTPUTS];
    ModelState x;
    double time;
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
    Snapshot *s = (Snapshot *)state;
    if (comp == NULL || s == NULL || size == NULL) return fmi2Error;
    *size = sizeof(Header) + strings_len(s->s);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate state, fmi2Byte bytes[],
                                 size_t size)
{
    Instance *c = (Instance *)comp;
    Snapshot *s = (Snapshot *)state;
    Header hd;
    size_t k;
    int i;
    if (c == NULL || s == NULL || bytes == NULL) return fmi2Error;
    if (size < sizeof hd + strings_len(s->s))
        return fail(c, "fmi2SerializeFMUstate: buffer too small");
    memset(&hd, 0, sizeof hd);
    strncpy(hd.magic, STATE_MAGIC, sizeof hd.magic - 1);
    hd.mode = (int)s->mode;
    hd.configured = s->configured;
    hd.stale = s->stale;
    hd.in_init = s->in_init;
    hd.terminated = s->terminated;
    memcpy(hd.p, s->p, sizeof hd.p);
    memcpy(hd.u, s->u, sizeof hd.u);
    memcpy(hd.y, s->y, sizeof hd.y);
    hd.x = s->x;
    hd.time = s->time;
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
    Instance *c = (Instance *)comp;
    Snapshot *s;
    Header hd;
    char msg[1024];
    size_t k;
    int i;
    if (c == NULL || bytes == NULL || state == NULL) return fmi2Error;
    if (size < sizeof hd)
        return fail(c, "fmi2DeSerializeFMUstate: not a " MODEL_IDENTIFIER " state");
    memcpy(&hd, bytes, sizeof hd);
    if (strncmp(hd.magic, STATE_MAGIC, sizeof hd.magic) != 0 || hd.strings_len > size - sizeof hd
        || (N_STRINGS > 0 && bytes[sizeof hd + hd.strings_len - 1] != '\0'))
        return fail(c, "fmi2DeSerializeFMUstate: not a " MODEL_IDENTIFIER " state");
    s = (Snapshot *)calloc(1, sizeof *s);
    if (s == NULL) return fail(c, "fmi2DeSerializeFMUstate: out of memory");
    s->mode = (Mode)hd.mode;
    s->stale = hd.stale;
    s->in_init = hd.in_init;
    s->terminated = hd.terminated;
    memcpy(s->p, hd.p, sizeof s->p);
    memcpy(s->u, hd.u, sizeof s->u);
    memcpy(s->y, hd.y, sizeof s->y);
    s->x = hd.x;
    s->time = hd.time;
    for (i = 0, k = sizeof hd; i < N_STRINGS; i++) {
        if (k >= sizeof hd + hd.strings_len) {
            free_snapshot(s);
            return fail(c, "fmi2DeSerializeFMUstate: not a " MODEL_IDENTIFIER " state");
        }
        s->s[i] = dup_string(bytes + k);
        if (s->s[i] == NULL) {
            free_snapshot(s);
            return fail(c, "fmi2DeSerializeFMUstate: out of memory");
        }
        k += strlen(s->s[i]) + 1;
    }
    if (hd.configured) {
        if (model_setup(&s->setup, s->p, (const char *const *)s->s, msg, sizeof msg)) {
            free_snapshot(s);
            return fail(c, "fmi2DeSerializeFMUstate: %s", msg);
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
    (void)vUnknown_ref; (void)nUnknown; (void)vKnown_ref; (void)nKnown; (void)dvKnown; (void)dvUnknown;
    if (comp == NULL) return fmi2Error;
    return fail((Instance *)comp, "fmi2GetDirectionalDerivative: not provided "
                "(providesDirectionalDerivative = false)");
}

/* ------------------------------------------------------------------ co-simulation */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    (void)vr; (void)order; (void)value;
    if (comp == NULL) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    return fail((Instance *)comp, "fmi2SetRealInputDerivatives: canInterpolateInputs = false");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    (void)vr; (void)order; (void)value;
    if (comp == NULL) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    return fail((Instance *)comp, "fmi2GetRealOutputDerivatives: maxOutputDerivativeOrder = 0");
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    Instance *c = (Instance *)comp;
    char msg[1024], t[40];
    int i, rc, bad;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (c == NULL) return fmi2Error;
    if (wrong_mode(c, "fmi2DoStep", IN_MODES(M_STEP))) return fmi2Error;
    if (configure(c)) return fmi2Error;
    bad = bad_input(c, msg, sizeof msg);
#ifndef MODEL_STEP_CHECKS_INPUTS
    if (bad) {                                  /* the step cannot be taken at all */
        fmu_repr(currentCommunicationPoint, t, sizeof t);
        logf_(c, fmi2Error, "%s '%s' cannot step at t = %s s: %s", MODEL_IDENTIFIER, c->name, t,
              msg);
        c->mode = M_ERROR;
        return fmi2Error;
    }
#endif
    /* a feedthrough role's outputs at the start of the step, as a host reading them sees
     * (not from an input that is not finite: model_step refuses the step) */
    if (MODEL_FEEDTHROUGH && c->stale && !bad) {
        TELL_INIT(c);
        if (model_evaluate(&c->setup, c->time, c->u, &c->x, c->y, msg, sizeof msg)) {
            fmu_repr(currentCommunicationPoint, t, sizeof t);   /* only for the message */
            logf_(c, fmi2Error, "%s '%s' failed at t = %s s: %s", MODEL_IDENTIFIER, c->name, t,
                  msg);
            c->terminated = 1;
            return fmi2Discard;
        }
    }
    rc = model_step(&c->setup, currentCommunicationPoint, communicationStepSize, c->u, &c->x,
                    c->y, msg, sizeof msg);
    if (rc) {
        fmu_repr(currentCommunicationPoint, t, sizeof t);
        logf_(c, fmi2Error, "%s '%s' failed at t = %s s: %s", MODEL_IDENTIFIER, c->name, t, msg);
        if (rc != MODEL_STEP_REFUSED) {
            c->terminated = 1;
            return fmi2Discard;
        }
        c->mode = M_ERROR;
        return fmi2Error;
    }
    c->stale = MODEL_REEVALUATE_AFTER_STEP;
    c->time = currentCommunicationPoint + communicationStepSize;
    for (i = 0; i < N_OUTPUTS; i++)
        if (!isfinite(c->y[i])) {
            fmu_repr(c->time, t, sizeof t);
            logf_(c, fmi2Error, "%s '%s': output %s is not finite at t = %s s", MODEL_IDENTIFIER,
                  c->name, MODEL_OUTPUT_NAMES[i], t);
            c->terminated = 1;
            return fmi2Discard;
        }
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component comp)
{
    if (comp == NULL) return fmi2Error;
    return fail((Instance *)comp, "fmi2CancelStep: steps are not asynchronous");
}

fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Status *value)
{
    (void)s; (void)value;
    if (comp == NULL) return fmi2Error;
    return fail((Instance *)comp, "fmi2GetStatus: steps are not asynchronous");
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *value)
{
    Instance *c = (Instance *)comp;
    if (c == NULL) return fmi2Error;
    if (s == fmi2LastSuccessfulTime && value) {
        *value = c->time;
        return fmi2OK;
    }
    return fail(c, "fmi2GetRealStatus: only fmi2LastSuccessfulTime");
}

fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Integer *value)
{
    (void)s; (void)value;
    if (comp == NULL) return fmi2Error;
    return fail((Instance *)comp, "fmi2GetIntegerStatus: no integer status");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Boolean *value)
{
    Instance *c = (Instance *)comp;
    if (c == NULL) return fmi2Error;
    if (s == fmi2Terminated && value) {     /* after a discarded step (a host then stops) */
        *value = c->terminated ? fmi2True : fmi2False;
        return fmi2OK;
    }
    return fail(c, "fmi2GetBooleanStatus: only fmi2Terminated");
}

fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind s, fmi2String *value)
{
    (void)s; (void)value;
    if (comp == NULL) return fmi2Error;
    return fail((Instance *)comp, "fmi2GetStringStatus: no string status");
}
