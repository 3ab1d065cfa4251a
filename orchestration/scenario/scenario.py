"""Scenario files (TOML): which system, how long, master settings, parameter values, the
tool's start on the edge, the summary's window, ablation variants and swapped parts; every
key in docs/scenarios.md. :func:`load` reads one into a :class:`Scenario`.

Every key is checked before anything runs: unknown keys, wrong types, unknown
components or parameters and values outside a parameter's valid range are refused
with a message naming the key. A value may carry its unit, ``L = {value = 850, unit = "mm"}``;
a unit that is not the parameter's own (or a scaled form of it) is refused.
"""
from __future__ import annotations

import dataclasses
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

from fmus.controller.kinematics import REACH_MARGIN, inverse_kinematics, unreachable_cut
from fmus.controller.params import ControllerParams
from fmus.params import check_value
from fmus.plant.params import PlantFmuParams
from fmus.process import edge as E
from fmus.process.params import ProcessParams
from fmus.sensors.params import SensorsParams
from fmus.trajectory.params import TrajectoryParams
from fmus.units import SCALE as _SCALE

from ..edge.pieces import EdgeError
from ..edge.section import CLOSED_GAP, EdgeData
from ..edge.section import make as make_edge
from ..errors import InputError
from ..suggest import did_you_mean
from .expect import Criterion, check_relative, parse_criteria
from .swaps import parse_table


class Key(NamedTuple):
    """One key of a scenario file: its TOML type, unit, default and meaning (the
    reference, docs/scenarios.md, lists each; a test holds the two equal)."""
    type: type
    unit: str
    default: object
    meaning: str


#: every fixed key of a scenario file, by section ("" the top level); the component tables
#: ([Plant], ...) take the parameters of their records, [ablations.<variant>] keys
#: "Component.parameter", [expect] the figures of the summary (orchestration/scenario/expect.py)
KEYS: dict[str, dict[str, Key]] = {
    "": {
        "name": Key(str, "", "the file's stem", "names the results"),
        "description": Key(str, "", "", "written into the JSON and the plot's title"),
        "system": Key(str, "", "DeburringSystem.ssp", "the system file (SSP)"),
    },
    "experiment": {
        "stop_time": Key(float, "s", 12.0, "end of the run"),
        "start_time": Key(float, "s", None, "accepted, not supported by deburr simulate"),
    },
    "master": {
        "algorithm": Key(str, "", None, "gauss-seidel or jacobi"),
        "coupling_divisor": Key(int, "", None, "plant and process exchange every T/N"),
        "output_divisor": Key(int, "", 1, "rows per controller period"),
        "step_timeout": Key(float, "s", None, "wall-clock limit of a macro step"),
        "loop": Key(str, "", "auto", "the stepping loop: auto (compiled where it can) or python"),
    },
    "output": {
        "format": Key(str, "", "csv", "the results file: csv or npy"),
    },
    "summary": {
        "t_from": Key(float, "s", 2.0, "figures measured over t >= t_from"),
        "skip_after_change": Key(float, "s", 0.5, "left out after each burr change"),
    },
    "start": {
        "r_t": Key(float, "m", 0.0, "arc length along the edge"),
        "r_n": Key(float, "m", 0.0, "normal coordinate"),
        "elbow": Key(int, "", 1, "elbow configuration, 1 or -1"),
    },
    "reach": {
        "margin": Key(float, "deg", 20.0, "the elbow's least distance from the stretched "
                                          "and the folded pose along the cut"),
    },
}
#: tables of the top level besides KEYS' sections and the component tables ([edge]: its
#: keys are orchestration/edge/section.py's KEYS)
TABLES = ("ablations", "expect", "components", "edge")
TOP_KEYS = set(KEYS[""]) | {k for k in KEYS if k} | set(TABLES)
START_KEYS = {k: v.type for k, v in KEYS["start"].items()}
EXPERIMENT_KEYS = {k: v.type for k, v in KEYS["experiment"].items()}
MASTER_KEYS = {k: v.type for k, v in KEYS["master"].items()}
SUMMARY_KEYS = {k: v.type for k, v in KEYS["summary"].items()}
REACH_KEYS = {k: v.type for k, v in KEYS["reach"].items()}
OUTPUT_KEYS = {k: v.type for k, v in KEYS["output"].items()}
#: the results file formats ([output] format, --format)
OUTPUT_FORMATS = ("csv", "npy")
#: the system files `deburr build` writes into dist/
BUILT_SYSTEMS = ("DeburringSystem.ssp", "DeburringSystemNative.ssp", "DeburringSystemSensed.ssp",
                 "DeburringSystemSensedNative.ssp", "DeburringSystem.fmu")
