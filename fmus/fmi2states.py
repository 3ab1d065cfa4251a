"""The FMI 2.0 co-simulation state machine of a pythonfmu slave (the component slaves and the
system FMU), as the native FMUs' layer keeps it (fmus/native/fmi2.c).

pythonfmu 0.7.0 calls the slave's methods by name (``do_step``, ``get_real``, ...); a class
deriving from :class:`Fmi2States` has each of those it defines wrapped once, at class
creation, by the check of the standard's table (FMI 2.0, section 4.2.4: :data:`ALLOWED`) and
of the arguments the standard rules out. A call refused is logged at error level (to the host
whatever its loggingOn, fmus/hostlog.py) and answered with the strongest status pythonfmu
lets a slave give: fmi2Discard from ``fmi2DoStep`` (the slave returns False), fmi2Fatal from
every other function (the slave raises; pythonfmu has no way to fmi2Error). The instance is
then in the state error, in which the standard allows what it allows after fmi2Error: the
getters, the FMU state, fmi2Reset and fmi2FreeInstance.

pythonfmu releases the slave, its log queue and its class once more after a Python exception
than it took them (``handle_py_exception`` calls ``cleanPyObject``, and ``~PySlaveInstance``
calls it again: PySlaveInstance.cpp), so that fmi2FreeInstance after fmi2Fatal, or the next
fmi2Instantiate, used freed memory. Before each refusal the slave takes one reference to
each of the three that nobody owns (:func:`_take_the_extra_release`): pythonfmu's extra
release spends it. Done for an FMU built with pythonfmu 0.7.0 only, whose binary is known to
do so (docs/pythonfmu.md).
"""
from __future__ import annotations

import ctypes
import json
import math
from enum import IntFlag

from pythonfmu import Boolean, Integer, Real, String
from pythonfmu.enums import Fmi2Causality, Fmi2Status, Fmi2Variability

from .hostlog import missing_callbacks, silence

#: the pythonfmu release whose binary releases a refused slave twice
RELEASES_TWICE = "0.7.0"


class State(IntFlag):
    """The states of FMI 2.0 co-simulation a pythonfmu slave can be in (stepInProgress and
    stepCanceled are never entered: steps are synchronous), one bit each."""
    INSTANTIATED = 1
    INITIALIZATION_MODE = 2
    STEP_COMPLETE = 4
    STEP_FAILED = 8
    TERMINATED = 16
    ERROR = 32


I, M, C, F, TE, E = State
#: the standard's names of the states, for the messages
NAMES = {I: "instantiated", M: "initializationMode", C: "stepComplete", F: "stepFailed",
         TE: "terminated", E: "error"}
_READABLE = M | C | F | TE | E
_AT_REST = I | M | C | F | TE | E
_SETTABLE = I | M | C

#: hook (the slave method pythonfmu calls) -> (its FMI function, the states it is allowed
#: in: FMI 2.0, section 4.2.4)
ALLOWED: dict[str, tuple[str, State]] = {
    "setup_experiment": ("fmi2SetupExperiment", I),
    "enter_initialization_mode": ("fmi2EnterInitializationMode", I),
    "exit_initialization_mode": ("fmi2ExitInitializationMode", M),
    "do_step": ("fmi2DoStep", C),
    "terminate": ("fmi2Terminate", C | F),
    "get_real": ("fmi2GetReal", _READABLE),
    "get_integer": ("fmi2GetInteger", _READABLE),
    "get_boolean": ("fmi2GetBoolean", _READABLE),
    "get_string": ("fmi2GetString", _READABLE),
    "set_real": ("fmi2SetReal", _SETTABLE),
    "set_integer": ("fmi2SetInteger", _SETTABLE),
    "set_boolean": ("fmi2SetBoolean", _SETTABLE),
    "set_string": ("fmi2SetString", _SETTABLE),
    "_get_fmu_state": ("fmi2GetFMUstate", _AT_REST),
    "_set_fmu_state": ("fmi2SetFMUstate", _AT_REST),
}
#: the state after a hook that succeeded (the others stay where they are)
_NEXT = {"enter_initialization_mode": M, "exit_initialization_mode": C, "terminate": TE}
#: the relative slack of a step's end beyond stopTime (a host's rounded time)
STOP_TOL = 1e-9


class Refused(Exception):
    """A call the slave refuses, with the message for the host. Raised by a slave's code
    inside a hook (the wrapper answers it as every refusal). The message is given the
    slave's name and instance name in front unless it has them, or ``whole`` says it is
    complete as it is."""

    def __init__(self, message: str, whole: bool = False):
        super().__init__(message)
        self.whole = whole


