"""The paper scenario in a vertical plane (scenarios/paper_vertical.toml) meets its [expect]
and starts at rest with the sagged tool on the edge; a plant and a controller model that
disagree on gravity are refused before the run, with the words that say why."""
from __future__ import annotations

import json

import numpy as np
import pytest
from fmpy.util import read_csv

from orchestration.cli.main import main
from orchestration.ssp.cell import PAPER_SCENARIO, SCENARIOS

VERTICAL = SCENARIOS / "paper_vertical.toml"


def _run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "Warning" not in err
    return code, out, err


def test_vertical_scenario_meets_its_criteria(tmp_path, dist_system, capsys):
    code, out, err = _run(capsys, "simulate", VERTICAL, "--dist", dist_system, "--out",
                          tmp_path, "--quiet")
    assert code == 0, out + err
    res = json.loads((tmp_path / "paper_vertical.json").read_text())
    assert res["expect"] and all(c["ok"] for c in res["expect"]), res["expect"]
    r = read_csv(str(tmp_path / "paper_vertical.csv"))
    # at rest at the start, the tool on the edge at r_t = -0.08 m: the sagged arm's pose
    assert abs(r["Process.r_n"][0]) <= 1e-12 and abs(r["Process.r_t"][0] + 0.08) <= 1e-12
    assert np.all(r["Plant.dq_r[1]"][:1] == 0.0)
    assert 0.014 <= np.hypot(r["Plant.tip_deflection[1]"][0], r["Plant.tip_deflection[2]"][0])


@pytest.mark.parametrize("sets, words", [
    (["Plant.gravity=1"], "Plant.gravity = 1 but Controller.nom_gravity = 0: the controller "
                          "has no gravity model, so its law cannot hold the arm"),
    (["Controller.nom_gravity=1"], "Controller.nom_gravity = 1 but Plant.gravity = 0"),
])
def test_gravity_in_one_model_only_is_refused_before_the_run(tmp_path, dist_system, capsys,
                                                             sets, words):
    args = [a for s in sets for a in ("--set", s)]
    code, _, err = _run(capsys, "simulate", PAPER_SCENARIO, "--no-ablations", "--dist",
                        dist_system, "--out", tmp_path, "--quiet", *args)
    assert code == 2
    assert err.startswith(f"deburr: error: {words}") and err.count("\n") == 1, err
    assert not (tmp_path / "paper_simulation.csv").exists()


def test_a_diverging_vertical_run_stops_with_one_line(tmp_path, dist_system, capsys):
    """An unstable gain under gravity: the run stops at the plant's failure with one line
    naming it (no traceback, no numpy warning), the rows up to it kept (docs/exit-codes.md)."""
    code, _, err = _run(capsys, "simulate", VERTICAL, "--no-ablations", "--dist", dist_system,
                        "--out", tmp_path, "--quiet", "--stop-time", "0.5",
                        "--set", "Controller.K_r=2000")
    assert code == 4
    assert err.count("\n") == 1 and err.startswith("deburr: error: Plant failed in doStep at t = ")
    assert "the integration diverged" in err
    rows = read_csv(str(tmp_path / "paper_vertical.csv"))
    assert 0.0 < rows["time"][-1] < 0.5 and np.all(np.isfinite(rows["Plant.q_r[1]"]))
