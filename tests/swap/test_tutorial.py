"""docs/swap.md runs as written: its Python and TOML blocks are written to files and its
shell blocks run line by line with the `deburr` and `pythonfmu` of this environment (the
cut shortened to 4 s): the plain pythonfmu controller fits the Controller role (no error),
fmu-metadata completes it (`fmpy validate` then finds no problem), and one `[ablations]`
entry runs it beside the paper's controller. The figures it reaches are printed."""
from __future__ import annotations

import json
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "swap.md"
BIN = Path(sys.executable).parent


def blocks(lang: str) -> list[str]:
    return [b for lg, b in re.findall(r"```(\w+)\n(.*?)```", DOC.read_text(), re.S) if lg == lang]


def write_files(where: Path) -> None:
    """The page's Python and TOML blocks, each into the file its first line names."""
    for lang in ("python", "toml"):
        for body in blocks(lang):
            (where / body.splitlines()[0].lstrip("# ").strip()).write_text(body)


def build_tutorial_controller(where: Path) -> Path:
    """The page's pythonfmu slave built with `pythonfmu build`, as the page says."""
    write_files(where)
    subprocess.run([str(BIN / "pythonfmu"), "build", "-f", "pd_controller.py", "-d", str(where)],
                   cwd=where, check=True, capture_output=True)
    return where / "PDController.fmu"


#: the page's first command: the environment of the README's first command, activated
ACTIVATE = ". .venv/bin/activate"


def commands() -> list[str]:
    """The page's shell commands, one a line, after its first (:data:`ACTIVATE`), which
    :func:`sh` runs before each."""
    lines = [line for b in blocks("sh") for line in b.strip().splitlines()]
    assert lines[0] == ACTIVATE
    return lines[1:]


def sh(line: str, where: Path) -> subprocess.CompletedProcess:
    """One command of the page, run in ``where`` by a shell that first runs the page's
    ``. .venv/bin/activate`` (``where/.venv``: this environment), from a PATH without this
    environment's tools: the page's commands find them as it says."""
    args = shlex.split(line)
    if args[:2] == ["deburr", "simulate"]:
        # the tutorial's own scenario as written (the whole cut); the others shortened
        args += ([] if "pd_vs_paper" in line else ["--stop-time", "0.2"]) + ["--quiet"]
    path = os.pathsep.join(p for p in os.environ.get("PATH", "").split(os.pathsep)
                           if p and Path(p).resolve() != BIN.resolve())
    env = {k: v for k, v in os.environ.items() if k != "VIRTUAL_ENV"}
    if not (BIN / "activate").exists():        # not a venv: its tools first on the PATH
        env["PATH"] = f"{BIN}{os.pathsep}{path}"
        return subprocess.run(args, cwd=where, env=env, capture_output=True, text=True)
    env["PATH"] = path
    if not (where / ".venv").exists():
        (where / ".venv").symlink_to(BIN.parent)
    return subprocess.run(["bash", "-c", f'{ACTIVATE} && exec "$@"', "sh", *args], cwd=where,
                          env=env, capture_output=True, text=True)


def test_the_tutorial_runs_as_written(dist_system, tmp_path):
    write_files(tmp_path)
    (tmp_path / "dist").symlink_to(dist_system)           # what `deburr build` made
    (tmp_path / "scenarios").symlink_to(ROOT / "scenarios")
    # the FMI 2.0 controller's commands (the FMI 3.0 ones: test_fmi3_controller.py)
    build, check, complete, run, run_paper = commands()[:5]
    assert sh(build, tmp_path).returncode == 0
    fmu = tmp_path / "PDController.fmu"
    assert validate_fmu(str(fmu)) != []                   # pythonfmu writes no InitialUnknowns
    r = sh(check, tmp_path)
    assert r.returncode == 0, r.stderr
    assert "0 error(s)" in r.stdout and "tau[1]: no unit declared (the role's is N.m)" in r.stdout
    # the plain FMU runs too, its unknown units connected with one warning each
    r = sh(run_paper, tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stderr.count("Controller.tau[1] declares no unit") == 1
    # named after its swap, as the page says
    assert (tmp_path / "results" / "paper_simulation+Controller=PDController.csv").exists()
    assert not (tmp_path / "results" / "paper_simulation.csv").exists()
    # its ablation fast_off sets a parameter the PD controller lacks: skipped, as the page says
    assert "deburr: note: [ablations.fast_off] skipped: it sets Controller.fast_enabled" \
        in r.stderr
    assert sh(complete, tmp_path).returncode == 0
    assert validate_fmu(str(fmu)) == []
    r = sh(check, tmp_path)
    assert r.returncode == 0 and "no unit declared" not in r.stdout
    r = sh(run, tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stderr.count("has no parameter K_p, K_r, T") == 1     # listed once, not applied
    assert "declares no unit" not in r.stderr
    res = tmp_path / "results"
    summary = json.loads((res / "pd_vs_paper.json").read_text())["variants"]
    full, pd = summary["full"], summary["pd"]
    assert pd["components"] == {"Controller": str(fmu.resolve())} and full["components"] == {}
    assert (res / "pd_vs_paper_ablations.png").stat().st_size > 0
    figures = {k: {f: v[f] for f in ("rms_lambda_error", "rms_f_t_error", "rms_r_t_error",
                                      "rms_tip_vibration", "tool_left_edge")}
               for k, v in summary.items()}
    print("tutorial figures (t >= 1 s of 12 s):", json.dumps(figures))
    # the PD/PI controller completes the cut: on the edge, every burr section at its feed
    # (f_td - b3) / b1 within 10 %
    for v in (full, pd):
        assert not v["tool_left_edge"]
        assert v["n_sections"] == 3
        assert [round(s["expected_feed"], 6) for s in v["sections"]] == [0.02, 0.01, 0.005]
        assert max(abs(s["feed_error_rel"]) for s in v["sections"]) < 0.10
