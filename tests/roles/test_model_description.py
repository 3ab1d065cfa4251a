"""The modelDescription is the slave's own: ``DeburrSlave.to_xml`` (fmus/modeldescription.py)
writes what pythonfmu leaves out, so pythonfmu's own builder makes a valid FMU of it."""
from __future__ import annotations

import sys
import xml.etree.ElementTree as ET
import zipfile

import pytest
from fmpy.validation import validate_fmu

from fmus.modeldescription import describe
from fmus.process.slave import Process
from fmus.units import UnitError


@pytest.fixture()
def xml():
    return Process(instance_name="t").to_xml({"canGetAndSetFMUstate": True})


def test_the_elements_follow_the_fmi_schema_order(xml):
    tags = [c.tag for c in xml]
    assert tags == ["CoSimulation", "UnitDefinitions", "LogCategories", "DefaultExperiment",
                    "ModelVariables", "ModelStructure"]
    assert [c.tag for c in xml.find("ModelStructure")] == ["Outputs", "InitialUnknowns"]
    assert xml.find("CoSimulation").get("canGetAndSetFMUstate") == "true"


def test_units_starts_and_structure_come_from_the_declarations(xml):
    slave = Process(instance_name="t")
    variables = xml.find("ModelVariables").findall("ScalarVariable")
    by = {sv.get("name"): sv for sv in variables}
    for name, unit in slave.fmi_units.items():
        real = by[name].find("Real")
        if real is not None:
            assert real.get("unit") == (None if unit in ("", "1") else unit), name
    units = {u.get("name"): u.find("BaseUnit").attrib for u in xml.iter("Unit")}
    assert units["N/m"] == {"kg": "1", "s": "-2"}
    assert set(units) == {r.get("unit") for r in xml.iter("Real") if r.get("unit")}
    for sv in variables:             # full precision: the start reads back to the same double
        real = sv.find("Real")
        if real is not None and real.get("start") is not None:
            assert float(real.get("start")) == slave.vars[int(sv.get("valueReference"))].getter()
    inputs = " ".join(str(i) for i, sv in enumerate(variables, 1) if sv.get("causality") == "input")
    outputs = [i for i, sv in enumerate(variables, 1) if sv.get("causality") == "output"]
    deps = {int(u.get("index")): u.get("dependencies")
            for u in xml.find("ModelStructure/Outputs")}
    assert list(deps) == outputs
    for i, d in deps.items():
        name = variables[i - 1].get("name")
        assert d == (inputs if slave.fmi_feedthrough[name] else ""), name
    assert [int(u.get("index")) for u in xml.find("ModelStructure/InitialUnknowns")] == outputs


def test_an_unknown_unit_names_the_variable(xml):
    slave = Process(instance_name="t")
    slave.fmi_units["L"] = "furlong"
    with pytest.raises(UnitError, match="variable L: unit 'furlong'"):
        describe(ET.fromstring(ET.tostring(xml)), slave)


def test_pythonfmus_own_builder_makes_a_valid_fmu_of_a_slave(tmp_path):
    from pythonfmu.builder import FmuBuilder

    from orchestration.build import fmus as build
    script = build.stage("trajectory", tmp_path / "stage")
    try:
        fmu = FmuBuilder.build_FMU(script, dest=tmp_path / "Trajectory.fmu",
                                   project_files=[tmp_path / "stage" / "_deburr_trajectory"])
    finally:   # pythonfmu's builder leaves the staged modules importable: FMUs share them
        while str(script.parent) in sys.path:
            sys.path.remove(str(script.parent))
        for m in [m for m in sys.modules if m.split(".")[0] in (script.stem, "_deburr_trajectory")]:
            del sys.modules[m]
    assert validate_fmu(str(fmu)) == []
    root = ET.fromstring(zipfile.ZipFile(fmu).read("modelDescription.xml"))
    assert root.find("ModelStructure/InitialUnknowns") is not None
    assert root.find("UnitDefinitions") is not None
