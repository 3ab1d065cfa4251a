/* An FMI 3.0 co-simulation host that makes the calls of tests/native/checker.c (the FMU
 * Compliance Checker's, there in FMI 2.0) in FMI 3.0: the tests compile and run it on the
 * native FMUs' FMI 3.0 twins, here and (cross-compiled) under wine and qemu.
 *
 *   checker3 LIBRARY RESOURCE_PATH TOKEN STOP H --float64 VRS [--in VR=VALUE ...] [--state]
 *
 * VRS: the value references of the Float64 variables to read, comma separated. --in: a
 * Float64 input held at VALUE, set before initialization and before each step.
 * dlopen the library, fmi3InstantiateCoSimulation (no event mode, no early return, logging
 * on), the inputs, fmi3EnterInitializationMode (no tolerance, start 0, no stop time), get
 * every variable, fmi3ExitInitializationMode, then step with the accumulated time (t_next =
 * t + H, the last step ending on STOP), getting every variable after each step;
 * fmi3Terminate, fmi3FreeInstance, dlclose, exit 0. Prints the values at the stop time (one
 * CSV line: t, then each --float64 value). Any status other than fmi3OK, or a step that
 * asks for event handling, ends early or terminates, is an error (exit status 1).
 * --state: at the first communication point past half the stop time get the FMU state,
 * serialize it and deserialize it into a second one; after the stop time set that one,
 * step from its time to the stop time again and print a second line; free both states.
 */
#define _POSIX_C_SOURCE 200809L
#define HOST_NAME "checker3"
#include "host_lib.h"

#include "fmi3FunctionTypes.h"

#define MAXV 512

static void log_message(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                        fmi3String message)
{
    (void)env;
    fprintf(stderr, "[fmu] %s (%d): %s\n", category ? category : "", (int)status,
            message ? message : "");
}

#define CHECK(call, what) do { fmi3Status s_ = (call); if (s_ != fmi3OK) { \
    fprintf(stderr, "checker3: %s returned status %d at t = %.17g\n", what, (int)s_, t); \
    return 1; } } while (0)

