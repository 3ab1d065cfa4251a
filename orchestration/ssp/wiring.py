"""The system's wiring: what each FMU's modelDescription declares (:func:`read_model`) and
the check of a system before it runs (:func:`check_system`): connections go from an output
to an input of existing variables, types and units agree, every input is connected or bound
to a value, and there is no algebraic loop among direct-feedthrough outputs (variable graph:
connection edges output -> input, ModelStructure dependencies input -> output).

FMI 2.0 and FMI 3.0 co-simulation FMUs are read into the same terms: an FMI 3.0 Float64 or
Float32 is a Real, Int32 an Integer (:data:`FMI3_TYPES`), and an FMI 3.0 array is one
variable per element, named as our arrays are (``tau[1]``, ``tau[2]``; ``A[1,2]``), each
the array's value reference and the element's index in the flattened array
(:attr:`Var.index`, row-major as fmi3GetFloat64 returns it)."""
from __future__ import annotations

import graphlib
import itertools
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from fmus.units import SCALE

from .archive import SystemFileError, check_zip
from .ssd import ComponentSpec, SystemSpec


#: FMI 3.0 variable types -> the type a connection compares (FMI 2.0's names); types not
#: listed keep their own name (Int8, UInt64, Binary, Clock, ...: no role connects one)
FMI3_TYPES = {"Float64": "Real", "Float32": "Real", "Int32": "Integer", "Boolean": "Boolean",
              "String": "String", "Enumeration": "Enumeration"}


@dataclass
class Var:
    name: str
    vr: int
    type: str
    causality: str
    variability: str
    unit: str | None
    start: object
    depends: list[str] | None = None     # inputs an output depends on (None: all)
    min: float | None = None             # declared range (None: none declared)
    max: float | None = None
    #: an FMI 3.0 array's element: its index in the flattened array (None: a scalar)
    index: int | None = None
    #: the FMI 3.0 type as declared (Float64, Float32, ...; None: FMI 2.0)
    fmi_type: str | None = None

    @property
    def key(self):
        """What names this variable in the master's transfers: its value reference, or
        (value reference, index) for an FMI 3.0 array's element."""
        return self.vr if self.index is None else (self.vr, self.index)


@dataclass
class ModelInfo:
    """What the master needs of one FMU's modelDescription."""
    path: Path
    md: object
    vars: dict[str, Var] = field(default_factory=dict)

    @property
    def fmi_version(self) -> str:
        """'2.0' or '3.0' (:func:`read_model` refuses others)."""
        return self.md.fmiVersion

    @property
    def sizes(self) -> dict[int, int]:
        """Value reference -> number of elements, of every FMI 3.0 array variable."""
        out: dict[int, int] = {}
        for v in self.vars.values():
            if v.index is not None:
                out[v.vr] = out.get(v.vr, 0) + 1
        return out

    @property
    def inputs(self):
        """The input signals (an FMI 3.0 input clock is none: the master activates it,
        orchestration/master/clocks.py)."""
        return [v for v in self.vars.values() if v.causality == "input" and v.type != "Clock"]

    @property
    def outputs(self):
        return [v for v in self.vars.values() if v.causality == "output"]


def read_model(path: Path) -> ModelInfo:
    """Read an FMU's modelDescription into a :class:`ModelInfo` (safe extraction check).
    Refused: an FMI 1.0 FMU and one of neither co-simulation nor Model Exchange (a Model
    Exchange FMU runs with a solver its role names: the master checks that)."""
    check_zip(path, "FMU", "modelDescription.xml")
    version = _fmi_version(path)
    if version is not None and version not in ("2.0", "3.0"):
        raise SystemFileError(f"{path}: an FMI {version} FMU; the master runs FMI 2.0 and "
                              "FMI 3.0 co-simulation FMUs")
    try:
        from fmpy import read_model_description  # the FMI layer: once a file is read
        md = read_model_description(str(path), validate=False)
    except Exception as exc:  # noqa: BLE001
        raise SystemFileError(f"{path}: cannot read modelDescription.xml: {exc}") from None
    version = str(md.fmiVersion)
    if md.coSimulation is None and md.modelExchange is None:
        raise SystemFileError(f"{path}: neither a co-simulation nor a Model Exchange FMU")
    info = ModelInfo(path=path, md=md)
    fmi3 = version == "3.0"
    for v in md.modelVariables:
        unit = getattr(v, "unit", None) or (v.declaredType.unit if v.declaredType else None)
        lo, hi = _number(v, "min"), _number(v, "max")
        if not fmi3:
            info.vars[v.name] = Var(v.name, v.valueReference, v.type, v.causality,
                                    v.variability, unit, v.start, min=lo, max=hi)
            continue
        typ = FMI3_TYPES.get(v.type, v.type)
        shape = _shape(md, v)
        if shape is None:
            info.vars[v.name] = Var(v.name, v.valueReference, typ, v.causality, v.variability,
                                    unit, v.start, min=lo, max=hi, fmi_type=v.type)
            continue
        names = _elements(v.name, shape)
        starts = str(v.start).split() if v.start is not None else []
        for i, name in enumerate(names):
            start = starts[i] if len(starts) == len(names) else (starts[0] if starts else None)
            info.vars[name] = Var(name, v.valueReference, typ, v.causality, v.variability,
                                  unit, start, min=lo, max=hi, index=i, fmi_type=v.type)
    for u in md.outputs or []:
        if u.dependencies is not None:          # absent attribute: depends on every input
            deps = [n for d in u.dependencies for n in _element_names(md, d)]
            for n in _element_names(md, u.variable):
                info.vars[n].depends = deps
    return info


