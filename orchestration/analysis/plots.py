"""The PNGs of a deburring run, drawn from the structured result array (``time`` plus
``Component.variable`` columns, as fmpy's utilities use): :func:`plot`, the paper's Fig. 3
panels (a)-(f) with the tracking error, the joint motion, the tip deflection and
vibration and the feed against the feed the burr size calls for; :func:`plot_compare`,
the variants of a scenario side by side. The time before the figures' window (t <
t_from) is shaded grey in every panel.

Both are drawn on matplotlib's Agg canvas without pyplot (no global figure state, no GUI
backend) with a fixed layout; a line longer than :data:`MAX_POINTS` samples is thinned to
the samples that decide its pixels (:func:`envelope`), so a long run costs no more to draw
than a short one. matplotlib is imported by the drawing functions only: it is needed for
the pictures alone, and a run that draws none (a system other than the deburring cell)
does not load it.
"""
from __future__ import annotations

import numpy as np

from .figures import vibration

#: the run's figure: 12 x 15 inches at 90 dpi (1080 x 1350 pixels), 5 rows of 2 panels
FIGSIZE, DPI = (12.0, 15.0), 90
#: the panels' margins and gaps, fractions of the figure: room for the tick labels, the
#: y labels of both columns and the title (fixed: no layout pass at draw time)
LAYOUT = dict(left=0.07, right=0.98, bottom=0.04, top=0.952, wspace=0.2, hspace=0.28)
#: the variants' figure: 10 x 11 inches, 4 rows
COMPARE_FIGSIZE = (10.0, 11.0)
COMPARE_LAYOUT = dict(left=0.085, right=0.98, bottom=0.05, top=0.93, hspace=0.24)
#: lines of up to this many samples are drawn whole: Agg draws them at little cost, and
#: the legends' "best" places are found among all their points
MAX_POINTS = 5000
#: the shading of t < t_from
WINDOW_GREY = "0.9"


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


def _canvas(figsize, layout, rows, cols):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=figsize, dpi=DPI)
    FigureCanvasAgg(fig)
    fig.subplots_adjust(**layout)
    ax = fig.subplots(rows, cols, sharex=True)
    # two runs per pixel column of a panel
    width = figsize[0] * DPI * (layout["right"] - layout["left"]) / cols
    return fig, np.ravel(ax), 2 * int(width / 2)


def _drawer(t, buckets):
    def line(a, y, *fmt, **kw):
        a.plot(*(envelope(t, y, buckets) if len(t) > MAX_POINTS else (t, y)), *fmt, **kw)
    return line


def _window(ax, t, t_from, label_on=None):
    """Shade t < t_from, the time the figures leave out, in every panel."""
    if t_from is None or len(t) == 0 or not t_from > t[0]:
        return
    for a in ax:
        a.axvspan(t[0], t_from, color=WINDOW_GREY, lw=0, zorder=0,
                  label=f"t < {t_from:g} s: not in the figures" if a is label_on else None)