#: the prefix of a `system` taken in --dist only
DIST_PREFIX = "dist:"


#: the record of a swapped role: its values are kept as written, and checked against that
#: FMU's own modelDescription when the run is set up (orchestration/scenario/swaps.py)
SWAPPED = type("Swapped", (), {})


class ScenarioError(InputError):
    """The scenario file is not usable; the message names the key."""


@dataclass
class Scenario:
    name: str
    path: Path | None
    description: str = ""
    system: str = "DeburringSystem.ssp"
    stop_time: float = 12.0
    algorithm: str | None = None
    coupling_divisor: int | None = None
    output_divisor: int = 1
    step_timeout: float | None = None
    #: the master's stepping loop (:data:`orchestration.master.master.LOOPS`)
    loop: str = "auto"
    output_format: str = "csv"
    parameters: dict[str, dict[str, object]] = field(default_factory=dict)
    summary: dict[str, float] = field(default_factory=dict)
    start: dict[str, float] = field(default_factory=dict)
    ablations: dict[str, dict[str, dict[str, object]]] = field(default_factory=dict)
    #: role -> another FMU file in it (``[components]``, ``--use``); per ablation variant too
    components: dict[str, Path] = field(default_factory=dict)
    ablation_components: dict[str, dict[str, Path]] = field(default_factory=dict)
    #: the swaps of the command line (``--use``), also in ``components``: they name the results
    use: dict[str, Path] = field(default_factory=dict)
    #: (role, FMU path) -> how the master integrates that Model Exchange FMU (a table
    #: ``Role = {fmu = ..., solver = ...}`` in ``[components]``)
    solvers: dict = field(default_factory=dict)
    #: parameter values the swapped FMU lacks are errors, not warnings
    strict: bool = False
    #: acceptance criteria by variant ("full": the scenario's [expect])
    expect: dict[str, list[Criterion]] = field(default_factory=dict)
    #: the edge of an [edge] table (None: the Process's own edge_kind 0 or 1)
    edge: EdgeData | None = None
    #: the elbow's least distance from the singular poses along the cut (rad, [reach])
    reach_margin: float = REACH_MARGIN


def component_records() -> dict:
    """Parameter records of our own components (for range and unit checks)."""
    return {"Plant": PlantFmuParams, "Process": ProcessParams, "Trajectory": TrajectoryParams,
            "Controller": ControllerParams, "Sensors": SensorsParams}


def _typed(where, value, typ):
    if typ is float and isinstance(value, (int, float)) and not isinstance(value, bool):
        if not math.isfinite(value):
            raise ScenarioError(f"{where} = {value!r} is not a finite number")
        return float(value)
    if typ is int and isinstance(value, int) and not isinstance(value, bool):
        return value
    if typ is str and isinstance(value, str):
        return value
    raise ScenarioError(f"{where} = {value!r} has the wrong type: expected {typ.__name__}")