def _fmi_version(path: Path) -> str | None:
    """The fmiVersion attribute of an FMU's modelDescription (None: unreadable; fmpy then
    says why)."""
    try:
        with zipfile.ZipFile(path) as z, z.open("modelDescription.xml") as f:
            for _, el in ET.iterparse(f, events=("start",)):
                return el.get("fmiVersion")
    except (OSError, KeyError, zipfile.BadZipFile, ET.ParseError):
        return None
    return None


def _shape(md, v) -> tuple[int, ...] | None:
    """An FMI 3.0 variable's array dimensions (None: a scalar); a dimension given by a
    structural parameter takes that parameter's start value."""
    dims = getattr(v, "dimensions", None) or []
    if not dims:
        return None
    shape = []
    for d in dims:
        if d.start is not None:
            shape.append(int(d.start))
            continue
        sp = d.variable or next((p for p in md.modelVariables
                                 if p.valueReference == d.valueReference), None)
        if sp is None or sp.start is None:
            raise SystemFileError(f"{v.name}: an array dimension without a size")
        shape.append(int(sp.start))
    return tuple(shape)


def _elements(name: str, shape: tuple[int, ...]) -> list[str]:
    """The element names of an array, row-major (FMI 3.0's flattening): ``tau[1]``,
    ``tau[2]``; ``A[1,1]``, ``A[1,2]``, ..."""
    return [f"{name}[{','.join(str(i + 1) for i in idx)}]"
            for idx in itertools.product(*(range(n) for n in shape))]


def _element_names(md, v) -> list[str]:
    """A model variable's names in :attr:`ModelInfo.vars` (its elements for an array)."""
    shape = _shape(md, v) if str(md.fmiVersion) == "3.0" else None
    return [v.name] if shape is None else _elements(v.name, shape)


def _number(v, what):
    """A variable's declared min or max (its own, else its type's) as a float, or None."""
    raw = getattr(v, what, None)
    if raw is None and v.declaredType is not None:
        raw = getattr(v.declaredType, what, None)
    try:
        return None if raw is None else float(raw)
    except ValueError:
        return None


def unit_problem(s: Var, e: Var) -> str | None:
    """Why a connection from ``s`` to ``e`` cannot carry its value for their units (None: it
    can). A variable that declares no unit has an unknown unit, which conflicts with none
    (see :func:`unit_warnings`); two declared units must be the same: the master converts
    no units, so a scaled form (mm -> m) is refused too, naming its factor."""
    if s.unit is None or e.unit is None or s.unit == e.unit:
        return None
    (bs, fs), (be, fe) = SCALE.get(s.unit, (s.unit, 1.0)), SCALE.get(e.unit, (e.unit, 1.0))
    hint = f"; 1 {s.unit} = {fs / fe:g} {e.unit}, and the master converts no units" \
        if bs == be else ""
    return f"units differ ({s.unit} -> {e.unit}{hint})"


def unit_warnings(spec: SystemSpec, models: dict[str, ModelInfo]) -> list[str]:
    """One line per variable whose unit is unknown (declared by neither the FMU nor its
    type) while the other end of its connection declares one: connected, but unchecked."""
    out = []
    for sc, sv, ec, ev in spec.connections:
        s, e = models.get(sc, ModelInfo(None, None)).vars.get(sv), \
            models.get(ec, ModelInfo(None, None)).vars.get(ev)
        if s is None or e is None or s.type != "Real":
            continue
        for comp, v, other in ((sc, s, e), (ec, e, s)):
            if v.unit is None and other.unit not in (None, "", "1"):
                line = f"{comp}.{v.name} declares no unit (connected to a variable in " \
                       f"{other.unit}): its unit is unknown, not checked"
                if line not in out:
                    out.append(line)
    return out


