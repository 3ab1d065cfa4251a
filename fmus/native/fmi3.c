/* The FMI 3.0 interface shared by every native role: co-simulation, and Model Exchange when
 * compiled with FMI_MODEL_EXCHANGE (fmi3me.c).
 *
 * The FMI 3.0 state table, entry macro, types and callbacks live here; the rest is the
 * layer's core (instance.h), the same as the FMI 2.0 layer's (fmi2.c): the same role hooks
 * (role.h), the same values, checks, messages, step and FMU state. So an FMI 3.0 FMU of a
 * role gives the doubles of its FMI 2.0 twin. What differs:
 *
 * - the states are FMI 3.0's (its state machines of co-simulation and Model Exchange),
 *   named in its words: "fmi3DoStep: not allowed in state InitializationMode";
 * - Real variables are Float64 scalars; the FMU has no other numeric type, no clock, no
 *   structural parameter (fmi3EnterConfigurationMode is refused), no event mode in
 *   co-simulation (hasEventMode = false: fmi3InstantiateCoSimulation with eventModeUsed is
 *   refused);
 * - fmi3DoStep answers eventHandlingNeeded = false, earlyReturn = false, the end of the last
 *   successful step as lastSuccessfulTime, and terminateSimulation = true after a discarded
 *   step (the state StepDiscarded: the FMU cannot go on, as fmi2GetBooleanStatus(
 *   fmi2Terminated) says in FMI 2.0);
 * - the logger has no instance name: the messages name the instance where they did.
 *
 * Compiled with FMI_CLOCKED (fmi3clocked.c), a sampled role's samples t0 + k T are the
 * activations of an input clock (config.h MODEL_CLOCK_VR): a fixed periodic Clock whose
 * interval is the period parameter (MODEL_CLOCK_PERIOD), with no shift from the start time;
 * the FMU has an event mode (hasEventMode = true). Instantiated with eventModeUsed, it is
 * in Event Mode after fmi3ExitInitializationMode, the importer activates the clock there
 * and in every Event Mode at a sample instant (fmi3SetClock), ends a communication step at
 * each instant, and fmi3DoStep takes the sample of the activation at the step's start: the
 * same samples, from the same inputs, as the unclocked FMU takes. A step that holds an
 * instant the importer did not activate is refused. Instantiated without event mode (an
 * importer that knows no clocks), it samples on its own, as the unclocked FMU.
 */
#include "fpcontract.h"

#include "fmi3Functions.h"

#define FMI_STATUS fmi3Status
#define EXIT_INIT_NAME "fmi3ExitInitializationMode"
#define SETUP_NAME "fmi3EnterInitializationMode"
/* the independent variable time: after every role's variables (orchestration/build/
 * native_md.py TIME_VR declares it) */
#define VR_TIME 2147483647u
#include "instance.h"

/* ------------------------------------------------------------------ the state table */

/* the standard's names of the states (FMI 3.0), for the messages */
static const char *state_name(State s)
{
    switch (s) {
    case STATE_INSTANTIATED: return "Instantiated";
    case STATE_CONFIGURATION_MODE: return "ConfigurationMode";
    case STATE_INITIALIZATION_MODE: return "InitializationMode";
    case STATE_EVENT_MODE: return "EventMode";
    case STATE_CONTINUOUS_TIME_MODE: return "ContinuousTimeMode";
    case STATE_STEP_COMPLETE: return "StepMode";
    case STATE_STEP_FAILED: return "StepDiscarded";
    case STATE_TERMINATED: return "Terminated";
    case STATE_ERROR: return "Error";
    case STATE_FATAL: return "Fatal";
    case STATE_STEP_IN_PROGRESS:                /* FMI 2.0 only */
    case STATE_STEP_CANCELED:
        break;
    }
    return "unknown";
}

/* Step Mode, and Step Mode after a discarded step */
#define STEPPING (STATE_STEP_COMPLETE | STATE_STEP_FAILED)
/* Model Exchange after initialization */
#define MODEL_INITIALIZED (STATE_EVENT_MODE | STATE_CONTINUOUS_TIME_MODE)
/* every state of an instance but fatal */
#define NOT_FATAL (STATE_INSTANTIATED | STATE_CONFIGURATION_MODE | STATE_INITIALIZATION_MODE \
                   | MODEL_INITIALIZED | STEPPING | STATE_TERMINATED | STATE_ERROR)
/* where the variables can be read: from initialization mode on (the values after an error
 * only for debugging) */
#define READABLE (STATE_INITIALIZATION_MODE | MODEL_INITIALIZED | STEPPING | STATE_TERMINATED \
                  | STATE_ERROR)
/* where a variable can be set (its causality and variability decide further): Float64
 * in Continuous-Time Mode too (continuous inputs), the others not */
#define SETTABLE (STATE_INSTANTIATED | STATE_INITIALIZATION_MODE | STATE_EVENT_MODE \
                  | STATE_STEP_COMPLETE)
#define SETTABLE_FLOAT (SETTABLE | STATE_CONTINUOUS_TIME_MODE)

