"""PlantNative against the Python Plant FMU, standalone.

Where the arithmetic is the same it is the same bit for bit: given the Python arm's
constants, the C mass matrix, bias, forward dynamics, RK4 step and outputs are Python's
(scalar.py, integrators.rk4_scalar), and the C DOP853 step is the DOP853 scheme with its
stage sums taken left to right. Two things differ, and are measured here: the setup (the
roots of the frequency equation by bisection instead of brentq, the Gauss-Legendre rules
by Newton's iteration instead of numpy's leggauss, sums in loops instead of BLAS, the C
library's tanh instead of numpy's), which gives constants equal to rounding; and numpy's
BLAS, which sums the DOP853 stages in another order. End to end, on the torques and tip
forces the plant sees in the paper scenario (recorded from a run, where the Python FMU
gives the run's own plant outputs again), the two FMUs agree to 1e-12 of each output's
range. Also: parameter-error messages, the FMU state round trip, the same interface,
fmpy's validator, the plain C host with no Python."""
from __future__ import annotations

import dataclasses
import math
import shutil
import subprocess
import sys

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.validation import validate_fmu
from native_drive import slave
from native_host import run_host
from plant_drive import INPUTS, OUTPUTS, T, column_rel_diff, drive, random_table
from plant_native_probe import Probe, compile_probe, flat_constants
from plant_twin import constants_from_flat, dop853_sequential, run_model
from test_native_sources import _rebuilt

from fmus import params as record
from fmus.plant import integrators, model, scalar
from fmus.plant.params import REFERENCE_DE_LUCA, PlantFmuParams
from orchestration.scenario.scenario import load
from orchestration.simulate import run
from orchestration.ssp import cell
from orchestration.validate import interface

#: arms of the agreement tests: the default lab arm, De Luca & Siciliano's reference set,
#: the lab arm with gravity and more damping, and without rotor inertias
ARMS = {
    "lab": PlantFmuParams(),
    "reference": PlantFmuParams(**dataclasses.asdict(REFERENCE_DE_LUCA)),
    "gravity": PlantFmuParams(gravity=1, zeta=0.02, m_p=0.8),
    "no rotors": PlantFmuParams(J_m1=0.0, J_m2=0.0),
}


def _vector(rec) -> np.ndarray:
    return np.array([float(getattr(rec, f.name)) for f in record.fields(PlantFmuParams)])


def _changes(rec) -> dict:
    """The fields of a record that differ from the FMU's defaults."""
    d = PlantFmuParams()
    return {f.name: getattr(rec, f.name) for f in record.fields(PlantFmuParams)
            if getattr(rec, f.name) != getattr(d, f.name)}


@pytest.fixture(scope="module")
def py_fmu(dist):
    return dist / "fmus" / "Plant.fmu"


@pytest.fixture(scope="module")
def c_fmu(dist):
    fmu = dist / "fmus" / "PlantNative.fmu"
    if not fmu.exists():
        pytest.skip("PlantNative.fmu was not built (no C compiler)")
    return fmu


@pytest.fixture(scope="module")
def probe(c_fmu, tmp_path_factory):
    return Probe(compile_probe(tmp_path_factory.mktemp("plant_probe")))


#: the plant's inputs with force_jacobian = 1 (the paper cell's): torques, the force, its
#: Jacobians and their stamp
JACOBIAN_INPUTS = INPUTS + tuple(f"dF_d{w}[{i}]" for w in "xv" for i in range(1, 5)) + ("t_s",)


def _plant_inputs(sc, r, names):
    """The plant's parameters in a run of scenario sc, its inputs ``names`` at each row of
    the recorded rows r (Controller.tau, Process.F_tip, ...: what the plant got before its
    step from t_k) and its recorded outputs."""
    u = np.c_[[r[("Controller." if n.startswith("tau") else "Process.") + n] for n in names]].T
    recorded = np.c_[[r[f"Plant.{n}"] for n in OUTPUTS]].T
    return dict(sc.parameters["Plant"]), u, recorded


@pytest.fixture(scope="module")
def paper_inputs(paper_python_run):
    """The paper scenario's 12 s (Python cell, force_jacobian = 1): the plant's parameters,
    inputs (torques, force, its Jacobians and their stamp) and outputs."""
    return _plant_inputs(*paper_python_run, JACOBIAN_INPUTS)


