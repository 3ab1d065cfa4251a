"""What the modelDescription says beyond what pythonfmu writes.

pythonfmu's ``Fmi2Slave.to_xml`` writes the variables and their Outputs, but no units,
no UnitDefinitions, no InitialUnknowns, no output dependencies and no model description,
and start values with 16 significant digits. :func:`describe` adds them, reading what a
slave declares: ``fmi_units`` (variable name -> unit string), ``fmi_feedthrough`` (output
name -> depends directly on the inputs) and its class docstring. Elements go where the
FMI 2.0 schema orders them: UnitDefinitions right after CoSimulation, InitialUnknowns
after Outputs. No slave declares a type of its own, so there are no TypeDefinitions.
"""
from __future__ import annotations

from xml.etree.ElementTree import Element, SubElement

from .units import DIMENSIONLESS, UNITS, UnitError


def describe(root: Element, slave) -> Element:
    """Complete ``root``, the modelDescription pythonfmu made of ``slave``; returns it."""
    doc = (type(slave).__doc__ or "").strip()
    if doc:
        root.set("description", doc.splitlines()[0])
    variables = root.find("ModelVariables").findall("ScalarVariable")
    used = _units_and_starts(variables, slave)
    if used:
        _unit_definitions(root, used)
    _structure(root.find("ModelStructure"), variables, slave.fmi_feedthrough)
    return root


def _units_and_starts(variables, slave) -> set[str]:
    """Set each Real's unit and its start value with full double precision (repr: the
    shortest string that reads back to the same double); returns the units used."""
    used = set()
    for sv in variables:
        real = sv.find("Real")
        if real is None:
            continue
        unit = slave.fmi_units.get(sv.get("name"))
        if unit and unit not in DIMENSIONLESS:
            try:
                UNITS[unit]
            except UnitError as exc:
                raise UnitError(f"variable {sv.get('name')}: {exc}") from None
            real.set("unit", unit)
            used.add(unit)
        if real.get("start") is not None:
            var = slave.vars[int(sv.get("valueReference"))]
            real.set("start", repr(float(var.getter())))
    return used


def _unit_definitions(root: Element, used: set[str]) -> None:
    ud = Element("UnitDefinitions")
    for u in sorted(used):
        e = SubElement(ud, "Unit", name=u)
        SubElement(e, "BaseUnit", {k: str(v) for k, v in UNITS[u].items()})
    after = [i for i, c in enumerate(root) if c.tag == "CoSimulation"][0] + 1
    root.insert(after, ud)


def _structure(structure: Element, variables, feedthrough: dict[str, bool]) -> None:
    """Each output's dependencies (all inputs for a feedthrough output, none otherwise) and
    the InitialUnknowns: the outputs computed in initialization mode and the calculated
    parameters (FMI 2.0 section 2.2.8)."""
    inputs = " ".join(str(i) for i, sv in enumerate(variables, start=1)
                      if sv.get("causality") == "input")
    outputs = structure.find("Outputs")
    for u in (outputs.findall("Unknown") if outputs is not None else []):
        name = variables[int(u.get("index")) - 1].get("name")
        u.set("dependencies", inputs if feedthrough.get(name) else "")
    for old in structure.findall("InitialUnknowns"):
        structure.remove(old)
    unknowns = [i for i, sv in enumerate(variables, start=1)
                if (sv.get("causality") == "output"
                    and sv.get("initial") in (None, "calculated", "approx"))
                or sv.get("causality") == "calculatedParameter"]
    if unknowns:
        iu = SubElement(structure, "InitialUnknowns")
        for i in unknowns:
            SubElement(iu, "Unknown", index=str(i))
