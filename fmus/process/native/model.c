/* ProcessNative: the process model, the math only (no FMI here).
 *
 * Each function is the C form of the Python function of the same name in
 * fmus/process/model.py or fmus/process/edge.py, written in the same floating-point
 * operation order so that both give the same doubles (readme.md: "Equations").
 * Compile without floating-point contraction (-ffp-contract=off): a fused multiply-add
 * rounds once where Python rounds twice. The functions the shared FMI layer calls
 * (fmus/native/role.h) are at the end.
 */
#if defined(__unix__) || defined(__APPLE__)
#define _POSIX_C_SOURCE 200809L
#include "fpcontract.h"

#include <sys/stat.h>
#endif

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "pyhypot.h"

/* ------------------------------------------------------------------ parameter record */

/* model.py ProcessParams: name, unit, meaning, default, valid range (in declaration order,
 * which is the value-reference order and the order the checks run in). */
const ParamInfo MODEL_PARAMS[N_PARAMS] = {
    {"edge_kind", "1", "edge shape: 0 straight edge x1 = L, 1 circular arc, 2 contour (the "
     "table edge)",
     0.0, 1, 0, 1, 0, 0.0, 2.0, "0", "2"},
    {"L", "m", "straight edge position x1 = L",
     0.85, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"c1", "m", "arc centre, world x1",
     1.05, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"c2", "m", "arc centre, world x2",
     0.0, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"R", "m", "arc radius (workpiece = the disc)",
     0.2, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"k_e", "N/m", "contact stiffness: normal force per chamfer depth",
     20000.0, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"c_e", "N.s/m", "contact damping",
     200.0, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"k_b", "N.s/m3", "b1 per unit burr cross-section: b1 = k_b A_b",
     800000000.0, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"burr_thickness", "m", "burr thickness (A_b = h * thickness)",
     5e-05, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"b2", "N.s/m", "process parameter b2 of eq. 2 (normal velocity)",
     0.0, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"b3", "N", "threshold force b3 of eq. 2 (P_th / (w R))",
     0.1, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"v_reg", "m/s",
     "speed below which the direction of the cutting force is regularized (sgn(v) -> v / v_reg)",
     0.001, 1, 1, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"n_sections", "1", "number of burr sections used (1..4)",
     4.0, 1, 0, 1, 0, 1.0, 4.0, "1", "4"},
    {"burr_start", "m", "r_t where burr section 1 begins",
     -0.1, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"section_end_1", "m", "r_t where burr section 1 ends",
     -0.04, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"section_end_2", "m", "r_t where burr section 2 ends",
     0.0, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"section_end_3", "m", "r_t where burr section 3 ends",
     0.03, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"section_end_4", "m", "r_t where burr section 4 ends",
     0.1, 0, 0, 0, 0, 0.0, 0.0, NULL, NULL},
    {"burr_height_1", "m", "burr height in section 1",
     0.0005, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"burr_height_2", "m", "burr height in section 2",
     0.001, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"burr_height_3", "m", "burr height in section 3",
     0.002, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
    {"burr_height_4", "m", "burr height in section 4",
     0.0008, 1, 0, 0, 0, 0.0, 0.0, "0.0", NULL},
};

/* ------------------------------------------------------------------ validation (params.validate) */

int process_validate(const double p[N_PARAMS], char *msg, size_t len)
{
    char v[40], w[40];
    int i, n;
    const char *prev_name = "burr_start";
    double prev;

    /* fmus/params.py check(): finite, within [lo, hi] */
    if (fmu_check_params(MODEL_PARAMS, p, N_PARAMS, msg, len)) return 1;
    /* integers */
    {
        static const int ints[2] = {VR_EDGE_KIND, VR_N_SECTIONS};
        for (i = 0; i < 2; i++) {
            double x = p[ints[i]];
            if (x != floor(x)) {
                fmu_repr(x, v, sizeof v);
                fmu_say(msg, len, "parameter %s = %s must be an integer", MODEL_PARAMS[ints[i]].name, v);
                return 1;
            }
        }
    }
    /* section boundaries increase */
    n = (int)p[VR_N_SECTIONS];
    prev = p[VR_BURR_START];
    for (i = 1; i <= n; i++) {
        double end = p[VR_SECTION_END_1 + i - 1];
        if (!(end > prev)) {
            fmu_repr(end, v, sizeof v);
            fmu_repr(prev, w, sizeof w);
            fmu_say(msg, len, "parameter section_end_%d = %s m must be > %s = %s m (section "
                "boundaries must increase)", i, v, prev_name, w);
            return 1;
        }
        prev_name = MODEL_PARAMS[VR_SECTION_END_1 + i - 1].name;
        prev = end;
    }
    return 0;
}

/* ------------------------------------------------------------------ burr table (model.load_burr_table) */

static int is_regular_file(const char *path)
{
#if defined(__unix__) || defined(__APPLE__)
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
#else
    FILE *f = fopen(path, "rb");
    if (f == NULL) return 0;
    fclose(f);
    return 1;
#endif
}

static int is_space(int c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

/* strip in place: returns the first non-space character, cuts trailing spaces */
static char *strip(char *s)
{
    char *e;
    while (*s && is_space((unsigned char)*s)) s++;
    e = s + strlen(s);
    while (e > s && is_space((unsigned char)e[-1])) *--e = '\0';
    return s;
}

/* one number, all of the (stripped) cell: Python float() on the cells we expect
 * (strtod syntax: no '_' digit separators; hexadecimal floats are accepted) */
static int parse_number(char *cell, double *x)
{
    char *end, *s = strip(cell);
    if (*s == '\0') return 0;
    errno = 0;
    *x = strtod(s, &end);
    return *end == '\0';
}

/* next line of f without its end (\n, \r\n or \r: Python's universal newlines);
 * 0 at the end of the file */
static int read_line(FILE *f, char **buf, size_t *cap)
{
    size_t n = 0;
    int c, any = 0;
    for (;;) {
        c = fgetc(f);
        if (c == EOF) break;
        any = 1;
        if (c == '\n') break;
        if (c == '\r') {
            int d = fgetc(f);
            if (d != '\n' && d != EOF) ungetc(d, f);
            break;
        }
        if (n + 1 >= *cap) {
            size_t nc = *cap ? 2 * *cap : 256;
            char *nb = (char *)realloc(*buf, nc);
            if (nb == NULL) return -1;
            *buf = nb;
            *cap = nc;
        }
        (*buf)[n++] = (char)c;
    }
    if (!any) return 0;
    if (*buf == NULL) {
        *buf = (char *)malloc(1);
        if (*buf == NULL) return -1;
        *cap = 1;
    }
    (*buf)[n] = '\0';
    return 1;
}

/* model._profile: the rows (r_t, h) of a burr profile, checked; 0: ok */
static int check_profile(const double *r, const double *h, size_t n, const char *what,
                         char *msg, size_t len)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!isfinite(r[i]) || !isfinite(h[i])) {
            fmu_say(msg, len, "%s: values must be finite", what);
            return 1;
        }
    for (i = 0; i + 1 < n; i++)
        if (!(r[i + 1] - r[i] > 0)) {
            fmu_say(msg, len, "%s: r_t must be strictly increasing", what);
            return 1;
        }
    for (i = 0; i < n; i++)
        if (h[i] < 0) {
            fmu_say(msg, len, "%s: burr heights must be >= 0", what);
            return 1;
        }
    return 0;
}

