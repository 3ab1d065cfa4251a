"""The burr profile along the edge from a CSV: the arc length s and the burr height h, or
the process parameter b1 of eq. 2 (``s [mm], h [mm]`` or ``s [m], b1 [N.s/m]``), as the
process's ``burr_profile`` table (rows ``r_t h`` in metres, linear between rows, no burr
outside). b1 becomes a height through the process's own law b1 = k_b h burr_thickness.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .pieces import EdgeError
from .points import LENGTH_UNITS, read_table

#: units of b1 -> N.s/m
B1_UNITS = {"N.s/m": 1.0, "N s/m": 1.0, "Ns/m": 1.0, "N/(m/s)": 1.0, "N.s/mm": 1e3}


def read(path: Path, k_b: float, burr_thickness: float) -> tuple[str, np.ndarray, np.ndarray]:
    """``(the burr_profile table, s [m], h [m])`` of the CSV ``path``."""
    head, rows, lines = read_table(path, "[edge] burr")
    names = [n for n, _ in head]
    if len(names) != 2 or names[0] != "s" or names[1] not in ("h", "b1"):
        raise EdgeError(f"{path}: the header must name two columns, s and h (the burr "
                        f"height) or s and b1, e.g. 's [mm], h [mm]', not {', '.join(names)}")
    su, vu = head[0][1] or "m", head[1][1]
    if su not in LENGTH_UNITS:
        raise EdgeError(f"{path}: s in {su!r}: expected one of {', '.join(LENGTH_UNITS)}")
    s = rows[:, 0] * LENGTH_UNITS[su]
    if names[1] == "h":
        vu = vu or "m"
        if vu not in LENGTH_UNITS:
            raise EdgeError(f"{path}: h in {vu!r}: expected one of {', '.join(LENGTH_UNITS)}")
        h = rows[:, 1] * LENGTH_UNITS[vu]
    else:
        vu = vu or "N.s/m"
        if vu not in B1_UNITS:
            raise EdgeError(f"{path}: b1 in {vu!r}: expected one of {', '.join(B1_UNITS)}")
        if not k_b * burr_thickness > 0:
            raise EdgeError(f"{path}: b1 needs Process k_b and burr_thickness > 0 (b1 = k_b h "
                            "burr_thickness)")
        h = rows[:, 1] * B1_UNITS[vu] / (k_b * burr_thickness)
    if len(s) < 2:
        raise EdgeError(f"{path}: needs at least 2 rows")
    for k in range(1, len(s)):
        if not s[k] > s[k - 1]:
            raise EdgeError(f"{path} line {lines[k]}: s must increase from row to row")
    for k in range(len(s)):
        if h[k] < 0:
            raise EdgeError(f"{path} line {lines[k]}: the burr must be >= 0")
    table = "; ".join(f"{float(a)!r} {float(b)!r}" for a, b in zip(s, h))
    return table, s, h
