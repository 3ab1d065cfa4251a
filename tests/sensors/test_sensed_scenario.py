"""The sensed cell (DeburringSystemSensed.ssp, scenarios/paper_experiment_sensed.toml): the
scenario is paper_experiment's but for the system file, its criteria and its ablations; the
SSP is schema-valid and checks clean; run with every imperfection off, the Sensors hand the
controller the plant's modal coordinates to 1e-9 and its joint angles and the process's
forces exactly, sample by sample; the exact cell's recorded columns do not change; the
experiment as the paper's PC ran it (every imperfection, the drives' limits, the torque of
sample k applied from k + 1) holds the force and feeds each burr section within its
criteria."""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from orchestration.analysis import figures as report
from orchestration.scenario import expect
from orchestration.scenario.scenario import load
from orchestration.simulate import run
from orchestration.ssp import cell
from orchestration.ssp.ssd import read_ssp
from orchestration.ssp.wiring import check_system
from orchestration.validate.checks import ssp_schema_problems

SENSED = cell.SCENARIOS / "paper_experiment_sensed.toml"
EXACT = cell.SCENARIOS / "paper_experiment.toml"
STOP = 0.5


def test_the_scenario_is_the_experiment_measured():
    a, b = load(EXACT), load(SENSED)
    assert b.system == "DeburringSystemSensed.ssp"
    skip = ("name", "path", "description", "system", "expect", "ablations")
    assert {k: v for k, v in a.__dict__.items() if k not in skip} == \
        {k: v for k, v in b.__dict__.items() if k not in skip}
    assert set(b.ablations) == {"noise_only", "quantization_only", "force_filter_only",
                                "saturation_only", "all_with_delay"}


def test_the_sensed_ssp_is_valid_and_wires_the_sensors(dist_system):
    path = dist_system / "DeburringSystemSensed.ssp"
    assert ssp_schema_problems(path) == []
    with tempfile.TemporaryDirectory() as t:
        spec = read_ssp(path, Path(t))
        assert check_system(spec) == []
        into_controller = {(sv, ev) for sc, sv, ec, ev in spec.connections
                           if ec == "Controller" and sc == "Sensors"}
        assert {e for _, e in into_controller} >= {"q_r[1]", "dq_f[4]", "lambda", "f_t"}
        # no measurement bypasses the Sensors; the tool tip, which the experiment did not
        # measure, goes to the controller as it is (cell.TIP_CONNECTIONS)
        assert not [c for c in spec.connections if c[2] == "Controller"
                    and c[0] in ("Plant", "Process") and c not in cell.TIP_CONNECTIONS]
        assert set(cell.TIP_CONNECTIONS) <= set(spec.connections)
        assert ("Sensors", "f_t", "Trajectory", "f_t") in spec.connections


def test_ideal_sensors_give_the_plant_state(dist_system, tmp_path):
    sc = load(SENSED)
    sc.stop_time = STOP
    ideal = {"Sensors": {"noise": 0, "quantization": 0, "force_filter": 0}}
    rec, _, _ = run.run_one(sc, dist_system / sc.system, tmp_path / "s.csv", overrides=ideal)
    r = rec.result()
    assert "Plant.eps[1]" in r.dtype.names
    q_f = np.c_[[r[f"Plant.q_f[{i}]"] for i in range(1, 5)]].T
    q_f_m = np.c_[[r[f"Sensors.q_f[{i}]"] for i in range(1, 5)]].T
    assert np.max(np.abs(q_f)) > 1e-4
    np.testing.assert_allclose(q_f_m, q_f, rtol=0, atol=1e-9 * np.max(np.abs(q_f)))
    for n in ("q_r[1]", "q_r[2]"):
        np.testing.assert_array_equal(r[f"Sensors.{n}"], r[f"Plant.{n}"])
    np.testing.assert_array_equal(r["Sensors.lambda"], r["Process.lambda"])
    assert np.max(r["Process.lambda"]) > 0.5          # in contact, pressing


def test_the_exact_cell_records_no_gauge(dist_system, tmp_path):
    sc = load(EXACT)
    sc.stop_time = 0.02
    rec, _, _ = run.run_one(sc, dist_system / sc.system, tmp_path / "e.csv")
    assert not [n for n in rec.columns if "eps" in n]


def test_the_delayed_experiment_holds_the_force_and_feeds(dist_system, tmp_path):
    """The whole 12 s run of ``all_with_delay`` against the scenario's own criteria for it
    (those of the experiment): RMS lambda error, contact kept, two sections, each feed."""
    sc = load(SENSED)
    ov = sc.ablations["all_with_delay"]
    assert ov["Controller"]["compute_delay"] == 1 and ov["Plant"]["saturation"] == 1
    assert not {"noise", "quantization", "force_filter"} & set(ov["Sensors"])   # all on
    crits = sc.expect["all_with_delay"]
    assert {c.key for c in crits} == {c.key for c in sc.expect["full"]}
    rec, fig, _ = run.run_one(sc, dist_system / sc.system, tmp_path / "d.npy", overrides=ov)
    window, _ = report.summary_window(sc.summary, sc.stop_time)
    s = report.summarize(rec.result(), fig["Controller.lambda_d"], fig["Trajectory.f_td"],
                         fig["Trajectory.b3"], **window)
    outcomes = expect.check(sc, {"all_with_delay": {**s, "status": "ok"}})
    assert len(outcomes) == len(crits)
    assert all(o.ok for o in outcomes), [o for o in outcomes if not o.ok]
    assert len(s["sections"]) == 2
    assert all(abs(x["feed_error_rel"]) <= 0.30 for x in s["sections"])
