"""A study's cases against ``deburr simulate --set`` with the same values: the PD
controller of docs/swap.md in the Controller role by the scenario's ``[components]`` (the
cases' ids), a parameter of its own varied; a run shorter than twice ``[summary] t_from``, measured over the window of
``deburr simulate``."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from orchestration.cli import main as cli
from orchestration.sweep import cases as C
from orchestration.sweep import results as R
from orchestration.sweep import run as command
from orchestration.sweep import study as S
from tests.swap.test_tutorial import build_tutorial_controller

from .conftest import ROOT, write_study


@pytest.fixture(scope="module")
def pd(tmp_path_factory) -> Path:
    """The PD controller of docs/swap.md, built with pythonfmu."""
    return build_tutorial_controller(tmp_path_factory.mktemp("pd"))


def _swapped(base: Path, pd: Path) -> Path:
    """The base scenario with the PD controller in the Controller role (``[components]``)."""
    p = base.with_name("swapped.toml")
    p.write_text(base.read_text().split("[ablations")[0]
                 + f'\n[components]\nController = "{pd}"\n')
    return p


def _simulate(scenario: Path, out: Path, dist: Path, stop: str, *extra) -> tuple[dict, bytes]:
    """``deburr simulate`` of one case: its figures and its CSV."""
    assert cli.main(["simulate", str(scenario), "--out", str(out), "--dist", str(dist),
                     "--no-ablations", "--quiet", "--stop-time", stop, *extra]) == 0
    name = json.loads(next(out.glob("*.json")).read_text())
    return name["variants"]["full"], next(out.glob("*.csv")).read_bytes()


def _same_as_simulate(out: Path, row: dict, full: dict, csv: bytes | None = None) -> None:
    """The case's figures are ``deburr simulate``'s, bit for bit (JSON floats are exact)."""
    assert row["status"] == "ok", row["message"]
    summary = json.loads((out / "cases" / f"{row['case']}.json").read_text())["summary"]
    assert summary and set(summary) <= set(full)
    for k, v in summary.items():
        assert full[k] == v, k
    if csv is not None:
        assert (out / "cases" / f"{row['case']}.csv").read_bytes() == csv


def test_case_ids_of_a_swapped_controller(tmp_path, base, pd):
    fmu = tmp_path / "PD.fmu"
    fmu.write_bytes(pd.read_bytes())
    p = write_study(tmp_path, '[grid]\n"Controller.L" = [0.85, 0.851]\n',
                    scenario=_swapped(base, fmu).name)
    cases = C.expand(S.load(p), "0" * 64)
    assert len({c.id for c in cases}) == 2
    assert C.settings(cases[0].scenario)["components"] == {"Controller": str(fmu.resolve())}
    # another FMU at the same path: other cases (a resumed study does not reuse their results)
    fmu.write_bytes(pd.read_bytes() + b"\0")
    assert not {c.id for c in C.expand(S.load(p), "0" * 64)} & {c.id for c in cases}


def test_study_of_a_swapped_controller_equals_simulate(tmp_path, base, pd, dist_system,
                                                       cluster):
    scenario = _swapped(base, pd)
    p = write_study(tmp_path, 'stop_time = 0.3\nkeep_csv = true\n[grid]\n'
                              '"Controller.K_t" = [250.0, 600.0]\n', scenario=scenario.name)
    out = tmp_path / "out"
    assert command.run_study(p, out, dist_system, scheduler=cluster.scheduler_address,
                             quiet=True) == 0
    rows = R.read_table(out / "study.csv")
    assert [r["Controller.K_t"] for r in rows] == ["250.0", "600.0"]
    assert rows[0]["rms_f_t_error"] != rows[1]["rms_f_t_error"]      # K_t is applied
    full, csv = _simulate(scenario, tmp_path / "sim", dist_system, "0.3",
                          "--set", "Controller.K_t=600.0")
    assert full["components"] == {"Controller": str(pd)}
    _same_as_simulate(out, rows[1], full, csv)


def test_short_study_measures_the_window_of_simulate(tmp_path, cell_system, dist_system,
                                                      cluster):
    # the paper scenario (t_from = 2 s) stopped at 3 s: both measure over t >= 1.5 s
    text = (ROOT / "scenarios" / "paper_simulation.toml").read_text()
    scenario = tmp_path / "paper.toml"
    scenario.write_text(text if cell_system == "DeburringSystem.ssp"
                        else f'system = "{cell_system}"\n' + text)
    p = write_study(tmp_path, 'stop_time = 3.0\n[grid]\n"Controller.K_p" = [200.0]\n',
                    scenario=scenario.name)
    out = tmp_path / "out"
    assert command.run_study(p, out, dist_system, scheduler=cluster.scheduler_address,
                             quiet=True, plot=False) == 0
    [row] = R.read_table(out / "study.csv")
    full, _ = _simulate(scenario, tmp_path / "sim", dist_system, "3",
                        "--set", "Controller.K_p=200.0")
    assert full["t_from"] == 1.5
    _same_as_simulate(out, row, full)