@pytest.fixture(scope="module")
def paper_held_inputs(dist_system, tmp_path_factory):
    """The paper scenario's 12 s in the Python cell with the force held over each step
    (Plant.force_jacobian = 0): the plant's parameters, inputs (torques, force), outputs."""
    sc = load(cell.PAPER_SCENARIO, ["Plant.force_jacobian=0"])
    csv = tmp_path_factory.mktemp("paper_held") / "paper_held.csv"
    rec, _, _ = run.run_one(sc, dist_system / sc.system, csv)
    return _plant_inputs(sc, rec.result(), INPUTS)


# ------------------------------------------------------------------ the arithmetic, bit for bit

def _states(rng, n, scale=1.0):
    """n random states q, q' (angles any, deflections up to a few cm) and inputs."""
    for _ in range(n):
        q = rng.normal(0.0, [2.0, 2.0, 0.02 * scale, 0.02 * scale, 0.01 * scale, 0.01 * scale])
        dq = rng.normal(0.0, [2.0, 2.0, 0.2, 0.2, 0.2, 0.2])
        yield q, dq, rng.normal(0.0, 3.0, 2), rng.normal(0.0, 2.0, 2)


@pytest.mark.parametrize("arm_name", list(ARMS))
def test_c_arithmetic_on_the_python_constants_is_bit_for_bit(probe, arm_name):
    """M, C q' + G - J^T F, q'', an RK4 step of 3 substeps and the outputs at 200 random
    states (with and without a tip force): the doubles of scalar.py and rk4_scalar."""
    arm = model.build(ARMS[arm_name])
    k = flat_constants(arm.scalar)
    rng = np.random.default_rng(sorted(ARMS).index(arm_name))
    for n, (q, dq, tau, F) in enumerate(_states(rng, 200)):
        F = F if n % 2 else np.zeros(2)
        ql, dql = q.tolist(), dq.tolist()
        np.testing.assert_array_equal(probe.mass_and_bias(k, q, dq, F),
                                      scalar.dynamics(arm.scalar, ql, dql, F[0], F[1]))
        np.testing.assert_array_equal(probe.forward_dynamics(k, q, dq, tau, F),
                                      scalar.dynamics(arm.scalar, ql, dql, F[0], F[1], tau.tolist()))
        x = np.r_[q, dq]
        py = integrators.rk4_scalar(arm.scalar, x.tolist(), tau.tolist(), F[0], F[1], 1e-4, 3)
        np.testing.assert_array_equal(probe.step(k, x, tau, F, 1e-4, 3), py)
        (px, py_), (vx, vy) = model.tip_state(arm, x)
        strain, rigid, energy = model.state_signals(arm, x)
        want = [*x[:2], *x[6:8], *x[2:6], *x[8:], px, py_, vx, vy, *strain, px - rigid[0],
                py_ - rigid[1], energy]
        np.testing.assert_array_equal(probe.outputs(k, x), want)


@pytest.mark.parametrize("arm_name", ["lab", "reference"])
def test_c_dop853_is_the_scheme_with_sequential_stage_sums(probe, arm_name):
    """Bit for bit with DOP853 summed left to right on the Python constants; and within
    1e-11 of the increment of Python's own step, whose stage sums numpy's BLAS takes in
    another order (the largest seen here: 7e-12, at deflections beyond the scenarios')."""
    arm = model.build(ARMS[arm_name])
    k = flat_constants(arm.scalar)
    rng = np.random.default_rng(11)
    worst = 0.0
    for q, dq, tau, F in _states(rng, 40):
        x = np.r_[q, dq]
        c = probe.step(k, x, tau, F, 5e-4, 2, dop853=True)
        np.testing.assert_array_equal(
            c, dop853_sequential(arm.scalar, x.tolist(), tau.tolist(), F[0], F[1], 5e-4, 2))
        py = integrators.runge_kutta_scalar(arm.scalar, x, tau.tolist(), F[0], F[1], 5e-4, 2,
                                            integrators.TABLEAUX["dop853"])
        worst = max(worst, float(np.max(np.abs(c - py)) / np.max(np.abs(py - x))))
    assert 0 < worst < 1e-11


# ------------------------------------------------------------------ the setup, to rounding

