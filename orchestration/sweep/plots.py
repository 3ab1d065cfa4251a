"""A study's plots (PNG, ``DIR/plots/``): one varied axis -> each figure against it; two
axes -> a heat map per figure; random draws -> a histogram of each figure and each figure
against each drawn key. Failed cases are marked x (red), cases where the tool left the edge
o (orange). An axis is a grid key, or the first key of the zip table (its keys vary
together).

Units come from one table each: a figure's from :data:`orchestration.sweep.study.FIGURES`
(shown as :data:`SHOWN` says: m as mm, ratios as %), a varied parameter's from its
component's record. The heat maps are print size (:data:`MAP_FIGSIZE` at :data:`DPI`); their
colour scale is :func:`color_scale`'s: logarithmic for positive values over more than
:data:`LOG_DECADES` decades, two colours and a legend for a yes/no figure.
"""
from __future__ import annotations

import dataclasses
import io
import math
from pathlib import Path

import numpy as np

from ..master.recorder import OutputError
from .cases import Case
from .results import write_file
from .study import FIGURES, Study

#: the plots' resolution, and the heat maps' size: 8 x 6 inches, 1600 x 1200 pixels
DPI = 200
MAP_FIGSIZE = (8.0, 6.0)
#: how an SI unit of the figures' table is shown: unit -> (shown unit, factor)
SHOWN = {"m": ("mm", 1e3), "1": ("%", 100.0), "N.m": ("N m", 1.0)}
#: a positive figure whose largest value is more than 10**LOG_DECADES times its least is
#: coloured on a logarithmic scale
LOG_DECADES = 2.0
#: a yes/no figure's two colours and what they mean (False, True); the names by figure
BOOL_COLOURS = ("#2a9d8f", "#e76f51")
BOOL_NAMES = {"tool_left_edge": ("stayed on the edge", "left the edge")}


def _num(v) -> float:
    if v is None:
        return math.nan
    return float(v)


def _label(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def axes(st: Study) -> list[str]:
    return list(st.grid) + ([next(iter(st.zip))] if st.zip else [])


def figure_unit(name: str) -> tuple[str, float]:
    """The unit a figure is shown in and the factor from its SI value ("bool": a yes/no
    figure; "" dimensionless without a %)."""
    unit = FIGURES[name][0]
    return SHOWN.get(unit, (unit, 1.0))


def key_unit(key: str) -> str:
    """The unit of a varied ``Component.parameter`` from its component's record ("" if
    dimensionless or not a field of ours)."""
    from ..scenario.scenario import component_records
    comp, _, name = key.partition(".")
    rec = component_records().get(comp)
    fields = {f.name: f for f in dataclasses.fields(rec)} if rec else {}
    unit = fields[name].metadata.get("unit", "") if name in fields else ""
    return "" if unit in ("1", "") else unit.replace(".", " ")


def labelled(name: str, unit: str) -> str:
    return f"{name} ({unit})" if unit else name


def color_scale(values, unit: str):
    """``(kind, norm, cmap)`` of a heat map of ``values`` (shown units; NaN: no value):
    ``"bool"`` for a yes/no figure (``unit == "bool"``): two colours, 0 and 1 each one;
    ``"log"`` when every value is positive and they span more than :data:`LOG_DECADES`
    decades; else ``"linear"`` over their range."""
    from matplotlib import colors
    import matplotlib
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if unit == "bool":
        return ("bool", colors.BoundaryNorm([-0.5, 0.5, 1.5], 2),
                colors.ListedColormap(list(BOOL_COLOURS)))
    cmap = matplotlib.colormaps["viridis"]
    if v.size and v.min() > 0 and v.max() / v.min() > 10 ** LOG_DECADES:
        return "log", colors.LogNorm(v.min(), v.max()), cmap
    lo, hi = (float(v.min()), float(v.max())) if v.size else (0.0, 1.0)
    return "linear", colors.Normalize(lo, hi if hi > lo else lo + 1.0), cmap


def _figure(figsize, rows=1, cols=1, layout=None):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=figsize, dpi=DPI, layout=layout)
    FigureCanvasAgg(fig)
    return fig, fig.subplots(rows, cols, squeeze=False)