def _take_the_extra_release(*objects):
    """One reference to each of ``objects`` that no Python object holds: the one pythonfmu
    0.7.0 releases too many after a refusal (see the module docstring)."""
    for o in objects:
        ctypes.pythonapi.Py_IncRef(ctypes.py_object(o))


def _wrap(hook: str, fn):
    """``fn`` (the slave's method for ``hook``) behind the check of its state and arguments."""
    fmi, allowed = ALLOWED[hook]
    nxt = _NEXT.get(hook)
    if hook == "do_step":
        def checked(self, current_time, step_size):
            if self._fmi2_busy:                 # a base class's hook inside the check, or
                return fn(self, current_time, step_size)    # no host
            st = self._fmi2_state
            why = "" if st & allowed else f"{fmi}: not allowed in state {NAMES[st]}"
            why = why or self._step_arguments(current_time, step_size)
            if why:
                self._fmi2_state = F if st & C else E
                self.log(f"{type(self).__name__} '{self.instance_name}': {why}", Fmi2Status.error)
                return False
            self._fmi2_busy = True
            try:
                ok = bool(fn(self, current_time, step_size))
            except BaseException as exc:  # noqa: BLE001 - the host sees a discarded step
                self.log(f"{type(self).__name__} '{self.instance_name}' failed at t = "
                         f"{current_time!r} s: {_words(exc)}", Fmi2Status.error)
                ok = False
            finally:
                self._fmi2_busy = False
            self._fmi2_state = C if ok else F
            return ok
    else:
        pre = {"setup_experiment": Fmi2States._experiment_arguments,
               "_get_fmu_state": Fmi2States._fmi2_can_state,
               "_set_fmu_state": Fmi2States._fmi2_restore}.get(hook)
        post = {"_get_fmu_state": Fmi2States._fmi2_snapshot,
                "_set_fmu_state": Fmi2States._fmi2_restored}.get(hook)

        def checked(self, *args):
            if self._fmi2_busy:
                return fn(self, *args)
            st = self._fmi2_state
            if not st & allowed:
                self._refuse(f"{fmi}: not allowed in state {NAMES[st]}")
            self._fmi2_busy = True
            try:
                if pre is not None:
                    args = pre(self, *args)
                out = fn(self, *args)
                if post is not None:
                    out = post(self, out)
            except Refused as exc:
                why = str(exc)
                if not (exc.whole or why.startswith(("fmi2", f"{type(self).__name__} '"))):
                    why = f"{fmi}: {why}"
                self._refuse(why, exc.whole)
            except BaseException as exc:  # noqa: BLE001 - pythonfmu's only answer is fmi2Fatal
                self._refuse(f"{fmi}: {_words(exc)}")
            finally:
                self._fmi2_busy = False
            if nxt is not None:
                self._fmi2_state = nxt
            return out
    checked.__name__, checked.__qualname__ = fn.__name__, fn.__qualname__
    checked.__doc__ = fn.__doc__
    checked._fmi2_checked = True
    return checked


def _words(exc: BaseException) -> str:
    return str(exc) if isinstance(exc, Refused) else f"{type(exc).__name__}: {exc}"


