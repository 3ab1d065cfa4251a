"""Interruption (SIGTERM, Ctrl-C) mid-run and output problems (folder not writable, disk
full): the results so far are flushed, every FMU is terminated and freed, the failure is in
the JSON, the exit code says what happened (130 interrupted, 5 output), no traceback."""
from __future__ import annotations

import json
import os
import signal
from pathlib import Path

import numpy as np
import pytest
from fault_helpers import assert_all_freed, cli_subprocess, write_scenario, write_system
from faulty_fmus import lifecycle
from fmpy.util import read_csv

CELL = ["Plant", "Process", "Trajectory", "Controller"]


def _held_run(gate, proc):
    """Wait until the gate holds the run of ``proc``, the ``deburr simulate`` process."""
    (pid,) = gate.wait_held(1, proc)
    assert pid == proc.pid


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "SIGINT"])
def test_interrupted_real_run_keeps_its_results(tmp_path, dist_system, cell_system, gate,
                                                gate_fmu, sig):
    """The real cell, held at t = 1 s by a gate: the signal reaches the run inside a step;
    the run stops at the next micro step once the step returns."""
    from gates import gated_system

    from orchestration.ssp.cell import PAPER_SCENARIO
    g = gate()
    ssp = gated_system(dist_system / cell_system, tmp_path / "gated.ssp",
                       gate_fmu[0], g.params(at=1.0), tmp_path / "ssp")
    sc = tmp_path / "gated.toml"
    sc.write_text(f'system = "{ssp}"\n' + PAPER_SCENARIO.read_text())
    out = tmp_path / "out"
    proc = cli_subprocess("simulate", sc, "--dist", dist_system, "--out", out,
                          "--quiet", "--no-ablations", "--stop-time", "60")
    csv = out / "paper_simulation.csv"
    _held_run(g, proc)
    proc.send_signal(sig)
    g.open()
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr
    name = signal.Signals(sig).name
    assert stderr.strip().endswith(f"deburr: interrupted by {name}"
                                   + (" (Ctrl-C)" if name == "SIGINT" else "")
                                   + f"; results so far are kept in {csv}")
    js = json.loads((out / "paper_simulation.json").read_text())["variants"]["full"]
    assert js["status"] == "interrupted" and js["category"] == "interrupted"
    res = read_csv(str(csv))                                  # every row complete and readable
    T = 0.0033333333333333335
    from orchestration.scenario.scenario import load
    N = load(PAPER_SCENARIO).coupling_divisor       # rows at t = m h on the grid h = T / N
    assert np.array_equal(res["time"], np.arange(len(res)) * N * (T / N))
    # every row up to the gate's step at t = 1 s (300 T), and the run stopped at the
    # next micro step: the signal was honoured at once, not at the stop time
    assert len(res) == js["rows"] == 301 and res["time"][-1] == js["last_time"]
    assert js["time"] == (300 * N + 1) * (T / N)
    assert sorted(js["instances"]) == sorted(CELL + ["Gate"])
    for comp, events in js["instances"].items():
        assert events == ["instantiated", "terminated", "freed"], (comp, events)


def test_interrupted_run_of_fault_fmus_frees_them(tmp_path, fault_fmus, gate, gate_fmu):
    """The FMUs' own account: each one was terminated after the interruption (the run held
    by a gate at t = 30 s when the signal comes)."""
    log = tmp_path / "life.log"
    g = gate()
    ssp = write_system(tmp_path / "chain.ssp", {**fault_fmus, "Gate": gate_fmu[0]},
                       {"Src": {"u": 1.0}, "Sink": {}, "Gate": g.params(at=30.0)},
                       [("Src", "y", "Sink", "u")])
    sc = write_scenario(tmp_path / "slow.toml", system=ssp, stop_time=100.0)
    proc = cli_subprocess("simulate", sc, "--out", tmp_path / "out", "--quiet",
                          env={"DEBURR_FAULT_LOG": str(log)})
    _held_run(g, proc)
    proc.send_signal(signal.SIGTERM)
    g.open()
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130 and "interrupted by SIGTERM" in stderr
    res = read_csv(str(tmp_path / "out" / "slow.csv"))
    assert len(res) == 301                               # t = 0, 0.1, ... 30 s: to the gate
    life = lifecycle(log)
    for comp in ("Src", "Sink"):
        assert life[comp] == ["instantiated", "initialized", "terminated"], life


