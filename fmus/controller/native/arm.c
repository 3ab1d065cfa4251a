/* The controller's nominal arm: fmus/plant/modes.py and fmus/plant/arm.py (build_chain,
 * two links, two modes each) and the constants of fmus/plant/scalar.py. The modes are the
 * shared modes.h's (the roots bracketed on the grid of modes.py and refined by Brent's method
 * with its tolerances; the quadratures Gauss-Legendre of the orders of modes.py). The results
 * agree with the Python arm to rounding (a few units in the last place), not bit for bit:
 * numpy's Gauss-Legendre nodes and BLAS sums round differently
 * (tests/native/test_controller_native.py). */
#include "fpcontract.h"

#include <math.h>
#include <string.h>

#include "arm.h"
#include "modes.h"
#include "role.h"

void ctl_mass_matrix(const NominalArm *a, const double q[6], double M[36])
{
    static const double zero[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    double mh[27];
    int i, j, k = 0;
    twolink_mass_and_bias(&a->scalar, q, zero, 0.0, 0.0, mh, mh + 21);
    for (i = 0; i < 6; i++)
        for (j = i; j < 6; j++, k++) M[i * 6 + j] = M[j * 6 + i] = mh[k];
}

int ctl_arm_build(const ArmRecord *p, NominalArm *a, char *msg, size_t len)
{
    const double l[2] = {p->l1, p->l2}, rho[2] = {p->rho1, p->rho2}, EI[2] = {p->EI1, p->EI2};
    const double J_h[2] = {p->J_h1, p->J_h2}, J_m[2] = {p->J_m1, p->J_m2};
    const double m_pt[2] = {p->m_h2, p->m_p};
    double Mt[2], Jt[2], Gram[2][4][4], mom[2][4], A[2][6], a_p[6], Mrot[6][6];
    double G1[4][4], G2[4][4], mo1[4], mo2[4], bL[2][4], Y[5][6], Qc[5][5], Mc[6][6];
    LinkModes md[2];
    int i, j, k, r, c;
    memset(a, 0, sizeof *a);
    /* tip bodies of the clamped-mass problems: everything distal, arm extended */
    modes_tip_bodies(p->l2, p->rho2, p->m_h2, p->J_h2, p->m_p, p->J_p, Mt, Jt);
    for (i = 0; i < 2; i++) {
        int rc = modes_link(l[i], rho[i], EI[i], Mt[i], Jt[i], &md[i], a->omega[i]);
        if (rc) {               /* arm.build's words */
            modes_not_found(i + 1, rc, l[i], rho[i], EI[i], Mt[i], Jt[i], msg, len);
            return -1;
        }
    }
    for (i = 0; i < 2; i++) {
        double xg[MODES_MAX_GAUSS], wg[MODES_MAX_GAUSS], v[2];
        int ng = modes_n_gauss(md[i].lam[1]) + 8, q;
        modes_link_eval(&md[i], l[i], 0, a->phiL[i]);
        modes_link_eval(&md[i], l[i], 1, a->dphiL[i]);
        modes_gauss_legendre(ng, l[i], xg, wg);
        memset(Gram[i], 0, sizeof Gram[i]);
        memset(mom[i], 0, sizeof mom[i]);
        for (q = 0; q < ng; q++) {
            double b[4], d2[2];
            modes_link_eval(&md[i], xg[q], 0, v);
            b[0] = 1.0; b[1] = xg[q]; b[2] = v[0]; b[3] = v[1];
            for (r = 0; r < 4; r++) {
                mom[i][r] += wg[q] * b[r];
                for (c = 0; c < 4; c++) Gram[i][r][c] += b[r] * wg[q] * b[c];
            }
            modes_link_eval(&md[i], xg[q], 2, d2);
            for (r = 0; r < 2; r++)
                for (c = 0; c < 2; c++) a->K[2 + 2 * i + r][2 + 2 * i + c] += d2[r] * wg[q] * d2[c];
        }
        for (r = 0; r < 4; r++) {
            mom[i][r] *= rho[i];
            for (c = 0; c < 4; c++) Gram[i][r][c] *= rho[i];
        }
        for (r = 0; r < 2; r++) {
            for (c = 0; c < 2; c++) a->K[2 + 2 * i + r][2 + 2 * i + c] *= EI[i];
            a->D[2 + 2 * i + r][2 + 2 * i + r] = 2.0 * p->zeta * a->omega[i][r];
        }
    }
    /* absolute angles alpha = A q, payload angle a_p */
    memset(A, 0, sizeof A);
    A[0][0] = 1.0;
    for (j = 0; j < 6; j++) A[1][j] = A[0][j];
    A[1][2] += a->dphiL[0][0];
    A[1][3] += a->dphiL[0][1];
    A[1][1] += 1.0;
    for (j = 0; j < 6; j++) a_p[j] = A[1][j];
    a_p[4] += a->dphiL[1][0];
    a_p[5] += a->dphiL[1][1];
    /* constant rotary part of M: rotors, hubs, payload */
    memset(Mrot, 0, sizeof Mrot);
    Mrot[0][0] = J_m[0];
    Mrot[1][1] = J_m[1];
    for (i = 0; i < 2; i++)
        for (r = 0; r < 6; r++)
            for (c = 0; c < 6; c++) Mrot[r][c] += J_h[i] * (A[i][r] * A[i][c]);
    for (r = 0; r < 6; r++)
        for (c = 0; c < 6; c++) Mrot[r][c] += p->J_p * (a_p[r] * a_p[c]);
    /* scalar.py constants: point masses folded into the Gram matrices */
    bL[0][0] = 1.0; bL[0][1] = l[0]; bL[0][2] = a->phiL[0][0]; bL[0][3] = a->phiL[0][1];
    bL[1][0] = 1.0; bL[1][1] = l[1]; bL[1][2] = a->phiL[1][0]; bL[1][3] = a->phiL[1][1];
    for (r = 0; r < 4; r++)
        for (c = 0; c < 4; c++) {
            G1[r][c] = Gram[0][r][c] + m_pt[0] * (bL[0][r] * bL[0][c]);
            G2[r][c] = Gram[1][r][c] + m_pt[1] * (bL[1][r] * bL[1][c]);
        }
    for (r = 0; r < 4; r++)
        for (c = 0; c < r; c++) {
            G1[r][c] = G1[c][r] = 0.5 * (G1[r][c] + G1[c][r]);
            G2[r][c] = G2[c][r] = 0.5 * (G2[r][c] + G2[c][r]);
        }
    for (r = 0; r < 4; r++) {
        mo1[r] = mom[0][r] + m_pt[0] * bL[0][r];
        mo2[r] = mom[1][r] + m_pt[1] * bL[1][r];
    }
    memset(Y, 0, sizeof Y);
    Y[0][0] = 1.0;
    Y[1][0] = l[0]; Y[1][2] = a->phiL[0][0]; Y[1][3] = a->phiL[0][1];
    for (j = 0; j < 6; j++) Y[2][j] = A[1][j];
    Y[3][4] = 1.0;
    Y[4][5] = 1.0;
    memset(Qc, 0, sizeof Qc);
    Qc[1][1] = G2[0][0];
    for (k = 0; k < 3; k++) Qc[2][2 + k] = Qc[2 + k][2] = G2[1][1 + k];
    for (r = 0; r < 2; r++)
        for (c = 0; c < 2; c++) Qc[3 + r][3 + c] = G2[2 + r][2 + c];
    for (r = 0; r < 6; r++)
        for (c = 0; c < 6; c++) {
            /* Y1' G1 Y1 with Y1 rows (1 -> t1, 2 -> d11, 3 -> d12): link 1 undeflected */
            static const int y1[6] = {1, -1, 2, 3, -1, -1};
            double s = Mrot[r][c], t = 0.0;
            if (y1[r] >= 0 && y1[c] >= 0) s += G1[y1[r]][y1[c]];
            for (i = 0; i < 5; i++)
                for (j = 0; j < 5; j++) t += Y[i][r] * Qc[i][j] * Y[j][c];
            Mc[r][c] = s + t;
        }
    for (r = 0; r < 6; r++)
        for (c = 0; c < r; c++) Mc[r][c] = Mc[c][r] = 0.5 * (Mc[r][c] + Mc[c][r]);
    {
        double s1 = a->dphiL[0][0], s2 = a->dphiL[0][1], p1 = a->phiL[0][0], p2 = a->phiL[0][1];
        TwoLinkConstants *f = &a->scalar;
        f->l1 = l[0]; f->l2 = l[1]; f->p1 = p1; f->p2 = p2;
        f->P1 = a->phiL[1][0]; f->P2 = a->phiL[1][1]; f->s1 = s1; f->s2 = s2;
        f->c02 = l[0] * s1 + p1; f->c03 = l[0] * s2 + p2; f->c23 = p1 * s2 + s1 * p2;
        f->s11 = s1 * s1; f->s12 = s1 * s2; f->s22 = s2 * s2;
        f->a22 = G1[2][2]; f->a23 = G1[2][3]; f->a33 = G1[3][3];
        f->G00 = G2[0][0]; f->G01 = G2[0][1]; f->G02 = G2[0][2]; f->G03 = G2[0][3];
        f->G22 = G2[2][2]; f->G23 = G2[2][3]; f->G33 = G2[3][3];
        f->n1 = mo1[1]; f->n2 = mo1[2]; f->n3 = mo1[3];
        f->o0 = mo2[0]; f->o1 = mo2[1]; f->o2 = mo2[2]; f->o3 = mo2[3];
        a->g = p->gravity ? 9.81 : 0.0;
        f->g = a->g;
        k = 0;
        for (r = 0; r < 6; r++)
            for (c = r; c < 6; c++) a->scalar.mass[k++] = Mc[r][c];
    }
    return 0;
}