/* The states in which each function may be called (FMI 3.0: the state machines of
 * co-simulation and of Model Exchange). An instance is of one interface and never enters
 * the other's states, so one table serves both. fmi3GetVersion and the fmi3Instantiate
 * functions have no instance; fmi3FreeInstance releases one in any state. */
enum {
    ALLOWED_fmi3SetDebugLogging = NOT_FATAL,
    ALLOWED_fmi3FreeInstance = NOT_FATAL | STATE_FATAL,
    ALLOWED_fmi3EnterInitializationMode = STATE_INSTANTIATED,
    ALLOWED_fmi3ExitInitializationMode = STATE_INITIALIZATION_MODE,
    ALLOWED_fmi3EnterEventMode = STATE_CONTINUOUS_TIME_MODE | STATE_STEP_COMPLETE,
    ALLOWED_fmi3Terminate = MODEL_INITIALIZED | STEPPING,
    ALLOWED_fmi3Reset = NOT_FATAL,
    /* getting and setting variable values */
    ALLOWED_fmi3GetFloat64 = READABLE,
    ALLOWED_fmi3SetFloat64 = SETTABLE_FLOAT,
    ALLOWED_fmi3GetString = READABLE,
    ALLOWED_fmi3SetString = SETTABLE,
    ALLOWED_fmi3GetFloat32 = READABLE,
    ALLOWED_fmi3GetInt8 = READABLE,
    ALLOWED_fmi3GetUInt8 = READABLE,
    ALLOWED_fmi3GetInt16 = READABLE,
    ALLOWED_fmi3GetUInt16 = READABLE,
    ALLOWED_fmi3GetInt32 = READABLE,
    ALLOWED_fmi3GetUInt32 = READABLE,
    ALLOWED_fmi3GetInt64 = READABLE,
    ALLOWED_fmi3GetUInt64 = READABLE,
    ALLOWED_fmi3GetBoolean = READABLE,
    ALLOWED_fmi3GetBinary = READABLE,
    ALLOWED_fmi3SetFloat32 = SETTABLE_FLOAT,
    ALLOWED_fmi3SetInt8 = SETTABLE,
    ALLOWED_fmi3SetUInt8 = SETTABLE,
    ALLOWED_fmi3SetInt16 = SETTABLE,
    ALLOWED_fmi3SetUInt16 = SETTABLE,
    ALLOWED_fmi3SetInt32 = SETTABLE,
    ALLOWED_fmi3SetUInt32 = SETTABLE,
    ALLOWED_fmi3SetInt64 = SETTABLE,
    ALLOWED_fmi3SetUInt64 = SETTABLE,
    ALLOWED_fmi3SetBoolean = SETTABLE,
    ALLOWED_fmi3SetBinary = SETTABLE,
#ifdef FMI_CLOCKED
    /* the input clock: activated in Event Mode, its interval and shift known from
     * initialization on; the rest is refused (with a message) in any state but fatal */
    ALLOWED_fmi3GetClock = STATE_EVENT_MODE,
    ALLOWED_fmi3SetClock = STATE_EVENT_MODE,
    ALLOWED_fmi3GetIntervalDecimal = STATE_INITIALIZATION_MODE | STATE_EVENT_MODE
                                     | STEPPING,
    ALLOWED_fmi3GetShiftDecimal = ALLOWED_fmi3GetIntervalDecimal,
#else
    /* the FMU has no clock: every clock function is refused, in any state but fatal */
    ALLOWED_fmi3GetClock = NOT_FATAL,
    ALLOWED_fmi3SetClock = NOT_FATAL,
    ALLOWED_fmi3GetIntervalDecimal = NOT_FATAL,
    ALLOWED_fmi3GetShiftDecimal = NOT_FATAL,
#endif
    ALLOWED_fmi3GetIntervalFraction = NOT_FATAL,
    ALLOWED_fmi3GetShiftFraction = NOT_FATAL,
    ALLOWED_fmi3SetIntervalDecimal = NOT_FATAL,
    ALLOWED_fmi3SetIntervalFraction = NOT_FATAL,
    ALLOWED_fmi3SetShiftDecimal = NOT_FATAL,
    ALLOWED_fmi3SetShiftFraction = NOT_FATAL,
    ALLOWED_fmi3ActivateModelPartition = 0,     /* Clock Activation Mode: never entered */
    /* variable dependencies, partial derivatives */
    ALLOWED_fmi3GetNumberOfVariableDependencies = NOT_FATAL & ~STATE_INSTANTIATED,
    ALLOWED_fmi3GetVariableDependencies = NOT_FATAL & ~STATE_INSTANTIATED,
    ALLOWED_fmi3GetDirectionalDerivative = READABLE,
    ALLOWED_fmi3GetAdjointDerivative = READABLE,
    /* the FMU state */
    ALLOWED_fmi3GetFMUState = NOT_FATAL,
    ALLOWED_fmi3SetFMUState = NOT_FATAL,
    ALLOWED_fmi3FreeFMUState = NOT_FATAL,
    ALLOWED_fmi3SerializedFMUStateSize = NOT_FATAL,
    ALLOWED_fmi3SerializeFMUState = NOT_FATAL,
    ALLOWED_fmi3DeserializeFMUState = NOT_FATAL,
    /* configuration (no structural parameter: refused) */
    ALLOWED_fmi3EnterConfigurationMode = STATE_INSTANTIATED | STATE_STEP_COMPLETE
                                         | STATE_EVENT_MODE,
    ALLOWED_fmi3ExitConfigurationMode = STATE_CONFIGURATION_MODE,
    /* discrete states (Event Mode) */
    ALLOWED_fmi3EvaluateDiscreteStates = STATE_EVENT_MODE,
    ALLOWED_fmi3UpdateDiscreteStates = STATE_EVENT_MODE,
    /* Model Exchange */
    ALLOWED_fmi3EnterContinuousTimeMode = STATE_EVENT_MODE,
    ALLOWED_fmi3CompletedIntegratorStep = STATE_CONTINUOUS_TIME_MODE,
    ALLOWED_fmi3SetTime = MODEL_INITIALIZED,
    ALLOWED_fmi3SetContinuousStates = STATE_CONTINUOUS_TIME_MODE,
    ALLOWED_fmi3GetContinuousStateDerivatives = STATE_INITIALIZATION_MODE | MODEL_INITIALIZED
                                                | STATE_TERMINATED | STATE_ERROR,
    ALLOWED_fmi3GetEventIndicators = ALLOWED_fmi3GetContinuousStateDerivatives,
    ALLOWED_fmi3GetContinuousStates = ALLOWED_fmi3GetContinuousStateDerivatives,
    ALLOWED_fmi3GetNominalsOfContinuousStates = ALLOWED_fmi3GetContinuousStateDerivatives,
    ALLOWED_fmi3GetNumberOfEventIndicators = NOT_FATAL,
    ALLOWED_fmi3GetNumberOfContinuousStates = NOT_FATAL,
    /* co-simulation */
    ALLOWED_fmi3EnterStepMode = STATE_EVENT_MODE,
    ALLOWED_fmi3GetOutputDerivatives = STEPPING | STATE_TERMINATED | STATE_ERROR,
    ALLOWED_fmi3DoStep = STATE_STEP_COMPLETE
};

