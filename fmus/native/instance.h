/* The instance of a native FMU and what every FMI version's layer does with it.
 *
 * fmi2.c (FMI 2.0) and fmi3.c (FMI 3.0) include this file: each keeps its version's state
 * table, entry macro, types and callbacks; the values of an instance, the parameters' and
 * inputs' checks, get and set, the step, the continuous-time part of Model Exchange and the
 * FMU state (copy and serialized form) are written here once. One FMU links one layer, so
 * everything here is static and compiled into the layer's translation unit.
 *
 * The including layer defines, before the include:
 * - FMI_STATUS: its status type (fmi2Status, fmi3Status: the numbers of Status);
 * - EXIT_INIT_NAME: its fmiXExitInitializationMode, for the messages;
 * - SETUP_NAME: the function that sets the stopTime (fmi2SetupExperiment,
 *   fmi3EnterInitializationMode), for the messages;
 * - VR_TIME (FMI 3.0): the value reference of the independent variable time;
 * and after it:
 * - state_name(): the standard's name of a state in its version;
 * - emit(): the call of the host's logger of its version.
 *
 * A layer compiled with FMI_MODEL_EXCHANGE (fmi2me.c, fmi3me.c) is the role's Model
 * Exchange FMU: the identity MODEL_ME_IDENTIFIER, MODEL_ME_GUID and the continuous state of
 * role.h (N_STATES, VR_DERIVATIVE0, model_derivatives, model_continuous_outputs). One
 * compiled with FMI_CLOCKED (fmi3clocked.c) is a sampled role's FMI 3.0 FMU whose samples
 * are the activations of an input clock: the identity MODEL_CLOCKED_IDENTIFIER,
 * MODEL_CLOCKED_GUID, the clock MODEL_CLOCK_VR whose interval is the parameter
 * MODEL_CLOCK_PERIOD (fmi3.c says how the clock is driven).
 */
#ifndef DEBURR_NATIVE_INSTANCE_H
#define DEBURR_NATIVE_INSTANCE_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "role.h"
#include "model.h"

#ifdef FMI_MODEL_EXCHANGE
#ifndef N_STATES
#error "a Model Exchange FMU needs the role's continuous state (config.h: N_STATES)"
#endif
#define FMU_IDENTIFIER MODEL_ME_IDENTIFIER
#define FMU_GUID MODEL_ME_GUID
/* every output is a function of the time, the state and the inputs at that instant */
#define EVALUATES_ALWAYS 1
#define EVALUATE model_continuous_outputs
#elif defined(FMI_CLOCKED)
#ifndef MODEL_CLOCK_VR
#error "a clocked FMU needs the role's clock (config.h: MODEL_CLOCK_VR, MODEL_CLOCK_PERIOD)"
#endif
#define FMU_IDENTIFIER MODEL_CLOCKED_IDENTIFIER
#define FMU_GUID MODEL_CLOCKED_GUID
#define EVALUATES_ALWAYS MODEL_FEEDTHROUGH
#define EVALUATE model_evaluate
#else
#define FMU_IDENTIFIER MODEL_IDENTIFIER
#define FMU_GUID MODEL_GUID
#define EVALUATES_ALWAYS MODEL_FEEDTHROUGH
#define EVALUATE model_evaluate
#endif

/* ------------------------------------------------------------------ states and statuses */

/* the statuses, numbered as fmi2Status and fmi3Status (OK .. Fatal) */
typedef enum {
    STATUS_OK = 0,
    STATUS_WARNING = 1,
    STATUS_DISCARD = 2,
    STATUS_ERROR = 3,
    STATUS_FATAL = 4
} Status;

/* The states of an instance, one bit each: those of FMI 2.0 (co-simulation, section 4.2.4;
 * Model Exchange, section 3.2.3) and of FMI 3.0 (its state machine of both interfaces), each
 * layer naming them in its standard's words (state_name). stepInProgress and stepCanceled
 * (FMI 2.0) and ConfigurationMode (FMI 3.0: no structural parameter) are never entered. */
