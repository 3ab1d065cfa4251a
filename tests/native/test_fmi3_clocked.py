"""dist/fmi3/ControllerNativeClocked.fmu: the controller whose samples are the activations of
an FMI 3.0 input clock (fmus/native/fmi3clocked.c), and the master that activates it
(orchestration/master/clocks.py).

What must hold: fmpy's validator finds nothing; the FMU declares a fixed periodic input
clock whose interval is the parameter T; a cell with it gives the cell with the unclocked
controller bit for bit under both coupling orders, at the paper's period and at another;
the FMU refuses a step across an instant it was not activated at and an activation at a
time that is no instant; the master refuses clocks it cannot drive before anything runs."""
from __future__ import annotations

import ctypes
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

T = 1.0 / 300.0
CLOCK_VR = 1000


@pytest.fixture(scope="module")
def clocked(dist):
    fmu = dist / "fmi3" / "ControllerNativeClocked.fmu"
    if not fmu.exists():
        pytest.skip("the native FMUs were not built (no C compiler)")
    return fmu


def test_fmpy_validate_reports_no_problem(clocked):
    assert validate_fmu(str(clocked)) == []


def test_it_declares_a_fixed_periodic_input_clock_of_interval_T(clocked):
    md = read_model_description(str(clocked))
    assert md.coSimulation.hasEventMode
    (clock,) = [v for v in md.modelVariables if v.type == "Clock"]
    assert (clock.name, clock.valueReference, clock.causality) == ("sample", CLOCK_VR, "input")
    assert clock.intervalVariability == "fixed" and clock.intervalDecimal is None
    # the other variables are those of the unclocked FMI 3.0 twin
    twin = read_model_description(str(clocked.parent / "ControllerNative.fmu"))
    assert [(v.name, v.valueReference, v.type, v.causality) for v in twin.modelVariables] == \
        [(v.name, v.valueReference, v.type, v.causality) for v in md.modelVariables
         if v.type != "Clock"]


def test_alone_without_event_mode_it_samples_as_the_unclocked_twin(clocked):
    """An importer that knows no clocks (fmpy's simulate_fmu: eventModeUsed = false) gets
    the unclocked FMU's outputs bit for bit."""
    a = simulate_fmu(str(clocked), stop_time=0.5, output_interval=T)
    b = simulate_fmu(str(clocked.parent / "ControllerNative.fmu"), stop_time=0.5,
                     output_interval=T)
    assert len(a) == len(b) > 100
    for name in b.dtype.names:
        assert np.array_equal(a[name], b[name]), name


def _open(fmu, period=None, logged=None):
    md = read_model_description(str(fmu))
    f = FMU3Slave(guid=md.guid, unzipDirectory=extract(str(fmu)),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="c")

    def log(env, status, category, message):
        if logged is not None:
            logged.append(message.decode())
    f.instantiate(eventModeUsed=True, logMessage=log)
    if period is not None:
        f.setFloat64([0], [period])
    f.enterInitializationMode(startTime=0.0)
    return f


def _interval(f):
    iv, q = (ctypes.c_double * 1)(), (ctypes.c_int * 1)()
    f.getIntervalDecimal((ctypes.c_uint32 * 1)(CLOCK_VR), iv, q)
    return iv[0], q[0]


@pytest.mark.parametrize("period", [None, 2 * T])
def test_its_interval_is_the_parameter_T(clocked, period):
    f = _open(clocked, period)
    try:
        interval, qualifier = _interval(f)
        assert interval == (T if period is None else period)
        assert qualifier == 2              # fmi3IntervalChanged: known in initialization
        f.exitInitializationMode()
        assert _interval(f) == (interval, 1)    # fmi3IntervalUnchanged from then on
    finally:
        f.freeInstance()


def test_a_step_across_an_instant_not_activated_is_refused(clocked):
    logged = []
    f = _open(clocked, logged=logged)
    try:
        f.exitInitializationMode()          # the initial Event Mode
        f.setClock([CLOCK_VR], [True])
        assert f.getClock([CLOCK_VR]) == [True]
        f.updateDiscreteStates()
        f.enterStepMode()
        f.doStep(0.0, T)                    # the activated instant 0 only
        with pytest.raises(Exception):
            f.doStep(T, 2 * T)              # the instant T was not activated
        assert "holds the instant 0.0033333333333333335 s of the clock 'sample', which was " \
               "not activated" in logged[-1]
    finally:
        f.freeInstance()


def test_an_activation_at_no_instant_is_refused(clocked):
    logged = []
    f = _open(clocked, logged=logged)
    try:
        f.exitInitializationMode()
        f.setClock([CLOCK_VR], [True])
        f.updateDiscreteStates()
        f.enterStepMode()
        f.doStep(0.0, T / 2)                # the instant 0, activated; T is not in the step
        f.enterEventMode()
        with pytest.raises(Exception):
            f.setClock([CLOCK_VR], [True])  # t = T/2 is no instant
        assert "t = 0.0016666666666666668 s is no such instant" in logged[-1]
    finally:
        f.freeInstance()


def _columns(rec):
    return {n: rec[n].view(np.uint64) for n in rec.dtype.names}


@pytest.mark.parametrize("scenario, period, divisor", [
    ("paper_native", None, None), ("paper_jacobi", None, None), ("paper_native", 2 * T, None),
    ("paper_native", None, 2)])
