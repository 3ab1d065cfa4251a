/* The master's stepping loop, compiled: the transfer plans of plan.py carried out on the FMUs'
 * own FMI 2.0 functions (fmi2GetReal, fmi2SetReal, fmi2DoStep, as fmpy loaded them), chunk by
 * chunk. compiled.py lays the plans out in these structures and calls dl_run; Master.advance
 * and Master._transfer are the readable form of the same steps, call for call.
 *
 * A micro step m at t = t0 + m * h_micro (never accumulated): the actions of its phase
 * m mod N (reads and sets; a read is skipped when its source neither stepped nor had an input
 * set since it last ran, a set when none of its sources was read anew), the recorded row at
 * t, then fmi2DoStep of every due component. A chunk ends at its last micro step, when the
 * row buffer is full, when its wall-time budget is spent (checked at macro steps), when an
 * interruption is pending (*stop, set by the master's signal handlers), when a macro step
 * overran the step timeout, or at the first failure: a status above fmi2Warning or a
 * non-finite output, said in the outcome for the master to report.
 *
 * The step timeout, as the Python loop keeps it: the timer (ITIMER_REAL, whose SIGALRM the
 * master's handler turns into a stop inside a Python FMU) armed for the timeout at the start
 * of each macro step; here at most once per REARM seconds (a system call per macro step
 * would cost more than a native cell's step), so that it runs out at most REARM early.
 * Python code cannot run inside native FMUs: there the loop itself stops at the end of a
 * macro step that took longer than the timeout. */

#define _POSIX_C_SOURCE 200809L   /* clock_gettime, setitimer */

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
#define EXPORT __declspec(dllexport)
#else
#include <sys/time.h>
#include <time.h>
#define EXPORT __attribute__((visibility("default")))
#endif

#include "loop.h"

/* the fingerprint of the sources the build compiled (compiled.py source_hash) */
#ifndef DL_SOURCE
#define DL_SOURCE ""
#endif

/* seconds between two re-armings of the step timeout's timer */
#define REARM 1e-3

/* seconds of a monotonic clock (the timeout's and the budget's) */
EXPORT double dl_now(void)
{
#ifdef _WIN32
    LARGE_INTEGER f, c;
    QueryPerformanceFrequency(&f);
    QueryPerformanceCounter(&c);
    return (double)c.QuadPart / (double)f.QuadPart;
#else
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
#endif
}

EXPORT int64_t dl_layout(void) { return DL_LAYOUT; }

EXPORT const char *dl_source(void) { return DL_SOURCE; }

/* the structures' sizes, in the order compiled.py lists them */
EXPORT int64_t dl_size(int32_t which)
{
    switch (which) {
    case 0: return (int64_t)sizeof(dl_program_t);
    case 1: return (int64_t)sizeof(dl_read_t);
    case 2: return (int64_t)sizeof(dl_set_t);
    case 3: return (int64_t)sizeof(dl_step_t);
    case 4: return (int64_t)sizeof(dl_phase_t);
    case 5: return (int64_t)sizeof(dl_run_t);
    case 6: return (int64_t)sizeof(dl_outcome_t);
    default: return -1;
    }
}

/* the step timeout's timer armed for seconds from now */
static void arm(double seconds)
{
#ifdef _WIN32
    (void)seconds;
#else
    struct itimerval it;
    memset(&it, 0, sizeof it);
    it.it_value.tv_sec = (time_t)seconds;
    it.it_value.tv_usec = (suseconds_t)((seconds - (double)it.it_value.tv_sec) * 1e6);
    if (it.it_value.tv_sec == 0 && it.it_value.tv_usec == 0)
        it.it_value.tv_usec = 1;
    setitimer(ITIMER_REAL, &it, NULL);
#endif
}

