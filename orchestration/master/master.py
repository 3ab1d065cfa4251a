"""The Master life cycle: an SSP system of FMI 2.0 and FMI 3.0 co-simulation FMUs, in any
mix, stepped with fmpy; a Model Exchange FMU among them is integrated by the master with the
solver given for its component (``solvers``, :mod:`.model_exchange`) and stepped as the others.

:class:`Master` loads and checks the system (:mod:`.wiring`, :mod:`.pymodules`),
instantiates the FMUs (:mod:`.instance`), binds parameters, initialises consistently
(initial outputs exchanged in dependency order, not zeros), then steps on an exact grid
``t_m = t0 + m * h_micro`` (never accumulated). Multi-rate: component i communicates every
``macro_step / divisor_i``; at a communication point only the components due there
exchange and step, the others hold their outputs (zero-order hold). The transfers of each
micro step are compiled by :mod:`.plan` (``gauss-seidel`` or ``jacobi``). Recording is
apart from stepping: a recorder object receives the rows.

Errors: a :class:`MasterError` names the component, the time and the FMU's own log
message (``kind``: ``"status"`` an FMI call returned fmi2Discard/fmi2Error/fmi2Fatal,
``"non-finite"`` an output read as NaN or Inf, ``"timeout"`` a step overran the per-step
timeout, see :mod:`.aborts`); every instance is terminated and freed whatever happens,
except one that returned fmi2Fatal (see :meth:`Instance.free`). The life cycle of every
instance is kept in :attr:`Master.lifecycle`.

State: :meth:`Master.get_state` serializes every FMU's state with the master's step index;
:meth:`Master.set_state` restores it into freshly initialized instances, so a run paused
and resumed equals one run.

FMI 3.0's fmi3DoStep outputs (:meth:`Master._step_flags`): terminateSimulation ends the run
cleanly at the end of that FMU's step (:attr:`Master.terminated`); earlyReturn and
eventHandlingNeeded are refused (the master instantiates FMI 3.0 FMUs without early return
and without event mode).
"""
from __future__ import annotations

import base64
import json
import math
import shutil
import tempfile
from pathlib import Path

from fmpy.fmi2 import fmi2Error, fmi2Fatal, fmi2Warning

from ..errors import InputError, SimulationError
from ..ssp.archive import SystemFileError, Unpacked
from ..ssp.ssd import SystemSpec
from ..ssp.wiring import check_system, load_models, recorded_columns
from . import compiled, pymodules
from .aborts import PENDING, Abort, Alarm, StepTimeout, shield, stepping, take_pending
from .clocks import clock_problems, make_schedule
from .instance import Instance, Logger, open_instance, status_error, status_name
from .model_exchange import open_model_exchange
from .plan import Plans, exchanges

#: the stepping loops of :meth:`Master.run`: the compiled one where it can step the system
#: (:mod:`.compiled`), else Python; or Python, the reference path
LOOPS = ("auto", "python")


class MasterError(SimulationError):
    """The simulation failed; ``component`` and ``time`` say where and when, ``kind`` how
    (``"status"``, ``"non-finite"``, ``"timeout"``)."""

    def __init__(self, message, component=None, time=None, kind="status"):
        super().__init__(message)
        self.component = component
        self.time = time
        self.kind = kind


class StateError(InputError):
    """A saved master state that does not fit this system (bad input)."""


