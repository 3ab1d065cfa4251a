"""`deburr check-interface --role`: the parameters it says an FMU lacks are those a
scenario could set, never our calculated parameters."""
from __future__ import annotations

from orchestration.cli.main import main

from tests.native.test_interface_check import altered


def test_calculated_parameters_are_not_among_the_parameters_it_lacks(dist, tmp_path, capsys):
    ours = dist / "fmus" / "Controller.fmu"
    mine = altered(ours, tmp_path / "Mine.fmu", [(r'name="K_r"', 'name="K_r2"'),
                                                 (r'name="lyapunov_margin"', 'name="margin"')])
    assert main(["check-interface", "--role", "Controller", str(mine), "--dist", str(dist)]) == 0
    out = capsys.readouterr().out.splitlines()
    lacks = [x for x in out if x.startswith("info: parameters of our Controller it lacks")]
    assert lacks == ["info: parameters of our Controller it lacks (a value set for one is not "
                     "applied): K_r"]
    assert "lyapunov_margin" not in "\n".join(out)