/* The entry of every function of an instance (its argument `instance`): the instance `c`,
 * NULL refused, the state checked against the table (ALLOWED_<function>). The function's
 * name in messages is __func__. */
#define BEGIN_FUNCTION(F) \
    Instance *c = (Instance *)instance; \
    if (c == NULL) return fmi3Error; \
    if (!allowed(c, ALLOWED_##F, __func__)) return fmi3Error

/* FMI 3.0 arrays of scalar variables: nValues is nValueReferences */
#define SCALARS(nvr, nValues) do { \
        if ((nValues) != (nvr)) \
            return (fmi3Status)fail(c, "%s: nValues = %lu, but %lu scalar variables", \
                                    __func__, (unsigned long)(nValues), (unsigned long)(nvr)); \
    } while (0)

/* ------------------------------------------------------------------ logging */

static void emit(const Instance *c, Status status, const char *category, const char *msg)
{
    ((fmi3LogMessageCallback)c->logger)(c->env, (fmi3Status)status, category, msg);
}

/* ------------------------------------------------------------------ common functions */

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    BEGIN_FUNCTION(fmi3SetDebugLogging);
    (void)nCategories;
    (void)categories;
    c->logging_on = loggingOn ? 1 : 0;
    return fmi3OK;
}

static void early_error(fmi3InstanceEnvironment env, fmi3LogMessageCallback logMessage,
                        const char *msg)
{
    if (logMessage) logMessage(env, fmi3Error, "logStatusError", msg);
}

