"""The modelDescriptions a native FMU derives from its role's hand-written FMI 2.0 one
(``fmus/<role>/native/modelDescription.xml``): the FMI 3.0 form of it, and the Model
Exchange form of a role with a continuous state (FMI 2.0; its FMI 3.0 form again by
:func:`fmi3_description`).

Derived, not hand-written: the variables, their value references, starts, units and
descriptions stay written once, and the FMI 3.0 and Model Exchange FMUs cannot drift from
the co-simulation FMU their C code shares (fmus/native/readme.md).
"""
from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path


@dataclass(frozen=True)
class Exchange:
    """What a role's Model Exchange FMU changes of its co-simulation variables.

    ``states``: the outputs that are the continuous state, in the order of the C state
    vector (role.h ``model_get_states``); a state ``states[i]`` gets the derivative
    ``der(states[i])`` with the value reference ``VR_DERIVATIVE0 + i`` of config.h.
    ``rates``: the number of states whose derivative is itself a state (the first ones of a
    second-order system): ``der(states[i])`` then has the unit of ``states[i + rates]``.
    ``leaves_out``: variables with no meaning in continuous time (a step's integrator, the
    force held over a step and its Jacobian). ``feedthrough``: the outputs that depend
    directly on inputs (output -> those inputs); every other output depends on the state
    and the time only (``dependencies=""``)."""
    states: tuple[str, ...]
    rates: int
    leaves_out: tuple[str, ...]
    feedthrough: dict = field(default_factory=dict)


#: the roles with a Model Exchange FMU
EXCHANGE: dict[str, Exchange] = {
    "plant": Exchange(
        states=("q_r[1]", "q_r[2]", "q_f[1]", "q_f[2]", "q_f[3]", "q_f[4]",
                "dq_r[1]", "dq_r[2]", "dq_f[1]", "dq_f[2]", "dq_f[3]", "dq_f[4]"),
        rates=6,
        leaves_out=("h_max", "integrator", "force_jacobian", "t_s",
                    *(f"dF_dx[{i}]" for i in range(1, 5)), *(f"dF_dv[{i}]" for i in range(1, 5))),
        # the torque the drives apply now: the input's, saturated, less the friction
        feedthrough={"tau_applied[1]": ("tau[1]",), "tau_applied[2]": ("tau[2]",)}),
}


def config_value(folder: Path, name: str) -> str:
    """The value of ``#define name VALUE`` in ``folder/config.h`` (quotes removed): the C
    declaration is the one source of the Model Exchange FMU's identity and value references."""
    m = re.search(rf"^#define\s+{name}\s+(\S+)", (folder / "config.h").read_text(), re.M)
    if m is None:
        raise KeyError(f"{folder / 'config.h'} defines no {name}")
    return m.group(1).strip('"')


def _write(root: ET.Element) -> bytes:
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n"


