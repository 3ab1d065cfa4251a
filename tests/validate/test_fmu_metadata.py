"""`deburr fmu-metadata --role ROLE`: an FMU that does not fit the role is refused in one
line (exit code 2) and left as it was; `--force` completes it all the same."""
from __future__ import annotations

import shutil

from orchestration.cli.main import main


def test_an_fmu_of_another_role_is_refused(dist, tmp_path, capsys):
    plant = tmp_path / "Plant.fmu"
    shutil.copy(dist / "fmus" / "Plant.fmu", plant)
    before = plant.read_bytes()
    code = main(["fmu-metadata", "--role", "Controller", str(plant), "--dist", str(dist)])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert err.startswith(f"deburr: error: {plant} does not fit the role Controller (")
    assert err.endswith(f"`deburr check-interface --role Controller {plant}` lists them; "
                        "--force completes it all the same\n")
    assert err.count("\n") == 1
    assert plant.read_bytes() == before
    forced = tmp_path / "Forced.fmu"
    assert main(["fmu-metadata", "--role", "Controller", str(plant), "--dist", str(dist),
                 "-o", str(forced), "--force"]) == 0
    assert forced.exists()


def test_an_fmu_that_fits_is_completed(dist, tmp_path, capsys):
    out = tmp_path / "Mine.fmu"
    assert main(["fmu-metadata", "--role", "Plant", str(dist / "fmus" / "Plant.fmu"),
                 "--dist", str(dist), "-o", str(out)]) == 0
    assert capsys.readouterr().out == f"wrote {out}\n"
