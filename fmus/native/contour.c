/* The contour edge in C: fmus/process/contour.py (parse, locate, at), in its floating-point
 * operation order. Python's math.hypot is pyhypot.h's; math.remainder is exact, as C's is. */
#if defined(__unix__) || defined(__APPLE__)
#define _POSIX_C_SOURCE 200809L
#endif
#include "fpcontract.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contour.h"
#include "pyhypot.h"
#include "role.h"

#define TAU 6.283185307179586476925      /* math.tau */
#define JOIN_TOL 1e-6                      /* contour.JOIN_TOL */
#define KINK_TOL 1e-3                      /* contour.KINK_TOL */
#define N_SEGMENTS_MAX 100000              /* contour.N_SEGMENTS_MAX */

/* ------------------------------------------------------------------ the table's words */

/* the rows of the table: ';' separates them, whitespace the words (Python's str.split) */
typedef struct {
    const char *p;          /* the next character */
} Reader;

static int is_sep(int c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' ||
                                  c == '\v' || c == '\f'; }

/* the words of the next non-empty row into w[] (at most nmax, each at most 63 chars): the
 * count (nmax + 1: too many), 0 at the end of the table */
static int next_row(Reader *r, char w[][64], int nmax)
{
    for (;;) {
        int n = 0;
        if (*r->p == '\0') return 0;
        while (*r->p != '\0' && *r->p != ';') {
            const char *b;
            size_t k;
            while (is_sep((unsigned char)*r->p)) r->p++;
            if (*r->p == '\0' || *r->p == ';') break;
            b = r->p;
            while (*r->p != '\0' && *r->p != ';' && !is_sep((unsigned char)*r->p)) r->p++;
            k = (size_t)(r->p - b);
            if (n < nmax) {
                if (k > 63) k = 63;
                memcpy(w[n], b, k);
                w[n][k] = '\0';
            }
            n++;
        }
        if (*r->p == ';') r->p++;
        if (n > 0) return n > nmax ? nmax + 1 : n;
    }
}

/* Python's float() of a word, finite; 0: ok */
static int number(const char *word, double *v, const char *what, int i, char *msg, size_t len)
{
    char *end;
    *v = strtod(word, &end);
    if (*word == '\0' || *end != '\0') {
        fmu_say(msg, len, "%s: segment %d: '%s' is not a number", what, i, word);
        return 1;
    }
    if (!isfinite(*v)) {
        fmu_say(msg, len, "%s: segment %d: '%s' is not a finite number", what, i, word);
        return 1;
    }
    return 0;
}

/* the ends of a segment and their unit tangents (contour._ends) */
static void ends(const ContourSegment *s, double e[8])
{
    if (s->kind == CONTOUR_LINE) {
        e[0] = s->x0; e[1] = s->y0; e[2] = s->ux; e[3] = s->uy;
        e[4] = s->x1; e[5] = s->y1; e[6] = s->ux; e[7] = s->uy;
    } else {
        double a1 = s->a0 + s->phi;
        e[0] = s->xs; e[1] = s->ys; e[2] = -s->sg * sin(s->a0); e[3] = s->sg * cos(s->a0);
        e[4] = s->xe; e[5] = s->ye; e[6] = -s->sg * sin(a1); e[7] = s->sg * cos(a1);
    }
}

/* contour._check_join: segment i (b) starts where segment prev (a) ends, with its tangent */
static int check_join(const ContourSegment *a, const ContourSegment *b, int i, int prev,
                      const char *what, char *msg, size_t len)
{
    double ea[8], eb[8], gap, turn;
    ends(a, ea);
    ends(b, eb);
    gap = py_hypot(eb[0] - ea[4], eb[1] - ea[5]);
    if (!(gap <= JOIN_TOL)) {
        fmu_say(msg, len, "%s: segment %d starts %.3g m from where segment %d ends, at "
                "(%.6g, %.6g) m (at most %g m)", what, i, gap, prev, ea[4], ea[5], JOIN_TOL);
        return 1;
    }
    turn = atan2(ea[6] * eb[3] - ea[7] * eb[2], ea[6] * eb[2] + ea[7] * eb[3]);
    if (!(fabs(turn) <= KINK_TOL)) {
        fmu_say(msg, len, "%s: a corner of %.4g deg between segments %d and %d, at "
                "(%.6g, %.6g) m: the edge must be smooth (round it with a fillet)", what,
                turn * (180.0 / 3.141592653589793), prev, i, ea[4], ea[5]);
        return 1;
    }
    return 0;
}

