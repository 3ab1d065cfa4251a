"""``deburr sweep STUDY.toml --out DIR``: its parser and handler (the study's run:
:mod:`.run`, imported only when called)."""
from __future__ import annotations

from pathlib import Path

from ..scenario.options import add_use_options


def add_parsers(sub) -> None:
    p = sub.add_parser("sweep", help="run a parameter study (STUDY.toml) on Dask")
    p.add_argument("study", metavar="STUDY.toml")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--dist", metavar="DIR", help="the built system files (default: the dist/ "
                   "in the study's folder or a parent, else in the working folder)")
    p.add_argument("--workers", type=int, metavar="N",
                   help="worker processes of the embedded cluster (default: one per core)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="use a running Dask cluster")
    p.add_argument("--resume", action="store_true",
                   help="run only the cases not done in DIR, also if DIR holds another study")
    p.add_argument("--quiet", action="store_true", help="no progress line")
    p.add_argument("--tls-ca-file", metavar="FILE")
    p.add_argument("--tls-cert", metavar="FILE")
    p.add_argument("--tls-key", metavar="FILE")
    add_use_options(p)
    p.set_defaults(func=sweep)


def sweep(args) -> int:
    from ..scenario.swaps import parse_use
    from ..distdir import find_dist
    from . import run as command
    dist, looked = find_dist(args.dist, args.study)
    return command.run_study(Path(args.study), Path(args.out), dist=dist, dist_looked=looked,
                             workers=args.workers, scheduler=args.scheduler,
                             resume=args.resume, quiet=args.quiet,
                             security=command.security(args), use=parse_use(args.use),
                             strict=args.strict)