int main(int argc, char **argv)
{
    static fmi3ValueReference vr[MAXV], in_vr[MAXV];
    static fmi3Float64 values[MAXV], in_v[MAXV];
    size_t n_in = 0;
    long n = 0;
    int i, j, pass, state = 0;
    double stop, h, t = 0.0, t_saved = 0.0;
    void *lib;
    fmi3Instance c;
    fmi3FMUState live = NULL, saved = NULL;
    fmi3InstantiateCoSimulationTYPE *instantiate;
    fmi3FreeInstanceTYPE *freeInstance;
    fmi3EnterInitializationModeTYPE *enter;
    fmi3ExitInitializationModeTYPE *exitInit;
    fmi3GetFloat64TYPE *getFloat64;
    fmi3SetFloat64TYPE *setFloat64;
    fmi3DoStepTYPE *doStep;
    fmi3TerminateTYPE *terminate;
    fmi3GetFMUStateTYPE *getState;
    fmi3SetFMUStateTYPE *setState;
    fmi3FreeFMUStateTYPE *freeState;
    fmi3SerializedFMUStateSizeTYPE *sizeState;
    fmi3SerializeFMUStateTYPE *serialize;
    fmi3DeserializeFMUStateTYPE *deserialize;

    if (argc < 6) {
        fprintf(stderr, "usage: checker3 LIBRARY RESOURCE_PATH TOKEN STOP H [options]\n");
        return 2;
    }
    stop = atof(argv[4]);
    h = atof(argv[5]);
    for (i = 6; i < argc; i++) {
        if (!strcmp(argv[i], "--state")) { state = 1; continue; }
        if (!strcmp(argv[i], "--in") && i + 1 < argc && n_in < MAXV) {
            char *eq = strchr(argv[++i], '=');
            if (eq == NULL) return 2;
            in_vr[n_in] = (fmi3ValueReference)strtoul(argv[i], NULL, 10);
            in_v[n_in++] = atof(eq + 1);
            continue;
        }
        if (!strcmp(argv[i], "--float64") && i + 1 < argc) {
            if ((n = parse_vrs(argv[++i], vr, MAXV)) < 0) return 2;
            continue;
        }
        fprintf(stderr, "checker3: bad option %s\n", argv[i]);
        return 2;
    }
    if (!(h > 0.0) || !(stop > 0.0)) return 2;

    lib = lib_open(argv[1]);
    if (lib == NULL) {
        fprintf(stderr, "checker3: the library cannot be loaded: %s\n", lib_error());
        return 3;
    }
    instantiate = (fmi3InstantiateCoSimulationTYPE *)sym(lib, "fmi3InstantiateCoSimulation");
    freeInstance = (fmi3FreeInstanceTYPE *)sym(lib, "fmi3FreeInstance");
    enter = (fmi3EnterInitializationModeTYPE *)sym(lib, "fmi3EnterInitializationMode");
    exitInit = (fmi3ExitInitializationModeTYPE *)sym(lib, "fmi3ExitInitializationMode");
    getFloat64 = (fmi3GetFloat64TYPE *)sym(lib, "fmi3GetFloat64");
    setFloat64 = (fmi3SetFloat64TYPE *)sym(lib, "fmi3SetFloat64");
    doStep = (fmi3DoStepTYPE *)sym(lib, "fmi3DoStep");
    terminate = (fmi3TerminateTYPE *)sym(lib, "fmi3Terminate");
    getState = (fmi3GetFMUStateTYPE *)sym(lib, "fmi3GetFMUState");
    setState = (fmi3SetFMUStateTYPE *)sym(lib, "fmi3SetFMUState");
    freeState = (fmi3FreeFMUStateTYPE *)sym(lib, "fmi3FreeFMUState");
    sizeState = (fmi3SerializedFMUStateSizeTYPE *)sym(lib, "fmi3SerializedFMUStateSize");
    serialize = (fmi3SerializeFMUStateTYPE *)sym(lib, "fmi3SerializeFMUState");
    deserialize = (fmi3DeserializeFMUStateTYPE *)sym(lib, "fmi3DeserializeFMUState");

    c = instantiate("checker3", argv[3], argv[2], fmi3False, fmi3True, fmi3False, fmi3False,
                    NULL, 0, NULL, log_message, NULL);
    if (c == NULL) {
        fprintf(stderr, "checker3: fmi3InstantiateCoSimulation failed\n");
        return 1;
    }
    if (n_in) CHECK(setFloat64(c, in_vr, n_in, in_v, n_in), "fmi3SetFloat64 (inputs)");
    CHECK(enter(c, fmi3False, 0.0, 0.0, fmi3False, 0.0), "fmi3EnterInitializationMode");
    if (n) CHECK(getFloat64(c, vr, (size_t)n, values, (size_t)n),
                 "fmi3GetFloat64 (initialization mode)");
    CHECK(exitInit(c), "fmi3ExitInitializationMode");
    if (n) CHECK(getFloat64(c, vr, (size_t)n, values, (size_t)n), "fmi3GetFloat64 (start)");
    for (pass = 0; pass < (state ? 2 : 1); pass++) {
        while (t < stop) {
            double t_next = t + h, step = h;
            fmi3Boolean event = fmi3False, term = fmi3False, early = fmi3False;
            fmi3Float64 last = 0.0;
            if (state && pass == 0 && saved == NULL && t >= 0.5 * stop) {
                size_t size = 0;
                fmi3Byte *bytes;
                CHECK(getState(c, &live), "fmi3GetFMUState");
                CHECK(sizeState(c, live, &size), "fmi3SerializedFMUStateSize");
                bytes = (fmi3Byte *)malloc(size ? size : 1);
                if (bytes == NULL) return 1;
                CHECK(serialize(c, live, bytes, size), "fmi3SerializeFMUState");
                CHECK(deserialize(c, bytes, size, &saved), "fmi3DeserializeFMUState");
                free(bytes);
                t_saved = t;
            }
            if (t_next > stop - 1e-3 * h) {         /* the last step ends on the stop time */
                step = stop - t;
                t_next = stop;
            }
            if (n_in) CHECK(setFloat64(c, in_vr, n_in, in_v, n_in), "fmi3SetFloat64 (inputs)");
            CHECK(doStep(c, t, step, fmi3True, &event, &term, &early, &last), "fmi3DoStep");
            if (event || term || early) {
                fprintf(stderr, "checker3: fmi3DoStep at t = %.17g: eventHandlingNeeded %d, "
                        "terminateSimulation %d, earlyReturn %d\n", t, (int)event, (int)term,
                        (int)early);
                return 1;
            }
            t = t_next;
            if (n) CHECK(getFloat64(c, vr, (size_t)n, values, (size_t)n),
                         "fmi3GetFloat64 (after a step)");
        }
        printf("%.17g", t);
        for (j = 0; j < n; j++) printf(",%.17g", values[j]);
        printf("\n");
        if (state && pass == 0) {                   /* back to the saved state, and on again */
            if (saved == NULL) return 1;
            CHECK(setState(c, saved), "fmi3SetFMUState");
            t = t_saved;
        }
    }
    if (state) {
        CHECK(freeState(c, &live), "fmi3FreeFMUState");
        CHECK(freeState(c, &saved), "fmi3FreeFMUState");
    }
    CHECK(terminate(c), "fmi3Terminate");
    freeInstance(c);
    fflush(stdout);
    if (lib_close(lib) != 0) {
        fprintf(stderr, "checker3: dlclose failed: %s\n", lib_error());
        return 4;
    }
    fprintf(stderr, "checker3: library unloaded\n");
    return 0;
}
