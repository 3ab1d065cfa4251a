"""Interoperability: our SSP and each FMU alone run in libcosim (the Open Simulation
Platform's master, libcosimpy from the package index) and agree with our master.

libcosim counts time in integer nanoseconds, so the comparisons use steps it represents
exactly (T = 4 ms, coupling step 0.4 ms) instead of the paper's 1/300 s."""
from __future__ import annotations

import copy
import tempfile
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("libcosimpy")

from fmpy import simulate_fmu  # noqa: E402

from orchestration.build import systemfiles as system
from orchestration.hosts import libcosim as interop  # noqa: E402
from orchestration.master import master as M
from orchestration.master.recorder import MemoryRecorder  # noqa: E402
from orchestration.scenario.scenario import load  # noqa: E402
from orchestration.ssp import cell
from orchestration.ssp import ssd as S

T, DIV = 0.004, 10


def _single(dist, name, inputs, tmp):
    """An SSP with one component whose inputs are bound to constants."""
    spec = S.SystemSpec(name=f"{name}Alone", components=[S.ComponentSpec(
        name=name, source=f"resources/{name}.fmu", parameters=dict(inputs))],
        connections=[], macro_step=T, stop_time=0.2)
    return S.write_ssp(spec, {name: dist / "fmus" / f"{name}.fmu"}, tmp / f"{name}.ssp")


@pytest.mark.parametrize("name,inputs,outputs", [
    ("Plant", {"tau[1]": 0.3, "tau[2]": -0.1, "F_tip[1]": -0.5}, ["x_tip[1]", "q_f[1]", "dq_r[2]"]),
    ("Process", {"x_tip[1]": 0.8501, "x_tip[2]": -0.02, "v_tip[2]": 0.01}, ["lambda", "f_t", "removed_volume"]),
    ("Trajectory", {"r_t": -0.08, "dr_t": 0.01, "f_t": 0.4, "T": T, "pe_amp": 1e-3},
     ["r_td", "dr_td", "ddr_td"]),                 # with constant inputs only Remark 1's
                                                   # exciting term r_td' moves
    # inputs off the start pose, so that the law's outputs move, and T = 4 ms: fmpy's grid
    # k T equals libcosim's only for a T of whole nanoseconds
    ("Controller", {"q_r[1]": -0.87, "q_r[2]": 1.9, "dq_r[1]": 0.01, "q_f[1]": 1e-4,
                    "lambda": 1.8, "f_t": 0.4, "r_td": -0.079, "dr_td": 0.01, "T": T},
     ["tau[1]", "tau[2]", "tau_f[1]", "theta_hat1[1]", "theta_hat2[1]"]),
    ("Sensors", {"eps[1]": 1e-5, "eps[4]": -2e-6, "q_r_true[1]": 0.3, "lambda_true": 1.0,
                 "f_t_true": 0.2, "T": T}, ["q_f[1]", "q_f[4]", "q_r[1]", "lambda", "f_t"]),
])
def test_each_fmu_alone_agrees_with_fmpy(dist, tmp_path, name, inputs, outputs):
    ssp = _single(dist, name, inputs, tmp_path)
    cols = [(name, o) for o in outputs]
    lc = interop.run_libcosim(ssp, 0.2, T, cols)
    ref = simulate_fmu(str(dist / "fmus" / f"{name}.fmu"), stop_time=0.2, step_size=T,
                       output_interval=T, start_values=inputs)
    assert any(np.ptp(ref[o]) > 0 for o in outputs)        # it steps: its outputs move
    for o in outputs:
        np.testing.assert_allclose(lc[f"{name}.{o}"], ref[o][1:], rtol=1e-12, atol=1e-15,
                                   err_msg=o)


@pytest.fixture(scope="module")
def cell_ssp(dist, tmp_path_factory):
    sc = load(cell.PAPER_SCENARIO)
    for c in ("Controller", "Trajectory"):
        sc.parameters[c]["T"] = T
    sc.coupling_divisor = DIV
    spec = system.spec_from_scenario(sc)
    fmus = {c: dist / "fmus" / f for c, f in cell.COMPONENTS.items()}
    spec.connectors, spec.units = system._connectors(fmus)
    return S.write_ssp(spec, fmus, tmp_path_factory.mktemp("cell") / "cell.ssp")


def test_the_cell_runs_in_libcosim_and_agrees_with_our_master(cell_ssp):
    stop = 1.0
    cols = [("Process", "lambda"), ("Process", "r_t"), ("Process", "in_contact"),
            ("Plant", "x_tip[1]")]
    lc = interop.run_libcosim(cell_ssp, stop, T / DIV, cols, record_every=DIV)
    with tempfile.TemporaryDirectory() as tmp:
        spec = S.read_ssp(cell_ssp, Path(tmp))
        with M.Master(spec, algorithm="jacobi") as m:
            m.initialize()
            rec = MemoryRecorder([f"{c}.{n}" for c, n, _ in m.columns])
            m.run(stop, rec)
    ours = rec.result()[1:]
    np.testing.assert_allclose(lc["time"], ours["time"], rtol=0, atol=1e-12)
    late = lc["time"] >= 0.5
    lam_d = 2.0
    # libcosim's fixed-step algorithm passes outputs on after each step: a Jacobi scheme,
    # compared with our master's jacobi mode. The runs are not bitwise equal (libcosim's
    # own initialization and transfer timing), but agree to a few per cent of the force
    # and a fraction of a millimetre along the edge, and both regulate the force.
    d_lam = lc["Process.lambda"][late] - ours["Process.lambda"][late]
    assert np.sqrt(np.mean(d_lam ** 2)) < 0.05 * lam_d
    assert np.max(np.abs(lc["Process.r_t"] - ours["Process.r_t"])) < 0.25e-3
    assert np.all(lc["Process.in_contact"][late] == 1.0)
    assert abs(np.mean(lc["Process.lambda"][late]) - lam_d) < 0.05 * lam_d
