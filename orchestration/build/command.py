"""``deburr build`` (the FMUs and the standard system files into DIST) and ``deburr system``
(the standard system, with ``--use`` swaps, as one SSP): their parsers and handlers. The
handlers import what they run only when called."""
from __future__ import annotations

from pathlib import Path

from ..errors import CliError, Exit, output_file
from ..scenario.options import add_use_options
from .platforms import NAMES, parse_platforms


def add_parsers(sub) -> None:
    p = sub.add_parser("build", help="build the FMUs, the SSP and the system FMU into DIST")
    p.add_argument("--dist", default="dist")
    p.add_argument("--only", action="append", metavar="ROLE",
                   help="build only this FMU role (plant, process, trajectory, controller)")
    p.add_argument("--platforms", metavar="LIST", default="all",
                   help="the platforms of the native FMUs' binaries, separated by commas: "
                        f"{', '.join(NAMES)} (default: all)")
    p.set_defaults(func=build)
    p = sub.add_parser("system", help="write the system (--use: swaps) as an SSP or one FMU")
    p.add_argument("-o", "--output", required=True, metavar="FILE.ssp|FILE.fmu")
    p.add_argument("--scenario", help="the parameter values to bind (default: the paper's)")
    p.add_argument("--dist", metavar="DIR", help="our built FMUs (default: the dist/ in the "
                   "folder of --scenario or -o or a parent, else in the working folder)")
    add_use_options(p)
    p.set_defaults(func=system)


def build(args) -> int:
    from . import fmus
    for role in args.only or []:
        if role not in fmus.ROLES:
            raise CliError(f"unknown FMU role {role!r}; known: {', '.join(fmus.ROLES)}")
    try:
        platforms = parse_platforms(args.platforms)
    except ValueError as e:
        raise CliError(f"--platforms {args.platforms}: {e}") from None
    dist = Path(args.dist)
    for f in fmus.build_all(dist, roles=args.only or None, platforms=platforms):
        print(f"built {f}")
    if not args.only:
        from . import systemfiles
        for f in systemfiles.build_system(dist):
            print(f"built {f}")
    return Exit.OK


def system(args) -> int:
    from ..scenario.swaps import parse_use
    from ..ssp.cell import PAPER_SCENARIO
    from . import systemfiles
    from ..distdir import find_dist
    output = output_file(args.output, "-o")
    dist, looked = find_dist(args.dist, args.scenario, output)
    if looked:
        raise CliError(f"our built FMUs not found: {looked}")
    scenario = Path(args.scenario) if args.scenario else PAPER_SCENARIO
    if output.suffix.lower() == ".fmu":
        # the system FMU carries the scenario's system as its DeburringSystem.ssp
        import tempfile
        from .fmus import build_system_fmu
        with tempfile.TemporaryDirectory(prefix="deburr_system_") as tmp:
            ssp = systemfiles.build_ssp(dist, scenario, name="DeburringSystem",
                                        use=parse_use(args.use),
                                        out=Path(tmp) / "DeburringSystem.ssp", strict=args.strict)
            out = build_system_fmu(dist, ssp=ssp, out=output)
    else:
        out = systemfiles.build_ssp(dist, scenario, name=output.stem, use=parse_use(args.use),
                                    out=output, strict=args.strict)
    print(f"wrote {out}")
    return Exit.OK