def heat_map(st: Study, f: str, kx: str, ky: str, xs: list, ys: list, grid,
             failed=(), left=()):
    """The heat map of figure ``f`` over ``xs`` x ``ys`` (the levels of ``kx``, ``ky``):
    ``grid[iy, ix]`` its SI values (NaN: no value), shown in :func:`figure_unit`'s unit,
    each cell's value written in it (a yes/no map: its two colours named in a legend); ``failed``, ``left``: (ix, iy) of the cases that
    failed (x) and where the tool left the edge (o)."""
    unit, factor = figure_unit(f)
    shown = np.asarray(grid, float) * (1.0 if unit == "bool" else factor)
    kind, norm, cmap = color_scale(shown, unit)
    fig, ax = _figure(MAP_FIGSIZE, layout="constrained")
    ax = ax[0, 0]
    ax.set_facecolor("0.85")            # no value: grey
    im = ax.imshow(np.ma.masked_invalid(shown), origin="lower", aspect="auto", cmap=cmap,
                   norm=norm)
    for iy in range(shown.shape[0]):
        for ix in range(shown.shape[1]):
            v = shown[iy, ix]
            if kind == "bool" or not math.isfinite(v):     # a yes/no map: its legend
                continue
            ax.text(ix, iy, f"{v:.3g}", ha="center", va="center", fontsize=7,
                    color="white" if norm(v) < 0.6 else "black")
    for ix, iy in failed:
        ax.plot(ix, iy, "x", color="red", ms=14, mew=2.5)
    if kind != "bool":
        for ix, iy in left:
            ax.plot(ix, iy, "o", mfc="none", color="orange", ms=22, mew=2)
    if kind == "bool":
        from matplotlib.patches import Patch
        names = BOOL_NAMES.get(f, ("no", "yes"))
        ax.legend(handles=[Patch(color=c, label=n) for c, n in zip(BOOL_COLOURS, names)],
                  loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9,
                  title=labelled(f, ""), title_fontsize=9)
    else:
        cb = fig.colorbar(im, ax=ax)
        cb.set_label(labelled(f, unit) + (", log scale" if kind == "log" else ""))
    ax.set_xticks(range(len(xs)), [_label(v) for v in xs])
    ax.set_yticks(range(len(ys)), [_label(v) for v in ys])
    ax.set_xlabel(labelled(kx, key_unit(kx)))
    ax.set_ylabel(labelled(ky, key_unit(ky)))
    marks = "x failed" + ("" if kind == "bool" else ", o tool left the edge")
    ax.set_title(f"{st.name}: {FIGURES[f][1]}\n({marks}; grey: no value)", fontsize=10)
    return fig