@pytest.mark.parametrize("arm_name", list(ARMS))
def test_c_setup_agrees_with_the_python_arm_to_rounding(probe, arm_name):
    """The roots b l within 4 ulp of brentq's (xtol 1e-15), mode_freq to 2e-15, and every
    constant within 1e-13 of the largest of its group (a modal block of K, M, a Gram
    matrix: K and the Gram matrices have off-diagonal entries that are rounding noise)."""
    rec = ARMS[arm_name]
    arm = model.build(rec)
    kc, roots, freq = probe.build(_vector(rec))
    lam = np.array([md.lam for md in arm.modes])
    assert np.all(np.abs(roots - lam) <= 4 * np.spacing(lam))
    np.testing.assert_allclose(freq, model.mode_frequencies(arm), rtol=2e-15, atol=0)
    kp = flat_constants(arm.scalar)
    groups = (slice(0, 8), slice(8, 14), slice(14, 17), slice(17, 24), slice(24, 31),
              slice(31, 32), slice(32, 53), slice(53, 57), slice(57, 61), slice(61, 65),
              slice(65, 71), slice(71, 77))
    for g in groups:
        scale = np.max(np.abs(kp[g]))
        assert np.max(np.abs(kc[g] - kp[g])) <= 1e-13 * scale, (g, kc[g], kp[g])


def test_frequency_function_agrees_with_numpy(probe):
    """The frequency equation in C (the C library's tanh) against modes.frequency_function
    (numpy's tanh): to a few ulp of its terms' size."""
    rng = np.random.default_rng(5)
    for mbar, jbar in rng.uniform(0.0, 5.0, (20, 2)):
        lam = rng.uniform(1e-3, 12.0, 50)
        py = model.frequency_function(lam, mbar, jbar)
        c = np.array([probe.frequency_function(v, mbar, jbar) for v in lam])
        size = 2.0 + mbar * lam + jbar * lam ** 3 + mbar * jbar * lam ** 4
        assert np.all(np.abs(c - py) <= 8 * np.finfo(float).eps * size)
        np.testing.assert_allclose(probe.roots(mbar, jbar),
                                   model.clamped_mass_roots(2, mbar, jbar), rtol=4e-16 * 4)


# ------------------------------------------------------------------ the FMUs, end to end

def _replay(py_fmu, c_fmu, probe, params, u, recorded, inputs):
    """Both FMUs driven by a run's recorded plant inputs: the Python FMU gives the run's
    plant outputs again, bit for bit; PlantNative gives what the Python plant gives on the
    C arm's constants, bit for bit. Returns both outputs."""
    times = np.arange(len(u)) * T
    freq_py, y_py = drive(py_fmu, u, times, params, h=T, inputs=inputs)
    freq_c, y_c = drive(c_fmu, u, times, params, h=T, inputs=inputs)
    np.testing.assert_array_equal(y_py, recorded)
    rec = dataclasses.replace(PlantFmuParams(), **params)
    kc, _, freq = probe.build(_vector(rec))
    np.testing.assert_array_equal(freq_c, freq)
    arm = model.build(rec)
    x0 = model.initial_state(arm).tolist()
    twin = run_model(arm, x0, u[:-1], T, rec.h_max, constants=constants_from_flat(kc))
    np.testing.assert_array_equal(y_c, twin)
    np.testing.assert_allclose(freq_c, freq_py, rtol=2e-15)
    assert np.ptp(y_c[:, OUTPUTS.index("x_tip[2]")]) > 0.1       # the tool moved along the edge
    return y_py, y_c


def test_paper_scenario_inputs(py_fmu, c_fmu, probe, paper_inputs):
    """The plant's recorded inputs of the paper run (RK4, two substeps per T, the force
    linear about the stamped tool state): the Python FMU gives the run's plant outputs
    again, and PlantNative the Python plant's on the C arm's constants, bit for bit. (Open
    loop, the recorded torques against a force that follows the arm's own state have a
    growing mode, about e^(0.9 t/s) from 6 s on: the setups' rounding, 4e-11 of an output's
    range up to 6 s, grows in v_tip[2] to 1.1e-10 at 8 s and 4e-9 at 12 s, measured; the
    closed cell keeps it at 4e-11, test_native_scenario.py.)"""
    params, u, recorded = paper_inputs
    assert params["force_jacobian"] == 1 and 0 < np.count_nonzero(u[:, 4]) < len(u)
    _replay(py_fmu, c_fmu, probe, params, u, recorded, JACOBIAN_INPUTS)


def test_paper_scenario_inputs_force_held(py_fmu, c_fmu, probe, paper_held_inputs):
    """The same with the force held over each step (force_jacobian = 0: the arm free under
    the recorded torques and forces): bit for bit as above, and the Python FMU's outputs to
    1e-12 of each output's range (seen: 3e-13, in tip_deflection and q_f[4])."""
    params, u, recorded = paper_held_inputs
    assert params["force_jacobian"] == 0
    y_py, y_c = _replay(py_fmu, c_fmu, probe, params, u, recorded, INPUTS)
    rel = column_rel_diff(y_py, y_c)
    print(f"held force: {rel.max():.3g} of the range of {OUTPUTS[int(np.argmax(rel))]}")
    assert np.max(rel) < 1e-12


