"""Another FMU in a role: `--use`, `[components]`, ablation components, `deburr system`;
values it lacks not applied (errors with --strict), its own min/max checked; units as FMI
means them; role contracts (our FMUs fit their roles with no error and no warning)."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from orchestration.cli.main import main
from orchestration.ssp.ssd import read_ssp
from orchestration.ssp.wiring import Var, check_system, unit_problem
from orchestration.validate import interface

from tests.native.test_interface_check import altered

ROLES = ("Plant", "Process", "Trajectory", "Controller")
PAPER = Path(__file__).resolve().parents[2] / "scenarios" / "paper_simulation.toml"


def simulate(dist, out, *extra):
    return main(["simulate", str(PAPER), "--out", str(out), "--dist", str(dist), "--quiet",
                 "--no-ablations", "--stop-time", "0.1", *extra])


@pytest.mark.parametrize("role, fmu", [(r, f"{r}.fmu") for r in ROLES]
                         + [("Process", "ProcessNative.fmu"), ("Trajectory", "TrajectoryNative.fmu")])
def test_our_fmus_fit_their_roles(dist, role, fmu):
    if not (dist / "fmus" / fmu).exists():
        pytest.skip(f"{fmu} not built (no C compiler)")
    found = interface.check_role(role, dist / "fmus" / fmu, dist / "fmus" / f"{role}.fmu")
    assert (found.errors, found.warnings, found.info) == ([], [], [])


def test_role_check_sorts_findings(dist, tmp_path, capsys):
    ours = dist / "fmus" / "Controller.fmu"
    bad = altered(ours, tmp_path / "Bad.fmu", [
        (r'name="tau\[1\]"', 'name="torque[1]"'),
        (r'(name="r_td" [^>]*>\s*<Real[^>]*) unit="m"', r'\1 unit="mm"'),
        (r'(name="lambda" [^>]*>\s*<Real[^>]*) unit="N"', r'\1'),
        (r'name="K_r"', 'name="K_r2"')])
    found = interface.check_role("Controller", bad, ours)
    assert "output tau[1] [N.m]: missing (the system connects it)" in found.errors
    assert "r_td: unit mm in Bad.fmu, m in our Controller" in found.errors
    assert found.warnings[0] == "lambda: no unit declared (the role's is N): connected unchecked"
    assert any(w.startswith("diagnostic outputs missing") for w in found.warnings) is False
    assert "parameters of our Controller it lacks (a value set for one is not applied): K_r" \
        in found.info
    assert "variables of its own: K_r2, torque[1]" in found.info
    assert main(["check-interface", "--role", "Controller", str(bad), "--dist", str(dist)]) == 3
    # without the errors: a warning and information only, exit code 0
    warn = altered(ours, tmp_path / "Warn.fmu",
                   [(r'(name="lambda" [^>]*>\s*<Real[^>]*) unit="N"', r'\1')])
    assert main(["check-interface", "--role", "Controller", str(warn), "--dist", str(dist)]) == 0
    assert main(["check-interface", str(ours), str(warn)]) == 0
    assert "warning: lambda: unit N in Controller.fmu, no unit in Warn.fmu" in capsys.readouterr().out


def test_units_as_fmi_means_them():
    def v(unit):
        return Var("x", 0, "Real", "output", "continuous", unit, None)
    assert unit_problem(v(None), v("m")) is None and unit_problem(v("m"), v(None)) is None
    assert unit_problem(v("m"), v("m")) is None
    assert unit_problem(v("mm"), v("m")) == \
        "units differ (mm -> m; 1 mm = 0.001 m, and the master converts no units)"
    assert unit_problem(v("N"), v("m")) == "units differ (N -> m)"
    assert unit_problem(v("1"), v("m")) == "units differ (1 -> m)"


def test_use_our_own_controller_again_changes_nothing(dist_system, tmp_path):
    # the swap machinery is transparent: our Controller swapped in equals the plain run
    copy = tmp_path / "Copy.fmu"
    copy.write_bytes((dist_system / "fmus" / "Controller.fmu").read_bytes())
    assert simulate(dist_system, tmp_path / "a") == 0
    # a value with a unit for a swapped role: converted to the unit its FMU declares
    assert simulate(dist_system, tmp_path / "b", "--use", f"Controller={copy}",
                    "--set", 'Controller.L={value = 850, unit = "mm"}') == 0
    assert (tmp_path / "a" / "paper_simulation.csv").read_bytes() == \
        (tmp_path / "b" / "paper_simulation+Controller=Copy.csv").read_bytes()


def test_values_it_lacks_are_not_applied_or_errors_with_strict(dist_system, tmp_path, capsys):
    other = altered(dist_system / "fmus" / "Controller.fmu", tmp_path / "Other.fmu",
                    [(r'name="K_r"', 'name="K_r2"')])
    assert simulate(dist_system, tmp_path / "a", "--use", f"Controller={other}") == 0
    err = capsys.readouterr().err
    assert err.count("Controller (Other.fmu) has no parameter K_r: not applied") == 1
    assert simulate(dist_system, tmp_path / "b", "--use", f"Controller={other}", "--strict") == 2
    assert "--strict: Controller (Other.fmu) has no parameter K_r" in capsys.readouterr().err


def test_its_own_range_is_checked(dist_system, tmp_path, capsys):
    other = altered(dist_system / "fmus" / "Controller.fmu", tmp_path / "Ranged.fmu",
                    [(r'(name="lambda_d" [^>]*>\s*<Real)', r'\1 max="1.5"')])
    assert simulate(dist_system, tmp_path / "a", "--use", f"Controller={other}") == 2
    assert "Controller.lambda_d = 2.0 N is above the FMU's max = 1.5" in capsys.readouterr().err


def test_components_table_relative_to_the_scenario_and_system_command(dist_system, tmp_path,
                                                                        capsys):
    sub = tmp_path / "mine"
    sub.mkdir()
    other = altered(dist_system / "fmus" / "Controller.fmu", sub / "Mine.fmu",
                    [(r'name="K_r"', 'name="K_r2"')])
    text = PAPER.read_text().split("[ablations")[0]
    (sub / "s.toml").write_text(text + '\n[components]\nController = "Mine.fmu"\n')
    assert main(["simulate", str(sub / "s.toml"), "--out", str(tmp_path / "r"), "--dist",
                 str(dist_system), "--quiet", "--stop-time", "0.1"]) == 0
    assert "Controller (Mine.fmu) has no parameter K_r" in capsys.readouterr().err
    assert main(["system", "--use", f"Controller={other}", "-o", str(tmp_path / "M.ssp"),
                 "--dist", str(dist_system)]) == 0
    spec = read_ssp(tmp_path / "M.ssp", tmp_path / "x")
    assert check_system(spec) == []
    assert "K_r" not in spec.component("Controller").parameters
    assert (tmp_path / "x" / "resources" / "Controller.fmu").read_bytes() == other.read_bytes()


@pytest.mark.parametrize("use, message", [
    ("Robot=x.fmu", "--use Robot: unknown role"),
    ("Controller=nowhere.fmu", "no such file"),
    ("Controller", "expected Role=path/to/file.fmu"),
])
def test_bad_use_is_one_line(dist_system, tmp_path, capsys, use, message):
    assert simulate(dist_system, tmp_path, "--use", use) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_figures_of_a_controller_without_lambda_d(dist_system, tmp_path, capsys):
    # the summary's desired force is then the scenario's value (the task, not the FMU's)
    other = altered(dist_system / "fmus" / "Controller.fmu", tmp_path / "NoLd.fmu",
                    [(r'name="lambda_d"', 'name="f_desired"')])
    text = PAPER.read_text().split("[ablations")[0].replace("lambda_d = 2.0", "lambda_d = 1.5")
    (tmp_path / "s.toml").write_text(text)
    assert main(["simulate", str(tmp_path / "s.toml"), "--out", str(tmp_path / "r"), "--dist",
                 str(dist_system), "--quiet", "--stop-time", "0.1", "--use",
                 f"Controller={other}"]) == 0
    assert "lambda_d" in capsys.readouterr().err.split("has no parameter")[1].split("\n")[0]
    full = json.loads((tmp_path / "r" / "paper_simulation+Controller=NoLd.json").read_text())
    assert full["variants"]["full"]["lambda_d"] == 1.5
