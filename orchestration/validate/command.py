"""``deburr validate``, ``deburr check-interface`` and ``deburr fmu-metadata``: their parsers
and handlers. The handlers import what they run only when called."""
from __future__ import annotations

from pathlib import Path

from ..errors import CliError, Exit, output_file


_DIST_HELP = ("our built FMUs, the role's contract (default: the dist/ in the FMU's folder or "
              "a parent, else in the working folder)")


def add_parsers(sub) -> None:
    p = sub.add_parser("validate", help="check FMUs / SSP files and report every problem")
    p.add_argument("files", nargs="*", help="FMU or SSP files (default: everything in DIST)")
    p.add_argument("--dist", metavar="DIST", help="the built files (default: the dist/ in the "
                   "working folder, else in the package's checkout)")
    p.set_defaults(func=validate)
    p = sub.add_parser("check-interface", help="check an FMU against a role, or two FMUs' "
                       "interfaces", description="Compare the interfaces of two FMUs of the "
                       "same role (inputs, outputs, parameters: causality, variability, "
                       "units), or check one FMU against a role's contract (--role).")
    p.add_argument("a", metavar="A.fmu")
    p.add_argument("b", metavar="B.fmu", nargs="?")
    p.add_argument("--role", help="check A.fmu against the contract of this role "
                   "(docs/interfaces.md) instead of comparing two FMUs")
    p.add_argument("--dist", metavar="DIR", help=_DIST_HELP)
    p.add_argument("--starts", action="store_true",
                   help="also compare the start values of parameters and inputs")
    p.set_defaults(func=check_interface)
    p = sub.add_parser("fmu-metadata", help="add a role's units and ModelStructure to an FMU",
                       description="Add a role's units, descriptions and ModelStructure to a "
                       "plain pythonfmu FMU.")
    p.add_argument("fmu", metavar="FILE.fmu")
    p.add_argument("--role", required=True, help="Plant, Process, Trajectory or Controller")
    p.add_argument("-o", "--output", metavar="OUT.fmu", help="default: FILE.fmu, replaced")
    p.add_argument("--dist", metavar="DIR", help=_DIST_HELP)
    p.add_argument("--force", action="store_true",
                   help="complete an FMU that does not fit the role (check-interface finds "
                        "errors) all the same")
    p.set_defaults(func=fmu_metadata)


def validate(args) -> int:
    from ..distdir import find_dist
    from ..validate import checks
    dist, looked = find_dist(args.dist)
    if looked and not args.files:
        raise CliError(f"nothing to validate: {looked}")
    files = [Path(f) for f in args.files] or built_files(dist)
    problems = checks.validate_paths(files or None, dist=dist)
    for f in files:
        print(f"checked {f}")
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} problem(s) found in {len(files)} file(s)")
        return Exit.INVALID
    print(f"0 problems found in {len(files)} file(s)")
    return Exit.OK


def built_files(dist: Path) -> list[Path]:
    """What ``deburr validate`` checks by default: every FMU and SSP the build wrote (the
    FMI 3.0 ones in ``fmi3/``)."""
    return (sorted((dist / "fmus").glob("*.fmu")) + sorted(dist.glob("*.fmu"))
            + sorted(dist.glob("*.ssp")) + sorted((dist / "fmi3").glob("*.fmu"))
            + sorted((dist / "fmi3").glob("*.ssp")))


def check_interface(args) -> int:
    from ..validate import interface
    if args.role:
        if args.b is not None:
            raise CliError("check-interface --role ROLE takes one FMU")
        ours = _our_fmu(args.role, args.dist, args.a)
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
        return Exit.OK
    print(f"{n} difference(s) found: {len(found.errors)} error(s), {len(found.warnings)} "
          f"warning(s), {len(found.info)} for information")
    return Exit.INVALID if found.errors else Exit.OK


def fmu_metadata(args) -> int:
    from ..validate.metadata import complete
    from ..validate import interface
    output = output_file(args.output, "-o") if args.output else None
    ours = _our_fmu(args.role, args.dist, args.fmu)
    errors = interface.check_role(args.role, Path(args.fmu), ours).errors
    if errors and not args.force:
        raise CliError(f"{args.fmu} does not fit the role {args.role} ({len(errors)} "
                       f"error(s), the first: {errors[0]}): `deburr check-interface --role "
                       f"{args.role} {args.fmu}` lists them; --force completes it all the same")
    out = complete(Path(args.fmu), args.role, ours, output)
    print(f"wrote {out}")
    return Exit.OK


def _our_fmu(role: str, dist: str | None, fmu: str) -> Path:
    """Our FMU of ``role`` in ``dist`` (``--dist``; None: found from ``fmu``'s folder,
    :func:`..distdir.find_dist`): the role's contract is made from it."""
    from ..distdir import find_dist
    from ..scenario.swaps import ROLES
    if role not in ROLES:
        raise CliError(f"--role {role!r}: unknown role; known: {', '.join(ROLES)}")
    found, looked = find_dist(dist, fmu)
    ours = found / "fmus" / f"{role}.fmu"
    if not ours.exists():
        raise CliError(f"{ours} not found (the role's contract is made from it): run "
                       "`deburr build` first" + (f" ({looked})" if looked else ""))
    return ours