CASES = {
    "lab, rk4, T": ("lab", {}, "T", 0),
    "lab, rk4, random steps": ("lab", {"h_max": 1e-3}, "random", 0),
    "lab, dop853, 1 ms substeps": ("lab", {"integrator": 1}, "T", 1),
    "reference, rk4, T/4 substeps": ("reference", {"h_max": T / 4}, "T", 0),
    "reference, dop853, random steps": ("reference", {"integrator": 1}, "random", 1),
    "gravity, rk4, random steps": ("gravity", {}, "random", 0),
    "no rotors, dop853, T/4 substeps": ("no rotors", {"integrator": 1, "h_max": T / 4}, "T", 1),
}


@pytest.mark.parametrize("case", list(CASES))
def test_random_inputs(py_fmu, c_fmu, probe, case):
    """Random held torques and tip forces, 300 steps: PlantNative is the Python plant on
    the C arm's constants bit for bit (DOP853: with sequential stage sums), and the Python
    FMU to 1e-12 of each output's range where M is well conditioned."""
    arm_name, extra, steps, integrator = CASES[case]
    rec = dataclasses.replace(ARMS[arm_name], **extra)
    params = _changes(rec)
    rng = np.random.default_rng(sorted(CASES).index(case))
    n = 300
    # the reference arm is light (0.1 kg m2 hubs, no rotors; 0.1 N bends it by 2 cm)
    u = random_table(rng, n + 1, *((0.3, 0.15), 0.1) if arm_name == "reference" else ())
    if steps == "T":
        times = np.arange(n + 1) * T
    else:
        h = rng.uniform(0.0, 2 * T, n)
        h[rng.integers(0, n, 10)] = 1e-6 * T          # (a step of size 0 is refused)
        h[h <= 0.0] = T
        times = np.r_[0.0, np.cumsum(h)]
    _, y_py = drive(py_fmu, u, times, params)
    _, y_c = drive(c_fmu, u, times, params)
    kc, _, _ = probe.build(_vector(rec))
    arm = dataclasses.replace(model.build(rec), scalar=constants_from_flat(kc))
    x = model.initial_state(arm).tolist()
    n_sub = [max(1, math.ceil(h / rec.h_max - 1e-9)) for h in np.diff(times)]
    rows = [run_model(arm, x, [], 0.0, rec.h_max)[0]]
    for k, h in enumerate(np.diff(times)):
        x_next = run_model(arm, x, [u[k]], h, rec.h_max, integrator)
        rows.append(x_next[1])
        x = [*x_next[1][0:2], *x_next[1][4:8], *x_next[1][2:4], *x_next[1][8:12]]
    np.testing.assert_array_equal(y_c, np.array(rows))
    assert max(n_sub) >= 2 or steps == "T"
    # q'' moves by up to eps cond(M) per ulp of M (fmus/plant/readme.md, "Scalar path"): the
    # setups' rounding shows as about 5e-13 where cond(M) <= 1e3 (the scenarios' arms), 2e-12
    # on the reference set and 1e-11 on the stiff arm without rotors (cond 1e4 and 6e3)
    cond = np.linalg.cond(model.mass_matrix(arm, arm.q0))
    assert np.max(column_rel_diff(y_py, y_c)) < (1e-12 if cond <= 1e3 else 5e-11)
    assert np.all(np.isfinite(y_c))


# ------------------------------------------------------------------ messages, state, interface

def _errors(fmu, name, params=None, h=T) -> list[str]:
    """The errors an FMU logs (message texts) when it starts with the parameters, reads an
    output and takes one step of h."""
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = slave(fmu, extract(str(fmu)), name)
    s.setupExperiment(startTime=0.0)
    if params:
        s.setReal([vr[k] for k in params], [float(v) for v in params.values()])
    s.enterInitializationMode()
    for call in (lambda: s.getReal([vr["x_tip[1]"]]), s.exitInitializationMode,
                 lambda: s.doStep(0.0, h)):
        try:
            call()
        except Exception:  # noqa: BLE001 - the native FMU's fmi2Error / fmi2Discard
            pass
    s.freeInstance()
    return [m for inst, status, m in s.log.messages if inst == name and status >= 3]