def test_keyboard_interrupt_in_process(tmp_path, cli, chain, fmi_calls, monkeypatch):
    """Ctrl-C as the interpreter delivers it (a signal to this process) mid-run, once 300
    rows are written (row by row from the Python loop, a chunk's rows at once from the
    compiled one)."""
    from orchestration.master import recorder
    sent = []
    orig, orig_rows = recorder.CsvRecorder.sample, recorder.CsvRecorder.sample_rows

    def interrupt(rec):
        if rec.rows >= 300 and not sent:
            sent.append(rec.rows)
            os.kill(os.getpid(), signal.SIGINT)

    def sample(self, t, row):
        orig(self, t, row)
        interrupt(self)

    def sample_rows(self, block):
        orig_rows(self, block)
        interrupt(self)
    monkeypatch.setattr(recorder.CsvRecorder, "sample", sample)
    monkeypatch.setattr(recorder.CsvRecorder, "sample_rows", sample_rows)
    sc = write_scenario(tmp_path / "k.toml", system=chain(), stop_time=1000.0)
    code, _, err = cli("simulate", sc, "--out", tmp_path / "out", "--quiet")
    assert code == 130
    assert "interrupted by SIGINT (Ctrl-C); results so far are kept in" in err
    res = read_csv(str(tmp_path / "out" / "k.csv"))
    assert len(res) >= 300
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert_all_freed(fmi_calls, expect=["Src", "Sink"])


# ---------------------------------------------------------------- output folder, disk
def test_output_folder_that_is_a_file(tmp_path, cli, chain):
    f = tmp_path / "results"
    f.write_text("not a folder")
    sc = write_scenario(tmp_path / "o.toml", system=chain(), stop_time=0.5)
    code, _, err = cli("simulate", sc, "--out", f, "--quiet")
    assert code == 5 and err == f"deburr: error: output folder {f} is not a folder\n"


def test_output_folder_inside_a_file(tmp_path, cli, chain, fmi_calls):
    f = tmp_path / "results"
    f.write_text("not a folder")
    sc = write_scenario(tmp_path / "o.toml", system=chain(), stop_time=0.5)
    code, _, err = cli("simulate", sc, "--out", f / "sub", "--quiet")
    assert code == 5
    assert err.startswith(f"deburr: error: output folder {f / 'sub'} is not writable: ")
    assert not fmi_calls                                   # refused before the run


def _unwritable_folder(tmp_path: Path, kind: str) -> Path:
    """An existing folder where creating a file fails: mode 0500 (not for root, who writes
    there anyway), or sysfs's root, where the kernel refuses to create a file, root too."""
    if kind == "mode 0500":
        if os.geteuid() == 0:
            pytest.skip("root writes into read-only folders")
        ro = tmp_path / "ro"
        ro.mkdir(mode=0o500)
        return ro
    ro = Path("/sys")
    if not ro.is_dir():
        pytest.skip("no sysfs")
    return ro


@pytest.mark.parametrize("kind", ["mode 0500", "sysfs"])
def test_output_folder_read_only(tmp_path, cli, chain, fmi_calls, kind):
    ro = _unwritable_folder(tmp_path, kind)
    with pytest.raises(PermissionError):                    # the folder is unwritable indeed
        (ro / "o.csv").open("x").close()
    sc = write_scenario(tmp_path / "o.toml", system=chain(), stop_time=0.5)
    code, _, err = cli("simulate", sc, "--out", ro, "--quiet")
    assert code == 5
    assert err == f"deburr: error: output folder {ro} is not writable: Permission denied\n"
    assert not fmi_calls                                   # refused before the run
    assert not list(ro.glob("o.*")) and not list(ro.glob(".deburr_write_test_*"))


