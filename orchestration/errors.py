"""The exit codes of ``deburr`` (docs/exit-codes.md), in one place: each error class carries
its kind's code as ``exit_code``, and the CLI returns these."""
from __future__ import annotations

from enum import IntEnum


class Exit(IntEnum):
    """What a ``deburr`` run's exit status says."""
    OK = 0             # done
    INTERNAL = 1       # a bug of ours (the traceback with --debug)
    INPUT = 2          # a file, key, value or argument the user can fix
    INVALID = 3        # `deburr validate` / `check-interface` found problems
    SIMULATION = 4     # a component failed, diverged or timed out while running
    OUTPUT = 5         # a result could not be written
    EXPECT = 6         # a scenario's acceptance criterion is not met
    INTERRUPT = 130    # SIGINT / SIGTERM: the results so far are kept


class BuildError(Exception):
    """``deburr build`` failed; the message names what is wrong."""