def _param_value(where, value, fld):
    """Check one parameter value against its record field (type, unit, range)."""
    unit = fld.metadata.get("unit") if fld is not None else None
    if isinstance(value, dict):
        if set(value) != {"value", "unit"}:
            raise ScenarioError(f"{where}: a value with a unit is {{value = ..., unit = \"...\"}}, "
                                f"got keys {sorted(value)}")
        v, u = value["value"], value["unit"]
        if not isinstance(v, (int, float)) or isinstance(v, bool):
            raise ScenarioError(f"{where}: value {v!r} is not a number")
        if unit is not None and u != unit:
            base, scale = _SCALE.get(u, (None, None))
            if base != unit:
                raise ScenarioError(f"{where}: unit {u!r} is not the parameter's unit {unit!r}")
            v = v * scale
        value = v
    if fld is None:
        return value
    default = fld.default
    if isinstance(default, str):
        return _typed(where, value, str)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ScenarioError(f"{where} = {value!r} has the wrong type: expected a number"
                            + (f" in {unit}" if unit else ""))
    if "unit" in fld.metadata:
        try:
            check_value(fld, value)
        except ValueError as exc:
            raise ScenarioError(f"{where}: {exc}") from None
    if isinstance(default, int) and not isinstance(default, bool) and value != int(value):
        raise ScenarioError(f"{where} = {value!r} must be an integer")
    return value


def _params_table(where, table, records):
    if not isinstance(table, dict):
        raise ScenarioError(f"{where} must be a table of parameter values")
    comp = where.split(".")[-1]
    rec = records.get(comp)
    if rec is SWAPPED:
        return dict(table)
    fields = {f.name: f for f in dataclasses.fields(rec)} if rec else {}
    out = {}
    for k, v in table.items():
        if rec is not None and k not in fields:
            raise ScenarioError(f"[{where}] {k}: {comp} has no parameter {k!r}"
                                + did_you_mean(k, fields))
        out[k] = _param_value(f"[{where}] {k}", v, fields.get(k))
    return out


def value_records(sc: Scenario) -> dict:
    """What a ``Component.parameter`` value of ``sc`` is checked against here: our
    component's record, or :data:`SWAPPED` for a role another FMU takes (its values are
    checked against that FMU when the run is set up)."""
    return {**component_records(), **{r: SWAPPED for r in sc.components}}