/* a new instance of this FMU's interface (me: Model Exchange), or NULL with a message */
static Instance *instantiate(int me, fmi3String instanceName, fmi3String token,
                             fmi3Boolean loggingOn, fmi3InstanceEnvironment env,
                             fmi3LogMessageCallback logMessage)
{
    Instance *c;
#ifdef FMI_MODEL_EXCHANGE
    if (!me) {
        early_error(env, logMessage, FMU_IDENTIFIER " supports Model Exchange only");
        return NULL;
    }
#else
    if (me) {
        early_error(env, logMessage, FMU_IDENTIFIER " supports co-simulation only");
        return NULL;
    }
#endif
    if (blank(instanceName)) {
        early_error(env, logMessage,
                    FMU_IDENTIFIER ": instanceName must not be NULL or empty");
        return NULL;
    }
    if (token == NULL || strcmp(token, FMU_GUID) != 0) {
        early_error(env, logMessage,
                    FMU_IDENTIFIER ": wrong instantiationToken (expected " FMU_GUID ")");
        return NULL;
    }
    c = new_instance(instanceName, loggingOn);
    if (c == NULL) return NULL;
    c->env = env;
    c->logger = (HostLogger)logMessage;
    return c;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage)
{
    (void)resourcePath;
    (void)visible;
    return instantiate(1, instanceName, instantiationToken, loggingOn, instanceEnvironment,
                       logMessage);
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible,
                                         fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
                                         fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate)
{
    (void)resourcePath;
    (void)visible;
    (void)earlyReturnAllowed;           /* steps never return early */
    (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables;
    (void)intermediateUpdate;
#ifdef FMI_CLOCKED
    {
        Instance *c = instantiate(0, instanceName, instantiationToken, loggingOn,
                                  instanceEnvironment, logMessage);
        if (c != NULL) c->event_mode_used = eventModeUsed ? 1 : 0;
        return c;
    }
#else
    if (eventModeUsed) {
        early_error(instanceEnvironment, logMessage,
                    FMU_IDENTIFIER " has no event mode (hasEventMode = false)");
        return NULL;
    }
    return instantiate(0, instanceName, instantiationToken, loggingOn, instanceEnvironment,
                       logMessage);
#endif
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName,
                                               fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible,
                                               fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage,
                                               fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible;
    (void)loggingOn; (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    early_error(instanceEnvironment, logMessage,
                FMU_IDENTIFIER " does not support scheduled execution");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance)
{
    Instance *c = (Instance *)instance;
    if (c == NULL || !allowed(c, ALLOWED_fmi3FreeInstance, __func__)) return;
    free_instance(c);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    BEGIN_FUNCTION(fmi3EnterInitializationMode);
    if (set_experiment(c, __func__, toleranceDefined, tolerance, startTime, stopTimeDefined,
                       stopTime) != STATUS_OK)
        return fmi3Error;
#ifdef FMI_CLOCKED
    c->now.v.t_start = startTime;
#endif
    c->now.v.state = STATE_INITIALIZATION_MODE;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    BEGIN_FUNCTION(fmi3ExitInitializationMode);
    if (exit_initialization(c) != STATUS_OK) return fmi3Error;
#ifdef FMI_MODEL_EXCHANGE
    c->now.v.state = STATE_EVENT_MODE;
#elif defined(FMI_CLOCKED)
    c->now.v.state = c->event_mode_used ? STATE_EVENT_MODE : STATE_STEP_COMPLETE;
#else
    c->now.v.state = STATE_STEP_COMPLETE;
#endif
    return fmi3OK;
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance)
{
    BEGIN_FUNCTION(fmi3EnterEventMode);
#ifdef FMI_MODEL_EXCHANGE
    c->now.v.state = STATE_EVENT_MODE;
    return fmi3OK;
#elif defined(FMI_CLOCKED)
    if (!c->event_mode_used)
        return (fmi3Status)fail(c, "%s: the instance was instantiated without event mode "
                                "(eventModeUsed = false)", __func__);
    c->now.v.state = STATE_EVENT_MODE;
    return fmi3OK;
#else
    return (fmi3Status)fail(c, "%s: the FMU has no event mode (hasEventMode = false)", __func__);
#endif
}

fmi3Status fmi3Terminate(fmi3Instance instance)
{
    BEGIN_FUNCTION(fmi3Terminate);
    c->now.v.state = STATE_TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance)
{
    BEGIN_FUNCTION(fmi3Reset);
    return (fmi3Status)reset(c);
}

/* ------------------------------------------------------------------ get / set */

/* fmi3ValueReference is the core's ValueRef (32 bits, unsigned) */
typedef char VALUE_REFERENCES_ARE_32_BITS[sizeof(fmi3ValueReference) == sizeof(ValueRef) ? 1 : -1];

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float64 values[], size_t nValues)
{
    BEGIN_FUNCTION(fmi3GetFloat64);
    ARRAY(valueReferences, nValueReferences);
    ARRAY(values, nValueReferences);
    SCALARS(nValueReferences, nValues);
    return (fmi3Status)get_real(c, __func__, (const ValueRef *)valueReferences,
                                nValueReferences, values);
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float64 values[], size_t nValues)
{
    BEGIN_FUNCTION(fmi3SetFloat64);
    ARRAY(valueReferences, nValueReferences);
    ARRAY(values, nValueReferences);
    SCALARS(nValueReferences, nValues);
    return (fmi3Status)set_real(c, __func__, (const ValueRef *)valueReferences,
                                nValueReferences, values);
}

fmi3Status fmi3GetString(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, fmi3String values[], size_t nValues)
{
    BEGIN_FUNCTION(fmi3GetString);
    ARRAY(valueReferences, nValueReferences);
    ARRAY(values, nValueReferences);
    SCALARS(nValueReferences, nValues);
    return (fmi3Status)get_string(c, __func__, (const ValueRef *)valueReferences,
                                  nValueReferences, values);
}

fmi3Status fmi3SetString(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, const fmi3String values[], size_t nValues)
{
    BEGIN_FUNCTION(fmi3SetString);
    ARRAY(valueReferences, nValueReferences);
    ARRAY(values, nValueReferences);
    SCALARS(nValueReferences, nValues);
    return (fmi3Status)set_string(c, __func__, (const ValueRef *)valueReferences,
                                  nValueReferences, values);
}

/* the roles have no variables of the other types: nothing to get or set */
#define NO_VARIABLES(F, T) \
    fmi3Status F(fmi3Instance instance, const fmi3ValueReference valueReferences[], \
                 size_t nValueReferences, T values[], size_t nValues) \
    { \
        BEGIN_FUNCTION(F); \
        (void)valueReferences; (void)values; (void)nValues; \
        if (nValueReferences == 0) return fmi3OK; \
        return (fmi3Status)fail(c, "%s: the FMU has no variables of this type", __func__); \
    }
NO_VARIABLES(fmi3GetFloat32, fmi3Float32)
NO_VARIABLES(fmi3GetInt8, fmi3Int8)
NO_VARIABLES(fmi3GetUInt8, fmi3UInt8)
NO_VARIABLES(fmi3GetInt16, fmi3Int16)
NO_VARIABLES(fmi3GetUInt16, fmi3UInt16)
NO_VARIABLES(fmi3GetInt32, fmi3Int32)
NO_VARIABLES(fmi3GetUInt32, fmi3UInt32)
NO_VARIABLES(fmi3GetInt64, fmi3Int64)
NO_VARIABLES(fmi3GetUInt64, fmi3UInt64)
NO_VARIABLES(fmi3GetBoolean, fmi3Boolean)
NO_VARIABLES(fmi3SetFloat32, const fmi3Float32)
NO_VARIABLES(fmi3SetInt8, const fmi3Int8)
NO_VARIABLES(fmi3SetUInt8, const fmi3UInt8)
NO_VARIABLES(fmi3SetInt16, const fmi3Int16)
NO_VARIABLES(fmi3SetUInt16, const fmi3UInt16)
NO_VARIABLES(fmi3SetInt32, const fmi3Int32)
NO_VARIABLES(fmi3SetUInt32, const fmi3UInt32)
NO_VARIABLES(fmi3SetInt64, const fmi3Int64)
NO_VARIABLES(fmi3SetUInt64, const fmi3UInt64)
NO_VARIABLES(fmi3SetBoolean, const fmi3Boolean)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, size_t valueSizes[], fmi3Binary values[],
                         size_t nValues)
{
    BEGIN_FUNCTION(fmi3GetBinary);
    (void)valueReferences; (void)valueSizes; (void)values; (void)nValues;
    if (nValueReferences == 0) return fmi3OK;
    return (fmi3Status)fail(c, "%s: the FMU has no variables of this type", __func__);
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues)
{
    BEGIN_FUNCTION(fmi3SetBinary);
    (void)valueReferences; (void)valueSizes; (void)values; (void)nValues;
    if (nValueReferences == 0) return fmi3OK;
    return (fmi3Status)fail(c, "%s: the FMU has no variables of this type", __func__);
}

