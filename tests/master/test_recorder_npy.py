"""The .npy results file: numpy.load gives back the values the CSV holds, bit for bit, with
the CSV's column names; it is loadable with the rows flushed before a kill; it continues a
file of the same columns only."""
from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest
from fmpy.util import read_csv
from test_recorder import AWKWARD

from orchestration.master.recorder import CsvRecorder, NpyRecorder, OutputError, recorder_for


def _same(a, b) -> bool:
    """Bit for bit, NaN aside: the text "nan" drops the sign bit a binary NaN keeps (the
    master records no NaN: a non-finite output fails the run)."""
    nan = np.isnan(a)
    return bool(np.array_equal(nan, np.isnan(b))
                and np.array_equal(a[~nan].view(np.int64), b[~nan].view(np.int64)))


def _record(rec, n=len(AWKWARD)):
    rng = np.random.default_rng(11)
    for i in range(n):
        v = AWKWARD[i % len(AWKWARD)]
        rec.sample(i * 0.1, [v, float(rng.normal()) * 10.0 ** rng.integers(-300, 300), -v])


def test_npy_loads_to_the_csv_parse_bit_for_bit(tmp_path):
    columns = ["A.x", "A.y[1]", "B.z"]
    with CsvRecorder(tmp_path / "r.csv", columns, flush_every=3) as csv:
        _record(csv)
    with NpyRecorder(tmp_path / "r.npy", columns, flush_every=3) as npy:
        _record(npy)
        ours = npy.result()
    theirs = read_csv(str(tmp_path / "r.csv"))
    loaded = np.load(tmp_path / "r.npy")
    assert loaded.dtype.names == theirs.dtype.names == ("time", *columns)
    assert loaded.shape == theirs.shape == ours.shape == (len(AWKWARD),)
    for name in theirs.dtype.names:
        assert _same(loaded[name], theirs[name]), name
        assert _same(ours[name], theirs[name]), name


def test_the_recorder_follows_the_suffix(tmp_path):
    assert type(recorder_for(tmp_path / "a.npy", ["x"])) is NpyRecorder
    assert type(recorder_for(tmp_path / "a.csv", ["x"])) is CsvRecorder


def test_a_killed_run_keeps_a_loadable_file_of_the_flushed_rows(tmp_path):
    """450 rows sampled, flushed every 200, the file's buffer written out and the process
    ended without closing it: numpy.load gives the 400 rows of the last flush, exactly
    those written."""
    path = tmp_path / "k.npy"
    code = textwrap.dedent(f"""
        import os
        from orchestration.master.recorder import NpyRecorder
        rec = NpyRecorder({str(path)!r}, ["x", "y"], flush_every=200)
        for i in range(450):
            rec.sample(i * 0.25, [i / 3.0, -i * 1e-300])
        rec._f.flush()                # the last 50 rows on disk too, past the header's count
        os._exit(0)
    """)
    subprocess.run([sys.executable, "-c", code], check=True)
    assert path.stat().st_size > 450 * 3 * 8
    res = np.load(path)
    assert res.shape == (400,)
    i = np.arange(400)
    assert np.array_equal(res["time"], i * 0.25)
    assert np.array_equal(res["x"], i / 3.0) and np.array_equal(res["y"], -i * 1e-300)


def test_continuing_a_file(tmp_path):
    path = tmp_path / "c.npy"
    with NpyRecorder(path, ["x"]) as rec:
        for i in range(5):
            rec.sample(i * 1.0, [i * 2.0])
    with NpyRecorder(path, ["x"], append=True) as rec:
        rec.skip = 1                    # the resume point is the file's last row
        for i in range(4, 8):
            rec.sample(i * 1.0, [i * 2.0])
    res = np.load(path)
    assert np.array_equal(res["time"], np.arange(8.0)) and np.array_equal(res["x"], 2 * np.arange(8.0))


@pytest.mark.parametrize("columns,content", [(["y"], None), (["x"], b"not an npy file")])
def test_continuing_another_file_is_refused(tmp_path, columns, content):
    path = tmp_path / "o.npy"
    with NpyRecorder(path, ["x"]) as rec:
        rec.sample(0.0, [1.0])
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(OutputError, match="cannot continue .*o.npy"):
        NpyRecorder(path, columns, append=True)
