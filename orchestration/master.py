"""The master algorithm: an SSP system of FMI 2.0 co-simulation FMUs stepped with fmpy.

Structure (each part separate, as in fmpy's own simulate):

* :func:`load_models` / :func:`check_system`: read every FMU's modelDescription and check
  the system before anything runs: connections go from an output to an input of
  existing variables, types and units agree, every input is connected or bound to a
  value, and there is no algebraic loop among direct-feedthrough outputs (the variable
  graph: connection edges output -> input, ModelStructure dependencies input -> output).
* :class:`Master`: instantiate, bind parameters, initialise consistently (initial outputs
  exchanged in dependency order, not zeros), then step on an exact grid
  ``t_m = t0 + m * h_micro`` (never accumulated). Multi-rate: component i communicates
  every ``macro_step / divisor_i``; at a communication point only the components due
  there exchange and step, the others hold their outputs (zero-order hold).
  ``gauss-seidel``: at each point the inputs are set in dependency order, so a
  direct-feedthrough output (the process's contact force, the controller's torque)
  is computed from inputs at the same instant: sample, compute, act.
  ``jacobi``: all inputs are set from the outputs as they were before the exchange
  (one communication step of delay through feedthrough paths, as libcosim's fixed-step
  algorithm does).
* Recording is apart from stepping: a recorder object receives the rows.

Errors: a :class:`MasterError` names the component, the time and the FMU's own log
message (``kind``: ``"status"`` an FMI call returned fmi2Discard/fmi2Error/fmi2Fatal,
``"non-finite"`` an output read as NaN or Inf, ``"timeout"`` a step overran the per-step
timeout); every instance is terminated and freed whatever happens, except one that returned
fmi2Fatal: FMI 2.0 allows no further call to it (and pythonfmu 0.7.0 would crash, see
:meth:`Instance.free`), so it is left allocated. The life cycle of every instance is kept
in :attr:`Master.lifecycle`.

Per-step timeout (``step_timeout``, seconds of wall time per macro step): ``SIGALRM`` from
``signal.setitimer``, re-armed once per macro step (one system call per macro step, not per
FMI call; about 0.5 us against about 2 ms per macro step of the cell). Its handler raises
:class:`StepTimeout` wherever the main thread is, so inside a pythonfmu FMU's Python code
too: our slaves turn it into a refused step (fmi2Discard), another pythonfmu FMU into
fmi2Fatal; either way the master reports the timeout (:func:`raise_abort` remembers it).
Each initialization call is timed on its own with the same limit. Limits: only in the main
thread (elsewhere the timeout is off), and a hang in native code (a C FMU looping, a
blocking C call that restarts on EINTR) is not interrupted: Python runs signal handlers
between bytecodes only.

Interruption: :func:`interrupt_handlers` (``deburr simulate`` installs it) makes SIGINT and
SIGTERM stop the run at the next micro step, between FMI calls, so that every FMU can be
terminated and freed; outside the stepping loop, or at a second signal, they raise at once.

State: :meth:`Master.get_state` serializes every FMU's state (fmi2GetFMUstate +
fmi2SerializeFMUstate) with the master's step index; :meth:`Master.set_state` restores it
into freshly initialized instances, so a run paused and resumed equals one run.
"""
from __future__ import annotations

import base64
import contextlib
import ctypes
import json
import math
import os
import shutil
import signal
import tempfile
import threading
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from .ssp import SystemSpec, SystemFileError, safe_extract, archive_problems


class MasterError(Exception):
    """The simulation failed; ``component`` and ``time`` say where and when, ``kind`` how
    (``"status"``, ``"non-finite"``, ``"timeout"``)."""
    exit_code = 4

    def __init__(self, message, component=None, time=None, kind="status"):
        super().__init__(message)
        self.component = component
        self.time = time
        self.kind = kind


class StateError(Exception):
    """A saved master state that does not fit this system (bad input)."""
    exit_code = 2


class Abort(BaseException):
    """Raised by a signal handler wherever the main thread runs, inside an FMU's Python code
    too. A BaseException, so that an FMU's ``except Exception`` does not swallow it."""


class StepTimeout(Abort):
    """A macro step (or an initialization call) took longer than the per-step timeout."""

    def __init__(self, seconds: float):
        super().__init__(f"step timeout of {seconds:g} s")
        self.seconds = seconds


class Interrupted(Abort):
    """Ctrl-C or SIGTERM: stop, keep the results so far, free the FMUs."""
    exit_code = 130


#: the abort a signal handler raised, until the master has seen it (see raise_abort)
_PENDING: list[Abort] = []


#: > 0 while instances are being freed: an abort then waits until they all are
_SHIELD = [0]


def raise_abort(exc: Abort):
    """Raise ``exc`` (from a signal handler) and remember it: if it surfaces inside an FMU,
    the FMU returns an error status and the master re-raises ``exc`` rather than reporting
    an FMU failure. While :meth:`Master.close` frees the instances the abort waits; close
    raises it when every instance is freed."""
    _PENDING[:] = [exc]
    if _SHIELD[0]:
        return
    raise exc


#: > 0 while a Master.run loop steps: an interruption then stops it at the next step
_RUNNING = [0]


