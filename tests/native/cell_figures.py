"""How the native-cell tests compare two runs of the paper scenario: column by column
relative to each column's largest magnitude, and by the figures `deburr simulate` prints."""
from __future__ import annotations

import numpy as np

from orchestration.analysis import figures as report
from orchestration.scenario import expect
from orchestration.simulate import run

#: the largest |native - Python| of a recorded column over its largest |Python| allowed
#: (measured on the paper cell with its coupling stamps: 2.5e-11 in our master in
#: Gauss-Seidel order, in Plant.dq_f[4]; 4.1e-11 in Jacobi order and 4.4e-11 in libcosim at
#: T, in Controller.f_mt)
RTOL = 1e-9

def columns_rel(got, ref) -> dict[str, float]:
    """max |got - ref| of each column over the column's largest |ref|."""
    out = {}
    for n in ref.dtype.names:
        scale = np.max(np.abs(ref[n]))
        d = np.max(np.abs(got[n] - ref[n]))
        out[n] = float(d / scale) if scale else float(d)
    return out


def figures(sc, res) -> dict:
    """The scenario's summary figures of a run's recorded columns (report.summarize)."""
    return report.summarize(res, sc.parameters["Controller"]["lambda_d"],
                            sc.parameters["Trajectory"]["f_td"], sc.parameters["Trajectory"]["b3"],
                            t_from=sc.summary["t_from"],
                            skip_after_change=sc.summary["skip_after_change"])


def printed(sc, res) -> list[str]:
    """What `deburr simulate` prints of a run's figures: its summary line (without the
    real-time factor, a wall-clock figure), a line per acceptance criterion, and the mean
    feed and force per burr section."""
    fig = figures(sc, res)
    s = {**fig, "status": "ok", "real_time_factor": None}
    lines = [run._console_line("full", s, cell=True)]
    lines += [o.line() for o in expect.check(sc, {"full": s})]
    lines += [f"section b1 = {x['b1']:.4g}: feed {x['mean_feed']:.4g} m/s, "
              f"error {x['feed_error_rel']:.4g}, f_t {x['mean_f_t']:.4g} N" for x in fig["sections"]]
    return lines
