"""A study's results folder: ``study.json`` (the study and its cases), ``cases/<id>.json``
(each case's settings, status and figures; ``<id>.csv`` beside it when kept) and
``study.csv``, one row per case, rewritten atomically as cases finish.

A case is done when its JSON is that case's result (:func:`read_done` checks it) with the
status ``ok`` or ``failed``; done cases are not run again. One ``deburr sweep`` at a time
writes a folder (:func:`locked`); every file is written whole or not at all (a new file
renamed over the old), and a new file left by a process that died writing it is removed by
the next run (:func:`remove_partial`).
"""
from __future__ import annotations

import contextlib
import csv
import fcntl
import io
import json
import math
import os
import re
import sys
from pathlib import Path

from ..jsonsafe import jsonsafe
from ..master.recorder import OutputError
from .cases import Case, settings
from .runner import Reply
from .study import Study

#: statuses of a case that has its result (a failure is a result too); a case ``crashed``
#: (its process died, however often it was retried), ``lost`` (the engine could not run it)
#: or ``interrupted`` is run again, and so is one ``failed`` in category ``output`` (its
#: CSV could not be written on the worker: that machine's disk, not the case)
DONE = ("ok", "failed")
#: every status a case's JSON may hold
STATUSES = DONE + ("crashed", "lost", "interrupted")
#: the lock file of a results folder
LOCK = ".sweep.lock"
#: a file being written (:func:`write_file`): ``.<name>.<pid>.tmp``
_PARTIAL = re.compile(r"^\..+\.\d+\.tmp$")


def figures(summary: dict) -> dict:
    """The scalar figures of a case: those of orchestration/analysis/figures.py's summary, and
    ``feed_error_rel_max`` (the largest |relative feed error| of the burr sections),
    ``max_abs_tau_1`` / ``max_abs_tau_2`` (the largest joint torques after t_from)."""
    out = {k: v for k, v in summary.items() if isinstance(v, (int, float, bool)) or v is None}
    secs = [abs(s["feed_error_rel"]) for s in summary.get("sections", [])
            if s.get("feed_error_rel") is not None and math.isfinite(s["feed_error_rel"])]
    if summary:
        out["feed_error_rel_max"] = max(secs) if secs else float("nan")
        tau = summary.get("max_abs_tau") or [float("nan")] * 2
        out["max_abs_tau_1"], out["max_abs_tau_2"] = tau[0], tau[1]
    return out


