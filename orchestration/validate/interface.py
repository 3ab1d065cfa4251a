"""``deburr check-interface``: does an FMU fit a role of the standard system
(``--role Controller My.fmu``), or do two FMUs that claim the same role offer the same
interface (``A.fmu B.fmu``)?

The interface of a role is what the system description and the master rely on: the
inputs, outputs, parameters and calculated parameters by name, each with its type,
causality, variability and unit, and which inputs each output depends on directly
(ModelStructure: the master orders its exchange and finds algebraic loops with it).
Value references, descriptions, capability flags and the implementation may differ.
Optionally (``--starts``) the start values of parameters and inputs (the defaults) too.

A role's contract (:func:`contract`) is made from our FMU of that role and the standard
system's connections (the sensed cell's for the Sensors role): its connected inputs and outputs (required, with their units), its
diagnostic outputs (outputs nobody connects: optional) and its parameters (optional: a
value set for one the FMU lacks is not applied). What a check finds is sorted
(:class:`Findings`): errors (the system cannot run or would run wrongly), warnings (it
runs, unchecked or without a figure) and information.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..ssp.cell import CONNECTIONS, COUPLING_CONNECTIONS, SENSED_CONNECTIONS, TIP_CONNECTIONS
from ..ssp.wiring import read_model

#: the causalities that make up a role's interface
KINDS = ("parameter", "calculatedParameter", "input", "output")


@dataclass(frozen=True)
class Port:
    """One variable of an interface."""
    name: str
    type: str
    causality: str
    variability: str
    unit: str | None     # None: no unit declared (unknown)
    start: object
    depends: tuple[str, ...] | None     # outputs: inputs it depends on directly (sorted)


def interface(fmu: Path) -> dict[str, Port]:
    """The interface of an FMU: every input, output, parameter and calculated parameter,
    by name. Raises ``SystemFileError`` (exit code 2) for a file that is not a readable FMU."""
    info = read_model(Path(fmu))
    inputs = sorted(v.name for v in info.vars.values() if v.causality == "input")
    ports = {}
    for v in info.vars.values():
        causality = v.causality or "local"
        if causality not in KINDS:
            continue
        depends = None
        if causality == "output":
            # FMI 2.0: an output without a dependencies attribute depends on every input
            depends = tuple(sorted(v.depends)) if v.depends is not None else tuple(inputs)
        ports[v.name] = Port(v.name, v.type, causality, v.variability or "continuous",
                             v.unit, v.start, depends)
    return ports


def _unit(u: str | None) -> str:
    return "no unit" if u is None else u


@dataclass
class Findings:
    """What a check found, sorted: ``errors`` (exit code 3), ``warnings``, ``info``."""
    errors: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    info: list[str] = field(default_factory=list)

    def all(self) -> list[str]:
        return self.errors + self.warnings + self.info


def _unit_finding(out: Findings, what: str, ua, ub, na, nb) -> None:
    """Two declared units that differ: an error; one declared, the other not: a warning."""
    if ua == ub:
        return
    line = f"{what}: unit {_unit(ua)} in {na}, {_unit(ub)} in {nb}"
    (out.warnings if ua is None or ub is None else out.errors).append(line)


def compare_findings(a: Path, b: Path, starts: bool = False) -> Findings:
    """Every difference between the interfaces of the FMUs ``a`` and ``b``, sorted: an
    input or output in one only, another type, causality, variability, declared unit or
    direct dependency are errors; a unit declared in one only is a warning; a parameter in
    one only and another start value are information."""
    A, B = interface(a), interface(b)
    na, nb = Path(a).name, Path(b).name
    if na == nb:
        na, nb = str(a), str(b)
    out = Findings()
    order = {n: i for i, n in enumerate(list(A) + [n for n in B if n not in A])}
    for name in sorted(A.keys() | B.keys(), key=order.get):
        pa, pb = A.get(name), B.get(name)
        if pa is None or pb is None:
            p, where = (pa, na) if pb is None else (pb, nb)
            sink = out.errors if p.causality in ("input", "output") else out.info
            sink.append(f"{p.causality} {name} [{_unit(p.unit)}]: in {where} only")
            continue
        for what in ("type", "causality", "variability"):
            x, y = getattr(pa, what), getattr(pb, what)
            if x != y:
                out.errors.append(f"{name}: {what} {x} in {na}, {y} in {nb}")
        _unit_finding(out, name, pa.unit, pb.unit, na, nb)
        if pa.depends is not None and pb.depends is not None and pa.depends != pb.depends:
            out.errors.append(f"{name}: depends directly on {' '.join(pa.depends) or 'no input'} "
                              f"in {na}, on {' '.join(pb.depends) or 'no input'} in {nb}")
        if starts and pa.causality in ("parameter", "input") and \
                _start(pa.start, pa.type) != _start(pb.start, pb.type):
            out.info.append(f"{name}: start {pa.start} in {na}, {pb.start} in {nb}")
    return out


def compare(a: Path, b: Path, starts: bool = False) -> list[str]:
    """Every difference between the interfaces of the FMUs ``a`` and ``b``, one message
    each (an empty list: the same interface); sorted in :func:`compare_findings`."""
    return compare_findings(a, b, starts).all()


#: diagnostic outputs the summary figures and plots read (orchestration/analysis/figures.py, plots.py)
REPORTED = {"Plant.tip_deflection[1]", "Plant.tip_deflection[2]", "Process.b1",
            "Process.in_contact"}


@dataclass(frozen=True)
class Contract:
    """What the standard system asks of an FMU in ``role`` (see the module docstring)."""
    role: str
    connected: dict[str, Port]      # inputs and outputs of the system's connections
    diagnostic: dict[str, Port]     # outputs nobody connects (recorded, some plotted)
    parameters: dict[str, Port]     # parameters and calculated parameters of ours
    #: the ports of the coupling connections: the force Jacobians and the stamps of the tool
    #: state (a cell whose plant has force_jacobian = 1 or whose trajectory has stamped = 1)
    jacobian: dict[str, Port] = field(default_factory=dict)
    #: the inputs the system offers (the measured tool tip, cell.TIP_CONNECTIONS): connected
    #: when the FMU has them
    offered: dict[str, Port] = field(default_factory=dict)


def _connections(role: str):
    """The system a role's contract is made from: the standard cell, or for a role only the
    sensed cell has (Sensors) the sensed cell."""
    if any(role in (c[0], c[2]) for c in CONNECTIONS):
        return CONNECTIONS
    return SENSED_CONNECTIONS


def contract(role: str, ours: Path) -> Contract:
    """The contract of ``role`` made from our FMU of it, ``ours``."""
    ports = interface(ours)
    wired = {v for sc, sv, ec, ev in _connections(role) for c, v in ((sc, sv), (ec, ev))
             if c == role}
    jac = {v for sc, sv, ec, ev in COUPLING_CONNECTIONS for c, v in ((sc, sv), (ec, ev))
           if c == role}
    offered = {ev for sc, sv, ec, ev in TIP_CONNECTIONS if ec == role}
    return Contract(role,
                    {n: p for n, p in ports.items() if n in wired and n not in offered},
                    {n: p for n, p in ports.items() if p.causality == "output"
                     and n not in wired and n not in jac},
                    {n: p for n, p in ports.items() if p.causality in
                     ("parameter", "calculatedParameter")},
                    {n: p for n, p in ports.items() if n in jac},
                    {n: p for n, p in ports.items() if n in offered})


def check_role(role: str, fmu: Path, ours: Path) -> Findings:
    """``fmu`` against the contract of ``role`` (made from our FMU ``ours``): a connected
    variable missing, of another causality or type, a declared unit that differs, or an
    output that depends directly on inputs where the role's does not (an algebraic loop in
    the system) are errors; no unit declared and a diagnostic output missing are warnings;
    parameters of ours it lacks (not the calculated ones) and variables of its own are
    information."""
    c, theirs = contract(role, ours), interface(fmu)
    name, ours_name = Path(fmu).name, f"our {role}"
    out = Findings()
    for n, p in c.connected.items():
        q = theirs.get(n)
        if q is None:
            out.errors.append(f"{p.causality} {n} [{_unit(p.unit)}]: missing (the system "
                              "connects it)")
            continue
        for what in ("causality", "type"):
            if getattr(q, what) != getattr(p, what):
                out.errors.append(f"{n}: {what} {getattr(q, what)}, the role's is "
                                  f"{getattr(p, what)}")
        if q.unit is None and p.unit is not None:
            out.warnings.append(f"{n}: no unit declared (the role's is {p.unit}): connected "
                                "unchecked")
        elif q.unit != p.unit:
            _unit_finding(out, n, q.unit, p.unit, name, ours_name)
        if p.causality == "output" and q.causality == "output" and not p.depends and q.depends:
            out.errors.append(f"{n}: depends directly on {' '.join(q.depends)}; the role's "
                              "does not (an algebraic loop in the system)")
    missing = [n for n in c.diagnostic if n not in theirs]
    if missing:
        needed = [n for n in missing if f"{role}.{n}" in REPORTED]
        out.warnings.append(f"diagnostic outputs missing (not recorded): {', '.join(missing)}"
                            + (f"; the summary and plots need {', '.join(needed)}" if needed
                               else ""))
    for n, p in c.diagnostic.items():
        q = theirs.get(n)
        if q is None:
            continue
        elif q.unit is None and p.unit is not None:
            out.warnings.append(f"{n}: no unit declared (the role's is {p.unit})")
        elif q.unit != p.unit:
            _unit_finding(out, n, q.unit, p.unit, name, ours_name)
    # a calculated parameter is the FMU's own result, never a value a scenario sets: one it
    # lacks is not a value left unapplied
    lacks = [n for n, p in c.parameters.items() if n not in theirs
             and p.causality == "parameter"]
    if lacks:
        out.info.append(f"parameters of {ours_name} it lacks (a value set for one is not "
                        f"applied): {', '.join(lacks)}")
    for n, p in c.offered.items():
        q = theirs.get(n)
        if q is None:
            continue
        for what in ("causality", "type"):
            if getattr(q, what) != getattr(p, what):
                out.errors.append(f"{n}: {what} {getattr(q, what)}, the role's is "
                                  f"{getattr(p, what)}")
        if q.unit is None and p.unit is not None:
            out.warnings.append(f"{n}: no unit declared (the role's is {p.unit}): connected "
                                "unchecked")
        elif q.unit != p.unit:
            _unit_finding(out, n, q.unit, p.unit, name, ours_name)
    lacks = [n for n in c.offered if n not in theirs]
    if lacks:
        out.info.append(f"offered inputs it lacks (not connected; the measured tool tip, for a "
                        f"controller without a model of the arm): {', '.join(lacks)}")
    lacks = [n for n in c.jacobian if n not in theirs]
    if lacks:
        out.info.append(f"coupling ports it lacks (the force Jacobians and the stamps of the "
                        f"tool state, which a cell with Plant.force_jacobian = 1 or "
                        f"Trajectory.stamped = 1 connects): {', '.join(lacks)}")
    own = [n for n in theirs if n not in c.connected and n not in c.diagnostic
           and n not in c.parameters and n not in c.jacobian and n not in c.offered]
    if own:
        out.info.append(f"variables of its own: {', '.join(own)}")
    for n in theirs.keys() & c.parameters.keys():
        p, q = c.parameters[n], theirs[n]
        if q.unit is not None and p.unit is not None and q.unit != p.unit:
            out.errors.append(f"parameter {n}: unit {q.unit}, ours is {p.unit} (a scenario "
                              "value for it would be taken in the wrong unit)")
    return out


def _start(value, typ):
    if value is None:
        return None
    if typ == "Real":
        return float(value)
    return value
