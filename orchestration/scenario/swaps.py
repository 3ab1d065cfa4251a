"""Another FMU in a role of the standard system: a scenario's ``[components]`` table,
``components.<Role>`` in an ablation variant, ``--use Role=path.fmu`` on the command line.

The system stays the standard one (its connections, step divisors and master settings);
only the swapped component's source changes, and the system is checked as usual
(connections by variable name, causality, types, units). Parameter values meant for our
FMU that the other one does not have (the scenario's settings, the SSP's bindings) are
not applied: :func:`fit` lists them (a warning, an error with ``strict``). Values it has
are checked against its own modelDescription: type, unit and declared min/max.

Parsing the keys (:func:`parse_table`, :func:`parse_use`) reads no FMU and loads no FMI
layer; :func:`fit` reads the swapped FMUs when a run is set up.
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

from fmus.units import SCALE, UNITS, UnitError

from ..errors import InputError
from ..ssp.archive import SystemFileError
from ..ssp.cell import TIP_CONNECTIONS as OFFERED
from ..ssp.ssd import SystemSpec
from ..ssp.wiring import check_system, read_model, unit_warnings

#: the roles of the standard system a file may take (Sensors: of the sensed cell)
ROLES = ("Plant", "Process", "Trajectory", "Controller", "Sensors")


class ComponentError(InputError):
    """A swap that cannot be made (unknown role, missing file, bad value); bad input."""


def _fmu_path(where: str, role, value, base: Path) -> tuple[str, Path]:
    if role not in ROLES:
        raise ComponentError(f"{where} {role}: unknown role; known: {', '.join(ROLES)}")
    if not isinstance(value, str) or not value:
        raise ComponentError(f"{where} {role} = {value!r}: expected the path of an FMU file")
    path = Path(value).expanduser()
    path = path if path.is_absolute() else base / path
    if not path.is_file():
        raise ComponentError(f"{where} {role} = {value!r}: no such file {path}")
    return role, path.resolve()


#: the solvers the master integrates a Model Exchange FMU with: the fixed-step classical
#: Runge-Kutta method and scipy.integrate's error-controlled ones
FIXED_STEP = ("rk4",)
VARIABLE_STEP = ("RK45", "DOP853", "Radau", "BDF", "LSODA")
SOLVERS = FIXED_STEP + VARIABLE_STEP
SOLVER_KEYS = ("fmu", "solver", "substeps", "rtol", "atol", "max_step", "event_tol")


@dataclass(frozen=True)
class Solver:
    """How the master integrates a Model Exchange FMU in a role (``[components] Role =
    {fmu = "...", solver = "rk4", substeps = 4}``): ``method`` one of :data:`SOLVERS`;
    ``substeps`` per communication step (rk4); ``rtol``, ``atol``, ``max_step`` (s) of a
    variable-step solver; ``event_tol`` (s, relative to max(1, |t|)): the width to which a
    state event is located."""
    method: str = "rk4"
    substeps: int = 1
    rtol: float = 1e-6
    atol: float = 1e-9
    max_step: float | None = None
    event_tol: float = 1e-12


def _positive(where: str, key: str, value, integer: bool = False):
    ok = isinstance(value, int) if integer else isinstance(value, (int, float))
    if isinstance(value, bool) or not ok or not math.isfinite(value) or value <= 0:
        kind = "an integer >= 1" if integer else "a number > 0"
        raise ComponentError(f"{where}.{key} = {value!r}: expected {kind}")
    return value if integer else float(value)


def parse_solver(where: str, table: dict) -> Solver:
    """The :class:`Solver` of a role's table (``where``: ``[components] Plant``); its keys
    and values checked, each refusal naming the key."""
    unknown = sorted(set(table) - set(SOLVER_KEYS))
    if unknown:
        from ..suggest import did_you_mean
        raise ComponentError(f"{where}: unknown key {unknown[0]!r}; known: "
                             f"{', '.join(SOLVER_KEYS)}" + did_you_mean(unknown[0], SOLVER_KEYS))
    if "solver" not in table:
        raise ComponentError(f"{where}: no solver: a table names the FMU and its solver, "
                             f"solver = one of {', '.join(SOLVERS)} (a co-simulation FMU "
                             "needs none: give its path alone)")
    method = table["solver"]
    if method not in SOLVERS:
        from ..suggest import did_you_mean
        raise ComponentError(f"{where}.solver = {method!r}: expected one of "
                             f"{', '.join(SOLVERS)}" + (did_you_mean(method, SOLVERS)
                                                        if isinstance(method, str) else ""))
    kw: dict = {"method": method}
    fixed = method in FIXED_STEP
    for key in ("substeps",) if fixed else ("rtol", "atol", "max_step"):
        if key in table:
            kw[key] = _positive(where, key, table[key], integer=key == "substeps")
    wrong = sorted(k for k in (("rtol", "atol", "max_step") if fixed else ("substeps",))
                   if k in table)
    if wrong:
        raise ComponentError(f"{where}.{wrong[0]}: not a setting of solver {method!r} ("
                             + ("a fixed-step solver: substeps" if fixed else
                                "a variable-step solver: rtol, atol, max_step") + ")")
    if "event_tol" in table:
        kw["event_tol"] = _positive(where, "event_tol", table["event_tol"])
    return Solver(**kw)


def parse_table(table, base: Path, where: str = "[components]",
                solvers: dict | None = None) -> dict[str, Path]:
    """``{"Controller": "My.fmu"}`` -> ``{"Controller": Path(base / "My.fmu")}``; paths
    relative to ``base`` (the scenario file's folder). A role's value may be a table
    ``{fmu = "My.fmu", solver = "rk4", substeps = 4}``: a Model Exchange FMU and the solver
    the master integrates it with, put in ``solvers`` ((role, path) -> :class:`Solver`)."""
    if table is None:
        return {}
    if not isinstance(table, dict):
        raise ComponentError(f"{where} must be a table of Role = \"path/to/file.fmu\"")
    out = {}
    for r, v in table.items():
        if isinstance(v, dict):
            solver = parse_solver(f"{where} {r}", v)
            if "fmu" not in v:
                raise ComponentError(f"{where} {r}: no fmu: expected fmu = \"path/to/file.fmu\"")
            role, path = _fmu_path(where, r, v["fmu"], base)
            if solvers is not None:
                solvers[(role, path)] = solver
        else:
            role, path = _fmu_path(where, r, v, base)
        out[role] = path
    return out


def parse_use(items, base: Path = Path(".")) -> dict[str, Path]:
    """``["Controller=My.fmu", ...]`` (``--use``, paths relative to ``base``)."""
    out = {}
    for item in items or ():
        role, sep, value = item.partition("=")
        if not sep:
            raise ComponentError(f"--use {item!r}: expected Role=path/to/file.fmu")
        out.update([_fmu_path("--use", role.strip(), value.strip(), base)])
    return out


@dataclass
class Fitted:
    """What :func:`fit` found: ``not_applied`` (component -> parameter -> value meant for
    our FMU that the swapped one lacks) and ``warnings`` (one line each)."""
    not_applied: dict[str, dict[str, object]] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)


def _value(where: str, value, var):
    """A scenario value for the variable ``var`` of a swapped FMU: its unit, type, range."""
    if isinstance(value, dict):
        if set(value) != {"value", "unit"}:
            raise ComponentError(f"{where}: a value with a unit is {{value = ..., unit = \"...\"}}")
        v, u = value["value"], value["unit"]
        if var.unit is None and u in SCALE:
            raise ComponentError(f"{where}: unit {u!r} cannot be converted: the FMU declares "
                                 "no unit for it (give the value in its own unit)")
        if var.unit is not None and u != var.unit:
            base, scale = SCALE.get(u, (None, None))
            if base != var.unit:
                raise ComponentError(f"{where}: unit {u!r} is not the unit {var.unit!r} the "
                                     f"FMU declares")
            v = v * scale
        value = v
    if var.type == "String":
        if not isinstance(value, str):
            raise ComponentError(f"{where} = {value!r}: the FMU's variable is a String")
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ComponentError(f"{where} = {value!r}: expected a finite number ({var.type})")
    if var.type in ("Integer", "Enumeration", "Boolean") and value != int(value):
        raise ComponentError(f"{where} = {value!r}: the FMU's variable is an {var.type}")
    unit = f" {var.unit}" if var.unit else ""
    if var.min is not None and value < var.min:
        raise ComponentError(f"{where} = {value!r}{unit} is below the FMU's min = {var.min!r}")
    if var.max is not None and value > var.max:
        raise ComponentError(f"{where} = {value!r}{unit} is above the FMU's max = {var.max!r}")
    return value


def _settable(var) -> bool:
    return var is not None and var.causality in ("parameter", "input")


def fit(spec: SystemSpec, params: dict[str, dict[str, object]], swaps: dict[str, Path],
        strict: bool = False, unconnected: tuple = ()) -> Fitted:
    """Put the FMUs ``swaps`` (role -> file) in their roles of ``spec`` and keep, of the
    SSP's bindings and of ``params`` (component -> values, changed in place), the values
    each swapped FMU has; the others are listed in :attr:`Fitted.not_applied` (with
    ``strict``: a :class:`ComponentError`). ``unconnected``: roles (the Model Exchange
    FMUs the master integrates) whose connections into inputs they lack are dropped with a
    warning (the force's Jacobian and its stamp have no meaning in continuous time)."""
    # lazy: parsing a scenario's swaps loads no FMI layer; a run needs it anyway
    out = Fitted()
    names = [c.name for c in spec.components]
    models = {}
    for role, path in swaps.items():
        if role not in names:
            raise ComponentError(f"cannot use {path.name} as {role}: the system has no "
                                 f"component {role!r} (it has {', '.join(names)})")
        c = spec.component(role)
        models[role] = info = read_model(path)
        c.source = str(path)            # absolute: taken as it is, not inside the SSP
        dropped = out.not_applied.setdefault(role, {})
        for k in list(c.parameters):
            var = info.vars.get(k)
            if not _settable(var):
                dropped[k] = c.parameters.pop(k)
            else:
                c.parameters[k] = _value(f"{role}.{k}", c.parameters[k], var)
        mine = params.get(role, {})
        for k in list(mine):
            var = info.vars.get(k)
            if not _settable(var):
                dropped[k] = mine.pop(k)
            else:
                mine[k] = _value(f"{role}.{k}", mine[k], var)
        if not dropped:
            del out.not_applied[role]
        # the inputs the system offers (the measured tool tip): connected only where the
        # FMU has them, silently (check-interface lists those it lacks)
        spec.connections = [cn for cn in spec.connections
                            if not (cn[2] == role and cn in OFFERED and cn[3] not in info.vars)]
        if role in unconnected:
            gone = [cn for cn in spec.connections if cn[2] == role and cn[3] not in info.vars]
            if gone:
                spec.connections = [cn for cn in spec.connections if cn not in gone]
                out.warnings.append(f"{role} ({path.name}) has no input "
                                    f"{', '.join(cn[3] for cn in gone)}: not connected")
    for role, values in out.not_applied.items():
        out.warnings.append(f"{role} ({swaps[role].name}) has no parameter "
                            f"{', '.join(sorted(values))}: not applied")
    if strict and out.not_applied:
        raise ComponentError("--strict: " + "; ".join(out.warnings))
    if swaps:
        others = {c.name: read_model((spec.path or Path(".")) / c.source)
                  for c in spec.components if c.name not in models}
        out.warnings += unit_warnings(spec, {**others, **models})
    return out


def place(spec: SystemSpec, fmus: dict[str, Path], swaps: dict[str, Path],
          strict: bool = False) -> dict[str, Path]:
    """The files of a system to write with the FMUs ``swaps`` in their roles: ``fmus``
    (component -> our FMU) with the swaps, the spec's sources ``resources/<component>.fmu``
    and its bindings fitted (:func:`fit`, warnings on stderr); the system checked first."""
    # lazy: parsing a scenario's swaps loads no FMI layer
    missing = [str(f) for c, f in fmus.items() if c not in swaps and not f.exists()]
    if missing:
        raise ComponentError(f"{', '.join(missing)} not found: run `deburr build` first")
    spec.path = Path("/")
    for c in spec.components:
        c.source = str(Path(fmus[c.name]).resolve())
    warn_once(fit(spec, {}, swaps, strict=strict).warnings, set(), sys.stderr)
    problems = check_system(spec)
    if problems:
        raise SystemFileError("the system is not fit to run:\n  " + "\n  ".join(problems))
    for role, path in swaps.items():
        for v in read_model(path).vars.values():
            try:
                UNITS[v.unit or "1"]
            except UnitError as exc:
                raise ComponentError(f"{role} ({path.name}), variable {v.name}: {exc}: the "
                                     "SSP's unit definitions cannot state it") from None
    out = {c.name: Path(c.source) for c in spec.components}
    for c in spec.components:
        c.source = f"resources/{c.name}.fmu"
    return out


def warn_once(lines, seen: set, stream) -> None:
    """Write each line of ``lines`` not written before (``seen``) as a warning."""
    for line in lines:
        if line not in seen:
            seen.add(line)
            stream.write(f"deburr: warning: {line}\n")
