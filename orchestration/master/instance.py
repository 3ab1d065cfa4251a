"""One running FMU: the wrapper of fmpy's FMU2Slave (:class:`Instance2`) and FMU3Slave
(:class:`Instance3`), the only code that calls into fmpy's FMI layer (logger callbacks,
instantiation, FMI calls, statuses, freeing). The master sees one interface
(:class:`Instance`, made by :func:`open_instance`) whatever the FMU's FMI version; the
stepping loop's batched calls are compiled per version (:class:`Calls2`, :class:`Calls3`).

Variables are named by their keys (:attr:`Var.key`): a value reference, or for an element
of an FMI 3.0 array (value reference, index)."""
from __future__ import annotations

import ctypes
import os
from pathlib import Path
from typing import Callable, NamedTuple

from fmpy import calloc, free
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2Discard, fmi2Error,
                       fmi2Fatal, fmi2Warning)
from fmpy.fmi3 import FMU3Slave

from ..ssp.wiring import ModelInfo
from .clocks import MAX_UPDATES, Schedule, input_clocks, read_timing

try:
    from fmpy.logging import addLoggerProxy
except ImportError:         # messages then arrive unformatted
    addLoggerProxy = None

#: every logger ever made, kept alive: fmpy's logger proxy (``addLoggerProxy``) keeps one
#: process-wide pointer to the callbacks registered last, and an FMU that logs through it
#: after that logger was collected calls freed memory (a crash at some later point)
_LOGGERS: list = []

#: FMUs whose instances were freed but whose libraries stay loaded (see Instance.free)
_LOADED: list = []

