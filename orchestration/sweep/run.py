"""``deburr sweep STUDY.toml --out DIR``: check every case, run those not done yet on Dask,
write the results as they come (:mod:`.results`) and the plots at the end (:mod:`.plots`).

Exit status: 0 when every case has its row (a failed case is a row with its status and
message), 4 when the engine lost cases (a case that killed every worker it reached), 5 when
a result cannot be written (a full disk: the file is named, the cases written are kept) or
the folder is in use by another ``deburr sweep``, 130 when interrupted or when the
scheduler is lost (the finished cases are kept; ``--resume`` or the same command again runs
the others).
"""
from __future__ import annotations

import hashlib
import json
import os
import signal
import sys
import time
from pathlib import Path

from ..analysis.figures import summary_window
from ..master.aborts import Interrupted
from ..scenario.scenario import system_path
from ..ssp.archive import SystemFileError
from . import cases as C
from . import results as R
from . import study as S


def _check_same_study(out: Path, st: S.Study, text_hash: str, resume: bool) -> None:
    """Refuse a folder holding another study's results, unless ``--resume`` (which keeps
    the cases of the folder that this study has too)."""
    try:
        prev = json.loads((out / "study.json").read_text())
    except (OSError, ValueError):
        return
    if not isinstance(prev, dict):
        return
    if prev.get("study_sha256") != text_hash and not resume:
        raise S.StudyError(f"{out} holds the results of another study ({prev.get('file')}); "
                           "give --resume to reuse its matching cases, or another --out")


def prepare(study_path: Path, dist: Path, use: dict[str, Path] | None = None,
            strict: bool = False, dist_looked: str = ""):
    """The study, its cases and the system file's bytes and hash, all checked: the system
    file found, and each case's values checked against the FMUs it runs, as ``deburr
    simulate`` does (``use``, ``strict``: its ``--use``, ``--strict``)."""
    st = S.load(study_path)
    base = C.load_base(st, use)
    ssp, _ = system_path(base, dist)
    if not ssp.is_file():
        C.expand(st, "", use, strict)      # the study's own errors first
        # deburr simulate's refusal of a missing system file (the master, fmpy: only now)
        from ..simulate.run import resolve_system
        resolve_system(base, dist, dist_looked)
        raise SystemFileError(f"system file {ssp} is not a file")
    data = ssp.read_bytes()
    ssp_hash = hashlib.sha256(data).hexdigest()
    cases = C.expand(st, ssp_hash, use, strict)
    C.check_fmus(st, cases, ssp)
    return st, cases, data, ssp_hash


def run_study(study_path: Path, out: Path, dist: Path, workers: int | None = None,
              scheduler: str | None = None, resume: bool = False, quiet: bool = False,
              security=None, plot: bool = True, use: dict[str, Path] | None = None,
              strict: bool = False, dist_looked: str = "") -> int:
    st, cases, ssp_bytes, ssp_hash = prepare(Path(study_path), Path(dist), use, strict,
                                             dist_looked)
    if workers is not None and workers < 1:
        raise S.StudyError(f"--workers {workers}: must be >= 1")
    text_hash = hashlib.sha256(Path(study_path).read_bytes()).hexdigest()
    # orchestration.simulate.run (the master, fmpy): once the study and its cases are checked
    from ..simulate.run import check_output_dir
    check_output_dir(out)
    with R.locked(out):
        R.remove_partial(out)
        return _run_locked(st, cases, ssp_bytes, ssp_hash, study_path, text_hash, out,
                           workers, scheduler, resume, quiet, security, plot)


def _kept(out: Path, cases, records) -> str:
    n = sum(1 for c in cases if c.id in records)
    return f"{n} of {len(cases)} cases done and kept in {out}"


