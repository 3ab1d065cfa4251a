"""A study's plots (PNG, ``DIR/plots/``): one varied axis -> each figure against it; two
axes -> a heat map per figure; random draws -> a histogram of each figure and each figure
against each drawn key. Failed cases are marked x (red), cases where the tool left the edge
o (orange). An axis is a grid key, or the first key of the zip table (its keys vary
together)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .cases import Case
from .study import Study


def _num(v) -> float:
    if v is None:
        return math.nan
    return float(v)


def _label(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def axes(st: Study) -> list[str]:
    return list(st.grid) + ([next(iter(st.zip))] if st.zip else [])


def plot(out: Path, st: Study, cases: list[Case], records: dict[str, dict]) -> list[Path]:
    """Write the study's plots; returns the files written."""
    # matplotlib once the study has run: a refused study file does not load it
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    folder = out / "plots"
    folder.mkdir(parents=True, exist_ok=True)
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
        fig.tight_layout()
        fig.savefig(p, dpi=80)
        plt.close(fig)
        written.append(p)

    ax_keys = axes(st)
    if st.random:
        for f in figs:
            n = 1 + len(st.random)
            ncol = min(n, 3)
            nrow = -(-n // ncol)
            fig, ax = plt.subplots(nrow, ncol, figsize=(3.2 * ncol, 2.7 * nrow), squeeze=False)
            ax = ax.ravel()
            for a in ax[n:]:
                a.set_visible(False)
            groups = _groups(rows, ax_keys)
            ok = np.isfinite(val[f])
            ax[0].hist([val[f][ok & g] for g in groups.values()], bins=20, stacked=True,
                       label=list(groups))
            ax[0].set_xlabel(f)
            ax[0].set_ylabel("cases")
            if len(groups) > 1:
                ax[0].legend(fontsize=6)
            for a, k in zip(ax[1:], st.random):
                x = np.array([_num(c.values[k]) for c, _ in rows])
                for lab, g in groups.items():
                    a.plot(x[g & ~failed], val[f][g & ~failed], ".", ms=4, label=lab)
                _marks(a, x, val[f], failed, left)
                a.set_xlabel(k)
                a.set_ylabel(f)
            fig.suptitle(f"{st.name}: {f}", fontsize=9)
            save(fig, f)
        return written
    if len(ax_keys) == 2:
        kx, ky = ax_keys[1], ax_keys[0]
        xs = _levels(c.values[kx] for c, _ in rows)
        ys = _levels(c.values[ky] for c, _ in rows)
        for f in figs:
            grid = np.full((len(ys), len(xs)), np.nan)
            fig, ax = plt.subplots(figsize=(4.8, 3.8))
            for i, (c, r) in enumerate(rows):
                iy, ix = ys.index(c.values[ky]), xs.index(c.values[kx])
                grid[iy, ix] = val[f][i]
                if failed[i]:
                    ax.plot(ix, iy, "x", color="red", ms=12, mew=2)
                elif left[i]:
                    ax.plot(ix, iy, "o", mfc="none", color="orange", ms=12, mew=2)
            im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
            fig.colorbar(im, ax=ax)
            ax.set_xticks(range(len(xs)), [_label(v) for v in xs])
            ax.set_yticks(range(len(ys)), [_label(v) for v in ys])
            ax.set_xlabel(kx)
            ax.set_ylabel(ky)
            ax.set_title(f"{f}\n(x failed, o tool left the edge)", fontsize=8)
            save(fig, f)
        return written
    k = ax_keys[0]
    levels = _levels(c.values[k] for c, _ in rows)
    numeric = not any(isinstance(v, str) for v in levels)
    x = np.array([_num(c.values[k]) if numeric else float(levels.index(c.values[k]))
                  for c, _ in rows])
    for f in figs:
        fig, ax = plt.subplots(figsize=(4.8, 3.4))
        if not numeric:
            ax.set_xticks(range(len(levels)), [_label(v) for v in levels])
        groups = _groups(rows, ax_keys[1:])
        for lab, g in groups.items():
            o = np.argsort(x[g])
            ax.plot(x[g][o], val[f][g][o], ".-", label=lab)
        _marks(ax, x, val[f], failed, left)
        if len(groups) > 1:
            ax.legend(fontsize=6)
        ax.set_xlabel(k)
        ax.set_ylabel(f)
        ax.set_title(f"{st.name}: {f}", fontsize=9)
        ax.grid(True, lw=0.3)
        save(fig, f)
    return written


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
