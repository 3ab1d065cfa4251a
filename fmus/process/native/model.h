/* ProcessNative: the process model (Lin & Fu eq. 1-3, 8) as plain C functions.
 *
 * The same equations, in the same floating-point operation order, as the Python model
 * fmus/process/model.py and fmus/process/edge.py (see readme.md for the mapping). Nothing
 * here knows about FMI; the shared layer fmus/native/fmi2.c moves values in and out
 * through the functions of fmus/native/role.h.
 */
#ifndef PROCESS_NATIVE_MODEL_H
#define PROCESS_NATIVE_MODEL_H

#include <stddef.h>

#include "contour.h"
#include "role.h"

/* A validated parameter set with what the step functions need (model.py's ProcessSetup). */
struct ModelSetup {
    double p[N_PARAMS];     /* parameter values, indexed by value reference */
    int edge_kind;          /* 0 straight edge x1 = L, 1 circular arc, 2 contour */
    Contour contour;        /* edge_kind = 2: the parsed table (owned) */
    int table;              /* 1: burr profile from the CSV table (linear), 0: sections */
    size_t n_bounds;        /* sections: n_sections + 1 bounds; table: number of rows */
    double *bounds;         /* burr_start, section_end_1..n  -- or the table's r_t */
    double *heights;        /* section heights (n_bounds - 1) -- or the table's h (n_bounds) */
    double sec_bounds[N_SECTIONS_MAX + 1];
    double sec_heights[N_SECTIONS_MAX];
};

/* The state: the removed volume (model.initial_state: 0). */
struct ModelState {
    double removed_volume;
};

/* Validate p (the checks of params.validate, in its order). 0: valid; else writes a message
 * naming the first invalid parameter into msg. */
int process_validate(const double p[N_PARAMS], char *msg, size_t len);

/* Validate, build the burr profile (sections, or the CSV table burr_table if non-empty).
 * 0: ready; else a message naming the parameter. Free with model_release. */
int process_setup(ModelSetup *m, const double p[N_PARAMS], const char *burr_table,
                  const char *edge, const char *burr_profile, char *msg, size_t len);

/* Read a burr profile CSV (model.load_burr_table). 0: ok (*r, *h malloc'ed, *n rows). */
int process_load_table(const char *path, double **r, double **h, size_t *n,
                       char *msg, size_t len);

/* Pieces (model.py / edge.py functions of the same names) */
void process_curved_state(const ModelSetup *m, const double u[N_INPUTS],
                          double *r_n, double *r_t, double *dr_n, double *dr_t);
double process_burr_height(const ModelSetup *m, double r_t);
double process_mrr(const ModelSetup *m, double r_n, double r_t, double dr_t);
double process_hypot(double x, double y);

/* All outputs (OUT_* order) for the state (removed volume) and the inputs. */
void process_outputs(const ModelSetup *m, double removed_volume, const double u[N_INPUTS],
                     double y[N_OUTPUTS]);

/* Advance the removed volume from t to t + h with the inputs held (explicit: MRR(u) h),
 * then the outputs at the new state. 0: ok; -1: h < 0 (message in msg). */
int process_step(const ModelSetup *m, double *removed_volume, const double u[N_INPUTS],
                 double h, double y[N_OUTPUTS], char *msg, size_t len);

#endif