/* ------------------------------------------------------------------ clocks */

#ifdef FMI_CLOCKED
#define NO_CLOCKS_MESSAGE "%s: the FMU's clock is a fixed periodic clock with a decimal " \
    "interval and shift (fmi3GetIntervalDecimal, fmi3GetShiftDecimal)"
#else
#define NO_CLOCKS_MESSAGE "%s: the FMU has no clocks"
#endif

#define NO_CLOCKS(F, PARAMS, UNUSED) \
    fmi3Status F PARAMS \
    { \
        BEGIN_FUNCTION(F); \
        UNUSED; \
        if (nValueReferences == 0) return fmi3OK; \
        return (fmi3Status)fail(c, NO_CLOCKS_MESSAGE, __func__); \
    }

#ifdef FMI_CLOCKED
#include "sampling.h"

/* the clock's interval T: the period parameter; its activations t_start + k T */
#define CLOCK_PERIOD(c) ((c)->now.v.p[MODEL_CLOCK_PERIOD])

/* 1 if every value reference is the clock's; else 0 with a message */
static int only_the_clock(Instance *c, const char *fn, const fmi3ValueReference vr[], size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (vr[i] != MODEL_CLOCK_VR) {
            fail(c, "%s: value reference %u is not a clock (the FMU's clock '%s' is %u)", fn,
                 (unsigned)vr[i], MODEL_CLOCK_NAME, (unsigned)MODEL_CLOCK_VR);
            return 0;
        }
    return 1;
}

