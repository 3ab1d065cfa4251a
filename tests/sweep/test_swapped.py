"""Studies of swapped parts and of short runs, each case against ``deburr simulate --set``
with the same values: the PD controller of docs/swap.md in the Controller role by the
scenario's ``[components]``, by ``deburr sweep --use`` and inside a system file written by
``deburr system``, a parameter of its own varied; and a run shorter than twice ``[summary]
t_from``, measured over the window of ``deburr simulate``."""
from __future__ import annotations

import json
import shutil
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


def test_swapped_values_are_checked_against_that_fmu(tmp_path, base, pd, dist_system,
                                                     capsys):
    scenario = _swapped(base, pd)
    p = write_study(tmp_path, 'stop_time = 0.3\n[grid]\n"Controller.K_t" = [400.0, "x"]\n',
                    scenario=scenario.name)
    with pytest.raises(S.StudyError, match=r"case 1 \(Controller.K_t=\"x\"\): Controller.K_t "
                                           r"= 'x': expected a finite number \(Real\)"):
        command.prepare(p, dist_system)
    # deburr simulate refuses the value with the same words
    assert cli.main(["simulate", str(scenario), "--out", str(tmp_path / "s"), "--dist",
                     str(dist_system), "--quiet", "--set", 'Controller.K_t="x"']) == 2
    assert "Controller.K_t = 'x': expected a finite number (Real)" in capsys.readouterr().err
    # --strict as deburr simulate means it: the scenario's values the PD controller lacks
    p = write_study(tmp_path, 'stop_time = 0.3\n[grid]\n"Controller.K_t" = [400.0]\n',
                    name="strict.toml", scenario=scenario.name)
    with pytest.raises(S.StudyError, match=r"--strict: Controller \(PDController.fmu\) has "
                                           r"no parameter K_p, K_r, T, edge_kind"):
        command.prepare(p, dist_system, strict=True)
    assert cli.main(["sweep", str(p), "--out", str(tmp_path / "o"), "--dist",
                     str(dist_system), "--strict"]) == 2
    err = capsys.readouterr().err
    assert "--strict: Controller (PDController.fmu)" in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()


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


def test_a_swapped_fmu_travels_with_the_work(tmp_path, base, pd, dist_system, cluster,
                                            monkeypatch):
    """The swapped FMU is read once by the client and sent with the cases: a worker that
    cannot see its path (here the file is removed once read, before any case is submitted)
    runs it all the same, to ``deburr simulate``'s figures bit for bit."""
    from orchestration.sweep import engine
    own = tmp_path / "mine" / "PD.fmu"
    own.parent.mkdir()
    shutil.copyfile(pd, own)
    read = engine.shipped_fmus

    def read_then_remove(scenarios):
        out = read(scenarios)
        own.unlink()
        return out
    monkeypatch.setattr(engine, "shipped_fmus", read_then_remove)
    p = write_study(tmp_path, 'stop_time = 0.3\n[grid]\n"Controller.K_t" = [250.0, 600.0]\n',
                    scenario=_swapped(base, own).name)
    out = tmp_path / "out"
    assert command.run_study(p, out, dist_system, scheduler=cluster.scheduler_address,
                             quiet=True) == 0
    assert not own.exists()
    rows = R.read_table(out / "study.csv")
    full, _ = _simulate(_swapped(base, pd), tmp_path / "sim", dist_system, "0.3",
                        "--set", "Controller.K_t=600.0")
    _same_as_simulate(out, rows[1], full)


def test_system_of_deburr_system_and_use_as_simulate(tmp_path, base, pd, dist_system,
                                                     cluster, capsys):
    # a system file written by `deburr system`, beside the scenario that names it
    assert cli.main(["system", "--use", f"Controller={pd}", "-o", str(tmp_path / "M.ssp"),
                     "--dist", str(dist_system)]) == 0
    text = (ROOT / "scenarios" / "paper_simulation.toml").read_text().split("[ablations")[0]
    # no values for our Controller, nor its period (the master sets T of both): its own
    text = text.split("[Controller]")[0] + "[summary]" + text.split("[summary]")[1]
    text = 'system = "M.ssp"\n' + text.replace("T = 0.0033333333333333335\n", "")
    (tmp_path / "m.toml").write_text(text.replace("t_from = 2.0", "t_from = 0.1"))
    p = write_study(tmp_path, 'stop_time = 0.3\n[grid]\n"Controller.L" = [0.8501]\n',
                    name="m_study.toml", scenario="m.toml")
    assert command.run_study(p, tmp_path / "m", dist_system,
                             scheduler=cluster.scheduler_address, quiet=True) == 0
    [row] = R.read_table(tmp_path / "m" / "study.csv")
    full, _ = _simulate(tmp_path / "m.toml", tmp_path / "sim_m", dist_system, "0.3",
                        "--set", "Controller.L=0.8501")
    _same_as_simulate(tmp_path / "m", row, full)
    # deburr sweep --use: the role swapped for every case, its own parameter varied
    p = write_study(tmp_path, 'stop_time = 0.3\n[grid]\n"Controller.K_t" = [450.0]\n',
                    name="use_study.toml")
    assert cli.main(["sweep", str(p), "--out", str(tmp_path / "u"), "--dist", str(dist_system),
                     "--scheduler", cluster.scheduler_address, "--quiet",
                     "--use", f"Controller={pd}"]) == 0
    assert "Controller (PDController.fmu) has no parameter K_p" in capsys.readouterr().err
    [row] = R.read_table(tmp_path / "u" / "study.csv")
    full, _ = _simulate(base, tmp_path / "sim_u", dist_system, "0.3", "--use",
                        f"Controller={pd}", "--set", "Controller.K_t=450.0")
    _same_as_simulate(tmp_path / "u", row, full)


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
