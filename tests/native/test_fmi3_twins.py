"""The native FMUs as FMI 3.0 (dist/fmi3) and the plant as Model Exchange: fmpy's validator
finds nothing in any of them, fmpy simulates each alone at its defaults, and each FMI 3.0
co-simulation twin gives its FMI 2.0 twin's outputs bit for bit on a random input table
(the same C sources on the same layer core, fmus/native/instance.h)."""
from __future__ import annotations

import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu
from twin_drive import bits, run

import controller_native_drive
import native_drive
import plant_drive
import sensors_native_drive
import trajectory_drive

T = 1.0 / 300.0
NATIVE = ("ProcessNative", "TrajectoryNative", "PlantNative", "ControllerNative",
          "SensorsNative")
#: every FMU the FMI 3.0 and Model Exchange build adds (dist-relative)
NEW = tuple(f"fmi3/{n}.fmu" for n in NATIVE) + ("fmi3/PlantNativeME.fmu",
                                                  "fmus/PlantNativeME.fmu")


@pytest.fixture(scope="module")
def built(dist):
    if not (dist / "fmi3" / "PlantNative.fmu").exists():
        pytest.skip("the native FMUs were not built (no C compiler)")
    return dist


@pytest.mark.parametrize("name", NEW)
def test_fmpy_validate_reports_no_problem(built, name):
    assert validate_fmu(str(built / name)) == []


@pytest.mark.parametrize("name", NEW)
def test_fmpy_simulates_it_alone_at_its_defaults(built, name):
    kw = dict(fmi_type="ModelExchange", solver="CVode", stop_time=0.1) if "ME" in name else {}
    r = simulate_fmu(str(built / name), **kw)
    assert len(r) > 10 and all(np.isfinite(r[n]).all() for n in r.dtype.names)


@pytest.mark.parametrize("name", NATIVE)
def test_the_fmi3_twin_declares_the_fmi2_variables(built, name):
    """The same names (scalars), value references, causalities and starts; time besides."""
    v2 = {v.name: v for v in read_model_description(str(built / "fmus" / f"{name}.fmu")).modelVariables}
    md3 = read_model_description(str(built / "fmi3" / f"{name}.fmu"))
    v3 = {v.name: v for v in md3.modelVariables}
    assert set(v3) == set(v2) | {"time"} and v3["time"].causality == "independent"
    for n, v in v2.items():
        assert (v3[n].valueReference, v3[n].causality, v3[n].variability, v3[n].start) == \
               (v.valueReference, v.causality, v.variability, v.start), n
        assert v3[n].type == ("Float64" if v.type == "Real" else v.type)
    assert md3.guid == read_model_description(str(built / "fmus" / f"{name}.fmu")).guid


def test_the_fmi3_fmus_are_source_fmus(built):
    with zipfile.ZipFile(built / "fmi3" / "PlantNativeME.fmu") as z:
        names = set(z.namelist())
        bd = ET.fromstring(z.read("sources/buildDescription.xml"))
    files = [f.get("name") for f in bd.iter("SourceFile")]
    assert "fmi3me.c" in files and all(f"sources/{f}" in names for f in files)
    assert {"sources/fmi3.c", "sources/instance.h", "binaries/x86_64-linux/PlantNativeME.so"} <= names


def _tables(rng):
    """role -> (inputs, table of ~100 rows, communication step)."""
    return {
        "ProcessNative": (native_drive.INPUTS, native_drive.straight_table(n=100), 1e-3),
        "TrajectoryNative": (trajectory_drive.INPUTS, trajectory_drive.random_table(rng, 100), T),
        "PlantNative": (plant_drive.INPUTS, plant_drive.random_table(rng, 100), T),
        "ControllerNative": (controller_native_drive.INPUTS,
                             controller_native_drive.random_inputs(rng, 100), T),
        "SensorsNative": (sensors_native_drive.INPUTS, sensors_native_drive.random_table(rng, 100),
                          T),
    }


@pytest.mark.parametrize("name", NATIVE)
def test_the_fmi3_twin_gives_the_fmi2_outputs_bit_for_bit(built, name):
    inputs, u, h = _tables(np.random.default_rng(2024))[name]
    outs2, y2 = run(built / "fmus" / f"{name}.fmu", inputs, u, h)
    outs3, y3 = run(built / "fmi3" / f"{name}.fmu", inputs, u, h)
    assert outs3 == outs2 and y2.shape == (len(u) + 1, len(outs2))
    assert np.isfinite(y2).all()
    assert (bits(y3) == bits(y2)).all()


