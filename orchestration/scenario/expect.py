"""Acceptance criteria of a scenario (``[expect]``, ``[ablations.<variant>.expect]``):
bounds on the figures of the summary that ``deburr simulate`` checks after the run, a line
per criterion, exit code 6 when one fails (docs/scenarios.md, docs/exit-codes.md).

::

    [expect]
    rms_lambda_error_rel = {max = 0.02}
    tool_left_edge = false
    [ablations.fast_off.expect]
    rms_tip_vibration = {min = 2.0, relative_to = "full"}   # >= 2 x the scenario's own

A bound is ``{max = x}``, ``{min = x}`` or both; with ``relative_to = "<variant>"`` the
bounds are factors of that variant's value of the same figure; a bare value (a boolean or
an integer) must be met exactly. This module is plain Python: parsing a scenario loads
nothing but :mod:`.suggest`.
"""
from __future__ import annotations

import math
from typing import NamedTuple

from ..errors import ExpectError
from ..suggest import did_you_mean

#: the figures a criterion can bound: name -> (unit, meaning); the scalars of
#: orchestration/analysis/figures.py's summary (a test holds the two equal)
FIGURES = {
    "rms_lambda_error": ("N", "RMS(lambda - lambda_d)"),
    "rms_lambda_error_rel": ("1", "RMS(lambda - lambda_d) / lambda_d"),
    "tool_left_edge": ("bool", "the tool lost contact with the edge"),
    "rms_f_t_error": ("N", "RMS(f_t - f_td), after each burr change skip_after_change left out"),
    "rms_f_t_error_rel": ("1", "RMS(f_t - f_td) / f_td"),
    "rms_r_t_error": ("m", "RMS(r_t - r_td)"),
    "rms_tip_deflection": ("m", "RMS |tip deflection|"),
    "rms_tip_vibration": ("m", "RMS tip vibration about the quasi-static deflection"),
    "rms_tip_vibration_whole_run": ("m", "the same over the whole run"),
    "n_sections": ("1", "burr sections with a mean feed"),
    "max_feed_error_rel": ("1", "max over the sections of |mean feed / ((f_td - b3)/b1) - 1|"),
    "end_reached": ("bool", "the tool came to rest at the end of the cut (within 0.01 mm) "
                            "and stayed there"),
    "max_segment_rms_f_t_error_rel": ("1", "a contour's worst drawn element: RMS(f_t - f_td) "
                                           "/ f_td"),
    "max_segment_rms_lambda_error_rel": ("1", "a contour's worst drawn element: "
                                              "RMS(lambda - lambda_d) / lambda_d"),
    "segments_cut": ("1", "the drawn elements of a contour the cut went over"),
}
BOUNDS = ("min", "max", "relative_to")


class ExpectationFailed(ExpectError):
    """A criterion of ``[expect]`` is not met: exit code 6."""

    def __init__(self, outcomes):
        bad = [o for o in outcomes if not o.ok]
        super().__init__(f"{len(bad)} of {len(outcomes)} acceptance criteria failed: "
                         + "; ".join(o.text() for o in bad))
        self.outcomes = outcomes


class Criterion(NamedTuple):
    """One criterion: the figure ``key`` of the variant it is declared for lies within
    ``[min, max]`` (either may be None), or equals ``equal``; ``relative_to``: the bounds
    are factors of that variant's value."""
    key: str
    min: float | None = None
    max: float | None = None
    equal: object = None
    relative_to: str | None = None


class Outcome(NamedTuple):
    """A criterion checked on a variant: ``measured`` (None: not measured), the bounds as
    used (``lo``, ``hi`` after ``relative_to``), ``ok``, and ``reason`` when not ok."""
    variant: str
    criterion: Criterion
    measured: object
    lo: float | None
    hi: float | None
    ok: bool
    reason: str = ""

    def bound(self) -> str:
        c = self.criterion
        if c.equal is not None:
            return f"== {_show(c.equal)}"
        rel = f" x {c.relative_to}" if c.relative_to else ""
        parts = []
        if c.min is not None:
            parts.append(f">= {_show(c.min)}{rel}" + (f" = {_show(self.lo)}" if rel and self.lo is not None else ""))
        if c.max is not None:
            parts.append(f"<= {_show(c.max)}{rel}" + (f" = {_show(self.hi)}" if rel and self.hi is not None else ""))
        return ", ".join(parts)

    def text(self) -> str:
        what = f"{self.variant}.{self.criterion.key} = {_show(self.measured)} ({self.bound()})"
        return what + (f": {self.reason}" if self.reason else "")

    def line(self) -> str:
        return f"{'ok' if self.ok else 'FAILED':>6} {self.text()}"

    def record(self) -> dict:
        c = self.criterion
        return {"variant": self.variant, "key": c.key, "measured": self.measured,
                "min": self.lo, "max": self.hi, "equal": c.equal,
                "relative_to": c.relative_to, "ok": self.ok, "reason": self.reason}