typedef enum {
    STATE_INSTANTIATED = 1 << 0,
    STATE_INITIALIZATION_MODE = 1 << 1,
    STATE_STEP_COMPLETE = 1 << 2,           /* FMI 3.0: Step Mode */
    STATE_STEP_IN_PROGRESS = 1 << 3,
    STATE_STEP_FAILED = 1 << 4,             /* FMI 3.0: Step Mode after a discarded step */
    STATE_STEP_CANCELED = 1 << 5,
    STATE_TERMINATED = 1 << 6,
    STATE_ERROR = 1 << 7,                   /* after an error status */
    STATE_FATAL = 1 << 8,                   /* after a fatal status */
    STATE_EVENT_MODE = 1 << 9,              /* Model Exchange */
    STATE_CONTINUOUS_TIME_MODE = 1 << 10,   /* Model Exchange */
    STATE_CONFIGURATION_MODE = 1 << 11      /* FMI 3.0 */
} State;

static const char *state_name(State s);

/* ------------------------------------------------------------------ the instance */

/* one element at least: a role may have no String parameter */
#define N_STRING_SLOTS (N_STRINGS > 0 ? N_STRINGS : 1)

/* What an FMU state holds of an instance besides its Strings and its setup: plain
 * numbers, copied (get and set FMU state) and serialized as one block, so that a field
 * added here is saved and restored everywhere. */
typedef struct {
    State state;
    double p[N_PARAMS];          /* Real parameters (vr order) */
    double u[N_INPUTS];          /* inputs */
    double y[N_OUTPUTS];         /* outputs */
    ModelState x;                /* the state */
    double time;
    int stop_defined;            /* the experiment's stopTime, past which no step goes */
    double stop_time;
    int stale;                   /* an input (or the time or the state) was set since the
                                    outputs were evaluated */
#ifdef FMI_CLOCKED
    double t_start;              /* the start time: the clock's activations are at
                                    t_start + k T */
    double tick_time;            /* the time of the last activation (NaN: none yet) */
    int clock_active;            /* the clock is active (Event Mode, until
                                    fmi3UpdateDiscreteStates) */
#endif
} Values;

/* an FMU state: the values, the Strings, the setup if the parameters were validated */
typedef struct Snapshot {
    Values v;
    char *s[N_STRING_SLOTS];     /* String parameters (from VR_STRING0) */
    int configured;              /* setup is valid for p and s (slavebase: not _dirty) */
    ModelSetup setup;
    struct Snapshot *next;       /* the instance's next FMU state (not copied) */
} Snapshot;

/* the host's logger, of its FMI version's type (emit casts it back) */
typedef void (*HostLogger)(void);

typedef struct {
    Snapshot now;                /* first: what an FMU state copies */
    Snapshot *states;            /* the FMU states got and not freed: only these are taken
                                    (a freed or foreign pointer is refused, never read) */
    char *name;
    void *env;                   /* the host's componentEnvironment / instanceEnvironment */
    HostLogger logger;
    int logging_on;
#ifdef FMI_CLOCKED
    int event_mode_used;         /* instantiated with eventModeUsed: the host activates the
                                    clock */
#endif
} Instance;

/* the host's logger called with a message of this status and category */
static void emit(const Instance *c, Status status, const char *category, const char *msg);

/* before the exit of initialization mode */
#define IN_INIT(c) (((c)->now.v.state & (STATE_INSTANTIATED | STATE_INITIALIZATION_MODE)) != 0)

/* a role that needs to know whether it is in initialization mode is told before each
 * evaluation (role.h: MODEL_TRACKS_INIT) */
#ifdef MODEL_TRACKS_INIT
#define TELL_INIT(c) model_set_init(&(c)->now.v.x, IN_INIT(c))
#else
#define TELL_INIT(c) ((void)0)
#endif

/* ------------------------------------------------------------------ logging */

static void vlog(const Instance *c, Status status, const char *fmt, va_list ap)
{
    static const char *const CATEGORY[] = {"logAll", "logStatusWarning", "logStatusDiscard",
                                           "logStatusError", "logStatusFatal"};
    char msg[2048];
    if (c->logger == NULL) return;
    if (status < STATUS_DISCARD && !c->logging_on) return;   /* errors and discards: always */
    vsnprintf(msg, sizeof msg, fmt, ap);
    emit(c, status, CATEGORY[status <= STATUS_FATAL ? status : 0], msg);
}

