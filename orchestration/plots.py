"""The PNG of a deburring run: the paper's Fig. 3 panels (a)-(f) plus the link deflections
and the feed rate, drawn from the structured result array (``time`` plus
``Component.variable`` columns, as fmpy's utilities use).

The figure is drawn on matplotlib's Agg canvas without pyplot (no global figure state, no
GUI backend) with a fixed layout; a line longer than :data:`MAX_POINTS` samples is thinned
to the samples that decide its pixels (:func:`envelope`), so a long run costs no more to
draw than a short one.
matplotlib is imported by :func:`plot` only: it is needed for the picture alone, and a run
that draws none (a system other than the deburring cell) does not load it.
"""
from __future__ import annotations

import numpy as np

#: the figure: 12 x 12 inches at 90 dpi (1080 x 1080 pixels), 4 rows of 2 panels
FIGSIZE, DPI = (12.0, 12.0), 90
#: the panels' margins and gaps, fractions of the figure: room for the tick labels, the
#: y labels of both columns, the right axis of the feed panel and the title (the layout
#: matplotlib's tight_layout finds for the paper scenario, fixed)
LAYOUT = dict(left=0.071, right=0.948, bottom=0.049, top=0.943, wspace=0.181, hspace=0.174)
#: lines of up to this many samples are drawn whole: Agg draws them at little cost, and
#: the legends' "best" places are found among all their points
MAX_POINTS = 5000


def envelope(t, y, buckets: int):
    """``(t, y)`` thinned to at most ``4 * buckets`` samples: of each run of consecutive
    samples (``buckets`` runs of equal length), its first and last, its least and its
    greatest, in time order (M4 aggregation: Jugel et al., VLDB 2014). With runs narrower
    than a pixel column the line drawn through them is the full line to within a pixel: in
    each run it spans the same extremes, and between runs it is the full line's own
    segment."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    n = len(t)
    k = -(-n // buckets) if buckets > 0 else n        # samples per run
    if k <= 4:
        return t, y
    m = n // k                                        # whole runs; the rest is one more
    runs = y[: m * k].reshape(m, k)
    base = np.arange(m) * k
    keep = [base, base + k - 1, base + np.argmin(runs, axis=1), base + np.argmax(runs, axis=1)]
    if m * k < n:
        rest = y[m * k:]
        keep.append(m * k + np.array([0, len(rest) - 1, np.argmin(rest), np.argmax(rest)]))
    idx = np.unique(np.concatenate(keep))
    return t[idx], y[idx]


def plot(res, path, lambda_d: float, f_td: float, title: str = "", t_from: float | None = None,
         b3: float | None = None):
    """The paper's Fig. 3 panels (a)-(f) plus link deflections and feed rate, as a PNG."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=FIGSIZE, dpi=DPI)
    FigureCanvasAgg(fig)
    fig.subplots_adjust(**LAYOUT)
    ax = fig.subplots(4, 2, sharex=True).ravel()
    t = res["time"]
    # two runs per pixel column of a panel
    buckets = 2 * int(FIGSIZE[0] * DPI * (LAYOUT["right"] - LAYOUT["left"]) / 2)

    def line(a, column, *fmt, scale=1.0, **kw):
        y = scale * res[column] if scale != 1.0 else res[column]
        a.plot(*(envelope(t, y, buckets) if len(t) > MAX_POINTS else (t, y)), *fmt, **kw)

    # titles at y = 1 (set_title(..., y=1.0)): placed without measuring the tick labels
    # above each panel, which these panels have none of
    line(ax[0], "Process.lambda", label="lambda")
    ax[0].axhline(lambda_d, color="k", ls="--", lw=0.8, label="lambda_d")
    ax[0].set_ylabel("N"); ax[0].set_title("(a) normal contact force", y=1.0)
    line(ax[1], "Process.r_t", label="r_t")
    line(ax[1], "Trajectory.r_td", "--", label="r_td")
    ax[1].set_ylabel("m"); ax[1].set_title("(b) tangential position tracking", y=1.0)
    line(ax[2], "Process.f_t", label="f_t")
    ax[2].axhline(f_td, color="k", ls="--", lw=0.8, label="f_td")
    ax[2].set_ylabel("N"); ax[2].set_title("(c) tangential cutting force", y=1.0)
    line(ax[3], "Controller.tau[1]"); ax[3].set_ylabel("N m"); ax[3].set_title("(d) input torque 1", y=1.0)
    line(ax[4], "Controller.tau[2]"); ax[4].set_ylabel("N m"); ax[4].set_title("(e) input torque 2", y=1.0)
    line(ax[5], "Plant.q_r[1]", label="q_r[1]")
    line(ax[5], "Plant.q_r[2]", label="q_r[2]")
    ax[5].set_ylabel("rad"); ax[5].set_title("(f) joint angles", y=1.0)
    for i in range(1, 5):
        line(ax[6], f"Plant.q_f[{i}]", lw=0.8, label=f"q_f[{i}]")
    ax[6].set_title("link deflections (modal coordinates)", y=1.0)
    line(ax[7], "Process.dr_t", scale=1e3, label="feed dr_t")
    ax[7].set_ylabel("mm/s"); ax[7].set_title("feed rate and burr size", y=1.0)
    a2 = ax[7].twinx()
    line(a2, "Process.b1", "r:", lw=0.8)
    a2.set_ylabel("b1 (N s/m)", color="r")
    for a in ax:
        a.grid(True, lw=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(loc="best", fontsize=7)
    ax[6].set_xlabel("t (s)"); ax[7].set_xlabel("t (s)")
    fig.suptitle(title)
    fig.savefig(path, dpi=DPI)


def plot_compare(results: dict, path, lambda_d: float, f_td: float, title: str = "",
                 t_from: float | None = None):
    """The variants compared: normal force, cutting force, tip deflection, feed."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(10, 11), dpi=DPI)
    FigureCanvasAgg(fig)
    ax = fig.subplots(4, 1, sharex=True)
    for label, r in results.items():
        t = r["time"]
        ax[0].plot(t, r["Process.lambda"], lw=0.8, label=label)
        ax[1].plot(t, r["Process.f_t"], lw=0.8, label=label)
        ax[2].plot(t, 1e3 * np.hypot(r["Plant.tip_deflection[1]"], r["Plant.tip_deflection[2]"]),
                   lw=0.8, label=label)
        ax[3].plot(t, 1e3 * r["Process.dr_t"], lw=0.8, label=label)
    ax[0].axhline(lambda_d, color="k", ls="--", lw=0.8)
    ax[1].axhline(f_td, color="k", ls="--", lw=0.8)
    for a, lab in zip(ax, ["lambda (N)", "f_t (N)", "|tip deflection| (mm)", "feed (mm/s)"]):
        a.set_ylabel(lab); a.grid(True, lw=0.3); a.legend(fontsize=7)
    ax[-1].set_xlabel("t (s)")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
