"""``deburr simulate``: run a scenario (and its ablations) through the master, write
``<out>/<name>.csv`` (streamed; ``<name>.npy`` with ``[output] format = "npy"`` or
``--format npy``; ``<name>``: the scenario's name, then ``+Role=FMU`` per ``--use`` swap,
:func:`.scenario.results_stem`), ``<name>.json`` (summary figures or the failure) and ``<name>.png``
(the paper's Fig. 3 panels; ``<name>_ablations.png`` beside it). The JSON's ``csv`` names
the results file of a variant, whichever its format.

Failures keep what was computed: the CSV holds every row up to the failure, and the JSON
records, per variant, ``status`` (``ok``, ``failed``, ``interrupted``; ``skipped``, with
its ``message``, for an ablation its swapped FMU cannot make), ``category``
(``fmu-status``, ``non-finite``, ``timeout``, ``output``, ``interrupted``), ``message``,
``component``, ``time``, ``rows`` (on disk), ``last_time`` and ``instances`` (the life cycle
of every FMU instance: instantiated, terminated, freed). A variant that ran to its stop time
records its figures, ``wall_time_s`` (loading, initializing and stepping the FMUs, writing
the CSV), ``real_time_factor`` (stop time / ``wall_time_s``) and ``stepping_wall_s`` (the
stepping loop alone).

A system other than the deburring cell (an SSP of other components) runs too; its JSON then
has the rows but no deburring figures, and no plot is drawn.
"""
from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import os
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..analysis import figures as report
from ..analysis import junit as junit_report
from ..analysis import plots
from ..jsonsafe import jsonsafe
from ..master.aborts import Interrupted, interrupt_handlers
from ..master.master import Master, MasterError, StateError
from ..master.recorder import FORMATS, OutputError, recorder_for
from ..scenario import expect
from ..scenario import swaps
from ..scenario.scenario import (DIST_PREFIX, Scenario, ScenarioError, process_edge,
                                  results_stem, system_path)
from ..ssp.archive import SystemFileError, Unpacked
from ..ssp.ssd import read_extracted
from .progress import Pacer
from .progress import progress as progress_line

__all__ = ["run_scenario", "run_one", "OutputError", "Interrupted", "DEFAULT_STEP_TIMEOUT"]

#: wall-clock seconds a macro step (or an FMU's initialization call) may take by default
DEFAULT_STEP_TIMEOUT = 60.0
#: the components the summary figures and plots need
CELL = ("Plant", "Process", "Trajectory", "Controller")
#: bytes per CSV value, generously (repr of a double and a comma)
_BYTES_PER_VALUE = 25


def check_output_dir(out: Path) -> None:
    """Refuse an output folder that cannot be written, before running."""
    if out.exists() and not out.is_dir():
        raise OutputError(f"output folder {out} is not a folder")
    probe = out / f".deburr_write_test_{os.getpid()}"
    try:
        out.mkdir(parents=True, exist_ok=True)
        try:
            probe.write_text("x")
        finally:
            probe.unlink(missing_ok=True)     # also when made but not written (a full disk)
    except OSError as exc:
        raise OutputError(f"output folder {out} is not writable: {exc.strerror or exc}") from None


def check_free_space(out: Path, rows: int, columns: int,
                     per_value: int = _BYTES_PER_VALUE) -> None:
    """Refuse a run whose results would not fit on the output folder's file system
    (``per_value``: bytes per value, 8 in a .npy file)."""
    need = rows * (columns + 1) * per_value + (1 << 16)
    try:
        free = shutil.disk_usage(out).free
    except OSError:
        return
    if free < need:
        raise OutputError(f"output folder {out} has {free} bytes free; the results need "
                          f"about {need} bytes ({rows} rows of {columns + 1} values)")