def _run_locked(st, cases, ssp_bytes, ssp_hash, study_path, text_hash, out, workers,
                scheduler, resume, quiet, security, plot) -> int:
    """The study, its folder held by this process."""
    _check_same_study(out, st, text_hash, resume)
    records, notes = R.read_done(out, cases, st)
    for note in notes:
        print(f"deburr: note: {note}", file=sys.stderr)
    todo = [c for c in cases if c.id not in records]
    by_index = {c.index: c for c in todo}
    run_id = f"{time.strftime('%Y%m%dT%H%M%S')}-{os.getpid()}"

    def table(quietly: bool = False) -> None:
        """study.csv; ``quietly``: on the way out of a failure, which says what matters"""
        try:
            R.write_table(out, st, cases, records)
        except R.OutputError:
            if not quietly:
                raise

    def full(exc: R.OutputError) -> R.OutputError:
        table(quietly=True)
        return R.OutputError(f"{exc}; {_kept(out, cases, records)}: make room, then run "
                             "the same command again (with --resume) for the rest")

    try:
        R.write_json(out / "study.json", {
            "study": st.name, "description": st.description, "file": str(study_path),
            "study_sha256": text_hash, "system_sha256": ssp_hash, "keys": st.keys,
            "figures": list(st.figures), "cases": [c.id for c in cases]})
    except R.OutputError as exc:
        raise full(exc) from None
    print(f"{st.name}: {len(cases)} cases, {len(cases) - len(todo)} done before, "
          f"{len(todo)} to run", file=sys.stderr)
    note = summary_window(cases[0].scenario.summary, cases[0].scenario.stop_time)[1]
    if note:
        print(note, file=sys.stderr)
    old_term = signal.signal(signal.SIGTERM, signal.default_int_handler)
    lost = 0
    try:
        if todo:
            # Dask and its cluster: once the study and every case are fit to run
            from . import engine
            try:
                with engine.client(workers, scheduler, security) as c:
                    lost = _run_cases(c, engine, st, cases, todo, by_index, records, out,
                                      ssp_bytes, ssp_hash, run_id, quiet, table)
            except engine.SchedulerLost as exc:
                table(quietly=True)
                where = f" at {scheduler}" if scheduler else ""
                why = f" ({exc})" if str(exc) else ""
                raise Interrupted(f"lost the Dask scheduler{where}{why}: "
                                  f"{_kept(out, cases, records)}; run again with --resume "
                                  "for the others") from None
        table()
    except KeyboardInterrupt:
        table(quietly=True)
        raise Interrupted(f"interrupted: {_kept(out, cases, records)}; run again with "
                          "--resume for the others") from None
    except R.OutputError as exc:
        raise full(exc) from None
    finally:
        signal.signal(signal.SIGTERM, old_term)
    missing = [c for c in cases if c.id not in records]
    if missing:       # every case has its row, or the study is not done
        raise Interrupted(f"{len(missing)} case(s) have no result ({missing[0].id} first): "
                          f"{_kept(out, cases, records)}; run again with --resume for the "
                          "others")
    written = []
    if plot:
        from . import plots  # matplotlib: at the end only
        try:
            written = plots.plot(out, st, cases, records)
        except R.OutputError as exc:
            raise R.OutputError(f"{exc}; every case is done and kept in {out}: make room, "
                                "then run the same command again for the plots") from None
    counts = {}
    for c in cases:
        s = records[c.id]["status"]
        counts[s] = counts.get(s, 0) + 1
    print(f"{st.name}: " + ", ".join(f"{n} {s}" for s, n in sorted(counts.items()))
          + f"; wrote {out / 'study.csv'}" + (f" and {len(written)} plot(s) in {out / 'plots'}"
                                             if written else ""))
    return 4 if lost else 0


def _run_cases(c, engine, st, cases, todo, by_index, records, out, ssp_bytes, ssp_hash,
               run_id, quiet, table) -> int:
    """Run ``todo`` on the client ``c``, recording each case as it finishes; the number of
    cases lost."""
    try:
        threads = sum(c.nthreads().values())
    except (OSError, TimeoutError) as exc:    # distributed's CommClosedError is an OSError
        raise engine.SchedulerLost(f"{type(exc).__name__}: {exc}") from None
    link = c.dashboard_link if engine.has_dashboard() else "off (needs bokeh)"
    print(f"{st.name}: {threads} worker(s) at {c.scheduler.address}; dashboard "
          f"{link}", file=sys.stderr)
    prog = engine.Progress(st.name, len(todo), len(cases) - len(todo), threads, quiet)
    last, lost = 0.0, 0
    try:
        for d in engine.run_cases(c, [(k.index, k.scenario) for k in todo], ssp_bytes,
                                  ssp_hash, st.keep_csv, st.case_timeout):
            case = by_index[d.index]
            records[case.id] = R.write_case(out, case, d.reply, run_id)
            lost += d.reply.status == "lost"
            prog.update(d.reply.status == "ok")
            if time.monotonic() - last > 1.0:
                table()
                last = time.monotonic()
    finally:
        prog.show(force=True)
        prog.close()
    return lost


def security(args):
    """The TLS settings of ``--tls-ca-file``, ``--tls-cert``, ``--tls-key`` (None: none)."""
    given = {k: getattr(args, k) for k in ("tls_ca_file", "tls_cert", "tls_key")}
    if not any(given.values()):
        return None
    missing = [f"--{k.replace('_', '-')}" for k, v in given.items() if not v]
    if missing:
        raise S.StudyError(f"TLS needs --tls-ca-file, --tls-cert and --tls-key; missing "
                           f"{', '.join(missing)}")
    for k, v in given.items():
        if not Path(v).is_file():
            raise S.StudyError(f"--{k.replace('_', '-')} {v}: no such file")
    # distributed's security settings: only when TLS is asked for
    from distributed.security import Security
    return Security(tls_ca_file=given["tls_ca_file"], tls_client_cert=given["tls_cert"],
                    tls_client_key=given["tls_key"], tls_scheduler_cert=given["tls_cert"],
                    tls_scheduler_key=given["tls_key"], tls_worker_cert=given["tls_cert"],
                    tls_worker_key=given["tls_key"], require_encryption=True)
