"""The sensed experiment with the C twin of every role (scenarios/paper_experiment_sensed_native
.toml -> DeburringSystemSensedNative.ssp: PlantNative, ProcessNative, TrajectoryNative,
ControllerNative, SensorsNative): the sensed scenario but for the system file; the SSP is the
sensed cell with every source swapped for its C twin, no Python inside; with the encoders'
quantization off (the noise on: SensorsNative draws numpy's numbers) every recorded column
stays within 1e-9 of its largest magnitude of the Python sensed cell's; with every
imperfection on, the experiment and the experiment with the computation delay meet the
scenario's criteria.

With the quantization on the two cells agree in their figures, not sample by sample: the
twins' rounding (about 1e-11 of a signal) moves a joint angle across an encoder count now
and then (first at 0.23 s in the experiment), and from there the two runs are two runs of
the same noisy experiment (fmus/sensors/native/readme.md)."""
from __future__ import annotations

import io
import tempfile
import zipfile
from pathlib import Path

import numpy as np
import pytest

from orchestration.analysis import figures as report
from orchestration.scenario import expect
from orchestration.scenario.scenario import load
from orchestration.simulate import run
from orchestration.ssp import cell
from orchestration.ssp.ssd import read_ssp
from orchestration.ssp.wiring import check_system
from orchestration.validate.checks import ssp_schema_problems

SENSED = cell.SCENARIOS / "paper_experiment_sensed.toml"
NATIVE = cell.SCENARIOS / "paper_experiment_sensed_native.toml"
#: the largest |native - Python| of a recorded column over its largest |Python| (measured
#: 5.0e-11 over 2 s, 6.2e-11 over 12 s, in Plant.dq_f[4]; tests/native/cell_figures.py RTOL)
RTOL = 1e-9


@pytest.fixture(scope="module")
def native_ssp(dist_system) -> Path:
    ssp = dist_system / "DeburringSystemSensedNative.ssp"
    if not ssp.exists():
        pytest.skip("DeburringSystemSensedNative.ssp was not built (no C compiler)")
    return ssp


def test_the_scenario_is_the_sensed_one_on_the_native_cell():
    a, b = load(SENSED), load(NATIVE)
    assert b.system == "DeburringSystemSensedNative.ssp"
    skip = ("name", "path", "description", "system")
    assert {k: v for k, v in a.__dict__.items() if k not in skip} == \
        {k: v for k, v in b.__dict__.items() if k not in skip}


def test_the_ssp_is_the_sensed_cell_with_every_c_twin(dist_system, native_ssp):
    assert ssp_schema_problems(native_ssp) == []
    with tempfile.TemporaryDirectory() as t1, tempfile.TemporaryDirectory() as t2:
        a = read_ssp(dist_system / "DeburringSystemSensed.ssp", Path(t1))
        b = read_ssp(native_ssp, Path(t2))
        assert [c.source for c in b.components] == \
            [f"resources/{c.name}Native.fmu" for c in a.components]
        assert "Sensors" in [c.name for c in b.components]
        assert a.connections == b.connections
        assert [(c.name, c.parameters, c.step_divisor) for c in a.components] == \
            [(c.name, c.parameters, c.step_divisor) for c in b.components]
        assert check_system(b) == []
    with zipfile.ZipFile(native_ssp) as z:              # C binaries and sources, no Python
        for c in b.components:
            with zipfile.ZipFile(io.BytesIO(z.read(c.source))) as fmu:
                names = fmu.namelist()
            assert any(n.startswith("binaries/") for n in names), c.name
            assert not any(n.endswith(".py") for n in names), (c.name, names)


def test_without_quantization_the_native_cell_is_the_python_cell(dist_system, native_ssp,
                                                                 tmp_path):
    """The gauges' and the force sensor's noise on, the encoders exact: 2 s of both cells."""
    ov = {"Sensors": {"quantization": 0}}
    out = {}
    for label, path in (("python", SENSED), ("native", NATIVE)):
        sc = load(path)
        sc.stop_time = 2.0
        rec, _, _ = run.run_one(sc, dist_system / sc.system, tmp_path / f"{label}.csv",
                                overrides=ov)
        out[label] = rec.result()
    py, c = out["python"], out["native"]
    assert py.dtype.names == c.dtype.names and len(c) == 601
    np.testing.assert_array_equal(py["time"], c["time"])
    assert np.ptp(py["Sensors.lambda"] - py["Process.lambda"]) > 0.01    # the noise is in
    for n in py.dtype.names:
        scale = np.max(np.abs(py[n]))
        assert np.max(np.abs(c[n] - py[n])) <= RTOL * scale, n


@pytest.mark.parametrize("label", ["full", "all_with_delay"])
def test_the_native_experiment_meets_its_criteria(native_ssp, tmp_path, label):
    """12 s, every imperfection on (and, for all_with_delay, the drives' limits and the
    torque of sample k applied from k + 1), against the scenario's own criteria."""
    sc = load(NATIVE)
    ov = sc.ablations.get(label, {})
    rec, fig, _ = run.run_one(sc, native_ssp, tmp_path / f"{label}.npy", overrides=ov)
    window, _ = report.summary_window(sc.summary, sc.stop_time)
    s = report.summarize(rec.result(), fig["Controller.lambda_d"], fig["Trajectory.f_td"],
                         fig["Trajectory.b3"], **window)
    outcomes = expect.check(sc, {label: {**s, "status": "ok"}})
    assert len(outcomes) == len(sc.expect[label]) == 4
    assert all(o.ok for o in outcomes), [o.line() for o in outcomes]