def _show(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return f"{v:.4g}" if math.isfinite(v) else "n/a"
    return "n/a" if v is None else str(v)


def parse_criteria(where: str, table) -> list[Criterion]:
    """The criteria of an ``[expect]`` table; ValueError naming the key if one is wrong."""
    if not isinstance(table, dict):
        raise ValueError(f"{where} must be a table of figure = bound")
    out = []
    for key, spec in table.items():
        if key not in FIGURES:
            raise ValueError(f"{where} {key}: no such figure; known: {sorted(FIGURES)}"
                             + did_you_mean(key, FIGURES))
        if isinstance(spec, bool) or (isinstance(spec, int) and not isinstance(spec, bool)):
            out.append(Criterion(key, equal=spec))
            continue
        if not isinstance(spec, dict) or not spec or set(spec) - set(BOUNDS) \
                or not ({"min", "max"} & set(spec)):
            raise ValueError(f"{where} {key} = {spec!r}: expected {{max = x}}, {{min = x}}, "
                             "both, optionally relative_to = \"<variant>\", or a boolean or "
                             "integer to be met exactly")
        for b in ("min", "max"):
            v = spec.get(b)
            if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float))
                                  or not math.isfinite(v)):
                raise ValueError(f"{where} {key}: {b} = {v!r} is not a finite number")
        rel = spec.get("relative_to")
        if rel is not None and not isinstance(rel, str):
            raise ValueError(f"{where} {key}: relative_to = {rel!r} must name a variant")
        lo, hi = spec.get("min"), spec.get("max")
        if lo is not None and hi is not None and lo > hi:
            raise ValueError(f"{where} {key}: min = {lo!r} > max = {hi!r}")
        out.append(Criterion(key, min=None if lo is None else float(lo),
                             max=None if hi is None else float(hi), relative_to=rel))
    return out


def check_relative(expect: dict, variants) -> None:
    """Refuse a ``relative_to`` naming a variant the run does not have (ValueError)."""
    for label, crits in expect.items():
        for c in crits:
            if c.relative_to is not None and c.relative_to not in variants:
                raise ValueError(f"[{'expect' if label == 'full' else f'ablations.{label}.expect'}]"
                                 f" {c.key}: relative_to = {c.relative_to!r} is not a variant "
                                 f"of the run; known: {sorted(variants)}")


def _value(record: dict, key: str):
    v = record.get(key)
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def check(sc, variants: dict) -> list[Outcome]:
    """Every criterion of the scenario checked on the variants' records (the JSON's
    ``variants``); a criterion of a variant that did not run (``--no-ablations``, or
    skipped: its status ``skipped``) is not checked, nor one relative to such a variant;
    one of a variant that failed fails."""
    out = []
    ran = {k for k, v in variants.items() if v.get("status") != "skipped"}
    for label, crits in getattr(sc, "expect", {}).items():
        rec = variants.get(label)
        if rec is None or label not in ran:
            continue
        for c in crits:
            if c.relative_to is None or c.relative_to in ran:
                out.append(_check_one(label, c, rec, variants))
    return out


def _check_one(label, c: Criterion, rec: dict, variants: dict) -> Outcome:
    if rec.get("status") != "ok":
        return Outcome(label, c, None, c.min, c.max, False, f"the variant {rec.get('status')}")
    v = _value(rec, c.key)
    if c.equal is not None:
        # a boolean figure equals only a boolean (True == 1 would pass otherwise)
        ok = isinstance(v, bool) == isinstance(c.equal, bool) and v == c.equal
        return Outcome(label, c, v, None, None, bool(ok), "" if ok else "not equal")
    scale = 1.0
    if c.relative_to is not None:
        ref = variants.get(c.relative_to)
        r = None if ref is None or ref.get("status") != "ok" else _value(ref, c.key)
        if r is None:
            return Outcome(label, c, v, None, None, False,
                           f"{c.relative_to}.{c.key} not measured")
        scale = r
    lo = None if c.min is None else c.min * scale
    hi = None if c.max is None else c.max * scale
    if v is None or isinstance(v, bool):
        return Outcome(label, c, v, lo, hi, False, "not measured")
    ok = (lo is None or v >= lo) and (hi is None or v <= hi)
    return Outcome(label, c, v, lo, hi, ok)
