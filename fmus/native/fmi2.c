/* The FMI 2.0 interface shared by every native role: co-simulation, and Model Exchange when
 * compiled with FMI_MODEL_EXCHANGE (fmi2me.c).
 *
 * The FMI 2.0 state table, entry macro, types and callbacks live here; the values of an
 * instance, logging, get/set of the variables, the step and the FMU state are the layer's
 * core (instance.h, shared with the FMI 3.0 layer fmi3.c); a role supplies its value
 * references (config.h) and its equations (model.c, through the functions of role.h).
 * Semantics follow the Python FMUs (fmus/slavebase.py):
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
 * - arguments the standard rules out are refused (fmi2Error, logged): a NULL or blank
 *   instance name, non-finite times, a tolerance <= 0, a stopTime before the start, a step
 *   size <= 0, a step past the stopTime, NULL pointers, strings and categories, an FMU
 *   state that is not one the instance gave and has not freed (instance.h keeps them in a
 *   list: a freed or foreign pointer is compared, never read);
 * - errors and discards are always logged, whatever loggingOn says (as the Reference-FMUs
 *   do: logErrors = true); loggingOn switches the other messages.
 *
 * Unlike the Python FMUs, parameters (variability fixed) cannot be set after
 * fmi2ExitInitializationMode (fmi2Error), as the standard says.
 *
 * Model Exchange (FMI 2.0, section 3.2.3): after fmi2ExitInitializationMode the instance is
 * in eventMode; there are no events (no event indicator, no time event), so the host goes
 * on to continuousTimeMode, sets the time, the continuous states and the inputs, and reads
 * der(x) (the role's model_derivatives) and the outputs (model_continuous_outputs).
 */
#include "fpcontract.h"

#include "fmi2Functions.h"

#define FMI_STATUS fmi2Status
#define EXIT_INIT_NAME "fmi2ExitInitializationMode"
#define SETUP_NAME "fmi2SetupExperiment"
#include "instance.h"

/* ------------------------------------------------------------------ the state table */

/* the standard's names of the states (FMI 2.0, sections 3.2.3 and 4.2.4), for the messages */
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
    case STATE_EVENT_MODE: return "eventMode";
    case STATE_CONTINUOUS_TIME_MODE: return "continuousTimeMode";
    case STATE_CONFIGURATION_MODE: break;       /* FMI 3.0 only */
    }
    return "unknown";
}

/* the slave is initialized: stepComplete, stepInProgress, stepFailed, stepCanceled */
#define SLAVE_INITIALIZED (STATE_STEP_COMPLETE | STATE_STEP_IN_PROGRESS | STATE_STEP_FAILED \
                           | STATE_STEP_CANCELED)
/* the model is initialized (Model Exchange): eventMode, continuousTimeMode */
#define MODEL_INITIALIZED (STATE_EVENT_MODE | STATE_CONTINUOUS_TIME_MODE)
/* every state of an instance but fatal, and but stepInProgress as well */
#define NOT_FATAL (STATE_INSTANTIATED | STATE_INITIALIZATION_MODE | SLAVE_INITIALIZED \
                   | MODEL_INITIALIZED | STATE_TERMINATED | STATE_ERROR)
#define AT_REST (NOT_FATAL & ~STATE_STEP_IN_PROGRESS)
/* where the variables can be read: from initialization mode on (the values in error only
 * for debugging) */
#define READABLE (STATE_INITIALIZATION_MODE | (SLAVE_INITIALIZED & ~STATE_STEP_IN_PROGRESS) \
                  | MODEL_INITIALIZED | STATE_TERMINATED | STATE_ERROR)
/* where the variables can be set (the causality and variability decide further) */
#define SETTABLE (STATE_INSTANTIATED | STATE_INITIALIZATION_MODE | STATE_STEP_COMPLETE \
                  | MODEL_INITIALIZED)

