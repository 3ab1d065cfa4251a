"""The child that draws a run's PNGs (orchestration/analysis/painter.py) changes how long a
user waits, never what is written: its PNG is the in-process one byte for byte, and when it
cannot start, dies or fails, the PNG is drawn in-process."""
from __future__ import annotations

import numpy as np

from orchestration.analysis import painter, plots


def _result(n=400):
    t = np.linspace(0.0, 2.0, n)
    names = ["Process.lambda", "Process.r_t", "Trajectory.r_td", "Process.f_t",
             "Controller.tau[1]", "Controller.tau[2]", "Plant.q_r[1]", "Plant.q_r[2]",
             "Plant.tip_deflection[1]", "Plant.tip_deflection[2]", "Process.dr_t",
             "Process.b1"]
    res = np.zeros(n, dtype=[("time", float)] + [(c, float) for c in names])
    res["time"] = t
    for k, c in enumerate(names):
        res[c] = np.cos(3.0 * t + k) * (1 + k)
    res["Process.b1"] = np.where(t < 1.0, 20.0, 40.0)
    return res


def _jobs(tmp_path, res):
    return [("plot", (res, tmp_path / "run.png", 2.0, 0.5),
             dict(title="a run", t_from=0.5, b3=0.0)),
            ("plot_compare", ({"full": res, "other": res}, tmp_path / "cmp.png", 2.0, 0.5),
             dict(title="variants", t_from=0.5))]


def test_the_childs_pngs_are_the_in_process_ones(tmp_path, monkeypatch):
    res = _result()
    (tmp_path / "child").mkdir()
    (tmp_path / "here").mkdir()
    here = painter._run

    def not_here(jobs):
        raise AssertionError("drawn in-process: the child did not draw them")
    monkeypatch.setattr(painter, "_run", not_here)
    with painter.Painter() as p:
        assert p.proc is not None
        p.draw(_jobs(tmp_path / "child", res))
        assert p.proc.returncode == 0          # the child drew them, and ended
    here(_jobs(tmp_path / "here", res))
    for name in ("run.png", "cmp.png"):
        child = (tmp_path / "child" / name).read_bytes()
        assert child[:8] == b"\x89PNG\r\n\x1a\n"
        assert child == (tmp_path / "here" / name).read_bytes()


def test_a_child_that_cannot_start_leaves_the_drawing_here(tmp_path, monkeypatch):
    monkeypatch.setattr(painter.sys, "executable", str(tmp_path / "no-such-python"))
    res = _result()
    with painter.Painter() as p:
        assert p.proc is None
        p.draw(_jobs(tmp_path, res))
    plots.plot(res, tmp_path / "again.png", 2.0, 0.5, title="a run", t_from=0.5, b3=0.0)
    assert (tmp_path / "run.png").read_bytes() == (tmp_path / "again.png").read_bytes()


def test_a_child_that_dies_leaves_the_drawing_here(tmp_path):
    res = _result()
    with painter.Painter() as p:
        p.proc.kill()
        p.proc.wait()
        p.draw(_jobs(tmp_path, res))
    assert (tmp_path / "run.png").stat().st_size > 0 and (tmp_path / "cmp.png").stat().st_size > 0
