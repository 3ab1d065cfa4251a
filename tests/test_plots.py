"""The run's PNG: the thinned lines draw the full ones, and what a command imports."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from orchestration import plots
from orchestration.plots import envelope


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


def test_plot_writes_the_figure(tmp_path):
    n = plots.MAX_POINTS + 1
    t = np.arange(n) / 300.0
    names = ["Process.lambda", "Process.r_t", "Trajectory.r_td", "Process.f_t",
             "Controller.tau[1]", "Controller.tau[2]", "Plant.q_r[1]", "Plant.q_r[2]",
             "Plant.q_f[1]", "Plant.q_f[2]", "Plant.q_f[3]", "Plant.q_f[4]", "Process.dr_t",
             "Process.b1"]
    res = np.zeros(n, dtype=[("time", float)] + [(c, float) for c in names])
    res["time"] = t
    for i, c in enumerate(names):
        res[c] = np.sin((i + 1) * t)
    path = tmp_path / "f.png"
    plots.plot(res, path, 2.0, 0.5, title="test")
    from PIL import Image
    with Image.open(path) as im:
        assert im.size == (1080, 1080)


@pytest.mark.parametrize("code, absent", [
    ("import orchestration.run", ["matplotlib"]),
    # checking a scenario (its records, ranges and start pose) loads no model and no FMI layer
    ("from pathlib import Path\nfrom orchestration.scenario import load\n"
     "load(Path('scenarios/paper_simulation.toml'))",
     ["scipy", "fmus.plant.model", "fmus.controller.design", "pythonfmu", "fmpy",
      "matplotlib"]),
    ("import sys; sys.argv = ['deburr', '--help']\n"
     "from orchestration.cli import main\ntry:\n    main()\nexcept SystemExit:\n    pass",
     ["numpy", "scipy", "fmpy", "matplotlib"]),
])
def test_what_is_not_imported(code, absent):
    probe = f"{code}\nimport sys\nprint(sorted(m for m in {absent!r} if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True, cwd=Path(__file__).resolve().parent.parent).stdout.strip().splitlines()[-1]
    assert out == "[]"
