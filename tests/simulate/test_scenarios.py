"""The other scenarios of scenarios/ run as the README describes them.

* ``approach_contact_damping`` (the tool starts 2 mm off the edge; figures over t >= 1 s):
  with the fast controller, K_dn = 40 N s/m lowers the impact peak from 7.0 to 5.9 N and
  leaves the force error as it is (RMS 0.038 vs 0.037 N); without it, K_dn is what keeps
  the tool on the edge (RMS force error 1.02 N and the tool leaving the edge, vs 0.100 N
  and in contact throughout).
* ``paper_experiment`` (the paper's experiment case) and ``arc_edge`` (curved coordinates)
  run the same way as the paper's simulation case: its targets hold (RMS(lambda -
  lambda_d) <= 2 %, the tool never leaves the edge, RMS(f_t - f_td) <= 10 %, RMS(r_t -
  r_td) <= 0.5 mm, the feed per burr section within 10 % of (f_td - b3) / b1 of the burr
  profile)."""
from __future__ import annotations

import json

import numpy as np
import pytest
from fmpy.util import read_csv
from test_paper_scenario import profile_feeds

from orchestration.scenario.scenario import load
from orchestration.simulate import run
from orchestration.ssp.cell import SCENARIOS


@pytest.fixture(scope="module")
def runs(dist_system, tmp_path_factory):
    """name -> (scenario, JSON variants, {variant: result}) of each scenario, run once."""
    done = {}

    def get(name):
        if name not in done:
            sc = load(SCENARIOS / f"{name}.toml")
            out = tmp_path_factory.mktemp(name)
            assert run.run_scenario(sc, out, dist_system, progress=False) == 0
            variants = json.loads((out / f"{name}.json").read_text())["variants"]
            results = {v: read_csv(str(out / (f"{name}.csv" if v == "full" else
                                              f"{name}__{v}.csv"))) for v in variants}
            done[name] = sc, variants, results
        return done[name]
    return get


def test_normal_damping_lowers_the_impact_and_keeps_the_tool_on_the_edge(runs):
    sc, v, res = runs("approach_contact_damping")
    assert sc.start["r_n"] == -0.002 and sc.summary["t_from"] == 1.0
    assert sorted(v) == ["fast_off", "fast_off_normal_damping", "full", "normal_damping"]
    peak = {k: float(np.max(r["Process.lambda"])) for k, r in res.items()}
    # with the fast controller: the impact peak 7.0 -> 5.9 N, the force error unchanged
    assert round(peak["full"], 1) == 7.0 and round(peak["normal_damping"], 1) == 5.9
    assert round(v["full"]["rms_lambda_error"], 3) == 0.038
    assert round(v["normal_damping"]["rms_lambda_error"], 3) == 0.037
    assert not v["full"]["tool_left_edge"] and not v["normal_damping"]["tool_left_edge"]
    # without it: K_dn = 40 N s/m keeps the tool on the edge
    assert round(v["fast_off"]["rms_lambda_error"], 2) == 1.02 and v["fast_off"]["tool_left_edge"]
    assert round(v["fast_off_normal_damping"]["rms_lambda_error"], 3) == 0.100
    assert not v["fast_off_normal_damping"]["tool_left_edge"]
    # "in contact throughout" the figures' window, t >= 1 s
    for k in ("full", "normal_damping", "fast_off_normal_damping"):
        r = res[k]
        assert np.all(r["Process.in_contact"][r["time"] >= 1.0] == 1.0), k
    # the tool starts off the edge: no force before the impact
    assert all(r["Process.lambda"][0] == 0.0 for r in res.values())


@pytest.mark.parametrize("name,feeds", [("paper_experiment", [0.0025, 0.00125]),
                                        ("arc_edge", [0.02, 0.01, 0.005])])
def test_scenario_meets_the_paper_targets(runs, name, feeds):
    sc, v, res = runs(name)
    full, r = v["full"], res["full"]
    lambda_d, f_td = full["lambda_d"], full["f_td"]
    assert full["rms_lambda_error"] <= 0.02 * lambda_d
    assert not full["tool_left_edge"]
    assert np.all(r["Process.in_contact"][r["time"] >= sc.summary["t_from"]] == 1.0)
    assert full["rms_f_t_error"] <= 0.10 * f_td
    assert full["rms_r_t_error"] <= 0.5e-3
    measured = profile_feeds(sc, r)
    assert [expected for _, _, expected in measured] == pytest.approx(feeds, rel=1e-12)
    for b1, mean, expected in measured:
        assert abs(mean - expected) <= 0.10 * expected, (b1, mean, expected)
