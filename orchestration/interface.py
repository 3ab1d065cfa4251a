"""``deburr check-interface A.fmu B.fmu``: do two FMUs that claim the same role offer the
same interface?

The interface of a role is what the system description and the master rely on: the
inputs, outputs, parameters and calculated parameters by name, each with its type,
causality, variability and unit, and which inputs each output depends on directly
(ModelStructure: the master orders its exchange and finds algebraic loops with it).
Value references, descriptions, capability flags and the implementation may differ.
Optionally (``--starts``) the start values of parameters and inputs (the defaults) too.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .wiring import read_model

#: the causalities that make up a role's interface
KINDS = ("parameter", "calculatedParameter", "input", "output")
_DIMENSIONLESS = (None, "", "1")


@dataclass(frozen=True)
class Port:
    """One variable of an interface."""
    name: str
    type: str
    causality: str
    variability: str
    unit: str            # '' for dimensionless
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
                             "" if v.unit in _DIMENSIONLESS else v.unit, v.start, depends)
    return ports


def _unit(u: str) -> str:
    return u or "1"


def compare(a: Path, b: Path, starts: bool = False) -> list[str]:
    """Every difference between the interfaces of the FMUs ``a`` and ``b``, one message
    each (an empty list: the same interface)."""
    A, B = interface(a), interface(b)
    na, nb = Path(a).name, Path(b).name
    if na == nb:
        na, nb = str(a), str(b)
    out = []
    for name in A.keys() | B.keys():
        pa, pb = A.get(name), B.get(name)
        if pb is None:
            out.append(f"{pa.causality} {name} [{_unit(pa.unit)}]: in {na} only")
            continue
        if pa is None:
            out.append(f"{pb.causality} {name} [{_unit(pb.unit)}]: in {nb} only")
            continue
        for what in ("type", "causality", "variability"):
            x, y = getattr(pa, what), getattr(pb, what)
            if x != y:
                out.append(f"{name}: {what} {x} in {na}, {y} in {nb}")
        if pa.unit != pb.unit:
            out.append(f"{name}: unit {_unit(pa.unit)} in {na}, {_unit(pb.unit)} in {nb}")
        if pa.depends is not None and pb.depends is not None and pa.depends != pb.depends:
            out.append(f"{name}: depends directly on {' '.join(pa.depends) or 'no input'} in "
                       f"{na}, on {' '.join(pb.depends) or 'no input'} in {nb}")
        if starts and pa.causality in ("parameter", "input") and \
                _start(pa.start, pa.type) != _start(pb.start, pb.type):
            out.append(f"{name}: start {pa.start} in {na}, {pb.start} in {nb}")
    order = {n: i for i, n in enumerate(list(A) + [n for n in B if n not in A])}
    return sorted(out, key=lambda m: (order.get(_name_of(m), 1 << 30), m))


def _start(value, typ):
    if value is None:
        return None
    if typ == "Real":
        return float(value)
    return value


def _name_of(message: str) -> str:
    head = message.split(":")[0].split(" [")[0]
    return head.split(" ")[-1]
