"""A Model Exchange FMU in a role: the master integrates its continuous states between
communication points, so that it looks like a co-simulation instance (``do_step(t, h)``
integrates from t to t + h with the inputs held, as a co-simulation FMU sees them).

Solvers (:class:`orchestration.scenario.swaps.Solver`): ``rk4``, the classical Runge-Kutta
method with a fixed number of substeps per communication step (the co-simulation plant's own
scheme: the same substep times, stage states and combination), and scipy's error-controlled
``RK45``, ``DOP853``, ``Radau``, ``BDF``, ``LSODA`` (``rtol``, ``atol``, ``max_step``),
restarted at each communication point (the inputs jump there).

Events, as FMI 2.0 (section 3.1) and FMI 3.0 (section 3.1) define them:

* time events: the integration stops at ``nextEventTime`` (from the last event iteration);
* state events: after each accepted integrator step the event indicators are read; one
  going from > 0 to <= 0 or from < 0 to >= 0 (FMI 3.0's definition) brackets an event, located by bisection (rk4: the substep taken
  again with a shorter step; variable step: the solver's dense output) to ``event_tol`` s;
  the integration goes on from the bracket's right end, where the indicator has changed;
* step events: ``completedIntegratorStep`` after each accepted step, its ``enterEventMode``;
* event iteration: event mode, ``newDiscreteStates`` / ``updateDiscreteStates`` until no
  ``newDiscreteStatesNeeded``, then continuous-time mode; ``valuesOfContinuousStatesChanged``
  re-reads the states;
* ``terminateSimulation`` from either ends the run at the end of that communication step
  (the master's :attr:`~.master.Master.terminated`, as an FMI 3.0 co-simulation FMU's).
"""
from __future__ import annotations

import ctypes
import json
import math
import os
from pathlib import Path

import numpy as np
from fmpy.fmi2 import FMU2Model
from fmpy.fmi3 import FMU3Model

from ..scenario.swaps import Solver
from ..ssp.wiring import ModelInfo
from .instance import Batch, Calls3, Instance, Instance2, Instance3, Logger, StepCall

#: classical RK4 weights, in the co-simulation plant's order (fmus/plant/native/model.c)
RK4_B = (1.0 / 6.0, 2.0 / 6.0, 2.0 / 6.0, 1.0 / 6.0)

#: largest number of event iterations at one time instant before the run is stopped
MAX_EVENT_ITERATIONS = 100


class ModelExchangeError(RuntimeError):
    """The integration of a Model Exchange FMU failed (a solver error, events without end)."""


class CallsME:
    """The stepping loop's batched calls of a Model Exchange instance: the plain per-call
    path (its FMI functions through fmpy), in the batches' shapes (:class:`.instance.Batch`,
    :class:`.instance.StepCall`)."""

    def __init__(self, inst: "_ModelExchange"):
        self.inst = inst
        if inst.version == "3.0":
            self._layout = Calls3.__new__(Calls3)
            self._layout._sizes = inst.info.sizes
            self._layout._float32 = {v.vr for v in inst.info.vars.values()
                                     if v.fmi_type == "Float32"}
        else:
            self._layout = None

    def layout(self, keys) -> list:
        return list(keys) if self._layout is None else self._layout.layout(keys)

    def read(self, keys) -> Batch:
        slots = self.layout(keys)
        buf = (ctypes.c_double * len(slots))()
        inst = self.inst

        def get():
            buf[:] = inst.get_real(slots)
            return 0
        return Batch(get, (), buf, slots)

    def write(self, keys) -> Batch:
        slots = self.layout(keys)
        buf = (ctypes.c_double * len(slots))()
        inst = self.inst

        def put():
            inst.set_real(slots, list(buf))
            return 0
        return Batch(put, (), buf, slots)

    def step(self, h: float) -> StepCall:
        flags = (ctypes.c_bool(), ctypes.c_bool(), ctypes.c_bool(), ctypes.c_double())
        inst = self.inst

        def do_step(component, t, h, no_prior):
            inst.do_step(t, h)
            flags[1].value = inst.terminate_requested
            return 0
        return StepCall(None, h, do_step, float, True, (), flags)


