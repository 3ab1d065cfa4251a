/* The controller's nominal arm, built from its nom_* parameters as fmus/plant/arm.py
 * builds a two-link arm with two clamped-mass modes per link (fmus/plant/modes.py): the
 * mode shapes, their Gram matrices and first moments, the modal stiffness and damping,
 * and the constants of the plant's scalar path (fmus/plant/scalar.py constants) that
 * the shared twolink_mass_and_bias reads (fmus/native/twolink.h). */
#ifndef DEBURR_CONTROLLER_ARM_H
#define DEBURR_CONTROLLER_ARM_H

#include "law.h"

/* the two-link record (fmus/plant/params.py PlantParams, the fields the arm needs) */
typedef struct {
    double l1, l2, rho1, rho2, EI1, EI2, m_h2, J_h1, J_h2, m_p, J_p, zeta, J_m1, J_m2;
    int gravity;
} ArmRecord;

/* what the design needs of the arm */
typedef struct {
    TwoLinkConstants scalar;  /* fmus/plant/scalar.py Constants (kinematics .. mass) */
    double phiL[2][2], dphiL[2][2];   /* phi_ij(l_i), phi_ij'(l_i) */
    double omega[2][2];     /* clamped-mass natural frequencies (rad/s) */
    double K[6][6], D[6][6];          /* stiffness and damping (eq. 7) */
    double g;               /* gravity along -x2 (0: off) */
} NominalArm;

/* Build the arm. 0: ok; -1: a mode could not be found (message in msg). */
int ctl_arm_build(const ArmRecord *p, NominalArm *a, char *msg, size_t len);

/* M(q) of the arm at q (6 x 6, symmetric) */
void ctl_mass_matrix(const NominalArm *a, const double q[6], double M[36]);

#endif