int contour_parse(const char *text, const char *name, Contour *c, char *msg, size_t len)
{
    char what[80], w[7][64];
    Reader r;
    int n, i;
    size_t cap = 0;
    double s0 = 0.0;

    memset(c, 0, sizeof *c);
    snprintf(what, sizeof what, "parameter %s", name);
    r.p = text;
    n = next_row(&r, w, 2);
    if (n == 0 || n > 2 || (strcmp(w[0], "left") != 0 && strcmp(w[0], "right") != 0)
            || (n == 2 && strcmp(w[1], "closed") != 0)) {
        fmu_say(msg, len, "%s: the table starts with the side of the material, 'left' or "
                "'right' of the direction of travel (and 'closed' for a closed contour), then "
                "'; ' and the segments", what);
        return 1;
    }
    c->side = strcmp(w[0], "left") == 0 ? 1 : -1;
    c->closed = n == 2;
    {   /* count the non-empty rows (Python counts them before it parses any) */
        Reader t = r;
        char u[7][64];
        size_t k = 0;
        while (next_row(&t, u, 6) > 0) k++;
        if (k == 0) {
            fmu_say(msg, len, "%s: the table has no segment", what);
            return 1;
        }
        if (k > N_SEGMENTS_MAX) {
            fmu_say(msg, len, "%s: %lu segments, at most %d", what, (unsigned long)k,
                    N_SEGMENTS_MAX);
            return 1;
        }
        cap = k;
    }
    c->seg = (ContourSegment *)calloc(cap, sizeof *c->seg);
    if (c->seg == NULL) {
        fmu_say(msg, len, "out of memory");
        return 1;
    }
    for (i = 1; (n = next_row(&r, w, 6)) > 0; i++) {
        ContourSegment *s = &c->seg[i - 1];
        double v[5];
        int k;
        if (strcmp(w[0], "line") == 0 && n == 5) {
            double dx, dy;
            for (k = 0; k < 4; k++)
                if (number(w[k + 1], &v[k], what, i, msg, len)) goto fail;
            s->kind = CONTOUR_LINE;
            s->x0 = v[0]; s->y0 = v[1]; s->x1 = v[2]; s->y1 = v[3];
            dx = s->x1 - s->x0;
            dy = s->y1 - s->y0;
            s->l = py_hypot(dx, dy);
            if (!(s->l > 0.0)) {
                fmu_say(msg, len, "%s: segment %d: the line has no length", what, i);
                goto fail;
            }
            s->ux = dx / s->l;
            s->uy = dy / s->l;
        } else if (strcmp(w[0], "arc") == 0 && n == 6) {
            double a1;
            char b[40];
            for (k = 0; k < 5; k++)
                if (number(w[k + 1], &v[k], what, i, msg, len)) goto fail;
            s->kind = CONTOUR_ARC;
            s->cx = v[0]; s->cy = v[1]; s->R = v[2]; s->a0 = v[3]; s->phi = v[4];
            if (!(s->R > 0.0)) {
                fmu_repr(s->R, b, sizeof b);
                fmu_say(msg, len, "%s: segment %d: the radius %s m must be > 0", what, i, b);
                goto fail;
            }
            if (!(s->phi != 0.0 && fabs(s->phi) <= TAU)) {
                fmu_repr(s->phi, b, sizeof b);
                fmu_say(msg, len, "%s: segment %d: the sweep %s rad must be nonzero and at "
                        "most 2 pi", what, i, b);
                goto fail;
            }
            s->l = s->R * fabs(s->phi);
            a1 = s->a0 + s->phi;
            s->a_mid = s->a0 + 0.5 * s->phi;
            s->half = 0.5 * fabs(s->phi);
            s->sg = s->phi > 0.0 ? 1.0 : -1.0;
            s->xs = s->cx + s->R * cos(s->a0);
            s->ys = s->cy + s->R * sin(s->a0);
            s->xe = s->cx + s->R * cos(a1);
            s->ye = s->cy + s->R * sin(a1);
        } else {
            char row[200] = "";
            for (k = 0; k < n && k < 6; k++) {
                if (k) strncat(row, " ", sizeof row - strlen(row) - 1);
                strncat(row, w[k], sizeof row - strlen(row) - 1);
            }
            fmu_say(msg, len, "%s: segment %d: expected 'line x0 y0 x1 y1' or 'arc cx cy R a0 "
                    "phi', got '%s'", what, i, row);
            goto fail;
        }
        s->s0 = s0;
        if (i > 1 && check_join(&c->seg[i - 2], s, i, i - 1, what, msg, len)) goto fail;
        s0 = s0 + s->l;
        c->n = (size_t)i;
    }
    c->length = s0;
    if (c->closed && check_join(&c->seg[c->n - 1], &c->seg[0], 1, (int)c->n, what, msg, len))
        goto fail;
    return 0;
fail:
    contour_free(c);
    return 1;
}

