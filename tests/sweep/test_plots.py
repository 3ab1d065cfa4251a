"""A study's heat maps: print size, units on the axes and the colour bar, a logarithmic
scale for a figure over three decades, two colours for a yes/no figure."""
from pathlib import Path

import numpy as np
import pytest
from matplotlib import colors

from orchestration.sweep import plots
from orchestration.sweep.cases import Case
from orchestration.sweep.study import Study

K_R, K_P = [5.0, 10.0, 20.0, 40.0], [25.0, 50.0, 100.0]


def _study(tmp_path):
    """A 4 x 3 grid of K_r x K_p whose rms_lambda_error spans three decades, a narrow
    rms_f_t_error, a relative feed error, and the tool leaving the edge at low K_p."""
    st = Study(name="g", path=tmp_path / "g.toml", scenario=tmp_path / "base.toml",
               figures=("rms_lambda_error", "rms_f_t_error", "feed_error_rel_max",
                        "tool_left_edge"),
               grid={"Controller.K_r": K_R, "Controller.K_p": K_P})
    cases, records = [], {}
    for i, (kr, kp) in enumerate((a, b) for a in K_R for b in K_P):
        c = Case(id=f"{i:012x}", index=i, values={"Controller.K_r": kr, "Controller.K_p": kp},
                 scenario=None)
        cases.append(c)
        records[c.id] = {"status": "failed" if i == 5 else "ok", "figures": None if i == 5 else {
            "rms_lambda_error": 1e-3 * (kr / 5.0) ** 3.4, "rms_f_t_error": 0.04 + 1e-3 * i,
            "feed_error_rel_max": 0.01 * i, "tool_left_edge": kp == 25.0}}
    return st, cases, records


def test_maps_are_print_size(tmp_path):
    from PIL import Image
    st, cases, records = _study(tmp_path)
    written = plots.plot(tmp_path, st, cases, records)
    assert sorted(p.name for p in written) == sorted(f"{f}.png" for f in st.figures)
    for p in written:
        with Image.open(p) as im:
            assert im.size[0] >= 1600 and im.size[1] >= 1200


def _map(tmp_path, f):
    st, cases, records = _study(tmp_path)
    grid = np.full((len(K_R), len(K_P)), np.nan)
    for c in cases:
        fig = records[c.id]["figures"]
        if fig:
            grid[K_R.index(c.values["Controller.K_r"]), K_P.index(c.values["Controller.K_p"])] = \
                float(fig[f])
    return plots.heat_map(st, f, "Controller.K_p", "Controller.K_r", K_P, K_R, grid, [(2, 1)])


@pytest.mark.parametrize("f, label, norm", [
    ("rms_lambda_error", "rms_lambda_error (N), log scale", colors.LogNorm),
    ("rms_f_t_error", "rms_f_t_error (N)", colors.Normalize),
    ("feed_error_rel_max", "feed_error_rel_max (%)", colors.Normalize),
])
def test_colour_bar_has_the_unit_and_the_scale_fits_the_range(tmp_path, f, label, norm):
    fig = _map(tmp_path, f)
    ax, cax = fig.axes
    assert cax.get_ylabel() == label
    assert type(ax.images[0].norm) is norm
    assert ax.get_xlabel() == "Controller.K_p (N s/m)" and ax.get_ylabel() == "Controller.K_r (1/s)"
    if f == "feed_error_rel_max":            # shown in %: the values times 100
        assert ax.images[0].norm.vmax == pytest.approx(100 * 0.01 * 11)


def test_color_scale_log_over_three_decades_linear_over_a_narrow_range():
    assert plots.color_scale([1e-3, 0.02, 1.0, np.nan], "N")[0] == "log"
    assert plots.color_scale([0.5, 0.6, 0.9], "N")[0] == "linear"
    assert plots.color_scale([0.0, 0.02, 10.0], "N")[0] == "linear"   # not all positive
    kind, norm, cmap = plots.color_scale([0.0, 1.0, np.nan], "bool")
    assert kind == "bool" and cmap.N == 2 and list(norm([0.0, 1.0])) == [0, 1]


def test_a_yes_no_map_has_two_colours_and_a_legend(tmp_path):
    fig = _map(tmp_path, "tool_left_edge")
    (ax,) = fig.axes                          # no colour bar
    im = ax.images[0]
    rgba = im.cmap(im.norm(im.get_array().compressed()))
    assert len({tuple(c) for c in rgba}) == 2
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [
        "stayed on the edge", "left the edge"]