/* 1 if t is an activation instant t_start + k T (within SAMPLE_TOL T, sampling.h) */
static int is_instant(const Instance *c, double t)
{
    const double T = CLOCK_PERIOD(c), t0 = c->now.v.t_start;
    return fabs(sample_time(t0, T, first_sample(t0, T, t)) - t) <= SAMPLE_TOL * T;
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, fmi3Clock values[])
{
    size_t i;
    BEGIN_FUNCTION(fmi3GetClock);
    ARRAY(valueReferences, nValueReferences);
    ARRAY(values, nValueReferences);
    if (!only_the_clock(c, __func__, valueReferences, nValueReferences)) return fmi3Error;
    for (i = 0; i < nValueReferences; i++)
        values[i] = c->now.v.clock_active ? fmi3ClockActive : fmi3ClockInactive;
    return fmi3OK;
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, const fmi3Clock values[])
{
    size_t i;
    char t[40], T[40];
    BEGIN_FUNCTION(fmi3SetClock);
    ARRAY(valueReferences, nValueReferences);
    ARRAY(values, nValueReferences);
    if (!only_the_clock(c, __func__, valueReferences, nValueReferences)) return fmi3Error;
    for (i = 0; i < nValueReferences; i++) {
        if (!values[i]) {
            c->now.v.clock_active = 0;
            c->now.v.tick_time = NAN;
            continue;
        }
        if (configure(c)) return fmi3Error;       /* the period is a valid parameter */
        if (!is_instant(c, c->now.v.time))
            return (fmi3Status)fail(c, "%s: the clock '%s' activates at the start time plus "
                                    "a multiple of T = %s s; t = %s s is no such instant",
                                    __func__, MODEL_CLOCK_NAME,
                                    repr_time(CLOCK_PERIOD(c), T), repr_time(c->now.v.time, t));
        c->now.v.clock_active = 1;
        c->now.v.tick_time = c->now.v.time;
    }
    return fmi3OK;
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, fmi3Float64 intervals[],
                                  fmi3IntervalQualifier qualifiers[])
{
    size_t i;
    BEGIN_FUNCTION(fmi3GetIntervalDecimal);
    ARRAY(valueReferences, nValueReferences);
    ARRAY(intervals, nValueReferences);
    ARRAY(qualifiers, nValueReferences);
    if (!only_the_clock(c, __func__, valueReferences, nValueReferences)) return fmi3Error;
    if (nValueReferences > 0 && configure(c)) return fmi3Error;
    for (i = 0; i < nValueReferences; i++) {
        intervals[i] = CLOCK_PERIOD(c);
        /* known from initialization on, and fixed from its end */
        qualifiers[i] = c->now.v.state == STATE_INITIALIZATION_MODE ? fmi3IntervalChanged
                                                                     : fmi3IntervalUnchanged;
    }
    return fmi3OK;
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, fmi3Float64 shifts[])
{
    size_t i;
    BEGIN_FUNCTION(fmi3GetShiftDecimal);
    ARRAY(valueReferences, nValueReferences);
    ARRAY(shifts, nValueReferences);
    if (!only_the_clock(c, __func__, valueReferences, nValueReferences)) return fmi3Error;
    for (i = 0; i < nValueReferences; i++) shifts[i] = 0.0;   /* from the start time */
    return fmi3OK;
}

/* With eventModeUsed: 1 if the step [t, t + h) holds no activation instant but one at t
 * that the importer activated; else 0 with a message (a step the layer refuses anyway, a
 * non-finite or negative one, is left to it). No loop: a huge step is answered at once. */
static int activated_within(Instance *c, double t, double h)
{
    const double T = CLOCK_PERIOD(c), t0 = c->now.v.t_start, tol = SAMPLE_TOL * T;
    long long k;
    double first, next;
    char a[40], b[40], d[40], e[40];
    if (!c->event_mode_used || !isfinite(t) || !isfinite(h) || h < 0) return 1;
    k = first_sample(t0, T, t);
    first = sample_time(t0, T, k);
    next = sample_time(t0, T, k + 1);
    if (first >= t + h - tol) return 1;                     /* none in the step */
    if (fabs(first - t) <= tol && fabs(c->now.v.tick_time - t) <= tol
        && next >= t + h - tol)
        return 1;                                           /* the activated one at t */
    if (fabs(first - t) <= tol && fabs(c->now.v.tick_time - t) <= tol) first = next;
    fail(c, "fmi3DoStep: the step from t = %s s to %s s holds the instant %s s of the clock "
         "'%s', which was not activated: with eventModeUsed the importer activates it "
         "(fmi3SetClock in Event Mode) at every instant of its interval T = %s s and ends a "
         "communication step there", repr_time(t, a), repr_time(t + h, b), repr_time(first, d),
         MODEL_CLOCK_NAME, repr_time(T, e));
    return 0;
}
#else
NO_CLOCKS(fmi3GetClock, (fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, fmi3Clock values[]),
          (void)valueReferences; (void)values)
NO_CLOCKS(fmi3SetClock, (fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, const fmi3Clock values[]),
          (void)valueReferences; (void)values)
NO_CLOCKS(fmi3GetIntervalDecimal, (fmi3Instance instance,
                                   const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, fmi3Float64 intervals[],
                                   fmi3IntervalQualifier qualifiers[]),
          (void)valueReferences; (void)intervals; (void)qualifiers)
NO_CLOCKS(fmi3GetShiftDecimal, (fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, fmi3Float64 shifts[]),
          (void)valueReferences; (void)shifts)
#endif
NO_CLOCKS(fmi3GetIntervalFraction, (fmi3Instance instance,
                                    const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, fmi3UInt64 counters[],
                                    fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]),
          (void)valueReferences; (void)counters; (void)resolutions; (void)qualifiers)
NO_CLOCKS(fmi3GetShiftFraction, (fmi3Instance instance,
                                 const fmi3ValueReference valueReferences[],
                                 size_t nValueReferences, fmi3UInt64 counters[],
                                 fmi3UInt64 resolutions[]),
          (void)valueReferences; (void)counters; (void)resolutions)
NO_CLOCKS(fmi3SetIntervalDecimal, (fmi3Instance instance,
                                   const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, const fmi3Float64 intervals[]),
          (void)valueReferences; (void)intervals)
NO_CLOCKS(fmi3SetIntervalFraction, (fmi3Instance instance,
                                    const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3UInt64 counters[],
                                    const fmi3UInt64 resolutions[]),
          (void)valueReferences; (void)counters; (void)resolutions)
