"""The compiled stepping loop (orchestration/master/loop.c) against the Python loop, the
reference path: the same results files byte for byte and the same FMU states at the end,
under Gauss-Seidel, Jacobi and multirate coupling, with native and with Python FMUs; the
CSV text of its rows against Python's ``%.17g``; the fallback to the Python loop, said."""
from __future__ import annotations

import ctypes
import struct
from pathlib import Path

import numpy as np
import pytest

from orchestration.master import compiled
from orchestration.master.master import Master
from orchestration.master.recorder import recorder_for
from orchestration.scenario.scenario import load
from orchestration.simulate import run as R
from orchestration.ssp.cell import PAPER_SCENARIO
from orchestration.ssp.ssd import read_ssp


@pytest.fixture(scope="module")
def lib(dist_system):
    """The library the build compiled (the dist fixture's build compiles it too)."""
    lib, why = compiled.library()
    if lib is None:
        pytest.skip(why)
    return lib


def _run(tmp: Path, ssp: Path, loop: str, stop: float, fmt: str = "npy", algorithm=None,
         divisor=None, output_every=None, split=None):
    """One run of the paper scenario's settings on ``ssp``: (the loop it stepped in, the
    results file's bytes, the master's state at the end). ``split``: stop there first and
    go on in the other loop."""
    sc = load(PAPER_SCENARIO)
    sc.stop_time = stop
    if divisor:
        sc.coupling_divisor = divisor
    spec = read_ssp(ssp, tmp / "ssp")
    R._apply_master_settings(spec, sc)
    out = tmp / f"r.{fmt}"
    with Master(spec, overrides=sc.parameters, algorithm=algorithm, loop=loop) as m:
        m.initialize()
        rec = recorder_for(out, [f"{c}.{n}" for c, n, _ in m.columns])
        every = output_every or max(1, m.N // spec.output_divisor)
        used = []
        if split is not None:
            m.run(split, rec, output_every=every)
            used.append(m.stepping)
            m.loop = "python" if loop == "auto" else "auto"
            rec.skip = 1                 # the row at the split point, recorded again
        m.run(stop, rec, output_every=every)
        used.append(m.stepping)
        rec.close()
        return used, out.read_bytes(), m.get_state()


CASES = {
    "gauss-seidel": dict(stop=1.0),
    "jacobi": dict(stop=1.0, algorithm="jacobi"),
    "multirate gauss-seidel, every micro step recorded": dict(stop=0.5, divisor=3,
                                                              output_every=1),
    "multirate jacobi": dict(stop=0.5, divisor=4, algorithm="jacobi"),
}


@pytest.mark.parametrize("case", list(CASES))
def test_the_native_cell_steps_the_same_in_c_and_in_python(tmp_path, dist_system, lib, case):
    ssp = dist_system / "DeburringSystemNative.ssp"
    kw = CASES[case]
    used, a, state_a = _run(tmp_path / "py", ssp, "python", **kw)
    used_c, b, state_b = _run(tmp_path / "c", ssp, "auto", **kw)
    assert used == ["python"] and used_c == ["compiled"]
    assert len(a) > 1000 and a == b
    assert state_a == state_b                    # every FMU's state, serialized, too


def test_the_python_cell_steps_the_same_in_c_and_in_python(tmp_path, dist_system, lib):
    """The pythonfmu FMUs, called from C (each call takes the GIL itself), CSV recorded."""
    ssp = dist_system / "DeburringSystem.ssp"
    used, a, state_a = _run(tmp_path / "py", ssp, "python", 0.2, fmt="csv")
    used_c, b, state_b = _run(tmp_path / "c", ssp, "auto", 0.2, fmt="csv")
    assert used == ["python"] and used_c == ["compiled"]
    assert a.count(b"\n") == 1 + 61 and a == b and state_a == state_b


@pytest.mark.parametrize("first", ["auto", "python"])
def test_a_run_continued_in_the_other_loop_equals_one_run(tmp_path, dist_system, lib, first):
    """The plans' state (which reads are up to date, which sets pending) goes from one loop
    to the other: half a run in each is one run."""
    ssp = dist_system / "DeburringSystemNative.ssp"
    _, whole, state = _run(tmp_path / "one", ssp, "python", 0.6, fmt="csv")
    used, split, state2 = _run(tmp_path / "two", ssp, first, 0.6, fmt="csv", split=0.3)
    assert sorted(used) == ["compiled", "python"]
    assert split == whole and state2 == state


def test_the_rows_csv_text_is_pythons_percent_17g(lib):
    """Every kind of double: random bit patterns (subnormals, huge and tiny), values of
    every decade, powers of ten and their neighbours, and halfway cases of the 17th digit
    (m / 4 with m odd and 17 digits: the exact value ends in ...25 or ...75)."""
    rng = np.random.default_rng(7)
    vals = [struct.unpack("<d", struct.pack("<Q", int(b)))[0]
            for b in rng.integers(0, 2 ** 63, size=20000, dtype=np.uint64)]
    vals += list(rng.normal(size=20000) * 10.0 ** rng.integers(-14, 19, size=20000))
    p10 = np.array([10.0 ** k for k in range(-13, 19)])
    vals += list(p10) + list(np.nextafter(p10, 0)) + list(np.nextafter(p10, np.inf))
    for j in (1, 2, 3, 5, 8):
        m = rng.integers(2 ** 52, 2 ** 53, size=2000) | 1
        vals += [float(int(x)) / 2 ** j for x in m] + [float(int(x)) * 2 ** j for x in m]
    vals += [0.0, -0.0, 5e-324, -2.2250738585072014e-308, 1.7976931348623157e308,
             float("inf"), -float("inf"), float("nan"), 0.1, 1 / 3, 2.0 / 3, 1e-5, 1e-4, 1e16,
             1e17]
    vals = [float(v) for v in vals]
    vals += [-v for v in vals]
    width = 10
    vals += [0.0] * (-len(vals) % width)
    text = bytes(compiled.csv_text(np.array(vals).reshape(-1, width))).decode()
    fmt = ",".join(["%.17g"] * width) + "\n"
    assert text == "".join(fmt % tuple(vals[i:i + width]) for i in range(0, len(vals), width))


def test_without_the_library_the_master_steps_in_python_and_says_why(tmp_path, dist_system,
                                                                     monkeypatch):
    monkeypatch.setattr(compiled, "LIBRARY", tmp_path / "nowhere" / compiled.LIBRARY.name)
    monkeypatch.setattr(compiled, "_LIB", [])
    spec = read_ssp(dist_system / "DeburringSystemNative.ssp", tmp_path / "ssp")
    with Master(spec) as m:
        m.initialize()
        m.run(0.1)
        assert m.stepping == "python"
        assert m.stepping_note == (f"the compiled stepping loop is not built ({compiled.LIBRARY.name}"
                                   ": `deburr build` compiles it, with a C compiler)")


def test_a_library_of_other_sources_is_not_used(tmp_path, dist_system, lib, monkeypatch):
    """A library whose fingerprint is not that of the sources beside it (they changed since
    the build) is refused, not called with structures of another layout."""
    other = tmp_path / "src.c"
    other.write_text("/* other sources */\n")
    monkeypatch.setattr(compiled, "SOURCES", compiled.SOURCES + (other,))
    monkeypatch.setattr(compiled, "_LIB", [])
    lib2, why = compiled.library()
    assert lib2 is None and why == (f"the compiled stepping loop {compiled.LIBRARY.name} is built "
                                    "from other sources: run `deburr build`")


def test_fmi3_fmus_are_stepped_in_python_with_the_reason(tmp_path, dist_system, lib):
    spec = read_ssp(dist_system / "fmi3" / "DeburringSystemNative.ssp", tmp_path / "ssp")
    with Master(spec) as m:
        m.initialize()
        m.run(0.1)
        assert m.stepping == "python"
        assert m.stepping_note.endswith("is an FMI 3.0 FMU: the compiled loop steps FMI 2.0 "
                                        "co-simulation FMUs")


def test_the_build_without_a_compiler_says_the_master_steps_in_python(monkeypatch, capsys,
                                                                       tmp_path):
    from orchestration.build.loop import build_loop
    monkeypatch.setenv("CC", str(tmp_path / "no-such-cc"))
    before = compiled.LIBRARY.stat().st_mtime_ns if compiled.LIBRARY.exists() else None
    assert build_loop() == []
    err = capsys.readouterr().err
    assert err == (f"deburr: note: no C compiler (CC = '{tmp_path / 'no-such-cc'}': "
                   f"'{tmp_path / 'no-such-cc'}' is not found): the compiled stepping loop "
                   f"({compiled.LIBRARY.name}) not built; the master steps in Python\n")
    after = compiled.LIBRARY.stat().st_mtime_ns if compiled.LIBRARY.exists() else None
    assert after == before                       # an existing library is left as it is


def test_the_library_is_reproducible(tmp_path, lib):
    """Built again from the same sources: the same bytes."""
    from orchestration.build.loop import build_loop
    before = compiled.LIBRARY.read_bytes()
    build_loop()
    assert compiled.LIBRARY.read_bytes() == before
    assert ctypes.CDLL(str(compiled.LIBRARY)).dl_layout() == compiled.LAYOUT
