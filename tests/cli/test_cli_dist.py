"""Without --dist, the built files are found from the file a command reads: the dist/ in
the scenario's (the FMU's) folder or a parent, else in the working folder; a message
that they are missing names where they were looked for."""
from __future__ import annotations

import shutil

import pytest

from orchestration import distdir
from orchestration.cli.main import main
from orchestration.ssp.cell import PAPER_SCENARIO


def _run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return code, out, err


@pytest.fixture
def elsewhere(tmp_path, monkeypatch):
    """The working folder: a folder with no dist/, outside any checkout; the package's
    checkout without one either."""
    where = tmp_path / "elsewhere"
    where.mkdir()
    monkeypatch.chdir(where)
    monkeypatch.setattr(distdir, "CHECKOUT", tmp_path / "no_checkout")
    return where


def _project(tmp_path, dist_system=None):
    """A project folder: `scenarios/sub/s.toml`, its system `Mine.ssp` in `dist/`."""
    proj = tmp_path / "proj"
    sc = proj / "scenarios" / "sub" / "s.toml"
    sc.parent.mkdir(parents=True)
    text = PAPER_SCENARIO.read_text().split("# Acceptance criteria")[0]
    sc.write_text('system = "Mine.ssp"\n' + text)
    if dist_system is not None:
        (proj / "dist").mkdir()
        (proj / "dist" / "fmus").symlink_to(dist_system / "fmus")
        shutil.copy(dist_system / "DeburringSystem.ssp", proj / "dist" / "Mine.ssp")
    return proj, sc


def test_the_dist_of_the_scenarios_project_is_found(dist_system, tmp_path, elsewhere, capsys):
    proj, sc = _project(tmp_path, dist_system)
    code, out, err = _run(capsys, "simulate", sc, "--out", "r", "--quiet", "--stop-time", "0.05")
    assert code == 0, err
    assert (elsewhere / "r" / "paper_simulation.csv").exists()
    # our FMU of a role, for check-interface: from the FMU's folder
    mine = proj / "Mine.fmu"
    shutil.copy(dist_system / "fmus" / "Controller.fmu", mine)
    code, out, _ = _run(capsys, "check-interface", "--role", "Controller", mine)
    assert code == 0 and out.endswith("fits the role Controller\n")


def test_a_missing_dist_names_where_it_was_looked_for(tmp_path, elsewhere, capsys):
    proj, sc = _project(tmp_path)
    code, _, err = _run(capsys, "simulate", sc, "--out", "r", "--quiet")
    assert code == 2 and err.count("\n") == 1
    assert err.startswith("deburr: error: system file dist/Mine.ssp not found (nor "
                          f"{sc.parent / 'Mine.ssp'}) (no dist/ folder of `deburr build` in "
                          f"{sc.parent} and its parents, the working folder {elsewhere} or "
                          f"the package's checkout {tmp_path / 'no_checkout'}; give --dist DIR)")
    code, _, err = _run(capsys, "check-interface", "--role", "Controller", proj / "x.fmu")
    assert code == 2 and f"in {proj} and its parents" in err and "give --dist DIR" in err
