"""``deburr fmu-metadata --role Controller My.fmu``: complete a plain pythonfmu FMU with
what its role's contract knows and pythonfmu does not write: the units of its connected
and diagnostic variables and of our parameters it shares, their descriptions, each
output's direct dependencies and the InitialUnknowns (ModelStructure).

The modelDescription is completed by the function our own build uses
(:func:`fmus.modeldescription.describe`), so its elements stay in FMI 2.0 schema order. A
unit the FMU declares itself is kept; an output of its own is declared to depend directly
on every input (what FMI 2.0 assumes when nothing is said); a contract output depends on
what the role's does (a Controller's torque on its inputs, a Plant's outputs on none).
"""
from __future__ import annotations

import os
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from fmus.modeldescription import describe
from fmus.units import UnitError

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
    known = {**c.parameters, **c.diagnostic, **c.connected}
    descriptions = {v.name: v.description for v in read_model(ours).md.modelVariables}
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
    ET.indent(root)
    data = ET.tostring(root, encoding="UTF-8", xml_declaration=True)
    tmp = out.with_name(out.name + ".tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for info, content in entries:
            z.writestr(info, data if info.filename == "modelDescription.xml" else content)
    os.replace(tmp, out)
    return out