/* The states in which each function may be called (FMI 2.0, section 4.2.4: the table of
 * the co-simulation calling sequence; section 3.2.3: that of Model Exchange). An instance
 * is of one interface and never enters the other's states, so one table serves both.
 * fmi2GetTypesPlatform, fmi2GetVersion and fmi2Instantiate have no instance;
 * fmi2FreeInstance releases one in any state, fatal included (its memory is intact: only
 * freeing it is left). */
enum {
    ALLOWED_fmi2SetDebugLogging = NOT_FATAL,
    ALLOWED_fmi2FreeInstance = NOT_FATAL | STATE_FATAL,
    ALLOWED_fmi2SetupExperiment = STATE_INSTANTIATED,
    ALLOWED_fmi2EnterInitializationMode = STATE_INSTANTIATED,
    ALLOWED_fmi2ExitInitializationMode = STATE_INITIALIZATION_MODE,
    ALLOWED_fmi2Terminate = STATE_STEP_COMPLETE | STATE_STEP_FAILED | MODEL_INITIALIZED,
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
    /* co-simulation */
    ALLOWED_fmi2SetRealInputDerivatives = STATE_INSTANTIATED | STATE_INITIALIZATION_MODE
                                          | STATE_STEP_COMPLETE,
    ALLOWED_fmi2GetRealOutputDerivatives = (SLAVE_INITIALIZED & ~STATE_STEP_IN_PROGRESS)
                                           | STATE_TERMINATED | STATE_ERROR,
    ALLOWED_fmi2DoStep = STATE_STEP_COMPLETE,
    ALLOWED_fmi2CancelStep = STATE_STEP_IN_PROGRESS,
    ALLOWED_fmi2GetStatus = (SLAVE_INITIALIZED & ~STATE_STEP_CANCELED) | STATE_TERMINATED,
    ALLOWED_fmi2GetRealStatus = ALLOWED_fmi2GetStatus,
    ALLOWED_fmi2GetIntegerStatus = ALLOWED_fmi2GetStatus,
    ALLOWED_fmi2GetBooleanStatus = ALLOWED_fmi2GetStatus,
    ALLOWED_fmi2GetStringStatus = ALLOWED_fmi2GetStatus,
    /* Model Exchange */
    ALLOWED_fmi2EnterEventMode = MODEL_INITIALIZED,
    ALLOWED_fmi2NewDiscreteStates = STATE_EVENT_MODE,
    ALLOWED_fmi2EnterContinuousTimeMode = STATE_EVENT_MODE,
    ALLOWED_fmi2CompletedIntegratorStep = STATE_CONTINUOUS_TIME_MODE,
    ALLOWED_fmi2SetTime = MODEL_INITIALIZED,
    ALLOWED_fmi2SetContinuousStates = STATE_CONTINUOUS_TIME_MODE,
    ALLOWED_fmi2GetEventIndicators = STATE_INITIALIZATION_MODE | MODEL_INITIALIZED
                                     | STATE_TERMINATED | STATE_ERROR,
    ALLOWED_fmi2GetContinuousStates = ALLOWED_fmi2GetEventIndicators,
    ALLOWED_fmi2GetDerivatives = MODEL_INITIALIZED | STATE_TERMINATED | STATE_ERROR,
    ALLOWED_fmi2GetNominalsOfContinuousStates = STATE_INSTANTIATED | MODEL_INITIALIZED
                                                | STATE_TERMINATED | STATE_ERROR
};

/* The entry of every function of an instance (its argument `comp`): the instance `c`,
 * NULL refused, the state checked against the table (ALLOWED_<function>). The function's
 * name in messages is __func__. */