/* model.parse_burr_profile: rows 'r_t h' separated by ';' (the String burr_profile) */
static int parse_profile(const char *text, double **r_out, double **h_out, size_t *n_out,
                         char *msg, size_t len)
{
    const char *p = text;
    size_t n = 0, cap = 0;
    double *r = NULL, *h = NULL;
    int row = 0, status = 1;
    *r_out = *h_out = NULL;
    *n_out = 0;
    for (;;) {
        const char *end = strchr(p, ';');
        size_t k = end ? (size_t)(end - p) : strlen(p);
        char buf[256], *w[3], *q;
        int nw = 0, toolong = k >= sizeof buf;
        row++;
        if (toolong) k = sizeof buf - 1;
        memcpy(buf, p, k);
        buf[k] = '\0';
        for (q = buf; *q;) {
            while (*q && is_space((unsigned char)*q)) q++;
            if (!*q) break;
            if (nw < 3) w[nw] = q;
            nw++;
            while (*q && !is_space((unsigned char)*q)) q++;
            if (*q) *q++ = '\0';
        }
        if (nw > 0) {
            double a, b;
            if (nw != 2 || toolong) {
                fmu_say(msg, len, "parameter burr_profile: row %d has %d numbers, expected 2 "
                        "(r_t h)", row, nw);
                goto done;
            }
            if (!parse_number(w[0], &a) || !parse_number(w[1], &b)) {
                fmu_say(msg, len, "parameter burr_profile: row %d is not numeric: '%s %s'",
                        row, w[0], w[1]);
                goto done;
            }
            if (n == cap) {
                size_t nc = cap ? 2 * cap : 16;
                double *nr = (double *)realloc(r, nc * sizeof *r), *nh;
                if (nr == NULL) { fmu_say(msg, len, "out of memory"); goto done; }
                r = nr;
                nh = (double *)realloc(h, nc * sizeof *h);
                if (nh == NULL) { fmu_say(msg, len, "out of memory"); goto done; }
                h = nh;
                cap = nc;
            }
            r[n] = a;
            h[n] = b;
            n++;
        }
        if (!end) break;
        p = end + 1;
    }
    if (n < 2) {
        fmu_say(msg, len, "parameter burr_profile: needs at least 2 rows (r_t h)");
        goto done;
    }
    if (check_profile(r, h, n, "parameter burr_profile", msg, len)) goto done;
    *r_out = r;
    *h_out = h;
    *n_out = n;
    r = h = NULL;
    status = 0;
done:
    free(r);
    free(h);
    return status;
}

