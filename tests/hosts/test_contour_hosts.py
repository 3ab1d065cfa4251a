"""The part from the DXF drawing (scenarios/part_contour.toml) in every host, from the files
`deburr system --scenario` writes: its contour and burr profile travel as String parameters
bound in the SSP. 0.5 s each: the system FMU in fmpy gives our master's Gauss-Seidel run bit
for bit, ecos our master's Jacobi run (to the rounding of its clock), libcosim the same cut,
and the native twins' cell the Python cell's."""
from __future__ import annotations

import dataclasses
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.util import read_csv

from orchestration.build import fmus as build_fmus
from orchestration.build import systemfiles
from orchestration.hosts import ecos, libcosim
from orchestration.scenario.scenario import load
from orchestration.simulate.run import run_one
from orchestration.ssp.cell import NATIVE_COMPONENTS, SCENARIOS

PART = SCENARIOS / "part_contour.toml"
T = 1.0 / 300.0
STOP = 0.5
COLUMNS = ("Process.lambda", "Process.r_t", "Process.f_t", "Trajectory.r_td")


@pytest.fixture(scope="module")
def files(dist_system, tmp_path_factory):
    d = tmp_path_factory.mktemp("part")
    ssp = systemfiles.build_ssp(dist_system, PART, name="Part", out=d / "Part.ssp")
    native = systemfiles.build_ssp(dist_system, PART, components=NATIVE_COMPONENTS,
                                   name="PartNative", out=d / "PartNative.ssp")
    inner = systemfiles.build_ssp(dist_system, PART, out=d / "DeburringSystem.ssp")
    fmu = build_fmus.build_system_fmu(dist_system, ssp=inner, out=d / "Part.fmu")
    return {"ssp": ssp, "native": native, "fmu": fmu, "dir": d}


def ours(files, key, algorithm, name):
    sc = dataclasses.replace(load(PART), stop_time=STOP, ablations={}, expect={})
    csv = files["dir"] / f"{name}.csv"
    run_one(sc, files[key], csv, algorithm=algorithm)
    return read_csv(str(csv))


def test_the_ssp_binds_the_contour_and_the_burr_profile_as_strings(files):
    sc = load(PART)
    ssd = zipfile.ZipFile(files["ssp"]).read("SystemStructure.ssd").decode()
    assert ssd.count(f'<ssv:String value="{sc.edge.table}" />') == 2     # process, controller
    assert f'<ssv:String value="{sc.edge.burr_profile}" />' in ssd
    assert ssd.count('<ssd:Connector name="edge" kind="parameter">\n            <ssc:String />') == 2


def test_the_system_fmu_is_our_master_bit_for_bit(files):
    a = ours(files, "ssp", "gauss-seidel", "gs")
    res = simulate_fmu(str(files["fmu"]), stop_time=STOP, step_size=T, output_interval=T,
                       output=["lambda", "r_t", "f_t", "r_td"])
    for c in COLUMNS:
        np.testing.assert_array_equal(res[c.split(".")[1]], a[c][:len(res)], err_msg=c)
    assert a["Process.r_t"][-1] > load(PART).start["r_t"] + 5e-3       # it cut on


def test_ecos_is_our_jacobi_run_and_libcosim_cuts_the_same(files):
    j = ours(files, "ssp", "jacobi", "jacobi")
    e = ecos.run_ecos(files["ssp"], STOP)
    n = min(len(e), len(j))
    np.testing.assert_allclose(e["time"][:n], j["time"][:n], rtol=1e-12, atol=1e-12)
    for c in COLUMNS:
        scale = np.max(np.abs(j[c]))
        assert np.max(np.abs(e[c][:n] - j[c][:n])) <= 1e-9 * scale, c
    cols = [tuple(c.split(".", 1)) for c in COLUMNS]
    lc = libcosim.run_libcosim(files["ssp"], STOP, round(1e9 * T) * 1e-9, cols)
    assert lc["Process.r_t"][-1] == pytest.approx(j["Process.r_t"][-1], abs=2e-4)
    assert np.mean(lc["Process.lambda"][len(lc) // 2:]) == pytest.approx(2.0, rel=0.02)


def test_the_native_cell_is_the_python_cell(files):
    a = ours(files, "ssp", "gauss-seidel", "py")
    b = ours(files, "native", "gauss-seidel", "native")
    # within 1e-9 of each signal's largest magnitude, as the paper's native cell (the plant's
    # and the controller's setups round differently from numpy's and scipy's)
    for c in a.dtype.names:
        scale = max(np.max(np.abs(a[c])), 1e-300)
        assert np.max(np.abs(a[c] - b[c])) <= 1e-9 * scale, c
