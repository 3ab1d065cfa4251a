/* PlantNative: the two-link flexible arm with two clamped-mass modes per link (Lin & Fu
 * eq. 6-12 in De Luca & Siciliano's closed form) as plain C functions.
 *
 * setup.c builds the arm once from the parameters (modes, Gram matrices, the constants of
 * the scalar path: fmus/plant/{modes,arm}.py and scalar.constants); dynamics.c is
 * fmus/plant/scalar.py (M, C q' + G - J^T F, the Cholesky solve, the tip, the energies) in
 * the same floating-point operation order; model.c the parameter record, the integrators
 * of fmus/plant/integrators.py and the functions the shared FMI layer calls
 * (fmus/native/role.h). readme.md maps them.
 */
#ifndef PLANT_NATIVE_MODEL_H
#define PLANT_NATIVE_MODEL_H

#include "role.h"
#include "twolink.h"

/* scalar.py Constants, field for field and in its order (77 doubles, no padding): what the
 * scalar path needs of one arm; first the fields of its dynamics (twolink.h). */
typedef struct {
    TwoLinkConstants arm;
    /* StiffnessDamping: the modal blocks of K, the diagonal of D on q_f */
    double k22, k23, k32, k33, k44, k45, k54, k55, D2, D3, D4, D5;
    /* Strain: half thickness and root curvatures phi_ij''(0) per link */
    double half_thick1, dd11, dd12, half_thick2, dd21, dd22;
    /* Factor: the constant entries of the Cholesky factor (order d21, d22, t1, t2, d11, d12) */
    double i4, L54, i5, L14, L15, S11;
} PlantConstants;

/* fmus/plant/drives.py Drives: the drives' limits at the joint side (drives.h) */
typedef struct {
    int saturation, friction;     /* the switches */
    double tau_max[2];            /* N m */
    double f_c[2];                /* Coulomb, N m */
    double f_v[2];                /* viscous, N m s/rad */
    double dq_reg;                /* rad/s: tanh(dq / dq_reg) for sign(dq) */
} PlantDrives;
/* fmus/plant/gauges.py GaugeConstants: per gauge its half thickness, the curvatures of its
 * link's two modes at the gauge, the index of its link's first modal coordinate in x */
typedef struct {
    double c[4], k1[4], k2[4];
    int j[4];
} GaugeConstants;

/* A validated parameter set and the arm built from it. */
struct ModelSetup {
    double p[N_PARAMS];
    PlantConstants c;
    PlantDrives d;
    double root[2][2];        /* b_ij l_i, the roots of the frequency equations */
    double mode_freq[4];      /* clamped-mass frequencies (Hz), ordered as q_f */
    GaugeConstants gauges;    /* the strain gauges (gauges.c) */
};

/* x = [q; q'], q = [t1, t2, d11, d12, d21, d22]; the state before the last step and the
 * two times, for the force Jacobian about the tool state the force was computed from
 * (slave.Plant._state_at: its stamp t_s is one of them) */
struct ModelState {
    double x[12];
    double tau_held[2];       /* the input torque held over the last step (slave.tau_held) */
    double t_x;               /* the time of x (slave.t_x): the start time, then t + h */
    double x_prev[12];        /* x before the last step (slave.x_prev) */
    double t_prev;            /* its time (slave.t_prev) */
    double has_prev;          /* 1: x_prev, t_prev hold a state; 0: no step yet (None) */
};

/* ------------------------------------------------------------------ setup.c */

/* fmus/plant/modes.py frequency_function: the frequency equation of a clamped beam with a
 * tip body, divided by cosh(lam). */
double plant_frequency_function(double lam, double mbar, double jbar);
/* The first two roots b l of it (bracketed on a grid of step 0.002, refined by bisection
 * to adjacent doubles). */
int plant_roots(double mbar, double jbar, double root[2]);
/* The arm of the parameters p (validated): the modes, the constants, mode_freq. */
int plant_build(const double p[N_PARAMS], ModelSetup *m, char *msg, size_t len);

/* gauges.py gauge_constants from a link's mode coefficients (setup.c calls it with each
 * link's modes): gauge g of link i at x_g gets k1, k2 = phi_i1''(x_g), phi_i2''(x_g) */
void plant_gauge_curvatures(const double beta[2], const double C1[2], const double C2[2],
                            const double S[2], const double D[2], int link,
                            const double p[N_PARAMS], GaugeConstants *g);

/* ------------------------------------------------------------------ gauges.c */

/* gauges.validate_gauges: each gauge on its link (x_g <= l). 0: valid; else a message. */
int plant_validate_gauges(const double p[N_PARAMS], char *msg, size_t len);
/* gauges.gauge_strain_floats: eps_g = -(c (k1 d_i1 + k2 d_i2)) at state x (4) */
void plant_gauge_strain(const GaugeConstants *g, const double x[12], double eps[4]);

/* ------------------------------------------------------------------ dynamics.c */

/* scalar.dynamics with tau: q'' (6), M q'' = [tau; 0] - h - D q' - K q solved by the Cholesky
 * factor of M (twolink.h: TWOLINK_INFINITE_ANGLE, TWOLINK_NOT_POSITIVE_DEFINITE). */
TwoLinkStatus plant_forward_dynamics(const PlantConstants *c, const double q[6],
                                     const double dq[6], double F0, double F1,
                                     const double tau[2], double ddq[6]);
/* scalar.tip_position_and_velocity: (x, y) and, if dq is not NULL, (vx, vy) in xv[0..3]. */
void plant_tip(const PlantConstants *c, const double q[6], const double dq[6], double xv[4]);
/* scalar.root_strain, scalar.kinetic_energy + scalar.potential_energy */
void plant_root_strain(const PlantConstants *c, const double q[6], double strain[2]);
int plant_energy(const PlantConstants *c, const double q[6], const double dq[6], double *E);

/* ------------------------------------------------------------------ model.c */

/* integrators.LinearForce: F_tip linear in the tool's state over a step (force_jacobian) */
typedef struct {
    double dF_dx[4];        /* N/m, row-major */
    double dF_dv[4];        /* N.s/m, row-major */
    double tip0[4];         /* x_tip, v_tip at the step's start */
} PlantLinearForce;

/* integrators.rk4_scalar / runge_kutta_scalar(dop853): n_sub substeps of hs on x, with
 * (F0, F1) held (lin NULL) or linear in the tool's state (integrators.linear_force).
 * 0: ok; else the code of plant_forward_dynamics. */
int plant_rk4(const PlantConstants *c, double x[12], const double tau[2], double F0,
              double F1, double hs, long long n_sub, const PlantLinearForce *lin);
int plant_dop853(const PlantConstants *c, double x[12], const double tau[2], double F0,
                 double F1, double hs, long long n_sub, const PlantLinearForce *lin);
/* the same with the drives' joint friction at every stage (d NULL or friction off: the
 * two above exactly); tau is the torque after the saturation */
int plant_rk4_drives(const PlantConstants *c, const PlantDrives *d, double x[12],
                     const double tau[2], double F0, double F1, double hs, long long n_sub,
                     const PlantLinearForce *lin);
int plant_dop853_drives(const PlantConstants *c, const PlantDrives *d, double x[12],
                        const double tau[2], double F0, double F1, double hs,
                        long long n_sub, const PlantLinearForce *lin);
/* the outputs (OUT_* order) at state x (Plant's _publish_state, _tip, _signals) */
int plant_outputs(const PlantConstants *c, const double x[12], double y[N_OUTPUTS]);

#endif