class _ModelExchange:
    """What the FMI 2.0 and FMI 3.0 Model Exchange instances share: the integration."""

    version = ""
    solver: Solver
    fmu: object

    def _setup_me(self, solver: Solver):
        md = self.info.md
        self.solver = solver
        self.nx = len(md.derivatives)
        self.nz = int(md.numberOfEventIndicators or 0)
        self.x = np.zeros(self.nx)
        self.dx = np.zeros(self.nx)
        self.z = np.zeros(self.nz)
        self._px = self.x.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        self._pdx = self.dx.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        self._pz = self.z.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        self.time = 0.0
        self.next_event: float | None = None
        self.terminate_requested = False
        #: what happened: (time, kind) with kind "time", "state", "step"
        self.event_log: list[tuple[float, str]] = []

    def _load_me(self, cls, unzipdir: Path):
        md = self.info.md
        cwd = os.getcwd()
        try:
            self.fmu = cls(guid=md.guid, unzipDirectory=str(unzipdir),
                           modelIdentifier=md.modelExchange.modelIdentifier,
                           instanceName=self.name)
        finally:
            if os.getcwd() != cwd:
                os.chdir(cwd)

    def calls(self) -> CallsME:
        return CallsME(self)

    # ------------------------------------------------------------ the model as a function
    def _derivatives(self, t: float, y) -> np.ndarray:
        self.x[:] = y
        self.fmu.setTime(t)
        self.fmu.setContinuousStates(self._px, self.nx)
        self._get_derivatives()
        return self.dx.copy()

    def _at(self, t: float, y):
        """The FMU at time t with the states y; its event indicators read (a copy)."""
        self.x[:] = y
        self.fmu.setTime(t)
        self.fmu.setContinuousStates(self._px, self.nx)
        if self.nz:
            self.fmu.getEventIndicators(self._pz, self.nz)
        return self.z.copy()

    def _read_states(self) -> np.ndarray:
        self.fmu.getContinuousStates(self._px, self.nx)
        return self.x.copy()

    def _indicators(self) -> np.ndarray:
        if self.nz:
            self.fmu.getEventIndicators(self._pz, self.nz)
        return self.z.copy()

    # ------------------------------------------------------------ events
    def _event_iteration(self):
        """Discrete-state updates at this instant until none is needed, then the continuous
        time mode again (FMI: from event mode)."""
        changed = False
        for _ in range(MAX_EVENT_ITERATIONS):
            needed, terminate, _nominals, values, defined, nxt = self._update_discrete()
            changed = changed or values
            if terminate:
                self.terminate_requested = True
            if not needed or terminate:
                break
        else:
            raise ModelExchangeError(f"event iteration at t = {self.time:.9g} s did not end "
                                     f"within {MAX_EVENT_ITERATIONS} iterations")
        self.next_event = nxt if defined else None
        self.fmu.enterContinuousTimeMode()
        return changed

    def _handle_event(self, kind: str, y):
        self.event_log.append((self.time, kind))
        self.fmu.enterEventMode()
        if self._event_iteration():
            y = self._read_states()
        return y

    # ------------------------------------------------------------ saved states
    def save_state(self) -> bytes:
        """The FMU's state (Get + Serialize FMU state, as a co-simulation instance) and what
        the integration holds beside it: the time reached, the states and event indicators
        there, the next time event and a termination asked for, as a JSON head (floats as
        ``repr``: exact) before the FMU's bytes. The solver itself is restarted at every
        communication point, so nothing of it outlives a step."""
        head = json.dumps({"time": self.time, "y": [float(v) for v in self._y],
                           "z": [float(v) for v in self._z], "next_event": self.next_event,
                           "terminate_requested": self.terminate_requested}).encode()
        return len(head).to_bytes(4, "little") + head + super().save_state()

    def restore_state(self, data: bytes):
        """The inverse of :meth:`save_state`."""
        n = int.from_bytes(data[:4], "little")
        try:
            head = json.loads(data[4:4 + n])
            y, z = np.array(head["y"], float), np.array(head["z"], float)
        except (ValueError, KeyError, TypeError):
            raise ModelExchangeError("not a saved state of a Model Exchange instance") \
                from None
        if len(y) != self.nx or len(z) != self.nz:
            raise ModelExchangeError(f"the saved state has {len(y)} continuous states and "
                                     f"{len(z)} event indicators, this FMU {self.nx} and "
                                     f"{self.nz}")
        super().restore_state(data[4 + n:])
        self.time, self._y, self._z = float(head["time"]), y, z
        self.next_event = head["next_event"]
        self.terminate_requested = bool(head["terminate_requested"])

    # ------------------------------------------------------------ initialization
    def _after_initialization(self):
        self.time = self._start_time_me
        self._event_iteration()
        self._y = self._read_states()
        self._z = self._indicators()

    # ------------------------------------------------------------ the step
    def do_step(self, t: float, h: float):
        """Integrate from t to t + h with the inputs held, handling every event met."""
        if self.terminate_requested:
            return
        t_end = t + h
        y = self._y
        self.time = t
        if self.solver.method == "rk4":
            n = self.solver.substeps
            hs = h / n
            grid = [t + j * hs for j in range(n)] + [t_end]
        else:
            grid, hs = [t, t_end], h
        self._z = self._at(t, y)        # the inputs may have changed the indicators
        j = 0
        while j < len(grid) - 1 and not self.terminate_requested:
            a, b = max(grid[j], self.time), grid[j + 1]
            # rk4: a whole substep is hs itself (the co-simulation plant's substep times)
            step = hs if self.solver.method == "rk4" and a == grid[j] else b - a
            if self.next_event is not None and a < self.next_event < b:
                b, step = self.next_event, self.next_event - a
            y, t_reached, kind = self._integrate(a, step, b, y)
            self.time = t_reached
            if kind is not None:
                y = self._handle_event(kind, y)
                self._z = self._at(self.time, y)
            if self.time >= grid[j + 1] or kind is None:
                j += 1
        self._y = y
        self._at(self.time, y)

    def _accepted(self, t: float, y, z_new) -> str | None:
        """After an accepted step to (t, y): completedIntegratorStep; the event it asks for."""
        enter, terminate = self.fmu.completedIntegratorStep()
        if terminate:
            self.terminate_requested = True
        if self.next_event is not None and t >= self.next_event:
            return "time"
        return "step" if enter else None

    def _crossed(self, z0, z1) -> bool:
        """A state event between indicators z0 and z1 (FMI 3.0, section 3.1.1): some
        indicator goes from > 0 to <= 0 or from < 0 to >= 0 (one leaving 0 is none)."""
        return bool(np.any(((z0 > 0) & (z1 <= 0)) | ((z0 < 0) & (z1 >= 0)))) \
            if self.nz else False

    def _locate(self, ta: float, tb: float, za, state_at):
        """Bisection of [ta, tb] where the indicators change between ta and tb: the right end
        of the final bracket (the indicator changed there) and its state."""
        yb = state_at(tb)
        tol = self.solver.event_tol
        while tb - ta > tol * max(1.0, abs(tb)):
            tm = ta + 0.5 * (tb - ta)
            if tm <= ta or tm >= tb:
                break
            ym = state_at(tm)
            zm = self._at(tm, ym)
            if self._crossed(za, zm):
                tb, yb = tm, ym
            else:
                ta, za = tm, zm
        return tb, yb

    def _integrate(self, a: float, step: float, b: float, y):
        """From a to b (an rk4 substep or a variable-step run up to b); stops at the first
        event. Returns (y, t reached, event kind or None)."""
        if b <= a:
            return y, a, ("time" if self.next_event is not None and a >= self.next_event
                          else None)
        if self.solver.method == "rk4":
            return self._rk4(a, step, b, y)
        return self._variable(a, b, y)

    def _rk4_step(self, t: float, y, hs: float):
        f = self._derivatives
        hh = 0.5 * hs
        b0, b1, b2, b3 = RK4_B
        k1 = f(t, y)
        k2 = f(t + hh, y + hh * k1)
        k3 = f(t + hh, y + hh * k2)
        k4 = f(t + hs, y + hs * k3)
        return y + hs * (b0 * k1 + b1 * k2 + b2 * k3 + b3 * k4)

    def _rk4(self, a: float, step: float, b: float, y):
        y1 = self._rk4_step(a, y, step)
        z1 = self._at(b, y1)
        if self._crossed(self._z, z1):
            te, ye = self._locate(a, b, self._z, lambda tm: self._rk4_step(a, y, tm - a))
            self._at(te, ye)
            self._accepted(te, ye, None)
            return ye, te, "state"
        self._z = z1
        kind = self._accepted(b, y1, z1)
        return y1, b, kind

    def _variable(self, a: float, b: float, y):
        from scipy.integrate import BDF, DOP853, LSODA, RK45, Radau
        cls = {"RK45": RK45, "DOP853": DOP853, "Radau": Radau, "BDF": BDF,
               "LSODA": LSODA}[self.solver.method]
        s = self.solver
        kw = {} if s.max_step is None else {"max_step": s.max_step}
        ode = cls(self._derivatives, a, y, b, rtol=s.rtol, atol=s.atol, **kw)
        while ode.status == "running":
            ta = ode.t
            msg = ode.step()
            if ode.status == "failed":
                raise ModelExchangeError(f"{s.method} failed at t = {ode.t:.9g} s: {msg}")
            z1 = self._at(ode.t, ode.y)
            if self._crossed(self._z, z1):
                dense = ode.dense_output()
                te, ye = self._locate(ta, ode.t, self._z, lambda tm: dense(tm))
                self._at(te, ye)
                self._accepted(te, ye, None)
                return np.array(ye), te, "state"
            self._z = z1
            kind = self._accepted(ode.t, ode.y, z1)
            if kind is not None or self.terminate_requested:
                return np.array(ode.y), ode.t, kind
        return np.array(ode.y), b, None


