"""FMU tier: every FMU builds, passes fmpy's validator with 0 problems, declares units,
and, simulated with fmpy, gives exactly what the pure functions give when stepped
directly (the slaves are thin wrappers)."""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

FMUS = ["Plant", "Process", "Trajectory", "Controller"]


@pytest.mark.parametrize("name", FMUS)
def test_fmpy_validate_reports_no_problem(dist, name):
    assert validate_fmu(str(dist / "fmus" / f"{name}.fmu")) == []


@pytest.mark.parametrize("name", FMUS)
def test_every_real_has_a_description_and_the_interface_units(dist, name):
    with zipfile.ZipFile(dist / "fmus" / f"{name}.fmu") as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    units = {u.get("name") for u in root.iter("Unit")}
    for sv in root.iter("ScalarVariable"):
        assert sv.get("description"), sv.get("name")
        real = sv.find("Real")
        if real is not None and real.get("unit"):
            assert real.get("unit") in units
    iu = root.find("ModelStructure/InitialUnknowns")
    assert iu is not None and len(iu) > 0


@pytest.mark.parametrize("name", FMUS)
def test_every_python_file_has_the_bytecode_of_its_source(dist, name):
    """The pycs the build adds (orchestration/build/fmus.py, bytecode) are checked-hash pycs of
    this interpreter for exactly the sources beside them: Python would use them, and an
    edited source would be compiled again rather than run stale."""
    import importlib.util
    with zipfile.ZipFile(dist / "fmus" / f"{name}.fmu") as z:
        files = {n: z.read(n) for n in z.namelist()}
    sources = [n for n in files if n.startswith("resources/") and n.endswith(".py")]
    assert len(sources) > 5
    for n in sources:
        pyc = importlib.util.cache_from_source(n)
        data = files[pyc]
        assert data[:4] == importlib.util.MAGIC_NUMBER, n
        assert int.from_bytes(data[4:8], "little") == 0b11, n      # hash-based, checked
        assert data[8:16] == importlib.util.source_hash(files[n]), n


def test_plant_interface_names(dist):
    with zipfile.ZipFile(dist / "fmus" / "Plant.fmu") as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    by = {sv.get("name"): sv for sv in root.iter("ScalarVariable")}
    for p in "l1 l2 rho1 rho2 EI1 EI2 m_h2 J_h1 J_h2 m_p J_p zeta".split():
        assert by[p].get("causality") == "parameter"
    for i in (1, 2):
        assert by[f"tau[{i}]"].get("causality") == "input"
        assert by[f"F_tip[{i}]"].get("causality") == "input"
        assert by[f"tau[{i}]"].find("Real").get("unit") == "N.m"
    for i in range(1, 5):
        assert by[f"mode_freq[{i}]"].get("causality") == "calculatedParameter"
        assert by[f"q_f[{i}]"].get("causality") == "output"
    for n in ("q_r", "dq_r", "x_tip", "v_tip", "strain"):
        for i in (1, 2):
            assert by[f"{n}[{i}]"].get("causality") == "output"