def _finish(fig, ax, title, legend_size=7):
    for a in ax:
        a.grid(True, lw=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(loc="best", fontsize=legend_size)
    fig.suptitle(title)
    return fig


def expected_feed(b1, f_td: float, b3: float):
    """The feed at which the cutting force settles to f_td, (f_td - b3) / b1 (eq. 2 with
    f_t = b1 |dr_t| + b3), m/s; NaN where b1 <= 0."""
    b1 = np.asarray(b1, float)
    return np.where(b1 > 0, (f_td - b3) / np.where(b1 > 0, b1, 1.0), np.nan)


def plot(res, path, lambda_d: float, f_td: float, title: str = "", t_from: float | None = None,
         b3: float | None = None):
    """The run's PNG (:func:`figure`) written to ``path``."""
    figure(res, lambda_d, f_td, title, t_from, b3).savefig(path, dpi=DPI)


def figure(res, lambda_d: float, f_td: float, title: str = "", t_from: float | None = None,
           b3: float | None = None):
    """The run's figure: (a) normal force, (b) tangential position, (c) its tracking error,
    (d) cutting force, (e), (f) joint torques, (g) joint angles from their start, (h) tip
    deflection, (i) feed with (f_td - b3)/b1 (given ``b3``) and the burr size, (j) tip
    vibration; t < ``t_from`` shaded."""
    t = res["time"]
    fig, ax, buckets = _canvas(FIGSIZE, LAYOUT, 5, 2)
    line = _drawer(t, buckets)
    # titles at y = 1 (set_title(..., y=1.0)): placed without measuring the tick labels
    # above each panel, which these panels have none of
    a = ax[0]
    line(a, res["Process.lambda"], label="lambda")
    a.axhline(lambda_d, color="k", ls="--", lw=0.8, label="lambda_d")
    a.set_ylabel("N"); a.set_title("(a) normal contact force", y=1.0)
    a = ax[1]
    line(a, res["Process.r_t"], label="r_t")
    line(a, res["Trajectory.r_td"], "--", label="r_td")
    a.set_ylabel("m"); a.set_title("(b) tangential position along the edge", y=1.0)
    a = ax[2]
    line(a, 1e6 * (res["Process.r_t"] - res["Trajectory.r_td"]), lw=0.8, label="r_t - r_td")
    a.axhline(0.0, color="k", lw=0.5)
    a.set_ylabel("µm"); a.set_title("(c) tangential tracking error", y=1.0)
    a = ax[3]
    line(a, res["Process.f_t"], label="f_t")
    a.axhline(f_td, color="k", ls="--", lw=0.8, label="f_td")
    a.set_ylabel("N"); a.set_title("(d) tangential cutting force", y=1.0)
    line(ax[4], res["Controller.tau[1]"])
    ax[4].set_ylabel("N m"); ax[4].set_title("(e) input torque 1", y=1.0)
    line(ax[5], res["Controller.tau[2]"])
    ax[5].set_ylabel("N m"); ax[5].set_title("(f) input torque 2", y=1.0)
    a = ax[6]
    for i in (1, 2):
        q = res[f"Plant.q_r[{i}]"]
        line(a, 1e3 * (q - q[0]), label=f"q_r[{i}] (from {q[0]:.4g} rad)")
    a.set_ylabel("mrad"); a.set_title("(g) joint angles from their start", y=1.0)
    a = ax[7]
    for i, axis in ((1, "x1"), (2, "x2")):
        line(a, 1e3 * res[f"Plant.tip_deflection[{i}]"], lw=0.8, label=f"along {axis}")
    a.set_ylabel("mm"); a.set_title("(h) tip deflection (world frame)", y=1.0)
    a = ax[8]
    line(a, 1e3 * res["Process.dr_t"], label="feed dr_t")
    b1 = res["Process.b1"]
    if b3 is not None:
        line(a, 1e3 * expected_feed(b1, f_td, b3), "k--", lw=0.8, label="(f_td - b3) / b1")
        _label_sections(a, t, b1, 1e3 * expected_feed(b1, f_td, b3))
    a.set_ylabel("mm/s"); a.set_title("(i) feed rate and burr size b1", y=1.0)
    a = ax[9]
    line(a, 1e3 * vibration(res), lw=0.8, label="|deflection - 0.25 s mean|")
    a.set_ylabel("mm"); a.set_title("(j) tip vibration", y=1.0)
    _window(ax, t, t_from, label_on=ax[0])
    ax[8].set_xlabel("t (s)"); ax[9].set_xlabel("t (s)")
    return _finish(fig, ax, title)


def _label_sections(a, t, b1, expected):
    """The burr size of each section written above its expected feed."""
    edges = np.concatenate([[0], np.nonzero(np.diff(b1) != 0.0)[0] + 1, [len(t)]])
    for i, j in zip(edges[:-1], edges[1:]):
        if j - i < 2 or not b1[i] > 0:
            continue
        a.annotate(f"b1 = {b1[i]:g} N s/m", (0.5 * (t[i] + t[j - 1]), expected[i]),
                   xytext=(0, 4), textcoords="offset points", ha="center", va="bottom",
                   fontsize=7)


def plot_compare(results: dict, path, lambda_d: float, f_td: float, title: str = "",
                 t_from: float | None = None):
    """The variants' PNG (:func:`compare_figure`) written to ``path``."""
    compare_figure(results, lambda_d, f_td, title, t_from).savefig(path, dpi=DPI)


def compare_figure(results: dict, lambda_d: float, f_td: float, title: str = "",
                   t_from: float | None = None):
    """The variants compared (``results``: label -> result array): normal force, cutting
    force, tip vibration, feed; the references lambda_d and f_td dashed; t < ``t_from``
    shaded."""
    t0 = next(iter(results.values()))["time"]
    fig, ax, buckets = _canvas(COMPARE_FIGSIZE, COMPARE_LAYOUT, 4, 1)
    for label, r in results.items():
        line = _drawer(r["time"], buckets)
        line(ax[0], r["Process.lambda"], lw=0.8, label=label)
        line(ax[1], r["Process.f_t"], lw=0.8, label=label)
        line(ax[2], 1e3 * vibration(r), lw=0.8, label=label)
        line(ax[3], 1e3 * r["Process.dr_t"], lw=0.8, label=label)
    ax[0].axhline(lambda_d, color="k", ls="--", lw=0.8, label="lambda_d")
    ax[1].axhline(f_td, color="k", ls="--", lw=0.8, label="f_td")
    titles = ["(a) normal contact force lambda", "(b) tangential cutting force f_t",
              "(c) tip vibration |deflection - 0.25 s mean|", "(d) feed rate dr_t"]
    for a, unit, name in zip(ax, ["N", "N", "mm", "mm/s"], titles):
        a.set_ylabel(unit); a.set_title(name, y=1.0)
    _window(ax, t0, t_from, label_on=ax[0])
    ax[-1].set_xlabel("t (s)")
    return _finish(fig, ax, title)