#: the coupling signals a cell may leave out, by base name, and the switches of the
#: components that use them as inputs: the force Jacobians of a process and the time stamps
#: of the tool state (the plant's t_x, the process's t_s). They are recorded only where a
#: system connects them, and an input of them may stay unconnected (its start value) unless
#: a switch of its component is bound nonzero (the plant's force_jacobian, the
#: trajectory's stamped; none for the process's t_x, which it only passes on)
COUPLING_SIGNALS = {"dF_dx": ("force_jacobian",), "dF_dv": ("force_jacobian",),
                    "t_s": ("force_jacobian", "stamped"), "t_x": ()}


def _base(name: str) -> str:
    return name.split("[", 1)[0]


#: (component, output array) recorded only in a system that connects it: the plant's raw
#: strain-gauge signals, read by the Sensors FMU of the sensed cell, and the process's force
#: Jacobians, read by the plant of the Jacobi cell; the standard cell records the columns it
#: always had
RECORDED_WHEN_CONNECTED = ({("Plant", "eps"), ("Plant", "t_x"), ("Process", "t_s")}
                           | {("Process", n) for n in ("dF_dx", "dF_dv")})
#: (component, output array) -> its switches: recorded where one of them is set nonzero (in
#: the system or by the scenario) or a connection reads it; the torque the drives apply
#: differs from the commanded one only with the drives' limits on
RECORDED_WHEN_SWITCHED = {("Plant", "tau_applied"): ("saturation", "friction")}


def _switched(c, switches, overrides) -> bool:
    values = {**c.parameters, **(overrides or {}).get(c.name, {})}
    return any(float(values.get(p, 0) or 0) != 0 for p in switches)


def recorded_columns(spec: SystemSpec, models: dict[str, ModelInfo],
                     overrides: dict | None = None) -> list[tuple]:
    """(component, name, key) of every Real output, in the order the master records them
    (but the outputs of :data:`RECORDED_WHEN_CONNECTED` that no connection reads, and those
    of :data:`RECORDED_WHEN_SWITCHED` whose switches are all off; ``overrides``: component ->
    parameter values the run sets over the system's)."""
    wired = {(sc, sv) for sc, sv, _, _ in spec.connections}

    def recorded(c, o):
        key = (c.name, _base(o.name))
        if (c.name, o.name) in wired:
            return True
        if key in RECORDED_WHEN_CONNECTED:
            return False
        if key in RECORDED_WHEN_SWITCHED:
            return _switched(c, RECORDED_WHEN_SWITCHED[key], overrides)
        return True
    return [(c.name, o.name, o.key) for c in spec.components for o in models[c.name].outputs
            if o.type == "Real" and recorded(c, o)]


def read_component(spec: SystemSpec, c: ComponentSpec) -> ModelInfo:
    """The ModelInfo of one component; a SystemFileError names it and its source."""
    path = (spec.path or Path(".")) / c.source
    try:
        return read_model(path)
    except SystemFileError as exc:
        raise SystemFileError(f"component {c.name}: " + str(exc).replace(str(path), c.source)) \
            from None


def load_models(spec: SystemSpec) -> dict[str, ModelInfo]:
    """Every component's ModelInfo; a SystemFileError names the component and its source."""
    return {c.name: read_component(spec, c) for c in spec.components}


def _graph(spec, models):
    """Variable graph: nodes (component, variable); edges connection and feedthrough."""
    edges = {}
    for sc, sv, ec, ev in spec.connections:
        edges.setdefault((sc, sv), []).append((ec, ev))
    for cname, m in models.items():
        for o in m.outputs:
            deps = o.depends if o.depends is not None else [i.name for i in m.inputs]
            for d in deps:
                edges.setdefault((cname, d), []).append((cname, o.name))
    return edges


def _predecessors(spec, models):
    """The variable graph as node -> the nodes with an edge into it."""
    preds = {}
    for n, succs in _graph(spec, models).items():
        for m in succs:
            preds.setdefault(m, []).append(n)
    return preds


def find_loop(spec, models):
    """An algebraic loop as a list of 'Comp.var' names (first = last), or None."""
    try:
        graphlib.TopologicalSorter(_predecessors(spec, models)).prepare()
    except graphlib.CycleError as exc:
        return [f"{c}.{v}" for c, v in exc.args[1]]
    return None


def levels(spec, models):
    """Dependency level of each connection's source output (0: state outputs): one more
    than its inputs' sources for an output fed through from inputs."""
    incoming = _predecessors(spec, models)
    level = {}
    try:
        order = list(graphlib.TopologicalSorter(incoming).static_order())
    except graphlib.CycleError:
        raise SystemFileError("algebraic loop") from None
    for n in order:
        preds = incoming.get(n, [])
        comp, var = n
        v = models[comp].vars.get(var)
        bump = 1 if (v is not None and v.causality == "output" and preds) else 0
        level[n] = (max(level[p] for p in preds) + bump) if preds else 0
    return {(sc, sv): level[(sc, sv)] for sc, sv, _, _ in spec.connections}