int process_load_table(const char *path, double **r_out, double **h_out, size_t *n_out,
                       char *msg, size_t len)
{
    FILE *f;
    char *line = NULL;
    size_t cap = 0, n = 0, rcap = 0;
    double *r = NULL, *h = NULL;
    int lineno = 0, got, status = 1;

    *r_out = *h_out = NULL;
    *n_out = 0;
    if (!is_regular_file(path) || (f = fopen(path, "rb")) == NULL) {
        fmu_say(msg, len, "parameter burr_table = '%s': no such file", path);
        return 1;
    }
    while ((got = read_line(f, &line, &cap)) == 1) {
        char *s, *cell, *comma;
        double vals[2];
        int ncols = 0, numeric = 1;
        lineno++;
        s = strip(line);
        if (*s == '\0' || *s == '#') continue;
        {   /* keep the stripped line for the message */
            size_t sl = strlen(s);
            char *copy = (char *)malloc(sl + 1);
            if (copy == NULL) { fmu_say(msg, len, "out of memory"); goto done; }
            memcpy(copy, s, sl + 1);
            for (cell = copy;; cell = comma + 1) {
                double x;
                comma = strchr(cell, ',');
                if (comma) *comma = '\0';
                if (!parse_number(cell, &x)) { numeric = 0; break; }
                if (ncols < 2) vals[ncols] = x;
                ncols++;
                if (!comma) break;
            }
            free(copy);
        }
        if (!numeric) {
            if (n == 0) continue;               /* a header line */
            fmu_say(msg, len, "parameter burr_table = '%s': line %d is not numeric: '%s'",
                path, lineno, s);
            goto done;
        }
        if (ncols != 2) {
            fmu_say(msg, len, "parameter burr_table = '%s': line %d has %d columns, expected 2 "
                "(r_t, h)", path, lineno, ncols);
            goto done;
        }
        if (n == rcap) {
            size_t nc = rcap ? 2 * rcap : 16;
            double *nr = (double *)realloc(r, nc * sizeof *r);
            double *nh;
            if (nr == NULL) { fmu_say(msg, len, "out of memory"); goto done; }
            r = nr;
            nh = (double *)realloc(h, nc * sizeof *h);
            if (nh == NULL) { fmu_say(msg, len, "out of memory"); goto done; }
            h = nh;
            rcap = nc;
        }
        r[n] = vals[0];
        h[n] = vals[1];
        n++;
    }
    if (got < 0) { fmu_say(msg, len, "out of memory"); goto done; }
    if (n < 2) {
        fmu_say(msg, len, "parameter burr_table = '%s': needs at least 2 rows (r_t, h)", path);
        goto done;
    }
    {
        char what[600];
        snprintf(what, sizeof what, "parameter burr_table = '%s'", path);
        if (check_profile(r, h, n, what, msg, len)) goto done;
    }
    *r_out = r;
    *h_out = h;
    *n_out = n;
    r = h = NULL;
    status = 0;
done:
    fclose(f);
    free(line);
    free(r);
    free(h);
    return status;
}

