"""The run's PNG: the thinned lines draw the full ones, and what a command imports."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from orchestration.analysis import plots
from orchestration.analysis.plots import envelope


def _signal(n=100_000, seed=3):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 1e-3
    y = np.sin(t) + 0.05 * np.sin(40 * t) + 0.3 * rng.normal(size=n) * (rng.random(n) < 0.02)
    return t, y


@pytest.mark.parametrize("n, buckets", [(100_000, 940), (100_003, 940), (9_401, 940), (50, 7)])
def test_envelope_keeps_ends_and_extremes_of_every_run(n, buckets):
    t, y = _signal(n)
    te, ye = envelope(t, y, buckets)
    idx = np.searchsorted(t, te)
    assert np.array_equal(t[idx], te) and np.array_equal(y[idx], ye)   # samples of the line
    assert np.all(np.diff(te) > 0)                                     # in time order
    assert te[0] == t[0] and te[-1] == t[-1]
    assert len(te) <= 4 * buckets + 4
    k = -(-n // buckets)
    if k > 4:
        for start in range(0, n, k):
            run = y[start:start + k]
            inside = ye[(te >= t[start]) & (te <= t[min(start + k, n) - 1])]
            assert run.min() == inside.min() and run.max() == inside.max()
            assert len(inside) <= 4
    else:
        assert len(te) == n


def _ink(t, y, px):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(px / 100, 2), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_axis_off()
    ax.plot(t, y, lw=1.0, antialiased=False)
    ax.set_xlim(0.0, 100.0)
    ax.set_ylim(-2.0, 2.0)
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba())[..., :3].min(axis=2) < 255


def test_thinned_line_draws_the_full_line():
    """Two runs per pixel column: the same pixels inked but for a few at the columns' edges."""
    t, y = _signal()
    px = 470
    full, thin = _ink(t, y, px), _ink(*envelope(t, y, 2 * px), px)
    assert full.sum() > 10_000
    assert (full != thin).sum() <= 0.03 * full.sum()
    # dropping the extremes is visible: every run's first sample only
    first = _ink(t[:: len(t) // (2 * px)], y[:: len(t) // (2 * px)], px)
    assert (full != first).sum() > 0.1 * full.sum()


COLUMNS = ["Process.lambda", "Process.r_t", "Trajectory.r_td", "Process.f_t",
           "Controller.tau[1]", "Controller.tau[2]", "Plant.q_r[1]", "Plant.q_r[2]",
           "Plant.tip_deflection[1]", "Plant.tip_deflection[2]", "Process.dr_t", "Process.b1"]


def _result(n):
    t = np.arange(n) / 300.0
    res = np.zeros(n, dtype=[("time", float)] + [(c, float) for c in COLUMNS])
    res["time"] = t
    for i, c in enumerate(COLUMNS):
        res[c] = np.sin((i + 1) * t)
    res["Process.b1"] = np.where(t < 1.0, 20.0, 40.0)
    return res


def test_plot_writes_the_figure(tmp_path):
    path = tmp_path / "f.png"
    plots.plot(_result(plots.MAX_POINTS + 1), path, 2.0, 0.5, title="test", t_from=2.0, b3=0.1)
    from PIL import Image
    with Image.open(path) as im:
        assert im.size == (1080, 1350)


def _labels(a):
    return [h.get_label() for h in a.get_legend().legend_handles] if a.get_legend() else []


def test_the_figure_shows_what_the_summary_measures():
    """Ten lettered panels, each with its unit; the tracking error r_t - r_td in µm; the
    joint angles from their start; the expected feed (f_td - b3)/b1; the window t < t_from
    shaded and in the legend; every labelled line in its panel's legend."""
    res = _result(1200)
    fig = plots.figure(res, 2.0, 0.5, title="x", t_from=1.5, b3=0.1)
    ax = fig.axes
    assert [a.get_title()[:3] for a in ax] == [f"({c})" for c in "abcdefghij"]
    assert all(a.get_ylabel() for a in ax)
    err = ax[2].get_lines()[0]
    assert ax[2].get_ylabel() == "µm"
    assert np.allclose(err.get_ydata(), 1e6 * (res["Process.r_t"] - res["Trajectory.r_td"]))
    joints = ax[6].get_lines()
    assert ax[6].get_ylabel() == "mrad" and [ln.get_ydata()[0] for ln in joints] == [0.0, 0.0]
    feed = {ln.get_label(): ln for ln in ax[8].get_lines()}
    expected = np.where(res["Process.b1"] > 0, 1e3 * 0.4 / res["Process.b1"], np.nan)
    assert np.allclose(feed["(f_td - b3) / b1"].get_ydata(), expected)
    assert [t.get_text() for t in ax[8].texts] == ["b1 = 20 N s/m", "b1 = 40 N s/m"]
    for a in ax:
        spans = [p for p in a.patches]
        assert len(spans) == 1 and spans[0].get_x() == 0.0 and spans[0].get_width() == 1.5
        for ln in a.get_lines():
            if not ln.get_label().startswith("_"):
                assert ln.get_label() in _labels(a), (a.get_title(), ln.get_label())
    assert "t < 1.5 s: not in the figures" in _labels(ax[0])


def test_the_variants_figure_is_a_column_per_variant():
    """Small multiples: a row per signal, in it a panel per variant side by side on the
    shared time axis (disjoint spans, the variant's label over its panel), one trace per
    panel, the same y scale along the row, one legend above the panels."""
    res = {"full": _result(600), "off": _result(600), "slow": _result(600)}
    res["off"]["Process.lambda"] += 1.0
    fig = plots.compare_figure(res, 2.0, 0.5, title="x", t_from=1.0)
    ax = fig.axes
    assert len(ax) == 4 and all(a.get_ylabel() for a in ax)
    assert [t.get_text() for t in ax[0].texts] == ["full", "off", "slow"]
    t_lo, t_hi, off = plots.compare_offsets(res)
    spans = []
    for a in ax:
        traces = [ln for ln in a.get_lines() if ln.get_linestyle() == "-"]
        assert len(traces) == 3
        for ln, (label, r) in zip(traces, res.items()):
            assert np.array_equal(ln.get_xdata(), r["time"] + off[label])
            spans.append((ln.get_xdata().min(), ln.get_xdata().max()))
    assert np.array_equal(ax[0].get_lines()[1].get_ydata(), res["off"]["Process.lambda"])
    spans = sorted(set(spans))
    assert len(spans) == 3 and all(b[0] > a[1] for a, b in zip(spans, spans[1:]))
    assert all(a.get_legend() is None for a in ax)
    (legend,) = fig.legends
    assert [t.get_text() for t in legend.get_texts()] == [
        "reference (lambda_d, f_td)", "t < 1 s: not in the figures"]
    fig.canvas.draw()
    top = max(a.get_window_extent().y1 for a in ax)
    assert legend.get_window_extent().y0 >= top          # above the panels, off the data


@pytest.mark.parametrize("code, absent", [
    ("import orchestration.simulate.run", ["matplotlib"]),
    # checking a scenario (its records, ranges and start pose) loads no model and no FMI layer
    ("from pathlib import Path\nfrom orchestration.scenario.scenario import load\n"
     "load(Path('scenarios/paper_simulation.toml'))",
     ["scipy", "fmus.plant.model", "fmus.controller.design", "pythonfmu", "fmpy",
      "matplotlib"]),
    ("import sys; sys.argv = ['deburr', '--help']\n"
     "from orchestration.cli.main import main\ntry:\n    main()\nexcept SystemExit:\n    pass",
     ["numpy", "scipy", "fmpy", "matplotlib"]),
])
def test_what_is_not_imported(code, absent):
    probe = f"{code}\nimport sys\nprint(sorted(m for m in {absent!r} if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True, cwd=Path(__file__).resolve().parents[2]).stdout.strip().splitlines()[-1]
    assert out == "[]"