class Fmi2States:
    """The state machine of a pythonfmu slave (see the module docstring). A subclass calls
    :meth:`_fmi2_begin` in its ``__init__`` (after pythonfmu's), and may set
    :attr:`CAN_GET_AND_SET_FMU_STATE` as its modelDescription says."""

    #: canGetAndSetFMUstate of the FMU's modelDescription
    CAN_GET_AND_SET_FMU_STATE = True

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        for hook in ALLOWED:
            fn = cls.__dict__.get(hook)
            if fn is not None and not getattr(fn, "_fmi2_checked", False):
                setattr(cls, hook, _wrap(hook, fn))

    def _fmi2_begin(self, host_log, pythonfmu: str | None, in_host: bool):
        """The instance in the state instantiated. ``host_log``: the host's logger
        (fmus/hostlog.py, or None); ``pythonfmu``: the release the FMU was built with;
        ``in_host``: instantiated by pythonfmu's binary (it passes its logger), else (the
        build's instance, which pythonfmu reads the start values of) nothing is checked."""
        self._fmi2_state = I
        self._fmi2_busy = not in_host           # True: every hook runs unchecked
        self._fmi2_host_log = host_log
        self._fmi2_guard = in_host and pythonfmu == RELEASES_TWICE
        self._fmi2_start = 0.0
        self._fmi2_stop = None

    @property
    def fmi2_state(self) -> State:
        """The FMI 2.0 state the instance is in."""
        return self._fmi2_state

    def _refuse(self, why: str, whole: bool = False):
        """Refuse the current call: the state error, the message to the host (at error
        level, whatever its loggingOn), pythonfmu's extra release taken, and the exception
        that pythonfmu answers with fmi2Fatal."""
        self._fmi2_state = E
        message = why if whole or why.startswith(f"{type(self).__name__} '") else \
            f"{type(self).__name__} '{self.instance_name}': {why}"
        log = self._fmi2_host_log
        if log is not None:
            # straight to the host, the queue first: pythonfmu would pass the queue on with
            # the exception pending, through a host callback that may be Python code
            log.flush(self.log_queue)
            log.send(Fmi2Status.error, "logStatusError", message)
            message = "refused (the error logged before says why)"
        if self._fmi2_guard:
            _take_the_extra_release(self, self.log_queue, type(self))
        raise Refused(message, True)

    # ------------------------------------------------------------------ arguments
    def _experiment_arguments(self, start_time, stop_time, tolerance) -> tuple:
        """Refuse what fmi2SetupExperiment's arguments break; else remember them."""
        if not math.isfinite(start_time):
            raise Refused(f"fmi2SetupExperiment: startTime = {start_time!r} is not finite")
        if tolerance is not None and not (math.isfinite(tolerance) and tolerance > 0):
            raise Refused(f"fmi2SetupExperiment: tolerance = {tolerance!r} must be finite and > 0")
        if stop_time is not None:
            if not math.isfinite(stop_time):
                raise Refused(f"fmi2SetupExperiment: stopTime = {stop_time!r} is not finite")
            if stop_time < start_time:
                raise Refused(f"fmi2SetupExperiment: stopTime = {stop_time!r} s is before "
                              f"startTime = {start_time!r} s")
        self._fmi2_start, self._fmi2_stop = float(start_time), stop_time
        return start_time, stop_time, tolerance

    def _step_arguments(self, t, h) -> str:
        """What fmi2DoStep's arguments break ("" if nothing): a time or a step size that is
        not finite, a step size <= 0, a step past the stopTime of fmi2SetupExperiment (the
        standard asks for an error there)."""
        if not (math.isfinite(t) and math.isfinite(h)):
            return (f"fmi2DoStep({t!r}, {h!r}): the communication point and the step size "
                    "must be finite")
        if h <= 0.0:
            return f"fmi2DoStep({t!r}, {h!r}): the step size must be > 0"
        stop = self._fmi2_stop
        if stop is not None and t + h - stop > STOP_TOL * max(1.0, abs(stop)):
            return (f"fmi2DoStep({t!r}, {h!r}): the step ends at t = {t + h!r} s, past "
                    f"stopTime = {stop!r} s (fmi2SetupExperiment)")
        return ""

    def _settable(self, vrs, kind) -> None:
        """Refuse setting the variables ``vrs`` of pythonfmu's type ``kind`` (Real, String,
        ...) in the current state if one is unknown, of another type, not settable at all
        (an output, a calculated parameter) or not any more (a parameter of variability
        fixed after initialization)."""
        late = not self._fmi2_state & (I | M)
        for vr in vrs:
            var = self.vars.get(vr)
            if var is None or not isinstance(var, kind):
                raise Refused(f"unknown value reference {vr} (of a {kind.__name__} variable)")
            c = var.causality
            if c not in (Fmi2Causality.parameter, Fmi2Causality.input) or var.setter is None:
                raise Refused(f"value reference {vr} is the {c.name} {var.name}: it cannot "
                              "be set")
            if late and c == Fmi2Causality.parameter and var.variability != Fmi2Variability.tunable:
                raise Refused(f"parameter {var.name} has variability {var.variability.name}: "
                              "it can only be set before fmi2ExitInitializationMode")

    def _readable(self, vrs, kind) -> None:
        """Refuse reading ``vrs`` if one is unknown or of another type than ``kind``."""
        for vr in vrs:
            var = self.vars.get(vr)
            if var is None or not isinstance(var, kind):
                raise Refused(f"unknown value reference {vr} (of a {kind.__name__} variable)")

    # ------------------------------------------------------------------ the hooks
    # pythonfmu's own, behind the checks (a slave overrides what it does itself)
    def setup_experiment(self, start_time, stop_time, tolerance):
        return super().setup_experiment(start_time, stop_time, tolerance)

    def enter_initialization_mode(self):
        return super().enter_initialization_mode()

    def exit_initialization_mode(self):
        return super().exit_initialization_mode()

    def do_step(self, current_time, step_size):
        return super().do_step(current_time, step_size)

    def terminate(self):
        return super().terminate()

    def get_real(self, vrs):
        self._readable(vrs, Real)
        return super().get_real(vrs)

    def get_integer(self, vrs):
        self._readable(vrs, Integer)
        return super().get_integer(vrs)

    def get_boolean(self, vrs):
        self._readable(vrs, Boolean)
        return super().get_boolean(vrs)

    def get_string(self, vrs):
        self._readable(vrs, String)
        return super().get_string(vrs)

    def set_real(self, vrs, values):
        self._settable(vrs, Real)
        _no_null(vrs, values)
        return super().set_real(vrs, values)

    def set_integer(self, vrs, values):
        self._settable(vrs, Integer)
        return super().set_integer(vrs, values)

    def set_boolean(self, vrs, values):
        self._settable(vrs, Boolean)
        return super().set_boolean(vrs, values)

    def set_string(self, vrs, values):
        self._settable(vrs, String)
        _no_null(vrs, values)
        return super().set_string(vrs, values)

    def _get_fmu_state(self):
        return super()._get_fmu_state()

    def _set_fmu_state(self, state):
        return super()._set_fmu_state(state)

    # ------------------------------------------------------------------ the FMU state
    def _fmi2_can_state(self) -> tuple:
        if not self.CAN_GET_AND_SET_FMU_STATE:
            raise Refused("fmi2GetFMUstate: not provided (canGetAndSetFMUstate = false)")
        return ()

    def _fmi2_snapshot(self, state) -> dict:
        """The slave's FMU state with the state machine's part."""
        state = dict(state)
        state["fmi2"] = {"of": type(self).__qualname__, "state": int(self._fmi2_state),
                         "start": self._fmi2_start, "stop": self._fmi2_stop}
        return state

    def _fmi2_restore(self, state) -> tuple:
        """Refuse an FMU state that is no state of this slave; else its state machine part
        (restored once the slave has restored the rest) and the rest, for the slave."""
        if not self.CAN_GET_AND_SET_FMU_STATE:
            raise Refused("fmi2SetFMUstate: not provided (canGetAndSetFMUstate = false)")
        mine = state.get("fmi2") if isinstance(state, dict) else None
        if not isinstance(mine, dict) or mine.get("of") != type(self).__qualname__:
            why = mine["invalid"] if isinstance(mine, dict) and "invalid" in mine else \
                "it was not made by fmi2GetFMUstate or fmi2DeSerializeFMUstate of this FMU"
            raise Refused(f"fmi2SetFMUstate: not an FMU state of {type(self).__name__}: {why}")
        self._fmi2_after = mine
        return ({k: v for k, v in state.items() if k != "fmi2"},)

    def _fmi2_restored(self, out):
        mine = self._fmi2_after
        self._fmi2_state = State(mine["state"])
        self._fmi2_start, self._fmi2_stop = mine["start"], mine["stop"]
        return out

    @staticmethod
    def _fmu_state_to_bytes(state) -> bytes:
        return json.dumps(state, allow_nan=True).encode("utf-8")

    @staticmethod
    def _fmu_state_from_bytes(data: bytes):
        """The FMU state of ``data``; never raises (pythonfmu calls the class, not an
        instance: a refusal here could not be answered safely): bytes that are no state
        give a state that fmi2SetFMUstate refuses, saying why."""
        try:
            state = json.loads(data.decode("utf-8"))
        except (ValueError, UnicodeDecodeError) as exc:
            return {"fmi2": {"invalid": f"the bytes are no serialized FMU state ({exc})"}}
        if not isinstance(state, dict):
            return {"fmi2": {"invalid": "the bytes are no serialized FMU state"}}
        return state


