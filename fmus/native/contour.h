/* The contour edge (edge_kind = 2) in C: fmus/process/contour.py, in its floating-point
 * operation order (the same doubles), for the native process and the native controller.
 * The table is parsed into a malloc'ed Contour; contour_locate scans every segment (the
 * Python form's index of near segments only speeds it up, never changes a value). */
#ifndef DEBURR_NATIVE_CONTOUR_H
#define DEBURR_NATIVE_CONTOUR_H

#include <stddef.h>

enum { CONTOUR_LINE = 0, CONTOUR_ARC = 1 };

/* one segment: contour.py's tuples, named */
typedef struct {
    int kind;
    /* line: x0, y0, x1, y1, ux, uy; arc: cx, cy, R, a0, phi, a_mid, half, sg, ends */
    double x0, y0, x1, y1, ux, uy;
    double cx, cy, R, a0, phi, a_mid, half, sg, xs, ys, xe, ye;
    double l, s0;
} ContourSegment;

typedef struct {
    int side;               /* +1 material left of the direction of travel, -1 right */
    int closed;
    size_t n;
    ContourSegment *seg;
    double length;
} Contour;

/* Parse the table (contour.parse). 0: ok (c->seg malloc'ed; free with contour_free); else
 * writes contour.py's message, naming the parameter `name`, into msg. */
int contour_parse(const char *text, const char *name, Contour *c, char *msg, size_t len);
void contour_free(Contour *c);
/* a deep copy; 0: ok, -1: out of memory */
int contour_copy(Contour *dst, const Contour *src);

/* contour.locate: o = (r_n, r_t, n1, n2, t1, t2, k) */
void contour_locate(const Contour *c, double x, double y, double o[7]);
/* contour.at: o = (x, y, t1, t2, n1, n2, k) */
void contour_at(const Contour *c, double s, double o[7]);

#endif