def parse(data: dict, name: str, path: Path | None = None, components=None,
          use: dict[str, Path] | None = None) -> Scenario:
    records = component_records()
    base = path.parent if path is not None else Path(".")
    solvers: dict = {}
    swaps = {**parse_table(data.get("components"), base, solvers=solvers), **(use or {})}
    components = set(components or ["Plant", "Process", "Trajectory", "Controller", "Sensors"])
    unknown = set(data) - TOP_KEYS - components
    if unknown:
        first = sorted(unknown)[0]
        raise ScenarioError(f"unknown key(s) {sorted(unknown)}: expected {sorted(TOP_KEYS)} or a "
                            f"component name {sorted(components)}"
                            + did_you_mean(first, TOP_KEYS | components))
    sc = Scenario(name=_typed("name", data.get("name", name), str), path=path,
                  components=swaps, solvers=solvers, use=dict(use or {}))
    sc.description = _typed("description", data.get("description", ""), str)
    sc.system = _typed("system", data.get("system", sc.system), str)
    for section, keys in (("experiment", EXPERIMENT_KEYS), ("master", MASTER_KEYS),
                          ("summary", SUMMARY_KEYS), ("start", START_KEYS),
                          ("output", OUTPUT_KEYS), ("reach", REACH_KEYS)):
        table = data.get(section, {})
        if not isinstance(table, dict):
            raise ScenarioError(f"[{section}] must be a table")
        for k, v in table.items():
            if k not in keys:
                raise ScenarioError(f"[{section}] {k}: unknown key; known: {sorted(keys)}"
                                    + did_you_mean(k, keys))
            v = _typed(f"[{section}] {k}", v, keys[k])
            if section == "experiment":
                setattr(sc, k, v)
            elif section == "master":
                setattr(sc, k, v)
            elif section == "start":
                sc.start[k] = v
            elif section == "output":
                sc.output_format = v
            elif section == "reach":
                if not 0.0 <= v < 90.0:
                    raise ScenarioError(f"[reach] margin = {v!r} deg: must be >= 0 and < 90")
                sc.reach_margin = math.radians(v)
            else:
                sc.summary[k] = v
    if sc.output_format not in OUTPUT_FORMATS:
        raise ScenarioError(f"[output] format = {sc.output_format!r}: must be one of "
                            + ", ".join(repr(f) for f in OUTPUT_FORMATS))
    if not sc.stop_time > 0:
        raise ScenarioError(f"[experiment] stop_time = {sc.stop_time!r} s must be > 0")
    if sc.algorithm is not None and sc.algorithm not in ("gauss-seidel", "jacobi"):
        raise ScenarioError(f"[master] algorithm = {sc.algorithm!r}: must be 'gauss-seidel' or 'jacobi'")
    for k in ("coupling_divisor", "output_divisor"):
        v = getattr(sc, k)
        if v is not None and v < 1:
            raise ScenarioError(f"[master] {k} = {v!r} must be >= 1")
    if sc.step_timeout is not None and not sc.step_timeout > 0:
        raise ScenarioError(f"[master] step_timeout = {sc.step_timeout!r} s must be > 0")
    if sc.loop not in ("auto", "python"):
        raise ScenarioError(f"[master] loop = {sc.loop!r}: must be 'auto' or 'python'")
    for comp in sorted(components & set(data)):
        # a swapped role's values are checked against that FMU when the run is set up
        sc.parameters[comp] = _params_table(comp, data[comp], records if comp not in swaps
                                            else {comp: SWAPPED})
    if "edge" in data:
        apply_edge(sc, data["edge"], base)
    if sc.start or sc.edge is not None:
        own = sc.parameters.get("Controller", {}).get("elbow")
        if own is not None and own != sc.start.get("elbow", 1):
            raise ScenarioError(f"[Controller] elbow = {own}, [start] elbow = "
                                f"{sc.start.get('elbow', 1)}: the controller's design and the "
                                "start pose must have the same elbow")
        apply_start(sc)
    if data.get("expect"):
        sc.expect["full"] = _criteria("[expect]", data["expect"])
    abl = data.get("ablations", {})
    if not isinstance(abl, dict):
        raise ScenarioError("[ablations] must be a table of variants")
    for variant, table in abl.items():
        if not isinstance(table, dict):
            raise ScenarioError(f"[ablations.{variant}] must be a table of 'Component.parameter' = value")
        if variant == "full":
            raise ScenarioError("[ablations.full]: 'full' names the scenario itself; choose "
                                "another variant name")
        own = parse_table(table.get("components"), base, f"[ablations.{variant}.components]",
                          solvers=sc.solvers)
        if own:
            sc.ablation_components[variant] = own
        crit = table.get("expect", {})
        sc.ablations[variant] = parse_overrides(
            [(k, v) for k, v in table.items() if k not in ("components", "expect")], components,
            {**records, **{r: SWAPPED for r in {**swaps, **own}}},
            where=f"[ablations.{variant}]")
        if crit:
            sc.expect[variant] = _criteria(f"[ablations.{variant}.expect]", crit)
    try:
        check_relative(sc.expect, ["full", *sc.ablations])
    except ValueError as exc:
        raise ScenarioError(str(exc)) from None
    return sc


def _criteria(where, table) -> list[Criterion]:
    try:
        return parse_criteria(where, table)
    except ValueError as exc:
        raise ScenarioError(str(exc)) from None


def parse_overrides(items, components=None, records=None, where="--set"):
    """``[("Controller.fast_enabled", 0), ...]`` -> ``{"Controller": {"fast_enabled": 0}}``."""
    records = component_records() if records is None else records
    components = set(components or ["Plant", "Process", "Trajectory", "Controller", "Sensors"])
    out: dict[str, dict[str, object]] = {}
    for key, value in items:
        if "." not in key:
            raise ScenarioError(f"{where} {key!r}: expected Component.parameter")
        comp, par = key.split(".", 1)
        if comp not in components:
            raise ScenarioError(f"{where} {key!r}: unknown component {comp!r}; known: "
                                f"{sorted(components)}" + did_you_mean(comp, components))
        rec = records.get(comp)
        if rec is SWAPPED:
            out.setdefault(comp, {})[par] = value
            continue
        fields = {f.name: f for f in dataclasses.fields(rec)} if rec else {}
        if rec is not None and par not in fields:
            raise ScenarioError(f"{where} {key!r}: {comp} has no parameter {par!r}"
                                + did_you_mean(par, fields))
        out.setdefault(comp, {})[par] = _param_value(f"{where} {key}", value, fields.get(par))
    return out


