/* Test hook: the C law (fmus/controller/native/law.c) on constants given as one flat array
 * (the Python design's, flattened by tests/native/controller_native_drive.py), so that the
 * law alone is compared with the Python law on the same design. */
#include "law.h"

static void take(double *dst, const double **src, int n)
{
    int i;
    for (i = 0; i < n; i++) dst[i] = *(*src)++;
}

static void unflatten(LawConstants *c, const double *f)
{
    take(c->arm.kin, &f, 8);
    take(c->arm.inertia, &f, 16);
    take(c->arm.gravity, &f, 8);
    take(c->arm.mass, &f, 21);
    c->l1 = *f++; c->l2 = *f++; c->phi11 = *f++; c->phi12 = *f++; c->phi21 = *f++;
    c->phi22 = *f++; c->dphi11 = *f++; c->dphi12 = *f++;
    c->edge.kind = (int)*f++; c->edge.L = *f++; c->edge.c1 = *f++; c->edge.c2 = *f++;
    c->edge.R = *f++;
    c->K_r = *f++; c->K_p = *f++; c->lambda_d = *f++; c->K_dn = *f++; c->v_reg = *f++;
    c->fast_on = (int)*f++; c->deflected = (int)*f++; c->g = *f++;
    take(c->Kf, &f, 16);
    take(c->Ad, &f, 4);
    take(c->Bd, &f, 16);
    take(c->Si1, &f, 16);
    take(c->Si2, &f, 16);
    c->a1 = *f++; c->b1 = *f++; c->a2 = *f++; c->b2 = *f++;
}

int hook_law(const double *flat, const double *x, const double *u, double *xn, double *y)
{
    LawConstants c;
    unflatten(&c, flat);
    return ctl_law(&c, x, u, xn, y);
}

void hook_mass_and_bias(const double *flat, const double *q, const double *dq, double *mh)
{
    LawConstants c;
    unflatten(&c, flat);
    ctl_mass_and_bias(&c.arm, q, dq, mh);
}