def _typename(v: Var) -> str:
    """A variable's type as its FMU declares it: FMI 3.0's own name beside ours."""
    if v.fmi_type is None or v.fmi_type == v.type:
        return v.type
    return f"{v.type} (FMI 3.0 {v.fmi_type})"


def _partial_arrays(c: ComponentSpec, m: ModelInfo, connected) -> list[str]:
    """FMI 3.0 array inputs of component ``c`` connected in part: fmi3SetFloat64 sets a
    whole array, so each is connected in every element or in none."""
    out, seen = [], {}
    for v in m.inputs:
        if v.index is not None:
            seen.setdefault(v.vr, []).append((c.name, v.name) in connected)
    for vr, flags in seen.items():
        if any(flags) and not all(flags):
            name = next(v.name for v in m.inputs if v.vr == vr).split("[", 1)[0]
            out.append(f"component {c.name}: array input {name!r} is connected in "
                       f"{sum(flags)} of its {len(flags)} elements: connect all or none")
    return out


def check_system(spec: SystemSpec, models: dict[str, ModelInfo] | None = None,
                 overrides: dict[str, dict] | None = None) -> list[str]:
    """Every problem of the system, as messages (empty list: fit to run); ``overrides``
    (component -> parameter values a run sets on top of the system's) for the switches of
    :data:`COUPLING_SIGNALS`."""
    problems = []
    if models is None:
        models = {}
        for c in spec.components:
            try:
                models[c.name] = read_component(spec, c)
            except SystemFileError as exc:
                problems.append(str(exc))
        if problems:
            return problems
    names = [c.name for c in spec.components]
    for n in set(names):
        if names.count(n) > 1:
            problems.append(f"component name {n!r} is used twice")
    connected = set()
    for sc, sv, ec, ev in spec.connections:
        where = f"connection {sc}.{sv} -> {ec}.{ev}"
        if sc not in models or ec not in models:
            problems.append(f"{where}: unknown component {sc if sc not in models else ec!r}")
            continue
        s, e = models[sc].vars.get(sv), models[ec].vars.get(ev)
        if s is None:
            problems.append(f"{where}: {sc} has no variable {sv!r}")
        if e is None:
            problems.append(f"{where}: {ec} has no variable {ev!r}")
        if s is None or e is None:
            continue
        if s.causality != "output":
            problems.append(f"{where}: start {sc}.{sv} is an {s.causality}, not an output")
        if e.causality != "input":
            problems.append(f"{where}: end {ec}.{ev} is an {e.causality}, not an input")
        if s.type != e.type:
            problems.append(f"{where}: types differ ({_typename(s)} -> {_typename(e)})")
        unit = unit_problem(s, e) if s.type == "Real" else None
        if unit:
            problems.append(f"{where}: {unit}")
        if (ec, ev) in connected:
            problems.append(f"{where}: input {ec}.{ev} is connected twice")
        connected.add((ec, ev))
    for c in spec.components:
        m = models.get(c.name)
        for p in c.parameters:
            v = m.vars.get(p)
            if v is None:
                problems.append(f"component {c.name}: parameter binding {p!r}: no such variable")
            elif v.causality not in ("parameter", "input"):
                problems.append(f"component {c.name}: parameter binding {p!r}: it is an "
                                f"{v.causality}, not a parameter")
        values = {**c.parameters, **(overrides or {}).get(c.name, {})}
        unused = {}                 # switch -> its inputs left unconnected
        for i in m.inputs:
            if (c.name, i.name) in connected or i.name in c.parameters:
                continue
            switches = COUPLING_SIGNALS.get(_base(i.name))
            if switches is None:
                problems.append(f"component {c.name}: input {i.name!r} is neither connected "
                                "nor given a value")
                continue
            for switch in switches:
                if values.get(switch, 0) != 0:
                    unused.setdefault(switch, []).append(i.name)
        for switch, names in unused.items():
            problems.append(f"component {c.name}: inputs {', '.join(names)} are not "
                            f"connected, but {switch} = {values[switch]!r} uses them")
        problems += _partial_arrays(c, m, connected)
        if c.step_divisor < 1:
            problems.append(f"component {c.name}: step divisor {c.step_divisor} must be >= 1")
    if not problems:
        loop = find_loop(spec, models)
        if loop:
            problems.append("algebraic loop among direct-feedthrough outputs: " + " -> ".join(loop))
    return problems