def test_plant_outputs_read_one_by_one_equal_those_read_together(dist, tmp_path):
    """The plant computes its outputs on read, per group (tip; joint and modal
    coordinates; strain, tip deflection, energy): read one at a time in reverse order
    (each group first reached through another output) they equal one read of all, and
    the energy is the model's total energy of the state the coordinates give."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    from fmus.plant import model
    from fmus.plant.slave import PlantFmuParams
    path = str(dist / "fmus" / "Plant.fmu")
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outs = [v.name for v in md.modelVariables if v.causality == "output"]
    unz = extract(path, str(tmp_path / "unz"))
    fmus = []
    for name in ("together", "one_by_one"):
        f = FMU2Slave(guid=md.guid, unzipDirectory=unz, instanceName=name,
                      modelIdentifier=md.coSimulation.modelIdentifier)
        f.instantiate()
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        f.exitInitializationMode()
        fmus.append(f)
    try:
        h = 1e-3
        for k in range(20):
            for f in fmus:
                f.setReal([vr["tau[1]"], vr["tau[2]"], vr["F_tip[1]"], vr["F_tip[2]"]],
                          [0.3 * math.sin(k), -0.2, 0.5, -0.1 * k])
                f.doStep(k * h, h)
            together = dict(zip(outs, fmus[0].getReal([vr[n] for n in outs])))
            alone = {n: fmus[1].getReal([vr[n]])[0] for n in reversed(outs)}
            assert alone == together, k
        arm = model.build(PlantFmuParams())
        x = np.array([together[f"q_r[{i}]"] for i in (1, 2)]
                     + [together[f"q_f[{i}]"] for i in range(1, 5)]
                     + [together[f"dq_r[{i}]"] for i in (1, 2)]
                     + [together[f"dq_f[{i}]"] for i in range(1, 5)])
        assert together["energy"] == pytest.approx(model.total_energy(arm, x), rel=1e-13)
    finally:
        for f in fmus:
            f.terminate()
            f.freeInstance()


def test_plant_fmu_equals_pure_functions(dist):
    """A sinusoidal torque input through fmpy.simulate_fmu == model.step on the same grid."""
    from fmus.plant import model
    from fmus.plant.slave import PlantFmuParams
    h, n = 1e-3, 200
    t = np.arange(n + 1) * h
    sig = np.zeros(n + 1, dtype=[("time", float), ("tau[1]", float), ("tau[2]", float)])
    sig["time"] = t
    sig["tau[1]"] = 0.5 * np.sin(2 * np.pi * 3 * t)
    sig["tau[2]"] = -0.2 * np.cos(2 * np.pi * 5 * t)
    res = simulate_fmu(str(dist / "fmus" / "Plant.fmu"), stop_time=n * h, step_size=h,
                       output_interval=h, input=sig)
    assert np.array_equal(res["time"], t)
    p = PlantFmuParams()
    arm = model.build(p)
    x = model.initial_state(arm)
    n_sub = max(1, math.ceil(h / p.h_max - 1e-9))
    xs = [x]
    for k in range(n):
        x = model.step(arm, x, [sig["tau[1]"][k], sig["tau[2]"][k]], [0.0, 0.0], h, n_sub,
                       method="rk4")
        xs.append(x)
    xs = np.array(xs)
    for i in range(2):
        np.testing.assert_allclose(res[f"q_r[{i + 1}]"], xs[:, i], rtol=0, atol=1e-12)
    for i in range(4):
        np.testing.assert_allclose(res[f"q_f[{i + 1}]"], xs[:, 2 + i], rtol=0, atol=1e-12)
    tip = np.array([model.tip_position(arm, xx[:arm.nq]) for xx in xs])
    np.testing.assert_allclose(res["x_tip[1]"], tip[:, 0], rtol=0, atol=1e-12)
    assert abs(res["q_r[1]"][-1] - xs[0, 0]) > 1e-4  # the torque did move the arm


def test_plant_mode_frequencies_are_calculated_parameters(dist):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    from fmus.plant import model
    path = str(dist / "fmus" / "Plant.fmu")
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="p")
    fmu.instantiate()
    try:
        fmu.setupExperiment(startTime=0.0)
        ref = model.REFERENCE_DE_LUCA
        names = "l1 l2 rho1 rho2 EI1 EI2 m_h2 J_h1 J_h2 m_p J_p".split()
        fmu.setReal([vr[n] for n in names], [getattr(ref, n) for n in names])
        fmu.setReal([vr["J_m1"], vr["J_m2"]], [0.0, 0.0])
        fmu.enterInitializationMode()
        f = fmu.getReal([vr[f"mode_freq[{i}]"] for i in range(1, 5)])
        fmu.exitInitializationMode()
    finally:
        fmu.terminate()
        fmu.freeInstance()
    expected = model.mode_frequencies(model.build(model.REFERENCE_DE_LUCA))
    np.testing.assert_allclose(f, expected, rtol=1e-12)


def test_plant_fmu_refuses_bad_parameter(dist):
    """A non-positive EI is refused at fmi2ExitInitializationMode with an error message
    naming the parameter (fmi2Fatal: pythonfmu 0.7.0's only refusal there); the instance is
    then in the state error: its outputs read for debugging (NaN), a step refused. It is
    freed after the fmi2Fatal without harm, and the next instance in the process runs (the
    slave takes the reference pythonfmu releases too many: fmus/fmi2states.py)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import FMU2Slave

    from orchestration.master.instance import Logger
    path = str(dist / "fmus" / "Plant.fmu")
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    log = Logger()
    unzip = extract(path)

    def instance(name):
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        fmu.instantiate(callbacks=log.callbacks, loggingOn=True)
        return fmu
    fmu = instance("bad")
    fmu.setupExperiment(startTime=0.0)
    fmu.setReal([vr["EI2"]], [-1.0])
    fmu.enterInitializationMode()
    with pytest.raises(FMICallException) as e:
        fmu.exitInitializationMode()
    assert e.value.status == 4
    errors = [m for inst, st, m in log.messages if inst == "bad" and st >= 3]
    assert errors and "EI2" in errors[0] and "must be > 0" in errors[0]
    assert math.isnan(fmu.getReal([vr["x_tip[1]"]])[0])
    with pytest.raises(FMICallException) as e:
        fmu.doStep(0.0, 1e-3)
    assert e.value.status == 2
    assert "fmi2DoStep: not allowed in state error" in log.messages[-1][2]
    fmu.fmi2FreeInstance(fmu.component)
    good = instance("good")
    good.setupExperiment(startTime=0.0)
    good.enterInitializationMode()
    good.exitInitializationMode()
    good.doStep(0.0, 1e-3)
    assert math.isfinite(good.getReal([vr["x_tip[1]"]])[0])
    good.terminate()
    good.fmi2FreeInstance(good.component)


def test_process_fmu_equals_pure_functions(dist):
    from fmus.process import model
    h, n = 1e-3, 100
    t = np.arange(n + 1) * h
    sig = np.zeros(n + 1, dtype=[("time", float), ("x_tip[1]", float), ("x_tip[2]", float),
                                 ("v_tip[1]", float), ("v_tip[2]", float)])
    sig["time"] = t
    sig["x_tip[1]"] = 0.85 + 1e-4 * np.sin(2 * np.pi * 4 * t)
    sig["x_tip[2]"] = -0.05 + 0.01 * t
    sig["v_tip[1]"] = 1e-4 * 2 * np.pi * 4 * np.cos(2 * np.pi * 4 * t)
    sig["v_tip[2]"] = 0.01
    res = simulate_fmu(str(dist / "fmus" / "Process.fmu"), stop_time=n * h, step_size=h,
                       output_interval=h, input=sig)
    # fmpy sets the inputs of t_k, steps to t_(k+1) and records there: the direct-
    # feedthrough outputs of row k+1 are those of the new state with the inputs of t_k
    m = model.setup()
    state = model.initial_state(m)
    for k in range(n):
        u = [sig[c][k] for c in ("x_tip[1]", "x_tip[2]", "v_tip[1]", "v_tip[2]")]
        state, out = model.step(state, u, t[k], h, m)
        for name in ("lambda", "f_t", "F_tip[1]", "F_tip[2]", "r_n", "removed_volume"):
            assert res[name][k + 1] == pytest.approx(out[name], rel=1e-12, abs=1e-15), (name, k)
    assert res["lambda"].max() > 0 and res["f_t"].max() > 0


def test_trajectory_fmu_samples_exactly_on_the_grid(dist):
    from fmus.trajectory import model
    from fmus.trajectory.params import TrajectoryParams
    p = TrajectoryParams()
    n = 300
    t = np.arange(n + 1) * p.T
    sig = np.zeros(n + 1, dtype=[("time", float), ("r_t", float), ("dr_t", float), ("f_t", float)])
    sig["time"] = t
    sig["dr_t"] = 0.01
    sig["r_t"] = -0.08 + 0.01 * t
    sig["f_t"] = 0.1 + 30.0 * 0.01
    res = simulate_fmu(str(dist / "fmus" / "Trajectory.fmu"), stop_time=n * p.T,
                       step_size=p.T, output_interval=p.T, input=sig)
    assert np.array_equal(res["time"], t)
    state = model.init([sig["r_t"][0], sig["dr_t"][0], sig["f_t"][0]], p, 0.0)
    assert res["r_td"][0] == model.outputs(state, 0.0, p)["r_td"]
    for k in range(n):
        state, out = model.step(state, [sig["r_t"][k], sig["dr_t"][k], sig["f_t"][k]],
                                t[k], p.T, p)
        assert res["r_td"][k + 1] == out["r_td"] and res["dr_td"][k + 1] == out["dr_td"]
    # eq. 3-4: the commanded feed is (f_td - b3) / b1 with b1 = 30 N s/m
    assert res["v_c"][-1] == pytest.approx((p.f_td - p.b3) / 30.0, rel=1e-12)
