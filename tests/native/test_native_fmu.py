"""ProcessNative.fmu as a file: fmpy's validator finds nothing, it is a source FMU too (its
sources compile with fmpy's own CMake build into a binary that gives the same outputs, bit
for bit: test_native_sources.py), it needs no Python, its FMU state round-trips, and it claims the process role's
interface exactly (deburr check-interface against Process.fmu, start values included)."""
from __future__ import annotations

import subprocess
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu
from native_drive import INPUTS, slave, straight_table

from orchestration.validate import interface


def test_fmpy_validate_reports_no_problem(native_fmu):
    assert validate_fmu(str(native_fmu)) == []


def test_fmpy_validate_command_exits_0(native_fmu):
    import sys
    p = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(native_fmu)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr


def test_binary_and_sources_are_inside(native_fmu):
    with zipfile.ZipFile(native_fmu) as z:
        names = set(z.namelist())
        md = ET.fromstring(z.read("modelDescription.xml"))
    assert "binaries/linux64/ProcessNative.so" in names
    files = [f.get("name") for f in md.find("CoSimulation/SourceFiles")]
    assert files and all(f"sources/{f}" in names for f in files)
    assert {"sources/config.h", "sources/model.h"} <= names
    assert md.find("CoSimulation").get("needsExecutionTool") == "false"


def test_binary_needs_no_python(native_fmu, unpacked):
    so = unpacked(native_fmu) / "binaries" / "linux64" / "ProcessNative.so"
    p = subprocess.run(["readelf", "-d", str(so)], capture_output=True, text=True)
    if p.returncode != 0:
        pytest.skip("no readelf")
    needed = [line for line in p.stdout.splitlines() if "NEEDED" in line]
    assert needed and not any("python" in line for line in needed), needed


def test_fmu_state_get_set_and_serialize(native_fmu):
    from fmpy import extract
    md = read_model_description(str(native_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = slave(native_fmu, extract(str(native_fmu)), "state")
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    u = straight_table(n=60)
    ins = [vr[n] for n in INPUTS]
    out = [vr[n] for n in ("removed_volume", "lambda", "F_tip[2]", "t_s")]

    def steps(k0, k1):
        for k in range(k0, k1):
            s.setReal(ins, list(u[k]))
            s.doStep(k * 1e-3, 1e-3)
        return s.getReal(out)

    steps(0, 30)
    state = s.getFMUstate()
    blob = s.serializeFMUstate(state)
    ref = steps(30, 60)
    s.setFMUstate(state)
    assert steps(30, 60) == ref
    again = s.deSerializeFMUstate(blob)
    s.setFMUstate(again)
    assert steps(30, 60) == ref
    assert ref[0] > 0 and ref[3] == u[59, 4]
    s.freeFMUstate(state)
    s.freeFMUstate(again)
    s.terminate()
    s.freeInstance()


def test_parameters_are_fixed_after_initialization(native_fmu):
    from fmpy import extract
    md = read_model_description(str(native_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = slave(native_fmu, extract(str(native_fmu)), "fixed")
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([vr["k_e"]], [3e4])
    s.exitInitializationMode()
    with pytest.raises(Exception):
        s.setReal([vr["k_e"]], [4e4])
    assert s.getReal([vr["k_e"]]) == [3e4]      # in the state error: for debugging only
    s.freeInstance()                            # FMI 2.0: no fmi2Terminate after fmi2Error


def test_same_interface_as_the_python_process_fmu(python_fmu, native_fmu):
    assert interface.compare(python_fmu, native_fmu, starts=True) == []


def test_value_references_and_descriptions_match_too(python_fmu, native_fmu):
    """Not required of a replacement, but true of ours: the same value references and
    variable descriptions (so docs/interfaces.md describes both)."""
    a, b = (read_model_description(str(f)) for f in (python_fmu, native_fmu))
    assert [(v.name, v.valueReference, v.description) for v in a.modelVariables] == \
        [(v.name, v.valueReference, v.description) for v in b.modelVariables]


def test_c_defaults_are_the_declared_start_values(native_fmu):
    """The parameter table in model.c and the start values in modelDescription.xml agree:
    read back in initialization mode before anything is set."""
    from fmpy import extract
    md = read_model_description(str(native_fmu))
    s = slave(native_fmu, extract(str(native_fmu)), "defaults")
    params = [v for v in md.modelVariables if v.causality == "parameter" and v.type == "Real"]
    s.enterInitializationMode()
    got = s.getReal([v.valueReference for v in params])
    assert got == [float(v.start) for v in params]
    assert np.all(np.isfinite(got))
    s.freeInstance()
