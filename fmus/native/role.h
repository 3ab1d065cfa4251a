/* What a native role provides to the shared FMI layer (fmi2.c, fmi3.c), and what the layer
 * offers the role (params.c: parameter checks and messages worded as the Python FMUs').
 *
 * A role is a folder fmus/<role>/native/ with
 *
 * - config.h: MODEL_IDENTIFIER, MODEL_GUID and the value references: Real parameters at
 *   0 .. N_PARAMS-1, N_STRINGS String parameters from VR_STRING0, N_INPUTS Real inputs from
 *   VR_INPUT0, N_OUTPUTS Real outputs from VR_OUTPUT0 (but the last N_INPUTS_TAIL inputs
 *   from VR_INPUT_TAIL and the last N_OUTPUTS_TAIL outputs from VR_OUTPUT_TAIL, if
 *   defined: variables the Python FMU declares after all others); MODEL_FEEDTHROUGH (1:
 *   the outputs are functions of the inputs at the same instant, 0: of the state and the
 *   time only);
 * - model.h: the definitions of struct ModelSetup (a validated parameter set, what the
 *   equations need; may own heap memory) and struct ModelState (the state that a step
 *   advances: plain numbers, copied and serialized byte for byte);
 * - model.c: the tables and functions declared below, the equations only.
 *
 * The layer calls them as fmus/slavebase.py calls a Python slave's configure, evaluate and
 * step: configure once the parameters are known, evaluate when an output is read after an
 * input was set (always for a feedthrough role, in initialization mode for every role),
 * step at fmi2DoStep / fmi3DoStep. The same hooks drive the FMI 2.0 layer (fmi2.c) and the
 * FMI 3.0 layer (fmi3.c).
 */
#ifndef DEBURR_NATIVE_ROLE_H
#define DEBURR_NATIVE_ROLE_H

#include <stddef.h>

#include "config.h"

#ifndef N_STRINGS
#define N_STRINGS 0
#define VR_STRING0 0         /* unused: no String parameter */
#endif

#ifndef N_CALCULATED
#define N_CALCULATED 0
#define VR_CALCULATED0 0     /* unused: no calculated parameter */
#endif

/* the last N_INPUTS_TAIL inputs (u[N_INPUTS - N_INPUTS_TAIL ..]) have the value references
 * VR_INPUT_TAIL .., the others VR_INPUT0 ..; the same for the outputs */
#ifndef N_INPUTS_TAIL
#define N_INPUTS_TAIL 0
#define VR_INPUT_TAIL 0      /* unused: the inputs are one block */
#endif
#ifndef N_OUTPUTS_TAIL
#define N_OUTPUTS_TAIL 0
#define VR_OUTPUT_TAIL 0     /* unused: the outputs are one block */
#endif

/* MODEL_STEP_CHECKS_INPUTS (config.h): model_step refuses an input that is not finite itself
 * (fmu_check_step, in fmus/sampling.py's words); the layer checks the others' inputs */

/* the outputs are evaluated again after a step (new state, inputs held) */
#ifndef MODEL_REEVALUATE_AFTER_STEP
#define MODEL_REEVALUATE_AFTER_STEP 1
#endif

/* One Real parameter: name, unit, meaning, default, valid range (as a record field of
 * fmus/params.py). lo_txt / hi_txt are the bounds as Python prints them in its messages. */
typedef struct {
    const char *name;
    const char *unit;
    const char *doc;
    double start;
    int has_lo, lo_open, has_hi, hi_open;
    double lo, hi;
    const char *lo_txt, *hi_txt;
} ParamInfo;

typedef struct ModelSetup ModelSetup;
typedef struct ModelState ModelState;

/* ------------------------------------------------------------------ provided by the role */

/* the Real parameters in value-reference order (defaults, names for the messages) */
extern const ParamInfo MODEL_PARAMS[N_PARAMS];
#if N_STRINGS > 0
/* the String parameters (default ''), from VR_STRING0 */
extern const char *const MODEL_STRING_NAMES[N_STRINGS];
#endif
#if N_CALCULATED > 0
/* the calculated parameters (Real, fixed, from VR_CALCULATED0): their names, and their values
 * from a setup (read after the parameters are validated) */
extern const char *const MODEL_CALCULATED_NAMES[N_CALCULATED];
void model_calculated(const ModelSetup *m, double c[N_CALCULATED]);
#endif
/* the Real inputs' start values (the modelDescription's), from VR_INPUT0: a fresh instance
 * and fmi2Reset start there */