def read_toml(path: Path, what: str, error: type[Exception]) -> dict:
    """The TOML file ``path`` as a dict; ``error`` (its message naming ``what`` and the path)
    if it is missing, not text or not TOML."""
    if not path.is_file():
        raise error(f"{what} {path} does not exist")
    try:
        return tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{what} {path} is not valid TOML: {exc}") from None
    except UnicodeDecodeError:
        raise error(f"{what} {path} is not a text file") from None


def load(path: Path, overrides: list[str] = (), use: dict[str, Path] | None = None) -> Scenario:
    """Read and check a scenario file; ``overrides`` are ``Component.parameter=value`` (on
    top of the component tables), ``section.key=value`` (``start.r_n=-0.002``,
    ``master.algorithm="jacobi"``, ``experiment.stop_time=3``: as if the file had it) or
    a top-level ``key=value`` (``system="Mine.ssp"``); ``use``: role -> another FMU file
    (``--use``)."""
    path = Path(path)
    data = read_toml(path, "scenario file", ScenarioError)
    items = []
    for o in overrides:
        if "=" not in o:
            raise ScenarioError(f"--set {o!r}: expected Component.parameter=value or "
                                "section.key=value")
        k, v = o.split("=", 1)
        k = k.strip()
        try:
            v = tomllib.loads(f"v = {v}")["v"]
        except tomllib.TOMLDecodeError:
            v = v
        section, _, key = k.rpartition(".")
        if k in KEYS[""]:
            data[k] = v             # a top-level key: checked by parse as if in the file
        elif section in KEYS and section:
            if not isinstance(data.setdefault(section, {}), dict):
                raise ScenarioError(f"--set {k!r}: [{section}] of the file is not a table")
            data[section][key] = v
        else:
            items.append((k, v))
    sc = parse(data, path.stem, path, use=use)
    for comp, vals in parse_overrides(items, records=value_records(sc)).items():
        sc.parameters.setdefault(comp, {}).update(vals)
    if items and (sc.start or sc.edge is not None):
        _check_start_and_cut(sc)      # the cut as the values set on the command line make it
    return sc


def _ours(sc: Scenario, comp: str, record) -> dict:
    """The values set for fields of our ``record`` (a swapped role may set others)."""
    names = {f.name for f in dataclasses.fields(record)}
    return {k: v for k, v in sc.parameters.get(comp, {}).items()
            if k in names and not isinstance(v, dict)}


def system_path(sc: Scenario, dist: Path) -> tuple[Path, bool]:
    """Where the scenario's ``system`` is: ``(path, from_dist)``. An absolute path is
    itself; ``dist:NAME`` is NAME in ``dist``; a relative path is taken in the scenario
    file's folder if it is there, else in ``dist`` (the system files of the build:
    ``system = "DeburringSystemNative.ssp"`` of the shipped scenarios)."""
    system = sc.system
    if system.startswith(DIST_PREFIX):
        name = system[len(DIST_PREFIX):]
        return Path(dist) / name, name in BUILT_SYSTEMS
    if Path(system).is_absolute():
        return Path(system), False
    if sc.path is not None:
        local = Path(sc.path).parent / system
        if local.exists():
            return local, False
    return Path(dist) / system, system in BUILT_SYSTEMS


def results_stem(sc: Scenario) -> str:
    """The stem of a run's results files: the scenario's name, then ``+Role=Name`` for each
    ``--use`` swap in role order (Name: the FMU file's name without ``.fmu``, any character
    but a letter, a digit, ``.``, ``_`` or ``-`` as ``_``): ``paper_simulation`` and
    ``paper_simulation+Controller=PDController`` side by side in one folder."""
    tags = "".join(f"+{role}={re.sub(r'[^A-Za-z0-9._-]', '_', Path(path).stem)}"
                   for role, path in sorted(sc.use.items()))
    return sc.name + tags


