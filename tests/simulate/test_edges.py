"""Runs on edges with an end and on contours, short: the paper cell with its cut ending
after 20 mm comes to rest there and holds (every row before the stop bit for bit the paper
run's), and the part from the DXF drawing cut over its line, its outside and its inside
corner with the figures per drawn element and its PNGs."""
from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from fmpy.util import read_csv

from orchestration.scenario.scenario import load
from orchestration.simulate import run
from orchestration.ssp.cell import SCENARIOS


def _run(sc, out, dist):
    assert run.run_scenario(sc, out, dist, progress=False) == 0
    full = json.loads((out / f"{sc.name}.json").read_text())["variants"]["full"]
    return full, read_csv(str(out / f"{sc.name}.csv"))


def test_a_run_longer_than_the_cut_ends_cleanly_and_holds_at_the_end(dist_system, tmp_path):
    paper = dataclasses.replace(load(SCENARIOS / "paper_simulation.toml"), stop_time=6.0,
                                ablations={}, expect={})
    ends = dataclasses.replace(load(SCENARIOS / "paper_simulation.toml",
                                    ["Trajectory.r_t_end=-0.06"]),
                               stop_time=6.0, ablations={}, expect={})
    _, a = _run(paper, tmp_path / "paper", dist_system)
    s, b = _run(ends, tmp_path / "ends", dist_system)
    stop = s["end_of_cut"]
    assert s["end_reached"] and s["last_time"] == pytest.approx(6.0)
    # 20 mm at 20 mm/s: braking after about 1 s; it coasts past the end, swings back and
    # rests within 0.01 mm of it 3.5 s later
    assert 0.9 < stop["t_brake"] < 1.1 and stop["t_rest"] < 5.0
    assert abs(stop["hold_offset"]) < 1e-5 and stop["overshoot"] < 2e-3
    assert stop["hold_rms_lambda_error"] < 0.01 * 2.0
    assert np.all(b["Process.in_contact"][1:] == 1.0)        # touching at the start
    # the end changes nothing before the trajectory brakes for it
    before = a["time"] < stop["t_brake"] - 0.1
    for c in a.dtype.names:
        np.testing.assert_array_equal(a[c][before], b[c][before], err_msg=c)
    assert not np.array_equal(a["Process.r_t"], b["Process.r_t"])


def test_the_part_contour_over_its_corners(dist_system, tmp_path):
    """8 s of the part: the line, the burr change, the outside corner's fillet, the line
    between the corners, into the inside corner's fillet."""
    sc = dataclasses.replace(load(SCENARIOS / "part_contour.toml"), stop_time=8.0, expect={})
    s, res = _run(sc, tmp_path, dist_system)
    assert not s["tool_left_edge"] and s["rms_lambda_error_rel"] < 0.02
    segs = {g["label"].split(" on layer")[0] + g["label"].split("'DEBURR'")[1]: g
            for g in s["segments"]}
    cut = [g for g in s["segments"] if g["rows"]]
    assert [g["kind"] for g in cut] == ["line", "arc", "line", "arc"]
    assert [round(g["curvature_min"], 6) for g in cut] == [0.0, 66.666667, 0.0, -66.666667]
    for g in cut:
        assert g["rms_lambda_error"] < 0.05 * 2.0, g["label"]
    assert len(segs) == 7
    for png in ("part_contour.png", "part_contour_xy.png", "part_contour_segments.png"):
        assert (tmp_path / png).stat().st_size > 10_000
    # the process's r_t is the arc length on the drawing's edge: it went past both corners
    assert res["Process.r_t"].max() > 0.0886