NO_CLOCKS(fmi3SetShiftDecimal, (fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, const fmi3Float64 shifts[]),
          (void)valueReferences; (void)shifts)
NO_CLOCKS(fmi3SetShiftFraction, (fmi3Instance instance,
                                 const fmi3ValueReference valueReferences[],
                                 size_t nValueReferences, const fmi3UInt64 counters[],
                                 const fmi3UInt64 resolutions[]),
          (void)valueReferences; (void)counters; (void)resolutions)

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime)
{
    BEGIN_FUNCTION(fmi3ActivateModelPartition);     /* never allowed: no scheduled execution */
    (void)clockReference; (void)activationTime;
    return fmi3Error;
}

/* ------------------------------------------------------------------ dependencies, derivatives */

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance,
                                               fmi3ValueReference valueReference,
                                               size_t *nDependencies)
{
    BEGIN_FUNCTION(fmi3GetNumberOfVariableDependencies);
    (void)valueReference; (void)nDependencies;
    return (fmi3Status)fail(c, "%s: not provided (providesPerElementDependencies = false)",
                            __func__);
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[],
                                       fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[],
                                       fmi3DependencyKind dependencyKinds[], size_t nDependencies)
{
    BEGIN_FUNCTION(fmi3GetVariableDependencies);
    (void)dependent; (void)elementIndicesOfDependent; (void)independents;
    (void)elementIndicesOfIndependents; (void)dependencyKinds; (void)nDependencies;
    return (fmi3Status)fail(c, "%s: not provided (providesPerElementDependencies = false)",
                            __func__);
}

#define NO_PARTIAL_DERIVATIVES(F, WHAT) \
    fmi3Status F(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns, \
                 const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[], \
                 size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) \
    { \
        BEGIN_FUNCTION(F); \
        (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; \
        (void)nSeed; (void)sensitivity; (void)nSensitivity; \
        return (fmi3Status)fail(c, "%s: not provided (" WHAT " = false)", __func__); \
    }
NO_PARTIAL_DERIVATIVES(fmi3GetDirectionalDerivative, "providesDirectionalDerivatives")
NO_PARTIAL_DERIVATIVES(fmi3GetAdjointDerivative, "providesAdjointDerivatives")

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 orders[],
                                    fmi3Float64 values[], size_t nValues)
{
    BEGIN_FUNCTION(fmi3GetOutputDerivatives);
    (void)valueReferences; (void)orders; (void)values; (void)nValues;
    if (nValueReferences == 0) return fmi3OK;
    return (fmi3Status)fail(c, "%s: maxOutputDerivativeOrder = 0", __func__);
}

/* ------------------------------------------------------------------ FMU state */

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    BEGIN_FUNCTION(fmi3GetFMUState);
    NOT_NULL(FMUState);
    return (fmi3Status)get_snapshot(c, __func__, FMUState);
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState)
{
    BEGIN_FUNCTION(fmi3SetFMUState);
    NOT_NULL(FMUState);
    return (fmi3Status)set_snapshot(c, __func__, FMUState);
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    BEGIN_FUNCTION(fmi3FreeFMUState);
    return (fmi3Status)release_snapshot(c, __func__, FMUState);
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size)
{
    BEGIN_FUNCTION(fmi3SerializedFMUStateSize);
    NOT_NULL(FMUState);
    NOT_NULL(size);
    return (fmi3Status)serialized_size(c, __func__, FMUState, size);
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState,
                                 fmi3Byte serializedState[], size_t size)
{
    BEGIN_FUNCTION(fmi3SerializeFMUState);
    NOT_NULL(FMUState);
    NOT_NULL(serializedState);
    return (fmi3Status)serialize(c, __func__, FMUState, serializedState, size);
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[],
                                   size_t size, fmi3FMUState *FMUState)
{
    BEGIN_FUNCTION(fmi3DeserializeFMUState);
    NOT_NULL(serializedState);
    NOT_NULL(FMUState);
    return (fmi3Status)deserialize(c, __func__, serializedState, size, FMUState);
}

/* ------------------------------------------------------------------ configuration: none */

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance)
{
    BEGIN_FUNCTION(fmi3EnterConfigurationMode);
    return (fmi3Status)fail(c, "%s: the FMU has no structural parameter", __func__);
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance)
{
    BEGIN_FUNCTION(fmi3ExitConfigurationMode);   /* never allowed: never entered */
    return fmi3Error;
}

/* ------------------------------------------------------------------ discrete states */

/* no discrete state changes at an event */
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance)
{
    BEGIN_FUNCTION(fmi3EvaluateDiscreteStates);
    return fmi3OK;
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged,
                                    fmi3Boolean *nextEventTimeDefined, fmi3Float64 *nextEventTime)
{
    BEGIN_FUNCTION(fmi3UpdateDiscreteStates);
    NOT_NULL(discreteStatesNeedUpdate);
    NOT_NULL(terminateSimulation);
    NOT_NULL(nominalsOfContinuousStatesChanged);
    NOT_NULL(valuesOfContinuousStatesChanged);
    NOT_NULL(nextEventTimeDefined);
    NOT_NULL(nextEventTime);
    *discreteStatesNeedUpdate = fmi3False;
    *terminateSimulation = fmi3False;
    *nominalsOfContinuousStatesChanged = fmi3False;
    *valuesOfContinuousStatesChanged = fmi3False;
    *nextEventTimeDefined = fmi3False;
    *nextEventTime = 0.0;
#ifdef FMI_CLOCKED
    c->now.v.clock_active = 0;          /* the clocks are deactivated */
#endif
    return fmi3OK;
}

