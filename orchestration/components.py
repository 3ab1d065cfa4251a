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

from fmus.controller.params import ControllerParams
from fmus.trajectory.params import TrajectoryParams
from fmus.units import UNITS, UnitError

from .archive import SystemFileError
from .exitcodes import Exit
from .ssp import SystemSpec

#: the roles of the standard system a file may take (Sensors: of the sensed cell)
ROLES = ("Plant", "Process", "Trajectory", "Controller", "Sensors")
#: scaled units a scenario value may carry: unit -> (the FMU's unit, factor)
SCALE = {"mm": ("m", 1e-3), "cm": ("m", 1e-2), "km": ("m", 1e3), "ms": ("s", 1e-3),
         "deg": ("rad", math.pi / 180.0), "g": ("kg", 1e-3), "mN": ("N", 1e-3),
         "kN": ("N", 1e3), "mm/s": ("m/s", 1e-3), "kHz": ("Hz", 1e3)}


class ComponentError(Exception):
    """A swap that cannot be made (unknown role, missing file, bad value); bad input."""
    exit_code = Exit.INPUT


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


def parse_table(table, base: Path, where: str = "[components]") -> dict[str, Path]:
    """``{"Controller": "My.fmu"}`` -> ``{"Controller": Path(base / "My.fmu")}``; paths
    relative to ``base`` (the scenario file's folder)."""
    if table is None:
        return {}
    if not isinstance(table, dict):
        raise ComponentError(f"{where} must be a table of Role = \"path/to/file.fmu\"")
    return dict(_fmu_path(where, r, v, base) for r, v in table.items())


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
        strict: bool = False) -> Fitted:
    """Put the FMUs ``swaps`` (role -> file) in their roles of ``spec`` and keep, of the
    SSP's bindings and of ``params`` (component -> values, changed in place), the values
    each swapped FMU has; the others are listed in :attr:`Fitted.not_applied` (with
    ``strict``: a :class:`ComponentError`)."""
    # lazy: parsing a scenario's swaps loads no FMI layer; a run needs it anyway
    from .wiring import read_model, unit_warnings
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


#: the task's figures the summary needs, with our records' defaults
_TASK = {"Controller.lambda_d": ControllerParams.lambda_d, "Trajectory.f_td": TrajectoryParams.f_td,
         "Trajectory.b3": TrajectoryParams.b3}


def place(spec: SystemSpec, fmus: dict[str, Path], swaps: dict[str, Path],
          strict: bool = False) -> dict[str, Path]:
    """The files of a system to write with the FMUs ``swaps`` in their roles: ``fmus``
    (component -> our FMU) with the swaps, the spec's sources ``resources/<component>.fmu``
    and its bindings fitted (:func:`fit`, warnings on stderr); the system checked first."""
    # lazy: parsing a scenario's swaps loads no FMI layer
    from .wiring import check_system, read_model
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


def cell_figures(master, settings: dict[str, dict[str, object]]) -> dict[str, float]:
    """The task's figures (desired normal force, desired cutting force, b3): each the FMU's
    value if it has that parameter, else the value set for it, else our record's default."""
    out = {}
    for key, default in _TASK.items():
        comp, name = key.split(".")
        if name in master.models[comp].vars:
            out[key] = master.get_parameter(comp, name)
        else:
            v = settings.get(comp, {}).get(name, default)
            out[key] = float(v["value"] if isinstance(v, dict) else v)
    return out


def warn_once(lines, seen: set, stream) -> None:
    """Write each line of ``lines`` not written before (``seen``) as a warning."""
    for line in lines:
        if line not in seen:
            seen.add(line)
            stream.write(f"deburr: warning: {line}\n")