/* ------------------------------------------------------------------ setup (model.setup) */

int process_setup(ModelSetup *m, const double p[N_PARAMS], const char *burr_table,
                  const char *edge, const char *burr_profile, char *msg, size_t len)
{
    int i, n;
    int has_table = burr_table != NULL && burr_table[0] != '\0';
    int has_profile = burr_profile != NULL && burr_profile[0] != '\0';
    memset(m, 0, sizeof *m);
    if (process_validate(p, msg, len)) return 1;
    if (has_table && has_profile) {
        fmu_say(msg, len, "parameters burr_table and burr_profile are both set: give the burr "
                "profile once");
        return 1;
    }
    memcpy(m->p, p, sizeof m->p);
    m->edge_kind = (int)p[VR_EDGE_KIND];
    if (m->edge_kind == 2 && contour_parse(edge ? edge : "", "edge", &m->contour, msg, len))
        return 1;
    if (has_table || has_profile) {
        int bad = has_table
            ? process_load_table(burr_table, &m->bounds, &m->heights, &m->n_bounds, msg, len)
            : parse_profile(burr_profile, &m->bounds, &m->heights, &m->n_bounds, msg, len);
        if (bad) {
            contour_free(&m->contour);
            return 1;
        }
        m->table = 1;
        return 0;
    }
    n = (int)p[VR_N_SECTIONS];
    m->sec_bounds[0] = p[VR_BURR_START];
    for (i = 0; i < n; i++) {
        m->sec_bounds[i + 1] = p[VR_SECTION_END_1 + i];
        m->sec_heights[i] = p[VR_BURR_HEIGHT_1 + i];
    }
    m->n_bounds = (size_t)n + 1;
    m->bounds = m->sec_bounds;
    m->heights = m->sec_heights;
    m->table = 0;
    return 0;
}

void model_release(ModelSetup *m)
{
    if (m->table) {
        free(m->bounds);
        free(m->heights);
    }
    contour_free(&m->contour);
    memset(m, 0, sizeof *m);
}

int model_copy(ModelSetup *dst, const ModelSetup *src)
{
    *dst = *src;
    if (contour_copy(&dst->contour, &src->contour)) {
        memset(dst, 0, sizeof *dst);
        return -1;
    }
    if (src->table) {
        size_t bytes = src->n_bounds * sizeof(double);
        dst->bounds = (double *)malloc(bytes);
        dst->heights = (double *)malloc(bytes);
        if (dst->bounds == NULL || dst->heights == NULL) {
            free(dst->bounds);
            free(dst->heights);
            contour_free(&dst->contour);
            memset(dst, 0, sizeof *dst);
            return -1;
        }
        memcpy(dst->bounds, src->bounds, bytes);
        memcpy(dst->heights, src->heights, bytes);
    } else {
        dst->bounds = dst->sec_bounds;
        dst->heights = dst->sec_heights;
    }
    return 0;
}

/* ------------------------------------------------------------------ edge geometry (edge.py) */

/* the correctly rounded hypot of Python's math.hypot (fmus/native/pyhypot.h) */
double process_hypot(double x, double y) { return py_hypot(x, y); }

/* edge.curved + edge.jacobian: (r_n, r_t) and dr = J(x) v (eq. 8) */
void process_curved_state(const ModelSetup *m, const double u[N_INPUTS],
                          double *r_n, double *r_t, double *dr_n, double *dr_t)
{
    const double *p = m->p;
    double J00, J01, J10, J11;
    if (m->edge_kind == 0) {                   /* straight edge x1 = L */
        *r_n = u[IN_X1] - p[VR_L];
        *r_t = u[IN_X2];
        J00 = 1.0; J01 = 0.0; J10 = 0.0; J11 = 1.0;
    } else if (m->edge_kind == 2) {             /* contour: grad r_n = n, grad r_t = g t */
        double o[7], g;
        contour_locate(&m->contour, u[IN_X1], u[IN_X2], o);
        *r_n = o[0];
        *r_t = o[1];
        g = 1.0 / (1.0 - o[6] * o[0]);
        J00 = o[2]; J01 = o[3]; J10 = g * o[4]; J11 = g * o[5];
    } else {                                    /* arc: workpiece = disc (c1, c2), R */
        double d1 = u[IN_X1] - p[VR_C1], d2 = u[IN_X2] - p[VR_C2], R = p[VR_R];
        double rho = process_hypot(d1, d2), rho2, rho_j;
        *r_n = R - rho;
        *r_t = R * atan2(d2, -d1);
        rho2 = d1 * d1 + d2 * d2;               /* edge.jacobian: sqrt of the sum, not hypot */
        rho_j = sqrt(rho2);
        J00 = -d1 / rho_j;
        J01 = -d2 / rho_j;
        J10 = R * d2 / rho2;
        J11 = -R * d1 / rho2;
    }
    *dr_n = J00 * u[IN_V1] + J01 * u[IN_V2];
    *dr_t = J10 * u[IN_V1] + J11 * u[IN_V2];
}