def test_the_clocked_controller_gives_the_unclocked_cell_bit_for_bit(dist_system, tmp_path,
                                                                     scenario, period, divisor):
    """The cell with the clocked controller (the master activating its clock at every
    instant, Event Mode around the exchange) against the cell with the unclocked FMI 3.0
    controller: under Gauss-Seidel (paper_native) and Jacobi (paper_jacobi), at the paper's
    300 Hz and at 150 Hz (the step follows the period), and with the plant and the process
    exchanging twice per controller period (the controller stepped every other micro
    step)."""
    from orchestration.scenario.scenario import load
    from orchestration.simulate import run as simulate
    from orchestration.ssp.cell import SCENARIOS
    fmi3 = dist_system / "fmi3"
    if not (fmi3 / "ControllerNativeClocked.fmu").exists():
        pytest.skip("the native FMUs were not built (no C compiler)")
    # both sampled roles sample at the controller's period
    overrides = None if period is None else {"Controller": {"T": period},
                                             "Trajectory": {"T": period}}
    out = {}
    for label in ("ControllerNative", "ControllerNativeClocked"):
        sc = load(SCENARIOS / f"{scenario}.toml")
        sc.stop_time = 1.0
        if divisor is not None:
            sc.coupling_divisor = divisor
        rec, _, _ = simulate.run_one(sc, dist_system / sc.system, tmp_path / f"{label}.csv",
                                     overrides=overrides,
                                     components={"Controller": fmi3 / f"{label}.fmu"})
        out[label] = rec.result()
    a, b = out["ControllerNative"], out["ControllerNativeClocked"]
    assert len(a) == len(b) == round(1.0 / (period or T)) + 1
    assert _columns(a).keys() == _columns(b).keys()
    for name, col in _columns(a).items():
        assert np.array_equal(col, _columns(b)[name]), name
    assert (tmp_path / "ControllerNative.csv").read_bytes() == \
        (tmp_path / "ControllerNativeClocked.csv").read_bytes()


def _with_clock(src, dest, **attrs):
    """A copy of the clocked FMU whose Clock element has the attributes ``attrs``."""
    with zipfile.ZipFile(src) as z:
        entries = {n: z.read(n) for n in z.namelist()}
    root = ET.fromstring(entries["modelDescription.xml"])
    clock = root.find("ModelVariables/Clock")
    for k, v in attrs.items():
        clock.set(k, v)
    entries["modelDescription.xml"] = ET.tostring(root, encoding="UTF-8", xml_declaration=True)
    with zipfile.ZipFile(dest, "w") as z:
        for n, data in entries.items():
            z.writestr(n, data)
    return dest


@pytest.mark.parametrize("attrs, words", [
    ({"intervalVariability": "tunable"}, "input clock 'sample' is tunable (intervalVariability)"
                                         ": the master activates periodic clocks only"),
    ({"causality": "output"}, "has the output clock 'sample': the master activates input "
                              "clocks only"),
])
def test_the_master_refuses_clocks_it_cannot_drive(dist_system, tmp_path, attrs, words):
    from orchestration.scenario.scenario import load
    from orchestration.simulate import run as simulate
    from orchestration.ssp.archive import SystemFileError
    from orchestration.ssp.cell import SCENARIOS
    src = dist_system / "fmi3" / "ControllerNativeClocked.fmu"
    if not src.exists():
        pytest.skip("the native FMUs were not built (no C compiler)")
    fmu = _with_clock(src, tmp_path / "Other.fmu", **attrs)
    sc = load(SCENARIOS / "paper_native.toml")
    sc.stop_time = 0.1
    with pytest.raises(SystemFileError, match="the system is not fit to run") as exc:
        simulate.run_one(sc, dist_system / sc.system, tmp_path / "x.csv",
                         components={"Controller": fmu})
    assert words in str(exc.value)


def test_instants_between_communication_points_are_refused(clocked):
    """An interval or a shift that is not a whole number of the FMU's steps: some
    activations would fall between communication points."""
    from orchestration.master.clocks import make_schedule
    from orchestration.ssp.wiring import read_model
    info = read_model(clocked)
    assert make_schedule("Controller", info, [2 * T], [T], T).due(3) == [CLOCK_VR]
    assert make_schedule("Controller", info, [2 * T], [T], T).due(2) == []
    with pytest.raises(ValueError, match=r"Controller: the interval 0\.005 s of its clock "
                       r"'sample' is not a multiple of its communication step"):
        make_schedule("Controller", info, [0.005], [0.0], T)
    with pytest.raises(ValueError, match=r"the shift 0\.001 s of its clock 'sample'"):
        make_schedule("Controller", info, [T], [0.001], T)


def test_the_swap_tutorials_clocked_controller_runs_as_written(dist_system, tmp_path):
    """docs/swap.md's command with the clocked controller gives the CSV of the same command
    with the unclocked FMI 3.0 controller."""
    from tests.swap.test_tutorial import ROOT, blocks, sh
    if not (dist_system / "fmi3" / "ControllerNativeClocked.fmu").exists():
        pytest.skip("the native FMUs were not built (no C compiler)")
    (tmp_path / "dist").symlink_to(dist_system)
    (tmp_path / "scenarios").symlink_to(ROOT / "scenarios")
    (line,) = [line for b in blocks("sh") for line in b.strip().splitlines()
               if "ControllerNativeClocked" in line]
    for label, cmd in (("clocked", line),
                       ("twin", line.replace("ControllerNativeClocked", "ControllerNative"))):
        r = sh(cmd + f" --out {label}", tmp_path)
        assert r.returncode == 0, r.stderr
    assert (tmp_path / "clocked" / "paper_native+Controller=ControllerNativeClocked.csv"
            ).read_bytes() == \
        (tmp_path / "twin" / "paper_native+Controller=ControllerNative.csv").read_bytes()