/* enter the state error (fatal stays fatal) */
static void enter_error(Instance *c)
{
    if (c->now.v.state != STATE_FATAL) c->now.v.state = STATE_ERROR;
}

/* log an error, enter the state error; STATUS_ERROR */
static Status fail(Instance *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog(c, STATUS_ERROR, fmt, ap);
    va_end(ap);
    enter_error(c);
    return STATUS_ERROR;
}

/* log a discarded step, enter the state stepFailed; STATUS_DISCARD */
static Status discard(Instance *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog(c, STATUS_ERROR, fmt, ap);
    va_end(ap);
    c->now.v.state = STATE_STEP_FAILED;
    return STATUS_DISCARD;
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

/* an argument that must not be NULL (in a function of the API: c, __func__) */
#define NOT_NULL(p) do { \
        if ((p) == NULL) \
            return (FMI_STATUS)fail(c, "%s: argument %s must not be NULL", __func__, #p); \
    } while (0)

/* an array argument of n elements: NULL only if n is 0 */
#define ARRAY(p, n) do { \
        if ((n) > 0 && (p) == NULL) \
            return (FMI_STATUS)fail(c, "%s: argument %s must not be NULL", __func__, #p); \
    } while (0)

/* ------------------------------------------------------------------ model glue */

/* 1 if s is NULL, empty or only white space (no instance name: FMI 2.0 and 3.0) */
static int blank(const char *s)
{
    if (s == NULL) return 1;
    for (; *s; s++)
        if (*s != ' ' && *s != '\t' && *s != '\n' && *s != '\r') return 0;
    return 1;
}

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
    v->stop_defined = 0;
    v->stop_time = 0.0;
    v->stale = 1;
    v->state = STATE_INSTANTIATED;
#ifdef FMI_CLOCKED
    v->t_start = 0.0;
    v->tick_time = NAN;
    v->clock_active = 0;
#endif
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

/* A new instance at its defaults (NULL: out of memory); the layer sets its logger. */
static Instance *new_instance(const char *name, int logging_on)
{
    Instance *c = (Instance *)calloc(1, sizeof *c);
    if (c == NULL) return NULL;
    c->name = dup_string(name);
    if (c->name == NULL || copy_strings(c->now.s, NULL)) {
        free(c->name);
        free(c);
        return NULL;
    }
    c->logging_on = logging_on ? 1 : 0;
    defaults(c);
    return c;
}

static void free_snapshot(Snapshot *s);

static void free_instance(Instance *c)
{
    while (c->states) {
        Snapshot *next = c->states->next;
        free_snapshot(c->states);
        c->states = next;
    }
    unconfigure(c);
    free(c->name);
    free_strings(c->now.s);
    free(c);
}

/* back to the defaults (fmiXReset); STATUS_FATAL if out of memory */
static Status reset(Instance *c)
{
    if (copy_strings(c->now.s, NULL)) {
        c->now.v.state = STATE_FATAL;
        return STATUS_FATAL;
    }
    defaults(c);
    return STATUS_OK;
}

/* validate and set up once the parameters are known (slavebase._configure): the initial
 * state and outputs */
static int configure(Instance *c)
{
    Snapshot *n = &c->now;
    char msg[1024];
    if (n->configured) return 0;
    if (model_setup(&n->setup, n->v.p, (const char *const *)n->s, msg, sizeof msg)) {
        fail(c, "%s '%s': invalid parameters: %s", FMU_IDENTIFIER, c->name, msg);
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
 * input was set (a feedthrough role, initialization mode, or Model Exchange) */
static int refresh(Instance *c)
{
    Values *v = &c->now.v;
    char msg[1024];
    if (configure(c)) return 1;
    if (v->stale && (EVALUATES_ALWAYS || IN_INIT(c))) {
        if (bad_input(c, msg, sizeof msg)) {
            fail(c, "%s '%s': %s", FMU_IDENTIFIER, c->name, msg);
            return 1;
        }
        TELL_INIT(c);
        if (EVALUATE(&c->now.setup, v->time, v->u, &v->x, v->y, msg, sizeof msg)) {
            fail(c, "%s '%s': %s", FMU_IDENTIFIER, c->name, msg);
            return 1;
        }
        v->stale = 0;
    }
    return 0;
}

/* the exit of initialization mode: the outputs from the start values, which must be finite */
static Status exit_initialization(Instance *c)
{
    char msg[1024];
    if (refresh(c)) return STATUS_ERROR;
    if (bad_input(c, msg, sizeof msg))          /* a start value no output read has used */
        return fail(c, "%s '%s': %s", FMU_IDENTIFIER, c->name, msg);
    return STATUS_OK;
}

/* ------------------------------------------------------------------ the variables */

/* FMI 2.0's fmi2ValueReference and FMI 3.0's fmi3ValueReference: 32 bits, unsigned */
typedef unsigned int ValueRef;

static int is_param(ValueRef r) { return r < N_PARAMS; }
static int is_calculated(ValueRef r)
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
static long input_index(ValueRef r)
{
    if (r >= VR_INPUT0 && r < VR_INPUT0 + (N_INPUTS - N_INPUTS_TAIL)) return (long)(r - VR_INPUT0);
#if N_INPUTS_TAIL > 0
    if (r >= VR_INPUT_TAIL && r < VR_INPUT_TAIL + N_INPUTS_TAIL)
        return (long)(N_INPUTS - N_INPUTS_TAIL) + (long)(r - VR_INPUT_TAIL);
#endif
    return -1;
}
/* the index in y of the output r, -1 if r is none */
static long output_index(ValueRef r)
{
    if (r >= VR_OUTPUT0 && r < VR_OUTPUT0 + (N_OUTPUTS - N_OUTPUTS_TAIL))
        return (long)(r - VR_OUTPUT0);
#if N_OUTPUTS_TAIL > 0
    if (r >= VR_OUTPUT_TAIL && r < VR_OUTPUT_TAIL + N_OUTPUTS_TAIL)
        return (long)(N_OUTPUTS - N_OUTPUTS_TAIL) + (long)(r - VR_OUTPUT_TAIL);
#endif
    return -1;
}
static int is_string(ValueRef r)
{
#if N_STRINGS > 0
    return r >= VR_STRING0 && r < VR_STRING0 + N_STRINGS;
#else
    (void)r;
    return 0;
#endif
}
/* the independent variable time (FMI 3.0 declares it) */
static int is_time(ValueRef r)
{
#ifdef VR_TIME
    return r == VR_TIME;
#else
    (void)r;
    return 0;
#endif
}
/* the index in der(x) of the state derivative r, -1 if r is none (Model Exchange) */
static long derivative_index(ValueRef r)
{
#ifdef FMI_MODEL_EXCHANGE
    if (r >= VR_DERIVATIVE0 && r < VR_DERIVATIVE0 + N_STATES) return (long)(r - VR_DERIVATIVE0);
#else
    (void)r;
#endif
    return -1;
}

/* a parameter (variability fixed) can be set until the exit of initialization mode */
static int settable_param(Instance *c, const char *fn, const char *name)
{
    if (IN_INIT(c)) return 1;
    fail(c, "%s: parameter %s has variability fixed: it can only be set before "
         EXIT_INIT_NAME, fn, name);
    return 0;
}

#ifdef FMI_MODEL_EXCHANGE
/* der(x) at the instance's time, state and inputs (the parameters validated first) */
static Status derivatives(Instance *c, const char *fn, double dx[N_STATES])
{
    Values *v = &c->now.v;
    char msg[1024], t[40];
    if (configure(c)) return STATUS_ERROR;
    if (bad_input(c, msg, sizeof msg))
        return fail(c, "%s: %s '%s': %s", fn, FMU_IDENTIFIER, c->name, msg);
    if (model_derivatives(&c->now.setup, v->time, v->u, &v->x, dx, msg, sizeof msg)) {
        fmu_repr(v->time, t, sizeof t);
        return fail(c, "%s: %s '%s' at t = %s s: %s", fn, FMU_IDENTIFIER, c->name, t, msg);
    }
    return STATUS_OK;
}
#endif

static Status get_real(Instance *c, const char *fn, const ValueRef vr[], size_t nvr,
                       double value[])
{
    Values *v = &c->now.v;
    size_t i;
    int refreshed = 0;
#ifdef FMI_MODEL_EXCHANGE
    double dx[N_STATES];
    int derived = 0;
#endif
    for (i = 0; i < nvr; i++) {
        ValueRef r = vr[i];
        if (is_param(r)) {
            value[i] = v->p[r];
        } else if (is_calculated(r)) {
#if N_CALCULATED > 0
            double calc[N_CALCULATED];
            if (configure(c)) return STATUS_ERROR;
            model_calculated(&c->now.setup, calc);
            value[i] = calc[r - VR_CALCULATED0];
#endif
        } else if (input_index(r) >= 0) {
            value[i] = v->u[input_index(r)];
        } else if (output_index(r) >= 0) {
            if (!refreshed) {
                if (refresh(c)) return STATUS_ERROR;
                refreshed = 1;
            }
            value[i] = v->y[output_index(r)];
        } else if (derivative_index(r) >= 0) {
#ifdef FMI_MODEL_EXCHANGE
            if (!derived) {
                if (derivatives(c, fn, dx) != STATUS_OK) return STATUS_ERROR;
                derived = 1;
            }
            value[i] = dx[derivative_index(r)];
#endif
        } else if (is_time(r)) {
            value[i] = v->time;
        } else {
            return fail(c, "%s: unknown value reference %u", fn, r);
        }
    }
    return STATUS_OK;
}

static Status set_real(Instance *c, const char *fn, const ValueRef vr[], size_t nvr,
                       const double value[])
{
    Values *v = &c->now.v;
    size_t i;
    for (i = 0; i < nvr; i++) {
        ValueRef r = vr[i];
        if (is_param(r)) {
            if (!settable_param(c, fn, MODEL_PARAMS[r].name)) return STATUS_ERROR;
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
                        "cannot be set", fn, r, MODEL_CALCULATED_NAMES[r - VR_CALCULATED0]);
#endif
        } else if (output_index(r) >= 0) {
            return fail(c, "%s: value reference %u is the output %s: it cannot be set",
                        fn, r, MODEL_OUTPUT_NAMES[output_index(r)]);
        } else if (derivative_index(r) >= 0) {
            return fail(c, "%s: value reference %u is a state derivative: it cannot be set",
                        fn, r);
        } else if (is_time(r)) {
            return fail(c, "%s: value reference %u is the independent variable time: it "
                        "cannot be set", fn, r);
        } else {
            return fail(c, "%s: unknown value reference %u", fn, r);
        }
    }
    return STATUS_OK;
}

static Status get_string(Instance *c, const char *fn, const ValueRef vr[], size_t nvr,
                         const char *value[])
{
    size_t i;
    for (i = 0; i < nvr; i++) {
        if (!is_string(vr[i])) return fail(c, "%s: unknown value reference %u", fn, vr[i]);
        value[i] = c->now.s[vr[i] - VR_STRING0];
    }
    return STATUS_OK;
}

static Status set_string(Instance *c, const char *fn, const ValueRef vr[], size_t nvr,
                         const char *const value[])
{
    size_t i;
    for (i = 0; i < nvr; i++) {
        char *s;
        size_t j;
        if (!is_string(vr[i])) return fail(c, "%s: unknown value reference %u", fn, vr[i]);
        j = vr[i] - VR_STRING0;
#if N_STRINGS > 0
        if (!settable_param(c, fn, MODEL_STRING_NAMES[j])) return STATUS_ERROR;
#endif
        s = dup_string(value[i]);
        if (s == NULL) return fail(c, "%s: out of memory", fn);
        free(c->now.s[j]);
        c->now.s[j] = s;
        unconfigure(c);
    }
    return STATUS_OK;
}

/* ------------------------------------------------------------------ the step */

/* Python's repr of the time t, in buf (for the messages) */
static const char *repr_time(double t, char buf[40])
{
    fmu_repr(t, buf, 40);
    return buf;
}

/* the relative slack of a step's end beyond the stopTime (a host's rounded time) */
#define STOP_TOL 1e-9

/* The experiment's start, stop and tolerance (fmi2SetupExperiment,
 * fmi3EnterInitializationMode): refused if the start time is not finite, a tolerance
 * given is not finite and > 0, or a stopTime given is not finite or before the start. */
static Status set_experiment(Instance *c, const char *fn, int tolerance_defined,
                             double tolerance, double start, int stop_defined, double stop)
{
    char a[40], b[40];
    if (!isfinite(start))
        return fail(c, "%s '%s': %s: startTime = %s is not finite", FMU_IDENTIFIER, c->name,
                    fn, repr_time(start, a));
    if (tolerance_defined && !(isfinite(tolerance) && tolerance > 0.0))
        return fail(c, "%s '%s': %s: tolerance = %s must be finite and > 0", FMU_IDENTIFIER,
                    c->name, fn, repr_time(tolerance, a));
    if (stop_defined && !isfinite(stop))
        return fail(c, "%s '%s': %s: stopTime = %s is not finite", FMU_IDENTIFIER, c->name,
                    fn, repr_time(stop, a));
    if (stop_defined && stop < start)
        return fail(c, "%s '%s': %s: stopTime = %s s is before startTime = %s s",
                    FMU_IDENTIFIER, c->name, fn, repr_time(stop, a), repr_time(start, b));
    c->now.v.time = start;              /* no output can have been read before */
    c->now.v.stop_defined = stop_defined ? 1 : 0;
    c->now.v.stop_time = stop_defined ? stop : 0.0;
    return STATUS_OK;
}

/* a communication step from t0 by h (the inputs held); OK, DISCARD (the state stepFailed)
 * or ERROR (a time or step size that is not finite, a step size <= 0, a step past the
 * stopTime: the standard asks for an error there; ``fn``: the layer's function) */
static Status do_step(Instance *c, const char *fn, double t0, double h)
{
    Values *v;
    char msg[1024], t[40], hs[40];
    int i, rc, bad;
    if (!isfinite(t0) || !isfinite(h))
        return fail(c, "%s '%s': %s(%s, %s): the communication point and the step size must be "
                    "finite", FMU_IDENTIFIER, c->name, fn, repr_time(t0, t), repr_time(h, hs));
    if (h <= 0.0)
        return fail(c, "%s '%s': %s(%s, %s): the step size must be > 0", FMU_IDENTIFIER,
                    c->name, fn, repr_time(t0, t), repr_time(h, hs));
    if (c->now.v.stop_defined
        && t0 + h - c->now.v.stop_time > STOP_TOL * fmax(1.0, fabs(c->now.v.stop_time))) {
        char e[40], st[40];
        return fail(c, "%s '%s': %s(%s, %s): the step ends at t = %s s, past stopTime = %s s "
                    "(" SETUP_NAME ")", FMU_IDENTIFIER, c->name, fn, repr_time(t0, t),
                    repr_time(h, hs), repr_time(t0 + h, e), repr_time(c->now.v.stop_time, st));
    }
    if (configure(c)) return STATUS_ERROR;
    v = &c->now.v;
    bad = bad_input(c, msg, sizeof msg);
#ifndef MODEL_STEP_CHECKS_INPUTS
    if (bad)                                    /* the step cannot be taken at all */
        return fail(c, "%s '%s' cannot step at t = %s s: %s", FMU_IDENTIFIER, c->name,
                    repr_time(t0, t), msg);
#endif
    /* a feedthrough role's outputs at the start of the step, as a host reading them sees
     * (not from an input that is not finite: model_step refuses the step) */
    if (MODEL_FEEDTHROUGH && v->stale && !bad) {
        TELL_INIT(c);
        if (model_evaluate(&c->now.setup, v->time, v->u, &v->x, v->y, msg, sizeof msg))
            return discard(c, "%s '%s' failed at t = %s s: %s", FMU_IDENTIFIER, c->name,
                           repr_time(t0, t), msg);
    }
    rc = model_step(&c->now.setup, t0, h, v->u, &v->x, v->y, msg, sizeof msg);
    if (rc == MODEL_STEP_REFUSED)
        return fail(c, "%s '%s' failed at t = %s s: %s", FMU_IDENTIFIER, c->name,
                    repr_time(t0, t), msg);
    if (rc)
        return discard(c, "%s '%s' failed at t = %s s: %s", FMU_IDENTIFIER, c->name,
                       repr_time(t0, t), msg);
    v->stale = MODEL_REEVALUATE_AFTER_STEP;
    v->time = t0 + h;
    for (i = 0; i < N_OUTPUTS; i++)
        if (!isfinite(v->y[i]))
            return discard(c, "%s '%s': output %s is not finite at t = %s s", FMU_IDENTIFIER,
                           c->name, MODEL_OUTPUT_NAMES[i], repr_time(v->time, t));
    return STATUS_OK;
}

/* ------------------------------------------------------------------ Model Exchange */

#ifdef FMI_MODEL_EXCHANGE
static Status set_time(Instance *c, double t)
{
    c->now.v.time = t;
    c->now.v.stale = 1;
    return STATUS_OK;
}

/* the continuous state x (nx of them: N_STATES) */
static Status set_states(Instance *c, const char *fn, const double x[], size_t nx)
{
    if (nx != N_STATES)
        return fail(c, "%s: nx = %lu, but the FMU has %d continuous states", fn,
                    (unsigned long)nx, N_STATES);
    if (configure(c)) return STATUS_ERROR;
    model_set_states(&c->now.v.x, x);
    c->now.v.stale = 1;
    return STATUS_OK;
}

static Status get_states(Instance *c, const char *fn, double x[], size_t nx)
{
    if (nx != N_STATES)
        return fail(c, "%s: nx = %lu, but the FMU has %d continuous states", fn,
                    (unsigned long)nx, N_STATES);
    if (configure(c)) return STATUS_ERROR;
    model_get_states(&c->now.v.x, x);
    return STATUS_OK;
}

static Status get_derivatives(Instance *c, const char *fn, double dx[], size_t nx)
{
    if (nx != N_STATES)
        return fail(c, "%s: nx = %lu, but the FMU has %d continuous states", fn,
                    (unsigned long)nx, N_STATES);
    return derivatives(c, fn, dx);
}

/* the nominal of every state: 1 (no scaling) */
static Status get_nominals(Instance *c, const char *fn, double x[], size_t nx)
{
    size_t i;
    if (nx != N_STATES)
        return fail(c, "%s: nx = %lu, but the FMU has %d continuous states", fn,
                    (unsigned long)nx, N_STATES);
    for (i = 0; i < nx; i++) x[i] = 1.0;
    return STATUS_OK;
}

/* no event indicator */
static Status get_event_indicators(Instance *c, const char *fn, size_t ni)
{
    if (ni != 0) return fail(c, "%s: ni = %lu, but the FMU has no event indicator", fn,
                             (unsigned long)ni);
    return STATUS_OK;
}
#endif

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

/* 1 if s is one of the FMU states the instance gave and has not freed (compared, never
 * read: a pointer freed already, another instance's or made up is not dereferenced) */
static int own_state(const Instance *c, const void *s)
{
    const Snapshot *p;
    for (p = c->states; p != NULL; p = p->next)
        if ((const void *)p == s) return 1;
    return 0;
}

/* the refusal of an FMU state that is not the instance's own */
static Status not_own(Instance *c, const char *fn)
{
    return fail(c, "%s: not an FMU state of this instance (freed already, or not returned by "
                "its fmiXGetFMUState or fmiXDeSerializeFMUState)", fn);
}

static void link_state(Instance *c, Snapshot *s)
{
    s->next = c->states;
    c->states = s;
}

static void unlink_state(Instance *c, Snapshot *s)
{
    Snapshot **p;
    for (p = &c->states; *p != NULL; p = &(*p)->next)
        if (*p == s) {
            *p = s->next;
            return;
        }
}

/* the instance's state into *state: a new FMU state if *state is NULL, else the one it
 * points to (which must be the instance's own), updated in place */
static Status get_snapshot(Instance *c, const char *fn, void **state)
{
    Snapshot *s = (Snapshot *)*state;
    if (s != NULL) {
        if (!own_state(c, s)) return not_own(c, fn);
        if (copy_snapshot(s, &c->now)) return fail(c, "%s: out of memory", fn);
        return STATUS_OK;
    }
    s = (Snapshot *)calloc(1, sizeof *s);
    if (s == NULL || copy_snapshot(s, &c->now)) {
        free_snapshot(s);
        return fail(c, "%s: out of memory", fn);
    }
    link_state(c, s);
    *state = s;
    return STATUS_OK;
}

static Status set_snapshot(Instance *c, const char *fn, const void *state)
{
    if (!own_state(c, state)) return not_own(c, fn);
    if (copy_snapshot(&c->now, (const Snapshot *)state)) return fail(c, "%s: out of memory", fn);
    return STATUS_OK;
}

/* fmiXFreeFMUState: *state freed and NULL (nothing to do for NULL) */
static Status release_snapshot(Instance *c, const char *fn, void **state)
{
    if (state == NULL || *state == NULL) return STATUS_OK;
    if (!own_state(c, *state)) return not_own(c, fn);
    unlink_state(c, (Snapshot *)*state);
    free_snapshot((Snapshot *)*state);
    *state = NULL;
    return STATUS_OK;
}

/* Serialized form: a header (a tag, the values as one block, whether the parameters were
 * validated), then the Strings, each NUL-terminated. The setup is built again from the
 * parameters on deserialization (a table read again). */
#define STATE_MAGIC "deburr-" FMU_IDENTIFIER "-state-3"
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

static Status serialized_size(Instance *c, const char *fn, const void *state, size_t *size)
{
    if (!own_state(c, state)) return not_own(c, fn);
    *size = sizeof(Header) + strings_len(((const Snapshot *)state)->s);
    return STATUS_OK;
}

static Status serialize(Instance *c, const char *fn, const void *state, unsigned char *bytes,
                        size_t size)
{
    const Snapshot *s = (const Snapshot *)state;
    Header hd;
    size_t k;
    int i;
    if (!own_state(c, state)) return not_own(c, fn);
    if (size < sizeof hd + strings_len(s->s))
        return fail(c, "%s: size = %lu is too small (the state takes %lu bytes)", fn,
                    (unsigned long)size, (unsigned long)(sizeof hd + strings_len(s->s)));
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
    return STATUS_OK;
}

static Status deserialize(Instance *c, const char *fn, const unsigned char *bytes, size_t size,
                          void **state)
{
    Snapshot *s;
    Header hd;
    char msg[1024];
    size_t k;
    int i;
    if (*state != NULL && !own_state(c, *state)) return not_own(c, fn);
    if (size < sizeof hd) return fail(c, "%s: not a " FMU_IDENTIFIER " state", fn);
    memcpy(&hd, bytes, sizeof hd);
    if (strncmp(hd.magic, STATE_MAGIC, sizeof hd.magic) != 0 || hd.strings_len > size - sizeof hd
        || (N_STRINGS > 0 && bytes[sizeof hd + hd.strings_len - 1] != '\0')
        || hd.v.state == 0 || (hd.v.state & (hd.v.state - 1)) != 0
        || hd.v.state > STATE_CONFIGURATION_MODE)
        return fail(c, "%s: not a " FMU_IDENTIFIER " state", fn);
    s = (Snapshot *)calloc(1, sizeof *s);
    if (s == NULL) return fail(c, "%s: out of memory", fn);
    memcpy(&s->v, &hd.v, sizeof s->v);
    for (i = 0, k = sizeof hd; i < N_STRINGS; i++) {
        if (k >= sizeof hd + hd.strings_len) {
            free_snapshot(s);
            return fail(c, "%s: not a " FMU_IDENTIFIER " state", fn);
        }
        s->s[i] = dup_string((const char *)bytes + k);
        if (s->s[i] == NULL) {
            free_snapshot(s);
            return fail(c, "%s: out of memory", fn);
        }
        k += strlen(s->s[i]) + 1;
    }
    if (hd.configured) {
        if (model_setup(&s->setup, s->v.p, (const char *const *)s->s, msg, sizeof msg)) {
            free_snapshot(s);
            return fail(c, "%s: %s", fn, msg);
        }
        s->configured = 1;
    }
    if (*state) {                       /* the state given is replaced by this one */
        unlink_state(c, (Snapshot *)*state);
        free_snapshot((Snapshot *)*state);
    }
    link_state(c, s);
    *state = s;
    return STATUS_OK;
}

#endif