#: fmpy's own per-call functions of the stepping loop (Instance.calls goes around them
#: only where they are these, unreplaced)
_FMPY_CALL = FMU2Slave._call
_FMPY_FNS = {n: getattr(FMU2Slave, n) for n in ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep")}
_FMPY_FNS3 = {n: getattr(FMU3Slave, n) for n in ("fmi3GetFloat64", "fmi3SetFloat64",
                                                  "fmi3GetFloat32", "fmi3SetFloat32",
                                                  "fmi3DoStep")}

#: FMI 2.0 status names above fmi2OK (FMI 3.0's have the same codes: :func:`status_name`)
STATUS = {fmi2Warning: "fmi2Warning", fmi2Discard: "fmi2Discard", fmi2Error: "fmi2Error",
          fmi2Fatal: "fmi2Fatal"}


def status_name(status, version: str = "2.0") -> str | None:
    """The name of an FMI status above OK in the FMU's version (fmi2Error, fmi3Error)."""
    name = STATUS.get(status)
    return name if name is None or version == "2.0" else name.replace("fmi2", "fmi3", 1)


class Logger:
    """fmi2 logger callback collecting the FMUs' messages."""

    def __init__(self, proxy: bool = True):
        """``proxy``: route the messages through fmpy's logger proxy, which formats
        printf-style arguments (the master's loggers do); without it the FMU's text arrives
        as is, with '%%' for '%'."""
        _LOGGERS.append(self)
        self._unescape = not proxy
        self.messages: list[tuple[str, int, str]] = []
        self.callbacks = fmi2CallbackFunctions()
        self._fn = fmi2CallbackLoggerTYPE(self._log)
        self.callbacks.logger = self._fn
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        if proxy and addLoggerProxy is not None:
            try:
                addLoggerProxy(ctypes.byref(self.callbacks))
            except Exception:  # noqa: BLE001 - messages then arrive unformatted
                pass

    def fmi3_logger(self, name: str):
        """The fmi3LogMessageCallback of instance ``name`` (FMI 3.0 passes no instance name:
        one callback per instance), as fmpy's FMU3Slave.instantiate takes it."""
        def log(env, status, category, message):
            self.messages.append((name, status,
                                  message.decode(errors="replace") if message else ""))
        return log

    def _log(self, env, instance, status, category, message):
        text = message.decode(errors="replace") if message else ""
        if self._unescape:
            text = text.replace("%%", "%")
        self.messages.append((instance.decode(errors="replace") if instance else "", status, text))

    def last(self, instance: str) -> str:
        """The most telling recent message of an instance: its own error text rather than
        the generic line pythonfmu adds after a Python exception."""
        mine = [(st, msg) for inst, st, msg in self.messages if inst == instance]
        for pick in (lambda st, msg: st >= fmi2Discard
                     and not msg.startswith("Fatal py exception"),
                     lambda st, msg: st >= fmi2Discard, lambda st, msg: True):
            for st, msg in reversed(mine):
                if pick(st, msg):
                    return _clean(msg)
        return ""


def _clean(msg: str) -> str:
    """pythonfmu reports a Python exception as 'Fatal py exception encountered: [doStep]
    PyObject_CallMethod' and the exception's repr on the next line: keep the repr."""
    if msg.startswith("Fatal py exception encountered") and "\n" in msg:
        return msg.split("\n", 1)[1].strip()
    return msg.strip()


def status_error(fname: str, status: int) -> Exception:
    """What fmpy raises for an FMI status above fmi2Warning."""
    return FMICallException(function=fname, status=status)


class Batch(NamedTuple):
    """One batched call of the stepping loop: ``fn(*args) -> status`` reads the values into
    ``buf`` (or sets them from it); ``keys`` is the key of each value in ``buf``, in order."""
    fn: Callable
    args: tuple
    buf: object
    keys: list


class StepCall(NamedTuple):
    """An instance's doStep for the stepping loop: ``fn(component, real(t), h, no_prior,
    *extra) -> status``; ``flags`` (FMI 3.0) the doStep's outputs eventHandlingNeeded,
    terminateSimulation, earlyReturn, lastSuccessfulTime that ``extra`` points to (FMI 2.0:
    ``extra`` empty, ``flags`` None)."""
    component: object
    h: object
    fn: Callable
    real: Callable
    no_prior: object
    extra: tuple
    flags: tuple | None


#: a C function called without ctypes' conversion of each argument (argtypes None): its
#: arguments must be ctypes values of the C types (arrays for pointers)
_UNTYPED = ctypes.CFUNCTYPE(ctypes.c_int)


def _untyped(fn):
    return _UNTYPED(_address(fn))


def _address(fn) -> int:
    """The address of a ctypes function."""
    return ctypes.cast(fn, ctypes.c_void_p).value


def _watched(fmu, fns) -> bool:
    """Would something see the difference if the loop called the library directly (fmpy's
    call logger is set, or one of these functions was replaced on the fmpy object or its
    class)?"""
    return (fmu.fmiCallLogger is not None or type(fmu)._call is not _FMPY_CALL
            or any(n in vars(fmu) or getattr(type(fmu), n) is not f for n, f in fns.items()))


class Calls2:
    """The FMI 2.0 functions of an instance for the stepping loop, called with ctypes
    buffers made once: fmi2GetReal / fmi2SetReal of a batch of value references, fmi2DoStep.
    Where something would see the difference (:func:`_watched`) they are fmpy's own
    per-call functions, taking Python numbers; else the library's functions as fmpy loaded
    them, called without fmpy's Python frame and without ctypes' conversion of each
    argument. A status above fmi2Warning raises (fmpy does) or is returned (the caller
    then raises :func:`status_error`)."""

    def __init__(self, fmu):
        #: the library's own functions, called directly (the compiled loop can call them)
        self.direct = not _watched(fmu, _FMPY_FNS)
        if not self.direct:
            self.component, self.size, self.real, self.flag = fmu.component, int, float, int
            self._get, self._set, self._step = fmu.fmi2GetReal, fmu.fmi2SetReal, fmu.fmi2DoStep
        else:
            lib = fmu._functions
            self.component = ctypes.c_void_p(fmu.component)
            self.size, self.real, self.flag = ctypes.c_size_t, ctypes.c_double, ctypes.c_int
            self._get, self._set, self._step = (_untyped(lib[n]) for n in (
                "fmi2GetReal", "fmi2SetReal", "fmi2DoStep"))

    def current(self, fmu) -> bool:
        """Are these still the functions the loop should call on ``fmu`` (no call logger
        set, no function replaced or fmpy's library functions changed since they were
        taken)?"""
        if self.direct != (not _watched(fmu, _FMPY_FNS)):
            return False
        names = ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep")
        if not self.direct:
            return [self._get, self._set, self._step] == [getattr(fmu, n) for n in names]
        return [_address(f) for f in (self._get, self._set, self._step)] == \
            [_address(fmu._functions[n]) for n in names]

    @staticmethod
    def layout(keys) -> list:
        """The keys of a batch in buffer order: as given (value references)."""
        return list(keys)

    def _batch(self, fn, keys) -> Batch:
        n = len(keys)
        buf = (ctypes.c_double * n)()
        return Batch(fn, (self.component, (ctypes.c_uint * n)(*keys), self.size(n), buf),
                     buf, list(keys))

    def read(self, keys) -> Batch:
        return self._batch(self._get, keys)

    def write(self, keys) -> Batch:
        return self._batch(self._set, keys)

    def step(self, h: float) -> StepCall:
        return StepCall(self.component, self.real(h), self._step, self.real, self.flag(1), (),
                        None)


class Calls3:
    """The FMI 3.0 functions of an instance for the stepping loop: fmi3GetFloat64 /
    fmi3SetFloat64 of a batch (an array's value reference once, its elements flattened in
    the buffer; Float32 variables through fmi3GetFloat32 / fmi3SetFloat32, converted),
    fmi3DoStep with its four outputs. Direct or through fmpy as :class:`Calls2`."""

    def __init__(self, fmu, info: ModelInfo):
        self._sizes = info.sizes
        self._float32 = {v.vr for v in info.vars.values() if v.fmi_type == "Float32"}
        names = ("fmi3GetFloat64", "fmi3SetFloat64", "fmi3GetFloat32", "fmi3SetFloat32",
                 "fmi3DoStep")
        if _watched(fmu, _FMPY_FNS3):
            self.component, self.size, self.real, self.flag = fmu.component, int, float, bool
            self._fns = {n: getattr(fmu, n) for n in names}
        else:
            lib = fmu._functions
            self.component = ctypes.c_void_p(fmu.component)
            self.size, self.real, self.flag = ctypes.c_size_t, ctypes.c_double, ctypes.c_bool
            self._fns = {n: _untyped(lib[n]) for n in names}

    def current(self, fmu) -> bool:
        """As :meth:`Calls2.current`."""
        watched = _watched(fmu, _FMPY_FNS3)
        if watched != (not isinstance(self.component, ctypes.c_void_p)):
            return False
        if watched:
            return all(self._fns[n] == getattr(fmu, n) for n in self._fns)
        return all(_address(self._fns[n]) == _address(fmu._functions[n]) for n in self._fns)

    def _vrs(self, keys) -> tuple[list[int], list[int]]:
        """The value references of ``keys`` (first appearance), Float64 ones and Float32 ones."""
        vrs = list(dict.fromkeys(k if isinstance(k, int) else k[0] for k in keys))
        return ([vr for vr in vrs if vr not in self._float32],
                [vr for vr in vrs if vr in self._float32])

    def _expand(self, vrs) -> list:
        return [k for vr in vrs for k in ([vr] if vr not in self._sizes
                                          else [(vr, i) for i in range(self._sizes[vr])])]

    def layout(self, keys) -> list:
        """The keys of a batch in buffer order: each value reference once, in order of first
        appearance (Float64 before Float32), an array's every element in index order."""
        f64, f32 = self._vrs(keys)
        return self._expand(f64) + self._expand(f32)

    def _batch(self, kind: str, keys) -> Batch:
        f64, f32 = self._vrs(keys)
        slots = self._expand(f64) + self._expand(f32)
        n64 = len(self._expand(f64))
        buf = (ctypes.c_double * len(slots))()
        args64 = (self.component, (ctypes.c_uint * len(f64))(*f64), self.size(len(f64)), buf,
                  self.size(n64))
        fn64 = self._fns[f"fmi3{kind}Float64"]
        if not f32:
            return Batch(fn64, args64, buf, slots)
        n32 = len(slots) - n64
        buf32 = (ctypes.c_float * n32)()
        args32 = (self.component, (ctypes.c_uint * len(f32))(*f32), self.size(len(f32)), buf32,
                  self.size(n32))
        fn32 = self._fns[f"fmi3{kind}Float32"]
        if kind == "Get":
            def both():
                status = max(fn64(*args64) if f64 else 0, fn32(*args32))
                buf[n64:] = buf32[:]          # float -> double: exact
                return status
        else:
            def both():
                buf32[:] = buf[n64:]          # double -> float: rounded to nearest
                return max(fn64(*args64) if f64 else 0, fn32(*args32))
        return Batch(both, (), buf, slots)

    def read(self, keys) -> Batch:
        return self._batch("Get", keys)

    def write(self, keys) -> Batch:
        return self._batch("Set", keys)

    def step(self, h: float) -> StepCall:
        flags = (ctypes.c_bool(), ctypes.c_bool(), ctypes.c_bool(), ctypes.c_double())
        return StepCall(self.component, self.real(h), self._fns["fmi3DoStep"], self.real,
                        self.flag(True), tuple(ctypes.pointer(f) for f in flags), flags)


class _NotTerminated(Exception):
    """Why an instance is freed without fmi2Terminate."""


class Instance:
    """One running FMU, whatever its FMI version: typed set/get by name, Real values by key,
    FMU states, its life cycle (``events``). Made by :func:`open_instance`."""

    #: the FMI version it implements, as modelDescription.xml says it
    version = ""

    def __init__(self, name: str, info: ModelInfo):
        self.name, self.info = name, info
        self.alive = False
        self.fatal = False            # returned Fatal: FMI allows nothing but freeing
        self.failed = False           # returned Error: FMI allows no Terminate
        self.initialized = False      # out of initialization mode: Terminate allowed
        self.events: list[str] = []   # life cycle: instantiated, terminated, freed, ...
        self.fmu = None
        #: when its input clocks are active (FMI 3.0, :mod:`.clocks`); None: it has none
        self.schedule: Schedule | None = None
        self.in_event = False         # in Event Mode (a clocked FMU at an activation)
        self.event_mode_used = False  # instantiated with eventModeUsed (FMI 3.0)

    def _load(self, cls, unzipdir: Path):
        md = self.info.md
        cwd = os.getcwd()
        try:
            self.fmu = cls(guid=md.guid, unzipDirectory=str(unzipdir),
                           modelIdentifier=md.coSimulation.modelIdentifier,
                           instanceName=self.name)
        finally:
            # fmpy changes into the binary's folder to load it and back only if loading
            # returns: a timeout or Ctrl-C meanwhile left the process in that folder,
            # which is deleted when the run ends
            if os.getcwd() != cwd:
                os.chdir(cwd)

    def calls(self):
        """The batched calls of the stepping loop (:class:`Calls2`, :class:`Calls3`)."""
        raise NotImplementedError

    def set_values(self, values: dict[str, object]):
        """Set variables by name, each with its type (Real, Integer, Boolean, String)."""
        by_type = {}
        for k, v in values.items():
            var = self.info.vars[k]
            by_type.setdefault(var.type, ([], []))
            by_type[var.type][0].append(var.key)
            by_type[var.type][1].append(v)
        for typ, (keys, vals) in by_type.items():
            if typ == "Real":
                self.set_real(keys, [float(x) for x in vals])
            else:
                self._set_typed(typ, keys, vals)

    # ------------------------------------------------------------ FMU state
    def save_state(self) -> bytes:
        """GetFMUState + SerializeFMUState (the state itself freed again)."""
        state = self._get_state()
        try:
            return self.fmu.serializeFMUstate(state) if self.version == "2.0" \
                else self.fmu.serializeFMUState(state)
        finally:
            try:
                self._free_state(state)
            except Exception:  # noqa: BLE001 - the state is copied already
                pass

    def restore_state(self, data: bytes):
        """DeSerializeFMUState + SetFMUState (the state itself freed again)."""
        state = self.fmu.deSerializeFMUstate(data) if self.version == "2.0" \
            else self.fmu.deserializeFMUState(data)
        try:
            self._set_state(state)
        finally:
            try:
                self._free_state(state)
            except Exception:  # noqa: BLE001
                pass

    # ------------------------------------------------------------ end
    def free(self):
        """Terminate and FreeInstance; never raises. After Fatal neither: FMI allows no
        further call to the FMU, and pythonfmu 0.7.0 has then released the instance's
        Python objects already (its ``handle_py_exception`` calls ``cleanPyObject``), so
        FreeInstance would release them a second time and crash the process later, at
        garbage collection. Such an instance is left allocated."""
        if not self.alive:
            return
        self.alive = False
        v = "fmi2" if self.version == "2.0" else "fmi3"
        if self.fatal:
            self.events.append(f"not terminated nor freed: it returned {v}Fatal, after which "
                               f"FMI {self.version} allows no further call")
            _LOADED.append(self.fmu)
            return
        try:
            if self.failed or not self.initialized:
                # FMI 2.0 (section 4.2.4) and 3.0 allow Terminate only after initialization,
                # and after Error only Reset and FreeInstance
                raise _NotTerminated(f"it returned {v}Error" if self.failed else
                                     "it was not initialized")
            self.fmu.terminate()
            self.events.append("terminated")
        except _NotTerminated as why:
            self.events.append(f"not terminated: {why}")
        except Exception as exc:  # noqa: BLE001 - free anyway
            self.events.append(f"terminate failed: {exc}")
            if getattr(exc, "status", None) == fmi2Fatal:
                self.events.append(f"not freed: {v}Terminate returned {v}Fatal")
                _LOADED.append(self.fmu)
                return
        try:
            # FreeInstance only: the shared library stays loaded. Unloading a pythonfmu
            # binary (dlclose) while the interpreter still holds objects it created
            # crashes the process later, at garbage collection.
            self._free_instance()
            self.events.append("freed")
        except Exception as exc:  # noqa: BLE001
            self.events.append(f"free failed: {exc}")
        _LOADED.append(self.fmu)


class Instance2(Instance):
    """An FMI 2.0 co-simulation FMU (fmpy's FMU2Slave)."""
    version = "2.0"

    def __init__(self, name: str, info: ModelInfo, unzipdir: Path, logger: Logger):
        super().__init__(name, info)
        self._load(FMU2Slave, unzipdir)
        self.fmu.instantiate(callbacks=logger.callbacks, loggingOn=True)
        self.alive = True
        self.events.append("instantiated")

    def calls(self) -> Calls2:
        return Calls2(self.fmu)

    # ------------------------------------------------------------ initialization
    def setup_experiment(self, start_time: float):
        self.fmu.setupExperiment(startTime=start_time, stopTime=None)

    def enter_initialization_mode(self):
        self.fmu.enterInitializationMode()

    def exit_initialization_mode(self):
        self.fmu.exitInitializationMode()
        self.initialized = True

    def _set_typed(self, typ: str, vrs: list[int], vals: list):
        if typ in ("Integer", "Enumeration"):
            self.fmu.setInteger(vrs, [int(x) for x in vals])
        elif typ == "Boolean":
            self.fmu.setBoolean(vrs, [bool(x) for x in vals])
        elif typ == "String":
            self.fmu.setString(vrs, [str(x) for x in vals])

    # ------------------------------------------------------------ values
    def get_real(self, vrs: list[int]) -> list[float]:
        return self.fmu.getReal(vrs)

    def set_real(self, vrs: list[int], values: list[float]):
        self.fmu.setReal(vrs, values)

    def _get_state(self):
        return self.fmu.getFMUstate()

    def _set_state(self, state):
        self.fmu.setFMUstate(state)

    def _free_state(self, state):
        self.fmu.freeFMUstate(state)

    def _free_instance(self):
        self.fmu.fmi2FreeInstance(self.fmu.component)


#: FMI 3.0 types by what fmpy's FMU3Slave calls them (getFloat64, setInt32, ...) and the
#: Python type of their values
_PY3 = {"Float64": float, "Float32": float, "Int8": int, "UInt8": int, "Int16": int,
        "UInt16": int, "Int32": int, "UInt32": int, "Int64": int, "UInt64": int,
        "Enumeration": int, "Boolean": bool, "String": str}


class Instance3(Instance):
    """An FMI 3.0 co-simulation FMU (fmpy's FMU3Slave), instantiated without early return,
    and without event mode unless it has input clocks (:mod:`.clocks`): the master steps it
    as an FMI 2.0 one, entering Event Mode at its clocks' activations."""
    version = "3.0"

    def __init__(self, name: str, info: ModelInfo, unzipdir: Path, logger: Logger):
        super().__init__(name, info)
        self._load(FMU3Slave, unzipdir)
        self._start_time = 0.0
        self._by_vr = {v.vr: v for v in info.vars.values()}
        self._sizes = info.sizes
        self.event_mode_used = bool(input_clocks(info))
        self.fmu.instantiate(loggingOn=True, eventModeUsed=self.event_mode_used,
                             earlyReturnAllowed=False, logMessage=logger.fmi3_logger(name))
        self.alive = True
        self.events.append("instantiated")

    def calls(self) -> Calls3:
        return Calls3(self.fmu, self.info)

    # ------------------------------------------------------------ initialization
    def setup_experiment(self, start_time: float):
        # FMI 3.0 has no fmi3SetupExperiment: the start time goes with
        # fmi3EnterInitializationMode
        self._start_time = start_time

    def enter_initialization_mode(self):
        self.fmu.enterInitializationMode(startTime=self._start_time, stopTime=None)

    def exit_initialization_mode(self):
        self.fmu.exitInitializationMode()
        self.initialized = True
        self.in_event = self.event_mode_used     # the initial Event Mode

    # ------------------------------------------------------------ clocks
    def clock_timing(self) -> tuple[list[float], list[float]]:
        """In initialization mode: the intervals and shifts of its input clocks."""
        return read_timing(self.fmu, input_clocks(self.info))

    def activate(self, vrs: list[int]):
        """Enter Event Mode (unless in it) and activate the clocks ``vrs``."""
        if not self.in_event:
            self.fmu.enterEventMode()
            self.in_event = True
        self.fmu.setClock(vrs, [True] * len(vrs))

    def end_event(self) -> bool:
        """Update the discrete states until no further update is needed, then enter Step
        Mode; True if the FMU asked to end the simulation."""
        for _ in range(MAX_UPDATES):
            again, terminate, *_ = self.fmu.updateDiscreteStates()
            if terminate or not again:
                break
        else:
            raise RuntimeError(f"the discrete states did not settle within {MAX_UPDATES} "
                               "updates at one event (discreteStatesNeedUpdate stays true)")
        self.fmu.enterStepMode()
        self.in_event = False
        return bool(terminate)

    # ------------------------------------------------------------ values
    def _typed(self, keys) -> dict[str, list[int]]:
        """FMI 3.0 type -> value references of ``keys`` (once each, in order)."""
        out: dict[str, list[int]] = {}
        for k in keys:
            vr = k if isinstance(k, int) else k[0]
            lst = out.setdefault(self._by_vr[vr].fmi_type, [])
            if vr not in lst:
                lst.append(vr)
        return out

    def _get(self, typ: str, vrs: list[int]) -> dict:
        """Key -> value of every element of the variables ``vrs`` of FMI 3.0 type ``typ``."""
        n = sum(self._sizes.get(vr, 1) for vr in vrs)
        vals = getattr(self.fmu, f"get{'Int64' if typ == 'Enumeration' else typ}")(vrs, n)
        out, i = {}, 0
        for vr in vrs:
            if vr in self._sizes:
                for j in range(self._sizes[vr]):
                    out[(vr, j)] = vals[i + j]
                i += self._sizes[vr]
            else:
                out[vr] = vals[i]
                i += 1
        return out

    def _put(self, keys, vals):
        """Set the values ``vals`` of ``keys``; an array given in part keeps its other
        elements' current values (fmi3Set sets whole arrays)."""
        given = dict(zip(keys, vals))
        for typ, vrs in self._typed(keys).items():
            partial = [vr for vr in vrs if vr in self._sizes and
                       any((vr, j) not in given for j in range(self._sizes[vr]))]
            now = self._get(typ, partial) if partial else {}
            flat = []
            for vr in vrs:
                for k in ([vr] if vr not in self._sizes
                          else [(vr, j) for j in range(self._sizes[vr])]):
                    flat.append(_PY3[typ](given[k] if k in given else now[k]))
            getattr(self.fmu, f"set{'Int64' if typ == 'Enumeration' else typ}")(vrs, flat)

    def get_real(self, keys) -> list[float]:
        got = {}
        for typ, vrs in self._typed(keys).items():
            got.update(self._get(typ, vrs))
        return [got[k] for k in keys]

    def set_real(self, keys, values: list[float]):
        self._put(keys, values)

    def _set_typed(self, typ: str, keys, vals: list):
        self._put(keys, vals)

    def _get_state(self):
        return self.fmu.getFMUState()

    def _set_state(self, state):
        self.fmu.setFMUState(state)

    def _free_state(self, state):
        self.fmu.freeFMUState(state)

    def _free_instance(self):
        self.fmu.fmi3FreeInstance(self.fmu.component)


def open_instance(name: str, info: ModelInfo, unzipdir: Path, logger: Logger) -> Instance:
    """Load and instantiate the FMU of component ``name`` in its FMI version."""
    cls = Instance3 if info.fmi_version == "3.0" else Instance2
    return cls(name, info, unzipdir, logger)
