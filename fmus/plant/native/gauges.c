/* PlantNative: the strain gauges along the links (fmus/plant/gauges.py).
 *
 * Gauge g on link i at x_g (m from the joint), on the +y surface at c = thick_i / 2 from
 * the neutral axis: eps_g = -c w_i''(x_g) = -(c (phi_i1''(x_g) d_i1 + phi_i2''(x_g) d_i2)),
 * in the Python model's order of operations. Gauges 1, 2 on link 1; 3, 4 on link 2.
 */
#include "fpcontract.h"

#include <string.h>

#include "model.h"
#include "modes.h"

/* gauges.GAUGE_LINK */
static const int GAUGE_LINK[4] = {0, 0, 1, 1};

void plant_gauge_curvatures(const double beta[2], const double C1[2], const double C2[2],
                            const double S[2], const double D[2], int link,
                            const double p[N_PARAMS], GaugeConstants *g)
{
    const double thick = link ? p[VR_THICK2] : p[VR_THICK1];
    int k;
    for (k = 0; k < 4; k++) {
        double v[2];
        if (GAUGE_LINK[k] != link) continue;
        modes_eval(beta, C1, C2, S, D, p[VR_X_G_1 + k], 2, v);
        g->c[k] = 0.5 * thick;
        g->k1[k] = v[0];
        g->k2[k] = v[1];
        g->j[k] = 2 + 2 * link;
    }
}

int plant_validate_gauges(const double p[N_PARAMS], char *msg, size_t len)
{
    int k;
    for (k = 0; k < 4; k++) {
        const int link = GAUGE_LINK[k];
        const double x = p[VR_X_G_1 + k], l = p[link ? VR_L2 : VR_L1];
        if (x > l) {
            char xv[40], lv[40];
            fmu_repr(x, xv, sizeof xv);
            fmu_repr(l, lv, sizeof lv);
            fmu_say(msg, len, "parameter x_g_%d = %s m must be <= l%d = %s m (the gauge lies "
                    "on link %d)", k + 1, xv, link + 1, lv, link + 1);
            return 1;
        }
    }
    return 0;
}

void plant_gauge_strain(const GaugeConstants *g, const double x[12], double eps[4])
{
    int k;
    for (k = 0; k < 4; k++) {
        const int j = g->j[k];
        eps[k] = -(g->c[k] * (g->k1[k] * x[j] + g->k2[k] * x[j + 1]));
    }
}