class Master:
    """Run an SSP system (see module docstring). Use as a context manager or call close().
    ``unpacked``: where the FMUs are extracted, shared by several masters of one run (None:
    a folder of this master's own, removed at close)."""

    def __init__(self, spec: SystemSpec, overrides: dict[str, dict[str, object]] | None = None,
                 algorithm: str | None = None, unpacked: Unpacked | None = None,
                 step_timeout: float | None = None, logger: Logger | None = None,
                 solvers: dict | None = None, loop: str = "auto"):
        self.spec = spec
        if loop not in LOOPS:
            raise SystemFileError(f"unknown stepping loop {loop!r} ({' or '.join(LOOPS)})")
        #: the stepping loop asked for: "auto" (compiled where it can), "python"
        self.loop = loop
        #: the loop the last run stepped in ("compiled", "python"; None before a run) and,
        #: for "python" under "auto", why the compiled one could not
        self.stepping: str | None = None
        self.stepping_note: str | None = None
        #: component -> the solver the master integrates its Model Exchange FMU with
        #: (:class:`~orchestration.scenario.swaps.Solver`); the others are co-simulation
        self.solvers = dict(solvers or {})
        if step_timeout is not None and not (math.isfinite(step_timeout) and step_timeout >= 0):
            raise SystemFileError(f"step timeout {step_timeout!r} s must be >= 0 (0: none)")
        #: wall-clock seconds allowed per macro step and per initialization call (None/0: none)
        self.step_timeout = step_timeout or None
        self.algorithm = algorithm or spec.algorithm
        if self.algorithm not in ("gauss-seidel", "jacobi"):
            raise SystemFileError(f"unknown algorithm {self.algorithm!r} (gauss-seidel or jacobi)")
        self.overrides = overrides or {}
        self.models = load_models(spec)
        problems = check_system(spec, self.models, self.overrides) + pymodules.collisions(
            {c.name: self.models[c.name].path for c in spec.components})
        problems += self._solver_problems()
        for c in spec.components:
            problems += clock_problems(c.name, self.models[c.name], c.name in self.solvers)
        for cname, params in self.overrides.items():
            if cname not in self.models:
                problems.append(f"scenario sets parameters of unknown component {cname!r}")
                continue
            for p in params:
                v = self.models[cname].vars.get(p)
                if v is None or v.causality not in ("parameter", "input"):
                    problems.append(f"scenario sets {cname}.{p}: {cname} has no parameter {p!r}")
        if problems:
            raise SystemFileError("the system is not fit to run:\n  " + "\n  ".join(problems))
        self.instances: dict[str, Instance] = {}
        # made when the FMUs are instantiated (initialize): fmpy's logger proxy (its C shim,
        # CATIA-Systems/FMPy#116) keeps one callback per process, so the newest Logger
        # receives every FMU's messages
        self.logger = logger
        self._own_unpacked = unpacked is None
        self.unpacked = unpacked or Unpacked(Path(tempfile.mkdtemp(prefix="deburr_run_")))
        self.N = 1
        for c in spec.components:
            self.N = self.N * c.step_divisor // math.gcd(self.N, c.step_divisor)
        self.h_micro = spec.macro_step / self.N
        self.every = {c.name: self.N // c.step_divisor for c in spec.components}
        self.h = {c.name: spec.macro_step / c.step_divisor for c in spec.components}
        self.exchanges = exchanges(spec, self.models)
        self.columns = recorded_columns(spec, self.models, self.overrides)
        self._record_vrs = {}
        for cname, _, vr in self.columns:
            self._record_vrs.setdefault(cname, []).append(vr)
        self._record_len = [len(v) for v in self._record_vrs.values()]
        self._names = {c: {v.key: v.name for v in m.vars.values() if v.type == "Real"}
                       for c, m in self.models.items()}
        #: life cycle of every instance (instantiated, terminated, freed, ...), kept after close
        self.lifecycle: dict[str, list[str]] = {}
        self.t = spec.start_time
        self.m = 0
        #: (component, time) where an FMU asked to end the simulation (FMI 3.0's
        #: terminateSimulation): the run stopped there; None: it did not
        self.terminated: tuple[str, float] | None = None
        self._stop_m: int | None = None
        #: the stepping loop's transfer plans (made afresh after initialization or a restore)
        self._plans: Plans | None = None
        #: (component, instance) of the FMUs with input clocks (:mod:`.clocks`)
        self._clocked: list[tuple[str, Instance]] = []

    def _solver_problems(self) -> list[str]:
        """A Model Exchange FMU needs a solver, a co-simulation one takes none."""
        out = []
        for c in self.spec.components:
            md = self.models[c.name].md
            name = Path(self.models[c.name].path).name
            if c.name in self.solvers and md.modelExchange is None:
                out.append(f"{c.name}: {name} is not a Model Exchange FMU: it takes no solver "
                           f"(give its path alone: [components] {c.name} = \"{name}\")")
            elif c.name not in self.solvers and md.coSimulation is None:
                out.append(f"{name} is Model Exchange only: the master integrates it with the "
                           f"solver its role names, e.g. [components] {c.name} = "
                           f"{{fmu = \"{name}\", solver = \"rk4\", substeps = 4}}")
        return out

    # ------------------------------------------------------------------ lifecycle
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        """Terminate and free every instance, whatever happened before. An interruption
        arriving meanwhile waits until all are freed, then is raised."""
        with shield():
            for name, inst in self.instances.items():
                inst.free()
                self.lifecycle[name] = list(inst.events)
            if self._own_unpacked:
                shutil.rmtree(self.unpacked.root, ignore_errors=True)

    def _fail(self, cname, what, exc, t):
        """Turn a failed FMI call into the error to raise: the pending interruption or
        timeout a signal handler raised inside the FMU, else a MasterError with the FMU's
        own message and the status it returned."""
        pending = take_pending()
        status = getattr(exc, "status", None)
        inst = self.instances.get(cname)
        if inst is not None and status == fmi2Fatal:
            inst.fatal = True
        if inst is not None and status == fmi2Error:
            inst.failed = True
        if isinstance(pending, StepTimeout):
            raise MasterError(f"{cname} did not finish {what} within the step timeout of "
                              f"{pending.seconds:g} s at t = {t:.9g} s: stopped", cname, t,
                              kind="timeout") from None
        if pending is not None:
            raise pending from None
        label = status_name(status, inst.version if inst is not None else "2.0")
        msg = self.logger.last(cname) or str(exc) or type(exc).__name__
        raise MasterError(f"{cname} failed in {what} at t = {t:.9g} s"
                          + (f" ({label})" if label else "") + f": {msg}", cname, t) from None

    def _overran(self, t):
        """The macro step from ``t`` took longer than the step timeout (seen after it)."""
        raise MasterError(f"the macro step from t = {t:.9g} s did not finish within the step "
                          f"timeout of {self.step_timeout:g} s: stopped", None, t,
                          kind="timeout")

    def _nonfinite(self, cname, vrs, vals, t):
        if PENDING:         # a timeout or interruption inside the FMU made its outputs NaN
            self._fail(cname, "getReal", None, t)
        names = self._names[cname]
        bad = [f"{names.get(vr, vr)} = {v!r}" for vr, v in zip(vrs, vals) if not math.isfinite(v)]
        raise MasterError(f"{cname} returned a non-finite output at t = {t:.9g} s: "
                          + ", ".join(bad), cname, t, kind="non-finite")

    def _guarded(self, cname, what, t, fn, *args, alarm=None):
        """One guarded FMI call (initialization phase: each call armed on its own)."""
        n0 = len(self.logger.messages)
        try:
            if alarm is not None:
                alarm.arm()
            out = fn(*args)
        except Abort:
            raise
        except Exception as exc:  # noqa: BLE001
            self._fail(cname, what, exc, t)
        finally:
            if alarm is not None:
                alarm.disarm()
        # our pythonfmu slaves never raise (an escaping exception corrupts pythonfmu's
        # reference counts): they report an initialization failure at error level
        errors = [m for inst, st, m in self.logger.messages[n0:] if inst == cname and st >= fmi2Error]
        if errors:
            raise MasterError(f"{cname} failed in {what} at t = {t:.9g} s: {errors[0]}", cname, t)
        return out

    def initialize(self):
        """Instantiate, bind parameters, initialise with a consistent exchange."""
        t0 = self.spec.start_time
        if self.logger is None:
            self.logger = Logger()
        with Alarm(self.step_timeout) as alarm:
            try:
                self._initialize(t0, alarm)
            except StepTimeout as exc:
                take_pending()
                raise MasterError(f"initialization did not finish within the step timeout of "
                                  f"{exc.seconds:g} s at t = {t0:.9g} s: stopped", None, t0,
                                  kind="timeout") from None
            except Abort:
                take_pending()
                raise
        self.t, self.m = t0, 0

    def _initialize(self, t0, alarm):
        for c in self.spec.components:
            info = self.models[c.name]
            unzip = self.unpacked.folder(info.path, "FMU", c.name)
            solver = self.solvers.get(c.name)
            if solver is None:
                inst = self._guarded(c.name, "instantiate", t0, open_instance, c.name, info,
                                     unzip, self.logger, alarm=alarm)
            else:
                inst = self._guarded(c.name, "instantiate", t0, open_model_exchange, c.name,
                                     info, unzip, self.logger, solver, alarm=alarm)
            self.instances[c.name] = inst
            pymodules.loaded(c.name, info.path)
        for c in self.spec.components:
            inst = self.instances[c.name]
            values = dict(c.parameters)
            values.update(self.overrides.get(c.name, {}))
            self._guarded(c.name, "setupExperiment", t0, inst.setup_experiment, t0, alarm=alarm)
            self._guarded(c.name, "initialization (parameters)", t0, inst.set_values, values,
                          alarm=alarm)
            self._guarded(c.name, "enterInitializationMode", t0, inst.enter_initialization_mode,
                          alarm=alarm)
            if inst.event_mode_used:
                self._read_clocks(c.name, inst, t0, alarm)
        alarm.arm()
        self._initial_exchange(t0)
        alarm.disarm()
        for name, inst in self.instances.items():
            self._guarded(name, "exitInitializationMode", t0, inst.exit_initialization_mode,
                          alarm=alarm)
        self._program()               # the stepping loop's plans, laid out before it runs

    def _read_clocks(self, name: str, inst: Instance, t0: float, alarm):
        """The schedule of an FMU's input clocks, read in initialization mode."""
        intervals, shifts = self._guarded(name, "fmi3GetIntervalDecimal", t0, inst.clock_timing,
                                          alarm=alarm)
        try:
            inst.schedule = make_schedule(name, self.models[name], intervals, shifts,
                                          self.h[name])
        except ValueError as exc:
            raise MasterError(str(exc), name, t0) from None
        self._clocked.append((name, inst))

    def _activate(self, m: int, t: float):
        """At micro step ``m``: Event Mode for every clocked FMU whose clocks are due at
        this communication point of its own, and their activation (:mod:`.clocks`)."""
        changes = self._plans.changes
        for name, inst in self._clocked:
            every = self.every[name]
            due = inst.schedule.due(m // every) if m % every == 0 else None
            if due:
                try:
                    inst.activate(due)
                except Exception as exc:  # noqa: BLE001
                    self._fail(name, "fmi3SetClock", exc, t)
                changes[name] += 1          # its outputs are those of the activation

    def _end_events(self, m: int, t: float):
        """Leave Event Mode (the discrete states updated) before the FMUs step; an FMU
        asking to end the simulation there ends it as fmi3DoStep's terminateSimulation."""
        for name, inst in self._clocked:
            if not inst.in_event:
                continue
            try:
                terminate = inst.end_event()
            except Exception as exc:  # noqa: BLE001
                self._fail(name, "fmi3UpdateDiscreteStates", exc, t)
            if terminate and self._stop_m is None:
                self._stop_m = m
                self.terminated = (name, t)

    def _initial_exchange(self, t0: float):
        """Exchange in dependency order until the initial values are consistent: in
        initialization mode a sampled FMU's outputs follow its inputs (the trajectory's
        r_td(0) = r_tc(0) from the tool's position), which ModelStructure does not say."""
        previous = None
        for _ in range(len(self.instances) + 2):
            self._exchange(set(self.instances), gauss_seidel=True, t=t0)
            now = self.sample()
            if now == previous:
                return
            previous = now
        raise MasterError("initialization did not reach consistent values: the initial "
                          "outputs keep changing when exchanged", None, t0)

    def _make_plans(self):
        """Start the stepping loop's plans afresh (each phase's made on first use)."""
        self._plans = Plans(self.models, self.exchanges,
                            {n: inst.calls() for n, inst in self.instances.items()},
                            self.every, self.h, self._record_vrs,
                            self.algorithm == "gauss-seidel")

    def _transfer(self, actions, t: float):
        """Carry out a plan's reads and sets. A read is skipped when its source has neither
        stepped nor had an input set since this read last ran: its outputs are then the
        same (FMI 2.0: outputs change only through doStep or inputs), and so are the values
        in the buffers it fills; a set is skipped when none of its sources was read anew."""
        changes = self._plans.changes
        isfinite = math.isfinite
        for is_read, a, fn in actions:
            if is_read:
                n_src = changes[a.src]
                if a.seen == n_src:
                    continue
                try:
                    status = fn(*a.args)
                    if status > fmi2Warning:
                        raise status_error("fmi2GetReal", status)
                except Exception as exc:  # noqa: BLE001
                    self._fail(a.src, "getReal", exc, t)
                vals = a.buf[:]
                # the sum is finite if every value is (it may overflow: then look at each)
                if not isfinite(sum(vals)) and not all(map(isfinite, vals)):
                    self._nonfinite(a.src, a.vrs, vals, t)
                a.seen, a.vals = n_src, vals
                for st, i, j, k in a.runs:
                    st.buf[j:j + k] = vals[i:i + k]
                    st.dirty = True
            elif a.dirty:
                try:
                    status = fn(*a.args)
                    if status > fmi2Warning:
                        raise status_error("fmi2SetReal", status)
                except Exception as exc:  # noqa: BLE001
                    self._fail(a.dst, "setReal", exc, t)
                a.dirty = False
                changes[a.dst] += 1

    def _exchange(self, due: set[str], gauss_seidel: bool, t: float):
        inst = self.instances
        self._plans = None            # the stepping loop's transfer state starts afresh
        isfinite = math.isfinite
        def get(ex):
            try:
                vals = inst[ex.src].get_real(ex.src_vrs)
            except Exception as exc:  # noqa: BLE001
                self._fail(ex.src, "getReal", exc, t)
            if not all(map(isfinite, vals)):
                self._nonfinite(ex.src, ex.src_vrs, vals, t)
            return vals

        def put(ex, vals):
            try:
                inst[ex.dst].set_real(ex.dst_vrs, vals)
            except Exception as exc:  # noqa: BLE001
                self._fail(ex.dst, "setReal", exc, t)

        if gauss_seidel:          # each input from the outputs as they are now
            for ex in self.exchanges:
                if ex.dst in due:
                    put(ex, get(ex))
        else:                     # every input from the outputs before the exchange
            for ex, vals in [(ex, get(ex)) for ex in self.exchanges if ex.dst in due]:
                put(ex, vals)

    def sample(self) -> list[float]:
        """Current values of every recorded output (same order as ``columns``); a
        non-finite value is a failure (the row is not recorded)."""
        row = []
        for cname, vrs in self._record_vrs.items():
            try:
                vals = self.instances[cname].get_real(vrs)
            except Exception as exc:  # noqa: BLE001
                self._fail(cname, "getReal", exc, self.t)
            if not all(map(math.isfinite, vals)):
                self._nonfinite(cname, vrs, vals, self.t)
            row.extend(vals)
        return row

    def get_parameter(self, component: str, name: str) -> float:
        """Current value of a Real variable of a component."""
        var = self.models[component].vars[name]
        return self.instances[component].get_real([var.key])[0]

    def time_at(self, m: int) -> float:
        return self.spec.start_time + m * self.h_micro

    def advance(self, record=None):
        """One micro step from t_m: exchange among the due components, optionally hand the
        values at t_m to ``record(t, row)``, then step the due components."""
        m, t = self.m, self.time_at(self.m)
        if self._plans is None:
            self._make_plans()
        actions, steps, rows = self._plans.for_phase(m % self.N, record is not None)
        if self._clocked:
            self._activate(m, t)
        self._transfer(actions, t)
        if record is not None:
            if rows is None:
                record(t, self.sample())
            else:
                row = []
                for r, k in zip(rows, self._record_len):
                    row += r.vals[:k]
                record(t, row)
        if self._clocked:
            self._end_events(m, t)
            if self._stop_m == m:
                return                      # a clocked FMU ended the simulation at t
        changes = self._plans.changes
        for name, component, h, fn, real, no_prior, extra, flags in steps:
            changes[name] += 1
            try:
                status = fn(component, real(t), h, no_prior, *extra)
                if status > fmi2Warning:
                    raise status_error("fmi2DoStep", status)
            except Exception as exc:  # noqa: BLE001
                self._fail(name, "doStep", exc, t)
            if flags is not None and (flags[0].value or flags[1].value or flags[2].value):
                self._step_flags(name, flags, t, m)
        self.m = m + 1
        self.t = self.time_at(self.m)

    def _step_flags(self, name: str, flags, t: float, m: int):
        """What an FMI 3.0 FMU's fmi3DoStep said besides its status (eventHandlingNeeded,
        terminateSimulation, earlyReturn, lastSuccessfulTime): an early return and a need
        of event handling stop the run with a MasterError; a request to terminate ends the
        run at the end of this FMU's step (:attr:`terminated`)."""
        event, terminate, early, last = (f.value for f in flags)
        if early:
            raise MasterError(f"{name} returned early from fmi3DoStep at t = {t:.9g} s "
                              f"(lastSuccessfulTime = {last:.9g} s): the master does not "
                              "support early return (it instantiates FMI 3.0 FMUs with "
                              "earlyReturnAllowed = false)", name, t)
        if event:
            why = ("the master enters its Event Mode only at the activations of its periodic "
                   "input clocks, and cannot handle other events"
                   if self.instances[name].event_mode_used else
                   "the master steps co-simulation FMUs without event mode (eventModeUsed = "
                   "false) but at their input clocks' activations, and cannot handle events")
            raise MasterError(f"{name} needs event handling after fmi3DoStep at t = {t:.9g} s "
                              f"(eventHandlingNeeded): {why}", name, t)
        if terminate and self._stop_m is None:
            self._stop_m = m + self.every[name]
            self.terminated = (name, self.time_at(self._stop_m))

    def run(self, stop_time: float, recorder=None, output_every: int | None = None,
            progress=None):
        """Step to ``stop_time`` (a multiple of the micro step), handing rows to
        ``recorder.sample(t, row)`` every ``output_every`` micro steps (default: each
        macro step) and at the stop time. With ``step_timeout``, a macro step that takes
        longer stops the run with a MasterError (kind ``"timeout"``)."""
        n_total = round((stop_time - self.spec.start_time) / self.h_micro)
        if n_total < self.m or not math.isclose(self.time_at(n_total), stop_time,
                                                 rel_tol=1e-12, abs_tol=1e-12):
            raise SystemFileError(f"stop time {stop_time!r} s is not a multiple of the "
                                  f"communication step {self.h_micro!r} s after the start")
        every = output_every or self.N
        rec = recorder.sample if recorder is not None else None
        N = self.N
        pending = PENDING
        program = self._program()
        with Alarm(self.step_timeout) as alarm, stepping():
            try:
                if program is not None:
                    compiled.run(self, program, n_total, recorder, every, progress, alarm)
                    return
                while self.m < n_total:
                    if self._stop_m is not None and self.m >= self._stop_m:
                        break                   # an FMU asked to end the simulation
                    if pending:                 # an interruption requested (interrupt_handlers)
                        raise take_pending()
                    if self.m % N == 0:
                        alarm.arm()
                    self.advance(rec if (rec is not None and self.m % every == 0) else None)
                    if progress is not None and self.m % N == 0:
                        progress(self.m / n_total)
                if rec is not None:
                    self.sync()
                    rec(self.t, self.sample())
            except StepTimeout as exc:      # raised in the master's own code, not in an FMU
                take_pending()
                raise MasterError(f"the macro step from t = {self.t:.9g} s did not finish "
                                  f"within the step timeout of {exc.seconds:g} s: stopped",
                                  None, self.t, kind="timeout") from None
            except Abort:
                take_pending()
                raise

    def _program(self):
        """The compiled loop's program of the current plans (:mod:`.compiled`), or None
        (``loop = "python"``, or why it cannot step these FMUs in :attr:`stepping_note`).
        Plans whose FMI functions are no longer those to call (a call logger set or a
        function replaced since they were made) are made afresh."""
        if self._plans is not None and not all(
                getattr(self._plans.calls[n], "current", lambda fmu: True)(inst.fmu)
                for n, inst in self.instances.items()):
            self._plans = None
        if self._plans is None:
            self._make_plans()
        if self.loop == "python":
            self.stepping, self.stepping_note = "python", None
            return None
        program = self._plans.program
        if program is None:
            why = compiled.unsupported(self)
            if why is not None:
                self.stepping, self.stepping_note = "python", why
                return None
            program = self._plans.program = compiled.Program(compiled.library()[0], self)
        self.stepping, self.stepping_note = "compiled", None
        return program

    def sync(self):
        """Exchange at the current point without stepping, so that direct-feedthrough
        outputs are those of the current instant (what the next step will also see)."""
        if self._plans is None:
            self._make_plans()
        if self._clocked:
            self._activate(self.m, self.t)
        self._transfer(self._plans.for_phase(self.m % self.N, False).actions, self.t)

    # ------------------------------------------------------------------ state
    STATE_FORMAT = "deburr-master-state/1"

    def check_state_support(self) -> None:
        """Raise StateError unless every FMU can get, set and serialize its state."""
        for name, m in self.models.items():
            # a Model Exchange FMU the master integrates: its own capabilities, and the
            # integration's state beside its FMU state (orchestration/master/model_exchange.py)
            cs = m.md.modelExchange if name in self.solvers else m.md.coSimulation
            if not (cs.canGetAndSetFMUstate and cs.canSerializeFMUstate):
                flags = "canGetAndSetFMUstate / canSerializeFMUstate" if m.fmi_version == "2.0" \
                    else "canGetAndSetFMUState / canSerializeFMUState"
                raise StateError(f"component {name} cannot save its state: its FMU declares "
                                 f"{flags} false")

    def get_state(self) -> bytes:
        """The state of the whole co-simulation at the current point: every FMU's
        serialized FMU state (fmi2GetFMUstate + fmi2SerializeFMUstate) and the master's
        step index, as JSON bytes. :meth:`set_state` on a fresh, initialized master of the
        same system continues from here exactly."""
        self.check_state_support()
        comps = {}
        for name, inst in self.instances.items():
            data = self._guarded(name, "getFMUstate + serializeFMUstate", self.t,
                                 inst.save_state)
            comps[name] = {"guid": inst.info.md.guid, "state": base64.b64encode(data).decode()}
        return json.dumps({"format": self.STATE_FORMAT, "system": self.spec.name,
                           "start_time": self.spec.start_time, "h_micro": self.h_micro,
                           "algorithm": self.algorithm, "m": self.m, "time": self.t,
                           "components": comps}, indent=1).encode()

    def set_state(self, blob: bytes) -> None:
        """Restore a state from :meth:`get_state` into this master's instances (after
        :meth:`initialize`); then :meth:`run` continues from the saved point."""
        try:
            st = json.loads(blob)
            ok = st.get("format") == self.STATE_FORMAT
        except (ValueError, AttributeError, UnicodeDecodeError):
            ok = False
        if not ok:
            raise StateError("not a saved master state (format "
                             f"{self.STATE_FORMAT!r} expected)")
        if set(st["components"]) != set(self.instances):
            raise StateError(f"the saved state is of components {sorted(st['components'])}, "
                             f"this system has {sorted(self.instances)}")
        for k, mine in (("start_time", self.spec.start_time), ("h_micro", self.h_micro),
                        ("algorithm", self.algorithm)):
            if st[k] != mine:
                raise StateError(f"the saved state has {k} = {st[k]!r}, this system {mine!r}")
        for name, inst in self.instances.items():
            c = st["components"][name]
            if c["guid"] != inst.info.md.guid:
                raise StateError(f"the saved state of {name} is of another FMU (guid "
                                 f"{c['guid']}, this one {inst.info.md.guid})")
            data = base64.b64decode(c["state"])
            self._guarded(name, "deSerializeFMUstate + setFMUstate", st["time"],
                          inst.restore_state, data)
        self._plans = None            # restored states: every transfer is made afresh
        self.m = int(st["m"])
        self.t = self.time_at(self.m)
