"""Parameter records: one frozen dataclass per model, every field with its unit,
meaning, valid range and the source of its default value.

Pure Python (no pythonfmu): the FMU slaves expose the fields of a record as FMI
parameters, the tests and the scenario loader read the same metadata.
"""
from __future__ import annotations

import dataclasses
import math
import numbers
from typing import Any


def param(default: Any, unit: str, doc: str, *, source: str = "", lo: float | None = None,
          lo_open: bool = False, hi: float | None = None, hi_open: bool = False,
          causality: str = "parameter"):
    """A dataclass field carrying FMI metadata.

    Parameters
    ----------
    default : float | int | bool
        Default value (SI units).
    unit : str
        Unit string (``"m"``, ``"kg/m"``, ``"N.m2"``, ``"1"`` for dimensionless).
    doc : str
        One-line physical meaning.
    source : str
        Where the default value comes from.
    lo, hi : float, optional
        Bounds of the valid range; ``lo_open``/``hi_open`` make them strict.
    causality : str
        ``"parameter"`` or ``"calculatedParameter"``.
    """
    return dataclasses.field(default=default, metadata=dict(
        unit=unit, doc=doc, source=source, lo=lo, lo_open=lo_open, hi=hi, hi_open=hi_open,
        causality=causality))


def fields(record_or_cls) -> list[dataclasses.Field]:
    """The fields of a parameter record that carry metadata (in declaration order)."""
    return [f for f in dataclasses.fields(record_or_cls) if "unit" in f.metadata]


def plain(v) -> str:
    """A number as Python prints a float or an int (``repr(float(x))``), numpy's scalars too
    (whose repr is ``np.float64(0.5)``); anything else as its repr."""
    if isinstance(v, numbers.Integral) and not isinstance(v, bool):
        return repr(int(v))
    if isinstance(v, numbers.Real) and not isinstance(v, bool):
        return repr(float(v))
    return repr(v)


def plain_list(values) -> str:
    """A sequence of numbers as Python prints a list of floats: ``[0.0, 1.5]``."""
    return "[" + ", ".join(plain(float(v)) for v in values) + "]"


def check_value(f: dataclasses.Field, v) -> None:
    """Raise ``ValueError`` if ``v`` is not a valid value of the field ``f`` (the message
    names it, its value and the valid range)."""
    m = f.metadata
    if isinstance(v, bool) or isinstance(f.default, str):
        return
    if not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ValueError(f"parameter {f.name} = {plain(v)} is not a finite number")
    lo, hi = m.get("lo"), m.get("hi")
    if lo is not None and (v < lo or (m["lo_open"] and v == lo)):
        rel = ">" if m["lo_open"] else ">="
        raise ValueError(f"parameter {f.name} = {plain(v)} {m['unit']} is out of range: "
                         f"it must be {rel} {lo} ({m['doc']})")
    if hi is not None and (v > hi or (m["hi_open"] and v == hi)):
        rel = "<" if m["hi_open"] else "<="
        raise ValueError(f"parameter {f.name} = {plain(v)} {m['unit']} is out of range: "
                         f"it must be {rel} {hi} ({m['doc']})")


def check(record) -> None:
    """Raise ``ValueError`` naming the first parameter that is out of its valid range
    (or not a finite number)."""
    for f in fields(record):
        check_value(f, getattr(record, f.name))


def table(record_cls) -> str:
    """A markdown table of a record's fields (for the readmes)."""
    rows = ["| name | default | unit | meaning | valid | source |", "|---|---|---|---|---|---|"]
    for f in fields(record_cls):
        m = f.metadata
        rng = []
        if m["lo"] is not None:
            rng.append(("> " if m["lo_open"] else ">= ") + f"{m['lo']:g}")
        if m["hi"] is not None:
            rng.append(("< " if m["hi_open"] else "<= ") + f"{m['hi']:g}")
        rows.append(f"| `{f.name}` | {f.default!r} | {m['unit']} | {m['doc']} | "
                    f"{', '.join(rng)} | {m['source']} |")
    return "\n".join(rows)