/* edge.frame: unit normal n (into the workpiece) and tangent t (along +r_t) */
static void frame(const ModelSetup *m, const double u[N_INPUTS], double n[2], double t[2])
{
    if (m->edge_kind == 0) {
        n[0] = 1.0; n[1] = 0.0;
        t[0] = 0.0; t[1] = 1.0;
    } else if (m->edge_kind == 2) {
        double o[7];
        contour_locate(&m->contour, u[IN_X1], u[IN_X2], o);
        n[0] = o[2]; n[1] = o[3];
        t[0] = o[4]; t[1] = o[5];
    } else {
        double d1 = u[IN_X1] - m->p[VR_C1], d2 = u[IN_X2] - m->p[VR_C2];
        double rho = process_hypot(d1, d2);
        n[0] = -d1 / rho; n[1] = -d2 / rho;
        t[0] = d2 / rho;  t[1] = -d1 / rho;
    }
}

/* ------------------------------------------------------------------ burr, forces, MRR (model.py) */

double process_burr_height(const ModelSetup *m, double r_t)
{
    const double *b = m->bounds, *hgt = m->heights;
    size_t nb = m->n_bounds, lo, hi;
    if (isnan(r_t)) return NAN;                 /* Python fails on it; the step then discards */
    if (r_t < b[0] || r_t >= b[nb - 1]) return 0.0;
    /* largest i with b[i] <= r_t (numpy searchsorted(side='right') - 1): 0 <= i <= nb - 2 */
    lo = 0;
    hi = nb - 1;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (b[mid] <= r_t) lo = mid; else hi = mid;
    }
    if (!m->table) return hgt[lo];              /* sections: piecewise constant */
    if (b[lo] == r_t) return hgt[lo];           /* np.interp: exact at a breakpoint */
    {
        double slope = (hgt[lo + 1] - hgt[lo]) / (b[lo + 1] - b[lo]);
        return slope * (r_t - b[lo]) + hgt[lo];
    }
}

static double burr_area(const ModelSetup *m, double r_t)
{
    return process_burr_height(m, r_t) * m->p[VR_BURR_THICKNESS];
}

static double b1_of(const ModelSetup *m, double r_t)
{
    return m->p[VR_K_B] * burr_area(m, r_t);
}

static double chamfer_area(double d)
{
    return d > 0.0 ? 0.5 * d * d : 0.0;
}

/* lambda = max(0, k_e r_n + c_e dr_n) in contact (Python's max(0.0, x): x only if x > 0) */
static double normal_force(const double *p, double r_n, double dr_n)
{
    double x;
    if (r_n <= 0.0) return 0.0;
    x = p[VR_K_E] * r_n + p[VR_C_E] * dr_n;
    return x > 0.0 ? x : 0.0;
}

/* eq. 2: f_t = b1 |dr_t| + b2 |dr_n| + b3 in contact */
static double cutting_force(const double *p, double b1, double r_n, double dr_n, double dr_t)
{
    if (r_n <= 0.0) return 0.0;
    return b1 * fabs(dr_t) + p[VR_B2] * fabs(dr_n) + p[VR_B3];
}

/* min(1.0, max(-1.0, v / v_reg)) with Python's min/max */
static double sgn_reg(double v, double v_reg)
{
    double q = v / v_reg, a;
    a = (q > -1.0) ? q : -1.0;
    return (a < 1.0) ? a : 1.0;
}