def process_edge(sc: Scenario) -> E.Edge:
    """The workpiece edge of the scenario: the Process's ``edge_kind, L, c1, c2, R`` and
    its contour ``edge`` as set in ``[Process]`` (or by ``[edge]``), else its record's
    defaults (ValueError: not an edge)."""
    pp = dataclasses.replace(ProcessParams(), **_ours(sc, "Process", ProcessParams))
    return E.of(pp)


#: what [edge] sets, which the component tables must leave to it
EDGE_PARAMETERS = {"Process": ("edge_kind", "edge", "burr_profile"),
                   "Controller": ("edge_kind", "edge", "ws_r_t_lo", "ws_r_t_hi"),
                   "Trajectory": ("r_t_end",)}


def apply_edge(sc: Scenario, table, base: Path) -> None:
    """The scenario's ``[edge]`` as one contour (orchestration/edge/section.py): the process's
    and the controller's ``edge_kind = 2`` and table, the trajectory's end of the cut, the
    controller's design workspace along the cut, the burr profile."""
    if not isinstance(table, dict):
        raise ScenarioError("[edge] must be a table")
    for comp, names in EDGE_PARAMETERS.items():
        clash = sorted(set(names) & set(sc.parameters.get(comp, {})))
        if clash and not (comp == "Process" and clash == ["burr_profile"] and "burr" not in table):
            raise ScenarioError(f"[{comp}] {clash[0]}: the [edge] table sets it; give the edge "
                                "in [edge] only")
    try:
        e = make_edge(table, base, sc.parameters.get("Process", {}))
    except EdgeError as exc:
        raise ScenarioError(str(exc)) from None
    sc.edge = e
    proc = sc.parameters.setdefault("Process", {})
    proc.update(edge_kind=2, edge=e.table)
    if e.burr_profile:
        proc["burr_profile"] = e.burr_profile
    r_t = sc.start.get("r_t", CLOSED_GAP if e.contour.closed else 0.0)
    sc.start.setdefault("r_t", r_t)
    sc.parameters.setdefault("Controller", {}).update(edge_kind=2, edge=e.table,
                                                      ws_r_t_lo=float(r_t), ws_r_t_hi=e.end)
    sc.parameters.setdefault("Trajectory", {})["r_t_end"] = e.end


def apply_start(sc: Scenario) -> None:
    """Put the tool at (r_n, r_t) on the scenario's edge: the plant's initial joint angles
    by rigid inverse kinematics, the trajectory's r_t0, our controller's design on the same
    elbow. Refuses an edge out of reach, and a cut out of reach (:func:`check_cut`)."""
    elbow = sc.start.get("elbow", 1)
    if elbow not in (1, -1):
        raise ScenarioError(f"[start] elbow = {elbow!r} must be 1 or -1")
    plant = dataclasses.replace(PlantFmuParams(), **_ours(sc, "Plant", PlantFmuParams))
    try:
        edge = process_edge(sc)
    except ValueError as exc:
        raise ScenarioError(f"[Process] edge: {exc}") from None
    r_t, r_n = sc.start.get("r_t", 0.0), sc.start.get("r_n", 0.0)
    x = E.point(edge, r_n, r_t)
    try:
        q = inverse_kinematics(plant.l1, plant.l2, x, elbow)
    except ValueError:
        raise ScenarioError(f"[start] the edge point ({x[0]:.4g}, {x[1]:.4g}) m (r_t = {r_t} m) is "
                            f"out of reach of the arm (l1 + l2 = {plant.l1 + plant.l2:.4g} m)") from None
    ctl = sc.parameters.get("Controller", {})
    if "Controller" not in sc.components and (elbow != ControllerParams.elbow or "elbow" in ctl):
        sc.parameters.setdefault("Controller", {})["elbow"] = elbow  # the design on it too
    check_cut(sc, edge, plant, elbow)
    if plant.gravity == 1:
        q = _rest_start(plant, x, elbow, q)
    sc.parameters.setdefault("Plant", {}).update(q_r0_1=float(q[0]), q_r0_2=float(q[1]))
    sc.parameters.setdefault("Trajectory", {})["r_t0"] = float(r_t)