@contextlib.contextmanager
def interrupt_handlers():
    """SIGINT (Ctrl-C) and SIGTERM stop the simulation with :class:`Interrupted`. While a
    :meth:`Master.run` loop steps, the first signal is a request the loop honours at the
    next micro step, so that no FMU is interrupted inside a call (which pythonfmu would
    turn into fmi2Fatal, leaving the instance unfreeable); a second signal while that
    request is pending (an FMU hanging in a step) raises at once. Elsewhere (loading,
    initialization) the signal raises at once. While the instances are being freed it
    waits. Main thread only."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def on_signal(signum, frame):
        name = signal.Signals(signum).name
        exc = Interrupted(f"interrupted by {name}" + (" (Ctrl-C)" if name == "SIGINT" else ""))
        if _SHIELD[0]:
            if not _PENDING:
                _PENDING[:] = [exc]
            return
        if _RUNNING[0] and not _PENDING:
            _PENDING[:] = [exc]
            return
        raise_abort(_PENDING[0] if _PENDING else exc)

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        _PENDING.clear()


def _take_pending() -> Abort | None:
    exc = _PENDING[0] if _PENDING else None
    _PENDING.clear()
    return exc


class _Alarm:
    """The per-step timeout: SIGALRM after ``seconds`` unless re-armed (see module doc)."""

    def __init__(self, seconds: float | None):
        self.seconds = seconds
        self.active = bool(seconds) and hasattr(signal, "setitimer") and \
            threading.current_thread() is threading.main_thread()
        self._old = None

    def __enter__(self):
        if self.active:
            self._old = signal.signal(signal.SIGALRM, self._fire)
        return self

    def _fire(self, signum, frame):
        raise_abort(StepTimeout(self.seconds))

    def arm(self):
        if self.active:
            signal.setitimer(signal.ITIMER_REAL, self.seconds)

    def disarm(self):
        if self.active:
            signal.setitimer(signal.ITIMER_REAL, 0)

    def __exit__(self, *exc):
        if self.active:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, self._old if self._old is not None else signal.SIG_DFL)


@dataclass
class Var:
    name: str
    vr: int
    type: str
    causality: str
    variability: str
    unit: str | None
    start: object
    depends: list[str] | None = None     # inputs an output depends on (None: all)


@dataclass
class ModelInfo:
    """What the master needs of one FMU's modelDescription."""
    path: Path
    md: object
    vars: dict[str, Var] = field(default_factory=dict)

    @property
    def inputs(self):
        return [v for v in self.vars.values() if v.causality == "input"]

    @property
    def outputs(self):
        return [v for v in self.vars.values() if v.causality == "output"]


def read_model(path: Path) -> ModelInfo:
    """Read an FMU's modelDescription into a :class:`ModelInfo` (safe extraction check)."""
    from fmpy import read_model_description
    if not path.exists():
        raise SystemFileError(f"{path}: no such FMU")
    if not zipfile.is_zipfile(path):
        raise SystemFileError(f"{path}: not a valid FMU (not a zip archive)")
    problems = archive_problems(path)
    if problems:
        raise SystemFileError(problems[0])
    with zipfile.ZipFile(path) as z:
        if "modelDescription.xml" not in z.namelist():
            raise SystemFileError(f"{path}: no modelDescription.xml in the FMU")
    try:
        md = read_model_description(str(path), validate=False)
    except Exception as exc:  # noqa: BLE001
        raise SystemFileError(f"{path}: cannot read modelDescription.xml: {exc}") from None
    if md.coSimulation is None:
        raise SystemFileError(f"{path}: not a co-simulation FMU")
    info = ModelInfo(path=path, md=md)
    for v in md.modelVariables:
        info.vars[v.name] = Var(v.name, v.valueReference, v.type, v.causality, v.variability,
                                getattr(v, "unit", None) or (v.declaredType.unit if v.declaredType else None),
                                v.start)
    for u in md.outputs or []:
        if u.dependencies is not None:          # absent attribute: depends on every input
            info.vars[u.variable.name].depends = [d.name for d in u.dependencies]
    return info


def recorded_columns(spec: SystemSpec, models: dict[str, ModelInfo]) -> list[tuple]:
    """(component, name, vr) of every Real output, in the order the master records them."""
    return [(c.name, o.name, o.vr) for c in spec.components for o in models[c.name].outputs
            if o.type == "Real"]


def load_models(spec: SystemSpec) -> dict[str, ModelInfo]:
    """Every component's ModelInfo; a SystemFileError names the component and its source."""
    base = spec.path or Path(".")
    out = {}
    for c in spec.components:
        path = base / c.source
        try:
            out[c.name] = read_model(path)
        except SystemFileError as exc:
            raise SystemFileError(f"component {c.name}: " + str(exc).replace(str(path), c.source)) \
                from None
    return out


def _graph(spec, models):
    """Variable graph: nodes (component, variable); edges connection and feedthrough."""
    edges = {}
    for sc, sv, ec, ev in spec.connections:
        edges.setdefault((sc, sv), []).append((ec, ev))
    for cname, m in models.items():
        for o in m.outputs:
            deps = o.depends if o.depends is not None else [i.name for i in m.inputs]
            for d in deps:
                edges.setdefault((cname, d), []).append((cname, o.name))
    return edges