/* eq. 1: MRR = (A_c + A_b) |dr_t| in contact */
double process_mrr(const ModelSetup *m, double r_n, double r_t, double dr_t)
{
    if (r_n <= 0.0) return 0.0;
    return (chamfer_area(r_n) + burr_area(m, r_t)) * fabs(dr_t);
}

/* ------------------------------------------------------------------ force Jacobians */

/* model._sgn: d|v|/dv, 0 at v = 0 */
static double sgn0(double v)
{
    return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

/* model.burr_slope: dh/dr_t of the table's segment b[i] <= r_t < b[i+1]; 0 on sections */
static double burr_slope(const ModelSetup *m, double r_t)
{
    const double *b = m->bounds, *hgt = m->heights;
    size_t nb = m->n_bounds, lo = 0, hi;
    if (!m->table || !(r_t >= b[0]) || r_t >= b[nb - 1]) return 0.0;
    hi = nb - 1;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (b[mid] <= r_t) lo = mid; else hi = mid;
    }
    return (hgt[lo + 1] - hgt[lo]) / (b[lo + 1] - b[lo]);
}

/* model.force_jacobians: dF_tip/dx_tip (J[0..3]) and dF_tip/dv_tip (J[4..7]), row-major,
 * in contact (the caller gives zeros out of contact); the operation order of model.py */
