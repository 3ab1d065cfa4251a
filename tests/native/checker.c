/* An FMI 2.0 co-simulation host that calls an FMU the way the FMU Compliance Checker
 * (fmuCheck, FMI Library) does when it simulates one: the tests compile and run it.
 *
 *   checker LIBRARY RESOURCES_URI GUID STOP H --real VRS --integer VRS --boolean VRS
 *           --string VRS [--in VR=VALUE ...] [--no-python] [--state]
 *
 * VRS: the value references of every variable of that type, comma separated ("-": none).
 * --in: a Real input held at VALUE (the checker's input file), set before the setup and
 * before each step.
 * dlopen the library, fmi2Instantiate (co-simulation, logging on), every set function
 * with a zero-length array, the inputs, fmi2SetupExperiment(no tolerance, start 0, no stop
 * time), fmi2EnterInitializationMode, every get function with a zero-length array (FMI 2.0
 * allows no get before initialization mode), get every variable of every type,
 * fmi2ExitInitializationMode, then step with the checker's accumulated time
 * (t_next = t + H, the last step ending on STOP), getting every variable of every type
 * after each step; fmi2Terminate, fmi2FreeInstance, dlclose, exit 0. Prints the Real
 * values at the stop time (one CSV line: t, then each --real value). Any FMI status other
 * than fmi2OK is an error (exit status 1); --no-python: exit 10 if a libpython is mapped
 * into the process after instantiation (Linux: /proc/self/maps).
 * --state (beyond the checker's calls): at the first communication point past half the
 * stop time get the FMU state, serialize it and deserialize it into a second one; after
 * the stop time set that one, step from its time to the stop time again and print a
 * second line; free both states.
 */
#define _POSIX_C_SOURCE 200809L
#define HOST_NAME "checker"
#include "host_common.h"

#define MAXV 512

#define CHECK(call, what) do { fmi2Status s_ = (call); if (s_ != fmi2OK) { \
    fprintf(stderr, "checker: %s returned status %d at t = %.17g\n", what, (int)s_, t); \
    return 1; } } while (0)

