/* The scalar dynamics of the two-link flexible arm with two clamped-mass modes per link
 * (fmus/plant/scalar.py), shared by the native plant and the native controller's nominal
 * arm (twolink.c). */
#ifndef DEBURR_NATIVE_TWOLINK_H
#define DEBURR_NATIVE_TWOLINK_H

/* scalar.py Constants, the fields dynamics() reads, in the order of its named tuples
 * Kinematics, Inertia, Gravity, MassMatrix (53 doubles, no padding) */
typedef struct {
    /* Kinematics: lengths; phi_ij(l_i); phi_1j'(l_1) */
    double l1, l2, p1, p2, P1, P2, s1, s2;
    /* Inertia: products of B's rows t_1 and a_2; Gram entries (point masses folded in) */
    double c02, c03, c23, s11, s12, s22, a22, a23, a33;
    double G00, G01, G02, G03, G22, G23, G33;
    /* Gravity: first moments, and g along -x2 (0: off) */
    double n1, n2, n3, o0, o1, o2, o3, g;
    /* MassMatrix: the constant part of M, upper triangle row by row (t1_t1, t1_t2, ...) */
    double mass[21];
} TwoLinkConstants;

typedef enum {
    TWOLINK_OK = 0,
    TWOLINK_INFINITE_ANGLE,          /* Python's math.cos raises "math domain error" */
    TWOLINK_NOT_POSITIVE_DEFINITE    /* a pivot of the Cholesky factor of M is not positive */
} TwoLinkStatus;

/* scalar.dynamics without tau at q = [t1, t2, d11, d12, d21, d22], q': M (upper triangle row
 * by row, 21) and h = C q' + G - J^T F (6) with the tip force F = (F0, F1). */
TwoLinkStatus twolink_mass_and_bias(const TwoLinkConstants *c, const double q[6],
                                    const double dq[6], double F0, double F1, double m[21],
                                    double h[6]);

#endif
