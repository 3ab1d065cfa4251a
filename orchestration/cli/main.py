"""The ``deburr`` command line: build, simulate, validate, check-interface, sweep.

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
from pathlib import Path

from ..errors import Exit

# Each command imports the modules it uses when it runs: `deburr --help` and a refused
# scenario load no FMI layer, no physics and no plotting.

EXIT_OK, EXIT_INTERNAL, EXIT_INPUT, EXIT_INVALID, EXIT_SIMULATION, EXIT_OUTPUT, EXIT_INTERRUPT = (
    Exit.OK, Exit.INTERNAL, Exit.INPUT, Exit.INVALID, Exit.SIMULATION, Exit.OUTPUT,
    Exit.INTERRUPT)
EXIT_EXPECT = Exit.EXPECT


class CliError(Exception):
    """An error the user can fix; carries the exit code."""

    def __init__(self, message: str, code: int = EXIT_INPUT):
        super().__init__(message)
        self.code = code


def _cmd_build(args) -> int:
    from ..build import fmus as build
    for role in args.only or []:
        if role not in build.ROLES:
            raise CliError(f"unknown FMU role {role!r}; known: {', '.join(build.ROLES)}")
    dist = Path(args.dist)
    built = build.build_all(dist, roles=args.only or None)
    for f in built:
        print(f"built {f}")
    if not args.only:
        from ..build import systemfiles as system
        for f in system.build_system(dist):
            print(f"built {f}")
    return EXIT_OK


def _cmd_validate(args) -> int:
    from ..validate import checks
    files = [Path(f) for f in args.files] or built_files(Path(args.dist))
    problems = checks.validate_paths(files or None, dist=Path(args.dist))
    for f in files:
        print(f"checked {f}")
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} problem(s) found in {len(files)} file(s)")
        return EXIT_INVALID
    print(f"0 problems found in {len(files)} file(s)")
    return EXIT_OK


def built_files(dist: Path) -> list[Path]:
    """What ``deburr validate`` checks by default: every FMU and SSP the build wrote."""
    return sorted((dist / "fmus").glob("*.fmu")) + sorted(dist.glob("*.fmu")) + \
        sorted(dist.glob("*.ssp"))


def _cmd_simulate(args) -> int:
    from ..scenario import scenario as scen
    from ..scenario.swaps import parse_use
    sc = scen.load(Path(args.scenario), overrides=args.set or [], use=parse_use(args.use))
    sc.strict = args.strict
    unchecked = ""
    from ..simulate import run           # the master and its FMI layer: once the scenario is fit to run
    if args.no_ablations:
        sc.ablations = {}
    if args.format is not None:
        sc.output_format = args.format
    if args.stop_time is not None:
        if not (args.stop_time > 0 and args.stop_time != float("inf")):
            raise CliError(f"--stop-time {args.stop_time!r}: must be a finite time > 0")
        if args.stop_time < sc.stop_time and sc.expect:
            # the criteria are claims about the run the scenario describes: a shortened one
            # is a quick look, not that run
            unchecked = (f"[expect] not checked: the run stops at {args.stop_time:g} s, "
                         f"before the scenario's stop time {sc.stop_time:g} s")
            sc.expect = {}
        sc.stop_time = args.stop_time
    if args.pace is not None and not (0 < args.pace < float("inf")):
        raise CliError(f"--pace {args.pace!r}: must be a finite factor > 0 (1: real time)")
    timeout = args.step_timeout
    if timeout is None:
        timeout = sc.step_timeout if sc.step_timeout is not None else run.DEFAULT_STEP_TIMEOUT
    if not (timeout >= 0 and timeout != float("inf")):
        raise CliError(f"--step-timeout {timeout!r}: must be >= 0 s (0: no timeout)")
    return run.run_scenario(sc, Path(args.out), dist=Path(args.dist), progress=not args.quiet,
                            step_timeout=timeout, junit=Path(args.junit) if args.junit else None,
                            log_level=args.log_level or ("debug" if args.debug else None),
                            pace=args.pace, unchecked=unchecked,
                            save_state=Path(args.save_state) if args.save_state else None,
                            resume=Path(args.resume) if args.resume else None)


def _cmd_system(args) -> int:
    from ..build import systemfiles as system
    from ..scenario.swaps import parse_use
    from ..ssp.cell import PAPER_SCENARIO
    out = system.build_ssp(Path(args.dist), Path(args.scenario) if args.scenario else
                           PAPER_SCENARIO, name=Path(args.output).stem,
                           use=parse_use(args.use), out=Path(args.output), strict=args.strict)
    print(f"wrote {out}")
    return EXIT_OK


def _cmd_sweep(args) -> int:
    from ..sweep import command
    return command.run_study(Path(args.study), Path(args.out), dist=Path(args.dist),
                             workers=args.workers, scheduler=args.scheduler,
                             resume=args.resume, quiet=args.quiet,
                             security=command.security(args))


def _cmd_check_interface(args) -> int:
    from ..validate import interface
    if args.role:
        if args.b is not None:
            raise CliError("check-interface --role ROLE takes one FMU")
        ours = _our_fmu(args.role, args.dist)
        found = interface.check_role(args.role, Path(args.a), ours)
    else:
        if args.b is None:
            raise CliError("check-interface takes two FMUs, or one with --role ROLE")
        found = interface.compare_findings(Path(args.a), Path(args.b), starts=args.starts)
    for title, lines in (("error", found.errors), ("warning", found.warnings),
                         ("info", found.info)):
        for line in lines:
            print(f"{title}: {line}")
    n = len(found.all())
    if not n:
        print("0 differences found: the same interface" if not args.role else
              f"0 findings: {args.a} fits the role {args.role}")
        return EXIT_OK
    print(f"{n} difference(s) found: {len(found.errors)} error(s), {len(found.warnings)} "
          f"warning(s), {len(found.info)} for information")
    return EXIT_INVALID if found.errors else EXIT_OK


def _cmd_fmu_metadata(args) -> int:
    from ..validate.metadata import complete
    out = complete(Path(args.fmu), args.role, _our_fmu(args.role, args.dist),
                   Path(args.output) if args.output else None)
    print(f"wrote {out}")
    return EXIT_OK


def _our_fmu(role: str, dist: str) -> Path:
    """Our FMU of ``role`` in ``dist`` (the role's contract is made from it)."""
    from ..scenario.swaps import ROLES
    if role not in ROLES:
        raise CliError(f"--role {role!r}: unknown role; known: {', '.join(ROLES)}")
    ours = Path(dist) / "fmus" / f"{role}.fmu"
    if not ours.exists():
        raise CliError(f"{ours} not found (the role's contract is made from it): run "
                       "`deburr build` first")
    return ours


def _use_options(p) -> None:
    p.add_argument("--use", action="append", metavar="ROLE=FILE.fmu",
                   help="another FMU in a role (Plant, Process, Trajectory, Controller)")
    p.add_argument("--strict", action="store_true",
                   help="parameter values the swapped FMU lacks are errors, not warnings")


def main(argv=None) -> int:
    # the process ends after the command: its heap (numpy, scipy, matplotlib, the FMUs'
    # modules) frozen out of the collector, the interpreter's teardown does not walk it
    atexit.unregister(gc.freeze)
    atexit.register(gc.freeze)
    parser = argparse.ArgumentParser(prog="deburr", description=__doc__.split("\n")[0])
    parser.add_argument("--debug", action="store_true", help="show tracebacks")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("build", help="build the FMUs, the SSP and the system FMU into DIST")
    p.add_argument("--dist", default="dist")
    p.add_argument("--only", action="append", metavar="ROLE",
                   help="build only this FMU role (plant, process, trajectory, controller)")
    p.set_defaults(func=_cmd_build)
    p = sub.add_parser("validate", help="check FMUs / SSP files and report every problem")
    p.add_argument("files", nargs="*", help="FMU or SSP files (default: everything in DIST)")
    p.add_argument("--dist", default="dist")
    p.set_defaults(func=_cmd_validate)
    p = sub.add_parser("simulate", help="simulate a scenario TOML file",
                       description="Run a scenario and its ablations; write the CSV, JSON and "
                       "PNG results into OUT and check its [expect] criteria (exit code 6 "
                       "when one fails). Format: docs/scenarios.md; exit codes: "
                       "docs/exit-codes.md.")
    p.add_argument("scenario",
                   help="the scenario file, TOML (e.g. scenarios/paper_simulation.toml)")
    p.add_argument("--out", default="results", metavar="DIR",
                   help="folder of the results: <name>.csv, <name>__<variant>.csv, "
                        "<name>.json, <name>.png, <name>_ablations.png (default: results)")
    p.add_argument("--dist", default="dist", metavar="DIR",
                   help="folder of the built system files, where a scenario's `system` is "
                        "looked up when it is not beside the scenario (default: dist)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a scenario value: Component.parameter=value "
                        "(Controller.fast_enabled=0) or section.key=value (start.r_n=-0.002, "
                        "master.algorithm=\"jacobi\"); the value is read as TOML")
    p.add_argument("--log-level", choices=("error", "warning", "info", "debug"),
                   help="print the FMUs' own log messages of at least this level on stderr "
                        "after each variant (error: fmi2Discard and worse; info, debug: all; "
                        "default: none, debug with --debug)")
    p.add_argument("--pace", type=float, metavar="FACTOR",
                   help="run at FACTOR times real time (1: real time), sleeping between "
                        "macro steps; the JSON counts the steps that overran (pacing)")
    p.add_argument("--junit", metavar="FILE",
                   help="write the acceptance checks as a JUnit XML report (for CI)")
    p.add_argument("--quiet", action="store_true",
                   help="no progress (a bar on a terminal, a line every 10 %% otherwise)")
    p.add_argument("--format", choices=("csv", "npy"),
                   help="the results file: CSV (default) or a NumPy .npy structured array "
                        "of the same columns (overrides [output] format)")
    p.add_argument("--no-ablations", action="store_true", help="run the scenario only")
    p.add_argument("--stop-time", type=float, help="override [experiment] stop_time (s)")
    p.add_argument("--step-timeout", type=float, metavar="SECONDS",
                   help="wall-clock limit per macro step and per FMU initialization call "
                        "(default: [master] step_timeout, else 60; 0: none)")
    p.add_argument("--save-state", metavar="FILE",
                   help="at the stop time, save every FMU's state and the master's to FILE "
                        "(the scenario only, no ablations)")
    p.add_argument("--resume", metavar="FILE",
                   help="continue a run from a state saved with --save-state, appending to "
                        "OUT/<scenario>.csv (the scenario only, no ablations)")
    _use_options(p)
    p.set_defaults(func=_cmd_simulate)
    p = sub.add_parser("system", help="write the standard system (with --use swaps) as an SSP")
    p.add_argument("-o", "--output", required=True, metavar="FILE.ssp")
    p.add_argument("--scenario", help="the parameter values to bind (default: the paper's)")
    p.add_argument("--dist", default="dist")
    _use_options(p)
    p.set_defaults(func=_cmd_system)
    p = sub.add_parser("sweep", help="run a parameter study (STUDY.toml) on Dask")
    p.add_argument("study", metavar="STUDY.toml")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--dist", default="dist")
    p.add_argument("--workers", type=int, metavar="N",
                   help="worker processes of the embedded cluster (default: one per core)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="use a running Dask cluster")
    p.add_argument("--resume", action="store_true",
                   help="run only the cases not done in DIR, also if DIR holds another study")
    p.add_argument("--quiet", action="store_true", help="no progress line")
    p.add_argument("--tls-ca-file", metavar="FILE")
    p.add_argument("--tls-cert", metavar="FILE")
    p.add_argument("--tls-key", metavar="FILE")
    p.set_defaults(func=_cmd_sweep)
    p = sub.add_parser("check-interface", help="compare the interfaces of two FMUs of the same "
                       "role (inputs, outputs, parameters: causality, variability, units)")
    p.add_argument("a", metavar="A.fmu")
    p.add_argument("b", metavar="B.fmu", nargs="?")
    p.add_argument("--role", help="check A.fmu against the contract of this role "
                   "(docs/interfaces.md) instead of comparing two FMUs")
    p.add_argument("--dist", default="dist")
    p.add_argument("--starts", action="store_true",
                   help="also compare the start values of parameters and inputs")
    p.set_defaults(func=_cmd_check_interface)
    p = sub.add_parser("fmu-metadata", help="add a role's units, descriptions and "
                       "ModelStructure to a plain pythonfmu FMU")
    p.add_argument("fmu", metavar="FILE.fmu")
    p.add_argument("--role", required=True, help="Plant, Process, Trajectory or Controller")
    p.add_argument("-o", "--output", metavar="OUT.fmu", help="default: FILE.fmu, replaced")
    p.add_argument("--dist", default="dist")
    p.set_defaults(func=_cmd_fmu_metadata)
    args = parser.parse_args(argv)
    from ..master.aborts import Interrupted
    try:
        return args.func(args)
    except (KeyboardInterrupt, Interrupted) as exc:
        if args.debug:
            raise
        print(f"deburr: {exc or 'interrupted (Ctrl-C)'}", file=sys.stderr)
        return EXIT_INTERRUPT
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
        return EXIT_INTERNAL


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
