"""Where a scenario's system file is found, what a missing one says, and --set reaching
every section of a scenario."""
from __future__ import annotations

import shutil

import pytest

from orchestration.cli.main import main
from orchestration.scenario.scenario import ScenarioError, load
from orchestration.ssp.cell import PAPER_SCENARIO


def _run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return code, out, err


def _short(tmp_path, system=None):
    text = PAPER_SCENARIO.read_text().split("# Acceptance criteria")[0]
    if system is not None:
        text = f'system = "{system}"\n' + text
    sc = tmp_path / "scen" / "s.toml"
    sc.parent.mkdir(exist_ok=True)
    sc.write_text(text)
    return sc


def test_a_system_beside_the_scenario_is_found_there(tmp_path, dist_system, capsys):
    sc = _short(tmp_path, "Mine.ssp")
    shutil.copy(dist_system / "DeburringSystem.ssp", sc.parent / "Mine.ssp")
    code, out, err = _run(capsys, "simulate", sc, "--dist", tmp_path / "no_dist",
                          "--out", tmp_path / "out", "--quiet", "--stop-time", "0.05")
    assert code == 0, err
    assert (tmp_path / "out" / "paper_simulation.csv").exists()


def test_the_built_system_is_found_in_dist(tmp_path, dist_system, capsys):
    for system in ("DeburringSystem.ssp", "dist:DeburringSystem.ssp"):
        code, _, err = _run(capsys, "simulate", _short(tmp_path, system), "--dist", dist_system,
                            "--out", tmp_path / "out", "--quiet", "--stop-time", "0.05")
        assert code == 0, (system, err)


@pytest.mark.parametrize("system, build_hint", [
    ("Mine.ssp", False), ("dist:Mine.ssp", False),
    ("DeburringSystemNative.ssp", True), ("dist:DeburringSystem.ssp", True)])
def test_a_missing_system_file(tmp_path, capsys, system, build_hint):
    code, _, err = _run(capsys, "simulate", _short(tmp_path, system), "--dist",
                        tmp_path / "empty", "--out", tmp_path / "out", "--quiet")
    assert code == 2
    name = system.removeprefix("dist:")
    assert err.startswith(f"deburr: error: system file {tmp_path / 'empty' / name} not found")
    assert ("run `deburr build` first" in err) == build_hint
    if not build_hint and not system.startswith("dist:"):
        assert str(tmp_path / "scen") in err           # where it was looked for, too


def test_set_reaches_every_section():
    sc = load(PAPER_SCENARIO, ["start.r_n=-0.002", 'master.algorithm="jacobi"',
                               "experiment.stop_time=3", "summary.t_from=1",
                               "master.coupling_divisor=10", 'description="x"'])
    ref = load(PAPER_SCENARIO)
    assert sc.start["r_n"] == -0.002 and sc.algorithm == "jacobi" and sc.stop_time == 3.0
    assert sc.summary["t_from"] == 1.0 and sc.coupling_divisor == 10 and sc.description == "x"
    # the start pose follows: the joint angles of the point 2 mm off the edge
    assert sc.parameters["Plant"]["q_r0_1"] != ref.parameters["Plant"]["q_r0_1"]


@pytest.mark.parametrize("setting, message", [
    ("master.algoritm=1", "[master] algoritm: unknown key; known: ['algorithm', "
                          "'coupling_divisor', 'loop', 'output_divisor', 'step_timeout'] (did you mean "
                          "'algorithm'?)"),
    ("start.r_n='far'", "[start] r_n = 'far' has the wrong type: expected float"),
    ("Controller.k_p=1", "--set 'Controller.k_p': Controller has no parameter 'k_p' "
                         "(did you mean 'K_p'?)"),
    ("Controler.K_p=1", "unknown component 'Controler'; known: ['Controller', 'Plant', "
                        "'Process', 'Sensors', 'Trajectory'] (did you mean 'Controller'?)"),
])
def test_set_is_checked_like_the_file(setting, message):
    with pytest.raises(ScenarioError) as exc:
        load(PAPER_SCENARIO, [setting])
    assert message in str(exc.value)