def find_loop(spec, models):
    """An algebraic loop as a list of 'Comp.var' names, or None."""
    edges = _graph(spec, models)
    color, stack = {}, []

    def visit(n):
        color[n] = 1
        stack.append(n)
        for m in edges.get(n, []):
            if color.get(m) == 1:
                return stack[stack.index(m):] + [m]
            if color.get(m) is None:
                found = visit(m)
                if found:
                    return found
        color[n] = 2
        stack.pop()
        return None

    for n in list(edges):
        if color.get(n) is None:
            found = visit(n)
            if found:
                return [f"{c}.{v}" for c, v in found]
    return None


def levels(spec, models):
    """Dependency level of each connection's source output (0: state outputs)."""
    edges = _graph(spec, models)
    incoming = {}
    for n, ms in edges.items():
        for m in ms:
            incoming.setdefault(m, []).append(n)
    memo = {}

    def level(n, depth=0):
        if n in memo:
            return memo[n]
        if depth > 10000:
            raise SystemFileError("algebraic loop")
        preds = incoming.get(n, [])
        comp, var = n
        v = models[comp].vars.get(var)
        bump = 1 if (v is not None and v.causality == "output" and preds) else 0
        memo[n] = (max(level(p, depth + 1) for p in preds) + bump) if preds else 0
        return memo[n]

    return {(sc, sv): level((sc, sv)) for sc, sv, _, _ in spec.connections}


def check_system(spec: SystemSpec, models: dict[str, ModelInfo] | None = None) -> list[str]:
    """Every problem of the system, as messages (empty list: fit to run)."""
    problems = []
    if models is None:
        models = {}
        for c in spec.components:
            try:
                models[c.name] = read_model((spec.path or Path(".")) / c.source)
            except SystemFileError as exc:
                problems.append(f"component {c.name}: {exc}")
        if problems:
            return problems
    names = [c.name for c in spec.components]
    for n in set(names):
        if names.count(n) > 1:
            problems.append(f"component name {n!r} is used twice")
    ids = {}
    for c in spec.components:
        mi = models[c.name].md.coSimulation.modelIdentifier
        ids.setdefault(mi, []).append(c.name)
    connected = set()
    for sc, sv, ec, ev in spec.connections:
        where = f"connection {sc}.{sv} -> {ec}.{ev}"
        if sc not in models or ec not in models:
            problems.append(f"{where}: unknown component {sc if sc not in models else ec!r}")
            continue
        s, e = models[sc].vars.get(sv), models[ec].vars.get(ev)
        if s is None:
            problems.append(f"{where}: {sc} has no variable {sv!r}")
        if e is None:
            problems.append(f"{where}: {ec} has no variable {ev!r}")
        if s is None or e is None:
            continue
        if s.causality != "output":
            problems.append(f"{where}: start {sc}.{sv} is an {s.causality}, not an output")
        if e.causality != "input":
            problems.append(f"{where}: end {ec}.{ev} is an {e.causality}, not an input")
        if s.type != e.type:
            problems.append(f"{where}: types differ ({s.type} -> {e.type})")
        if (s.unit or "") != (e.unit or ""):
            problems.append(f"{where}: units differ ({s.unit or '1'} -> {e.unit or '1'})")
        if (ec, ev) in connected:
            problems.append(f"{where}: input {ec}.{ev} is connected twice")
        connected.add((ec, ev))
    for c in spec.components:
        m = models.get(c.name)
        for p in c.parameters:
            v = m.vars.get(p)
            if v is None:
                problems.append(f"component {c.name}: parameter binding {p!r}: no such variable")
            elif v.causality not in ("parameter", "input"):
                problems.append(f"component {c.name}: parameter binding {p!r}: it is an "
                                f"{v.causality}, not a parameter")
        for i in m.inputs:
            if (c.name, i.name) not in connected and i.name not in c.parameters:
                problems.append(f"component {c.name}: input {i.name!r} is neither connected "
                                "nor given a value")
        if c.step_divisor < 1:
            problems.append(f"component {c.name}: step divisor {c.step_divisor} must be >= 1")
    if not problems:
        loop = find_loop(spec, models)
        if loop:
            problems.append("algebraic loop among direct-feedthrough outputs: " + " -> ".join(loop))
    return problems


#: Python modules brought by the pythonfmu FMUs instantiated in this process so far:
#: module name -> (fingerprint, "component (FMU file)")
_PY_MODULES: dict[str, tuple[tuple, str]] = {}


def py_modules(path: Path) -> dict[str, tuple]:
    """Top-level Python modules a pythonfmu FMU puts on ``sys.path`` (its resources/
    folder): module name -> fingerprint (names, sizes and CRCs of the module's files).
    Empty for an FMU that is not a pythonfmu one."""
    with zipfile.ZipFile(path) as z:
        infos = z.infolist()
    if not any(i.filename == "resources/slavemodule.txt" for i in infos):
        return {}
    mods: dict[str, list] = {}
    for i in infos:
        n = i.filename
        if not n.startswith("resources/") or n.startswith("resources/pythonfmu/"):
            continue
        rest = n[len("resources/"):]
        top = rest.split("/")[0]
        if top == "__pycache__":    # bytecode of the top-level .py files: not a module
            continue                # (those files' own fingerprints cover it)
        if rest.endswith(".py") or "/" in rest:
            mod = top[:-3] if top.endswith(".py") and "/" not in rest else top
            mods.setdefault(mod, []).append((rest, i.file_size, i.CRC))
    return {m: tuple(sorted(v)) for m, v in mods.items()}