static void force_jacobians(const ModelSetup *m, const double u[N_INPUTS], double J[8])
{
    const double *p = m->p;
    const double v1 = u[IN_V1], v2 = u[IN_V2];
    double r_n, r_t, dr_n, dr_t, n[2], t[2];
    double Hn00, Hn01, Hn11, Ht00, Ht01, Ht11, dn00, dn01, dn10, dn11, dt00, dt01, dt10, dt11;
    double E00, E01, E10, E11, Hnv1, Hnv2, Htv1, Htv2, b1, lam_raw, lam;
    double lx1, lx2, lv1, lv2, f_t, s, ds, st, sn, db1, fx1, fx2, fv1, fv2, fs;
    double sx1, sx2, sv1, sv2;
    process_curved_state(m, u, &r_n, &r_t, &dr_n, &dr_t);
    frame(m, u, n, t);
    if (m->edge_kind == 0) {
        E00 = 1.0; E01 = 0.0; E10 = 0.0; E11 = 1.0;
        Hn00 = Hn01 = Hn11 = Ht00 = Ht01 = Ht11 = 0.0;
        dn00 = dn01 = dn10 = dn11 = dt00 = dt01 = dt10 = dt11 = 0.0;
    } else if (m->edge_kind == 2) {
        /* model.force_jacobians: H_n = -k g t t^T, dt/dx = k g n t^T, H_t = k g^2 (t n^T + n t^T) */
        double o[7], g, k, a, b;
        contour_locate(&m->contour, u[IN_X1], u[IN_X2], o);
        k = o[6];
        g = 1.0 / (1.0 - k * r_n);
        E00 = n[0]; E01 = n[1]; E10 = g * t[0]; E11 = g * t[1];
        a = k * g;
        b = k * g * g;
        Hn00 = -a * t[0] * t[0];
        Hn01 = -a * t[0] * t[1];
        Hn11 = -a * t[1] * t[1];
        Ht00 = b * 2.0 * t[0] * n[0];
        Ht01 = b * (t[0] * n[1] + n[0] * t[1]);
        Ht11 = b * 2.0 * t[1] * n[1];
        dn00 = Hn00; dn01 = Hn01; dn10 = Hn01; dn11 = Hn11;
        dt00 = a * n[0] * t[0];
        dt01 = a * n[0] * t[1];
        dt10 = a * n[1] * t[0];
        dt11 = a * n[1] * t[1];
    } else {
        double d1 = u[IN_X1] - p[VR_C1], d2 = u[IN_X2] - p[VR_C2], R = p[VR_R];
        double rho2 = d1 * d1 + d2 * d2, rho_j = sqrt(rho2);
        double rho = process_hypot(d1, d2), k;
        E00 = -d1 / rho_j;
        E01 = -d2 / rho_j;
        E10 = R * d2 / rho2;
        E11 = -R * d1 / rho2;
        Hn00 = -t[0] * t[0] / rho;
        Hn01 = -t[0] * t[1] / rho;
        Hn11 = -t[1] * t[1] / rho;
        k = R / (rho * rho);
        Ht00 = k * 2.0 * t[0] * n[0];
        Ht01 = k * (t[0] * n[1] + n[0] * t[1]);
        Ht11 = k * 2.0 * t[1] * n[1];
        dn00 = Hn00; dn01 = Hn01; dn10 = Hn01; dn11 = Hn11;
        dt00 = n[0] * t[0] / rho;
        dt01 = n[0] * t[1] / rho;
        dt10 = n[1] * t[0] / rho;
        dt11 = n[1] * t[1] / rho;
    }
    Hnv1 = Hn00 * v1 + Hn01 * v2;
    Hnv2 = Hn01 * v1 + Hn11 * v2;
    Htv1 = Ht00 * v1 + Ht01 * v2;
    Htv2 = Ht01 * v1 + Ht11 * v2;
    b1 = p[VR_K_B] * (process_burr_height(m, r_t) * p[VR_BURR_THICKNESS]);
    lam_raw = p[VR_K_E] * r_n + p[VR_C_E] * dr_n;
    lam = lam_raw > 0.0 ? lam_raw : 0.0;
    if (lam_raw > 0.0) {
        lx1 = p[VR_K_E] * E00 + p[VR_C_E] * Hnv1;
        lx2 = p[VR_K_E] * E01 + p[VR_C_E] * Hnv2;
        lv1 = p[VR_C_E] * E00;
        lv2 = p[VR_C_E] * E01;
    } else {
        lx1 = lx2 = lv1 = lv2 = 0.0;
    }
    f_t = b1 * fabs(dr_t) + p[VR_B2] * fabs(dr_n) + p[VR_B3];
    s = sgn_reg(dr_t, p[VR_V_REG]);
    ds = fabs(dr_t) < p[VR_V_REG] ? 1.0 / p[VR_V_REG] : 0.0;
    st = sgn0(dr_t);
    sn = sgn0(dr_n);
    db1 = p[VR_K_B] * burr_slope(m, r_t) * p[VR_BURR_THICKNESS] * fabs(dr_t);
    fx1 = db1 * E10 + b1 * st * Htv1 + p[VR_B2] * sn * Hnv1;
    fx2 = db1 * E11 + b1 * st * Htv2 + p[VR_B2] * sn * Hnv2;
    fv1 = b1 * st * E10 + p[VR_B2] * sn * E00;
    fv2 = b1 * st * E11 + p[VR_B2] * sn * E01;
    fs = f_t * s;
    sx1 = s * fx1 + f_t * ds * Htv1;
    sx2 = s * fx2 + f_t * ds * Htv2;
    sv1 = s * fv1 + f_t * ds * E10;
    sv2 = s * fv2 + f_t * ds * E11;
    J[0] = -n[0] * lx1 - lam * dn00 - t[0] * sx1 - fs * dt00;
    J[1] = -n[0] * lx2 - lam * dn01 - t[0] * sx2 - fs * dt01;
    J[2] = -n[1] * lx1 - lam * dn10 - t[1] * sx1 - fs * dt10;
    J[3] = -n[1] * lx2 - lam * dn11 - t[1] * sx2 - fs * dt11;
    J[4] = -n[0] * lv1 - t[0] * sv1;
    J[5] = -n[0] * lv2 - t[0] * sv2;
    J[6] = -n[1] * lv1 - t[1] * sv1;
    J[7] = -n[1] * lv2 - t[1] * sv2;
}

/* ------------------------------------------------------------------ FMU form */

