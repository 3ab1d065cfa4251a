/* A plain C FMI 2.0 co-simulation host (no Python): the tests compile and run it.
 *
 *   host LIBRARY RESOURCES_URI GUID N H [options]
 *
 * dlopen the FMU's shared library, instantiate it (co-simulation), set parameters, step
 * N times by H from t = 0 (t_k = k * H) with inputs u(t) = a + b t set before each step,
 * print the outputs as CSV (t, then each --out value) at each communication point, then
 * terminate, free, dlclose and return 0. Any FMI status other than fmi2OK is an error
 * (exit status 1).
 *
 * options:
 *   --set VR=VALUE     a Real parameter (before fmi2EnterInitializationMode)
 *   --string VR=TEXT   a String parameter
 *   --in VR=A:B        a Real input u(t) = A + B t
 *   --out VR           a Real output (or any Real) to print
 *   --instances K      K instances side by side (default 1), stepped alike
 *   --no-python        fail (exit 10) if a libpython is mapped into the process after
 *                      instantiation (Linux: /proc/self/maps)
 *   --no-dlclose       keep the library loaded at exit
 */
#define _POSIX_C_SOURCE 200809L
#define HOST_NAME "host"
#include "host_common.h"

#define MAXV 64

#define CHECK(call, what) do { fmi2Status s_ = (call); if (s_ != fmi2OK) { \
    fprintf(stderr, "host: %s returned status %d\n", what, (int)s_); return 1; } } while (0)

int main(int argc, char **argv)
{
    fmi2ValueReference set_vr[MAXV], str_vr[MAXV], in_vr[MAXV], out_vr[MAXV];
    fmi2Real set_v[MAXV], in_a[MAXV], in_b[MAXV], in_v[MAXV], out_v[MAXV];
    fmi2String str_v[MAXV];
    size_t n_set = 0, n_str = 0, n_in = 0, n_out = 0, j;
    int i, k, K = 1, no_python = 0, no_dlclose = 0;
    long N;
    double H;
    Fmi2 f;
    fmi2Component c[16];
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};

    if (argc < 6) {
        fprintf(stderr, "usage: host LIBRARY RESOURCES_URI GUID N H [options]\n");
        return 2;
    }
    N = atol(argv[4]);
    H = atof(argv[5]);
    for (i = 6; i < argc; i++) {
        char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL, *eq;
        if (!strcmp(a, "--no-python")) { no_python = 1; continue; }
        if (!strcmp(a, "--no-dlclose")) { no_dlclose = 1; continue; }
        if (v == NULL) { fprintf(stderr, "host: %s needs a value\n", a); return 2; }
        i++;
        if (!strcmp(a, "--instances")) { K = atoi(v); if (K < 1 || K > 16) return 2; continue; }
        if (!strcmp(a, "--out")) { out_vr[n_out++] = (fmi2ValueReference)atol(v); continue; }
        eq = strchr(v, '=');
        if (eq == NULL) { fprintf(stderr, "host: %s %s: expected VR=...\n", a, v); return 2; }
        *eq = '\0';
        if (!strcmp(a, "--set")) {
            set_vr[n_set] = (fmi2ValueReference)atol(v); set_v[n_set++] = atof(eq + 1);
        } else if (!strcmp(a, "--string")) {
            str_vr[n_str] = (fmi2ValueReference)atol(v); str_v[n_str++] = eq + 1;
        } else if (!strcmp(a, "--in")) {
            char *colon = strchr(eq + 1, ':');
            in_vr[n_in] = (fmi2ValueReference)atol(v);
            in_a[n_in] = atof(eq + 1);
            in_b[n_in++] = colon ? atof(colon + 1) : 0.0;
        } else {
            fprintf(stderr, "host: unknown option %s\n", a);
            return 2;
        }
        if (n_set >= MAXV || n_str >= MAXV || n_in >= MAXV || n_out >= MAXV) return 2;
    }

    if (load_fmi2(argv[1], &f)) return 3;
    {
        for (k = 0; k < K; k++) {
            char name[32];
            snprintf(name, sizeof name, "host%d", k);
            c[k] = f.instantiate(name, fmi2CoSimulation, argv[3], argv[2], &cb, fmi2False, fmi2True);
            if (c[k] == NULL) {
                fprintf(stderr, "host: fmi2Instantiate failed\n");
                return 1;
            }
        }
        if (no_python && python_mapped()) {
            fprintf(stderr, "host: a libpython is loaded\n");
            return 10;
        }
        for (k = 0; k < K; k++) {
            CHECK(f.setup(c[k], fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment");
            if (n_set) CHECK(f.setReal(c[k], set_vr, n_set, set_v), "fmi2SetReal (parameters)");
            if (n_str) CHECK(f.setString(c[k], str_vr, n_str, str_v), "fmi2SetString");
            CHECK(f.enter(c[k]), "fmi2EnterInitializationMode");
            for (j = 0; j < n_in; j++) in_v[j] = in_a[j];
            if (n_in) CHECK(f.setReal(c[k], in_vr, n_in, in_v), "fmi2SetReal (inputs)");
            CHECK(f.exitInit(c[k]), "fmi2ExitInitializationMode");
        }
        for (i = 0; i <= N; i++) {
            double t = i * H;                      /* t_k = k H, never accumulated */
            for (k = 0; k < K; k++) {
                for (j = 0; j < n_in; j++) in_v[j] = in_a[j] + in_b[j] * t;
                if (n_in) CHECK(f.setReal(c[k], in_vr, n_in, in_v), "fmi2SetReal (inputs)");
                if (n_out) CHECK(f.getReal(c[k], out_vr, n_out, out_v), "fmi2GetReal");
                if (k == 0) {
                    printf("%.17g", t);
                    for (j = 0; j < n_out; j++) printf(",%.17g", out_v[j]);
                    printf("\n");
                }
                if (i < N) CHECK(f.doStep(c[k], t, H, fmi2True), "fmi2DoStep");
            }
        }
        for (k = 0; k < K; k++) {
            CHECK(f.terminate(c[k]), "fmi2Terminate");
            f.freeInstance(c[k]);
        }
    }
    fflush(stdout);
    fprintf(stderr, "host: instances freed\n");
    if (!no_dlclose) {
        if (lib_close(f.lib) != 0) {
            fprintf(stderr, "host: dlclose failed: %s\n", lib_error());
            return 4;
        }
        fprintf(stderr, "host: library unloaded\n");
    }
    return 0;
}