/* ------------------------------------------------------------------ Model Exchange */

/* A co-simulation FMU has no continuous state and no event indicator (the Model Exchange
 * functions are there for hosts that look every function up, and refuse a non-empty
 * array). */
#ifdef FMI_MODEL_EXCHANGE
#define ME_CALL(call) return (fmi3Status)(call)
#define N_CONTINUOUS N_STATES
#else
#define ME_CALL(call) \
    return n == 0 ? fmi3OK : (fmi3Status)fail(c, "%s: the FMU has no continuous state", __func__)
#define N_CONTINUOUS 0
#endif

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance)
{
    BEGIN_FUNCTION(fmi3EnterContinuousTimeMode);
    c->now.v.state = STATE_CONTINUOUS_TIME_MODE;
    return fmi3OK;
}

/* no step event: the host integrates on */
fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance,
                                       fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation)
{
    BEGIN_FUNCTION(fmi3CompletedIntegratorStep);
    (void)noSetFMUStatePriorToCurrentPoint;
    NOT_NULL(enterEventMode);
    NOT_NULL(terminateSimulation);
    *enterEventMode = fmi3False;
    *terminateSimulation = fmi3False;
    return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time)
{
    BEGIN_FUNCTION(fmi3SetTime);
#ifdef FMI_MODEL_EXCHANGE
    return (fmi3Status)set_time(c, time);
#else
    (void)time;
    return fmi3Error;                   /* never allowed: no Model Exchange state */
#endif
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates)
{
    const size_t n = nContinuousStates;
    BEGIN_FUNCTION(fmi3SetContinuousStates);
    ARRAY(continuousStates, n);
    ME_CALL(set_states(c, __func__, continuousStates, n));
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates)
{
    const size_t n = nContinuousStates;
    BEGIN_FUNCTION(fmi3GetContinuousStateDerivatives);
    ARRAY(derivatives, n);
    ME_CALL(get_derivatives(c, __func__, derivatives, n));
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[],
                                  size_t nEventIndicators)
{
    const size_t n = nEventIndicators;
    BEGIN_FUNCTION(fmi3GetEventIndicators);
    (void)eventIndicators;
    ME_CALL(get_event_indicators(c, __func__, n));
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[],
                                   size_t nContinuousStates)
{
    const size_t n = nContinuousStates;
    BEGIN_FUNCTION(fmi3GetContinuousStates);
    ARRAY(continuousStates, n);
    ME_CALL(get_states(c, __func__, continuousStates, n));
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[],
                                             size_t nContinuousStates)
{
    const size_t n = nContinuousStates;
    BEGIN_FUNCTION(fmi3GetNominalsOfContinuousStates);
    ARRAY(nominals, n);
    ME_CALL(get_nominals(c, __func__, nominals, n));
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators)
{
    BEGIN_FUNCTION(fmi3GetNumberOfEventIndicators);
    NOT_NULL(nEventIndicators);
    *nEventIndicators = 0;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates)
{
    BEGIN_FUNCTION(fmi3GetNumberOfContinuousStates);
    NOT_NULL(nContinuousStates);
    *nContinuousStates = N_CONTINUOUS;
    return fmi3OK;
}

/* ------------------------------------------------------------------ co-simulation */

fmi3Status fmi3EnterStepMode(fmi3Instance instance)
{
#ifdef FMI_CLOCKED
    BEGIN_FUNCTION(fmi3EnterStepMode);
    c->now.v.clock_active = 0;
    c->now.v.state = STATE_STEP_COMPLETE;
    return fmi3OK;
#else
    BEGIN_FUNCTION(fmi3EnterStepMode);      /* never allowed: no event mode */
    return fmi3Error;
#endif
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    Status status;
    BEGIN_FUNCTION(fmi3DoStep);
    (void)noSetFMUStatePriorToCurrentPoint;
    NOT_NULL(eventHandlingNeeded);
    NOT_NULL(terminateSimulation);
    NOT_NULL(earlyReturn);
    NOT_NULL(lastSuccessfulTime);
    *eventHandlingNeeded = fmi3False;
    *earlyReturn = fmi3False;
    *terminateSimulation = fmi3False;
    *lastSuccessfulTime = c->now.v.time;
#ifdef FMI_CLOCKED
    if (!activated_within(c, currentCommunicationPoint, communicationStepSize))
        return fmi3Error;
#endif
    status = do_step(c, __func__, currentCommunicationPoint, communicationStepSize);
    *earlyReturn = fmi3False;
    /* after a discarded step the FMU cannot go on (a host then stops) */
    *terminateSimulation = c->now.v.state == STATE_STEP_FAILED ? fmi3True : fmi3False;
    *lastSuccessfulTime = c->now.v.time;
    return (fmi3Status)status;
}
