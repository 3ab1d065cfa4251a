"""Bad scenario files and command lines: refused before anything runs, exit code 2, one
line naming the file, the key and what is wrong, no traceback, nothing written."""
from __future__ import annotations

import pytest
from fault_helpers import write_scenario

PAPER = """
[master]
coupling_divisor = 10
[start]
r_t = -0.08
[Process]
L = 0.85
[Controller]
L = 0.85
"""

# (case id, scenario text, expected parts of the message)
CASES = [
    ("not_toml", "name = \n[experiment", ["is not valid TOML"]),
    ("unknown_top_key", "colour = 'red'", ["unknown key(s) ['colour']"]),
    ("unknown_experiment_key", "[experiment]\nstop = 1.0", ["[experiment] stop: unknown key"]),
    ("unknown_master_key", "[master]\nsolver = 'rk45'", ["[master] solver: unknown key"]),
    ("wrong_type_stop_time", "[experiment]\nstop_time = 'ten'",
     ["[experiment] stop_time = 'ten' has the wrong type: expected float"]),
    ("wrong_type_parameter", "[Plant]\nl1 = 'long'",
     ["[Plant] l1 = 'long' has the wrong type: expected a number in m"]),
    ("wrong_type_table", "Plant = 3", ["Plant must be a table of parameter values"]),
    ("unknown_component", "[Robot]\nl1 = 0.5", ["unknown key(s) ['Robot']", "component name"]),
    ("unknown_parameter", "[Plant]\nlength = 0.5", ["[Plant] length: Plant has no parameter 'length'"]),
    ("unknown_ablation_parameter", "[ablations.x]\n'Controller.speed' = 1",
     ["[ablations.x] 'Controller.speed': Controller has no parameter 'speed'"]),
    ("wrong_unit", "[Plant]\nl1 = {value = 0.5, unit = 's'}",
     ["[Plant] l1: unit 's' is not the parameter's unit 'm'"]),
    ("negative_stiffness", "[Process]\nk_e = -2.0e4",
     ["[Process] k_e: parameter k_e = -20000.0 N/m is out of range: it must be > 0.0"]),
    ("zero_length", "[Plant]\nl1 = 0.0",
     ["[Plant] l1: parameter l1 = 0.0 m is out of range: it must be > 0.0"]),
    ("zero_length_in_mm", "[Plant]\nl2 = {value = 0, unit = 'mm'}",
     ["[Plant] l2: parameter l2 = 0.0 m is out of range: it must be > 0.0"]),
    ("sample_period_zero", "[Controller]\nT = 0.0", ["[Controller] T: parameter T = 0.0 s is out of range"]),
    ("sample_period_negative", "[Trajectory]\nT = -0.001", ["[Trajectory] T: parameter T = -0.001 s is out of range"]),
    ("lambda_d_negative", "[Controller]\nlambda_d = -1.0",
     ["[Controller] lambda_d: parameter lambda_d = -1.0 N is out of range"]),
    ("stop_time_zero", "[experiment]\nstop_time = 0.0", ["[experiment] stop_time = 0.0 s must be > 0"]),
    ("stop_time_nan", "[experiment]\nstop_time = nan", ["[experiment] stop_time = nan is not a finite number"]),
    ("unknown_algorithm", "[master]\nalgorithm = 'euler'",
     ["[master] algorithm = 'euler': must be 'gauss-seidel' or 'jacobi'"]),
    ("step_timeout_negative", "[master]\nstep_timeout = -1.0", ["[master] step_timeout = -1.0 s must be > 0"]),
    ("edge_out_of_reach", PAPER.replace("L = 0.85", "L = 1.5"),
     ["[start] the edge point (1.5, -0.08) m", "is out of reach of the arm (l1 + l2 = 1.2 m)"]),
    ("edge_out_of_reach_short_arm", PAPER + "[Plant]\nl1 = 0.2\nl2 = 0.2\n",
     ["is out of reach of the arm (l1 + l2 = 0.4 m)"]),
    ("elbow_invalid", PAPER.replace("r_t = -0.08", "r_t = -0.08\nelbow = 0"),
     ["[start] elbow = 0 must be 1 or -1"]),
]