def model_exchange_description(md: bytes, folder: Path, ex: Exchange) -> bytes:
    """The FMI 2.0 Model Exchange modelDescription from the role's co-simulation one: the
    ModelExchange element (the identity of config.h, the same SourceFiles with fmi2me.c for
    fmi2.c), the variables but ``ex.leaves_out``, the state derivatives after them, and the
    model structure for them (outputs and derivatives depend on every known)."""
    root = ET.fromstring(md)
    ident, guid = config_value(folder, "MODEL_ME_IDENTIFIER"), config_value(folder, "MODEL_ME_GUID")
    vr0 = int(config_value(folder, "VR_DERIVATIVE0"))
    root.set("modelName", ident)
    root.set("guid", guid)
    root.set("numberOfEventIndicators", "0")
    cs = root.find("CoSimulation")
    me = ET.Element("ModelExchange", {
        "modelIdentifier": ident, "needsExecutionTool": "false",
        "completedIntegratorStepNotNeeded": "true",
        "canBeInstantiatedOnlyOncePerProcess": "false",
        "canNotUseMemoryManagementFunctions": "true",
        "canGetAndSetFMUstate": cs.get("canGetAndSetFMUstate"),
        "canSerializeFMUstate": cs.get("canSerializeFMUstate"),
        "providesDirectionalDerivative": "false"})
    files = cs.find("SourceFiles")
    for f in files.iter("File"):
        if f.get("name") == "fmi2.c":
            f.set("name", "fmi2me.c")
    me.append(files)
    root.insert(list(root).index(cs), me)
    root.remove(cs)

    mv = root.find("ModelVariables")
    old = [sv.get("name") for sv in mv.findall("ScalarVariable")]
    for sv in list(mv):
        if sv.get("name") in ex.leaves_out:
            mv.remove(sv)
        elif sv.get("name") == "t_x":           # the state's time is the time: continuous
            sv.set("variability", "continuous")
    by_name = {sv.get("name"): sv for sv in mv.findall("ScalarVariable")}
    index = {name: i + 1 for i, name in enumerate(by_name)}
    ders = []
    for i, s in enumerate(ex.states):
        sv = by_name[s]
        real = {"derivative": str(index[s])}
        unit = by_name[ex.states[i + ex.rates]].find("Real").get("unit") if i < ex.rates else None
        if unit:
            real["unit"] = unit
        d = ET.SubElement(mv, "ScalarVariable", {
            "name": f"der({s})", "valueReference": str(vr0 + i),
            "description": f"time derivative of {s}", "causality": "local",
            "variability": "continuous"})
        ET.SubElement(d, "Real", real)
        index[d.get("name")] = len(index) + 1
        ders.append(d.get("name"))

    ms = root.find("ModelStructure")
    outputs = [old[int(u.get("index")) - 1] for u in ms.find("Outputs")]
    initial = [old[int(u.get("index")) - 1] for u in ms.find("InitialUnknowns")]
    for child in list(ms):
        ms.remove(child)
    for tag, names in (("Outputs", outputs), ("Derivatives", ders),
                       ("InitialUnknowns", sorted(initial + ders, key=index.get))):
        el = ET.SubElement(ms, tag)
        for n in names:
            u = ET.SubElement(el, "Unknown", {"index": str(index[n])})
            if tag == "Outputs":
                u.set("dependencies", " ".join(str(index[i]) for i in ex.feedthrough.get(n, ())))
    return _write(root)


#: the value reference of the independent variable time, which FMI 3.0 declares (after
#: every role's variables: fmus/native/fmi3.c VR_TIME)
TIME_VR = 2147483647

#: FMI 2.0 capability flags and their FMI 3.0 names (those our FMUs declare)
_FLAGS = {"needsExecutionTool": "needsExecutionTool",
          "canBeInstantiatedOnlyOncePerProcess": "canBeInstantiatedOnlyOncePerProcess",
          "canGetAndSetFMUstate": "canGetAndSetFMUState",
          "canSerializeFMUstate": "canSerializeFMUState",
          "providesDirectionalDerivative": "providesDirectionalDerivatives",
          "canHandleVariableCommunicationStepSize": "canHandleVariableCommunicationStepSize",
          "maxOutputDerivativeOrder": "maxOutputDerivativeOrder",
          "completedIntegratorStepNotNeeded": None}
#: the attributes of an FMI 2.0 Real (String) that FMI 3.0 Float64 (String) keeps
_KEPT = ("declaredType", "quantity", "unit", "displayUnit", "relativeQuantity", "min", "max",
         "nominal", "unbounded")


