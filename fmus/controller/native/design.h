/* The controller's design at initialization (fmus/controller/design.py): validation, the
 * nominal arm and edge, the nominal theta, the fast-subsystem gains F, G of eq. 39 by LQR
 * with their exact ZOH at T, the ZOH of the adaptation laws, and the Theorem 3.3 figures. */
#ifndef DEBURR_CONTROLLER_DESIGN_H
#define DEBURR_CONTROLLER_DESIGN_H

#include <stddef.h>

#include "arm.h"
#include "config.h"
#include "law.h"

/* the design's matrices of eq. 38-41 (design.py Design), row major */
typedef struct {
    double q_design[2];
    double A0[64], B0[16], S[100], F[16], G[4], Ad[4], Bd[16];
} FastDesign;

typedef struct {
    LawConstants law;       /* what ctl_law reads */
    double theta0[CTL_N_THETA];   /* nominal theta (initial estimates) */
    double calc[N_CALCULATED];    /* lyapunov_margin, model_variation, margin_ratio,
                                   * max_real_eig, max_spectral_radius */
    double max_real_nominal;
    FastDesign fast;
} Design;

/* design.validate, in its order, with its messages. 0: valid. */
int ctl_validate(const double p[N_PARAMS], char *msg, size_t len);
/* design.design: validate, then design (edge: the contour's table, for edge_kind = 2). 0:
 * ok (d owns the parsed contour: ctl_design_free); else a message in msg. */
int ctl_design(const double p[N_PARAMS], const char *edge, Design *d, char *msg, size_t len);
void ctl_design_free(Design *d);

#endif