@pytest.mark.parametrize("ssp", ["DeburringSystemNative.ssp", "DeburringSystemSensedNative.ssp"])
def test_the_fmi3_ssp_is_the_native_cell_with_fmi3_fmus(dist_system, ssp):
    """dist/fmi3/DeburringSystemNative.ssp: the SSD of dist/DeburringSystemNative.ssp (the
    same connections and parameter bindings), the FMI 3.0 FMUs inside; the same for the
    sensed cell."""
    if not (dist_system / "fmi3" / ssp).exists():
        pytest.skip("the native FMUs were not built (no C compiler)")
    fmi3, fmi2 = dist_system / "fmi3" / ssp, dist_system / ssp
    with zipfile.ZipFile(fmi3) as a, zipfile.ZipFile(fmi2) as b:
        assert a.read("SystemStructure.ssd") == b.read("SystemStructure.ssd")
        assert sorted(a.namelist()) == sorted(b.namelist())
        for n in a.namelist():
            if n.endswith(".fmu"):
                assert a.read(n) == (dist_system / "fmi3" / n.split("/")[-1]).read_bytes()


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_the_fmi3_cell_in_our_master_is_the_fmi2_cell_bit_for_bit(dist_system, tmp_path,
                                                                  algorithm):
    """dist/fmi3/DeburringSystemNative.ssp (the four FMI 3.0 twins) run by our master gives
    every column of dist/DeburringSystemNative.ssp (their FMI 2.0 twins) bit for bit: the
    same C sources on the same layer core, stepped through fmi3DoStep and fmi3Get/SetFloat64
    instead of their FMI 2.0 counterparts."""
    from orchestration.scenario.scenario import load
    from orchestration.simulate import run as simulate
    from orchestration.ssp.cell import SCENARIOS
    if not (dist_system / "fmi3" / "DeburringSystemNative.ssp").exists():
        pytest.skip("the native FMUs were not built (no C compiler)")
    out = {}
    for label, ssp in (("fmi2", "DeburringSystemNative.ssp"),
                       ("fmi3", "fmi3/DeburringSystemNative.ssp")):
        sc = load(SCENARIOS / "paper_native.toml")
        sc.stop_time = 1.0
        rec, _, used = simulate.run_one(sc, dist_system / ssp, tmp_path / f"{label}.csv",
                                        algorithm=algorithm)
        assert used == algorithm
        out[label] = rec.result()
    a, b = out["fmi2"], out["fmi3"]
    assert a.dtype.names == b.dtype.names and len(a) == len(b) == 301
    for name in a.dtype.names:
        assert np.array_equal(a[name].view(np.uint64), b[name].view(np.uint64)), name
    assert (tmp_path / "fmi2.csv").read_bytes() == (tmp_path / "fmi3.csv").read_bytes()


def test_the_fmi3_sensed_cell_in_our_master_is_the_fmi2_cell_bit_for_bit(dist_system, tmp_path):
    """dist/fmi3/DeburringSystemSensedNative.ssp (the five FMI 3.0 twins) gives every column of
    dist/DeburringSystemSensedNative.ssp bit for bit, the sensed experiment's first second."""
    from orchestration.scenario.scenario import load
    from orchestration.simulate import run as simulate
    from orchestration.ssp.cell import SCENARIOS
    if not (dist_system / "fmi3" / "DeburringSystemSensedNative.ssp").exists():
        pytest.skip("the native FMUs were not built (no C compiler)")
    out = {}
    for label in ("fmi2", "fmi3"):
        sc = load(SCENARIOS / "paper_experiment_sensed_native.toml")
        sc.stop_time = 1.0
        ssp = ("fmi3/" if label == "fmi3" else "") + "DeburringSystemSensedNative.ssp"
        rec, _, _ = simulate.run_one(sc, dist_system / ssp, tmp_path / f"{label}.csv")
        out[label] = rec.result()
    a, b = out["fmi2"], out["fmi3"]
    assert a.dtype.names == b.dtype.names and len(a) == 301 and "Sensors.q_f[1]" in a.dtype.names
    for name in a.dtype.names:
        assert np.array_equal(a[name].view(np.uint64), b[name].view(np.uint64)), name
