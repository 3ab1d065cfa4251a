/* Test hook: the C law (fmus/controller/native/law.c) on constants given as one flat array
 * (the Python design's, flattened by tests/native/controller_native_drive.py), so that the
 * law alone is compared with the Python law on the same design. */
#include <string.h>

#include "design.h"
#include "law.h"

static void take(double *dst, const double **src, int n)
{
    int i;
    for (i = 0; i < n; i++) dst[i] = *(*src)++;
}

static void unflatten_constants(LawConstants *c, const double *f)
{
    memset(c, 0, sizeof *c);                /* no contour: the edges of kind 0 and 1 */
    memcpy(&c->arm, f, sizeof c->arm);      /* 53 doubles, no padding (twolink.h) */
    f += sizeof c->arm / sizeof(double);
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
    c->delayed = (int)*f++;
}

int hook_law(const double *flat, const double *x, const double *u, double *xn, double *y)
{
    LawConstants c;
    unflatten_constants(&c, flat);
    return ctl_law(&c, x, u, xn, y);
}

void hook_mass_and_bias(const double *flat, const double *q, const double *dq, double *mh)
{
    LawConstants c;
    unflatten_constants(&c, flat);
    twolink_mass_and_bias(&c.arm, q, dq, 0.0, 0.0, mh, mh + 21);
}

static void put(double **dst, const double *src, int n)
{
    int i;
    for (i = 0; i < n; i++) *(*dst)++ = src[i];
}

/* the C design of the parameter vector p (value-reference order) into out: theta0 (6), the
 * calculated parameters (5), max_real_nominal, q_design (2), A0 (64), B0 (16), S (100),
 * F (16), G (4), Ad (4), Bd (16), then the law's constants as unflatten reads them (147).
 * 0: ok; else the message in msg. */
int hook_design(const double *p, double *out, char *msg, int len)
{
    static Design d;
    const LawConstants *c = &d.law;
    double head[17];
    int rc;
    ctl_design_free(&d);
    rc = ctl_design(p, "", &d, msg, (size_t)len);
    if (rc) return rc;
    put(&out, d.theta0, 6);
    put(&out, d.calc, 5);
    *out++ = d.max_real_nominal;
    put(&out, d.fast.q_design, 2);
    put(&out, d.fast.A0, 64);
    put(&out, d.fast.B0, 16);
    put(&out, d.fast.S, 100);
    put(&out, d.fast.F, 16);
    put(&out, d.fast.G, 4);
    put(&out, d.fast.Ad, 4);
    put(&out, d.fast.Bd, 16);
    memcpy(out, &c->arm, sizeof c->arm);    /* 53 doubles, no padding (twolink.h) */
    out += sizeof c->arm / sizeof(double);
    head[0] = c->l1; head[1] = c->l2; head[2] = c->phi11; head[3] = c->phi12;
    head[4] = c->phi21; head[5] = c->phi22; head[6] = c->dphi11; head[7] = c->dphi12;
    head[8] = c->edge.kind; head[9] = c->edge.L; head[10] = c->edge.c1; head[11] = c->edge.c2;
    head[12] = c->edge.R; head[13] = c->K_r; head[14] = c->K_p; head[15] = c->lambda_d;
    head[16] = c->K_dn;
    put(&out, head, 17);
    *out++ = c->v_reg;
    *out++ = c->fast_on;
    *out++ = c->deflected;
    *out++ = c->g;
    put(&out, c->Kf, 16);
    put(&out, c->Ad, 4);
    put(&out, c->Bd, 16);
    put(&out, c->Si1, 16);
    put(&out, c->Si2, 16);
    *out++ = c->a1; *out++ = c->b1; *out++ = c->a2; *out++ = c->b2;
    *out++ = c->delayed;
    return 0;
}
