"""An ablation that sets a parameter the swapped FMU lacks is not run as a copy of the
scenario: it is skipped with a one-line note naming the ablation, the parameter and the
FMU, left out of the results and the ablation figure; --strict refuses it."""
from __future__ import annotations

import json

from orchestration.cli.main import main
from orchestration.ssp.cell import PAPER_SCENARIO

from tests.native.test_interface_check import altered


def _scenario(tmp_path):
    text = PAPER_SCENARIO.read_text().split("# Acceptance criteria")[0]
    sc = tmp_path / "s.toml"
    sc.write_text(text + '[ablations.fast_off]\n"Controller.fast_enabled" = 0\n'
                  '[ablations.fast_off.expect]\nrms_lambda_error_rel = {max = 1e-9}\n'
                  '[ablations.stiff]\n"Controller.K_p" = 250.0\n')
    return sc


def test_an_ablation_the_swapped_fmu_cannot_make_is_skipped(dist_system, tmp_path, capsys):
    mine = altered(dist_system / "fmus" / "Controller.fmu", tmp_path / "NoFast.fmu",
                   [(r'name="fast_enabled"', 'name="fast_flag"')])
    out = tmp_path / "res"
    argv = ["simulate", str(_scenario(tmp_path)), "--dist", str(dist_system), "--out", str(out),
            "--quiet", "--stop-time", "0.1", "--use", f"Controller={mine}"]
    assert main(argv) == 0
    stdout, err = capsys.readouterr()
    notes = [x for x in err.splitlines() if "skipped" in x]
    assert notes == ["deburr: note: [ablations.fast_off] skipped: it sets "
                     "Controller.fast_enabled, which NoFast.fmu (Controller) does not have "
                     "(it would run as the scenario itself)"]
    stem = "paper_simulation+Controller=NoFast"
    assert sorted(f.name for f in out.iterdir()) == sorted(
        [f"{stem}.csv", f"{stem}__stiff.csv", f"{stem}.json", f"{stem}.png",
         f"{stem}_xy.png", f"{stem}_ablations.png"])
    variants = json.loads((out / f"{stem}.json").read_text())["variants"]
    assert variants["fast_off"]["status"] == "skipped"
    assert "Controller.fast_enabled" in variants["fast_off"]["message"]
    assert variants["stiff"]["status"] == "ok"
    assert "        fast_off: skipped" in stdout.splitlines()
    assert "fast_off.rms_lambda_error_rel" not in stdout      # its criterion not checked
    # --strict refuses it, before anything runs
    assert main([*argv, "--out", str(tmp_path / "strict"), "--strict"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("deburr: error: --strict: Controller (NoFast.fmu) has no parameter")
    assert not (tmp_path / "strict").exists() or not any((tmp_path / "strict").iterdir())
