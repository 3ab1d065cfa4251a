"""Our SSPs are valid SSP 1.0: the official schemas accept every SystemStructure.ssd we
write, FMPy's own SSP reader reads them, and ``deburr validate`` reports a schema error with
its line."""
from __future__ import annotations

import re
import zipfile

import pytest
from fmpy.ssp.ssd import read_ssd as fmpy_read_ssd

from orchestration.cli import main as cli
from orchestration.ssp import ssd as S
from orchestration.ssp.cell import CONNECTIONS, COUPLING_CONNECTIONS
from orchestration.validate.checks import ssd_schema_problems, ssp_schema_problems, validate_ssp

SSPS = ("DeburringSystem.ssp", "DeburringSystemNative.ssp")


@pytest.mark.parametrize("name", SSPS)
def test_fmpy_reads_our_ssp_against_the_schema(dist_system, name, tmp_path):
    path = dist_system / name
    assert ssp_schema_problems(path) == []
    ssd = fmpy_read_ssd(str(path), validate=True)      # raises on a schema error
    ours = S.read_ssp(path, tmp_path / "ssp")    # not into dist: validate --dist reads it
    assert [e.name for e in ssd.system.elements] == [c.name for c in ours.components]
    fmpy_conns = {(c.startElement, c.startConnector, c.endElement, c.endConnector)
                  for c in ssd.system.connections}
    # the paper cell: the standard connections and the stamps and Jacobians of the coupling
    assert fmpy_conns == set(CONNECTIONS) | {c for c in COUPLING_CONNECTIONS
                                             if c[2] != "Sensors"} == set(ours.connections)
    for e in ssd.system.elements:      # fmpy reads the same inline parameter values
        values = {p.name: float(p.value) for b in e.parameterBindings
                  for ps in b.parameterValues for p in ps.parameters}
        assert values == ours.component(e.name).parameters


@pytest.mark.parametrize("name", SSPS + ("DeburringSystemSensed.ssp", "DeburringSystemSensedNative.ssp"))
def test_every_parameter_set_carries_the_one_shared_name(dist_system, name):
    """One name for every component's ParameterSet: a host that applies one named set at
    initialization (ecos, tests/hosts/test_hosts.py) applies all of them."""
    text = zipfile.ZipFile(dist_system / name).read("SystemStructure.ssd").decode()
    names = re.findall(r'<ssv:ParameterSet [^>]*name="([^"]*)"', text)
    assert len(names) == text.count("<ssd:ParameterBinding>") >= 4
    assert set(names) == {S.PARAMETER_SET}


def test_what_we_write_we_read_back(dist_system, tmp_path):
    spec = S.read_ssp(dist_system / "DeburringSystem.ssp", tmp_path / "a")
    spec.algorithm, spec.macro_step, spec.output_divisor = "jacobi", 0.004, 3
    spec.components[0].step_divisor = 7
    fmus = {c.name: spec.path / c.source for c in spec.components}
    out = S.write_ssp(spec, fmus, tmp_path / "b.ssp")
    assert ssp_schema_problems(out) == []
    back = S.read_ssp(out, tmp_path / "c")
    assert (back.algorithm, back.macro_step, back.output_divisor) == ("jacobi", 0.004, 3)
    assert [c.step_divisor for c in back.components] == [c.step_divisor for c in spec.components]
    assert [c.parameters for c in back.components] == [c.parameters for c in spec.components]
    assert back.units == spec.units and back.connections == spec.connections
    assert back.start == spec.start == {"r_t": -0.08, "r_n": 0.0, "elbow": 1.0}


def test_the_master_annotation_has_a_namespace_of_ours(dist_system):
    text = zipfile.ZipFile(dist_system / "DeburringSystem.ssp").read("SystemStructure.ssd")
    assert S.MASTER_NS.startswith("urn:deburr:")
    assert f'xmlns:deburr="{S.MASTER_NS}"'.encode() in text
    assert b"example" not in text


def _misplaced_annotation(dist_system) -> tuple[bytes, int]:
    """Our SSD with the master annotation's container in the common namespace (where the
    schema wants the SSD one), and the line of that element."""
    text = zipfile.ZipFile(dist_system / "DeburringSystem.ssp").read("SystemStructure.ssd")
    bad = re.sub(rb"<ssd:Annotations>(\s*<ssc:Annotation type=\"org.deburr.master\")",
                 rb"<ssc:Annotations>\1", text)
    bad = bad.replace(b"</ssd:Annotations>\n  </ssd:DefaultExperiment>",
                      b"</ssc:Annotations>\n  </ssd:DefaultExperiment>")
    assert bad != text
    line = bad[:bad.index(b"<ssc:Annotations>")].count(b"\n") + 1
    return bad, line


def test_a_schema_error_is_reported_with_its_line(dist_system):
    bad, line = _misplaced_annotation(dist_system)
    problems = ssd_schema_problems(bad)
    assert len(problems) == 1
    assert problems[0].startswith(f"SystemStructure.ssd line {line}: ")
    assert "SystemStructureCommon}Annotations" in problems[0]


def test_deburr_validate_reports_the_schema_error(dist_system, tmp_path, capsys):
    bad, line = _misplaced_annotation(dist_system)
    src = zipfile.ZipFile(dist_system / "DeburringSystem.ssp")
    path = tmp_path / "bad.ssp"
    with zipfile.ZipFile(path, "w") as zf:
        for n in src.namelist():
            zf.writestr(n, bad if n == "SystemStructure.ssd" else src.read(n))
    assert any(p.startswith(f"SystemStructure.ssd line {line}:") for p in validate_ssp(path))
    assert cli.main(["validate", str(path)]) == cli.EXIT_INVALID
    out = capsys.readouterr().out
    assert f"{path}: SystemStructure.ssd line {line}: " in out
