"""The CSV recorder's read-back is fmpy's reading of the same file, bit for bit."""
import math

import numpy as np
from fmpy.util import read_csv

from orchestration.master.recorder import CsvRecorder

AWKWARD = [0.1, -0.0, 2.0, 1e-310, -1.7976931348623157e308, 5e-324, 1 / 3, math.pi * 1e17,
           float("inf"), -float("inf"), float("nan"), 123456789.123456789]


def test_result_equals_fmpy_read_csv_bit_for_bit(tmp_path):
    rng = np.random.default_rng(7)
    columns = ["A.x", "A.y[1]", "B.z"]
    path = tmp_path / "r.csv"
    with CsvRecorder(path, columns, flush_every=3) as rec:
        for i, v in enumerate(AWKWARD):
            rec.sample(i * 0.1, [v, float(rng.normal()) * 10.0 ** rng.integers(-300, 300), -v])
        ours = rec.result()
    theirs = read_csv(str(path))
    assert ours.dtype == theirs.dtype
    assert ours.shape == theirs.shape == (len(AWKWARD),)
    for name in theirs.dtype.names:
        assert np.array_equal(ours[name].view(np.int64), theirs[name].view(np.int64)), name


def test_result_of_one_row(tmp_path):
    with CsvRecorder(tmp_path / "one.csv", ["A.x"]) as rec:
        rec.sample(0.0, [1.5])
        res = rec.result()
    assert res.shape == (1,) and res["time"][0] == 0.0 and res["A.x"][0] == 1.5
