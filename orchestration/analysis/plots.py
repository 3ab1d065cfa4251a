"""The PNGs of a deburring run, drawn from the structured result array (``time`` plus
``Component.variable`` columns, as fmpy's utilities use): :func:`plot`, the paper's Fig. 3
panels (a)-(f) with the tracking error, the joint motion, the tip deflection and
vibration and the feed against the feed the burr size calls for; :func:`plot_xy`, the
edge, the tool path and the normal force in the plane (:func:`xy_data`, what it draws);
:func:`plot_compare`, the variants of a scenario as small multiples, a column each. The
time before the figures' window (t < t_from) is shaded grey in every time panel.

All are drawn on matplotlib's Agg canvas without pyplot (no global figure state, no GUI
backend) with a fixed layout; a line longer than :data:`MAX_POINTS` samples, or than its
panel's pixel columns call for, is thinned to the samples that decide its pixels
(:func:`envelope`), so a long run costs no more to draw than a short one. Their cost is
mostly matplotlib's per Axes and per tick: the variants' panels of a row share one Axes,
the panels whose x tick labels are hidden draw their grid without tick objects
(:func:`_grid_only`), and the PNGs are written at zlib level 1 (:data:`PNG`). matplotlib is imported by the drawing functions only: it is needed for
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
#: the variants' figure: a column of 4 panels per variant, each COMPARE_PANEL inches (w, h),
#: COMPARE_GAP of a panel's width between the columns, with COMPARE_MARGINS inches (left,
#: right, bottom, top: the y labels, the x label, the title, the column titles and the
#: legend above them)
COMPARE_PANEL = (2.3, 2.05)
COMPARE_GAP = 0.1
COMPARE_MARGINS = (0.85, 0.15, 0.5, 1.05)
#: the x-y figure: 7 x 6.6 inches (630 x 594 pixels), the plane at equal aspect
XY_FIGSIZE = (7.0, 6.6)
XY_LAYOUT = dict(left=0.11, right=0.97, bottom=0.09, top=0.9)
#: force arrows in the x-y figure: their number, and the longest as a fraction of the span
#: of the path
XY_ARROWS, XY_ARROW_SPAN = 8, 0.12
#: lines of up to this many samples are drawn whole: Agg draws them at little cost, and
#: the legends' "best" places are found among all their points
MAX_POINTS = 5000
#: the shading of t < t_from
WINDOW_GREY = "0.9"
#: the PNGs' zlib level: 1 encodes in about 60 % of the default's time, for 10 % more bytes
PNG = {"compress_level": 1}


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
    """Draws a line of ``t``: thinned (:func:`envelope`) when it has more samples than
    :data:`MAX_POINTS` or than the ``4 * buckets`` its envelope keeps."""
    thin = len(t) > min(MAX_POINTS, 4 * buckets)

    def line(a, y, *fmt, **kw):
        a.plot(*(envelope(t, y, buckets) if thin else (t, y)), *fmt, **kw)
    return line


def _window(ax, t, t_from, label_on=None):
    """Shade t < t_from, the time the figures leave out, in every panel."""
    if t_from is None or len(t) == 0 or not t_from > t[0]:
        return
    for a in ax:
        a.axvspan(t[0], t_from, color=WINDOW_GREY, lw=0, zorder=0,
                  label=f"t < {t_from:g} s: not in the figures" if a is label_on else None)


def _grid_only(panels, which: str, like):
    """Hide the ``which`` ("x" or "y") axis of ``panels`` (their tick labels hidden anyway,
    by the shared axis of ``like``): no tick objects to make and draw, the most of a
    panel's cost; their grid lines, one collection each at ``like``'s ticks. Freezes the
    limits of ``like`` (shared with the panels) as they are."""
    import matplotlib
    from matplotlib.collections import LineCollection
    axis = like.xaxis if which == "x" else like.yaxis
    lim = like.get_xlim() if which == "x" else like.get_ylim()
    (like.set_xlim if which == "x" else like.set_ylim)(lim)
    lo, hi = min(lim), max(lim)
    locs = [v for v in axis.get_majorticklocs() if lo <= v <= hi]
    for a in panels:
        if which == "x":
            a.xaxis.set_visible(False)
            segs, tr = [((v, 0.0), (v, 1.0)) for v in locs], a.get_xaxis_transform()
        else:
            a.yaxis.set_visible(False)
            segs, tr = [((0.0, v), (1.0, v)) for v in locs], a.get_yaxis_transform()
        a.add_collection(LineCollection(segs, transform=tr, linewidths=0.3, zorder=0.5,
                                        colors=matplotlib.rcParams["grid.color"]),
                         autolim=False)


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
    figure(res, lambda_d, f_td, title, t_from, b3).savefig(path, dpi=DPI, pil_kwargs=PNG)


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
    _finish(fig, ax, title)
    _grid_only(ax[:8], "x", ax[8])
    return fig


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
    compare_figure(results, lambda_d, f_td, title, t_from).savefig(path, dpi=DPI, pil_kwargs=PNG)


#: the variants' rows: title, unit, the plotted signal of a result, the reference's name
COMPARE_ROWS = (
    ("(a) normal force lambda", "N", lambda r: r["Process.lambda"], "lambda_d"),
    ("(b) cutting force f_t", "N", lambda r: r["Process.f_t"], "f_td"),
    ("(c) tip vibration", "mm", lambda r: 1e3 * vibration(r), None),
    ("(d) feed rate dr_t", "mm/s", lambda r: 1e3 * r["Process.dr_t"], None),
)


def compare_offsets(results: dict) -> tuple[float, float, dict]:
    """Where each variant's panels lie on the shared time axis of the variants' figure:
    ``(t_lo, t_hi, {label: offset})``, the panels side by side in the order of
    ``results``, each over [t_lo, t_hi] + its offset, :data:`COMPARE_GAP` of a panel
    apart."""
    times = [r["time"] for r in results.values()]
    t_lo, t_hi = min(float(t[0]) for t in times), max(float(t[-1]) for t in times)
    step = (t_hi - t_lo) * (1.0 + COMPARE_GAP) if t_hi > t_lo else 1.0
    return t_lo, t_hi, {label: j * step for j, label in enumerate(results)}


def compare_figure(results: dict, lambda_d: float, f_td: float, title: str = "",
                   t_from: float | None = None):
    """The variants compared as small multiples (``results``: label -> result array): a
    column of panels per variant, titled with its label, a row per signal (normal force,
    cutting force, tip vibration about its 0.25 s mean, feed); the y axis shared along a
    row, the time scale by all; the references lambda_d and f_td dashed; t < ``t_from``
    shaded; one legend for the figure, above the panels. A row is one matplotlib Axes
    with its variants' panels side by side on its time axis (:func:`compare_offsets`):
    the panels of a row cost one Axes, not one each."""
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Rectangle
    from matplotlib.ticker import FixedFormatter, FixedLocator, MaxNLocator
    import matplotlib
    labels = list(results)
    n, rows = len(labels), len(COMPARE_ROWS)
    (pw, ph), (ml, mr, mb, mt) = COMPARE_PANEL, COMPARE_MARGINS
    width = pw * (n + COMPARE_GAP * (n - 1))
    size = (ml + mr + width, mb + mt + ph * rows)
    layout = dict(left=ml / size[0], right=1 - mr / size[0], bottom=mb / size[1],
                  top=1 - mt / size[1], hspace=0.32)
    fig, ax, _ = _canvas(size, layout, rows, 1)
    buckets = 2 * int(pw * DPI / 2)                 # two runs per pixel column of a panel
    refs = {"lambda_d": lambda_d, "f_td": f_td}
    times = [r["time"] for r in results.values()]
    t_lo, t_hi, offsets = compare_offsets(results)
    off = [offsets[label] for label in labels]
    ax[0].set_xlim(t_lo, off[-1] + t_hi)
    ticks = [v for v in MaxNLocator(4).tick_values(t_lo, t_hi) if t_lo <= v <= t_hi]
    ax[-1].xaxis.set_major_locator(FixedLocator([o + v for o in off for v in ticks]))
    ax[-1].xaxis.set_major_formatter(FixedFormatter([f"{v:g}" for _ in off for v in ticks]))
    ax[-1].tick_params(axis="x", labelsize=7)
    grid = dict(linewidths=0.3, zorder=0.5, colors=matplotlib.rcParams["grid.color"])
    for i, (name, unit, signal, ref) in enumerate(COMPARE_ROWS):
        a = ax[i]
        ys = [signal(r) for r in results.values()]
        lim = _window_range(ys, times, t_from, [refs[ref]] if ref else [])
        if lim is not None:
            a.set_ylim(*lim)
        for j, (t, y) in enumerate(zip(times, ys)):
            _drawer(off[j] + t, buckets)(a, y, lw=0.6, color=f"C{j % 10}")
        if ref is not None:
            a.add_collection(LineCollection(
                [((o + t_lo, refs[ref]), (o + t_hi, refs[ref])) for o in off], colors="k",
                linestyles="--", linewidths=0.8, label="reference (lambda_d, f_td)"),
                autolim=False)
        a.yaxis.set_major_locator(MaxNLocator(5))
        a.tick_params(axis="y", labelsize=7)
        a.set_ylabel(f"{name}\n({unit})", fontsize=8)
        # each panel framed, its grid inside it; the row's own frame and grid off
        for sp in a.spines.values():
            sp.set_visible(False)
        lo, hi = a.get_ylim()
        a.set_ylim(lo, hi)
        yt = [v for v in a.yaxis.get_majorticklocs() if min(lo, hi) <= v <= max(lo, hi)]
        tr = a.get_xaxis_transform()
        segs = [((o + v, 0.0), (o + v, 1.0)) for o in off for v in ticks]
        a.add_collection(LineCollection(segs, transform=tr, **grid), autolim=False)
        a.add_collection(LineCollection(
            [((o + t_lo, v), (o + t_hi, v)) for o in off for v in yt], **grid), autolim=False)
        for o in off:
            a.add_artist(Rectangle((o + t_lo, 0.0), t_hi - t_lo, 1.0, transform=tr,
                                   fill=False, lw=0.8, color="k", zorder=2.5))
            if t_from is not None and t_from > t_lo:
                a.axvspan(o + t_lo, o + min(t_from, t_hi), color=WINDOW_GREY, lw=0,
                          zorder=0, label=(f"t < {t_from:g} s: not in the figures"
                                           if i == 0 and o == off[0] else None))
        if i < rows - 1:
            a.xaxis.set_visible(False)
    for j, label in enumerate(labels):
        ax[0].text(off[j] + 0.5 * (t_lo + t_hi), 1.03, label, transform=ax[0].get_xaxis_transform(),
                   ha="center", va="bottom", fontsize=9, color=f"C{j % 10}")
    ax[-1].set_xlabel("t (s), each panel from its start", fontsize=8)
    handles, names = ax[0].get_legend_handles_labels()
    if handles:
        fig.legend(handles, names, loc="upper center", ncol=len(handles), fontsize=8,
                   frameon=False, bbox_to_anchor=(0.5, 1 - 0.42 / size[1]))
    fig.suptitle(title, y=1 - 0.08 / size[1], va="top")
    return fig


def _window_range(ys, ts, t_from, extra):
    """The y limits of a row of panels: the range of its lines over the window t >= t_from
    (the start-up transient before it runs off the panel) and its references, 8 % more on
    each side; None with no window or no finite value in it."""
    if t_from is None:
        return None
    vals = [y[(t >= t_from) & np.isfinite(y)] for y, t in zip(ys, ts)] + [np.asarray(extra, float)]
    vals = np.concatenate(vals)
    if not vals.size:
        return None
    lo, hi = float(vals.min()), float(vals.max())
    pad = 0.08 * (hi - lo) if hi > lo else 0.05 * max(abs(hi), 1e-12)
    return lo - pad, hi + pad


def plot_xy(res, path, edge, title: str = "", t_from: float | None = None):
    """The x-y PNG (:func:`xy_figure`) written to ``path``."""
    xy_figure(res, edge, title, t_from).savefig(path, dpi=DPI, pil_kwargs=PNG)


def _stride(n: int, most: int) -> np.ndarray:
    """Indices of ``n`` samples, every k-th with the last one, at most about ``most``."""
    k = max(1, -(-n // most))
    idx = np.arange(0, n, k)
    return idx if idx[-1] == n - 1 else np.append(idx, n - 1)


def xy_data(res, edge, t_from: float | None = None, arrows: int = XY_ARROWS) -> dict:
    """What the x-y figure draws, in mm (world frame x1, x2 of the plant):

    - ``path``: (N, 2), the tool tip ``Plant.x_tip[1], [2]`` (every sample up to
      :data:`MAX_POINTS`, an even subset of them beyond);
    - ``edge``: (M, 2), points on ``edge`` (:class:`fmus.process.edge.Edge`, r_n = 0) over
      the arc lengths the run's ``Process.r_t`` spans, and 5 % of that beyond each end;
    - ``arrows``: (K, 4) rows (x1, x2, d1, d2): from the tool tip at ``arrows`` instants
      in contact (t >= ``t_from``, evenly spaced), the normal force on the tool,
      -lambda n (n the edge's normal into the workpiece at the tip), ``scale`` mm per N;
    - ``scale``: mm per N, the longest arrow :data:`XY_ARROW_SPAN` of the path's span."""
    from fmus.process import edge as E
    n = len(res["time"])
    idx = _stride(n, MAX_POINTS)
    path = 1e3 * np.column_stack([res["Plant.x_tip[1]"][idx], res["Plant.x_tip[2]"][idx]])
    r_t = res["Process.r_t"]
    lo, hi = float(np.min(r_t)), float(np.max(r_t))
    pad = 0.05 * (hi - lo) if hi > lo else 1e-3
    lo, hi = lo - pad, hi + pad
    if edge.kind == E.ARC:      # at most the half circle on either side of its start
        lo, hi = max(lo, -np.pi * edge.R), min(hi, np.pi * edge.R)
    if edge.kind == E.CONTOUR:  # the whole contour, every segment at 0.5 mm or finer
        c = edge.contour
        s = np.unique(np.concatenate(
            [np.linspace(a, a + sg[9 if sg[0] else 7], max(2, int(sg[9 if sg[0] else 7] / 5e-4)))
             for a, sg in zip(c.starts, c.segs)]))
    else:
        s = np.linspace(lo, hi, 200 if edge.kind == E.ARC else 2)
    drawn = 1e3 * np.array([E.point(edge, 0.0, v) for v in s])
    # the material: a band beyond the edge, 8 % of the span wide, along its normal
    width = 0.08 * float(np.max(np.ptp(np.vstack([drawn, path]), axis=0)))
    side = np.array([drawn[k] + width * E.frame(edge, E.point(edge, -1e-4, v))[0]
                     for k, v in enumerate(s)])
    lam = res["Process.lambda"]
    ok = (res["Process.in_contact"] > 0.5) & (lam > 0)
    if t_from is not None:
        ok &= res["time"] >= t_from
    cand = np.nonzero(ok)[0]
    pick = cand[np.linspace(0, len(cand) - 1, arrows).round().astype(int)] if len(cand) else cand
    span = float(np.max(np.ptp(path, axis=0))) if n else 0.0
    big = float(np.max(lam[pick])) if len(pick) else 0.0
    scale = XY_ARROW_SPAN * span / big if big > 0 and span > 0 else 0.0
    rows = []
    for i in pick:
        x = (float(res["Plant.x_tip[1]"][i]), float(res["Plant.x_tip[2]"][i]))
        nrm = E.frame(edge, x)[0]
        rows.append([1e3 * x[0], 1e3 * x[1], *(-lam[i] * scale * nrm)])
    return {"path": path, "edge": drawn, "arrows": np.array(rows).reshape(-1, 4),
            "scale": scale, "material": np.vstack([drawn, side[::-1]])}


def xy_figure(res, edge, title: str = "", t_from: float | None = None):
    """The edge and the tool in the plane (:func:`xy_data`): the workpiece (shaded), its
    edge, the tool-tip path and the normal force on the tool at a few instants, equal
    aspect, mm (the tool's depth into the workpiece, lambda / k_e, is panel (a) of the
    run's figure)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Circle, Polygon, Rectangle
    from fmus.process import edge as E
    d = xy_data(res, edge, t_from)
    fig = Figure(figsize=XY_FIGSIZE, dpi=DPI)
    FigureCanvasAgg(fig)
    fig.subplots_adjust(**XY_LAYOUT)
    a = fig.subplots()
    kind = {E.ARC: "arc", E.CONTOUR: "contour"}.get(edge.kind, "straight")
    if edge.kind == E.CONTOUR:
        kind += f", {len(edge.contour.segs)} segments"
    a.plot(d["edge"][:, 0], d["edge"][:, 1], "k-", lw=1.2, label=f"edge ({kind})")
    if edge.kind == E.CONTOUR and len(edge.contour.segs) <= 60:   # the joints, drawn ones
        j = 1e3 * np.array([E.point(edge, 0.0, v) for v in edge.contour.starts[1:]])
        if len(j):
            a.plot(j[:, 0], j[:, 1], "k|", ms=6, mew=1.0, label="segment joints")
    a.plot(d["path"][:, 0], d["path"][:, 1], "C0-", lw=1.0, label="tool tip x_tip")
    for k, (x1, x2, d1, d2) in enumerate(d["arrows"]):
        a.arrow(x1, x2, d1, d2, color="C3", width=0, head_width=0.15 * np.hypot(d1, d2),
                length_includes_head=True, lw=1.0,
                label=f"normal force on the tool, -lambda n ({d['scale']:.3g} mm/N)"
                if k == 0 else None)
    a.set_aspect("equal", adjustable="datalim")
    # the workpiece as an artist, not a patch: the limits are the path's and the edge's
    big = 1e3 * (abs(edge.L) + abs(edge.c1) + abs(edge.c2) + edge.R + 10.0)
    if edge.kind == E.CONTOUR:     # the part: a band on the material's side of the edge
        work = Polygon(d["material"], closed=True)
    elif edge.kind == E.ARC:
        work = Circle((1e3 * edge.c1, 1e3 * edge.c2), 1e3 * edge.R)
    else:
        work = Rectangle((1e3 * edge.L, -big), 2 * big, 2 * big)
    work.set(color=WINDOW_GREY, lw=0, zorder=0, label="workpiece")
    a.add_artist(work)
    a.set_xlabel("x1 (mm)"); a.set_ylabel("x2 (mm)")
    a.grid(True, lw=0.3)
    a.legend(loc="lower left", fontsize=7)
    note = f"\nforce arrows at t >= {t_from:g} s" if t_from is not None else ""
    a.set_title(f"{title}{note}", y=1.0)
    return fig


#: the per-segment figure of a contour: 3 rows, 12 x 9 inches
SEGMENTS_FIGSIZE = (12.0, 9.0)


def plot_segments(res, path, edge_data, lambda_d: float, f_td: float, title: str = "",
                  t_from: float | None = None):
    """``<name>_segments.png`` of a contour edge (orchestration/edge/section.py EdgeData):
    against the arc length s, (a) the cutting force error f_t - f_td and the normal force
    error lambda - lambda_d, (b) the feed dr_t, (c) the edge's curvature at the tool's foot
    point, every drawn element's span marked and labelled (rows t >= ``t_from``)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from fmus.process import contour as C
    t, r_t = res["time"], res["Process.r_t"]
    keep = t >= t_from if t_from is not None else np.ones(len(t), bool)
    idx = np.flatnonzero(keep)
    idx = idx[_stride(len(idx), MAX_POINTS)] if len(idx) else idx
    s = 1e3 * r_t[idx]
    k = np.array([C.at(edge_data.contour, v)[6] for v in r_t[idx]])
    fig = Figure(figsize=SEGMENTS_FIGSIZE, dpi=DPI)
    FigureCanvasAgg(fig)
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.07, top=0.9, hspace=0.3)
    a, b, c = fig.subplots(3, 1, sharex=True)
    a.plot(s, res["Process.f_t"][idx] - f_td, "C0.", ms=1.5, label="f_t - f_td")
    a.plot(s, res["Process.lambda"][idx] - lambda_d, "C3.", ms=1.5, label="lambda - lambda_d")
    a.axhline(0.0, color="k", lw=0.6)
    a.set_ylabel("N"); a.set_title("(a) force errors along the edge", y=1.0, pad=14)
    b.plot(s, 1e3 * res["Process.dr_t"][idx], "C0.", ms=1.5, label="feed dr_t")
    b.set_ylabel("mm/s"); b.set_title("(b) feed", y=1.0)
    c.plot(s, k, "k.", ms=1.5, label="curvature k (> 0: towards the material)")
    c.set_ylabel("1/m"); c.set_title("(c) curvature at the tool's foot point", y=1.0)
    c.set_xlabel("arc length s (mm)")
    lo, hi = (float(np.min(s)), float(np.max(s))) if len(s) else (0.0, 1.0)
    for n, p in enumerate(edge_data.parts):
        if p.s_to * 1e3 < lo or p.s_from * 1e3 > hi:
            continue
        for ax in (a, b, c):
            ax.axvline(1e3 * p.s_from, color="0.6", lw=0.6)
            if n % 2:
                ax.axvspan(1e3 * max(p.s_from, lo / 1e3), 1e3 * min(p.s_to, hi / 1e3),
                           color=WINDOW_GREY, lw=0, zorder=0)
        mid = 1e3 * 0.5 * (max(p.s_from, lo / 1e3) + min(p.s_to, hi / 1e3))
        a.text(mid, 1.02, f"{n + 1} {p.kind}", transform=a.get_xaxis_transform(),
               ha="center", va="bottom", fontsize=7)
    for ax in (a, b, c):
        ax.grid(True, lw=0.3)
        ax.legend(loc="upper right", fontsize=7, markerscale=6)
    fig.suptitle(f"{title}\n(the drawn elements numbered as in the JSON's segments)", y=0.985)
    fig.savefig(path, dpi=DPI, pil_kwargs=PNG)
