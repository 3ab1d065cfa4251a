/* The C functions of PlantNative (fmus/plant/native) called directly, for the agreement
 * tests (tests/native/plant_native_probe.py loads this through ctypes): the arm's
 * constants come in and go out as the 77 doubles of PlantConstants, in the order of
 * fmus/plant/scalar.py Constants. */
#include <string.h>

#include "model.h"

#define EXPORT __attribute__((visibility("default")))

static PlantConstants unpack(const double *k)
{
    PlantConstants c;
    memcpy(&c, k, sizeof c);
    return c;
}

EXPORT int probe_n_constants(void) { return (int)(sizeof(PlantConstants) / sizeof(double)); }

EXPORT void probe_build(const double *p, double *k, double *roots, double *freq)
{
    ModelSetup m;
    char msg[1024];
    if (plant_build(p, &m, msg, sizeof msg)) return;    /* not built: the outputs untouched */
    memcpy(k, &m.c, sizeof m.c);
    memcpy(roots, m.root, sizeof m.root);
    memcpy(freq, m.mode_freq, sizeof m.mode_freq);
}

EXPORT int probe_validate(const double *p, char *msg, int len)
{
    ModelSetup m;
    return model_setup(&m, p, NULL, msg, (size_t)len);
}

EXPORT double probe_frequency_function(double lam, double mbar, double jbar)
{
    return plant_frequency_function(lam, mbar, jbar);
}

EXPORT void probe_roots(double mbar, double jbar, double *root) { plant_roots(mbar, jbar, root); }

EXPORT int probe_mass_and_bias(const double *k, const double *q, const double *dq, double F0,
                               double F1, double *m, double *h)
{
    PlantConstants c = unpack(k);
    return twolink_mass_and_bias(&c.arm, q, dq, F0, F1, m, h);
}

EXPORT int probe_forward_dynamics(const double *k, const double *q, const double *dq,
                                  double F0, double F1, const double *tau, double *ddq)
{
    PlantConstants c = unpack(k);
    return plant_forward_dynamics(&c, q, dq, F0, F1, tau, ddq);
}

EXPORT int probe_step(const double *k, int dop853, double *x, const double *tau, double F0,
                      double F1, double hs, long long n_sub)
{
    PlantConstants c = unpack(k);
    return dop853 ? plant_dop853(&c, x, tau, F0, F1, hs, n_sub, NULL)
                  : plant_rk4(&c, x, tau, F0, F1, hs, n_sub, NULL);
}

EXPORT int probe_outputs(const double *k, const double *x, double *y)
{
    PlantConstants c = unpack(k);
    return plant_outputs(&c, x, y);
}

EXPORT int probe_step_linear(const double *k, int dop853, double *x, const double *tau,
                             double F0, double F1, double hs, long long n_sub,
                             const double *dF_dx, const double *dF_dv, const double *tip0)
{
    PlantConstants c = unpack(k);
    PlantLinearForce lin;
    memcpy(lin.dF_dx, dF_dx, sizeof lin.dF_dx);
    memcpy(lin.dF_dv, dF_dv, sizeof lin.dF_dv);
    memcpy(lin.tip0, tip0, sizeof lin.tip0);
    return dop853 ? plant_dop853(&c, x, tau, F0, F1, hs, n_sub, &lin)
                  : plant_rk4(&c, x, tau, F0, F1, hs, n_sub, &lin);
}