class InstanceME2(_ModelExchange, Instance2):
    """An FMI 2.0 Model Exchange FMU (fmpy's FMU2Model) integrated by the master."""

    def __init__(self, name: str, info: ModelInfo, unzipdir: Path, logger: Logger,
                 solver: Solver):
        Instance.__init__(self, name, info)
        self._setup_me(solver)
        self._load_me(FMU2Model, unzipdir)
        self.fmu.instantiate(callbacks=logger.callbacks, loggingOn=True)
        self.alive = True
        self.events.append("instantiated")

    def setup_experiment(self, start_time: float):
        self._start_time_me = start_time
        self.fmu.setupExperiment(startTime=start_time, stopTime=None)

    def exit_initialization_mode(self):
        self.fmu.exitInitializationMode()
        self.initialized = True
        self._after_initialization()

    def _update_discrete(self):
        return self.fmu.newDiscreteStates()

    def _get_derivatives(self):
        self.fmu.getDerivatives(self._pdx, self.nx)


class InstanceME3(_ModelExchange, Instance3):
    """An FMI 3.0 Model Exchange FMU (fmpy's FMU3Model) integrated by the master."""

    def __init__(self, name: str, info: ModelInfo, unzipdir: Path, logger: Logger,
                 solver: Solver):
        Instance.__init__(self, name, info)
        self._setup_me(solver)
        self._load_me(FMU3Model, unzipdir)
        self._start_time = 0.0
        self._by_vr = {v.vr: v for v in info.vars.values()}
        self._sizes = info.sizes
        self.fmu.instantiate(loggingOn=True, logMessage=logger.fmi3_logger(name))
        self.alive = True
        self.events.append("instantiated")

    def setup_experiment(self, start_time: float):
        self._start_time = self._start_time_me = start_time

    def exit_initialization_mode(self):
        self.fmu.exitInitializationMode()
        self.initialized = True
        self._after_initialization()

    def _update_discrete(self):
        return self.fmu.updateDiscreteStates()

    def _get_derivatives(self):
        self.fmu.getContinuousStateDerivatives(self._pdx, self.nx)


def open_model_exchange(name: str, info: ModelInfo, unzipdir: Path, logger: Logger,
                        solver: Solver) -> Instance:
    """Load and instantiate the Model Exchange FMU of component ``name`` in its FMI version,
    to be integrated with ``solver``."""
    cls = InstanceME3 if info.fmi_version == "3.0" else InstanceME2
    return cls(name, info, unzipdir, logger, solver)