def _check_start_and_cut(sc: Scenario) -> None:
    """:func:`check_cut` with the scenario's values as they are now."""
    plant = dataclasses.replace(PlantFmuParams(), **_ours(sc, "Plant", PlantFmuParams))
    try:
        edge = process_edge(sc)
    except ValueError as exc:
        raise ScenarioError(f"[Process] edge: {exc}") from None
    check_cut(sc, edge, plant, sc.start.get("elbow", 1))


def check_cut(sc: Scenario, edge: E.Edge, plant: PlantFmuParams, elbow: int) -> None:
    """Before anything runs: the cut from the start to the end of the cut (the trajectory's
    r_t_end) within the arm's reach, ``[reach] margin`` from its singular poses with the
    start's elbow (no elbow flip), the material on the far side of the edge from the arm's
    base at the start, the controller's design on the same elbow. ScenarioError naming the
    first point that fails."""
    tp = dataclasses.replace(TrajectoryParams(), **_ours(sc, "Trajectory", TrajectoryParams))
    cp = dataclasses.replace(ControllerParams(), **_ours(sc, "Controller", ControllerParams))
    r_t0, r_t1 = sc.start.get("r_t", 0.0), tp.r_t_end
    if cp.elbow != elbow and "Controller" not in sc.components:
        raise ScenarioError(f"[start] elbow = {elbow}, [Controller] elbow = {cp.elbow}: the "
                            "controller's design and the start pose must have the same elbow")
    if not r_t0 < r_t1:
        raise ScenarioError(f"[start] r_t = {r_t0!r} m lies at or beyond the end of the cut, "
                            f"r_t = {r_t1!r} m (Trajectory.r_t_end or [edge] end)")
    if edge.kind == E.CONTOUR and edge.contour.closed and r_t0 < CLOSED_GAP:
        raise ScenarioError(f"[start] r_t = {r_t0!r} m: a cut on a closed contour starts at "
                            f"least {CLOSED_GAP * 1e3:g} mm after the point where it closes "
                            "(where r_t jumps from the contour's length to 0)")
    x0 = E.point(edge, 0.0, r_t0)
    n0 = E.frame(edge, x0)[0]
    if not float(n0 @ x0) > 0.0:
        side = "material" if edge.kind == E.CONTOUR else "workpiece"
        raise ScenarioError(
            f"at the start (r_t = {r_t0:g} m, ({x0[0]:.4g}, {x0[1]:.4g}) m) the {side} lies "
            f"between the edge and the arm's base (its normal into the {side} points towards "
            "the base): the tool must come to the edge from its free side"
            + (f"; is [edge] material {'right' if edge.contour.side > 0 else 'left'}, or the "
               "edge reversed?" if edge.kind == E.CONTOUR else ""))
    why = unreachable_cut(plant.l1, plant.l2, edge, r_t0, r_t1, elbow, sc.reach_margin)
    if why is not None:
        raise ScenarioError(f"{why} ([reach] margin, Trajectory.r_t_end or [edge] end)")


def _rest_start(plant: PlantFmuParams, x, elbow: int, q_rigid):
    """Under gravity the arm starts at rest, sagged (the plant's initial state): the joint
    angles that put the sagged tool at x (``fmus.plant.statics.rest_pose``). The rigid pose
    where the arm record is invalid (its own check reports it)."""
    # the arm model (scipy) only for a scenario with gravity: loading the others stays light
    from fmus.plant import model as arm_model
    from fmus.plant import statics
    try:
        arm = arm_model.build(arm_model.PlantParams(
            **{f.name: getattr(plant, f.name) for f in dataclasses.fields(arm_model.PlantParams)}))
    except ValueError:
        return q_rigid
    try:
        q = statics.rest_pose(arm, x, lambda p: inverse_kinematics(plant.l1, plant.l2, p, elbow))
    except ValueError:
        q = None
    if q is None:
        raise ScenarioError(f"[start] under gravity the arm has no rest pose with the tool at "
                            f"({x[0]:.4g}, {x[1]:.4g}) m: its links' static sag does not "
                            f"converge or takes the tool out of reach")
    return q
