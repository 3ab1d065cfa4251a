"""A scenario's variants: every one is checked before the first runs (bad input is refused
with nothing written), and one that fails keeps the others (their CSVs, PNGs and JSON)."""
from __future__ import annotations

import json

from fault_helpers import write_scenario, write_system

from orchestration.ssp.cell import PAPER_SCENARIO


def test_an_ablation_that_does_not_fit_the_system_is_refused_before_anything_runs(
        tmp_path, cli, fault_fmus):
    """Plant.l1 is a parameter of our plant's record, so the scenario parses; the system's
    Plant (a small FMU of another kind) has no l1: the master's check refuses it for the
    ablation, before the scenario itself runs."""
    ssp = write_system(tmp_path / "other.ssp", {"Plant": fault_fmus["Src"],
                                                "Process": fault_fmus["Sink"]},
                       {"Plant": {"u": 1.0}, "Process": {}}, [("Plant", "y", "Process", "u")])
    sc = write_scenario(tmp_path / "s.toml", "[ablations.longer]\n'Plant.l1' = 0.5\n",
                        system=ssp)
    out = tmp_path / "out"
    code, _, err = cli("simulate", sc, "--out", out, "--quiet")
    assert code == 2, err
    assert err.startswith("deburr: error: [ablations.longer] the system is not fit to run")
    assert "scenario sets Plant.l1: Plant has no parameter 'l1'" in err
    assert not list(out.glob("*.csv")) and not list(out.glob("*.json"))


def test_an_ablation_with_its_own_sample_period_is_refused_before_anything_runs(
        tmp_path, cli, dist_system):
    sc = tmp_path / "p.toml"
    sc.write_text(PAPER_SCENARIO.read_text() + "\n[ablations.slow]\n'Controller.T' = 0.01\n")
    out = tmp_path / "out"
    code, _, err = cli("simulate", sc, "--dist", dist_system, "--out", out, "--quiet",
                       "--stop-time", "0.1")
    assert code == 2, err
    assert err.startswith("deburr: error: [ablations.slow] Controller.T = 0.01 s and "
                          "Trajectory.T = 0.0033333333333333335 s differ")
    assert not list(out.glob("*.csv"))


def test_a_failing_variant_keeps_the_others(tmp_path, cli, dist_system):
    """An unstable gain (K_r = 2000 1/s) in the first ablation: it fails, the variants
    after it run, the PNGs of those that ran are drawn, the JSON keeps the failed one's
    overrides and message, and the run ends with exit code 4 naming it, in physical words.
    The run is 0.6 s long: the figures' window starts at half of it (a note says so)."""
    text = PAPER_SCENARIO.read_text().replace(
        "[ablations.fast_off]", "[ablations.unstable]\n\"Controller.K_r\" = 2000.0\n\n"
        "[ablations.fast_off]")
    sc = tmp_path / "p.toml"
    sc.write_text(text)
    out = tmp_path / "out"
    code, stdout, err = cli("simulate", sc, "--dist", dist_system, "--out", out, "--quiet",
                            "--stop-time", "0.6")
    assert code == 4, err
    last = err.strip().splitlines()[-1]
    assert last.startswith("deburr: error: [ablations.unstable] Plant failed in doStep at t = ")
    assert "the integration diverged" in last and last.endswith("(the other variants ran)")
    assert "Error:" not in last.split("ModelError:")[-1]     # no ZeroDivisionError & co.
    assert "deburr: note: the figures are measured over t >= 0.3 s (half the stop time" in err
    v = json.loads((out / "paper_simulation.json").read_text())["variants"]
    assert list(v) == ["full", "unstable", "fast_off", "no_modification"]
    assert v["unstable"]["status"] == "failed" and v["unstable"]["component"] == "Plant"
    assert v["unstable"]["overrides"] == {"Controller": {"K_r": 2000.0}}
    assert "the integration diverged" in v["unstable"]["message"]
    for k in ("full", "fast_off", "no_modification"):
        assert v[k]["status"] == "ok" and v[k]["t_from"] == 0.3
        for fig in ("rms_lambda_error", "rms_f_t_error", "rms_r_t_error", "rms_tip_vibration"):
            assert isinstance(v[k][fig], float), (k, fig, v[k][fig])
    for f in ("paper_simulation.png", "paper_simulation_ablations.png",
              "paper_simulation__fast_off.csv", "paper_simulation__no_modification.csv",
              "paper_simulation__unstable.csv"):
        assert (out / f).stat().st_size > 0, f
    assert "paper_simulation_ablations.png" in stdout.splitlines()[-1]
    assert "unstable: failed: Plant failed" in stdout