def _fmi_function(fmu, fname: str):
    """The stepping loop's way to call ``fname`` of an fmpy FMU object: the ctypes function
    itself when fmpy's per-call layer (``_FMU._call``) would only call it and check its
    status, else fmpy's method (a call logger is set, or ``_call`` or the method itself was
    replaced: by a spy or a timer, for instance). Either returns the FMI status; fmpy's
    method has already raised for one above fmi2Warning, for the ctypes function the
    caller raises :func:`_status_error`. Saves two Python calls per FMI call (about 12 per
    controller sample)."""
    call = getattr(type(fmu), "_call", None)
    genuine = (getattr(call, "__module__", None) == "fmpy.fmi1"
               and getattr(call, "__qualname__", None) == "_FMU._call"
               and fname not in getattr(fmu, "__dict__", {}))
    f = getattr(fmu, "_functions", {}).get(fname)
    if (not genuine or fmu.fmiCallLogger is not None or f is None
            or f.restype is not ctypes.c_int):
        return getattr(fmu, fname, None)
    return f


def _status_error(fname: str, status: int) -> Exception:
    """What fmpy raises for an FMI status above fmi2Warning."""
    from fmpy import fmi1
    return fmi1.FMICallException(function=fname, status=status)


def _py_module_collisions(spec, models) -> list[str]:
    """pythonfmu FMUs share ``sys.modules``: two FMUs bringing different Python modules of
    the same name would make the second run the first one's code (or fail). Refused: within
    the system, and against the modules FMUs already loaded into this process. The same
    module (same files) twice is fine: it is the same code."""
    seen, problems = {}, []
    for c in spec.components:
        path = models[c.name].path
        for mod, fp in py_modules(path).items():
            where = f"{c.name} ({path.name})"
            if mod in seen and seen[mod][0] != fp:
                problems.append(f"components {seen[mod][1]} and {where} both bring a Python "
                                f"module named {mod!r} with different code: in one process the "
                                "second would run the first's code")
            elif mod in _PY_MODULES and _PY_MODULES[mod][0] != fp:
                problems.append(f"component {where} brings a Python module named {mod!r} that "
                                f"differs from the one {_PY_MODULES[mod][1]} already loaded into "
                                "this process: it would run the earlier code")
            seen.setdefault(mod, (fp, where))
    return problems


#: every logger ever made, kept alive: fmpy's logger proxy (``addLoggerProxy``) keeps one
#: process-wide pointer to the callbacks registered last, and an FMU that logs through it
#: after that logger was collected calls freed memory (a crash at some later point)
_LOGGERS: list = []


class _Logger:
    """fmi2 logger callback collecting the FMUs' messages."""

    def __init__(self, proxy: bool = True):
        """``proxy``: route the messages through fmpy's logger proxy, which formats
        printf-style arguments (the master's loggers do); without it the FMU's text arrives
        as is, with '%%' for '%'."""
        _LOGGERS.append(self)
        self._unescape = not proxy
        from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, \
            fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE
        from fmpy import calloc, free
        self.messages: list[tuple[str, int, str]] = []
        self.callbacks = fmi2CallbackFunctions()
        self._fn = fmi2CallbackLoggerTYPE(self._log)
        self.callbacks.logger = self._fn
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        if proxy:
            try:
                from fmpy.logging import addLoggerProxy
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
        for pick in (lambda st, msg: st >= 2 and not msg.startswith("Fatal py exception"),
                     lambda st, msg: st >= 2, lambda st, msg: True):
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


#: FMUs whose instances were freed but whose libraries stay loaded (see Instance.free)
_LOADED: list = []


class Instance:
    """One running FMU: batched value-reference lists, typed set/get, its life cycle."""

    def __init__(self, name: str, info: ModelInfo, unzipdir: Path, logger: _Logger):
        from fmpy.fmi2 import FMU2Slave
        self.name, self.info = name, info
        self.alive = False
        self.fatal = False            # returned fmi2Fatal: FMI allows nothing but freeing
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

    def set_values(self, values: dict[str, object]):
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
            self.fmu.terminate()
            self.events.append("terminated")
        except Exception as exc:  # noqa: BLE001 - free anyway
            self.events.append(f"terminate failed: {exc}")
            if getattr(exc, "status", None) == 4:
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


@dataclass
class _Exchange:
    """One connection group: outputs of ``src`` (vrs) to inputs of ``dst`` (vrs)."""
    src: str
    src_vrs: list[int]
    dst: str
    dst_vrs: list[int]
    level: int


class _Read:
    """One batched fmi2GetReal of a source in the stepping loop: every output it gives at
    that point (to the due destinations and, on a recorded point, to the recorder) in one
    call; ``runs`` copy slices of the values into the destinations' input buffers."""
    __slots__ = ("src", "vrs", "c_vrs", "buf", "n", "runs", "seen", "vals")

    def __init__(self, src: str, vrs: list[int]):
        self.src, self.vrs, self.n = src, list(vrs), len(vrs)
        self.c_vrs = (ctypes.c_uint * self.n)(*vrs)
        self.buf = (ctypes.c_double * self.n)()
        self.runs: list = []      # (_Set, first index here, first index there, length)
        self.seen: int | None = None    # the source's change count at the last read
        self.vals: list[float] = []     # the values of the last read


