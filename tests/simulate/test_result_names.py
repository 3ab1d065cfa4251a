"""A run with `--use` names its results after its swaps: the scenario's own results and the
swapped run's sit side by side in one folder."""
from __future__ import annotations

import json
import shutil

from orchestration.cli.main import main
from orchestration.ssp.cell import PAPER_SCENARIO


def test_a_swapped_run_keeps_the_baseline_results(dist_system, tmp_path, capsys):
    text = PAPER_SCENARIO.read_text().split("# Acceptance criteria")[0]
    sc = tmp_path / "s.toml"
    sc.write_text(text + '[ablations.fast_off]\n"Controller.fast_enabled" = 0\n')
    mine = tmp_path / "My Ctl.fmu"                    # a blank: not in a file name
    shutil.copy(dist_system / "fmus" / "Controller.fmu", mine)
    out = tmp_path / "res"
    run = ["simulate", str(sc), "--dist", str(dist_system), "--out", str(out), "--quiet",
           "--stop-time", "0.1"]
    assert main(run) == 0
    baseline = {f.name: f.read_bytes() for f in out.iterdir()}
    assert main([*run, "--use", f"Controller={mine}"]) == 0
    stdout = capsys.readouterr().out
    swapped = "paper_simulation+Controller=My_Ctl"
    assert sorted(f.name for f in out.iterdir()) == sorted(
        [*baseline, f"{swapped}.csv", f"{swapped}__fast_off.csv", f"{swapped}.json",
         f"{swapped}.png", f"{swapped}_xy.png", f"{swapped}_ablations.png"])
    assert {f: (out / f).read_bytes() for f in baseline} == baseline   # untouched
    assert f"wrote {out / swapped}.csv, {swapped}__fast_off.csv, {swapped}.json" in stdout
    record = json.loads((out / f"{swapped}.json").read_text())
    assert record["scenario"] == "paper_simulation"
    assert record["variants"]["fast_off"]["csv"] == f"{swapped}__fast_off.csv"
    # our controller again: the same figures as the baseline
    assert (out / f"{swapped}.csv").read_bytes() == baseline["paper_simulation.csv"]