def test_not_enough_free_space_is_refused_before_the_run(tmp_path, cli, chain, monkeypatch,
                                                         fmi_calls):
    import shutil

    from orchestration.simulate import run
    monkeypatch.setattr(run.shutil, "disk_usage",
                        lambda p: shutil._ntuple_diskusage(10 ** 9, 10 ** 9 - 5000, 5000))
    sc = write_scenario(tmp_path / "o.toml", system=chain(), stop_time=1000.0)
    code, _, err = cli("simulate", sc, "--out", tmp_path / "out", "--quiet")
    assert code == 5
    assert "has 5000 bytes free; the results need about" in err and "(10001 rows of 3 values)" in err
    assert not (tmp_path / "out" / "o.csv").exists()
    calls = [c[2] for c in fmi_calls]
    assert "fmi2DoStep" not in calls                       # nothing was stepped
    assert_all_freed(fmi_calls, expect=["Src", "Sink"])


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full")
def test_disk_full_during_the_run(tmp_path, cli, chain, fmi_calls):
    """The CSV on a device that is always full (/dev/full): reported as exit 5 at the first
    flush, the failure recorded in the JSON, the FMUs freed."""
    out = tmp_path / "out"
    out.mkdir()
    (out / "full.csv").symlink_to("/dev/full")
    sc = write_scenario(tmp_path / "full.toml", system=chain(), stop_time=100.0)
    code, _, err = cli("simulate", sc, "--out", out, "--quiet")
    assert code == 5
    assert err == (f"deburr: error: cannot write {out / 'full.csv'}: No space left on device "
                   "(the first 0 rows are in the file)\n")
    js = json.loads((out / "full.json").read_text())["variants"]["full"]
    assert js["status"] == "failed" and js["category"] == "output"
    assert js["rows"] == 0 and js["last_time"] is not None and js["message"] in err
    assert_all_freed(fmi_calls, expect=["Src", "Sink"])


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full")
def test_disk_full_when_writing_the_summary(tmp_path, cli, chain):
    out = tmp_path / "out"
    out.mkdir()
    (out / "s.json.tmp").symlink_to("/dev/full")
    sc = write_scenario(tmp_path / "s.toml", system=chain(), stop_time=0.5)
    code, _, err = cli("simulate", sc, "--out", out, "--quiet")
    assert code == 5
    assert err == f"deburr: error: cannot write {out / 's.json'}: No space left on device\n"
    res = read_csv(str(out / "s.csv"))                      # the results themselves are kept
    assert len(res) == 6


def test_disk_full_after_some_rows_keeps_them(tmp_path, cli, chain, monkeypatch):
    """A disk that fills up after 400 rows (simulated in the recorder's file: a write past
    the header and 400 lines fails, whether rows come one by one or many at once): the rows
    flushed before stay readable on disk."""
    from orchestration.master import recorder
    orig_open = open

    class FillingFile:
        def __init__(self, f):
            self.f, self.lines = f, 0

        def write(self, s):
            self.lines += bytes(s).count(b"\n")     # bytes, or a memoryview of them
            if self.lines > 401:                # header + 400 rows
                raise OSError(28, "No space left on device")
            return self.f.write(s)

        def __getattr__(self, a):
            return getattr(self.f, a)

    def fake_open(path, mode="r", *a, **k):
        f = orig_open(path, mode, *a, **k)
        return FillingFile(f) if str(path).endswith(".csv") and "w" in mode else f
    monkeypatch.setattr(recorder, "open", fake_open, raising=False)
    sc = write_scenario(tmp_path / "fill.toml", system=chain(), stop_time=100.0)
    code, _, err = cli("simulate", sc, "--out", tmp_path / "out", "--quiet")
    assert code == 5 and "No space left on device (the first 400 rows are in the file)" in err, err
    res = read_csv(str(tmp_path / "out" / "fill.csv"))
    assert len(res) == 400
    js = json.loads((tmp_path / "out" / "fill.json").read_text())["variants"]["full"]
    assert js["rows"] == 400 and js["category"] == "output"
