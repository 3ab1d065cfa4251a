"""Units: the SI base-unit exponents of the unit strings our variables declare.

A unit string is a product of symbols joined by '.', at most one '/', each symbol with an
optional integer exponent: ``N.m``, ``kg/m``, ``N.s/m3``, ``1/(m2.s4)``. ``1`` and ``""``
mean dimensionless. The modelDescription's UnitDefinitions and the SSP's Units are made
from :data:`UNITS`.
"""
from __future__ import annotations

import math
import re

#: SI base-unit exponents of the symbols our unit strings are made of
SYMBOLS: dict[str, dict[str, int]] = {
    "m": {"m": 1}, "s": {"s": 1}, "kg": {"kg": 1}, "rad": {"rad": 1}, "K": {"K": 1},
    "A": {"A": 1}, "mol": {"mol": 1}, "cd": {"cd": 1},
    "N": {"kg": 1, "m": 1, "s": -2}, "Hz": {"s": -1}, "J": {"kg": 1, "m": 2, "s": -2},
    "W": {"kg": 1, "m": 2, "s": -3}, "Pa": {"kg": 1, "m": -1, "s": -2},
}

#: the unit strings of a dimensionless variable (declared without a unit)
DIMENSIONLESS = {"1", ""}


class UnitError(ValueError):
    """A unit string that is not made of known symbols."""


def unit_exponents(unit: str) -> dict[str, int]:
    """Base-unit exponents of a unit string (see the module docstring), zeros left out."""
    num, _, den = unit.partition("/")
    out: dict[str, int] = {}
    for part, sign in ((num, 1), (den.strip("()"), -1)):
        for tok in filter(None, part.split(".")):
            if tok == "1":
                continue
            m = re.fullmatch(r"([A-Za-z]+?)(-?\d+)?", tok)
            if not m or m.group(1) not in SYMBOLS:
                raise UnitError(f"unit {unit!r}: unknown symbol {tok!r}")
            e = int(m.group(2) or 1) * sign
            for b, x in SYMBOLS[m.group(1)].items():
                out[b] = out.get(b, 0) + x * e
    return {b: x for b, x in out.items() if x}


class _Units(dict):
    def __missing__(self, unit):
        self[unit] = unit_exponents(unit)
        return self[unit]


#: unit string -> base-unit exponents, computed on first use
UNITS = _Units()

#: the scaled units a scenario value may carry: unit -> (the FMU's unit, factor)
SCALE = {"mm": ("m", 1e-3), "cm": ("m", 1e-2), "km": ("m", 1e3), "ms": ("s", 1e-3),
         "deg": ("rad", math.pi / 180.0), "g": ("kg", 1e-3), "mN": ("N", 1e-3),
         "kN": ("N", 1e3), "mm/s": ("m/s", 1e-3), "kHz": ("Hz", 1e3)}