int main(int argc, char **argv)
{
    static fmi2ValueReference vr[4][MAXV];
    static fmi2Real reals[MAXV];
    static fmi2Integer ints[MAXV];
    static fmi2Boolean bools[MAXV];
    static fmi2String strs[MAXV];
    static fmi2ValueReference in_vr[MAXV];
    static fmi2Real in_v[MAXV];
    size_t n_in = 0;
    static const char *types[4] = {"--real", "--integer", "--boolean", "--string"};
    long n[4] = {0, 0, 0, 0};
    int i, j, pass, no_python = 0, state = 0;
    double stop, h, t = 0.0;
    Fmi2 f;
    fmi2Component c;
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};

    if (argc < 6) {
        fprintf(stderr, "usage: checker LIBRARY RESOURCES_URI GUID STOP H [options]\n");
        return 2;
    }
    stop = atof(argv[4]);
    h = atof(argv[5]);
    for (i = 6; i < argc; i++) {
        if (!strcmp(argv[i], "--no-python")) { no_python = 1; continue; }
        if (!strcmp(argv[i], "--state")) { state = 1; continue; }
        if (!strcmp(argv[i], "--in") && i + 1 < argc && n_in < MAXV) {
            char *eq = strchr(argv[++i], '=');
            if (eq == NULL) return 2;
            in_vr[n_in] = (fmi2ValueReference)strtoul(argv[i], NULL, 10);
            in_v[n_in++] = atof(eq + 1);
            continue;
        }
        for (j = 0; j < 4; j++)
            if (!strcmp(argv[i], types[j])) break;
        if (j == 4 || i + 1 >= argc || (n[j] = parse_vrs(argv[i + 1], vr[j], MAXV)) < 0) {
            fprintf(stderr, "checker: bad option %s\n", argv[i]);
            return 2;
        }
        i++;
    }
    if (!(h > 0.0) || !(stop > 0.0)) return 2;

    if (load_fmi2(argv[1], &f)) return 3;
    {
        fmi2FMUstate live = NULL, saved = NULL;
        fmi2Byte *bytes;
        size_t size = 0;
        double t_saved = 0.0;

#define GET_ALL(where) do { \
    if (n[0]) CHECK(f.getReal(c, vr[0], (size_t)n[0], reals), "fmi2GetReal " where); \
    if (n[1]) CHECK(f.getInteger(c, vr[1], (size_t)n[1], ints), "fmi2GetInteger " where); \
    if (n[2]) CHECK(f.getBoolean(c, vr[2], (size_t)n[2], bools), "fmi2GetBoolean " where); \
    if (n[3]) CHECK(f.getString(c, vr[3], (size_t)n[3], strs), "fmi2GetString " where); \
    } while (0)

        c = f.instantiate("Test FMI 2.0 CS", fmi2CoSimulation, argv[3], argv[2], &cb, fmi2False,
                        fmi2True);
        if (c == NULL) {
            fprintf(stderr, "checker: fmi2Instantiate failed\n");
            return 1;
        }
        if (no_python && python_mapped()) {
            fprintf(stderr, "checker: a libpython is loaded\n");
            return 10;
        }
        /* zero-length arrays: nothing to set, and no error (the getters follow in
         * initialization mode: FMI 2.0 allows no get before it) */
        CHECK(f.setReal(c, vr[0], 0, reals), "fmi2SetReal (no variable)");
        CHECK(f.setInteger(c, vr[1], 0, ints), "fmi2SetInteger (no variable)");
        CHECK(f.setBoolean(c, vr[2], 0, bools), "fmi2SetBoolean (no variable)");
        CHECK(f.setString(c, vr[3], 0, strs), "fmi2SetString (no variable)");
        if (n_in) CHECK(f.setReal(c, in_vr, n_in, in_v), "fmi2SetReal (inputs)");
        CHECK(f.setup(c, fmi2False, 1e-4, 0.0, fmi2False, 0.0), "fmi2SetupExperiment");
        CHECK(f.enter(c), "fmi2EnterInitializationMode");
        CHECK(f.getReal(c, vr[0], 0, reals), "fmi2GetReal (no variable)");
        CHECK(f.getInteger(c, vr[1], 0, ints), "fmi2GetInteger (no variable)");
        CHECK(f.getBoolean(c, vr[2], 0, bools), "fmi2GetBoolean (no variable)");
        CHECK(f.getString(c, vr[3], 0, strs), "fmi2GetString (no variable)");
        GET_ALL("(initialization mode)");
        CHECK(f.exitInit(c), "fmi2ExitInitializationMode");
        GET_ALL("(start)");
        for (pass = 0; pass < (state ? 2 : 1); pass++) {
            while (t < stop) {
                double t_next = t + h, step = h;
                if (state && pass == 0 && saved == NULL && t >= 0.5 * stop) {
                    CHECK(f.getState(c, &live), "fmi2GetFMUstate");
                    CHECK(f.sizeState(c, live, &size), "fmi2SerializedFMUstateSize");
                    bytes = (fmi2Byte *)malloc(size ? size : 1);
                    if (bytes == NULL) return 1;
                    CHECK(f.serialize(c, live, bytes, size), "fmi2SerializeFMUstate");
                    CHECK(f.deserialize(c, bytes, size, &saved), "fmi2DeSerializeFMUstate");
                    free(bytes);
                    t_saved = t;
                }
                if (t_next > stop - 1e-3 * h) {     /* the last step ends on the stop time */
                    step = stop - t;
                    t_next = stop;
                }
                if (n_in) CHECK(f.setReal(c, in_vr, n_in, in_v), "fmi2SetReal (inputs)");
                CHECK(f.doStep(c, t, step, fmi2True), "fmi2DoStep");
                t = t_next;
                GET_ALL("(after a step)");
            }
            printf("%.17g", t);
            for (j = 0; j < n[0]; j++) printf(",%.17g", reals[j]);
            printf("\n");
            if (state && pass == 0) {               /* back to the saved state, and on again */
                if (saved == NULL) return 1;
                CHECK(f.setState(c, saved), "fmi2SetFMUstate");
                t = t_saved;
            }
        }
        if (state) {
            CHECK(f.freeState(c, &live), "fmi2FreeFMUstate");
            CHECK(f.freeState(c, &saved), "fmi2FreeFMUstate");
        }
        CHECK(f.terminate(c), "fmi2Terminate");
        f.freeInstance(c);
    }
    fflush(stdout);
    if (lib_close(f.lib) != 0) {
        fprintf(stderr, "checker: dlclose failed: %s\n", lib_error());
        return 4;
    }
    fprintf(stderr, "checker: library unloaded\n");
    return 0;
}