@pytest.mark.parametrize("bad, name", [
    ({"l1": 0.0}, "l1"), ({"rho2": -1.0}, "rho2"), ({"EI1": float("nan")}, "EI1"),
    ({"m_h2": -0.1}, "m_h2"), ({"zeta": float("inf")}, "zeta"),
    ({"q_r0_2": float("-inf")}, "q_r0_2"),
    ({"gravity": 0.5}, "gravity"), ({"gravity": 2.0}, "gravity"), ({"thick1": 0.6}, "thick1"),
    ({"thick2": 0.7, "l2": 0.5}, "thick2"), ({"h_max": 0.0}, "h_max"),
    ({"integrator": -1.0}, "integrator"), ({"J_m2": -1e-9}, "J_m2"),
    ({"force_jacobian": 0.5}, "force_jacobian"), ({"force_jacobian": 2.0}, "force_jacobian"),
])
def test_invalid_parameter_messages_are_equal(py_fmu, c_fmu, bad, name):
    msgs = {f.stem: _errors(f, "bad", bad)[0] for f in (py_fmu, c_fmu)}
    for m in msgs.values():
        assert f"parameter {name} " in m, msgs
    assert msgs["Plant"].split("invalid parameters: ")[1] == \
        msgs["PlantNative"].split("invalid parameters: ")[1]


def test_a_link_whose_modes_are_not_found_gives_the_same_message(py_fmu, c_fmu):
    """A link or tip body far out of the model's range (in the records' ranges): its modes'
    frequency equation has no two roots below 2 pi; the search stops there (it ran on for
    ever) and both say so with the link's parameters."""
    msgs = {f.stem: _errors(f, "bad", {"l2": 1e300})[0] for f in (py_fmu, c_fmu)}
    assert "were not found: its frequency equation has no 2 roots below b l = " \
        "6.283185307179586" in msgs["PlantNative"], msgs
    assert msgs["Plant"].split("invalid parameters: ")[1] == \
        msgs["PlantNative"].split("invalid parameters: ")[1]


def test_diverging_state_gives_the_same_message(py_fmu, c_fmu):
    """A torque the explicit step cannot follow: both refuse the step with the same words."""
    msgs = {}
    for f in (py_fmu, c_fmu):
        md = read_model_description(str(f))
        vr = {v.name: v.valueReference for v in md.modelVariables}
        s = slave(f, extract(str(f)), "diverge")
        s.setupExperiment(startTime=0.0)
        s.setReal([vr["J_m1"], vr["J_m2"], vr["h_max"]], [0.0, 0.0, 1.0])
        s.enterInitializationMode()
        s.exitInitializationMode()
        s.setReal([vr["tau[1]"], vr["tau[2]"]], [1e300, -1e300])
        with pytest.raises(Exception):
            s.doStep(0.0, 1.0)
        s.freeInstance()
        msgs[f.stem] = [m for _, st, m in s.log.messages if st >= 3][0]
    assert msgs["Plant"].split("failed at t = 0.0 s: ")[1] == \
        msgs["PlantNative"].split("failed at t = 0.0 s: ")[1], msgs