extern const double MODEL_INPUT_START[N_INPUTS];
/* the inputs' names as the Python FMU's messages give them ("tau[1]"), from VR_INPUT0 */
extern const char *const MODEL_INPUT_NAMES[N_INPUTS];
/* the outputs' names as the Python FMU's messages give them, from VR_OUTPUT0 */
extern const char *const MODEL_OUTPUT_NAMES[N_OUTPUTS];

#ifdef MODEL_TRACKS_INIT
/* told before each model_evaluate whether the FMU is in initialization mode */
void model_set_init(ModelState *x, int in_init);
#endif

/* Validate the parameters (the checks of the Python model's validate, in its order) and
 * build the setup. 0: ready; else a message naming the first invalid parameter in msg. */
int model_setup(ModelSetup *m, const double p[N_PARAMS], const char *const s[], char *msg,
                size_t len);
/* Free what model_setup allocated. */
void model_release(ModelSetup *m);
/* Deep copy of a setup. 0: ok, -1: out of memory. */
int model_copy(ModelSetup *dst, const ModelSetup *src);

/* The initial state and the outputs at time t with the inputs u (the slave's configure). */
void model_configure(const ModelSetup *m, double t, const double u[N_INPUTS], ModelState *x,
                     double y[N_OUTPUTS]);
/* The outputs at the current time t from the inputs and the state, without advancing (the
 * slave's evaluate; in initialization mode it may set the state, e.g. a first sample).
 * 0: ok; else a message ("ValueError: ...") in msg. */
int model_evaluate(const ModelSetup *m, double t, const double u[N_INPUTS], ModelState *x,
                   double y[N_OUTPUTS], char *msg, size_t len);
/* Advance the state from t to t + h with the inputs u held; the outputs at t + h.
 * 0: ok; MODEL_STEP_REFUSED: a step that cannot be taken at all (a negative or non-finite
 * step size, a non-finite input), fmi2Error; any other value: a failed step, fmi2Discard;
 * a message ("ValueError: ...") in msg. */
#define MODEL_STEP_REFUSED (-2)
int model_step(const ModelSetup *m, double t, double h, const double u[N_INPUTS],
               ModelState *x, double y[N_OUTPUTS], char *msg, size_t len);

#ifdef N_STATES
/* A role with a continuous state (config.h: N_STATES, VR_DERIVATIVE0, MODEL_ME_IDENTIFIER,
 * MODEL_ME_GUID) is also a Model Exchange FMU (fmi2me.c, fmi3me.c): the host integrates
 * x' = f(t, x, u) and model_step is not called. Its state derivatives der(x_i) have the
 * value references VR_DERIVATIVE0 + i. */
/* the continuous state x of the role's state (N_STATES numbers), and back */
void model_get_states(const ModelState *s, double x[N_STATES]);
void model_set_states(ModelState *s, const double x[N_STATES]);
/* der(x) at time t with the inputs u. 0: ok; else a message in msg. */
int model_derivatives(const ModelSetup *m, double t, const double u[N_INPUTS],
                      const ModelState *s, double dx[N_STATES], char *msg, size_t len);
/* The outputs at time t from the state and the inputs at t (a Model Exchange instance
 * calls it where co-simulation calls model_evaluate). 0: ok; else a message in msg. */
int model_continuous_outputs(const ModelSetup *m, double t, const double u[N_INPUTS],
                             ModelState *s, double y[N_OUTPUTS], char *msg, size_t len);
#endif

/* ------------------------------------------------------------------ offered to the role (params.c) */

/* Python's repr() of a float (shortest round trip, '.0' for integers, 'e-05' exponents). */
void fmu_repr(double v, char *buf, size_t len);
/* snprintf into msg (if msg is not NULL). */
void fmu_say(char *msg, size_t len, const char *fmt, ...);
/* fmus/params.py check(): every value finite and within its range, in table order.
 * 0: valid; else the Python message naming the first invalid parameter in msg. */
int fmu_check_params(const ParamInfo info[], const double p[], int n, char *msg, size_t len);
/* fmus/sampling.py check_step for a sampled role: t and h finite, h >= 0, every input u[i]
 * (named names[i]) finite. 0: the step can be taken; else MODEL_STEP_REFUSED with the
 * Python message ("StepError: ...") in msg. */
int fmu_check_step(double t, double h, const double u[], const char *const names[], int n,
                   char *msg, size_t len);

#endif