class _Set:
    """The batched fmi2SetReal of every connected input of one destination."""
    __slots__ = ("dst", "vrs", "c_vrs", "buf", "n", "dirty", "where")

    def __init__(self, dst: str, vrs: list[int]):
        self.dst, self.vrs, self.n = dst, list(vrs), len(vrs)
        self.c_vrs = (ctypes.c_uint * self.n)(*vrs)
        self.buf = (ctypes.c_double * self.n)()
        self.where = {vr: i for i, vr in enumerate(vrs)}
        self.dirty = True         # a source's new values are in buf, not yet set


def _runs(pairs):
    """(i, j) index pairs -> maximal runs (i0, j0, length) of consecutive i and j."""
    out = []
    for i, j in pairs:
        if out and out[-1][0] + out[-1][2] == i and out[-1][1] + out[-1][2] == j:
            out[-1][2] += 1
        else:
            out.append([i, j, 1])
    return [tuple(r) for r in out]


class Master:
    """Run an SSP system (see module docstring). Use as a context manager or call close()."""

    def __init__(self, spec: SystemSpec, overrides: dict[str, dict[str, object]] | None = None,
                 algorithm: str | None = None, workdir: Path | None = None,
                 step_timeout: float | None = None):
        self.spec = spec
        if step_timeout is not None and not (math.isfinite(step_timeout) and step_timeout >= 0):
            raise SystemFileError(f"step timeout {step_timeout!r} s must be >= 0 (0: none)")
        #: wall-clock seconds allowed per macro step and per initialization call (None/0: none)
        self.step_timeout = step_timeout or None
        self.algorithm = algorithm or spec.algorithm
        if self.algorithm not in ("gauss-seidel", "jacobi"):
            raise SystemFileError(f"unknown algorithm {self.algorithm!r} (gauss-seidel or jacobi)")
        self.overrides = overrides or {}
        self.models = load_models(spec)
        problems = check_system(spec, self.models) + _py_module_collisions(spec, self.models)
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
        self.logger = _Logger()
        self._own_workdir = workdir is None
        self.workdir = Path(tempfile.mkdtemp(prefix="deburr_run_")) if workdir is None else workdir
        self.N = 1
        for c in spec.components:
            self.N = self.N * c.step_divisor // math.gcd(self.N, c.step_divisor)
        self.h_micro = spec.macro_step / self.N
        self.every = {c.name: self.N // c.step_divisor for c in spec.components}
        self.h = {c.name: spec.macro_step / c.step_divisor for c in spec.components}
        lv = levels(spec, self.models)
        groups = {}
        for sc, sv, ec, ev in spec.connections:
            key = (lv[(sc, sv)], sc, ec)
            g = groups.setdefault(key, ([], []))
            g[0].append(self.models[sc].vars[sv].vr)
            g[1].append(self.models[ec].vars[ev].vr)
        self.exchanges = [_Exchange(sc, s, ec, d, level) for (level, sc, ec), (s, d) in sorted(groups.items())]
        self.columns = recorded_columns(spec, self.models)
        self._record_vrs = {}
        for cname, _, vr in self.columns:
            self._record_vrs.setdefault(cname, []).append(vr)
        self._record_len = [len(v) for v in self._record_vrs.values()]
        self._by_vr: dict[str, dict] = {}
        self._names = {c: {v.vr: v.name for v in m.vars.values() if v.type == "Real"}
                       for c, m in self.models.items()}
        #: life cycle of every instance (instantiated, terminated, freed, ...), kept after close
        self.lifecycle: dict[str, list[str]] = {}
        self.t = spec.start_time
        self.m = 0
        #: per (phase m mod N, recorded): (reads and sets, (name, instance, h) to step, rows)
        self._plan = None
        #: per instance, how often it stepped or had inputs set (its outputs may then change)
        self._changes: dict[str, int] = {}

    # ------------------------------------------------------------------ lifecycle
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        """Terminate and free every instance, whatever happened before. An interruption
        arriving meanwhile waits until all are freed, then is raised."""
        before = _PENDING[0] if _PENDING else None
        _SHIELD[0] += 1
        try:
            for name, inst in self.instances.items():
                inst.free()
                self.lifecycle[name] = list(inst.events)
            if self._own_workdir:
                shutil.rmtree(self.workdir, ignore_errors=True)
        finally:
            _SHIELD[0] -= 1
        if not _SHIELD[0] and _PENDING and _PENDING[0] is not before:
            raise _take_pending()

    def _fail(self, cname, what, exc, t):
        """Turn a failed FMI call into the error to raise: the pending interruption or
        timeout a signal handler raised inside the FMU, else a MasterError with the FMU's
        own message and the status it returned."""
        pending = _take_pending()
        status = getattr(exc, "status", None)
        inst = self.instances.get(cname)
        if inst is not None and status == 4:
            inst.fatal = True
        if isinstance(pending, StepTimeout):
            raise MasterError(f"{cname} did not finish {what} within the step timeout of "
                              f"{pending.seconds:g} s at t = {t:.9g} s: stopped", cname, t,
                              kind="timeout") from None
        if pending is not None:
            raise pending from None
        label = {1: "fmi2Warning", 2: "fmi2Discard", 3: "fmi2Error", 4: "fmi2Fatal"}.get(status)
        msg = self.logger.last(cname) or str(exc) or type(exc).__name__
        raise MasterError(f"{cname} failed in {what} at t = {t:.9g} s"
                          + (f" ({label})" if label else "") + f": {msg}", cname, t) from None

    def _nonfinite(self, cname, vrs, vals, t):
        if _PENDING:        # a timeout or interruption inside the FMU made its outputs NaN
            self._fail(cname, "getReal", None, t)
        names = self._names[cname]
        bad = [f"{names.get(vr, vr)} = {v!r}" for vr, v in zip(vrs, vals) if not math.isfinite(v)]
        raise MasterError(f"{cname} returned a non-finite output at t = {t:.9g} s: "
                          + ", ".join(bad), cname, t, kind="non-finite")

    def _call(self, cname, what, t, fn, *args, alarm=None):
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
        errors = [m for inst, st, m in self.logger.messages[n0:] if inst == cname and st >= 3]
        if errors:
            raise MasterError(f"{cname} failed in {what} at t = {t:.9g} s: {errors[0]}", cname, t)
        return out

    def initialize(self):
        """Instantiate, bind parameters, initialise with a consistent exchange."""
        t0 = self.spec.start_time
        with _Alarm(self.step_timeout) as alarm:
            try:
                self._initialize(t0, alarm)
            except StepTimeout as exc:
                _take_pending()
                raise MasterError(f"initialization did not finish within the step timeout of "
                                  f"{exc.seconds:g} s at t = {t0:.9g} s: stopped", None, t0,
                                  kind="timeout") from None
            except Abort:
                _take_pending()
                raise
        self.t, self.m = t0, 0

    def _initialize(self, t0, alarm):
        for c in self.spec.components:
            unzip = self.workdir / c.name
            safe_extract(self.models[c.name].path, unzip, "FMU")
            inst = self._call(c.name, "instantiate", t0, Instance, c.name, self.models[c.name],
                              unzip, self.logger, alarm=alarm)
            self.instances[c.name] = inst
            for mod, fp in py_modules(self.models[c.name].path).items():
                _PY_MODULES.setdefault(mod, (fp, f"{c.name} ({self.models[c.name].path.name})"))
        for c in self.spec.components:
            inst = self.instances[c.name]
            values = dict(c.parameters)
            values.update(self.overrides.get(c.name, {}))
            self._call(c.name, "setupExperiment", t0, lambda: inst.fmu.setupExperiment(
                startTime=t0, stopTime=None), alarm=alarm)
            self._call(c.name, "initialization (parameters)", t0, inst.set_values, values,
                       alarm=alarm)
            self._call(c.name, "enterInitializationMode", t0, inst.fmu.enterInitializationMode,
                       alarm=alarm)
        alarm.arm()
        self._initial_exchange(t0)
        alarm.disarm()
        for name, inst in self.instances.items():
            self._call(name, "exitInitializationMode", t0, inst.fmu.exitInitializationMode,
                       alarm=alarm)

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

    def _make_plan(self):
        """Start the stepping loop's plans afresh (made per phase on first use). One set
        object per destination (all its connected inputs, whichever phase) and one read
        object per (source, outputs, destinations' slots), shared by the phases, so that a
        source read at one phase is not read again at the next unless it changed."""
        self._plan = {}
        self._changes = {n: 0 for n in self.instances}
        self._gs = self.algorithm == "gauss-seidel"
        into: dict[str, list[int]] = {}
        for ex in self.exchanges:
            into.setdefault(ex.dst, []).extend(ex.dst_vrs)
        self._sets = {d: _Set(d, vrs) for d, vrs in into.items()}
        self._reads: dict[tuple, _Read] = {}
        self._fns = {n: tuple(_fmi_function(inst.fmu, f) for f in
                              ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep"))
                     for n, inst in self.instances.items()}

    def _plan_for(self, phase: int, record: bool):
        """The plan of a phase (made on first use, kept for the run)."""
        plan = self._plan.get((phase, record))
        if plan is None:
            plan = self._plan[(phase, record)] = self._phase_plan(phase, record)
        return plan

    def _phase_plan(self, phase: int, record: bool):
        """What a micro step of phase ``m mod N`` does: (actions, steps, rows).

        ``actions``: batched reads (one fmi2GetReal per source: every output the due
        destinations take and, with ``record``, every recorded output) and batched sets (one
        fmi2SetReal per destination), ordered so that each direct feedthrough is respected:
        Gauss-Seidel reads a source after the inputs its read outputs depend on are set
        (ModelStructure dependencies), and sets a destination after all its sources are read;
        Jacobi reads every source before setting any input. The values are those of the
        exchange one connection at a time in dependency order (:meth:`_exchange`). Where
        one read per source cannot satisfy the dependencies (a source whose outputs are on
        both sides of another component's feedthrough), the reads and sets are made per
        dependency level instead, as in :meth:`_exchange`.
        ``steps``: (name, instance, h) of the due components. ``rows``: the reads whose
        first values are the recorded columns, in column order (None: read them apart)."""
        due = self._due(phase)
        exs = [ex for ex in self.exchanges if ex.dst in due]
        plan = self._merged_plan(exs, record and self._gs)
        if plan is None:
            plan = self._level_plan(exs), None
        actions, rows = plan
        steps = [(n, inst, self.h[n], self._fns[n][2]) for n, inst in self.instances.items()
                 if n in due]
        return actions, steps, rows

    def _action(self, is_read: bool, obj):
        """A plan entry: (is_read, the read or set object, its FMU, the FMI function)."""
        name = obj.src if is_read else obj.dst
        return is_read, obj, self.instances[name].fmu, self._fns[name][0 if is_read else 1]

    def _wire(self, need: dict[str, list[int]], exs):
        """The read objects of ``need`` (source -> outputs to read) with the runs that copy
        their values into the destinations' set objects, and those set objects."""
        runs: dict[str, list] = {src: [] for src in need}
        sets = {}
        for ex in exs:
            st = sets[ex.dst] = self._sets[ex.dst]
            idx = {vr: i for i, vr in enumerate(need[ex.src])}
            runs[ex.src].extend((ex.dst, *r) for r in _runs(
                [(idx[s], st.where[d]) for s, d in zip(ex.src_vrs, ex.dst_vrs)]))
        reads = {}
        for src, vrs in need.items():
            key = (src, tuple(vrs), tuple(runs[src]))
            rd = self._reads.get(key)
            if rd is None:
                rd = self._reads[key] = _Read(src, vrs)
                rd.runs = [(self._sets[d], i, j, k) for d, i, j, k in runs[src]]
            reads[src] = rd
        return reads, sets

    def _depends_on(self, cname: str, out_vrs, in_vrs) -> bool:
        """Does any of the outputs ``out_vrs`` of ``cname`` depend on an input in ``in_vrs``?"""
        m = self.models[cname]
        by_vr = self._by_vr.setdefault(cname, {v.vr: v for v in m.vars.values()
                                               if v.type == "Real"})
        inputs = {by_vr[vr].name for vr in in_vrs}
        for vr in out_vrs:
            v = by_vr[vr]
            deps = v.depends if v.depends is not None else [i.name for i in m.inputs]
            if inputs.intersection(deps):
                return True
        return False

    @staticmethod
    def _needs(exs, first: dict[str, list[int]] | None = None) -> dict[str, list[int]]:
        """Source -> the outputs to read for ``exs`` (once each), after ``first``'s."""
        need = {c: list(vrs) for c, vrs in (first or {}).items()}
        for ex in exs:
            lst = need.setdefault(ex.src, [])
            lst.extend(vr for vr in dict.fromkeys(ex.src_vrs) if vr not in lst)
        return need

    def _merged_plan(self, exs, record: bool):
        reads, sets = self._wire(self._needs(exs, self._record_vrs if record else None), exs)
        inst = self.instances
        if not self._gs:
            return ([self._action(True, r) for r in reads.values()]
                    + [self._action(False, s) for s in sets.values()]), None
        before = {(True, n): set() for n in reads}
        before.update({(False, n): set() for n in sets})
        for ex in exs:
            before[(False, ex.dst)].add((True, ex.src))
        for n, rd in reads.items():
            if n in sets and self._depends_on(n, rd.vrs, sets[n].vrs):
                before[(True, n)].add((False, n))
        order = {n: i for i, n in enumerate(inst)}
        done, actions = set(), []
        while len(done) < len(before):
            ready = [a for a in before if a not in done and before[a] <= done]
            if not ready:
                return None               # one read per source cannot respect the order
            a = min(ready, key=lambda a: (not a[0], order[a[1]]))
            done.add(a)
            actions.append(self._action(a[0], reads[a[1]] if a[0] else sets[a[1]]))
        rows = [reads[c] for c in self._record_vrs] if record else None
        return actions, rows

    def _level_plan(self, exs):
        """Gauss-Seidel with reads per (source, dependency level) and sets per
        (destination, level), level by level: the order of :meth:`_exchange`."""
        actions = []
        for level in sorted({ex.level for ex in exs}):
            at = [ex for ex in exs if ex.level == level]
            reads, sets = self._wire(self._needs(at), at)
            actions += [self._action(True, r) for r in reads.values()]
            actions += [self._action(False, s) for s in sets.values()]
        return actions

    def _transfer(self, actions, t: float):
        """Carry out a plan's reads and sets. A read is skipped when its source has neither
        stepped nor had an input set since this read last ran: its outputs are then the
        same (FMI 2.0: outputs change only through doStep or inputs), and so are the values
        in the buffers it fills; a set is skipped when none of its sources was read anew."""
        changes = self._changes
        isfinite = math.isfinite
        for is_read, a, fmu, fn in actions:
            if is_read:
                n_src = changes[a.src]
                if a.seen == n_src:
                    continue
                try:
                    status = fn(fmu.component, a.c_vrs, a.n, a.buf)
                    if status > 1:
                        raise _status_error("fmi2GetReal", status)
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
                    status = fn(fmu.component, a.c_vrs, a.n, a.buf)
                    if status > 1:
                        raise _status_error("fmi2SetReal", status)
                except Exception as exc:  # noqa: BLE001
                    self._fail(a.dst, "setReal", exc, t)
                a.dirty = False
                changes[a.dst] += 1

    def _exchange(self, due: set[str], gauss_seidel: bool, t: float):
        inst = self.instances
        self._plan = None             # the stepping loop's transfer state starts afresh
        isfinite = math.isfinite
        def get(ex):
            try:
                vals = inst[ex.src].fmu.getReal(ex.src_vrs)
            except Exception as exc:  # noqa: BLE001
                self._fail(ex.src, "getReal", exc, t)
            if not all(map(isfinite, vals)):
                self._nonfinite(ex.src, ex.src_vrs, vals, t)
            return vals

        def put(ex, vals):
            try:
                inst[ex.dst].fmu.setReal(ex.dst_vrs, vals)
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
                vals = self.instances[cname].fmu.getReal(vrs)
            except Exception as exc:  # noqa: BLE001
                self._fail(cname, "getReal", exc, self.t)
            if not all(map(math.isfinite, vals)):
                self._nonfinite(cname, vrs, vals, self.t)
            row.extend(vals)
        return row

    def get_parameter(self, component: str, name: str) -> float:
        """Current value of a Real variable of a component."""
        var = self.models[component].vars[name]
        return self.instances[component].fmu.getReal([var.vr])[0]

    def time_at(self, m: int) -> float:
        return self.spec.start_time + m * self.h_micro

    def _due(self, m: int) -> set[str]:
        return {n for n, k in self.every.items() if m % k == 0}

    def advance(self, record=None):
        """One micro step from t_m: exchange among the due components, optionally hand the
        values at t_m to ``record(t, row)``, then step the due components."""
        m, t = self.m, self.time_at(self.m)
        if self._plan is None:
            self._make_plan()
        actions, steps, rows = self._plan_for(m % self.N, record is not None)
        self._transfer(actions, t)
        if record is not None:
            if rows is None:
                record(t, self.sample())
            else:
                row = []
                for r, k in zip(rows, self._record_len):
                    row += r.vals[:k]
                record(t, row)
        changes = self._changes
        for name, inst, h, fn in steps:
            fmu = inst.fmu
            changes[name] += 1
            try:
                status = fn(fmu.component, t, h, 1)
                if status > 1:
                    raise _status_error("fmi2DoStep", status)
            except Exception as exc:  # noqa: BLE001
                self._fail(name, "doStep", exc, t)
        self.m = m + 1
        self.t = self.time_at(self.m)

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
        pending = _PENDING
        _RUNNING[0] += 1
        with _Alarm(self.step_timeout) as alarm:
            try:
                while self.m < n_total:
                    if pending:                 # an interruption requested (interrupt_handlers)
                        raise _take_pending()
                    if self.m % N == 0:
                        alarm.arm()
                    self.advance(rec if (rec is not None and self.m % every == 0) else None)
                    if progress is not None and self.m % N == 0:
                        progress(self.m / n_total)
                if rec is not None:
                    self.sync()
                    rec(self.t, self.sample())
            except StepTimeout as exc:      # raised in the master's own code, not in an FMU
                _take_pending()
                raise MasterError(f"the macro step from t = {self.t:.9g} s did not finish "
                                  f"within the step timeout of {exc.seconds:g} s: stopped",
                                  None, self.t, kind="timeout") from None
            except Abort:
                _take_pending()
                raise
            finally:
                _RUNNING[0] -= 1

    def sync(self):
        """Exchange at the current point without stepping, so that direct-feedthrough
        outputs are those of the current instant (what the next step will also see)."""
        if self._plan is None:
            self._make_plan()
        self._transfer(self._plan_for(self.m % self.N, False)[0], self.t)

    # ------------------------------------------------------------------ state
    STATE_FORMAT = "deburr-master-state/1"

    def check_state_support(self) -> None:
        """Raise StateError unless every FMU can get, set and serialize its state."""
        for name, m in self.models.items():
            cs = m.md.coSimulation
            if not (cs.canGetAndSetFMUstate and cs.canSerializeFMUstate):
                raise StateError(f"component {name} cannot save its state: its FMU declares "
                                 "canGetAndSetFMUstate / canSerializeFMUstate false")

    def get_state(self) -> bytes:
        """The state of the whole co-simulation at the current point: every FMU's
        serialized FMU state (fmi2GetFMUstate + fmi2SerializeFMUstate) and the master's
        step index, as JSON bytes. :meth:`set_state` on a fresh, initialized master of the
        same system continues from here exactly."""
        self.check_state_support()
        comps = {}
        for name, inst in self.instances.items():
            state = self._call(name, "getFMUstate", self.t, inst.fmu.getFMUstate)
            try:
                data = self._call(name, "serializeFMUstate", self.t, inst.fmu.serializeFMUstate,
                                  state)
            finally:
                try:
                    inst.fmu.freeFMUstate(state)
                except Exception:  # noqa: BLE001 - the state is copied already
                    pass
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
            state = self._call(name, "deSerializeFMUstate", st["time"],
                               inst.fmu.deSerializeFMUstate, data)
            try:
                self._call(name, "setFMUstate", st["time"], inst.fmu.setFMUstate, state)
            finally:
                try:
                    inst.fmu.freeFMUstate(state)
                except Exception:  # noqa: BLE001
                    pass
        self._plan = None             # restored states: every transfer is made afresh
        self.m = int(st["m"])
        self.t = self.time_at(self.m)
