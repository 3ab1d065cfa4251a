"""The stepping loop calls the FMU library's own functions (orchestration/master/instance.py
``Instance.calls``) where nothing watches fmpy's calls, and fmpy's where something does:
both give the same run, bit for bit."""
from __future__ import annotations

import ctypes
import tempfile
from pathlib import Path

import numpy as np
import pytest

from orchestration.master import master as M
from orchestration.master.recorder import MemoryRecorder
from orchestration.scenario.scenario import load
from orchestration.simulate import run
from orchestration.ssp import cell
from orchestration.ssp.ssd import read_ssp


def _run(ssp: Path, watch: bool):
    sc = load(cell.PAPER_SCENARIO)
    with tempfile.TemporaryDirectory() as tmp:
        spec = read_ssp(ssp, Path(tmp))
        run._apply_master_settings(spec, sc)
        with M.Master(spec, overrides=sc.parameters) as m:
            m.initialize()
            logged: list[str] = []
            if watch:
                for inst in m.instances.values():
                    inst.fmu.fmiCallLogger = logged.append
            kinds = {n: type(inst.calls().component) for n, inst in m.instances.items()}
            rec = MemoryRecorder([f"{c}.{n}" for c, n, _ in m.columns])
            m.run(0.3, rec)
    return rec.result(), kinds, logged


@pytest.mark.parametrize("ssp", ["DeburringSystem.ssp", "DeburringSystemNative.ssp"])
def test_the_librarys_functions_give_fmpys_run(dist_system, ssp):
    direct, kinds, _ = _run(dist_system / ssp, watch=False)
    through_fmpy, kinds_fmpy, logged = _run(dist_system / ssp, watch=True)
    assert set(kinds.values()) == {ctypes.c_void_p} and set(kinds_fmpy.values()) == {int}
    assert sum(msg.startswith("fmi2DoStep") for msg in logged) == 4 * 90     # 0.3 s at 1/300
    assert direct.dtype == through_fmpy.dtype and len(direct) == 91
    for name in direct.dtype.names:
        assert np.array_equal(direct[name], through_fmpy[name]), name
