"""The command-line options of a swap (``--use ROLE=FILE.fmu``, ``--strict``), shared by
``deburr simulate``, ``deburr system`` and ``deburr sweep``;
:func:`orchestration.scenario.swaps.parse_use` reads them."""
from __future__ import annotations


def add_use_options(p) -> None:
    p.add_argument("--use", action="append", metavar="ROLE=FILE.fmu",
                   help="another FMU in a role (Plant, Process, Trajectory, Controller)")
    p.add_argument("--strict", action="store_true",
                   help="parameter values the swapped FMU lacks are errors, not warnings")
