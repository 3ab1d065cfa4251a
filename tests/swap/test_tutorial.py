"""docs/swap.md runs as written: its controller (a plain pythonfmu slave) is built with
`pythonfmu build`, checked against the Controller's contract, completed by fmu-metadata
(then `fmpy validate` finds no problem) and, plain, run beside the paper's controller through its
own scenario's one `[ablations]` entry (4 s of the cut instead of 12 s)."""
from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

from fmpy.validation import validate_fmu

from orchestration.cli import main

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "swap.md"


def blocks(lang: str) -> list[str]:
    return [b for lg, b in re.findall(r"```(\w+)\n(.*?)```", DOC.read_text(), re.S) if lg == lang]


def build_tutorial_controller(where: Path) -> Path:
    """The page's pythonfmu slave built with `pythonfmu build`, as the page says."""
    (src,) = blocks("python")
    name = src.splitlines()[0].lstrip("# ").strip()
    (where / name).write_text(src)
    pythonfmu = Path(sys.executable).with_name("pythonfmu")
    subprocess.run([str(pythonfmu), "build", "-f", name, "-d", str(where)], cwd=where,
                   check=True, capture_output=True)
    return where / "PDController.fmu"


def test_the_tutorial_runs_as_written(dist_system, tmp_path, capsys):
    fmu = build_tutorial_controller(tmp_path)
    # the plain FMU fits the role: no error, warnings for its undeclared units
    assert main(["check-interface", "--role", "Controller", str(fmu),
                 "--dist", str(dist_system)]) == 0
    out = capsys.readouterr().out
    assert "0 error(s)" in out and "tau[1]: no unit declared (the role's is N.m)" in out
    # fmu-metadata declares what pythonfmu does not: fmpy validate then finds no problem
    # (on a copy: the run below takes the plain FMU, as a user who skips this step would)
    completed = tmp_path / "completed" / "PDController.fmu"
    completed.parent.mkdir()
    completed.write_bytes(fmu.read_bytes())
    assert validate_fmu(str(completed)) != []
    assert main(["fmu-metadata", "--role", "Controller", str(completed),
                 "--dist", str(dist_system)]) == 0
    assert validate_fmu(str(completed)) == []
    assert main(["check-interface", "--role", "Controller", str(completed),
                 "--dist", str(dist_system)]) == 0
    assert "no unit declared" not in capsys.readouterr().out
    # the page's scenario: the paper's controller and the PD controller in one run
    (scenario,) = blocks("toml")
    (tmp_path / "pd_vs_paper.toml").write_text(scenario)
    capsys.readouterr()
    assert main(["simulate", str(tmp_path / "pd_vs_paper.toml"), "--out", str(tmp_path / "res"),
                 "--dist", str(dist_system), "--quiet", "--stop-time", "4"]) == 0
    err = capsys.readouterr().err
    assert err.count("has no parameter K_p, K_r, T") == 1      # listed once, not applied
    assert err.count("Controller.tau[1] declares no unit") == 1   # connected, warned once
    summary = json.loads((tmp_path / "res" / "pd_vs_paper.json").read_text())["variants"]
    full, pd = summary["full"], summary["pd"]
    assert pd["components"] == {"Controller": str(fmu.resolve())} and full["components"] == {}
    assert (tmp_path / "res" / "pd_vs_paper_ablations.png").stat().st_size > 0
    figures = {k: {f: v[f] for f in ("rms_lambda_error", "rms_f_t_error", "rms_r_t_error",
                                      "rms_tip_vibration", "tool_left_edge")}
               for k, v in summary.items()}
    print("tutorial figures (t >= 2 s of 4 s):", json.dumps(figures))
    # the PD controller holds contact at the desired force, worse than the paper's
    assert not pd["tool_left_edge"]
    assert pd["rms_lambda_error"] < 0.1 * pd["lambda_d"]
    assert pd["rms_lambda_error"] > full["rms_lambda_error"]
