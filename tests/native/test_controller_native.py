"""ControllerNative against the Python Controller FMU and its design.

* The law alone (law.c) on the Python design's constants: bit for bit with
  ``scalar.step_flat`` on random inputs and on the inputs the controller sees in the paper
  scenario (recorded from a run, where the Python FMU gives the run's own outputs).
* The design in C (design.c, arm.c, linalg.c) against design.py (numpy/scipy): to 1e-10
  relative (max |difference| over max |entry| of each matrix) on the scenarios' parameters
  and on random admissible ones; the kernels against numpy/scipy on random matrices.
* The FMU: its outputs agree with the Python FMU's to 1e-10 of each output's largest
  magnitude (the design is not bit for bit, the law then carries its rounding); the same
  interface and parameter-error messages (any communication step, the step errors and the
  FMU state: test_controller_native_steps.py); fmpy's
  validator finds nothing; it runs in the plain C host with no Python; fmpy compiles its
  sources/ into the same model; the paper scenario's cell with it for the controller gives
  the Python cell's signals to 1e-9 of their largest magnitudes.
"""
from __future__ import annotations

import ctypes
import dataclasses
import shutil
import subprocess
import sys

import controller_native_drive as cd
import numpy as np
import pytest
import scipy.linalg as sla
from fmpy import extract, read_model_description
from fmpy.validation import validate_fmu
from native_drive import slave
from native_host import run_host
from test_native_sources import _rebuilt

from fmus.controller import model as ctl
from fmus.plant import model as arm_model
from orchestration.build import fmus as build
from orchestration.build import native
from orchestration.build import systemfiles as system
from orchestration.scenario.scenario import load
from orchestration.simulate import run
from orchestration.ssp import cell
from orchestration.validate import interface

#: agreement of the C design with scipy's, and of the FMU outputs with the Python FMU's
#: (relative to the largest magnitude of each matrix / output): measured 1e-12 and 2e-11
DESIGN_RTOL = 1e-10
OUTPUT_RTOL = 1e-10

SCENARIOS = ("paper_simulation", "paper_experiment", "paper_native", "arc_edge",
             "approach_contact_damping")
SOURCE = {"q_r": "Plant", "dq_r": "Plant", "q_f": "Plant", "dq_f": "Plant",
          "lambda": "Process", "f_t": "Process", "r_td": "Trajectory", "dr_td": "Trajectory",
          "ddr_td": "Trajectory"}


@pytest.fixture(scope="module")
def py_fmu(dist):
    return dist / "fmus" / "Controller.fmu"


@pytest.fixture(scope="module")
def c_fmu(dist):
    fmu = dist / "fmus" / "ControllerNative.fmu"
    if not fmu.exists():
        pytest.skip("ControllerNative.fmu was not built (no C compiler)")
    return fmu


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    cc = native.find_c_compiler()
    if cc is None:
        pytest.skip("needs a C compiler")
    return cd.compile_hook(cc, tmp_path_factory.mktemp("ctl_hook"))


@pytest.fixture(scope="module")
def paper_run(paper_python_run):
    """The paper scenario's 12 s (Python cell): its controller parameters, the controller's
    inputs at each row and the outputs the run recorded."""
    sc, r = paper_python_run
    u = np.c_[[r[f"{SOURCE[n.split('[')[0]]}.{n}"] for n in cd.INPUTS]].T
    y = np.c_[[r[f"Controller.{n}"] for n in cd.OUTPUTS]].T
    return dict(sc.parameters.get("Controller", {})), u, y, r


