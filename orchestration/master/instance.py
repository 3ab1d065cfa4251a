"""One running FMU: the wrapper of fmpy's FMU2Slave, the only code that calls into fmpy's FMI
layer (logger callbacks, instantiation, FMI calls, statuses, freeing)."""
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

from ..ssp.wiring import ModelInfo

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

#: FMI 2.0 status names above fmi2OK
STATUS = {fmi2Warning: "fmi2Warning", fmi2Discard: "fmi2Discard", fmi2Error: "fmi2Error",
          fmi2Fatal: "fmi2Fatal"}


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


class Calls(NamedTuple):
    """An instance's FMI functions for the stepping loop, called with ctypes buffers made
    once: ``get_real(component, vrs, n, values) -> status`` (fmi2GetReal), ``set_real``
    (fmi2SetReal), ``do_step(component, t, h, noSetFMUStatePriorToCurrentPoint)``, with
    ``component`` as given here and the other arguments made by ``size`` (``n``),
    ``real`` (``t``, ``h``) and ``flag``. Where something would see the difference (fmpy's
    call logger is set, or one of these functions was replaced on the fmpy object or its
    class), they are fmpy's own per-call functions, taking Python numbers; else the
    library's functions as fmpy loaded them, called without fmpy's Python frame and
    without ctypes' conversion of each argument: ``component`` a ``c_void_p``, ``size``,
    ``real`` and ``flag`` the ctypes types. A status above fmi2Warning raises (fmpy does)
    or is returned (the caller then raises :func:`status_error`)."""
    component: object
    get_real: Callable
    set_real: Callable
    do_step: Callable
    size: Callable = int
    real: Callable = float
    flag: Callable = int


#: a C function called without ctypes' conversion of each argument (argtypes None): its
#: arguments must be ctypes values of the C types (arrays for pointers)
_UNTYPED = ctypes.CFUNCTYPE(ctypes.c_int)


class _NotTerminated(Exception):
    """Why an instance is freed without fmi2Terminate."""


def _untyped(fn):
    return _UNTYPED(ctypes.cast(fn, ctypes.c_void_p).value)


class Instance:
    """One running FMU: typed set/get, FMU states, its life cycle (``events``)."""

    def __init__(self, name: str, info: ModelInfo, unzipdir: Path, logger: Logger):
        self.name, self.info = name, info
        self.alive = False
        self.fatal = False            # returned fmi2Fatal: FMI allows nothing but freeing
        self.failed = False           # returned fmi2Error: FMI allows no fmi2Terminate
        self.initialized = False      # out of initialization mode: fmi2Terminate allowed
        self.events: list[str] = []   # life cycle: instantiated, terminated, freed, ...
        md = info.md
        cwd = os.getcwd()
        try:
            self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(unzipdir),
                                 modelIdentifier=md.coSimulation.modelIdentifier,
                                 instanceName=name)
        finally:
            # fmpy changes into the binary's folder to load it and back only if loading
            # returns: a timeout or Ctrl-C meanwhile left the process in that folder,
            # which is deleted when the run ends
            if os.getcwd() != cwd:
                os.chdir(cwd)
        self.fmu.instantiate(callbacks=logger.callbacks, loggingOn=True)
        self.alive = True
        self.events.append("instantiated")

    def calls(self) -> Calls:
        fmu = self.fmu
        watched = (fmu.fmiCallLogger is not None or type(fmu)._call is not _FMPY_CALL
                   or any(n in vars(fmu) or getattr(type(fmu), n) is not f
                          for n, f in _FMPY_FNS.items()))
        if watched:
            return Calls(fmu.component, fmu.fmi2GetReal, fmu.fmi2SetReal, fmu.fmi2DoStep)
        lib = fmu._functions
        return Calls(ctypes.c_void_p(fmu.component), _untyped(lib["fmi2GetReal"]),
                     _untyped(lib["fmi2SetReal"]), _untyped(lib["fmi2DoStep"]),
                     ctypes.c_size_t, ctypes.c_double, ctypes.c_int)

    # ------------------------------------------------------------ initialization
    def setup_experiment(self, start_time: float):
        self.fmu.setupExperiment(startTime=start_time, stopTime=None)

    def enter_initialization_mode(self):
        self.fmu.enterInitializationMode()

    def exit_initialization_mode(self):
        self.fmu.exitInitializationMode()
        self.initialized = True

    def set_values(self, values: dict[str, object]):
        """Set variables by name, each with its type (Real, Integer, Boolean, String)."""
        by_type = {}
        for k, v in values.items():
            var = self.info.vars[k]
            by_type.setdefault(var.type, ([], []))
            by_type[var.type][0].append(var.vr)
            by_type[var.type][1].append(v)
        for typ, (vrs, vals) in by_type.items():
            if typ == "Real":
                self.fmu.setReal(vrs, [float(x) for x in vals])
            elif typ in ("Integer", "Enumeration"):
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

    # ------------------------------------------------------------ FMU state
    def save_state(self) -> bytes:
        """fmi2GetFMUstate + fmi2SerializeFMUstate (the state itself freed again)."""
        state = self.fmu.getFMUstate()
        try:
            return self.fmu.serializeFMUstate(state)
        finally:
            try:
                self.fmu.freeFMUstate(state)
            except Exception:  # noqa: BLE001 - the state is copied already
                pass

    def restore_state(self, data: bytes):
        """fmi2DeSerializeFMUstate + fmi2SetFMUstate (the state itself freed again)."""
        state = self.fmu.deSerializeFMUstate(data)
        try:
            self.fmu.setFMUstate(state)
        finally:
            try:
                self.fmu.freeFMUstate(state)
            except Exception:  # noqa: BLE001
                pass

    # ------------------------------------------------------------ end
    def free(self):
        """fmi2Terminate and fmi2FreeInstance; never raises. After fmi2Fatal neither: FMI 2.0
        allows no further call to the FMU, and pythonfmu 0.7.0 has then released the
        instance's Python objects already (its ``handle_py_exception`` calls
        ``cleanPyObject``), so fmi2FreeInstance would release them a second time and crash
        the process later, at garbage collection. Such an instance is left allocated."""
        if not self.alive:
            return
        self.alive = False
        if self.fatal:
            self.events.append("not terminated nor freed: it returned fmi2Fatal, after which "
                               "FMI 2.0 allows no further call")
            _LOADED.append(self.fmu)
            return
        try:
            if self.failed or not self.initialized:
                # FMI 2.0 (section 4.2.4) allows fmi2Terminate only after initialization,
                # and after fmi2Error only fmi2Reset and fmi2FreeInstance
                raise _NotTerminated("it returned fmi2Error" if self.failed else
                                     "it was not initialized")
            self.fmu.terminate()
            self.events.append("terminated")
        except _NotTerminated as why:
            self.events.append(f"not terminated: {why}")
        except Exception as exc:  # noqa: BLE001 - free anyway
            self.events.append(f"terminate failed: {exc}")
            if getattr(exc, "status", None) == fmi2Fatal:
                self.events.append("not freed: fmi2Terminate returned fmi2Fatal")
                _LOADED.append(self.fmu)
                return
        try:
            # fmi2FreeInstance only: the shared library stays loaded. Unloading a
            # pythonfmu binary (dlclose) while the interpreter still holds objects it
            # created crashes the process later, at garbage collection.
            self.fmu.fmi2FreeInstance(self.fmu.component)
            self.events.append("freed")
        except Exception as exc:  # noqa: BLE001
            self.events.append(f"free failed: {exc}")
        _LOADED.append(self.fmu)