void contour_free(Contour *c)
{
    free(c->seg);
    memset(c, 0, sizeof *c);
}

int contour_copy(Contour *dst, const Contour *src)
{
    *dst = *src;
    if (src->seg == NULL) return 0;
    dst->seg = (ContourSegment *)malloc(src->n * sizeof *src->seg);
    if (dst->seg == NULL) {
        memset(dst, 0, sizeof *dst);
        return -1;
    }
    memcpy(dst->seg, src->seg, src->n * sizeof *src->seg);
    return 0;
}

/* ------------------------------------------------------------------ geometry */

void contour_locate(const Contour *c, double x, double y, double o[7])
{
    long first = c->closed ? -1 : 0, last = c->closed ? (long)c->n : (long)c->n - 1;
    double best = INFINITY, bu = 0.0, bo = 0.0;
    long bi = -1, i;
    const ContourSegment *s;
    for (i = 0; i < (long)c->n; i++) {
        double dist, u, off;
        s = &c->seg[i];
        if (s->kind == CONTOUR_LINE) {
            double dx = x - s->x0, dy = y - s->y0;
            u = s->ux * dx + s->uy * dy;
            off = s->ux * dy - s->uy * dx;
            if (u < 0.0 && i > first) dist = py_hypot(dx, dy);
            else if (u > s->l && i < last) dist = py_hypot(x - s->x1, y - s->y1);
            else dist = fabs(off);
        } else {
            double dx = x - s->cx, dy = y - s->cy, rho = py_hypot(dx, dy);
            if (rho == 0.0) continue;
            u = s->half + s->sg * remainder(atan2(dy, dx) - s->a_mid, TAU);
            off = rho;
            if (u < 0.0 && i > first) dist = py_hypot(x - s->xs, y - s->ys);
            else if (u > 2.0 * s->half && i < last) dist = py_hypot(x - s->xe, y - s->ye);
            else dist = fabs(rho - s->R);
        }
        if (dist < best) {
            best = dist; bi = i; bu = u; bo = off;
        }
    }
    if (bi < 0) {
        for (i = 0; i < 7; i++) o[i] = NAN;
        return;
    }
    s = &c->seg[bi];
    if (s->kind == CONTOUR_LINE) {
        o[0] = c->side * bo;
        o[1] = s->s0 + bu;
        o[2] = -c->side * s->uy;
        o[3] = c->side * s->ux;
        o[4] = s->ux;
        o[5] = s->uy;
        o[6] = 0.0;
    } else {
        double rho = bo, c1 = (x - s->cx) / rho, c2 = (y - s->cy) / rho;
        double side = (double)c->side;
        o[0] = side * s->sg * (s->R - rho);
        o[1] = s->s0 + s->R * bu;
        o[2] = -side * s->sg * c1;
        o[3] = -side * s->sg * c2;
        o[4] = -s->sg * c2;
        o[5] = s->sg * c1;
        o[6] = side * s->sg / s->R;
    }
}

void contour_at(const Contour *c, double s, double o[7])
{
    /* contour.index_at: bisect_right(starts, s) - 1, clamped */
    size_t lo = 0, hi = c->n;
    const ContourSegment *g;
    double side = (double)c->side;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (s < c->seg[mid].s0) hi = mid; else lo = mid + 1;
    }
    g = &c->seg[lo == 0 ? 0 : lo - 1];
    if (g->kind == CONTOUR_LINE) {
        double u = s - g->s0;
        o[0] = g->x0 + u * g->ux; o[1] = g->y0 + u * g->uy;
        o[2] = g->ux; o[3] = g->uy;
        o[4] = -side * g->uy; o[5] = side * g->ux;
        o[6] = 0.0;
    } else {
        double a = g->a0 + g->sg * (s - g->s0) / g->R, ca = cos(a), sa = sin(a);
        o[0] = g->cx + g->R * ca; o[1] = g->cy + g->R * sa;
        o[2] = -g->sg * sa; o[3] = g->sg * ca;
        o[4] = -side * g->sg * ca; o[5] = -side * g->sg * sa;
        o[6] = side * g->sg / g->R;
    }
}