def _rel(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = np.max(np.abs(b))
    return float(np.max(np.abs(a - b)) / scale) if scale else float(np.max(np.abs(a)))


def _columns_rel(y, ref) -> np.ndarray:
    """max |y - ref| of each column over the column's largest |ref|."""
    scale = np.max(np.abs(ref), axis=0)
    return np.max(np.abs(y - ref), axis=0) / np.where(scale > 0, scale, 1.0)


# ---------------------------------------------------------------------- the law, bit for bit

def _law_run(lib, d, u):
    """Python's step_flat and the C law from the initial state through the rows u."""
    c = cd.CLaw(lib, d.scalar)
    x = ctl.initial_state(d).tolist()
    for row in u:
        row = [float(v) for v in row]
        res = ctl.step_flat(x, row, d)
        got = c.step(x, row)
        if res is None:
            assert got == 1
            continue
        xn, y = res
        np.testing.assert_array_equal(got[0], xn)
        np.testing.assert_array_equal(got[1], y)
        x = list(xn)


@pytest.mark.parametrize("params", [
    {}, {"edge_kind": 1}, {"nom_gravity": 1, "L": 0.9}, {"fast_enabled": 0},
    {"deflected_kinematics": 0, "adaptive_enabled": 0}, {"K_dn": 40.0, "sigma1": 0.0},
    {"compute_delay": 1},
], ids=str)
def test_law_bit_for_bit_on_random_inputs(lib, params):
    rng = np.random.default_rng(len(str(params)))
    d = ctl.design(ctl.ControllerParams(**params))
    _law_run(lib, d, cd.random_inputs(rng, 300, x1=params.get("L", 0.85)))


def test_law_bit_for_bit_on_the_paper_scenario_inputs(lib, paper_run):
    params, u, _, _ = paper_run
    _law_run(lib, ctl.design(ctl.ControllerParams(**params)), u)


def test_mass_and_bias_is_the_plants(lib):
    rng = np.random.default_rng(5)
    d = ctl.design(ctl.ControllerParams(nom_gravity=1))
    c = cd.CLaw(lib, d.scalar)
    for _ in range(200):
        q, dq = rng.normal(0.0, 1.0, 6), rng.normal(0.0, 1.0, 6)
        py = arm_model.mass_matrix_and_bias22(d.arm, q.tolist(), dq.tolist())
        np.testing.assert_array_equal(c.mass_and_bias(q, dq), py)


def test_singular_and_infinite_inputs_are_refused_as_python_does(lib):
    d = ctl.design()
    c = cd.CLaw(lib, d.scalar)
    x = ctl.initial_state(d).tolist()
    u = [0.0] * 17                                     # arm stretched: J_rq_r singular
    assert ctl.step_flat(x, u, d) is None and c.step(x, u) == 1
    u = [float("inf")] + [0.3] * 16
    with pytest.raises(ValueError, match="math domain error"):
        ctl.step_flat(x, u, d)
    assert c.step(x, u) == 2


# ---------------------------------------------------------------------- the design

def _py_design(p: ctl.ControllerParams) -> dict:
    d = ctl.design(p)
    f = d.figures
    return {"theta0": d.theta0, "calc": [f["margin"], f["alpha"], f["ratio"],
                                         f["max_real_workspace"], f["max_spectral_radius"]],
            "max_real_nominal": f["max_real_nominal"], "q_design": d.q_design, "A0": d.A0,
            "B0": d.B0, "S": d.S, "F": d.F, "G": d.G, "Ad": d.Ad, "Bd": d.Bd,
            "law": cd.flatten(d.scalar)}


def _assert_design_agrees(lib, p: ctl.ControllerParams):
    py = _py_design(p)
    c = cd.c_design(lib, dataclasses.asdict(p))
    assert not isinstance(c, str), c
    for k, v in py.items():
        v = np.atleast_1d(np.asarray(v, float))
        got = np.atleast_1d(c[k])
        if k == "calc":                                # each figure on its own scale
            for j, (a, b) in enumerate(zip(got, v)):
                assert abs(a - b) <= DESIGN_RTOL * abs(b) or a == b, (k, j, a, b)
        else:
            assert _rel(got, v) <= DESIGN_RTOL, (k, _rel(got, v))
    # what is computed in the Python order is bit for bit: theta, the workspace's middle,
    # the ZOH of the adaptation, the switches and gains
    np.testing.assert_array_equal(c["theta0"], py["theta0"])
    np.testing.assert_array_equal(c["q_design"], py["q_design"])
    np.testing.assert_array_equal(c["law"][-4:], py["law"][-4:])


def _scenario_records():
    for name in SCENARIOS:
        sc = load(cell.PAPER_SCENARIO.parent / f"{name}.toml")
        base = dict(sc.parameters.get("Controller", {}))
        yield name, base
        for ab, over in sc.ablations.items():
            extra = {k.split(".", 1)[1]: v for k, v in over.items() if k.startswith("Controller.")}
            if extra:
                yield f"{name}/{ab}", {**base, **extra}


@pytest.mark.parametrize("name, params", list(_scenario_records()), ids=lambda v: str(v)[:40])
def test_design_agrees_with_scipy_on_the_scenarios(lib, name, params):
    _assert_design_agrees(lib, ctl.ControllerParams(**params))


def _random_record(rng) -> ctl.ControllerParams:
    arc = rng.random() < 0.4
    l1, l2 = rng.uniform(0.45, 0.8, 2)
    edge = ({"edge_kind": 1, "R": rng.uniform(0.1, 0.3), "c2": rng.uniform(-0.1, 0.1)}
            if arc else {"edge_kind": 0, "L": rng.uniform(0.7, 0.95)})
    if arc:   # the arc's nearest point in reach, with the workspace on it
        edge["c1"] = rng.uniform(0.7, 0.95) + edge["R"]
    lo = rng.uniform(-0.12, 0.0)
    return ctl.ControllerParams(
        T=1.0 / rng.choice([200.0, 300.0, 500.0, 1000.0]), K_r=rng.uniform(1, 30),
        K_p=rng.uniform(5, 300), Gamma1_inv=rng.choice([0.0, rng.uniform(0, 50)]),
        sigma2=rng.choice([0.0, 1e-4]), fast_E_max=10 ** rng.uniform(-5, -3),
        fast_tau_max=rng.uniform(0.1, 2.0), fast_dtau_max=rng.uniform(10, 200),
        fast_beta=rng.uniform(0, 5), ws_r_t_lo=lo, ws_r_t_hi=lo + rng.uniform(0.0, 0.12),
        elbow=int(rng.choice([1, -1])), nom_l1=l1, nom_l2=l2,
        nom_rho1=rng.uniform(0.8, 2.0), nom_rho2=rng.uniform(0.5, 1.5),
        nom_EI1=rng.uniform(150, 500), nom_EI2=rng.uniform(60, 250),
        nom_m_h2=rng.uniform(0.5, 2.0), nom_m_p=rng.uniform(0.1, 1.0),
        nom_J_p=rng.uniform(0, 1e-3), nom_zeta=rng.uniform(0, 0.05),
        nom_J_m1=rng.uniform(0.1, 1.0), nom_J_m2=rng.uniform(0.1, 0.6),
        nom_gravity=int(rng.random() < 0.3), **edge)


def test_design_agrees_with_scipy_on_random_admissible_records(lib):
    rng = np.random.default_rng(11)
    done = 0
    while done < 8:
        p = _random_record(rng)
        try:
            ctl.design(p)
        except ValueError:                              # out of reach: not admissible
            continue
        _assert_design_agrees(lib, p)
        done += 1


def test_design_refuses_what_python_refuses_with_its_message(lib):
    for over in ({"nom_l1": 0.3, "nom_l2": 0.3}, {"elbow": 0.0}, {"edge_kind": 0.5},
                 {"ws_r_t_lo": 0.2, "ws_r_t_hi": 0.1}, {"nom_l1": 0.005}, {"K_r": -1.0}):
        p = {**dataclasses.asdict(ctl.ControllerParams()), **over}
        with pytest.raises(ValueError) as e:
            ctl.design(ctl.ControllerParams(**p))
        assert cd.c_design(lib, p) == str(e.value)


# ---------------------------------------------------------------------- the kernels

def _kernels(lib):
    dp = ctypes.POINTER(ctypes.c_double)
    for name in ("la_expm", "la_eig", "la_lyap", "la_care", "la_sym_eig"):
        getattr(lib, name).restype = ctypes.c_int
    lib.la_norm2.restype = ctypes.c_double
    return lambda a: np.ascontiguousarray(a, float).ctypes.data_as(dp)


def test_linear_algebra_kernels_agree_with_numpy_and_scipy(lib):
    ptr = _kernels(lib)
    rng = np.random.default_rng(13)
    n = 10
    for _ in range(40):
        A = rng.normal(size=(n, n)) * 10 ** rng.uniform(-1, 1)
        E = np.zeros((n, n))
        assert lib.la_expm(n, ptr(A), E.ctypes.data_as(ctypes.POINTER(ctypes.c_double))) == 0
        assert _rel(E, sla.expm(A)) < 1e-12
        wr, wi = np.zeros(n), np.zeros(n)
        assert lib.la_eig(n, ptr(A), wr.ctypes.data_as(ctypes.POINTER(ctypes.c_double)),
                          wi.ctypes.data_as(ctypes.POINTER(ctypes.c_double))) == 0
        ev = np.linalg.eigvals(A)
        np.testing.assert_allclose(np.sort_complex(wr + 1j * wi), np.sort_complex(ev),
                                   rtol=0, atol=1e-12 * np.max(np.abs(ev)))
        assert abs(lib.la_norm2(n, n, ptr(A)) / np.linalg.norm(A, 2) - 1) < 1e-14
        As = A - (np.max(ev.real) + 1.0) * np.eye(n)           # Hurwitz
        X = np.zeros((n, n))
        Xp = X.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        assert lib.la_lyap(n, ptr(As), ptr(-np.eye(n)), Xp) == 0
        assert _rel(X, sla.solve_continuous_lyapunov(As.T, -np.eye(n))) < 1e-11
        # the Riccati equation: a residual no larger than scipy's (la_care also checks that
        # its X stabilizes); random data make some of these equations ill conditioned, which
        # limits how closely two accurate solvers agree (the design's agree to 1e-12 above)
        A1, B = rng.normal(size=(n, n)), rng.normal(size=(n, 2))
        R = np.diag(rng.uniform(0.1, 10.0, 2))
        assert lib.la_care(n, 2, ptr(A1), ptr(B), ptr(np.eye(n)), ptr(R), Xp) == 0
        Xs = sla.solve_continuous_are(A1, B, np.eye(n), R)
        assert _rel(X, Xs) < 1e-7

        def residual(Y):
            return np.abs(A1.T @ Y + Y @ A1 - Y @ B @ np.linalg.solve(R, B.T) @ Y
                          + np.eye(n)).max()
        assert residual(X) <= max(4 * residual(Xs), 1e-13 * np.abs(Xs).max())


# ---------------------------------------------------------------------- the FMU

def test_paper_scenario_inputs(py_fmu, c_fmu, paper_run):
    """Driven by the inputs the controller saw in the paper run, the Python FMU gives the
    run's outputs bit for bit; the C FMU agrees with them to OUTPUT_RTOL."""
    params, u, recorded, _ = paper_run
    c_py, y_py = cd.drive(py_fmu, u, params)
    c_c, y_c = cd.drive(c_fmu, u, params)
    np.testing.assert_array_equal(y_py, recorded)
    assert np.max(_columns_rel(y_c, y_py)) <= OUTPUT_RTOL
    np.testing.assert_allclose(c_c, c_py, rtol=DESIGN_RTOL)
    assert np.max(np.abs(y_c[:, cd.OUTPUTS.index("tau_f[1]")])) > 0      # the fast law acts


@pytest.mark.parametrize("params, t0", [({}, 0.0), ({"edge_kind": 1, "fast_beta": 2.0}, 0.5),
                                        ({"nom_gravity": 1, "T": 1e-3}, 0.0),
                                        ({"compute_delay": 1}, 0.0)], ids=str)
def test_random_inputs(py_fmu, c_fmu, params, t0):
    rng = np.random.default_rng(int(t0 * 10) + len(params))
    u = cd.random_inputs(rng, 300)
    c_py, y_py = cd.drive(py_fmu, u, params, t0)
    c_c, y_c = cd.drive(c_fmu, u, params, t0)
    assert np.all(np.isfinite(y_c))
    assert np.max(_columns_rel(y_c, y_py)) <= OUTPUT_RTOL
    np.testing.assert_allclose(c_c, c_py, rtol=DESIGN_RTOL)


def test_random_inputs_on_a_contour(py_fmu, c_fmu):
    """The contour edge (lines, an outside and an inside fillet; its table a String
    parameter): the tool anywhere along it, the design's workspace on it."""
    from native_drive import CONTOUR
    from fmus.process import contour, edge
    e = edge.Edge(kind=2, contour=contour.parse(CONTOUR))

    def near(rng):
        return edge.point(e, rng.normal(0.0, 2e-3), rng.uniform(0.0, e.contour.length))
    u = cd.random_inputs(np.random.default_rng(27), 200, near=near)
    params = {"edge_kind": 2, "ws_r_t_lo": 0.05, "ws_r_t_hi": 0.3}
    c_py, y_py = cd.drive(py_fmu, u, params, strings={"edge": CONTOUR})
    c_c, y_c = cd.drive(c_fmu, u, params, strings={"edge": CONTOUR})
    assert np.all(np.isfinite(y_c))
    assert np.max(_columns_rel(y_c, y_py)) <= OUTPUT_RTOL
    np.testing.assert_allclose(c_c, c_py, rtol=DESIGN_RTOL)
    r_t = y_py[:, cd.OUTPUTS.index("r_t")]
    assert r_t.min() < 0.1 and r_t.max() > 0.2              # on the lines and the fillets


def _errors(fmu, name, params=None, t0=0.0, h=cd.T, u=None, after=None) -> list[str]:
    """The errors an FMU logs when it starts at t0 with the parameters and inputs u and
    takes one step of h (with the inputs ``after`` set and the torque read before it)."""
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = slave(fmu, extract(str(fmu)), name)
    s.setupExperiment(startTime=t0)
    if params:
        s.setReal([vr[k] for k in params], [float(v) for v in params.values()])
    s.enterInitializationMode()
    if u is not None:
        s.setReal([vr[n] for n in cd.INPUTS], [float(v) for v in u])
    def then():
        if after is not None:
            s.setReal([vr[n] for n in cd.INPUTS], [float(v) for v in after])
            s.getReal([vr["tau[1]"]])

    for call in (lambda: s.getReal([vr["tau[1]"]]), s.exitInitializationMode, then,
                 lambda: s.doStep(t0, h)):
        try:
            call()
        except Exception:  # noqa: BLE001 - the FMU's fmi2Error / fmi2Discard
            pass
    s.freeInstance()
    return [m for inst, status, m in s.log.messages if inst == name and status >= 3]


@pytest.mark.parametrize("bad, name", [
    ({"T": 0.0}, "T"), ({"K_p": -1.0}, "K_p"), ({"fast_enabled": 0.5}, "fast_enabled"),
    ({"compute_delay": 2.0}, "compute_delay"),
    ({"elbow": 0.0}, "elbow"), ({"nom_EI1": float("nan")}, "nom_EI1"),
    ({"ws_r_t_lo": 0.2}, "ws_r_t_lo"), ({"L": 1.5}, "out of reach"), ({"nom_l1": 0.005}, "thick1"),
    ({"nom_l2": 1e300}, "clamped-mass modes of link 1"),     # the search stops (docs: plant)
])
def test_invalid_parameter_messages_are_equal(py_fmu, c_fmu, bad, name):
    msgs = {f.stem: _errors(f, "bad", bad)[0] for f in (py_fmu, c_fmu)}
    assert msgs["Controller"].split("invalid parameters: ")[1] == \
        msgs["ControllerNative"].split("invalid parameters: ")[1]
    assert name in msgs["ControllerNative"]


def test_same_interface_as_the_python_controller_fmu(py_fmu, c_fmu):
    assert interface.compare(py_fmu, c_fmu, starts=True) == []
    a, b = (read_model_description(str(f)) for f in (py_fmu, c_fmu))
    assert [(v.name, v.valueReference, v.description, v.start) for v in a.modelVariables] == \
        [(v.name, v.valueReference, v.description, v.start) for v in b.modelVariables]


def test_c_defaults_are_the_declared_start_values(c_fmu):
    md = read_model_description(str(c_fmu))
    s = slave(c_fmu, extract(str(c_fmu)), "defaults")
    params = [v for v in md.modelVariables if v.causality == "parameter" and v.type == "Real"]
    s.enterInitializationMode()         # FMI 2.0 allows no get before it
    assert s.getReal([v.valueReference for v in params]) == [float(v.start) for v in params]
    s.freeInstance()


def test_fmpy_validate_reports_no_problem(c_fmu):
    assert validate_fmu(str(c_fmu)) == []
    p = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(c_fmu)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr


def test_runs_in_a_plain_c_host_without_python(c_host, c_fmu, py_fmu, unpacked):
    """Inputs a + b t: the arm turning slowly near the edge with small vibrations and the
    contact force rising; the host's outputs are the C FMU's (the same binary through
    fmpy) bit for bit and the Python FMU's to OUTPUT_RTOL."""
    md = read_model_description(str(c_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    q = ctl.inverse_kinematics(0.6, 0.6, [0.85, -0.08])
    a = np.r_[q, 0.0, 0.0, 1e-3, -2e-4, 5e-4, 1e-4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5, -0.08,
              0.01, 0.0]
    b = np.r_[0.05, -0.05, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.02, 0.01, -0.01, 0.0, 2.0, 0.0,
              0.01, 0.0, 0.0]
    n = 300
    p = run_host(c_host, unpacked(c_fmu), md, n, cd.T, env={},
                 inputs={vr[k]: (float(a[j]), float(b[j])) for j, k in enumerate(cd.INPUTS)},
                 outputs=[vr[o] for o in cd.OUTPUTS], extra=["--no-python"])
    assert p.returncode == 0, p.stderr
    assert "library unloaded" in p.stderr
    y = np.array([[float(x) for x in line.split(",")] for line in p.stdout.splitlines()])
    times = np.arange(n + 1) * cd.T
    np.testing.assert_array_equal(y[:, 0], times)
    u = a + np.outer(times, b)
    _, y_c = cd.drive(c_fmu, u)
    np.testing.assert_array_equal(y[:, 1:], y_c)
    _, y_py = cd.drive(py_fmu, u)
    assert np.max(_columns_rel(y[:, 1:], y_py)) <= OUTPUT_RTOL


def test_sources_compile_into_the_same_model(c_fmu, py_fmu, tmp_path):
    """fmpy builds the binary from sources/ (CMake, the SourceFiles of the
    modelDescription): the same outputs as the built binary, bit for bit."""
    if shutil.which("cmake") is None:
        pytest.skip("no cmake")
    rebuilt = _rebuilt(c_fmu, tmp_path)
    u = cd.random_inputs(np.random.default_rng(17), 200)
    params = {"edge_kind": 1, "nom_gravity": 1}
    c_src, y_src = cd.drive(rebuilt, u, params)
    c_c, y_c = cd.drive(c_fmu, u, params)
    np.testing.assert_array_equal(y_src, y_c)
    np.testing.assert_array_equal(c_src, c_c)


#: the closed loop carries the controller's rounding through the plant: measured 6e-11 of
#: each signal's largest magnitude over the paper scenario's 12 s
LOOP_RTOL = 1e-9


def test_closed_loop_paper_scenario(dist, c_fmu, paper_run, tmp_path):
    """The paper scenario's cell with ControllerNative for the controller (an SSP made here
    from the same FMUs): every recorded signal as in the Python cell to LOOP_RTOL."""
    shutil.copytree(dist / "fmus", tmp_path / "fmus")
    ssp = system.build_ssp(tmp_path, components={**cell.COMPONENTS,
                                                 "Controller": c_fmu.name}, name="CNative")
    sc = load(cell.PAPER_SCENARIO)
    rec, _, _ = run.run_one(sc, ssp, tmp_path / "c.csv")
    got, ref = rec.result(), paper_run[3]
    assert got.dtype.names == ref.dtype.names
    for n in ref.dtype.names:
        scale = np.max(np.abs(ref[n]))
        assert np.max(np.abs(got[n] - ref[n])) <= LOOP_RTOL * scale, n
    assert np.max(ref["Process.removed_volume"]) > 0                   # it deburrs
