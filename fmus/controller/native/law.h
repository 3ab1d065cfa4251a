/* The composite law of one sample in scalars (fmus/controller/scalar.py, _step_scalar), in the
 * same floating-point operation order; the nominal arm's M and C q' + G at a point are the
 * plant's (twolink.h: fmus/plant/scalar.py, dynamics without tau). */
#ifndef DEBURR_CONTROLLER_LAW_H
#define DEBURR_CONTROLLER_LAW_H

#include "contour.h"
#include "twolink.h"

#define CTL_N_THETA 6
#define CTL_SAG_ITERATIONS 40   /* law.SAG_ITERATIONS */
#define CTL_SAG_RTOL 1e-13      /* law.SAG_RTOL */
#define CTL_N_STATE 21      /* k, theta_hat1[6], theta_hat2[6], tau_f[2], tau_held[6] */
#define CTL_N_IN 17         /* q_r[2], dq_r[2], q_f[4], dq_f[4], lambda, f_t, r_td, dr_td, ddr_td */
#define CTL_N_OUT 28        /* tau[2], tau_bar[2], tau_f[2], theta_hat1[6], theta_hat2[6], s,
                             * e_t, e_f, f_mn, f_mt, r_n, r_t, dr_n, dr_t, eta_norm */

/* fmus/process/edge.py Edge */
typedef struct {
    int kind;               /* 0 straight x1 = L, 1 arc (c1, c2), R, 2 the contour */
    double L, c1, c2, R;
    Contour contour;        /* kind 2: the parsed table (owned by the design) */
} EdgeGeometry;

/* fmus/controller/scalar.py ScalarConstants, in its field order */
typedef struct {
    TwoLinkConstants arm;   /* the plant's scalar.Constants of the nominal arm (twolink.h) */
    double l1, l2, phi11, phi12, phi21, phi22, dphi11, dphi12;
    EdgeGeometry edge;
    double K_r, K_p, lambda_d, K_dn, v_reg;
    int fast_on, deflected;
    double g;
    double Kf[16], Ad[4], Bd[16], Si1[16], Si2[16];   /* rows */
    double a1, b1, a2, b2;
    int delayed;            /* compute_delay: the torque of sample k applied from k + 1 */
} LawConstants;

/* edge.local: (r_n, r_t, E00, E01, E10, E11, n1, n2, t1, t2) into o[10] */
void ctl_edge_local(const EdgeGeometry *e, double x1, double x2, double o[10]);
/* edge.jacobian_rate into o[4] */
void ctl_edge_jacobian_rate(const EdgeGeometry *e, double x1, double x2, double v1, double v2,
                            double o[4]);
/* Python's math.hypot (correctly rounded), which glibc's hypot is not always */
double ctl_hypot(double x, double y);

/* plant statics.static_sag_scalar on the nominal arm: the links' static sag under gravity
 * at q_r = (t1, t2). 0: converged; 1: not (law.NoStaticSag). */
int ctl_static_sag(const LawConstants *c, double t1, double t2, double sag[4]);

/* what a sample of the law gives */
typedef enum {
    LAW_OK = 0,
    LAW_SINGULAR,           /* J_rq_r singular (the Python law returns None) */
    LAW_MATH_DOMAIN,        /* an infinite angle (Python's math.cos raises "math domain error") */
    LAW_NO_STATIC_SAG       /* no static sag under gravity (law.NoStaticSag) */
} LawResult;

/* One sample: the state at k + 1 (xn) and the outputs of sample k (y). */
LawResult ctl_law(const LawConstants *c, const double x[CTL_N_STATE], const double u[CTL_N_IN],
            double xn[CTL_N_STATE], double y[CTL_N_OUT]);

#endif
