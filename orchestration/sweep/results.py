"""A study's results folder: ``study.json`` (the study and its cases), ``cases/<id>.json``
(each case's settings, status and figures; ``<id>.csv`` beside it when kept) and
``study.csv``, one row per case, rewritten atomically as cases finish.

A case is done when its JSON holds a status other than ``lost`` (a case the engine could not
run); done cases are not run again.
"""
from __future__ import annotations

import csv
import io
import json
import math
import os
from pathlib import Path

from ..jsonsafe import jsonsafe
from ..master.recorder import OutputError
from .cases import Case, settings
from .runner import Reply
from .study import Study

#: statuses of a case that has its result (a failure is a result too)
DONE = ("ok", "failed", "interrupted", "crashed")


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


def _write_atomic(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        tmp.write_bytes(data)
        tmp.replace(path)
    except OSError as exc:
        raise OutputError(f"cannot write {path}: {exc.strerror or exc}") from None


def write_json(path: Path, data) -> None:
    _write_atomic(path, (json.dumps(jsonsafe(data), indent=1) + "\n").encode())


def case_record(case: Case, reply: Reply, run_id: str) -> dict:
    return {
        "case": case.id, "index": case.index, "values": case.values,
        "status": reply.status, "category": reply.category, "message": reply.message,
        "figures": figures(reply.summary), "summary": reply.summary, "failure": reply.failure,
        "rows": reply.rows, "last_time": reply.last_time, "wall_time_s": reply.wall_time_s,
        "worker": reply.worker, "pid": reply.pid, "run": run_id,
        "csv": f"{case.id}.csv" if reply.csv is not None else None,
        "settings": settings(case.scenario),
    }


def write_case(out: Path, case: Case, reply: Reply, run_id: str) -> dict:
    """``cases/<id>.json`` (and ``.csv`` when kept); returns the record."""
    folder = out / "cases"
    folder.mkdir(parents=True, exist_ok=True)
    if reply.csv is not None:
        _write_atomic(folder / f"{case.id}.csv", reply.csv)
    rec = case_record(case, reply, run_id)
    write_json(folder / f"{case.id}.json", rec)
    return rec


def read_done(out: Path, cases: list[Case]) -> dict[str, dict]:
    """The records of the cases already done in ``out`` (case id -> record)."""
    done = {}
    for c in cases:
        p = out / "cases" / f"{c.id}.json"
        try:
            rec = json.loads(p.read_text())
        except (OSError, ValueError):
            continue
        if rec.get("status") in DONE:
            done[c.id] = rec
    return done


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
    _write_atomic(out / "study.csv", buf.getvalue().encode())


def read_table(path: Path) -> list[dict]:
    """The rows of a ``study.csv`` (strings)."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))