def _apply_master_settings(spec, sc: Scenario):
    spec.stop_time = sc.stop_time
    if sc.algorithm:
        spec.algorithm = sc.algorithm
    T_c = sc.parameters.get("Controller", {}).get("T")
    T_t = sc.parameters.get("Trajectory", {}).get("T")
    if T_c is not None and T_t is not None and not math.isclose(T_c, T_t, rel_tol=1e-12):
        raise ScenarioError(f"Controller.T = {T_c!r} s and Trajectory.T = {T_t!r} s differ: "
                            "both sample at the controller period")
    _check_gravity(sc.parameters)
    T = T_c if T_c is not None else T_t
    if T is not None:
        spec.macro_step = float(T)
        sc.parameters.setdefault("Controller", {})["T"] = T
        sc.parameters.setdefault("Trajectory", {})["T"] = T
        if any(c.name == "Sensors" for c in spec.components):   # sampled with the controller
            sc.parameters.setdefault("Sensors", {}).setdefault("T", T)
    if sc.coupling_divisor:
        for c in spec.components:
            if c.name in ("Plant", "Process"):
                c.step_divisor = sc.coupling_divisor
    spec.output_divisor = sc.output_divisor


def _check_gravity(params) -> None:
    """Refuse a plant and a controller model that disagree on gravity (default 0 both): the
    law compensates exactly the gravity its nominal model has (fmus/controller/readme.md,
    "Gravity"), the arm's weight is several times the contact force it regulates."""
    g_p = params.get("Plant", {}).get("gravity", 0)
    g_c = params.get("Controller", {}).get("nom_gravity", 0)
    if g_p == 1 and g_c == 0:
        raise ScenarioError("Plant.gravity = 1 but Controller.nom_gravity = 0: the controller "
                            "has no gravity model, so its law cannot hold the arm (the arm's "
                            "weight at the tool is several times lambda_d: the tool falls off "
                            "the edge); set Controller.nom_gravity = 1 too "
                            "(scenarios/paper_vertical.toml)")
    if g_p == 0 and g_c == 1:
        raise ScenarioError("Controller.nom_gravity = 1 but Plant.gravity = 0: the controller "
                            "would compensate a weight the arm does not have (its feed-forward "
                            "pushes the tool off the edge); set both to the same value")


@dataclass
class Prepared:
    """One variant's run, checked and not started: its master (no FMU binary loaded yet),
    the system it runs and the parameter values as the scenario set them."""
    master: Master
    spec: object
    asked: dict = field(default_factory=dict)
    #: component -> parameter -> value set for a swapped FMU that lacks it (not applied)
    not_applied: dict = field(default_factory=dict)


def prepare(sc: Scenario, ssp_path: Path, overrides, unpacked: Unpacked, algorithm=None,
            step_timeout: float | None = None, components: dict[str, Path] | None = None,
            warned: set | None = None):
    """The master of one variant, checked but not started (:class:`Prepared`). Reads
    the system file, puts ``components`` (role -> another FMU file; default the
    scenario's) in their roles, applies the scenario's master settings and parameter values
    (the variant's ``overrides`` on top; a value a swapped FMU lacks is said once on stderr,
    ``warned`` holding what was said, or refused with ``sc.strict``) and lets the master
    check them against its FMUs; loads no FMU binary. ``asked``: the values as the scenario
    set them. ``unpacked``: where the SSP and its FMUs are extracted. Raises ScenarioError
    or SystemFileError (bad input)."""
    params = {c: dict(v) for c, v in sc.parameters.items()}
    for c, v in (overrides or {}).items():
        params.setdefault(c, {}).update(v)
    spec = read_extracted(ssp_path, unpacked.folder(ssp_path, "SSP", "ssp"))
    sc2 = Scenario(**{**sc.__dict__, "parameters": params})
    _apply_master_settings(spec, sc2)
    asked = {c: dict(v) for c, v in sc2.parameters.items()}
    used = sc.components if components is None else components
    solvers = {role: sc.solvers[(role, path)] for role, path in used.items()
               if (role, path) in sc.solvers}
    fitted = swaps.fit(spec, sc2.parameters, used, strict=sc.strict,
                       unconnected=tuple(solvers))
    swaps.warn_once(fitted.warnings, set() if warned is None else warned, sys.stderr)
    m = Master(spec, overrides=sc2.parameters, algorithm=algorithm, unpacked=unpacked,
               step_timeout=step_timeout, solvers=solvers, loop=sc.loop)
    return Prepared(m, spec, asked, fitted.not_applied)


