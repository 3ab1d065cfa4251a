"""The x-y figure draws the recorded tool path, the Process's own edge and the normal force
on the tool, for the straight edge of the paper and the arc of arc_edge."""
import dataclasses
from pathlib import Path

import numpy as np
import pytest

from fmus.process import edge as E
from fmus.process import model as process
from fmus.process.params import ProcessParams
from orchestration.analysis import plots
from orchestration.scenario.scenario import load, process_edge

ROOT = Path(__file__).resolve().parents[2]


def _run(name, n=900):
    """A run of the scenario's Process FMU model along its edge: the tool 0.1 mm into the
    workpiece with a wobble, moving along the edge; the columns the CSV records."""
    sc = load(ROOT / "scenarios" / f"{name}.toml")
    edge = process_edge(sc)
    p = dataclasses.replace(ProcessParams(), **{k: v for k, v in sc.parameters["Process"].items()
                                                if not isinstance(v, dict)})
    m = process.setup(p)
    t = np.arange(n) / 300.0
    r_t = -0.08 + 0.01 * t
    r_n = 1e-4 * (1 + 0.3 * np.sin(7 * t))
    r_n[:30] = -1e-4                          # out of contact at the start
    x = np.array([E.point(edge, a, b) for a, b in zip(r_n, r_t)])
    v = np.gradient(x, t, axis=0)
    cols = ["Plant.x_tip[1]", "Plant.x_tip[2]", "Process.lambda", "Process.r_n", "Process.r_t",
            "Process.in_contact", "Process.F_tip[1]", "Process.F_tip[2]"]
    res = np.zeros(n, dtype=[("time", float)] + [(c, float) for c in cols])
    res["time"] = t
    res["Plant.x_tip[1]"], res["Plant.x_tip[2]"] = x[:, 0], x[:, 1]
    for i in range(n):
        out = process.outputs([0.0], [x[i, 0], x[i, 1], v[i, 0], v[i, 1]], m)
        for c in cols[2:]:
            res[c][i] = out[c.split(".")[1]]
    return res, edge, m


@pytest.mark.parametrize("name", ["paper_simulation", "arc_edge"])
def test_xy_draws_the_path_the_edge_and_the_normal_force(name):
    res, edge, m = _run(name)
    d = plots.xy_data(res, edge, t_from=0.5)
    # the path is the recorded tool tip, in mm
    assert np.array_equal(d["path"], 1e3 * np.column_stack([res["Plant.x_tip[1]"],
                                                            res["Plant.x_tip[2]"]]))
    # the edge drawn is the Process's edge: its r_n there is 0
    on = [process.outputs([0.0], [x1 / 1e3, x2 / 1e3, 0.0, 0.0], m)["r_n"] for x1, x2 in d["edge"]]
    assert np.max(np.abs(on)) < 1e-12
    assert len(d["edge"]) == (2 if edge.kind == 0 else 200)
    # it spans the arc lengths of the run
    r_t = [process.outputs([0.0], [x1 / 1e3, x2 / 1e3, 0.0, 0.0], m)["r_t"] for x1, x2 in d["edge"]]
    assert min(r_t) < res["Process.r_t"].min() and max(r_t) > res["Process.r_t"].max()
    # arrows from the tool in contact after t_from, along the Process's normal force: the
    # force on the tool minus its cutting part, -lambda n, at scale mm/N
    a = d["arrows"]
    assert len(a) == plots.XY_ARROWS and d["scale"] > 0
    for x1, x2, d1, d2 in a:
        i = int(np.argmin(np.hypot(1e3 * res["Plant.x_tip[1]"] - x1, 1e3 * res["Plant.x_tip[2]"] - x2)))
        assert res["time"][i] >= 0.5 and res["Process.in_contact"][i] == 1.0
        n = E.frame(edge, (res["Plant.x_tip[1]"][i], res["Plant.x_tip[2]"][i]))[0]
        f = np.array([res["Process.F_tip[1]"][i], res["Process.F_tip[2]"][i]])
        assert np.allclose(np.array([d1, d2]) / d["scale"], (f @ n) * n, rtol=1e-9, atol=1e-12)
        # out of the workpiece: r_n falls along the arrow
        assert E.curved(edge, ((x1 + d1) / 1e3, (x2 + d2) / 1e3))[0] < \
            E.curved(edge, (x1 / 1e3, x2 / 1e3))[0]


def test_xy_figure_has_equal_aspect_and_mm(tmp_path):
    res, edge, _ = _run("arc_edge")
    fig = plots.xy_figure(res, edge, title="x", t_from=0.5)
    (a,) = fig.axes
    assert a.get_aspect() == 1.0
    assert a.get_xlabel() == "x1 (mm)" and a.get_ylabel() == "x2 (mm)"
    path = tmp_path / "xy.png"
    plots.plot_xy(res, path, edge, title="x", t_from=0.5)
    assert path.stat().st_size > 0