void process_outputs(const ModelSetup *m, double removed_volume, const double u[N_INPUTS],
                     double y[N_OUTPUTS])
{
    const double *p = m->p;
    double r_n, r_t, dr_n, dr_t, b1, lam, f_t, n[2], t[2], s;
    int contact;
    process_curved_state(m, u, &r_n, &r_t, &dr_n, &dr_t);
    contact = r_n > 0.0;
    b1 = b1_of(m, r_t);
    lam = normal_force(p, r_n, dr_n);
    f_t = cutting_force(p, b1, r_n, dr_n, dr_t);
    frame(m, u, n, t);
    s = sgn_reg(dr_t, p[VR_V_REG]);
    /* F_tip = -lambda n - f_t sgn_reg(dr_t) t, as numpy evaluates (-lam) * n - (f_t * s) * t */
    y[OUT_F_TIP_1] = (-lam) * n[0] - (f_t * s) * t[0];
    y[OUT_F_TIP_2] = (-lam) * n[1] - (f_t * s) * t[1];
    y[OUT_LAMBDA] = lam;
    y[OUT_F_T] = f_t;
    y[OUT_R_N] = r_n;
    y[OUT_R_T] = r_t;
    y[OUT_DR_N] = dr_n;
    y[OUT_DR_T] = dr_t;
    y[OUT_BURR_HEIGHT] = process_burr_height(m, r_t);
    y[OUT_CHAMFER_DEPTH] = contact ? r_n : 0.0;
    y[OUT_MRR] = process_mrr(m, r_n, r_t, dr_t);
    y[OUT_REMOVED_VOLUME] = removed_volume;
    y[OUT_B1] = b1;
    y[OUT_IN_CONTACT] = contact ? 1.0 : 0.0;
    if (contact)
        force_jacobians(m, u, y + OUT_DF_DX);
    else
        for (int i = 0; i < 8; i++) y[OUT_DF_DX + i] = 0.0;
    /* the time of the tool state these outputs are computed from, passed on */
    y[OUT_T_S] = u[IN_T_X];
}

int process_step(const ModelSetup *m, double *removed_volume, const double u[N_INPUTS],
                 double h, double y[N_OUTPUTS], char *msg, size_t len)
{
    double r_n, r_t, dr_n, dr_t;
    if (!(h >= 0.0)) {
        char v[40];
        fmu_repr(h, v, sizeof v);
        fmu_say(msg, len, "ValueError: step size h = %s s must be >= 0", v);
        return -1;
    }
    process_curved_state(m, u, &r_n, &r_t, &dr_n, &dr_t);
    *removed_volume = *removed_volume + h * process_mrr(m, r_n, r_t, dr_t);
    process_outputs(m, *removed_volume, u, y);
    return 0;
}

/* ------------------------------------------------------------------ the role (fmus/native/role.h) */

const char *const MODEL_STRING_NAMES[N_STRINGS] = {"burr_table", "edge", "burr_profile"};

/* the inputs' start values, those of the modelDescription: the cell's start pose
 * (fmus/startpose.py INPUTS["Process"]) */
const double MODEL_INPUT_START[N_INPUTS] = {
    0.8499999999999999, -0.08000000000000002, 0.0, 0.0, 0.0};

const char *const MODEL_INPUT_NAMES[N_INPUTS] = {
    "x_tip[1]", "x_tip[2]", "v_tip[1]", "v_tip[2]", "t_x"};

const char *const MODEL_OUTPUT_NAMES[N_OUTPUTS] = {
    "F_tip", "F_tip", "lambda", "f_t", "r_n", "r_t", "dr_n", "dr_t", "burr_height",
    "chamfer_depth", "MRR", "removed_volume", "b1", "in_contact",
    "dF_dx", "dF_dx", "dF_dx", "dF_dx", "dF_dv", "dF_dv", "dF_dv", "dF_dv", "t_s"};

int model_setup(ModelSetup *m, const double p[N_PARAMS], const char *const s[], char *msg,
                size_t len)
{
    return process_setup(m, p, s[STR_BURR_TABLE], s[STR_EDGE], s[STR_BURR_PROFILE], msg, len);
}

void model_configure(const ModelSetup *m, double t, const double u[N_INPUTS], ModelState *x,
                     double y[N_OUTPUTS])
{
    (void)t;
    x->removed_volume = 0.0;                 /* model.initial_state */
    process_outputs(m, x->removed_volume, u, y);
}

int model_evaluate(const ModelSetup *m, double t, const double u[N_INPUTS], ModelState *x,
                   double y[N_OUTPUTS], char *msg, size_t len)
{
    (void)t; (void)msg; (void)len;
    process_outputs(m, x->removed_volume, u, y);
    return 0;
}

int model_step(const ModelSetup *m, double t, double h, const double u[N_INPUTS],
               ModelState *x, double y[N_OUTPUTS], char *msg, size_t len)
{
    (void)t;
    return process_step(m, &x->removed_volume, u, h, y, msg, len);
}
