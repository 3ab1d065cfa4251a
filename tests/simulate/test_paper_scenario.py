"""The paper's simulation case (its Fig. 3) through the master with the four FMUs, and
the ablations; the figures of the README, measured over t >= 2 s; the feed per burr section
against the scenario's burr profile; the deviation from the tight-tolerance reference."""
from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from fmpy.util import read_csv

from bench import inprocess as ip
from bench import reference as rf
from fmus.process import model as prm
from orchestration.scenario.scenario import load
from orchestration.simulate import run
from orchestration.ssp import cell


@pytest.fixture(scope="module")
def scenario():
    return load(cell.PAPER_SCENARIO)


@pytest.fixture(scope="module")
def out(dist_system, tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    assert run.run_scenario(load(cell.PAPER_SCENARIO), out, dist_system, progress=False,
                            junit=out / "junit.xml") == 0
    return out


@pytest.fixture(scope="module")
def summary(out):
    for f in ("paper_simulation.csv", "paper_simulation.png", "paper_simulation_ablations.png",
              "paper_simulation__fast_off.csv", "paper_simulation__no_modification.csv"):
        assert (out / f).stat().st_size > 0
    return json.loads((out / "paper_simulation.json").read_text())["variants"]


@pytest.fixture(scope="module")
def result(out):
    return read_csv(str(out / "paper_simulation.csv"))


def test_normal_force_regulated_and_tool_on_the_edge(summary):
    full = summary["full"]
    assert full["rms_lambda_error"] <= 0.02 * full["lambda_d"]
    assert not full["tool_left_edge"]


def test_cutting_force_held_at_f_td(summary):
    full = summary["full"]
    assert full["rms_f_t_error"] <= 0.10 * full["f_td"]


def test_tangential_tracking(summary):
    assert summary["full"]["rms_r_t_error"] <= 0.5e-3


def test_feed_rate_per_burr_section(summary):
    sections = summary["full"]["sections"]
    assert len(summary["full"]["section_changes"]) >= 2
    assert len(sections) >= 2
    for s in sections:
        assert abs(s["feed_error_rel"]) <= 0.10, s


def test_fast_subsystem_controller_damps_the_vibration(summary):
    assert summary["fast_off"]["rms_tip_vibration"] >= 2.0 * summary["full"]["rms_tip_vibration"]


def test_trajectory_modification_holds_the_cutting_force(summary):
    assert summary["no_modification"]["rms_f_t_error"] >= 3.0 * summary["full"]["rms_f_t_error"]


def test_the_scenarios_acceptance_criteria_pass(out, summary):
    """The scenario's [expect] (the figures above, as bounds in the shipped file): all
    checked, none failed, as the JUnit report CI reads says."""
    root = ET.parse(out / "junit.xml").getroot()
    assert (root.get("failures"), root.get("errors")) == ("0", "0")
    cases = {(c.get("classname"), c.get("name")) for c in root.iter("testcase")}
    assert {("paper_simulation.full", k) for k in (
        "rms_lambda_error_rel", "tool_left_edge", "rms_f_t_error_rel", "rms_r_t_error",
        "n_sections", "max_feed_error_rel")} <= cases
    assert ("paper_simulation.fast_off", "rms_tip_vibration") in cases
    assert ("paper_simulation.no_modification", "rms_f_t_error") in cases
    assert len(cases) == 3 + 8                 # a run per variant, eight criteria
    js = json.loads((out / "paper_simulation.json").read_text())
    assert len(js["expect"]) == 8 and all(e["ok"] for e in js["expect"])


def profile_feeds(scenario, result) -> list[tuple[float, float, float]]:
    """(b1, mean feed, (f_td - b3) / b1) per burr section of the scenario's profile (its
    process parameters, not the b1 the process reports) that the tool is in for at least
    10 samples: from 0.5 s (``skip_after_change``) after it entered, and t >= t_from."""
    proc = ip.cell_from_scenario(scenario).process
    f_td = scenario.parameters["Trajectory"]["f_td"]
    t_from, skip = scenario.summary["t_from"], scenario.summary["skip_after_change"]
    t, r_t, feed = result["time"], result["Process.r_t"], result["Process.dr_t"]
    out = []
    for a, b, b1, expected in prm.feed_rates(proc, f_td):
        inside = (r_t >= a) & (r_t < b)
        if not inside.any():
            continue
        entered = t[np.argmax(inside)]
        m = inside & (t >= max(entered + skip if entered > t[0] else entered, t_from))
        if np.count_nonzero(m) >= 10:
            out.append((b1, float(np.mean(feed[m])), expected))
    return out


def test_feed_rate_per_burr_section_of_the_scenarios_profile(scenario, result, summary):
    """The feed the trajectory modification settles to where f_t = f_td = b1 |dr_t| + b3
    (eq. 2): (f_td - b3) / b1 with b1 = k_b A_b of the scenario's burr profile, within
    10 %; the sections as the summary found them, from the b1 the process reports, agree."""
    measured = profile_feeds(scenario, result)
    assert [b1 for b1, _, _ in measured] == [20.0, 40.0, 80.0]
    for b1, mean, expected in measured:
        assert abs(mean - expected) <= 0.10 * expected, (b1, mean, expected)
    sections = summary["full"]["sections"]
    assert [s["b1"] for s in sections] == [b1 for b1, _, _ in measured]
    for s, (b1, mean, expected) in zip(sections, measured):
        assert s["mean_feed"] == pytest.approx(mean, rel=1e-12)
        assert s["expected_feed"] == pytest.approx(expected, rel=1e-12)


def test_deviation_from_the_tight_tolerance_reference(scenario, result):
    """The co-simulation at the scenario's steps against ``bench/reference.py`` (the arm and
    the contact integrated by DOP853 at rtol 1e-10 between controller samples) over the
    whole 12 s: RMS(lambda - lambda_ref) = 0.24 % of lambda_d (target <= 1 %) and
    RMS(r_t - r_t_ref) = 0.052 mm, the README's figures."""
    ref = rf.simulate(ip.cell_from_scenario(scenario), scenario.stop_time)
    np.testing.assert_allclose(result["time"], ref["time"], rtol=0, atol=1e-12)
    lambda_d = scenario.parameters["Controller"]["lambda_d"]
    dev_lambda = np.sqrt(np.mean((result["Process.lambda"] - ref["lambda"]) ** 2))
    dev_r_t = np.sqrt(np.mean((result["Process.r_t"] - ref["r_t"]) ** 2))
    assert dev_lambda <= 0.01 * lambda_d
    assert round(100 * dev_lambda / lambda_d, 2) == 0.24, dev_lambda
    assert round(1e3 * dev_r_t, 3) == 0.052, dev_r_t
