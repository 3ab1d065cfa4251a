"""Acceptance criteria of a scenario ([expect]): parsed and checked as stated, a failed one
gives exit code 6 and a JUnit report with that failure, and the figures a criterion can
name are the summary's."""
from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest

from orchestration.analysis import figures as report
from orchestration.scenario import expect
from orchestration.scenario.scenario import ScenarioError, parse
from orchestration.ssp.cell import PAPER_SCENARIO


def _scenario(text_expect: str, ablations: str = ""):
    import tomllib
    return parse(tomllib.loads(text_expect + ablations), "s")


def test_bounds_equalities_and_relative_bounds():
    sc = _scenario('[expect]\nrms_lambda_error_rel = {max = 0.02}\ntool_left_edge = false\n'
                   'n_sections = 3\n',
                   '[ablations.off]\n"Controller.fast_enabled" = 0\n'
                   '[ablations.off.expect]\nrms_tip_vibration = {min = 2.0, relative_to = "full"}\n')
    full = {"status": "ok", "rms_lambda_error_rel": 0.012, "tool_left_edge": False,
            "n_sections": 3, "rms_tip_vibration": 1.0e-5}
    off = {"status": "ok", "rms_tip_vibration": 2.5e-5}
    got = expect.check(sc, {"full": full, "off": off})
    assert [(o.variant, o.criterion.key, o.ok) for o in got] == [
        ("full", "rms_lambda_error_rel", True), ("full", "tool_left_edge", True),
        ("full", "n_sections", True), ("off", "rms_tip_vibration", True)]
    assert got[3].lo == pytest.approx(2.0e-5) and got[3].hi is None
    # each bound broken in turn
    bad = expect.check(sc, {"full": {**full, "rms_lambda_error_rel": 0.0201,
                                     "tool_left_edge": True, "n_sections": 2},
                            "off": {**off, "rms_tip_vibration": 1.9e-5}})
    assert [o.ok for o in bad] == [False, False, False, False]
    assert bad[0].line() == "FAILED full.rms_lambda_error_rel = 0.0201 (<= 0.02)"
    assert bad[3].text() == "off.rms_tip_vibration = 1.9e-05 (>= 2 x full = 2e-05)"
    # a figure not measured (null in the JSON) or a failed variant fails its criteria
    nan = expect.check(sc, {"full": {**full, "rms_lambda_error_rel": None},
                            "off": {"status": "failed", "message": "x"}})
    assert [o.ok for o in nan] == [False, True, True, False]
    assert nan[0].reason == "not measured" and nan[3].reason == "the variant failed"
    # a variant that did not run (--no-ablations): its criteria are not checked
    assert len(expect.check(sc, {"full": full})) == 3
    # 1 is not false
    assert not expect.check(_scenario("[expect]\ntool_left_edge = false\n"),
                            {"full": {"status": "ok", "tool_left_edge": 0}})[0].ok


@pytest.mark.parametrize("text, message", [
    ("[expect]\nrms_lamda_error = {max = 1}\n",
     "[expect] rms_lamda_error: no such figure; known: ["),
    ("[expect]\nrms_lambda_error = {maximum = 1}\n", "[expect] rms_lambda_error = {'maximum': 1}: expected"),
    ("[expect]\nrms_lambda_error = {max = 'big'}\n", "[expect] rms_lambda_error: max = 'big' is not"),
    ("[expect]\nrms_lambda_error = {min = 2, max = 1}\n", "min = 2 > max = 1"),
    ("[expect]\nrms_lambda_error = {max = 2, relative_to = 'fast_of'}\n",
     "[expect] rms_lambda_error: relative_to = 'fast_of' is not a variant of the run"),
])
def test_bad_criteria_are_refused_with_the_key(text, message):
    with pytest.raises(ScenarioError) as exc:
        _scenario(text)
    assert message in str(exc.value)
    if "rms_lamda_error" in text:
        assert str(exc.value).endswith("(did you mean 'rms_lambda_error'?)")


def test_the_figures_a_criterion_names_are_the_summarys():
    n = 2000
    t = np.arange(n) / 300.0
    cols = ["Process.lambda", "Process.f_t", "Process.b1", "Process.r_t", "Trajectory.r_td",
            "Plant.tip_deflection[1]", "Plant.tip_deflection[2]", "Process.in_contact",
            "Controller.tau[1]", "Controller.tau[2]", "Process.dr_t"]
    res = np.zeros(n, dtype=[("time", float)] + [(c, float) for c in cols])
    res["time"] = t
    res["Process.in_contact"] = 1.0
    res["Process.b1"] = np.where(t < 3.0, 20.0, 40.0)
    # a contour edge: the figures per segment too
    from pathlib import Path
    from orchestration.edge import section
    edge = section.make({"polyline": [[0.0, 0.0], [0.0, 1.0]], "material": "right"},
                        Path("."), {})
    s = report.summarize(res, 2.0, 0.5, 0.1, edge=edge)
    scalars = {k for k, v in s.items() if isinstance(v, (bool, int, float))}
    assert set(expect.FIGURES) == scalars - {"t_from", "lambda_d", "f_td", "b3"}


def _failing_scenario(tmp_path):
    text = PAPER_SCENARIO.read_text().split("# Acceptance criteria")[0]
    assert "stop_time = 12.0\n" in text
    text = text.replace("stop_time = 12.0\n", "stop_time = 0.3\n")
    sc = tmp_path / "strict.toml"
    sc.write_text(text + "[expect]\ntool_left_edge = false\n"
                  "rms_lambda_error_rel = {max = 1e-9}\n")
    return sc


def test_a_failed_criterion_exits_6_with_a_junit_failure(tmp_path, dist_system, capsys):
    from orchestration.cli.main import main
    junit = tmp_path / "report" / "junit.xml"
    code = main(["simulate", str(_failing_scenario(tmp_path)), "--dist", str(dist_system),
                 "--out", str(tmp_path / "out"), "--quiet", "--junit", str(junit)])
    out, err = capsys.readouterr()
    assert code == 6, err
    assert "    ok full.tool_left_edge = false (== false)" in out.splitlines()
    assert any(x.startswith("FAILED full.rms_lambda_error_rel = ") and x.endswith("(<= 1e-09)")
               for x in out.splitlines())
    assert err.splitlines()[-1].startswith("deburr: error: 1 of 2 acceptance criteria failed: "
                                           "full.rms_lambda_error_rel = ")
    root = ET.parse(junit).getroot()
    suite = root.find("testsuite")
    assert suite.get("name") == "paper_simulation"
    assert (root.get("failures"), root.get("errors"), root.get("tests")) == ("1", "0", "3")
    failed = [c for c in suite.iter("testcase") if c.find("failure") is not None]
    assert [(c.get("classname"), c.get("name")) for c in failed] == \
        [("paper_simulation.full", "rms_lambda_error_rel")]


def test_a_shortened_run_does_not_check_the_criteria(tmp_path, dist_system, capsys):
    """--stop-time before the scenario's: a quick look, not the run the criteria are about."""
    from orchestration.cli.main import main
    sc = _failing_scenario(tmp_path)
    sc.write_text(sc.read_text().replace("stop_time = 0.3\n", "stop_time = 12.0\n"))
    code = main(["simulate", str(sc), "--dist", str(dist_system), "--out", str(tmp_path / "o"),
                 "--quiet", "--stop-time", "0.3"])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert "       [expect] not checked: the run stops at 0.3 s, before the scenario's stop " \
           "time 12 s" in out.splitlines()
    assert "FAILED" not in out and "[expect]" not in err