static int all_finite(const double *v, int64_t n)
{
    for (int64_t i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

static int fail(dl_outcome_t *out, int code, int what, int index, int status)
{
    out->code = code;
    out->what = what;
    out->index = index;
    out->status = status;
    return code;
}

/* the reads and sets of one phase (Master._transfer) */
static int transfer(dl_program_t *p, const dl_phase_t *ph, dl_outcome_t *out)
{
    for (int32_t a = 0; a < ph->n_actions; a++) {
        int32_t x = p->actions[ph->first_action + a];
        if (x >= 0) {
            dl_read_t *r = &p->reads[x];
            int64_t n_src = p->changes[r->src];
            if (r->seen == n_src)
                continue;
            int status = r->fn(r->component, r->vrs, (size_t)r->n, r->buf);
            if (status > FMI2_WARNING)
                return fail(out, DL_STATUS, DL_READ, x, status);
            if (!all_finite(r->buf, r->n))
                return fail(out, DL_NONFINITE, DL_READ, x, status);
            r->seen = n_src;
            for (int32_t k = 0; k < r->n_runs; k++) {
                const dl_run_t *run = &p->runs[r->first_run + k];
                dl_set_t *s = &p->sets[run->set];
                memcpy((double *)s->buf + run->j, r->buf + run->i, (size_t)run->k * sizeof(double));
                s->dirty = 1;
            }
        } else {
            int32_t i = -1 - x;
            dl_set_t *s = &p->sets[i];
            if (!s->dirty)
                continue;
            int status = s->fn(s->component, s->vrs, (size_t)s->n, s->buf);
            if (status > FMI2_WARNING)
                return fail(out, DL_STATUS, DL_SET, i, status);
            s->dirty = 0;
            p->changes[s->dst] += 1;
        }
    }
    return DL_DONE;
}

/* every recorded output read apart, into row[1:] (Master.sample) */
static int sample(dl_program_t *p, double *row, dl_outcome_t *out)
{
    double *v = row + 1;
    for (int64_t c = 0; c < p->n_samples; c++) {
        dl_read_t *r = &p->samples[c];
        int status = r->fn(r->component, r->vrs, (size_t)r->n, v);
        if (status > FMI2_WARNING)
            return fail(out, DL_STATUS, DL_SAMPLE, (int)c, status);
        if (!all_finite(v, r->n))
            return fail(out, DL_NONFINITE, DL_SAMPLE, (int)c, status);
        v += r->n;
    }
    return DL_DONE;
}

/* Step from micro step m while m < m_end (Master.run, Master.advance), a row [t, columns...]
 * into rows (row_cap rows of 1 + n_columns doubles) at every micro step that is a multiple of
 * every when record is set. budget: wall seconds after which the chunk ends at a macro step
 * (<= 0: none). The outcome says where it ended and why (the return value is its code). */
EXPORT int dl_run(dl_program_t *p, int64_t m, int64_t m_end, int64_t every, int32_t record,
                  double *rows, int64_t row_cap, double budget, dl_outcome_t *out)
{
    const int64_t N = p->n_phases;
    const int64_t width = 1 + p->n_columns;
    const int timed = p->timeout > 0;
    const double start = dl_now();
    const int64_t first = m;
    double macro_started = start, armed = -1e300;
    unsigned macros = 0;
    int64_t written = 0;
    int code = DL_DONE;
    out->code = DL_DONE;
    out->what = out->index = out->status = 0;
    while (m < m_end) {
        if (*p->stop) {
            code = fail(out, DL_STOPPED, 0, 0, 0);
            break;
        }
        const int64_t phase = m % N;
        const int rec = record && m % every == 0;
        if (rec && written == row_cap) {
            code = fail(out, DL_YIELD, 0, 0, 0);
            break;
        }
        /* the clock at each macro step when timed, else at every 8th (the budget's) */
        if (phase == 0 && (timed || (macros++ & 7) == 0)) {
            double now = dl_now();
            if (timed && m != first && now - macro_started > p->timeout) {
                code = fail(out, DL_TIMEOUT, 0, 0, 0);     /* the macro step before m */
                break;
            }
            if (budget > 0 && m != first && now - start >= budget) {
                code = fail(out, DL_YIELD, 0, 0, 0);
                break;
            }
            macro_started = now;
            if (timed && p->alarm && now - armed >= REARM) {
                arm(p->timeout);
                armed = now;
            }
        }
        const double t = p->t0 + (double)m * p->h_micro;
        const dl_phase_t *ph = &p->phases[2 * phase + (rec ? 1 : 0)];
        code = transfer(p, ph, out);
        if (code != DL_DONE)
            break;
        if (rec) {
            double *row = rows + written * width;
            row[0] = t;
            if (ph->n_rows < 0) {
                code = sample(p, row, out);
                if (code != DL_DONE)
                    break;
            } else {
                double *v = row + 1;
                for (int32_t k = 0; k < ph->n_rows; k++) {
                    const dl_read_t *r = &p->reads[p->rows[ph->first_row + k]];
                    int32_t len = p->row_len[ph->first_row + k];
                    memcpy(v, r->buf, (size_t)len * sizeof(double));
                    v += len;
                }
            }
            written++;
        }
        for (int32_t k = 0; k < ph->n_steps; k++) {
            const dl_step_t *s = &p->steps[ph->first_step + k];
            p->changes[s->inst] += 1;
            int status = s->fn(s->component, t, s->h, 1);
            if (status > FMI2_WARNING) {
                code = fail(out, DL_STATUS, DL_STEP, ph->first_step + k, status);
                break;
            }
        }
        if (code != DL_DONE)
            break;
        m++;
    }
    if (code == DL_DONE && timed && m % N == 0 && m != first
            && dl_now() - macro_started > p->timeout)
        code = fail(out, DL_TIMEOUT, 0, 0, 0);
    out->m = m;
    out->rows = written;
    out->code = code;
    return code;
}

/* At micro step m, without stepping: the transfer of its phase (no recording), then every
 * recorded output read apart into row (Master.sync, then Master.sample): the last row. */
EXPORT int dl_finish(dl_program_t *p, int64_t m, double *row, dl_outcome_t *out)
{
    out->m = m;
    out->rows = 0;
    out->what = out->index = out->status = 0;
    const double t = p->t0 + (double)m * p->h_micro;
    int code = transfer(p, &p->phases[2 * (m % p->n_phases)], out);
    if (code == DL_DONE) {
        row[0] = t;
        code = sample(p, row, out);
        if (code == DL_DONE)
            out->rows = 1;
    }
    out->code = code;
    return code;
}