def plot(out: Path, st: Study, cases: list[Case], records: dict[str, dict]) -> list[Path]:
    """Write the study's plots (each whole or not at all: OutputError naming the file that
    could not be written); returns the files written."""
    # matplotlib once the study has run (in the drawing functions): a refused study file
    # does not load it
    folder = out / "plots"
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot make {folder}: {exc.strerror or exc}") from None
    rows = [(c, records[c.id]) for c in cases if c.id in records]
    if not rows:
        return []
    figs = [f for f in st.figures]
    val = {f: np.array([_num((r.get("figures") or {}).get(f)) for _, r in rows]) for f in figs}
    failed = np.array([r["status"] != "ok" for _, r in rows])
    left = np.array([bool((r.get("figures") or {}).get("tool_left_edge")) for _, r in rows])
    written = []

    def save(fig, name):
        p = folder / f"{name}.png"
        if fig.get_layout_engine() is None:
            fig.tight_layout()
        png = io.BytesIO()
        fig.savefig(png, dpi=DPI, format="png")
        write_file(p, png.getvalue())
        written.append(p)

    ax_keys = axes(st)
    if st.random:
        for f in figs:
            n = 1 + len(st.random)
            ncol = min(n, 3)
            nrow = -(-n // ncol)
            fig, ax = _figure((3.2 * ncol, 2.7 * nrow), nrow, ncol)
            ax = ax.ravel()
            unit, y = _shown(f, val[f])
            for a in ax[n:]:
                a.set_visible(False)
            groups = _groups(rows, ax_keys)
            ok = np.isfinite(y)
            ax[0].hist([y[ok & g] for g in groups.values()], bins=20, stacked=True,
                       label=list(groups))
            ax[0].set_xlabel(labelled(f, unit))
            ax[0].set_ylabel("cases")
            if len(groups) > 1:
                ax[0].legend(fontsize=6)
            for a, k in zip(ax[1:], st.random):
                x = np.array([_num(c.values[k]) for c, _ in rows])
                for lab, g in groups.items():
                    a.plot(x[g & ~failed], y[g & ~failed], ".", ms=4, label=lab)
                _marks(a, x, y, failed, left)
                _value_axis(a, f, unit, y)
                a.set_xlabel(labelled(k, key_unit(k)))
            fig.suptitle(f"{st.name}: {f}", fontsize=9)
            save(fig, f)
        return written
    if len(ax_keys) == 2:
        kx, ky = ax_keys[1], ax_keys[0]
        xs = _levels(c.values[kx] for c, _ in rows)
        ys = _levels(c.values[ky] for c, _ in rows)
        for f in figs:
            grid = np.full((len(ys), len(xs)), np.nan)
            bad, off = [], []
            for i, (c, r) in enumerate(rows):
                iy, ix = ys.index(c.values[ky]), xs.index(c.values[kx])
                grid[iy, ix] = val[f][i]
                if failed[i]:
                    bad.append((ix, iy))
                elif left[i]:
                    off.append((ix, iy))
            save(heat_map(st, f, kx, ky, xs, ys, grid, bad, off), f)
        return written
    k = ax_keys[0]
    levels = _levels(c.values[k] for c, _ in rows)
    numeric = not any(isinstance(v, str) for v in levels)
    x = np.array([_num(c.values[k]) if numeric else float(levels.index(c.values[k]))
                  for c, _ in rows])
    for f in figs:
        fig, ax = _figure((4.8, 3.4))
        ax = ax[0, 0]
        unit, y = _shown(f, val[f])
        if not numeric:
            ax.set_xticks(range(len(levels)), [_label(v) for v in levels])
        groups = _groups(rows, ax_keys[1:])
        for lab, g in groups.items():
            o = np.argsort(x[g])
            ax.plot(x[g][o], y[g][o], ".-", label=lab)
        _marks(ax, x, y, failed, left)
        if len(groups) > 1:
            ax.legend(fontsize=6)
        ax.set_xlabel(labelled(k, key_unit(k)))
        _value_axis(ax, f, unit, y)
        ax.set_title(f"{st.name}: {f}", fontsize=9)
        ax.grid(True, lw=0.3)
        save(fig, f)
    return written


def _shown(f: str, values):
    """The figure's unit as shown and its values in it."""
    unit, factor = figure_unit(f)
    return unit, np.asarray(values, float) * (1.0 if unit == "bool" else factor)


def _value_axis(ax, f: str, unit: str, y):
    """The y axis of a figure: its unit; a yes/no figure's two values named; logarithmic
    where :func:`color_scale` colours a map logarithmically."""
    if unit == "bool":
        ax.set_yticks([0, 1], list(BOOL_NAMES.get(f, ("no", "yes"))))
        ax.set_ylim(-0.3, 1.3)
        ax.set_ylabel(f)
        return
    if color_scale(y, unit)[0] == "log":
        ax.set_yscale("log")
    ax.set_ylabel(labelled(f, unit))


def _levels(values) -> list:
    out = []
    for v in values:
        if v not in out:
            out.append(v)
    return sorted(out, key=lambda v: (isinstance(v, str), v))


def _groups(rows, keys) -> dict[str, np.ndarray]:
    """Masks of the cases by their values of ``keys`` (one group if none)."""
    labels = [", ".join(f"{k.split('.')[-1]}={_label(c.values[k])}" for k in keys)
              for c, _ in rows]
    return {lab: np.array([x == lab for x in labels]) for lab in dict.fromkeys(labels)}


def _marks(ax, x, y, failed, left):
    y0 = np.nanmin(y) if np.isfinite(y).any() else 0.0
    if failed.any():
        ax.plot(x[failed], np.full(failed.sum(), y0), "x", color="red", ms=8, label="failed")
    sel = left & ~failed
    if sel.any():
        ax.plot(x[sel], y[sel], "o", mfc="none", color="orange", ms=8, label="tool left edge")
