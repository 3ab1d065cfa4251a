"""``deburr fmu-metadata --role Controller My.fmu``: complete a plain pythonfmu FMU with
what its role's contract knows and pythonfmu does not write: the units of its connected
and diagnostic variables and of our parameters it shares, their descriptions, each
output's direct dependencies and the InitialUnknowns (ModelStructure).

The modelDescription is completed by the function our own build uses
(:func:`fmus.modeldescription.describe`), so its elements stay in FMI 2.0 schema order. A
unit the FMU declares itself is kept; an output of its own is declared to depend directly
on every input (what FMI 2.0 assumes when nothing is said); a contract output depends on
what the role's does (a Controller's torque on its inputs, a Plant's outputs on none).

An FMI 3.0 FMU (pythonfmu3's) is completed the same way in FMI 3.0's terms
(:func:`_complete3`): ``unit`` on its Float64 and Float32 variables (an array takes its
first element's), the UnitDefinitions after CoSimulation, each ModelStructure
``Output``'s dependencies as value references, and the independent variable ``time`` FMI 3.0
requires where the FMU declares none (pythonfmu3 does not; no call reads it).
"""
from __future__ import annotations

import os
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from fmus.modeldescription import describe
from fmus.units import DIMENSIONLESS, UNITS, UnitError

from ..ssp.archive import SystemFileError, check_zip
from ..ssp.wiring import read_model
from .interface import contract


class _Start:
    """A variable's start value as ``describe`` reads it from a slave (its getter)."""

    def __init__(self, value):
        self.value = value

    def getter(self):
        return float(self.value)


class _Declared:
    # what describe() reads of a slave, taken from the contract; no docstring: the
    # FMU keeps its own model description
    def __init__(self, units, feedthrough, starts):
        self.fmi_units, self.fmi_feedthrough, self.vars = units, feedthrough, starts


def complete(fmu: Path, role: str, ours: Path, out: Path | None = None) -> Path:
    """Write ``fmu`` completed for ``role`` (contract made from our FMU ``ours``) to ``out``
    (default: ``fmu`` itself, replaced)."""
    fmu, out = Path(fmu), Path(out or fmu)
    check_zip(fmu, "FMU", "modelDescription.xml")
    with zipfile.ZipFile(fmu) as z:
        entries = [(i, z.read(i.filename)) for i in z.infolist()]
    md = dict((i.filename, data) for i, data in entries)["modelDescription.xml"]
    try:
        root = ET.fromstring(md)
    except ET.ParseError as exc:
        raise SystemFileError(f"{fmu}: modelDescription.xml is not valid XML: {exc}") from None
    c = contract(role, ours)
    theirs = read_model(fmu)
    known = {**c.parameters, **c.diagnostic, **c.offered, **c.connected}
    descriptions = {v.name: v.description for v in read_model(ours).md.modelVariables}
    if theirs.fmi_version == "3.0":
        _complete3(fmu, root, theirs, known, descriptions)
        return _write(root, entries, out)
    units, starts = {}, {}
    for sv in root.find("ModelVariables").findall("ScalarVariable"):
        name, real = sv.get("name"), sv.find("Real")
        if real is None:
            continue
        unit = real.get("unit") or (known[name].unit if name in known else None)
        if unit:
            units[name] = unit
        if real.get("start") is not None:
            starts[int(sv.get("valueReference"))] = _Start(real.get("start"))
        if not sv.get("description") and descriptions.get(name):
            sv.set("description", descriptions[name])
    feedthrough = {v.name: bool(known[v.name].depends) if v.name in known else True
                   for v in theirs.outputs}
    for old in root.findall("UnitDefinitions"):
        root.remove(old)
    try:
        describe(root, _Declared(units, feedthrough, starts))
    except UnitError as exc:
        raise SystemFileError(f"{fmu}: {exc}") from None
    return _write(root, entries, out)


#: FMI 3.0's real types, the ones a unit goes on
_FLOATS3 = ("Float64", "Float32")


def _complete3(fmu: Path, root, theirs, known: dict, descriptions: dict) -> None:
    """Complete the FMI 3.0 modelDescription ``root`` (see the module docstring)."""
    used = set()
    for el in root.find("ModelVariables"):
        name = el.get("name")
        first = name if el.find("Dimension") is None else f"{name}[1]"
        if el.tag in _FLOATS3:
            unit = el.get("unit") or (known[first].unit if first in known else None)
            if unit and unit not in DIMENSIONLESS:
                try:
                    UNITS[unit]
                except UnitError as exc:
                    raise SystemFileError(f"{fmu}: variable {name}: {exc}") from None
                el.set("unit", unit)
                used.add(unit)
        if el.find("Dimension") is None and not el.get("description") \
                and descriptions.get(name):     # an element's words do not fit its array
            el.set("description", descriptions[name])
    variables = root.find("ModelVariables")
    if not any(e.get("causality") == "independent" for e in variables):
        free = max((int(e.get("valueReference")) for e in variables), default=-1) + 1
        variables.insert(0, ET.Element("Float64", name="time", valueReference=str(free),
                                       causality="independent", variability="continuous",
                                       description="simulation time"))
    for old in root.findall("UnitDefinitions"):
        root.remove(old)
    if used:
        ud = ET.Element("UnitDefinitions")
        for u in sorted(used):
            ET.SubElement(ET.SubElement(ud, "Unit", name=u), "BaseUnit",
                          {k: str(v) for k, v in UNITS[u].items()})
        after = max(i for i, e in enumerate(root) if e.tag in ("ModelExchange", "CoSimulation"))
        root.insert(after + 1, ud)
    inputs = " ".join(str(vr) for vr in dict.fromkeys(v.vr for v in theirs.inputs))
    by_vr = {}
    for v in theirs.outputs:
        by_vr.setdefault(v.vr, v.name)
    for out in root.find("ModelStructure").findall("Output"):
        name = by_vr.get(int(out.get("valueReference")))
        feeds = bool(known[name].depends) if name in known else True
        out.set("dependencies", inputs if feeds else "")


def _write(root, entries, out: Path) -> Path:
    """The FMU ``entries`` with ``root`` as its modelDescription, written to ``out``."""
    ET.indent(root)
    data = ET.tostring(root, encoding="UTF-8", xml_declaration=True)
    tmp = out.with_name(out.name + ".tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for info, content in entries:
            z.writestr(info, data if info.filename == "modelDescription.xml" else content)
    os.replace(tmp, out)
    return out