#define BEGIN_FUNCTION(F) \
    Instance *c = (Instance *)comp; \
    if (c == NULL) return fmi2Error; \
    if (!allowed(c, ALLOWED_##F, __func__)) return fmi2Error

/* ------------------------------------------------------------------ logging */

/* the host's fmi2CallbackLogger, which treats the message as a printf format: '%' escaped */
static void emit(const Instance *c, Status status, const char *category, const char *msg)
{
    char esc[4096];
    size_t i, k = 0;
    for (i = 0; msg[i] && k + 2 < sizeof esc; i++) {
        if (msg[i] == '%') esc[k++] = '%';
        esc[k++] = msg[i];
    }
    esc[k] = '\0';
    ((fmi2CallbackLogger)c->logger)(c->env, c->name ? c->name : FMU_IDENTIFIER,
                                    (fmi2Status)status, category, esc);
}

/* ------------------------------------------------------------------ common functions */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    size_t i;
    BEGIN_FUNCTION(fmi2SetDebugLogging);
    ARRAY(categories, nCategories);
    for (i = 0; i < nCategories; i++)
        if (categories[i] == NULL)
            return (fmi2Status)fail(c, "%s: categories[%lu] must not be NULL", __func__,
                                    (unsigned long)i);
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

#ifdef FMI_MODEL_EXCHANGE
#define FMU_TYPE fmi2ModelExchange
#define FMU_TYPE_WORDS "Model Exchange"
#else
#define FMU_TYPE fmi2CoSimulation
#define FMU_TYPE_WORDS "co-simulation"
#endif

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn)
{
    Instance *c;
    (void)fmuResourceLocation;          /* no resources: any location will do */
    (void)visible;
    if (functions == NULL) return NULL;  /* no logger to say why */
    if (blank(instanceName)) {
        early_error(functions, instanceName,
                    FMU_IDENTIFIER ": fmi2Instantiate: instanceName must not be NULL or empty");
        return NULL;
    }
    if (fmuType != FMU_TYPE) {
        early_error(functions, instanceName, FMU_IDENTIFIER " supports " FMU_TYPE_WORDS " only");
        return NULL;
    }
    if (fmuGUID == NULL || strcmp(fmuGUID, FMU_GUID) != 0) {
        early_error(functions, instanceName,
                    FMU_IDENTIFIER ": wrong GUID (expected " FMU_GUID ")");
        return NULL;
    }
    c = new_instance(instanceName, loggingOn);
    if (c == NULL) return NULL;
    if (functions) {
        c->env = functions->componentEnvironment;
        c->logger = (HostLogger)functions->logger;
    }
    return c;
}

void fmi2FreeInstance(fmi2Component comp)
{
    Instance *c = (Instance *)comp;
    if (c == NULL || !allowed(c, ALLOWED_fmi2FreeInstance, __func__)) return;
    free_instance(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    BEGIN_FUNCTION(fmi2SetupExperiment);
    return (fmi2Status)set_experiment(c, __func__, toleranceDefined, tolerance, startTime,
                                      stopTimeDefined, stopTime);
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp)
{
    BEGIN_FUNCTION(fmi2EnterInitializationMode);
    c->now.v.state = STATE_INITIALIZATION_MODE;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp)
{
    BEGIN_FUNCTION(fmi2ExitInitializationMode);
    if (exit_initialization(c) != STATUS_OK) return fmi2Error;
#ifdef FMI_MODEL_EXCHANGE
    c->now.v.state = STATE_EVENT_MODE;
#else
    c->now.v.state = STATE_STEP_COMPLETE;
#endif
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
    return (fmi2Status)reset(c);
}

/* ------------------------------------------------------------------ get / set */

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[])
{
    BEGIN_FUNCTION(fmi2GetReal);
    ARRAY(vr, nvr);
    ARRAY(value, nvr);
    return (fmi2Status)get_real(c, __func__, vr, nvr, value);
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[])
{
    BEGIN_FUNCTION(fmi2SetReal);
    ARRAY(vr, nvr);
    ARRAY(value, nvr);
    return (fmi2Status)set_real(c, __func__, vr, nvr, value);
}

fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[])
{
    BEGIN_FUNCTION(fmi2GetString);
    ARRAY(vr, nvr);
    ARRAY(value, nvr);
    return (fmi2Status)get_string(c, __func__, vr, nvr, value);
}

fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[])
{
    size_t i;
    BEGIN_FUNCTION(fmi2SetString);
    ARRAY(vr, nvr);
    ARRAY(value, nvr);
    for (i = 0; i < nvr; i++)
        if (value[i] == NULL)
            return (fmi2Status)fail(c, "%s: value[%lu] must not be NULL", __func__,
                                    (unsigned long)i);
    return (fmi2Status)set_string(c, __func__, vr, nvr, value);
}

