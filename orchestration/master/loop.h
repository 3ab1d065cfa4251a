/* The compiled stepping loop's structures (loop.c), as compiled.py lays them out: every
 * phase's plan of plan.py, the FMUs' functions and components, the plans' own buffers. */
#ifndef DEBURR_LOOP_H
#define DEBURR_LOOP_H

#include <stddef.h>
#include <stdint.h>

/* the layout version compiled.py checks (with the structures' sizes) before using a library */
#define DL_LAYOUT 1

typedef int (*dl_get_fn)(void *c, const unsigned int *vr, size_t nvr, double *value);
typedef int (*dl_set_fn)(void *c, const unsigned int *vr, size_t nvr, const double *value);
typedef int (*dl_step_fn)(void *c, double t, double h, int no_set_prior);

enum { FMI2_WARNING = 1 };

/* what ended a chunk (dl_outcome.code) */
enum {
    DL_DONE = 0,         /* reached m_end */
    DL_YIELD = 1,        /* the row buffer is full or the budget spent: call again */
    DL_STOPPED = 2,      /* an interruption is pending */
    DL_TIMEOUT = 3,      /* the macro step ending at m overran the step timeout */
    DL_STATUS = 4,       /* an FMI call returned a status above fmi2Warning */
    DL_NONFINITE = 5     /* a read gave a NaN or an infinity */
};

/* which call failed (dl_outcome.what) */
enum { DL_READ = 0, DL_SET = 1, DL_STEP = 2, DL_SAMPLE = 3 };

typedef struct {       /* copy k values of a read's buffer from i to a set's buffer at j */
    int32_t set, i, j, k;
} dl_run_t;

typedef struct {       /* a batched fmi2GetReal of one source (plan.Read) */
    void *component;
    dl_get_fn fn;
    const unsigned int *vrs;
    double *buf;
    int64_t n;
    int64_t seen;      /* the source's change count at the last read; -1: never read */
    int32_t src;       /* the instance it reads */
    int32_t first_run, n_runs, pad;
} dl_read_t;

typedef struct {       /* the batched fmi2SetReal of one destination (plan.Set) */
    void *component;
    dl_set_fn fn;
    const unsigned int *vrs;
    const double *buf;
    int64_t n;
    int32_t dst;
    int32_t dirty;     /* new values in buf, not yet set */
} dl_set_t;

typedef struct {       /* a due component's fmi2DoStep (plan.Step) */
    void *component;
    dl_step_fn fn;
    double h;
    int32_t inst, pad;
} dl_step_t;

typedef struct {       /* one phase's plan (plan.Phase): slices of the tables below */
    int32_t first_action, n_actions, first_step, n_steps;
    int32_t first_row, n_rows;   /* the reads whose first values are the columns; -1: apart */
} dl_phase_t;

typedef struct {
    int64_t n_phases;            /* N: micro steps per macro step */
    int64_t n_instances;
    int64_t n_columns;
    double t0, h_micro;
    double timeout;              /* s of wall time per macro step; 0: none */
    int64_t alarm;               /* the timeout's timer is the master's (ITIMER_REAL) */
    const dl_phase_t *phases;    /* [2 N]: phase p without recording at 2p, with it at 2p+1 */
    const int32_t *actions;      /* a read's index, or -1 - a set's index */
    dl_read_t *reads;
    dl_set_t *sets;
    const dl_run_t *runs;
    const dl_step_t *steps;
    const int32_t *rows;         /* read indexes of the recorded rows (phase slices) */
    const int32_t *row_len;      /* columns of each entry of rows (its component's) */
    dl_read_t *samples;          /* each component's recorded outputs read apart, in order */
    int64_t n_samples;
    int64_t *changes;            /* per instance: how often it stepped or had inputs set */
    volatile const int32_t *stop;  /* nonzero: an interruption is pending */
} dl_program_t;

typedef struct {
    int64_t m;         /* the next micro step (the one not done) */
    int64_t rows;      /* rows written into the buffer */
    int32_t code;      /* DL_DONE ... */
    int32_t what;      /* DL_READ, DL_SET, DL_STEP, DL_SAMPLE */
    int32_t index;     /* of the read, set, step or sample */
    int32_t status;    /* the FMI status returned */
} dl_outcome_t;

#endif
