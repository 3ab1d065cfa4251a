"""The exit codes of ``deburr`` (docs/exit-codes.md) and the kinds of error, in one place.

Every error a user may meet derives from one kind below and carries its code as
``exit_code``; the command line prints its message as one line and returns that code.
Stops from outside a run (SIGINT, SIGTERM, the step timeout) are
:class:`orchestration.master.aborts.Abort`, outside the ``Exception`` tree."""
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


class InputError(Exception):
    """A file, key, value or argument the user can fix."""
    exit_code = Exit.INPUT


class SimulationError(Exception):
    """A component failed, diverged or timed out while running."""
    exit_code = Exit.SIMULATION


class WriteError(Exception):
    """A result could not be written."""
    exit_code = Exit.OUTPUT


class ExpectError(Exception):
    """A scenario's acceptance criterion is not met."""
    exit_code = Exit.EXPECT


class BuildError(Exception):
    """``deburr build`` failed; the message names what is wrong."""


class CliError(Exception):
    """A command's argument the user can fix; carries the exit code."""

    def __init__(self, message: str, code: int = Exit.INPUT):
        super().__init__(message)
        self.code = code


def output_file(path, option: str):
    """``path``, a file a command is to write (``-o FILE``), as a ``Path``; refuses one whose
    folder does not exist (a mistyped folder is not made): exit code 2, before any work.
    A results folder (``simulate --out DIR``, ``build --dist DIR``) is made instead."""
    from pathlib import Path
    path = Path(path)
    folder = path.parent
    if not folder.is_dir():
        what = "is not a folder" if folder.exists() else "does not exist"
        raise CliError(f"{option} {path}: the folder {folder} {what}")
    return path