/* the roles have no Integer and no Boolean variable: nothing to get or set */
#define NO_VARIABLES(F, T) \
    fmi2Status F(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, T value[]) \
    { \
        BEGIN_FUNCTION(F); \
        (void)vr; (void)value; \
        if (nvr == 0) return fmi2OK; \
        return (fmi2Status)fail(c, "%s: the FMU has no variables of this type", __func__); \
    }
NO_VARIABLES(fmi2GetInteger, fmi2Integer)
NO_VARIABLES(fmi2GetBoolean, fmi2Boolean)
NO_VARIABLES(fmi2SetInteger, const fmi2Integer)
NO_VARIABLES(fmi2SetBoolean, const fmi2Boolean)

/* ------------------------------------------------------------------ FMU state */

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *state)
{
    BEGIN_FUNCTION(fmi2GetFMUstate);
    NOT_NULL(state);
    return (fmi2Status)get_snapshot(c, __func__, state);
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state)
{
    BEGIN_FUNCTION(fmi2SetFMUstate);
    NOT_NULL(state);
    return (fmi2Status)set_snapshot(c, __func__, state);
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *state)
{
    BEGIN_FUNCTION(fmi2FreeFMUstate);
    return (fmi2Status)release_snapshot(c, __func__, state);
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate state, size_t *size)
{
    BEGIN_FUNCTION(fmi2SerializedFMUstateSize);
    NOT_NULL(state);
    NOT_NULL(size);
    return (fmi2Status)serialized_size(c, __func__, state, size);
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate state, fmi2Byte bytes[],
                                 size_t size)
{
    BEGIN_FUNCTION(fmi2SerializeFMUstate);
    NOT_NULL(state);
    NOT_NULL(bytes);
    return (fmi2Status)serialize(c, __func__, state, (unsigned char *)bytes, size);
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte bytes[], size_t size,
                                   fmi2FMUstate *state)
{
    BEGIN_FUNCTION(fmi2DeSerializeFMUstate);
    NOT_NULL(bytes);
    NOT_NULL(state);
    return (fmi2Status)deserialize(c, __func__, (const unsigned char *)bytes, size, state);
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[], fmi2Real dvUnknown[])
{
    BEGIN_FUNCTION(fmi2GetDirectionalDerivative);
    (void)vUnknown_ref; (void)nUnknown; (void)vKnown_ref; (void)nKnown; (void)dvKnown; (void)dvUnknown;
    return (fmi2Status)fail(c, "%s: not provided (providesDirectionalDerivative = false)",
                            __func__);
}

/* ------------------------------------------------------------------ co-simulation */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    BEGIN_FUNCTION(fmi2SetRealInputDerivatives);
    (void)vr; (void)order; (void)value;
    if (nvr == 0) return fmi2OK;
    return (fmi2Status)fail(c, "%s: canInterpolateInputs = false", __func__);
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    BEGIN_FUNCTION(fmi2GetRealOutputDerivatives);
    (void)vr; (void)order; (void)value;
    if (nvr == 0) return fmi2OK;
    return (fmi2Status)fail(c, "%s: maxOutputDerivativeOrder = 0", __func__);
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    BEGIN_FUNCTION(fmi2DoStep);
    (void)noSetFMUStatePriorToCurrentPoint;
    return (fmi2Status)do_step(c, __func__, currentCommunicationPoint, communicationStepSize);
}

fmi2Status fmi2CancelStep(fmi2Component comp)
{
    BEGIN_FUNCTION(fmi2CancelStep);     /* never in progress: steps are synchronous */
    return (fmi2Status)fail(c, "%s: steps are not asynchronous", __func__);
}

fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Status *value)
{
    BEGIN_FUNCTION(fmi2GetStatus);
    (void)s; (void)value;
    return (fmi2Status)fail(c, "%s: steps are not asynchronous", __func__);
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *value)
{
    BEGIN_FUNCTION(fmi2GetRealStatus);
    NOT_NULL(value);
    if (s != fmi2LastSuccessfulTime)
        return (fmi2Status)fail(c, "%s: only fmi2LastSuccessfulTime", __func__);
    *value = c->now.v.time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Integer *value)
{
    BEGIN_FUNCTION(fmi2GetIntegerStatus);
    (void)s; (void)value;
    return (fmi2Status)fail(c, "%s: no integer status", __func__);
}

fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Boolean *value)
{
    BEGIN_FUNCTION(fmi2GetBooleanStatus);
    NOT_NULL(value);
    if (s != fmi2Terminated) return (fmi2Status)fail(c, "%s: only fmi2Terminated", __func__);
    /* after a discarded step the FMU cannot go on (a host such as fmpy then stops) */
    *value = c->now.v.state == STATE_STEP_FAILED ? fmi2True : fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind s, fmi2String *value)
{
    BEGIN_FUNCTION(fmi2GetStringStatus);
    (void)s; (void)value;
    return (fmi2Status)fail(c, "%s: no string status", __func__);
}

/* ------------------------------------------------------------------ Model Exchange */

#ifdef FMI_MODEL_EXCHANGE
fmi2Status fmi2EnterEventMode(fmi2Component comp)
{
    BEGIN_FUNCTION(fmi2EnterEventMode);
    c->now.v.state = STATE_EVENT_MODE;
    return fmi2OK;
}

/* no event: nothing changes, no time event ahead */
fmi2Status fmi2NewDiscreteStates(fmi2Component comp, fmi2EventInfo *info)
{
    BEGIN_FUNCTION(fmi2NewDiscreteStates);
    NOT_NULL(info);
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = fmi2False;
    info->nextEventTimeDefined = fmi2False;
    info->nextEventTime = 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component comp)
{
    BEGIN_FUNCTION(fmi2EnterContinuousTimeMode);
    c->now.v.state = STATE_CONTINUOUS_TIME_MODE;
    return fmi2OK;
}

/* no step event: the host integrates on */
fmi2Status fmi2CompletedIntegratorStep(fmi2Component comp, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation)
{
    BEGIN_FUNCTION(fmi2CompletedIntegratorStep);
    (void)noSetFMUStatePriorToCurrentPoint;
    NOT_NULL(enterEventMode);
    NOT_NULL(terminateSimulation);
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component comp, fmi2Real time)
{
    BEGIN_FUNCTION(fmi2SetTime);
    return (fmi2Status)set_time(c, time);
}

fmi2Status fmi2SetContinuousStates(fmi2Component comp, const fmi2Real x[], size_t nx)
{
    BEGIN_FUNCTION(fmi2SetContinuousStates);
    ARRAY(x, nx);
    return (fmi2Status)set_states(c, __func__, x, nx);
}

fmi2Status fmi2GetDerivatives(fmi2Component comp, fmi2Real derivatives[], size_t nx)
{
    BEGIN_FUNCTION(fmi2GetDerivatives);
    ARRAY(derivatives, nx);
    return (fmi2Status)get_derivatives(c, __func__, derivatives, nx);
}

fmi2Status fmi2GetEventIndicators(fmi2Component comp, fmi2Real eventIndicators[], size_t ni)
{
    BEGIN_FUNCTION(fmi2GetEventIndicators);
    (void)eventIndicators;
    return (fmi2Status)get_event_indicators(c, __func__, ni);
}

fmi2Status fmi2GetContinuousStates(fmi2Component comp, fmi2Real x[], size_t nx)
{
    BEGIN_FUNCTION(fmi2GetContinuousStates);
    ARRAY(x, nx);
    return (fmi2Status)get_states(c, __func__, x, nx);
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component comp, fmi2Real x_nominal[], size_t nx)
{
    BEGIN_FUNCTION(fmi2GetNominalsOfContinuousStates);
    ARRAY(x_nominal, nx);
    return (fmi2Status)get_nominals(c, __func__, x_nominal, nx);
}
#endif
