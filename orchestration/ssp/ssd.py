"""The system as data: SSP 1.0 archives (SystemStructure.ssd + the FMUs in resources/).

:func:`write_ssp` writes one from a :class:`SystemSpec`; :func:`read_ssp` reads one back
(our own or another tool's, within the subset used here: one system of FMU components,
inline parameter bindings, connections, DefaultExperiment, our master annotation).
Every component's inline ParameterSet is named :data:`PARAMETER_SET`; the reader applies
every set it finds, whatever its name.

Master settings are stored as an annotation of type ``org.deburr.master`` on the
DefaultExperiment (elements of the namespace :data:`MASTER_NS`): the co-simulation
algorithm (``gauss-seidel`` or ``jacobi``), the macro step, each component's
communication step and the scenario's start pose on the edge (``[start]``: what the
plant's initial angles and the trajectory's r_t0 were computed from). What :func:`write_ssp` writes validates against the SSP 1.0 schemas
(``orchestration/validate/checks.py``).
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

from ..reproducible import write_zip
from .archive import SystemFileError, safe_extract

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "deburr": "urn:deburr:ssp:master:1",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}
for _p, _u in NS.items():
    ET.register_namespace(_p, _u)
MASTER_ANNOTATION = "org.deburr.master"
#: the name of every component's ParameterSet: one name for the whole system, as hosts that
#: apply one named set at initialization need (ecos: ``init(parameter_set=PARAMETER_SET)``)
PARAMETER_SET = "parameters"
#: the namespace of the master annotation's elements (version 1 of its content)
MASTER_NS = NS["deburr"]


def _q(prefix, tag):
    return f"{{{NS[prefix]}}}{tag}"


@dataclass
class ComponentSpec:
    name: str
    source: str                       # path inside the SSP (resources/X.fmu) or a file path
    parameters: dict[str, float | str] = field(default_factory=dict)
    step_divisor: int = 1             # communication step = macro_step / step_divisor


@dataclass
class SystemSpec:
    name: str
    components: list[ComponentSpec]
    connections: list[tuple[str, str, str, str]]   # (start comp, start var, end comp, end var)
    start_time: float = 0.0
    stop_time: float = 1.0
    macro_step: float = 1.0 / 300.0
    algorithm: str = "gauss-seidel"
    output_divisor: int = 1            # record every macro_step / output_divisor... (>=1)
    units: dict[str, dict[str, int]] = field(default_factory=dict)
    #: comp -> (name, kind, unit[, type]): the type "String" writes an ssc:String connector
    connectors: dict[str, list[tuple]] = field(default_factory=dict)
    start: dict[str, float] = field(default_factory=dict)   # the scenario's [start] (r_t, r_n, elbow)
    path: Path | None = None           # where it was read from

    def component(self, name: str) -> ComponentSpec:
        for c in self.components:
            if c.name == name:
                return c
        raise KeyError(name)


def _fmt(v: float) -> str:
    return repr(float(v))


def _bindings(pbs, c: ComponentSpec) -> None:
    """Inline parameter values of one component (ssd:ParameterBinding/ssv:ParameterSet)."""
    pb = ET.SubElement(pbs, _q("ssd", "ParameterBinding"))
    pv = ET.SubElement(pb, _q("ssd", "ParameterValues"))
    ps = ET.SubElement(pv, _q("ssv", "ParameterSet"), version="1.0", name=PARAMETER_SET)
    params = ET.SubElement(ps, _q("ssv", "Parameters"))
    for k, v in c.parameters.items():
        p = ET.SubElement(params, _q("ssv", "Parameter"), name=k)
        if isinstance(v, str):              # a String parameter: a path, a contour's table
            ET.SubElement(p, _q("ssv", "String"), value=v)
        else:
            ET.SubElement(p, _q("ssv", "Real"), value=_fmt(v))


def write_ssp(spec: SystemSpec, fmus: dict[str, Path], path: Path) -> Path:
    """Write ``spec`` with the FMU files ``fmus`` (component name -> file) into ``path``."""
    root = ET.Element(_q("ssd", "SystemStructureDescription"), version="1.0", name=spec.name)
    system = ET.SubElement(root, _q("ssd", "System"), name=spec.name)
    elements = ET.SubElement(system, _q("ssd", "Elements"))
    for c in spec.components:
        comp = ET.SubElement(elements, _q("ssd", "Component"), name=c.name,
                             type="application/x-fmu-sharedlibrary", source=c.source)
        cons = ET.SubElement(comp, _q("ssd", "Connectors"))
        for name, kind, unit, *typ in spec.connectors.get(c.name, []):
            con = ET.SubElement(cons, _q("ssd", "Connector"), name=name, kind=kind)
            if typ and typ[0] == "String":       # a String parameter: a path, a table
                ET.SubElement(con, _q("ssc", "String"))
                continue
            real = ET.SubElement(con, _q("ssc", "Real"))
            if unit:
                real.set("unit", unit)
        if c.parameters:
            pbs = ET.SubElement(comp, _q("ssd", "ParameterBindings"))
            _bindings(pbs, c)
        # the component's communication step for other masters (libcosim reads this hint)
        anns = ET.SubElement(comp, _q("ssd", "Annotations"))
        ann = ET.SubElement(anns, _q("ssc", "Annotation"), type="com.opensimulationplatform")
        ET.SubElement(ann, _q("osp", "StepSizeHint"), value=_fmt(spec.macro_step / c.step_divisor))
    conns = ET.SubElement(system, _q("ssd", "Connections"))
    for sc, sv, ec, ev in spec.connections:
        ET.SubElement(conns, _q("ssd", "Connection"), startElement=sc, startConnector=sv,
                      endElement=ec, endConnector=ev)
    if spec.units:
        units = ET.SubElement(root, _q("ssd", "Units"))
        for u, exps in sorted(spec.units.items()):
            e = ET.SubElement(units, _q("ssc", "Unit"), name=u)
            ET.SubElement(e, _q("ssc", "BaseUnit"), {k: str(v) for k, v in exps.items()})
    de = ET.SubElement(root, _q("ssd", "DefaultExperiment"), startTime=_fmt(spec.start_time),
                       stopTime=_fmt(spec.stop_time))
    anns = ET.SubElement(de, _q("ssd", "Annotations"))
    ann = ET.SubElement(anns, _q("ssc", "Annotation"), type=MASTER_ANNOTATION)
    m = ET.SubElement(ann, _q("deburr", "Master"), algorithm=spec.algorithm,
                      macroStep=_fmt(spec.macro_step), outputDivisor=str(spec.output_divisor))
    for c in spec.components:
        ET.SubElement(m, _q("deburr", "Step"), component=c.name, divisor=str(c.step_divisor))
    if spec.start:
        ET.SubElement(m, _q("deburr", "Start"), {k: _fmt(v) for k, v in spec.start.items()})
    ET.indent(root)
    entries = {c.source: Path(fmus[c.name]).read_bytes() for c in spec.components}
    entries["SystemStructure.ssd"] = ET.tostring(root, encoding="UTF-8", xml_declaration=True)
    return write_zip(path, entries)


def read_ssd(text: bytes, where: str = "SystemStructure.ssd") -> SystemSpec:
    """Parse a SystemStructure.ssd into a :class:`SystemSpec`."""
    try:
        return _read_ssd(text, where)
    except (ValueError, TypeError, AttributeError) as exc:
        raise SystemFileError(f"{where}: malformed: {type(exc).__name__}: {exc}") from None


def _read_ssd(text: bytes, where: str) -> SystemSpec:
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise SystemFileError(f"{where}: not valid XML: {exc}") from None
    if root.tag != _q("ssd", "SystemStructureDescription"):
        raise SystemFileError(f"{where}: root element is {root.tag}, not ssd:SystemStructureDescription")
    system = root.find("ssd:System", NS)
    if system is None:
        raise SystemFileError(f"{where}: no ssd:System")
    comps, connectors = [], {}
    for comp in system.findall("ssd:Elements/ssd:Component", NS):
        name, source = comp.get("name"), comp.get("source")
        if not name or not source:
            raise SystemFileError(f"{where}: a Component lacks its name or source")
        params = {}
        for p in comp.findall("ssd:ParameterBindings/ssd:ParameterBinding/ssd:ParameterValues/"
                              "ssv:ParameterSet/ssv:Parameters/ssv:Parameter", NS):
            value = None
            for typ in ("Real", "Integer", "Boolean", "String"):
                e = p.find(f"ssv:{typ}", NS)
                if e is not None:
                    raw = e.get("value")
                    if typ == "String":
                        if raw is None:
                            raise SystemFileError(f"{where}: parameter {name}.{p.get('name')} "
                                                  "has no value")
                        value = raw
                        continue
                    try:
                        value = (raw.lower() == "true") if typ == "Boolean" else float(raw)
                    except (AttributeError, ValueError):
                        raise SystemFileError(f"{where}: parameter {name}.{p.get('name')} has "
                                              f"value {raw!r}, not a number") from None
            if value is None:
                raise SystemFileError(f"{where}: parameter {name}.{p.get('name')} has no value")
            params[p.get("name")] = value
        connectors[name] = [(c.get("name"), c.get("kind"),
                             (c.find("ssc:Real", NS).get("unit") if c.find("ssc:Real", NS) is not None else None))
                            for c in comp.findall("ssd:Connectors/ssd:Connector", NS)]
        comps.append(ComponentSpec(name=name, source=source, parameters=params))
    conns = []
    for c in system.findall("ssd:Connections/ssd:Connection", NS):
        ends = [c.get(a) for a in ("startElement", "startConnector", "endElement", "endConnector")]
        if None in ends:
            raise SystemFileError(f"{where}: a Connection lacks an attribute: {c.attrib}")
        conns.append(tuple(ends))
    spec = SystemSpec(name=root.get("name") or system.get("name"), components=comps,
                      connections=conns, connectors=connectors)
    de = root.find("ssd:DefaultExperiment", NS)
    if de is not None:
        spec.start_time = float(de.get("startTime", 0.0))
        spec.stop_time = float(de.get("stopTime", spec.start_time + 1.0))
        for ann in de.findall("ssd:Annotations/ssc:Annotation", NS):
            if ann.get("type") != MASTER_ANNOTATION:
                continue
            m = ann.find("deburr:Master", NS)
            spec.algorithm = m.get("algorithm", spec.algorithm)
            spec.macro_step = float(m.get("macroStep", spec.macro_step))
            spec.output_divisor = int(m.get("outputDivisor", 1))
            for s in m.findall("deburr:Step", NS):
                try:
                    spec.component(s.get("component")).step_divisor = int(s.get("divisor"))
                except KeyError:
                    raise SystemFileError(f"{where}: master annotation names unknown component "
                                          f"{s.get('component')!r}") from None
            start = m.find("deburr:Start", NS)
            if start is not None:
                spec.start = {k: float(v) for k, v in start.attrib.items()}
    for u in root.findall("ssd:Units/ssc:Unit", NS):
        b = u.find("ssc:BaseUnit", NS)
        spec.units[u.get("name")] = {k: int(v) for k, v in (b.attrib.items() if b is not None else [])}
    if not (math.isfinite(spec.macro_step) and spec.macro_step > 0):
        raise SystemFileError(f"{where}: macro step {spec.macro_step!r} must be > 0")
    if spec.algorithm not in ("gauss-seidel", "jacobi"):
        raise SystemFileError(f"{where}: unknown algorithm {spec.algorithm!r} "
                              "(gauss-seidel or jacobi)")
    return spec


def read_ssp(path: Path, extract_to: Path) -> SystemSpec:
    """Extract an SSP archive safely and read its system structure."""
    safe_extract(path, extract_to, "SSP")
    return read_extracted(path, extract_to)


def read_extracted(path: Path, extract_to: Path) -> SystemSpec:
    """The system structure of the SSP ``path`` extracted into ``extract_to``."""
    ssd = extract_to / "SystemStructure.ssd"
    if not ssd.exists():
        raise SystemFileError(f"{path}: no SystemStructure.ssd in the archive")
    spec = read_ssd(ssd.read_bytes(), where=f"{path}:SystemStructure.ssd")
    spec.path = extract_to
    for c in spec.components:
        f = (extract_to / c.source).resolve()
        if extract_to.resolve() not in f.parents:
            raise SystemFileError(f"{path}: component {c.name} source {c.source!r} lies outside the archive")
        if not f.exists():
            raise SystemFileError(f"{path}: component {c.name}: {c.source} is not in the archive")
    return spec