def test_calculated_parameters_cannot_be_set(c_fmu):
    md = read_model_description(str(c_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = slave(c_fmu, extract(str(c_fmu)), "calc")
    with pytest.raises(Exception):
        s.setReal([vr["mode_freq[2]"]], [1.0])
    assert "calculated parameter mode_freq[2]: it cannot be set" in s.log.messages[-1][2]
    s.freeInstance()


@pytest.mark.parametrize("integrator", [0, 1])
def test_fmu_state_get_set_and_serialize(c_fmu, integrator):
    """Save the state mid-run, run on, restore (and deserialize) it, run on again: the same
    continuation, bit for bit."""
    md = read_model_description(str(c_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    ivr, ovr = [vr[n] for n in INPUTS], [vr[n] for n in OUTPUTS]
    u = random_table(np.random.default_rng(7), 200)
    s = slave(c_fmu, extract(str(c_fmu)), "state")
    s.setupExperiment(startTime=0.0)
    s.setReal([vr["integrator"], vr["zeta"]], [float(integrator), 0.03])
    s.enterInitializationMode()
    s.exitInitializationMode()

    def steps(k0, k1):
        rows = []
        for k in range(k0, k1):
            s.setReal(ivr, list(u[k]))
            s.doStep(k * T, T)
            rows.append(s.getReal(ovr))
        return np.array(rows)

    steps(0, 100)
    state = s.getFMUstate()
    blob = s.serializeFMUstate(state)
    ref = steps(100, 200)
    s.setFMUstate(state)
    np.testing.assert_array_equal(steps(100, 200), ref)
    again = s.deSerializeFMUstate(blob)
    s.setFMUstate(again)
    np.testing.assert_array_equal(steps(100, 200), ref)
    assert s.getReal([vr["zeta"], vr["integrator"]]) == [0.03, float(integrator)]
    s.freeFMUstate(state)
    s.freeFMUstate(again)
    s.terminate()
    s.freeInstance()


def test_same_interface_as_the_python_plant_fmu(py_fmu, c_fmu):
    assert interface.compare(py_fmu, c_fmu, starts=True) == []
    a, b = (read_model_description(str(f)) for f in (py_fmu, c_fmu))
    assert [(v.name, v.valueReference, v.causality, v.variability, v.description, v.start)
            for v in a.modelVariables] == \
        [(v.name, v.valueReference, v.causality, v.variability, v.description, v.start)
         for v in b.modelVariables]


def test_c_defaults_are_the_declared_start_values(c_fmu):
    md = read_model_description(str(c_fmu))
    s = slave(c_fmu, extract(str(c_fmu)), "defaults")
    params = [v for v in md.modelVariables if v.causality == "parameter"]
    s.enterInitializationMode()         # FMI 2.0 allows no get before it
    assert s.getReal([v.valueReference for v in params]) == [float(v.start) for v in params]
    s.freeInstance()


def test_fmpy_validate_reports_no_problem(c_fmu):
    assert validate_fmu(str(c_fmu)) == []
    p = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(c_fmu)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr


#: inputs a + b t for the C host: torques ramping up against each other, a tip force
RAMP = {"tau[1]": (0.5, 2.0), "tau[2]": (-0.3, 1.0), "F_tip[1]": (-1.0, 0.0),
        "F_tip[2]": (0.2, 0.5)}


def test_runs_in_a_plain_c_host_without_python(c_host, c_fmu, unpacked):
    """No Python in the environment nor in the process; the outputs are the FMU's in fmpy,
    bit for bit (the same binary), and those of the Python plant on the C arm's constants."""
    md = read_model_description(str(c_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    n = 300
    p = run_host(c_host, unpacked(c_fmu), md, n, T, env={},
                 inputs={vr[k]: ab for k, ab in RAMP.items()},
                 outputs=[vr[o] for o in OUTPUTS], extra=["--no-python"])
    assert p.returncode == 0, p.stderr
    assert "library unloaded" in p.stderr
    y = np.array([[float(x) for x in line.split(",")] for line in p.stdout.splitlines()])
    times = np.arange(n + 1) * T
    np.testing.assert_array_equal(y[:, 0], times)
    u = np.c_[[RAMP[k][0] + RAMP[k][1] * times for k in INPUTS]].T
    np.testing.assert_array_equal(y[:, 1:], drive(c_fmu, u, times, h=T)[1])
    assert np.ptp(y[:, 1 + OUTPUTS.index("q_r[1]")]) > 1e-3


def test_sources_compile_into_the_same_model(c_fmu, py_fmu, tmp_path):
    """fmpy's build from sources/ (CMake, gnu99: contraction off by the sources' pragma):
    the shipped binary's outputs bit for bit, with DOP853 and gravity."""
    if shutil.which("cmake") is None:
        pytest.skip("no cmake")
    rebuilt = _rebuilt(c_fmu, tmp_path)
    u = random_table(np.random.default_rng(9), 201)
    times = np.arange(201) * T
    params = {"integrator": 1, "gravity": 1}
    f_src, y_src = drive(rebuilt, u, times, params)
    f_c, y_c = drive(c_fmu, u, times, params)
    np.testing.assert_array_equal(y_src, y_c)
    np.testing.assert_array_equal(f_src, f_c)
    assert np.max(column_rel_diff(drive(py_fmu, u, times, params)[1], y_src)) < 1e-12


def test_a_step_of_too_many_substeps_is_refused(c_fmu, py_fmu):
    """h / h_max above 10000: fmi2Discard with a message, not minutes of substeps; the
    Python plant refuses it with the same words."""
    words = ("communication step h = 0.0033333333333333335 s would take more than 10000 "
             "substeps of h_max = 1e-07 s: take shorter steps (or a larger h_max)")
    for fmu in (c_fmu, py_fmu):
        msgs = _errors(fmu, "many", {"h_max": 1e-7})
        assert any(words in m for m in msgs), msgs