def check_instantiation(slave, address, pythonfmu: str | None) -> None:
    """Refuse (raise :class:`Refused`: pythonfmu then returns NULL from fmi2Instantiate) an
    instantiation the standard rules out that pythonfmu passes on: no callback functions
    (its logging is switched off first: it would call through the NULL pointer), an
    instance name that is empty or blank. ``address``: pythonfmu's logger object (None:
    not instantiated by pythonfmu's binary, nothing to check)."""
    if address is None:
        return
    if missing_callbacks(address, slave.instance_name, pythonfmu):
        silence(address)
        raise Refused("fmi2Instantiate: functions (the callback functions) must not be NULL")
    if not slave.instance_name.strip():
        message = (f"{type(slave).__name__}: fmi2Instantiate: instanceName "
                   f"{slave.instance_name!r} must not be empty")
        log = slave._fmi2_host_log
        if log is not None:
            log.send(Fmi2Status.error, "logStatusError", message)
        raise Refused(message)


def _no_null(vrs, values):
    """Refuse a value pythonfmu got from a NULL (a String) or that is missing."""
    if len(values) != len(vrs):
        raise Refused(f"{len(values)} values for {len(vrs)} value references")
    if any(v is None for v in values):
        raise Refused("a value is NULL")


for _hook in ALLOWED:
    setattr(Fmi2States, _hook, _wrap(_hook, Fmi2States.__dict__[_hook]))