def fmi3_description(md: bytes) -> tuple[bytes, list[str]]:
    """The FMI 3.0 modelDescription of an FMI 2.0 one of ours (co-simulation or Model
    Exchange), and its SourceFiles with the FMI 3.0 layer (fmi3.c, fmi3me.c) for the FMI 2.0
    one (FMI 3.0 lists them in sources/buildDescription.xml: :func:`build_description`).

    The same variables with the same names (scalars: ``tau[1]``, ``tau[2]``), value
    references, starts and units, and the independent variable time (:data:`TIME_VR`); Real
    is Float64; the instantiationToken is the guid (the
    C layer checks one string for both versions); the model structure by value reference."""
    r2 = ET.fromstring(md)
    root = ET.Element("fmiModelDescription", {"fmiVersion": "3.0"})
    for a in ("modelName", "description", "author", "version", "copyright", "license",
              "generationTool", "variableNamingConvention"):
        if r2.get(a) is not None:
            root.set(a, r2.get(a))
    root.set("instantiationToken", r2.get("guid"))
    sources = []
    for tag in ("ModelExchange", "CoSimulation"):
        el = r2.find(tag)
        if el is None:
            continue
        new = ET.SubElement(root, tag, {"modelIdentifier": el.get("modelIdentifier")})
        for a2, a3 in _FLAGS.items():
            if a3 and el.get(a2) is not None:
                new.set(a3, el.get(a2))
        if tag == "CoSimulation":
            new.set("hasEventMode", "false")
        else:
            new.set("needsCompletedIntegratorStep", "false")
        layer = {"fmi2.c": "fmi3.c", "fmi2me.c": "fmi3me.c"}
        sources = [layer.get(f.get("name"), f.get("name")) for f in el.iter("File")]
    for tag in ("UnitDefinitions", "LogCategories", "DefaultExperiment"):
        if r2.find(tag) is not None:
            root.append(r2.find(tag))

    svs = r2.find("ModelVariables").findall("ScalarVariable")
    vr_of_index = {str(i + 1): sv.get("valueReference") for i, sv in enumerate(svs)}
    mv = ET.SubElement(root, "ModelVariables")
    ET.SubElement(mv, "Float64", {"name": "time", "valueReference": str(TIME_VR),
                                  "description": "the simulation time",
                                  "causality": "independent", "variability": "continuous",
                                  "unit": "s"})
    for sv in svs:
        attrs = {a: sv.get(a) for a in ("name", "valueReference", "description", "causality",
                                        "variability", "initial") if sv.get(a) is not None}
        real, string = sv.find("Real"), sv.find("String")
        if real is not None:
            v = ET.SubElement(mv, "Float64", attrs)
            for a in _KEPT + ("start",):
                if real.get(a) is not None:
                    v.set(a, real.get(a))
            if real.get("derivative") is not None:
                v.set("derivative", vr_of_index[real.get("derivative")])
        elif string is not None:
            v = ET.SubElement(mv, "String", attrs)
            if string.get("start") is not None:
                ET.SubElement(v, "Start", {"value": string.get("start")})
        else:
            raise ValueError(f"variable {sv.get('name')}: only Real and String variables")

    ms = ET.SubElement(root, "ModelStructure")
    s2 = r2.find("ModelStructure")
    for tag2, tag3 in (("Outputs", "Output"), ("Derivatives", "ContinuousStateDerivative"),
                       ("InitialUnknowns", "InitialUnknown")):
        for u in s2.find(tag2) if s2.find(tag2) is not None else ():
            el = ET.SubElement(ms, tag3, {"valueReference": vr_of_index[u.get("index")]})
            deps = u.get("dependencies")
            if deps is not None:
                el.set("dependencies", " ".join(vr_of_index[i] for i in deps.split()))
            if u.get("dependenciesKind") is not None:
                el.set("dependenciesKind", u.get("dependenciesKind"))
    return _write(root), sources


#: the roles with a clocked FMI 3.0 FMU (fmus/native/fmi3clocked.c): the description of
#: their input clock
CLOCKED: dict[str, str] = {
    "controller": "the samples of the control law: a fixed periodic clock of interval T "
                  "(300 Hz by default), activated by the importer",
}


def clocked_description(md3: bytes, folder: Path, clock_doc: str) -> tuple[bytes, list[str]]:
    """The FMI 3.0 modelDescription of a sampled role's clocked FMU from its FMI 3.0 one
    (:func:`fmi3_description`): the identity of config.h (MODEL_CLOCKED_IDENTIFIER,
    MODEL_CLOCKED_GUID), an event mode, the input Clock MODEL_CLOCK_VR (``fixed``, no
    ``intervalDecimal``: its interval is the period parameter, which the importer reads with
    fmi3GetIntervalDecimal), and the layer fmi3clocked.c. The other variables are not
    clocked: they keep their FMI 3.0 forms, so that a host may set and get them at any
    communication point, and the outputs change only at the clock's activations."""
    root = ET.fromstring(md3)
    ident = config_value(folder, "MODEL_CLOCKED_IDENTIFIER")
    root.set("modelName", ident)
    root.set("instantiationToken", config_value(folder, "MODEL_CLOCKED_GUID"))
    cs = root.find("CoSimulation")
    cs.set("modelIdentifier", ident)
    cs.set("hasEventMode", "true")
    ET.SubElement(root.find("ModelVariables"), "Clock", {
        "name": config_value(folder, "MODEL_CLOCK_NAME"),
        "valueReference": config_value(folder, "MODEL_CLOCK_VR"),
        "description": clock_doc, "causality": "input", "variability": "discrete",
        "intervalVariability": "fixed"})
    return _write(root), []


def build_description(model_identifier: str, sources: list[str]) -> bytes:
    """sources/buildDescription.xml of an FMI 3.0 source FMU: its C files, C99."""
    root = ET.Element("fmiBuildDescription", {"fmiVersion": "3.0"})
    cfg = ET.SubElement(root, "BuildConfiguration", {"modelIdentifier": model_identifier})
    files = ET.SubElement(cfg, "SourceFileSet", {"language": "C99"})
    for s in sources:
        ET.SubElement(files, "SourceFile", {"name": s})
    return _write(root)