def write_file(path: Path, data: bytes) -> None:
    """``path`` written whole or left as it was (the new file written, then renamed)."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        tmp.write_bytes(data)
        tmp.replace(path)
    except OSError as exc:
        try:
            tmp.unlink(missing_ok=True)
        except OSError:
            pass
        raise OutputError(f"cannot write {path}: {exc.strerror or exc}") from None


@contextlib.contextmanager
def locked(out: Path):
    """Hold the results folder ``out`` (``fcntl.flock`` of ``out/.sweep.lock``, released
    when the process ends, however it ends): a second ``deburr sweep`` on it is refused
    (OutputError, exit code 5) instead of running every case again beside the first."""
    path = out / LOCK
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as exc:
        raise OutputError(f"cannot write {path}: {exc.strerror or exc}") from None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            pid = os.pread(fd, 32, 0).decode(errors="replace").strip()
            by = f" (process {pid})" if pid.isdigit() else ""
            raise OutputError(f"{out} is in use by another deburr sweep{by}: wait for it to "
                              "end, or give another --out") from None
        except OSError as exc:      # a file system without locks (some network ones)
            print(f"deburr: note: {path} cannot be locked ({exc.strerror or exc}): nothing "
                  "stops another deburr sweep from writing this folder too", file=sys.stderr)
        try:                   # who holds it, for the message of a second one
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        except OSError:         # a full disk: the lock holds all the same
            pass
        yield
    finally:
        os.close(fd)


def remove_partial(out: Path) -> list[Path]:
    """Remove the files a process left half-written in ``out`` (it died writing them, or the
    disk was full); call it holding the folder (:func:`locked`). Returns those removed."""
    gone = []
    for folder in (out, out / "cases", out / "plots"):
        try:
            names = os.listdir(folder)
        except OSError:
            continue
        for name in names:
            if _PARTIAL.match(name):
                try:
                    (folder / name).unlink()
                    gone.append(folder / name)
                except OSError:
                    pass
    return gone


def write_json(path: Path, data) -> None:
    write_file(path, (json.dumps(jsonsafe(data), indent=1) + "\n").encode())


def case_record(case: Case, reply: Reply, run_id: str) -> dict:
    return {
        "case": case.id, "index": case.index, "values": case.values,
        "status": reply.status, "category": reply.category, "message": reply.message,
        "figures": figures(reply.summary), "summary": reply.summary, "failure": reply.failure,
        "rows": reply.rows, "last_time": reply.last_time, "wall_time_s": reply.wall_time_s,
        "worker": reply.worker, "pid": reply.pid, "run": run_id, "runs": reply.runs,
        "csv": f"{case.id}.csv" if reply.csv is not None else None,
        "settings": settings(case.scenario),
    }


def write_case(out: Path, case: Case, reply: Reply, run_id: str) -> dict:
    """``cases/<id>.json`` (and ``.csv`` when kept); returns the record."""
    folder = out / "cases"
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot make {folder}: {exc.strerror or exc}") from None
    if reply.csv is not None:
        write_file(folder / f"{case.id}.csv", reply.csv)
    rec = case_record(case, reply, run_id)
    write_json(folder / f"{case.id}.json", rec)
    return rec


def _canonical(o) -> str:
    return json.dumps(jsonsafe(o), sort_keys=True)


def check_record(rec, case: Case, st: Study, folder: Path) -> str | None:
    """Why ``rec`` (a case file's JSON) is not the result of ``case``, or None if it is."""
    if not isinstance(rec, dict):
        return f"it holds a JSON {type(rec).__name__}, not a case's record"
    if rec.get("case") != case.id:
        return ("it holds no case id" if rec.get("case") is None
                else f"it is the record of case {rec.get('case')!r}")
    status = rec.get("status")
    if status not in STATUSES:
        return f"its status {status!r} is not one of {', '.join(STATUSES)}"
    if not isinstance(rec.get("settings"), dict) or \
            _canonical(rec["settings"]) != _canonical(settings(case.scenario)):
        return "its settings are not those of the case"
    figs = rec.get("figures")
    if not isinstance(figs, dict) or not isinstance(rec.get("message", ""), (str, type(None))):
        return "its figures are not a table of numbers"
    for f in (st.figures if status == "ok" else ()):
        v = figs.get(f, "missing")
        if not (v is None or isinstance(v, (int, float))):
            return f"its figure {f} is {v!r}, not a number"
    if status in DONE and rec.get("csv") is not None and not (folder / f"{case.id}.csv").is_file():
        return f"its CSV {case.id}.csv is missing"
    return None


def read_done(out: Path, cases: list[Case], st: Study) -> tuple[dict[str, dict], list[str]]:
    """The records of the cases already done in ``out`` (case id -> record), and a note for
    each case file that is not its case's result (not JSON, cut short, another case's, not
    a record, settings not the case's): those cases are run again."""
    done, notes = {}, []
    folder = out / "cases"
    for c in cases:
        p = folder / f"{c.id}.json"
        try:
            rec = json.loads(p.read_bytes())
        except FileNotFoundError:
            continue
        except OSError as exc:
            notes.append(f"{p} cannot be read ({exc.strerror or exc}): the case is run again")
            continue
        except ValueError:
            notes.append(f"{p} is not JSON (cut short?): the case is run again")
            continue
        why = check_record(rec, c, st, folder)
        if why is not None:
            notes.append(f"{p} is not the result of case {c.id}: {why}; the case is run again")
        elif rec["status"] in DONE and rec.get("category") != "output":
            done[c.id] = rec
    return done, notes


def _cell(v) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def write_table(out: Path, st: Study, cases: list[Case], records: dict[str, dict]) -> None:
    """``study.csv``: a row per case of the study that has a record, in study order."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["case"] + st.keys + list(st.figures)
               + ["status", "category", "message", "wall_time_s", "worker"])
    for c in cases:
        r = records.get(c.id)
        if r is None:
            continue
        figs = r.get("figures") or {}
        w.writerow([c.id] + [_cell(c.values[k]) for k in st.keys]
                   + [_cell(figs.get(f)) for f in st.figures]
                   + [r["status"], _cell(r.get("category")), r.get("message") or "",
                      _cell(r.get("wall_time_s")), _cell(r.get("worker"))])
    write_file(out / "study.csv", buf.getvalue().encode())


def read_table(path: Path) -> list[dict]:
    """The rows of a ``study.csv`` (strings)."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))
