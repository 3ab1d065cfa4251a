"""The gate the interruption, kill and timeout tests hold runs with (tests/gates.py): it holds
a run at its time until opened, lets one run pass per ticket, and fails a run it held past
its limit with a message saying so."""
from __future__ import annotations

import json

from fmpy.util import read_csv

from fault_helpers import cli_subprocess, write_scenario, write_system


def _system(tmp_path, fault_fmus, gate_fmu, params):
    ssp = write_system(tmp_path / "gated.ssp", {**fault_fmus, "Gate": gate_fmu[0]},
                       {"Src": {"u": 1.0}, "Sink": {}, "Gate": params},
                       [("Src", "y", "Sink", "u")])
    return write_scenario(tmp_path / "gated.toml", system=ssp, stop_time=1.0)


def test_a_held_run_goes_on_once_the_gate_opens(tmp_path, fault_fmus, gate, gate_fmu):
    g = gate()
    sc = _system(tmp_path, fault_fmus, gate_fmu, g.params(at=0.5))
    proc = cli_subprocess("simulate", sc, "--out", tmp_path / "out", "--quiet")
    assert g.wait_held(1, proc) == [proc.pid] and g.passed() == 0
    g.open()
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    assert g.held() == [] and g.passed() == 1
    res = read_csv(str(tmp_path / "out" / "gated.csv"))
    assert len(res) == 11 and res["time"][-1] == 1.0           # to the stop time


def test_a_ticket_lets_one_run_pass(tmp_path, cli, fault_fmus, gate, gate_fmu):
    g = gate()
    g.tickets(1)
    sc = _system(tmp_path, fault_fmus, gate_fmu, g.params(at=0.5))
    code, _, err = cli("simulate", sc, "--out", tmp_path / "out", "--quiet")
    assert code == 0, err
    assert g.passed() == 1 and not list(g.folder.glob("ticket-*"))


def test_a_run_held_past_the_limit_fails_saying_so(tmp_path, cli, fault_fmus, gate, gate_fmu):
    g = gate()
    sc = _system(tmp_path, fault_fmus, gate_fmu, g.params(at=0.5, limit=0.2))
    code, _, err = cli("simulate", sc, "--out", tmp_path / "out", "--quiet")
    assert code == 4
    assert err == (f"deburr: error: Gate failed in doStep at t = 0.5 s (fmi2Discard): gate "
                   f"{g.channel} held the run at t = 0.5 s for 0.2 s: the test never released "
                   "it\n")
    js = json.loads((tmp_path / "out" / "gated.json").read_text())["variants"]["full"]
    assert js["component"] == "Gate" and js["rows"] == 6 and g.passed() == 0