def run_one(sc: Scenario, ssp_path: Path, csv_path: Path, overrides=None, progress=None,
            algorithm=None, ctx: dict | None = None, step_timeout: float | None = None,
            resume: bytes | None = None, save_state: Path | None = None,
            unpacked: Unpacked | None = None, components: dict[str, Path] | None = None,
            prepared: Prepared | None = None):
    """One run: returns (recorder, figures dict, algorithm). Raises MasterError (or
    OutputError, Interrupted) on failure after closing the CSV (which keeps the rows so far)
    and freeing every FMU. ``ctx`` receives ``master``, ``recorder`` and ``instances`` (the
    life cycle of each instance) for the failure record, and ``stepping_wall_s`` (the wall
    time of the stepping loop). ``resume``: a saved master state (:meth:`Master.get_state`)
    to continue from, appending to ``csv_path``; ``save_state``: write the state at the stop
    time there. ``unpacked``: where the SSP and its FMUs are extracted, shared by the runs of
    one scenario (None: a temporary folder of this run). ``components``: role -> another FMU
    file in it (:mod:`orchestration.scenario.swaps`; default the scenario's). ``prepared``:
    the variant as :func:`prepare` checked it (then ``overrides``, ``algorithm``,
    ``step_timeout``, ``components`` and ``unpacked`` are its own): the system is read and
    checked once."""
    ctx = {} if ctx is None else ctx
    with contextlib.ExitStack() as stack:
        if unpacked is None:
            unpacked = Unpacked(Path(stack.enter_context(
                tempfile.TemporaryDirectory(prefix="deburr_ssp_"))))
        if prepared is None:
            prepared = prepare(sc, ssp_path, overrides, algorithm=algorithm, unpacked=unpacked,
                               step_timeout=step_timeout, components=components,
                               warned=ctx.setdefault("warned", set()))
        m, spec, asked = prepared.master, prepared.spec, prepared.asked
        ctx["master"] = m
        try:
            if resume is not None or save_state is not None:
                m.check_state_support()
            m.initialize()
            if resume is not None:
                m.set_state(resume)
            columns = [f"{c}.{n}" for c, n, _ in m.columns]
            every = max(1, m.N // spec.output_divisor)
            n_rows = round((sc.stop_time - m.t) / m.h_micro) // every + 1
            check_free_space(csv_path.parent, n_rows, len(columns),
                             8 if csv_path.suffix == ".npy" else _BYTES_PER_VALUE)
            rec = recorder_for(csv_path, columns, append=resume is not None)
            ctx["recorder"] = rec
            if resume is not None:
                rec.skip = 1          # the row at the resume point is the file's last row
            t_loop = time.monotonic()
            try:
                m.run(sc.stop_time, rec, output_every=every, progress=progress)
            except BaseException:
                try:
                    rec.close()
                except OutputError:
                    pass
                raise
            ctx["stepping_wall_s"] = time.monotonic() - t_loop
            rec.close()
            if m.terminated is not None:
                _terminated(m, sc, ctx)
            figures = {}
            if all(c in m.instances for c in CELL):
                figures = report.cell_figures(m, asked)
            if save_state is not None:
                blob = m.get_state()
                try:
                    Path(save_state).write_bytes(blob)
                except OSError as exc:
                    raise OutputError(f"cannot write the state file {save_state}: "
                                      f"{exc.strerror or exc}") from None
            algorithm_used = m.algorithm
        finally:
            try:
                m.close()
            finally:
                ctx["instances"] = {k: list(v) for k, v in m.lifecycle.items()}
        return rec, figures, algorithm_used


def _terminated(m: Master, sc: Scenario, ctx: dict) -> None:
    """An FMU asked to end the simulation (FMI 3.0's terminateSimulation): the run stopped
    cleanly at the end of that FMU's step; say so once, keep it for the JSON."""
    who, at = m.terminated
    line = (f"{who} ({Path(m.models[who].path).name}) asked to end the simulation "
            f"(fmi3DoStep's terminateSimulation): the run stopped at t = {at:.9g} s, before "
            f"the stop time {sc.stop_time:g} s")
    sys.stderr.write(f"deburr: warning: {line}\n")
    ctx["terminated"] = {"component": who, "time": at, "message": line}


def stepping_record(m: Master | None) -> dict | None:
    """The loop a run stepped in: ``{"loop": "compiled"}``, or ``{"loop": "python", "why":
    ...}`` when the compiled loop could not step its FMUs (:attr:`Master.stepping_note`)."""
    if m is None or m.stepping is None:
        return None
    out = {"loop": m.stepping}
    if m.stepping_note:
        out["why"] = m.stepping_note
    return out


def _failure(exc: BaseException, csv_path: Path, ctx: dict) -> dict:
    """The JSON record of a failed or interrupted variant."""
    rec, m = ctx.get("recorder"), ctx.get("master")
    if isinstance(exc, (Interrupted, KeyboardInterrupt)):
        status, category = "interrupted", "interrupted"
        message = str(exc) or "interrupted (Ctrl-C)"
    elif isinstance(exc, OutputError):
        status, category, message = "failed", "output", str(exc)
    else:
        kind = getattr(exc, "kind", "status")
        status, message = "failed", str(exc)
        category = {"status": "fmu-status"}.get(kind, kind)
    t = getattr(exc, "time", None)
    if t is None and m is not None:
        t = m.t
    return {
        "status": status, "category": category, "message": message,
        "component": getattr(exc, "component", None), "time": t,
        "csv": csv_path.name if rec is not None else None,
        "rows": rec.rows_flushed if rec is not None else 0,
        "last_time": rec.last_time if rec is not None else None,
        "instances": ctx.get("instances") or (dict(m.lifecycle) if m is not None else {}),
        "stepping": stepping_record(m),
    }


#: --log-level -> the lowest FMI status shown (fmi2OK 0, Warning 1, Discard 2, Error 3,
#: Fatal 4); "debug" and "info" both show every message (our FMUs log no separate debug
#: category: their diagnostics, e.g. the exception under a plant failure, are fmi2OK lines)
LOG_LEVELS = {"error": 2, "warning": 1, "info": 0, "debug": 0}
_STATUS = ("ok", "warning", "discard", "error", "fatal", "pending")


def show_fmu_log(ctx: dict, level: str | None, stream=None) -> None:
    """The log messages the FMUs of one run sent (``ctx["master"].logger``) of at least
    ``level``, one line each: ``deburr: fmu: <instance>: <status>: <message>``."""
    m = ctx.get("master")
    if level is None or m is None or m.logger is None:
        return
    lowest = LOG_LEVELS[level]
    stream = sys.stderr if stream is None else stream
    for instance, status, text in m.logger.messages:
        if status >= lowest:
            name = _STATUS[status] if 0 <= status < len(_STATUS) else str(status)
            stream.write(f"deburr: fmu: {instance}: {name}: {text}\n")
    stream.flush()


def prepare_variants(sc: Scenario, ssp_path: Path, variants, unpacked: Unpacked,
                     step_timeout: float | None = None, warned: set | None = None) -> list:
    """Every variant checked as its run will be (its master settings, its parameter values
    against the FMUs) before the first one starts, so that bad input is refused before
    anything runs: each variant's :class:`Prepared`, in order, for its run. The message of
    an ablation's problem names it, ``[ablations.<variant>] ...``. An ablation that sets a
    parameter its swapped FMU lacks would not be the variant it names (with none of its
    values applied, it would run as the scenario itself): it is skipped, its entry the
    one-line note why (a ``str``); ``sc.strict`` refuses it (the values not applied)."""
    out = []
    try:
        for label, ov in variants:
            used = {**sc.components, **sc.ablation_components.get(label, {})}
            try:
                p = prepare(sc, ssp_path, ov, unpacked=unpacked, step_timeout=step_timeout,
                            components=used, warned=warned)
            except (ScenarioError, SystemFileError) as exc:
                if label == "full":
                    raise
                raise type(exc)(f"[ablations.{label}] {exc}") from None
            lacks = [f"{c}.{n}" for c, values in (ov or {}).items() for n in values
                     if n in p.not_applied.get(c, {})]
            if label != "full" and lacks:
                p.master.close()
                roles = sorted({n.split(".")[0] for n in lacks})
                fmus = ", ".join(f"{Path(used[r]).name} ({r})" for r in roles)
                out.append(f"[ablations.{label}] skipped: it sets {', '.join(lacks)}, which "
                           f"{fmus} does not have (it would run as the scenario itself)")
                continue
            out.append(p)
    except BaseException:
        close_prepared(out)
        raise
    return out


def close_prepared(prepared) -> None:
    """Free the masters of variants that will not run."""
    for p in prepared:
        if isinstance(p, Prepared):
            p.master.close()


class VariantsFailed(MasterError):
    """One or more variants of a scenario failed (the others ran): exit code 4."""


def run_scenario(sc: Scenario, out: Path, dist: Path, progress: bool = True,
                 step_timeout: float | None = DEFAULT_STEP_TIMEOUT,
                 save_state: Path | None = None, resume: Path | None = None,
                 junit: Path | None = None, log_level: str | None = None,
                 pace: float | None = None, unchecked: str = "", dist_looked: str = "") -> int:
    """Run the scenario and its ablations; write CSV, JSON and PNG files into ``out``.
    ``save_state`` / ``resume``: see :func:`run_one` (the scenario only, no ablations).

    Every variant is checked before the first runs (:func:`prepare_variants`). A variant
    that fails does not stop the others: its record (message, overrides) goes into the
    JSON, the plots show the variants that ran, and a :class:`VariantsFailed` (exit code
    4) naming it is raised at the end. An interruption or an output error stops the run.
    The scenario's ``[expect]`` criteria are then checked (:mod:`.expect`): a line each,
    and exit code 6 when one fails; ``junit``: write them as a JUnit XML report.
    ``log_level`` (one of :data:`LOG_LEVELS`): print the FMUs' own log messages of at least
    that level on stderr after each variant. ``pace``: run each variant at that many times
    real time (:class:`.progress.Pacer`), its record in the variant's JSON (``pacing``).
    ``unchecked``: why the criteria are not checked, printed where their lines would be.
    ``dist_looked``: where ``dist`` was looked for and not found (:func:`..distdir.find_dist`),
    for the message of a missing system file."""
    ssp_path = resolve_system(sc, dist, dist_looked)
    check_output_dir(out)
    suffix = FORMATS[sc.output_format][1]
    name = results_stem(sc)      # the scenario's name, and its --use swaps
    blob = None
    if resume is not None:
        try:
            blob = Path(resume).read_bytes()
        except OSError as exc:
            raise StateError(f"cannot read the state file {resume}: {exc.strerror or exc}") from None
        if not (out / f"{name}{suffix}").exists():
            raise StateError(f"--resume continues {out / (name + suffix)}, which does not exist")
    variants = [("full", {})] + ([] if (save_state or resume) else list(sc.ablations.items()))
    summary = {"scenario": sc.name, "description": sc.description, "variants": {}}
    results = {}
    failed: dict[str, BaseException] = {}
    json_path = out / f"{name}.json"
    if resume is not None and json_path.exists():
        try:
            summary["resumed_from"] = json.loads(json_path.read_text()).get("variants", {})
        except (OSError, ValueError):
            pass
    cell, warned = True, set()
    with interrupt_handlers(), tempfile.TemporaryDirectory(prefix="deburr_run_") as tmp:
        unpacked = Unpacked(Path(tmp))    # every variant runs the same extracted FMUs
        todo = prepare_variants(sc, ssp_path, variants, unpacked, step_timeout, warned)
        window, note = report.summary_window(sc.summary, sc.stop_time)
        for k, (label, ov) in enumerate(variants):
            if isinstance(todo[k], str):      # an ablation its swapped FMU cannot make
                print(f"deburr: note: {todo[k]}", file=sys.stderr)
                summary["variants"][label] = {"status": "skipped", "overrides": ov,
                                              "message": todo[k].split("skipped: ", 1)[1]}
                continue
            stem = name if label == "full" else f"{name}__{label}"
            csv_path = out / f"{stem}{suffix}"
            bar = progress_line(stem) if progress else None
            pacer = Pacer(pace, sc.stop_time, bar) if pace else None
            bar = pacer or bar
            t0 = time.monotonic()
            ctx: dict = {"warned": warned}
            used = {**sc.components, **sc.ablation_components.get(label, {})}
            try:
                rec, fig, algorithm = run_one(sc, ssp_path, csv_path, ov, progress=bar, ctx=ctx,
                                              resume=blob, save_state=save_state,
                                              prepared=todo[k])
            except (MasterError, OutputError, Interrupted, KeyboardInterrupt) as exc:
                if not isinstance(exc, MasterError):
                    close_prepared(todo[k + 1:])
                if bar and bar.tty:
                    sys.stderr.write("\n")
                show_fmu_log(ctx, log_level)
                summary["variants"][label] = {**_failure(exc, csv_path, ctx), "overrides": ov}
                try:
                    _write_json(json_path, summary)
                except OutputError:
                    if not isinstance(exc, OutputError):
                        raise
                if isinstance(exc, (Interrupted, KeyboardInterrupt)):
                    raise Interrupted(f"{summary['variants'][label]['message']}; results so far "
                                      f"are kept in {csv_path}") from None
                if not isinstance(exc, MasterError):
                    raise
                failed[label] = exc
                continue
            wall = time.monotonic() - t0
            show_fmu_log(ctx, log_level)
            cell = bool(fig)
            if cell:
                if note:
                    print(note, file=sys.stderr)
                    note = ""
                res = results[label] = rec.result()
                s = report.summarize(res, fig["Controller.lambda_d"], fig["Trajectory.f_td"],
                                     fig["Trajectory.b3"], **window,
                                     end=report.end_settings(fig), edge=sc.edge)
                s["tracking"] = report.tracking(res, fig["Trajectory.v_max"],
                                                fig["Trajectory.e_max"])
                said = report.tracking_warning(s["tracking"])
                if said:
                    print(f"deburr: warning: {stem}: {said}", file=sys.stderr)
            else:
                s = {}
            s.update(status="ok", csv=csv_path.name, algorithm=algorithm,
                     stepping=stepping_record(ctx.get("master")), rows=rec.rows_flushed,
                     last_time=rec.last_time, overrides=ov, wall_time_s=wall,
                     real_time_factor=sc.stop_time / wall if wall > 0 else None,
                     stepping_wall_s=ctx["stepping_wall_s"],
                     instances=ctx.get("instances", {}),
                     components={r: str(p) for r, p in used.items()})
            solved = {r: dataclasses.asdict(sc.solvers[(r, p)]) for r, p in used.items()
                      if (r, p) in sc.solvers}
            if solved:
                s["solvers"] = solved
            if "terminated" in ctx:
                s["terminated"] = ctx["terminated"]
            if pacer is not None:
                s["pacing"] = pacer.record()
            summary["variants"][label] = s
            _write_json(json_path, summary)
        pngs = _plot(sc, name, out, summary["variants"], results) if cell and results else []
    outcomes = expect.check(sc, summary["variants"])
    if outcomes:
        summary["expect"] = [o.record() for o in outcomes]
    _write_json(json_path, summary)
    for label, s in summary["variants"].items():
        print(_console_line(label, s, cell))
    for o in outcomes:
        print(o.line())
    if unchecked:
        print(f"{'':>6} {unchecked}")
    csvs = [s["csv"] for s in summary["variants"].values() if s.get("csv")]
    written = csvs + [json_path.name] + pngs
    if junit is not None:
        junit_report.write(junit, name, summary["variants"], outcomes)
        written.append(str(junit))
    print(f"wrote {out / written[0]}, " + ", ".join(written[1:])
          + (f", state {save_state}" if save_state else ""))
    if failed:
        raise _variants_failed(failed, summary["variants"])
    if any(not o.ok for o in outcomes):
        raise expect.ExpectationFailed(outcomes)
    return 0


def _plot(sc: Scenario, name: str, out: Path, variants: dict, results: dict) -> list[str]:
    """The PNGs of the variants that ran: ``<name>.png`` and ``<name>_xy.png`` (the edge and
    the tool path in the plane) of the scenario itself (if it ran), ``<name>_ablations.png``
    comparing every variant that ran (if more than one); ``name``: the stem of the results
    (:func:`.scenario.results_stem`)."""
    written = []
    first = variants["full"] if "full" in results else variants[next(iter(results))]
    if "full" in results:
        plots.plot(results["full"], out / f"{name}.png", first["lambda_d"], first["f_td"],
                   title=f"{name}: {sc.description}", t_from=first["t_from"],
                   b3=first["b3"])
        written.append(f"{name}.png")
        plots.plot_xy(results["full"], out / f"{name}_xy.png", process_edge(sc),
                      title=f"{name}: the edge and the tool", t_from=first["t_from"])
        written.append(f"{name}_xy.png")
        if sc.edge is not None:
            plots.plot_segments(results["full"], out / f"{name}_segments.png", sc.edge,
                                first["lambda_d"], first["f_td"],
                                title=f"{name}: the edge's segments", t_from=first["t_from"])
            written.append(f"{name}_segments.png")
    if len(results) > 1:
        plots.plot_compare(results, out / f"{name}_ablations.png", first["lambda_d"],
                           first["f_td"], title=f"{name}: ablations", t_from=first["t_from"])
        written.append(f"{name}_ablations.png")
    return written


def _fmt(x, scale=1.0) -> str:
    return "n/a" if x is None or not math.isfinite(x) else f"{scale * x:.4g}"


def _console_line(label: str, s: dict, cell: bool) -> str:
    if s.get("status") == "skipped":              # the note on stderr says why
        return f"{label:>16}: skipped"
    if s.get("status") != "ok":
        return f"{label:>16}: {s['status']}: {s['message']}"
    if cell and "rms_lambda_error" in s:
        return (f"{label:>16}: RMS(lambda-lambda_d) = {_fmt(s['rms_lambda_error'])} N, "
                f"RMS(f_t-f_td) = {_fmt(s['rms_f_t_error'])} N, RMS(r_t-r_td) = "
                f"{_fmt(s['rms_r_t_error'], 1e3)} mm, RMS tip vibration = "
                f"{_fmt(s['rms_tip_vibration'], 1e3)} mm, RTF = {_fmt(s['real_time_factor'])}")
    return f"{label:>16}: {s['rows']} rows to t = {s['last_time']!r} s"


def _variants_failed(failed: dict, variants: dict) -> MasterError:
    """The error of the failed variants: the failure itself when the scenario has no
    ablations; else one line naming the variant, or a header and a line per variant."""
    def named(label):
        return str(failed[label]) if label == "full" else f"[ablations.{label}] {failed[label]}"
    if len(variants) == 1:
        return next(iter(failed.values()))
    if len(failed) == 1:
        label = next(iter(failed))
        return VariantsFailed(f"{named(label)} (the other variants ran)")
    return VariantsFailed(f"{len(failed)} of {len(variants)} variants failed:\n  "
                          + "\n  ".join(named(k) for k in failed))


def resolve_system(sc: Scenario, dist: Path, looked: str = "") -> Path:
    """The scenario's system file (see :func:`.scenario.system_path`); refuses a missing
    one, saying to run ``deburr build`` only for a file that the build writes, and where
    ``dist`` was looked for (``looked``) if it was not found."""
    ssp_path, built = system_path(sc, dist)
    if not ssp_path.exists():
        where = ""
        if sc.path is not None and not Path(sc.system).is_absolute() \
                and not sc.system.startswith(DIST_PREFIX):
            where = f" (nor {Path(sc.path).resolve().parent / sc.system})"
        hint = ": run `deburr build` first" if built else ""
        if built and "Native" in ssp_path.name:       # the C twins: built with a C compiler
            hint += " (it needs a C compiler: docs/design.md, \"Native FMUs\")"
        if looked and not Path(sc.system).is_absolute():
            hint += f" ({looked})"
        raise SystemFileError(f"system file {ssp_path} not found{where}{hint}")
    return ssp_path


def _write_json(path: Path, data) -> None:
    tmp = path.with_suffix(".json.tmp")
    try:
        tmp.write_text(json.dumps(jsonsafe(data), indent=2))
        tmp.replace(path)
    except OSError as exc:
        raise OutputError(f"cannot write {path}: {exc.strerror or exc}") from None
