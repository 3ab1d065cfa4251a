"""The ``deburr`` command line: build, system, validate, check-interface, fmu-metadata,
simulate, sweep.

Exit codes (docs/exit-codes.md):
  0  success
  1  internal error (a bug: rerun with --debug for the traceback)
  2  bad input: usage, scenario file, system file (SSP/FMU), parameter value, state file
  3  validation found problems
  4  the simulation failed: an FMU returned an error status, a non-finite output, or
     overran the per-step timeout (results up to the failure are kept)
  5  output folder not writable / disk full (refused before the run, or reported)
  6  an acceptance criterion of the scenario ([expect]) is not met
  130 interrupted (Ctrl-C / SIGTERM; results so far are kept)

Errors are one line ``deburr: error: ...`` on stderr (no traceback unless --debug); a list
of problems (a system not fit to run, several failed variants) is a header line and an
indented line per problem.
"""
from __future__ import annotations

import argparse
import atexit
import gc
import os
import sys

from ..build import command as build_command
from ..errors import CliError, Exit
from ..simulate import command as simulate_command
from ..sweep import command as sweep_command
from ..validate import command as validate_command

# Each command's parser sits with its code; each command imports the modules it uses when
# it runs: `deburr --help` and a refused scenario load no FMI layer, no physics and no
# plotting.
COMMANDS = (build_command, validate_command, simulate_command, sweep_command)

DESCRIPTION = ("Build, run and check the FMI co-simulation of robotic deburring with a "
               "flexible manipulator (Lin & Fu).")
#: the exit codes by name, for callers of :func:`main`
EXIT_OK, EXIT_INVALID, EXIT_EXPECT = Exit.OK, Exit.INVALID, Exit.EXPECT


def main(argv=None) -> int:
    # the process ends after the command: its heap (numpy, scipy, matplotlib, the FMUs'
    # modules) frozen out of the collector, the interpreter's teardown does not walk it
    atexit.unregister(gc.freeze)
    atexit.register(gc.freeze)
    parser = argparse.ArgumentParser(prog="deburr", description=DESCRIPTION)
    parser.add_argument("--debug", action="store_true", help="show tracebacks")
    sub = parser.add_subparsers(dest="command", required=True)
    for command in COMMANDS:
        command.add_parsers(sub)
    for p in sub.choices.values():   # --debug also after the command's name
        p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                       help="show tracebacks")
    args = parser.parse_args(argv)
    from ..master.aborts import Interrupted
    try:
        return args.func(args)
    except (KeyboardInterrupt, Interrupted) as exc:
        if args.debug:
            raise
        print(f"deburr: {exc or 'interrupted (Ctrl-C)'}", file=sys.stderr)
        return Exit.INTERRUPT
    except CliError as exc:
        if args.debug:
            raise
        print(f"deburr: error: {exc}", file=sys.stderr)
        return exc.code
    except Exception as exc:  # noqa: BLE001 - last line of defence: no traceback for users
        if args.debug:
            raise
        code = getattr(exc, "exit_code", None)
        if code is not None:
            print(f"deburr: error: {exc}", file=sys.stderr)
            return code
        print(f"deburr: internal error: {type(exc).__name__}: {exc} (rerun with --debug)",
              file=sys.stderr)
        return Exit.INTERNAL


def entry() -> None:
    """The ``deburr`` command: :func:`main`, then the process ends without the interpreter's
    teardown. A pythonfmu FMU built without our exit guard (a user's own, swapped in) can
    abort the process there, after the results are written (docs/pythonfmu.md, the exit
    guard): the exit status stays the command's."""
    code = main()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


if __name__ == "__main__":
    entry()
