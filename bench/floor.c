/* The floor of any master's stepping loop on a system (bench/loops.py): the FMI calls of the
 * compiled loop's plans (orchestration/master/loop.h) and nothing else. Every read and set of
 * a phase is made (none skipped), the values moved from the reads' buffers to the sets', the
 * recorded rows copied into rows; no status or finiteness check, no change counts, no clock,
 * no interruption. Returns the rows written. */

#include <string.h>

#include "loop.h"

__attribute__((visibility("default")))
int64_t floor_run(const dl_program_t *p, int64_t m, int64_t m_end, int64_t every,
                  int32_t record, double *rows)
{
    const int64_t N = p->n_phases, width = 1 + p->n_columns;
    int64_t written = 0;
    for (; m < m_end; m++) {
        const int64_t phase = m % N;
        const int rec = record && m % every == 0;
        const dl_phase_t *ph = &p->phases[2 * phase + (rec ? 1 : 0)];
        const double t = p->t0 + (double)m * p->h_micro;
        for (int32_t a = 0; a < ph->n_actions; a++) {
            int32_t x = p->actions[ph->first_action + a];
            if (x >= 0) {
                const dl_read_t *r = &p->reads[x];
                r->fn(r->component, r->vrs, (size_t)r->n, r->buf);
                for (int32_t k = 0; k < r->n_runs; k++) {
                    const dl_run_t *run = &p->runs[r->first_run + k];
                    memcpy((double *)p->sets[run->set].buf + run->j, r->buf + run->i,
                           (size_t)run->k * sizeof(double));
                }
            } else {
                const dl_set_t *s = &p->sets[-1 - x];
                s->fn(s->component, s->vrs, (size_t)s->n, s->buf);
            }
        }
        if (rec) {
            double *v = rows + written * width;
            *v++ = t;
            if (ph->n_rows < 0) {
                for (int64_t c = 0; c < p->n_samples; c++) {
                    const dl_read_t *r = &p->samples[c];
                    r->fn(r->component, r->vrs, (size_t)r->n, v);
                    v += r->n;
                }
            } else {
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
            s->fn(s->component, t, s->h, 1);
        }
    }
    return written;
}