@pytest.mark.parametrize("text,expect", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_scenario_is_refused(tmp_path, cli, dist_system, text, expect):
    sc = tmp_path / "bad.toml"
    sc.write_text(text + "\n")
    out = tmp_path / "out"
    code, stdout, err = cli("simulate", sc, "--dist", dist_system, "--out", out, "--quiet")
    assert code == 2, err
    assert err.startswith("deburr: error: ") and err.count("\n") == 1, err
    for part in expect:
        assert part in err, err
    assert not out.exists()          # refused before anything is written


def test_missing_scenario_file(tmp_path, cli, dist_system):
    code, _, err = cli("simulate", tmp_path / "nope.toml", "--dist", dist_system, "--out", tmp_path / "o")
    assert code == 2
    assert err == f"deburr: error: scenario file {tmp_path / 'nope.toml'} does not exist\n"


def test_scenario_that_is_not_text(tmp_path, cli, dist_system):
    sc = tmp_path / "binary.toml"
    sc.write_bytes(b"\xff\xfe\x00\x01 binary")
    code, _, err = cli("simulate", sc, "--dist", dist_system, "--out", tmp_path / "o")
    assert code == 2 and "is not a text file" in err


@pytest.mark.parametrize("setting,expect", [
    ("Robot.l1=0.5", "--set 'Robot.l1': unknown component 'Robot'"),
    ("Plant.reach=1", "--set 'Plant.reach': Plant has no parameter 'reach'"),
    ("Plant.l1", "--set 'Plant.l1': expected Component.parameter=value"),
    ("Controller.lambda_d=-2", "--set Controller.lambda_d: parameter lambda_d = -2 N is out of range"),
    ("Plant.l1=fast", "--set Plant.l1 = 'fast' has the wrong type: expected a number in m"),
], ids=["unknown_component", "unknown_parameter", "no_value", "out_of_range", "wrong_type"])
def test_bad_override_is_refused(tmp_path, cli, dist_system, setting, expect):
    from orchestration.ssp.cell import PAPER_SCENARIO
    code, _, err = cli("simulate", PAPER_SCENARIO, "--dist", dist_system, "--out", tmp_path / "o",
                       "--set", setting)
    assert code == 2 and expect in err, err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("args,expect", [
    (["--stop-time", "-1"], "--stop-time -1.0: must be a finite time > 0"),
    (["--stop-time", "inf"], "--stop-time inf: must be a finite time > 0"),
    (["--step-timeout", "-3"], "--step-timeout -3.0: must be >= 0 s"),
], ids=["stop_time_negative", "stop_time_inf", "step_timeout_negative"])
def test_bad_command_line_values(tmp_path, cli, dist_system, args, expect):
    from orchestration.ssp.cell import PAPER_SCENARIO
    code, _, err = cli("simulate", PAPER_SCENARIO, "--dist", dist_system, "--out", tmp_path / "o", *args)
    assert code == 2 and expect in err, err


def test_usage_error_exits_2_without_traceback(capsys):
    from orchestration.cli.main import main
    with pytest.raises(SystemExit) as exc:
        main(["simulate"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "the following arguments are required: scenario" in err and "Traceback" not in err


def test_sample_periods_that_differ(tmp_path, cli, dist_system):
    sc = write_scenario(tmp_path / "t.toml", "[Controller]\nT = 0.004\n[Trajectory]\nT = 0.002")
    code, _, err = cli("simulate", sc, "--dist", dist_system, "--out", tmp_path / "o")
    assert code == 2
    assert "Controller.T = 0.004 s and Trajectory.T = 0.002 s differ" in err


def test_debug_shows_the_traceback(tmp_path, dist_system):
    """--debug: the exception propagates (the traceback is for developers)."""
    from orchestration.cli.main import main
    from orchestration.scenario.scenario import ScenarioError
    sc = write_scenario(tmp_path / "bad.toml", "[Plant]\nl1 = 0.0")
    with pytest.raises(ScenarioError, match="l1 = 0.0 m is out of range"):
        main(["--debug", "simulate", str(sc), "--dist", str(dist_system), "--out", str(tmp_path / "o")])
