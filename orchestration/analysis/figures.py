"""Summary figures of a deburring run (the PNGs: orchestration/analysis/plots.py).

All functions take the structured result array (``time`` plus ``Component.variable``
columns, as fmpy's utilities use) and plain numbers; nothing here runs a simulation.
"""
from __future__ import annotations

import math

import numpy as np

from fmus.controller.params import ControllerParams
from fmus.trajectory.params import TrajectoryParams

#: the default start of the figures' window, s ([summary] t_from)
DEFAULT_T_FROM = 2.0


def _rms(x) -> float:
    x = np.asarray(x, float)
    return float(np.sqrt(np.mean(x * x))) if x.size else float("nan")


def section_changes(res) -> list[float]:
    """Times at which the burr-size parameter b1 under the tool changes."""
    b1 = res["Process.b1"]
    idx = np.nonzero(np.diff(b1) != 0.0)[0] + 1
    return [float(res["time"][i]) for i in idx]


def vibration(res, window: float = 0.25) -> np.ndarray:
    """|tip deflection - its centred moving average over ``window``|: the link vibration
    about the quasi-static deflection (the window spans more than one period of the arm's
    lowest mode, 4.9 Hz for the lab arm, so the average keeps the quasi-static part only).
    The window has an odd number of samples, so that it is centred on one (an even count
    would shift the average by half a sample). The last and first half windows are NaN."""
    t = res["time"]
    n = max(1, int(round(window / (t[1] - t[0])))) if len(t) > 1 else 1
    n += 1 - n % 2
    if n > len(t):     # shorter than the window: no quasi-static estimate, no figure
        return np.full(len(t), np.nan)
    out = []
    for c in ("Plant.tip_deflection[1]", "Plant.tip_deflection[2]"):
        x = res[c]
        m = np.convolve(x, np.ones(n) / n, mode="same")
        d = x - m
        d[: n // 2] = np.nan
        d[len(d) - n // 2:] = np.nan
        out.append(d)
    return np.hypot(*out)


def summary_window(summary: dict, stop_time: float) -> tuple[dict, str]:
    """The keyword arguments of :func:`summarize` for a run to ``stop_time``: a scenario's
    ``[summary]`` with ``t_from`` at most half the stop time (a run shorter than twice
    ``t_from`` is measured over its second half), and the note saying so ("" if not
    shortened). The one rule of ``deburr simulate`` and of a study's cases."""
    kw = dict(summary)
    t_from = kw.get("t_from", DEFAULT_T_FROM)
    if t_from <= stop_time / 2:
        return kw, ""
    kw["t_from"] = stop_time / 2
    return kw, (f"deburr: note: the figures are measured over t >= {kw['t_from']:g} s (half "
                f"the stop time {stop_time:g} s), not t >= {t_from:g} s ([summary] t_from)")


def tracking(res, v_max: float = TrajectoryParams.v_max,
             e_max: float = TrajectoryParams.e_max) -> dict:
    """How far the tool strays from its reference over the whole run (after the first
    sample), and how often the trajectory's bounds held its command (fmus/trajectory
    readme: bounds): ``max_tool_lead`` and ``max_tool_lag`` (m, of r_t - r_td),
    ``feed_bound_samples`` (rows whose feed |dr_td| is at v_max) and ``offset_bound_samples``
    (rows whose |r_t - r_td| exceeds e_max, where eq. 4 anchors on the bound)."""
    e = (res["Process.r_t"] - res["Trajectory.r_td"])[1:]
    feed = np.abs(res["Trajectory.dr_td"][1:])
    return {"max_tool_lead": float(max(np.max(e), 0.0)) if len(e) else 0.0,
            "max_tool_lag": float(max(-np.min(e), 0.0)) if len(e) else 0.0,
            "feed_bound_samples": int(np.count_nonzero(feed >= v_max * (1.0 - 1e-9))),
            "offset_bound_samples": int(np.count_nonzero(np.abs(e) > e_max)),
            "v_max": v_max, "e_max": e_max}


def tracking_warning(tr: dict) -> str | None:
    """The physical warning of a run that reached the trajectory's bounds (None: it did
    not): the tool did not follow its reference, and the feed was the bound's."""
    if not (tr["feed_bound_samples"] or tr["offset_bound_samples"]):
        return None
    lead = tr["max_tool_lead"] >= tr["max_tool_lag"]
    e = tr["max_tool_lead"] if lead else tr["max_tool_lag"]
    return (f"the tool {'leads' if lead else 'lags'} its reference by up to {1e3 * e:.3g} mm: "
            f"the controller does not track it; the trajectory held its feed at "
            f"{1e3 * tr['v_max']:g} mm/s in {tr['feed_bound_samples']} samples and its anchor "
            f"at {1e3 * tr['e_max']:g} mm from the reference in {tr['offset_bound_samples']} "
            f"(Trajectory.v_max, e_max)")


#: the tool rests at the end of the cut once it stays within this of r_t_end (m)
REST_TOL = 1e-5


def end_of_cut(res, r_t_end: float, a_stop: float, tau_stop: float, T: float) -> dict | None:
    """When and how the tool came to the end of the cut (fmus/trajectory readme: the end of
    the cut), None if it did not get there: ``t_brake`` (s), the first row within the
    stopping distance of its feed, d(v) = (v^2 + 2 a tau v) / (2 a) plus one period's travel
    (the trajectory's v(d) inverted); ``t_rest`` (s), from which r_t stays within REST_TOL of
    r_t_end (None: never); ``overshoot`` (m) past r_t_end; ``hold_offset`` (m), r_t - r_t_end
    at the last row; ``hold_rms_lambda_error`` is filled in by :func:`summarize`."""
    t, r_t, v = res["time"], res["Process.r_t"], np.abs(res["Trajectory.dr_td"])
    c = a_stop * tau_stop
    room = r_t_end - r_t
    near = np.flatnonzero(room <= (v * v + 2.0 * c * v) / (2.0 * a_stop) + v * T)
    if not len(near):
        return None
    i = int(near[0])
    away = np.flatnonzero(np.abs(room) > REST_TOL)
    rest = None if len(away) and away[-1] == len(t) - 1 else \
        (float(t[away[-1] + 1]) if len(away) else float(t[0]))
    return {"r_t_end": r_t_end, "t_brake": float(t[i]), "t_rest": rest,
            "overshoot": float(max(0.0, np.max(r_t[i:]) - r_t_end)),
            "hold_offset": float(r_t[-1] - r_t_end), "hold_rms_lambda_error": None}


def segment_figures(res, parts, lambda_d: float, f_td: float, keep) -> list[dict]:
    """Per drawn element of a contour edge (orchestration/edge/section.py ``Part``), over the
    rows of ``keep`` whose r_t lies on it: the rows, the time span, RMS(f_t - f_td), the mean
    feed, RMS(lambda - lambda_d), and the curvature there (1/m, dt/ds = k n: > 0 bends
    towards the material)."""
    t, r_t = res["time"], res["Process.r_t"]
    out = []
    for p in parts:
        m = keep & (r_t >= p.s_from) & (r_t < p.s_to)
        n = int(np.count_nonzero(m))
        out.append({
            "label": p.label, "kind": p.kind, "s_from": p.s_from, "s_to": p.s_to,
            "curvature_min": p.curvature[0], "curvature_max": p.curvature[1], "rows": n,
            "t_from": float(t[m][0]) if n else None, "t_to": float(t[m][-1]) if n else None,
            "rms_f_t_error": _rms(res["Process.f_t"][m] - f_td) if n else None,
            "mean_feed": float(np.mean(res["Process.dr_t"][m])) if n else None,
            "rms_lambda_error": _rms(res["Process.lambda"][m] - lambda_d) if n else None,
        })
    return out


def summarize(res, lambda_d: float, f_td: float, b3: float, t_from: float = DEFAULT_T_FROM,
              skip_after_change: float = 0.5, end: dict | None = None, edge=None) -> dict:
    """The figures of the paper scenario, measured over t >= t_from while the tool cuts:
    before it brakes for the end of the cut (``end``: the trajectory's r_t_end, a_stop,
    tau_stop, T; :func:`end_of_cut`). ``edge``: a contour's EdgeData, for the figures per
    segment."""
    t = res["time"]
    stop = end_of_cut(res, **end) if end else None
    sel = t >= t_from
    if stop is not None:
        sel &= t < stop["t_brake"]
    lam, f_t = res["Process.lambda"], res["Process.f_t"]
    changes = section_changes(res)
    keep_f = sel.copy()
    for tc in changes:
        keep_f &= ~((t >= tc) & (t < tc + skip_after_change))
    e_r = res["Process.r_t"] - res["Trajectory.r_td"]
    defl = np.hypot(res["Plant.tip_deflection[1]"], res["Plant.tip_deflection[2]"])
    vib = vibration(res)
    out = {
        "t_from": t_from,
        "lambda_d": lambda_d, "f_td": f_td, "b3": b3,
        "rms_lambda_error": _rms(lam[sel] - lambda_d),
        "rms_lambda_error_rel": _rms(lam[sel] - lambda_d) / lambda_d if lambda_d else float("nan"),
        "tool_left_edge": bool(np.any(res["Process.in_contact"][sel] < 0.5)),
        "rms_f_t_error": _rms(f_t[keep_f] - f_td),
        "rms_f_t_error_rel": _rms(f_t[keep_f] - f_td) / f_td if f_td else float("nan"),
        "rms_r_t_error": _rms(e_r[sel]),
        "rms_tip_deflection": _rms(defl[sel]),
        "rms_tip_vibration": _rms(vib[sel & np.isfinite(vib)]),
        "rms_tip_vibration_whole_run": _rms(vib[np.isfinite(vib)]),
        "max_abs_tau": [float(np.max(np.abs(res[f"Controller.tau[{i}]"][sel]))) if sel.any()
                        else float("nan") for i in (1, 2)],
        "section_changes": changes,
        "sections": [],
    }
    # feed rate per burr section: mean dr_t while b1 is constant, after the transient
    b1 = res["Process.b1"]
    t_end = stop["t_brake"] if stop is not None else t[-1] + 1.0
    bounds = [t[0]] + [c for c in changes if c < t_end] + [t_end]
    for a, b in zip(bounds[:-1], bounds[1:]):
        m = (t >= max(a + (skip_after_change if a > t[0] else 0.0), t_from)) & (t < b)
        if np.count_nonzero(m) < 10:
            continue
        b1_s = float(np.median(b1[m]))
        expected = (f_td - b3) / b1_s if b1_s > 0 else float("inf")
        feed = float(np.mean(res["Process.dr_t"][m]))
        out["sections"].append({
            "t_start": float(a), "t_end": float(min(b, t[-1])), "b1": b1_s,
            "mean_feed": feed, "expected_feed": expected,
            "feed_error_rel": (feed - expected) / expected if math.isfinite(expected) else float("nan"),
            "mean_f_t": float(np.mean(f_t[m])),
        })
    errs = [abs(s["feed_error_rel"]) for s in out["sections"]]
    out["n_sections"] = len(out["sections"])
    out["max_feed_error_rel"] = max(errs) if errs else float("nan")
    out["end_of_cut"] = stop
    out["end_reached"] = stop is not None and stop["t_rest"] is not None
    if stop is not None and stop["t_rest"] is not None:
        hold = t >= stop["t_rest"]
        stop["hold_rms_lambda_error"] = _rms(lam[hold] - lambda_d)
    if edge is not None:
        segs = segment_figures(res, edge.parts, lambda_d, f_td, keep_f)
        out["segments"] = segs
        rel = [s["rms_f_t_error"] / f_td for s in segs if s["rows"] and f_td]
        out["max_segment_rms_f_t_error_rel"] = max(rel) if rel else float("nan")
        rel = [s["rms_lambda_error"] / lambda_d for s in segs if s["rows"] and lambda_d]
        out["max_segment_rms_lambda_error_rel"] = max(rel) if rel else float("nan")
        out["segments_cut"] = sum(1 for s in segs if s["rows"])
    return out


#: the task's figures the summary needs, with our records' defaults
_TASK = {"Controller.lambda_d": ControllerParams.lambda_d, "Trajectory.f_td": TrajectoryParams.f_td,
         "Trajectory.b3": TrajectoryParams.b3, "Trajectory.v_max": TrajectoryParams.v_max,
         "Trajectory.e_max": TrajectoryParams.e_max,
         "Trajectory.r_t_end": TrajectoryParams.r_t_end,
         "Trajectory.a_stop": TrajectoryParams.a_stop,
         "Trajectory.tau_stop": TrajectoryParams.tau_stop, "Trajectory.T": TrajectoryParams.T}


def end_settings(fig: dict) -> dict:
    """The keyword ``end`` of :func:`summarize` from :func:`cell_figures`."""
    return {"r_t_end": fig["Trajectory.r_t_end"], "a_stop": fig["Trajectory.a_stop"],
            "tau_stop": fig["Trajectory.tau_stop"], "T": fig["Trajectory.T"]}


def cell_figures(master, settings: dict[str, dict[str, object]]) -> dict[str, float]:
    """The task's figures (desired normal force, desired cutting force, b3): each the FMU's
    value if it has that parameter, else the value set for it, else our record's default."""
    out = {}
    for key, default in _TASK.items():
        comp, name = key.split(".")
        if name in master.models[comp].vars:
            out[key] = master.get_parameter(comp, name)
        else:
            v = settings.get(comp, {}).get(name, default)
            out[key] = float(v["value"] if isinstance(v, dict) else v)
    return out
