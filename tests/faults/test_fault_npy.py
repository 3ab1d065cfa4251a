"""The .npy results format through ``deburr simulate`` (``--format npy``, ``[output]
format``): a failed run keeps every row up to the failure in it, as the CSV does, the same
values; a disk that fills up keeps the rows flushed before; a bad format is refused."""
from __future__ import annotations

import json

import numpy as np
import pytest
from fault_helpers import write_scenario
from faulty_fmus import MODES
from fmpy.util import read_csv


def _run(cli, tmp_path, ssp, out, *args, body=""):
    sc = write_scenario(tmp_path / "case.toml", body, system=ssp, stop_time=1.0)
    code, _, err = cli("simulate", sc, "--out", out, "--quiet", *args)
    js = json.loads((out / "case.json").read_text())["variants"]["full"]
    return code, err, js


@pytest.mark.parametrize("how", [("--format", "npy"), "[output]\nformat = \"npy\"\n"])
def test_a_failed_run_keeps_its_rows_in_the_npy_file(tmp_path, cli, chain, how):
    ssp = chain(mode=MODES["discard"], fail_at=0.3)
    args, body = (how, "") if isinstance(how, tuple) else ((), how)
    code, err, js = _run(cli, tmp_path, ssp, tmp_path / "npy", *args, body=body)
    code_csv, err_csv, js_csv = _run(cli, tmp_path, ssp, tmp_path / "csv")
    assert code == code_csv == 4 and err == err_csv
    assert js["status"] == "failed" and js["csv"] == "case.npy" and js["rows"] == 4
    assert not (tmp_path / "npy" / "case.csv").exists()
    res, ref = np.load(tmp_path / "npy" / "case.npy"), read_csv(str(tmp_path / "csv" / "case.csv"))
    assert res.dtype.names == ref.dtype.names and res.shape == ref.shape == (4,)
    for name in ref.dtype.names:
        assert np.array_equal(res[name].view(np.int64), ref[name].view(np.int64)), name


def test_disk_full_keeps_the_flushed_rows_in_the_npy_file(tmp_path, cli, chain, monkeypatch):
    """A disk that fills up at the first flush, 200 rows in (simulated in the results file:
    the first write of rows after the header is written again, with the row count, fails):
    the 200 flushed rows stay loadable."""
    from orchestration.master import recorder
    orig_open = open

    class FillingFile:
        def __init__(self, f):
            self.f, self.headers = f, 0

        def write(self, s):
            if s.startswith(b"\x93NUMPY"):
                self.headers += 1
            elif self.headers > 1:
                raise OSError(28, "No space left on device")
            return self.f.write(s)

        def __getattr__(self, a):
            return getattr(self.f, a)

    def fake_open(path, mode="r", *a, **k):
        f = orig_open(path, mode, *a, **k)
        return FillingFile(f) if str(path).endswith(".npy") and "w" in mode else f
    monkeypatch.setattr(recorder, "open", fake_open, raising=False)
    sc = write_scenario(tmp_path / "fill.toml", system=chain(), stop_time=100.0)
    code, _, err = cli("simulate", sc, "--out", tmp_path / "out", "--quiet", "--format", "npy")
    assert code == 5 and "No space left on device (the first 200 rows are in the file)" in err
    res = np.load(tmp_path / "out" / "fill.npy")
    assert res.shape == (200,) and np.allclose(res["time"], 0.1 * np.arange(200), atol=1e-12)


def test_an_unknown_format_is_refused(tmp_path, cli, chain):
    sc = write_scenario(tmp_path / "bad.toml", "[output]\nformat = \"hdf5\"\n", system=chain())
    code, _, err = cli("simulate", sc, "--out", tmp_path / "out", "--quiet")
    assert code == 2
    assert err == "deburr: error: [output] format = 'hdf5': must be one of 'csv', 'npy'\n"


def test_save_state_and_resume_continue_the_npy_file(tmp_path, cli, dist_system):
    """A run to 0.2 s saved and resumed to 0.4 s writes the .npy of one run to 0.4 s, byte
    for byte (the row at the resume point once)."""
    from orchestration.ssp import cell
    args = ["--dist", dist_system, "--quiet", "--format", "npy"]
    whole, part, state = tmp_path / "whole", tmp_path / "part", tmp_path / "t02.state"
    assert cli("simulate", cell.PAPER_SCENARIO, "--out", whole, "--no-ablations",
               "--stop-time", "0.4", *args)[0] == 0
    assert cli("simulate", cell.PAPER_SCENARIO, "--out", part, "--stop-time", "0.2",
               "--save-state", state, *args)[0] == 0
    assert cli("simulate", cell.PAPER_SCENARIO, "--out", part, "--stop-time", "0.4",
               "--resume", state, *args)[0] == 0
    a = (whole / "paper_simulation.npy").read_bytes()
    assert a == (part / "paper_simulation.npy").read_bytes()
    assert np.load(whole / "paper_simulation.npy").shape == (121,)
