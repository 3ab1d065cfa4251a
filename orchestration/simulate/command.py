"""``deburr simulate SCENARIO``: its parser and handler. The scenario is read and checked
first; the master and its FMI layer are imported once it is fit to run."""
from __future__ import annotations

from pathlib import Path

from ..errors import CliError
from ..scenario.options import add_use_options


def add_parsers(sub) -> None:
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
    p.add_argument("--dist", metavar="DIR",
                   help="folder of the built system files, where a scenario's `system` is "
                        "looked up when it is not beside the scenario (default: the dist/ "
                        "in the scenario's folder or a parent, else in the working folder)")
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
    add_use_options(p)
    p.set_defaults(func=simulate)


def simulate(args) -> int:
    from ..scenario import scenario as scen
    from ..scenario.swaps import parse_use
    sc = scen.load(Path(args.scenario), overrides=args.set or [], use=parse_use(args.use))
    sc.strict = args.strict
    unchecked = ""
    from ..distdir import find_dist
    dist, looked = find_dist(args.dist, args.scenario)
    from ..simulate import run  # the master and its FMI layer: once the scenario is fit to run
    if args.no_ablations:
        sc.ablations = {}
    if args.format is not None:
        sc.output_format = args.format
    if args.stop_time is not None:
        if not (args.stop_time > 0 and args.stop_time != float("inf")):
            raise CliError(f"--stop-time {args.stop_time!r}: must be a finite time > 0")
        if args.stop_time != sc.stop_time and sc.expect:
            # the criteria are claims about the run the scenario describes: a shortened one
            # is a quick look, a longer one another run (more burr sections, the end of the
            # cut), not that run
            when = "before" if args.stop_time < sc.stop_time else "after"
            unchecked = (f"[expect] not checked: the run stops at {args.stop_time:g} s, "
                         f"{when} the scenario's stop time {sc.stop_time:g} s")
            sc.expect = {}
        sc.stop_time = args.stop_time
    if args.pace is not None and not (0 < args.pace < float("inf")):
        raise CliError(f"--pace {args.pace!r}: must be a finite factor > 0 (1: real time)")
    timeout = args.step_timeout
    if timeout is None:
        timeout = sc.step_timeout if sc.step_timeout is not None else run.DEFAULT_STEP_TIMEOUT
    if not (timeout >= 0 and timeout != float("inf")):
        raise CliError(f"--step-timeout {timeout!r}: must be >= 0 s (0: no timeout)")
    return run.run_scenario(sc, Path(args.out), dist=dist, dist_looked=looked,
                            progress=not args.quiet,
                            step_timeout=timeout, junit=Path(args.junit) if args.junit else None,
                            log_level=args.log_level or ("debug" if args.debug else None),
                            pace=args.pace, unchecked=unchecked,
                            save_state=Path(args.save_state) if args.save_state else None,
                            resume=Path(args.resume) if args.resume else None)
