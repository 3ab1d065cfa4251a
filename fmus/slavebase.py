"""The thin pythonfmu layer shared by the FMU slaves.

A slave declares its interface with :meth:`DeburrSlave.add_params` (a parameter record of
``fmus/params.py``) and :meth:`DeburrSlave.add_real`, and implements ``configure``, ``step``
(t, h) [s] and optionally ``evaluate``; its inputs and outputs are the flat float lists
``self.uv``, ``self.yv``. Everything else (FMI bookkeeping, error logging, state
save/restore, the modelDescription) lives here. The contract in full:
docs/pythonfmu.md, "The Python slave layer".
"""
from __future__ import annotations

import math
from enum import IntEnum

import numpy as np
from pythonfmu import (DefaultExperiment, Fmi2Slave, Fmi2Causality, Fmi2Variability, Fmi2Initial,
                       Real, String)
from pythonfmu.enums import Fmi2Status

from . import params as _params
from .copies import report_many_copies
from .fmi2states import C, Fmi2States, I, M, Refused, check_instantiation
from .hostlog import HostLogger, built_with
from .modeldescription import describe

#: handles that keep this FMU's own binary loaded (see pin_binary)
_PINNED: list = []


def pin_binary(resources: str | None, model_name: str) -> None:
    """Mark the FMU's already-loaded binary RTLD_NODELETE, so that a host's dlclose
    (fmpy's freeInstance, libcosim's unload) never unmaps it while this interpreter
    still holds objects it created: unmapping it made the host crash later, at garbage
    collection. Linux only; anything else is left as it is."""
    import ctypes
    import os
    from pathlib import Path
    flags = getattr(os, "RTLD_NOLOAD", None), getattr(os, "RTLD_NODELETE", None)
    if resources is None or None in flags:
        return
    lib = Path(resources).parent / "binaries" / "linux64" / f"{model_name}.so"
    if not lib.exists():
        return
    try:
        _PINNED.append(ctypes.CDLL(str(lib), mode=os.RTLD_NOW | flags[0] | flags[1]))
    except OSError:   # not loaded from there (e.g. the build instantiating the class)
        pass

class Kind(IntEnum):
    """The kind of a Real variable in DeburrSlave._real_vr: its index into the stores
    (p, uv, yv, c) of get_real and set_real."""
    PARAMETER = 0
    INPUT = 1
    OUTPUT = 2
    CALCULATED = 3


_PARAMETER, _INPUT, _OUTPUT, _CALCULATED = Kind
#: the kinds a failed instance cannot give a value of
_COMPUTED = frozenset((_OUTPUT, _CALCULATED))
_KIND = {"input": _INPUT, "output": _OUTPUT, "calculatedParameter": _CALCULATED}

_CAUSALITY = {"input": Fmi2Causality.input, "output": Fmi2Causality.output,
              "parameter": Fmi2Causality.parameter,
              "calculatedParameter": Fmi2Causality.calculatedParameter,
              "local": Fmi2Causality.local}


#: the paper scenario's controller period and coupling step T (s)
PAPER_T = 1.0 / 300.0


def alone(step_size: float = PAPER_T) -> DefaultExperiment:
    """The DefaultExperiment of a component FMU: 1 s alone from the cell's start pose (its
    defaults, fmus/startpose.py), stepped with ``step_size`` (a sampled FMU's period T)."""
    return DefaultExperiment(start_time=0.0, stop_time=1.0, step_size=step_size)


class ModelError(Exception):
    """A model-level failure with a message meant for the user."""


class DeburrSlave(Fmi2States, Fmi2Slave):
    """Base class of the deburr FMU slaves (see module docstring)."""

    author = "deburr developers"
    license = "MIT"
    version = "0.1.0"

    #: outputs are direct functions of the inputs at the same instant
    FEEDTHROUGH = False
    #: re-evaluate the feedthrough outputs after a step (new state, same inputs); a
    #: sampled law sets this False: after doStep its outputs keep the held sample value
    #: until new inputs arrive
    REEVALUATE_AFTER_STEP = True
    #: outputs computed on read after a step, per group (see the module docstring)
    LAZY_OUTPUTS = False
    #: output name -> group of LAZY_OUTPUTS (outputs not listed: group None)
    LAZY_GROUPS: dict[str, str] = {}
    #: attributes holding hidden state (numpy arrays, floats, ints) saved by get/setFMUstate
    STATE_ATTRS: tuple[str, ...] = ()
    #: hidden attributes every slave may have, saved too when present (the start time
    #: ``setup_experiment`` received)
    _COMMON_STATE_ATTRS: tuple[str, ...] = ("t0",)
    #: the slave's step refuses an input that is not finite itself (a sampled law:
    #: ``fmus/sampling.py`` check_step, in its words); the others' inputs are checked here
    STEP_CHECKS_INPUTS = False

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        # pythonfmu 0.7.0 drops a slave's messages unless loggingOn and its categories allow
        # them (pythonfmu-export/src/pythonfmu/Logger.hpp, PyLogger::log): see log below
        version = built_with(self.resources)
        self._host_log = HostLogger.of(kwargs.get("logger"), self.instance_name, version)
        self._fmi2_begin(self._host_log, version, kwargs.get("logger") is not None)
        check_instantiation(self, kwargs.get("logger"), version)
        pin_binary(self.resources, type(self).__name__)
        report_many_copies(self)
        self.fmi_units: dict[str, str] = {}
        self._record_cls = None
        self.p: dict[str, float] = {}
        #: every Real input, in the order of declaration (see the module docstring)
        self.uv: list[float] = []
        #: input name -> (index of its first element in uv, size or None for a scalar)
        self._uslot: dict[str, tuple[int, int | None]] = {}
        #: the FMI name of each element of uv (``tau[1]``, ...), for the messages
        self._uv_names: list[str] = []
        #: every Real output, in the order of declaration (see the module docstring)
        self.yv: list[float] = []
        #: output name -> (index of its first element in yv, size or None for a scalar)
        self._yslot: dict[str, tuple[int, int | None]] = {}
        self.c: dict[str, np.ndarray | float] = {}
        self.params = None
        self.fmi_feedthrough: dict[str, bool] = {}
        self._dirty = True
        self._stale = True
        self._in_init = True
        #: why this instance cannot run (invalid parameters, a failed evaluation), or None
        self._failure: str | None = None
        #: LAZY_OUTPUTS: the groups not evaluated since the last step (empty otherwise)
        self._pending: set = set()
        self._lazy_all: frozenset | None = None
        # value reference -> (kind, name, index) of the Real variables declared here, for
        # the batched get_real / set_real below (kind: a Kind; index: the array element, for
        # an input or an output its index in uv or yv); other variables take pythonfmu's
        # generic path
        self._real_vr: dict[int, tuple[int, str, int | None]] = {}
        #: get_real / set_real plans per tuple of value references (see _real_plan)
        self._get_plans: dict[tuple, object] = {}
        self._set_plans: dict[tuple, object] = {}
        #: the last list of value references read / set and its plan
        self._last_get: tuple = (None, None)
        self._last_set: tuple = (None, None)

    def log(self, msg: str, status: Fmi2Status = Fmi2Status.ok, category: str | None = None,
            debug=None):
        """pythonfmu's ``log``, but an error or a discard reaches the host whatever loggingOn
        says (as the Reference-FMUs log errors): straight to the host's logger callback when
        pythonfmu's own way would drop it (fmus/hostlog.py); the rest as pythonfmu does."""
        log = self._host_log
        if status >= Fmi2Status.discard and log is not None and not log.passes():
            log.send(status, category or f"logStatus{status.name.capitalize()}", msg)
            return
        super().log(msg, status, category)

    # ------------------------------------------------------------------ declaration
    def add_params(self, record_cls, skip: tuple[str, ...] = ()):
        """Expose every field of a parameter record as an FMI parameter (fixed)."""
        self._record_cls = record_cls
        default = record_cls()
        for f in _params.fields(record_cls):
            if f.name in skip:
                continue
            m = f.metadata
            self.p[f.name] = getattr(default, f.name)
            if m.get("causality", "parameter") != "parameter":
                continue
            self.fmi_units[f.name] = m["unit"]
            var = Real(
                f.name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                description=m["doc"] + (f" [source: {m['source']}]" if m["source"] else ""),
                getter=(lambda n=f.name: float(self.p[n])),
                setter=(lambda v, n=f.name: self._set_param(n, v)))
            self.register_variable(var)
            self._real_vr[var.value_reference] = (_PARAMETER, f.name, None)

    def add_string(self, name: str, doc: str):
        """Expose the String field ``name`` of the record as an FMI String parameter (fixed),
        at its record's default (a string field has no unit: :func:`fmus.params.fields`
        leaves it out of :meth:`add_params`)."""
        self.p[name] = getattr(self._record_cls(), name)
        self.register_variable(String(
            name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
            description=doc, getter=lambda: self.p[name],
            setter=lambda v: self._set_param(name, v)))
        self.fmi_units[name] = ""

    def add_real(self, name: str, causality: str, unit: str, doc: str, size: int | None = None,
                 start=0.0, discrete: bool = False, feedthrough: bool | None = None):
        """Declare a Real input / output / calculatedParameter, scalar or ``name[1..size]``.
        ``start``: a float, or for an array one float per element; ``feedthrough``
        (outputs): depends directly on the inputs (default FEEDTHROUGH)."""
        starts = [float(v) for v in start] if isinstance(start, (tuple, list)) else \
            [float(start)] * (size or 1)
        if len(starts) != (size or 1):
            raise ValueError(f"{name}: {len(starts)} start values for {size or 1} elements")
        store = self.c
        if causality == "calculatedParameter":
            variability, initial = Fmi2Variability.fixed, Fmi2Initial.calculated
        else:
            variability = Fmi2Variability.discrete if discrete else Fmi2Variability.continuous
            initial = None
        if causality in ("input", "output"):
            flat, slots = (self.uv, self._uslot) if causality == "input" else \
                (self.yv, self._yslot)
            j0 = len(flat)
            slots[name] = (j0, size)
            flat.extend(starts)
        elif size is None:
            store[name] = starts[0]
        else:
            store[name] = np.array(starts)
        names = [(name, None)] if size is None else \
            [(f"{name}[{i + 1}]", i) for i in range(size)]
        for fmi_name, i in names:
            self.fmi_units[fmi_name] = unit
            if causality == "output":
                self.fmi_feedthrough[fmi_name] = self.FEEDTHROUGH if feedthrough is None else feedthrough
            if causality == "input":
                i = j0 + (i or 0)                 # its index in uv
                self._uv_names.append(fmi_name)
                getter = (lambda j=i: float(self.uv[j]))
                setter = (lambda v, j=i: self._set_input(j, v))
            elif causality == "output":
                i = j0 + (i or 0)                 # its index in yv
                getter = (lambda n=name, j=i: self._read_output(n, j))
                setter = None
            else:
                getter = (lambda n=name: float(self.c[n])) if i is None else \
                    (lambda n=name, i=i: float(self.c[n][i]))
                setter = None
            var = Real(fmi_name, causality=_CAUSALITY[causality], variability=variability,
                       initial=initial, description=doc, getter=getter, setter=setter)
            if causality == "input":
                var.start = self.uv[i]        # its start value, set in uv above
            self.register_variable(var, nested=False)
            self._real_vr[var.value_reference] = (_KIND[causality], name, i)

    def to_xml(self, model_options: dict | None = None):
        """The modelDescription (pythonfmu builds it at build time): pythonfmu's, with the
        units, structure and start values this slave declares (see the module docstring)."""
        return describe(super().to_xml(model_options or {}), self)

    # ------------------------------------------------------------------ values
    def _set_param(self, name, value):
        self.p[name] = value
        self._dirty = True

    def _set_input(self, j, value):
        self.uv[j] = float(value)
        self._stale = True

    def _read_output(self, name, j):
        self._refresh(evaluate=True)
        if self._pending:
            self._evaluate_pending(name)
        return float(self.yv[j])

    def out_slice(self, name: str) -> slice:
        """Where output ``name`` lives in ``self.yv`` (a scalar: a slice of one)."""
        j, size = self._yslot[name]
        return slice(j, j + (size or 1))

    def in_slice(self, name: str) -> slice:
        """Where input ``name`` lives in ``self.uv`` (a scalar: a slice of one)."""
        j, size = self._uslot[name]
        return slice(j, j + (size or 1))

    @property
    def u(self) -> dict:
        """The inputs by name (floats, arrays for array inputs): a copy, for reading."""
        uv = self.uv
        return {n: (float(uv[j]) if size is None else np.array(uv[j:j + size]))
                for n, (j, size) in self._uslot.items()}

    @property
    def y(self) -> dict:
        """The outputs by name (floats, arrays for array outputs): a copy, for reading."""
        yv = self.yv
        return {n: (float(yv[j]) if size is None else np.array(yv[j:j + size]))
                for n, (j, size) in self._yslot.items()}

    def _refresh(self, evaluate: bool):
        """Configure if parameters changed, evaluate the outputs if inputs changed. Never
        raises: pythonfmu 0.7.0 turns an escaping exception into fmi2Fatal and then
        releases the slave's Python objects twice (``cleanPyObject`` in its error path and
        again in its destructor), which crashes the host process later. A failure is
        logged at error level, the outputs become NaN and every later step is refused."""
        try:
            if self._dirty:
                self._configure()
            if (evaluate and self._stale and self._failure is None
                    and (self.FEEDTHROUGH or self._in_init)):
                bad = self._bad_input()
                if bad:
                    self._fail_instance(bad)
                    return
                self.evaluate()
                self._stale = False
        except BaseException as exc:  # noqa: BLE001 - see the docstring
            self._fail_instance(f"{type(exc).__name__}: {exc}")

    def _bad_input(self) -> str:
        """The first input that is not a finite number, in words ("" if none): no output
        is computed from it and no step taken."""
        uv = self.uv
        if math.isfinite(sum(uv)):
            return ""
        for name, v in zip(self._uv_names, uv):
            if not math.isfinite(v):
                return f"input {name} = {_params.plain(v)} is not a finite number"
        return ""      # the sum overflowed: every input is finite

    def _mark_pending(self):
        """LAZY_OUTPUTS: every output group is to be evaluated on its next read."""
        if self._lazy_all is None:
            self._lazy_all = frozenset(self.LAZY_GROUPS.get(n) for n in self._yslot)
        self._pending = set(self._lazy_all)

    def _evaluate_pending(self, name):
        """LAZY_OUTPUTS: evaluate the group of output ``name`` if not done since the last
        step. Never raises (as _refresh)."""
        self._evaluate_group(self.LAZY_GROUPS.get(name))

    def _evaluate_group(self, g):
        if g in self._pending:
            self._pending.discard(g)
            if self._failure is None:
                try:
                    self.evaluate_lazy(g)
                except BaseException as exc:  # noqa: BLE001 - see _refresh
                    self._fail_instance(f"{type(exc).__name__}: {exc}")

    def _fail_instance(self, why: str):
        if self._failure is None:
            self._failure = why
            self.log(f"{type(self).__name__} '{self.instance_name}': {why}", Fmi2Status.error)
        self._dirty = False
        self._stale = False
        self._pending = set()
        self.yv[:] = [math.nan] * len(self.yv)

    def _real_plan(self, key: tuple):
        """How to read or write the Real variables ``key`` (value references) in one pass:
        (segments, kinds, lazy groups) or None for a variable not declared here. A segment
        (kind, name, i0, i1) is a scalar (i0 None) or the slice [i0:i1] of an array; for
        inputs and outputs always a slice of uv or yv, consecutive ones in one segment."""
        tab = self._real_vr
        segs, kinds, groups = [], set(), {}
        for vr in key:
            e = tab.get(vr)
            if e is None:
                return None
            kind, name, i = e
            kinds.add(kind)
            if kind == _OUTPUT:
                groups.setdefault(self.LAZY_GROUPS.get(name))    # in order of first read
            if kind in (_INPUT, _OUTPUT):
                name = None                                        # one list: uv or yv
            last = segs[-1] if segs else None
            if (i is not None and last is not None and last[0] == kind and last[1] == name
                    and last[3] == i):
                segs[-1] = (kind, name, last[2], i + 1)
            else:
                segs.append((kind, name, i, None if i is None else i + 1))
        return tuple(segs), frozenset(kinds), tuple(groups)

    def get_real(self, vrs):
        """Batched fmi2GetReal: the same values as pythonfmu's loop over the getters
        (configure once if parameters changed, evaluate the outputs once if inputs changed,
        the lazy output groups read), without a Python call per variable: the plan of each
        list of value references is made once (contiguous array elements as one slice)."""
        last = self._last_get
        if vrs == last[0]:        # a host reads the same list again and again: compare it
            plan = last[1]
        else:
            key = tuple(vrs)
            plan = self._get_plans.get(key)
            if plan is None:
                plan = self._get_plans[key] = self._real_plan(key) or False
            self._last_get = (list(vrs), plan)
        if plan is False:         # a variable not declared through add_real / add_params
            return super().get_real(vrs)
        segs, kinds, groups = plan
        if self._dirty or (self._stale and _OUTPUT in kinds):
            self._refresh(evaluate=_OUTPUT in kinds)
        if self._pending and _OUTPUT in kinds:
            for g in groups:
                if g in self._pending:
                    self._evaluate_group(g)
        if (self._failure is not None and not kinds.isdisjoint(_COMPUTED)
                and self._fmi2_state & (M | C)):
            # (after a failure the standard's values are for debugging only: NaN, as they are)
            raise Refused(f"{type(self).__name__} '{self.instance_name}': the outputs cannot be "
                          f"computed: {self._failure}")
        if len(segs) == 1 and segs[0][0] == _OUTPUT:    # consecutive outputs: one slice
            _, _, i0, i1 = segs[0]
            return self.yv[i0:i1]
        stores = (self.p, None, None, self.c)
        out = []
        flat = (None, self.uv, self.yv)
        for kind, name, i0, i1 in segs:
            if kind == _INPUT or kind == _OUTPUT:
                out += flat[kind][i0:i1]
                continue
            v = stores[kind][name]
            if i0 is None:
                out.append(float(v))
            else:
                out += v[i0:i1].tolist()
        return out

    def set_real(self, vrs, values):
        """Batched fmi2SetReal (the same effect as pythonfmu's loop over the setters)."""
        last = self._last_set
        if vrs == last[0]:
            plan = last[1]
        else:
            key = tuple(vrs)
            plan = self._set_plans.get(key)
            if plan is None:
                plan = self._real_plan(key)
                if plan is not None and not plan[1] <= {_PARAMETER, _INPUT}:
                    plan = None               # not settable: pythonfmu's path says so
                plan = self._set_plans[key] = plan or False
            self._last_set = (list(vrs), plan)
        if plan is False:
            return super().set_real(vrs, values)
        if len(values) != len(vrs):
            raise Refused(f"{len(values)} values for {len(vrs)} value references")
        segs, kinds, _ = plan
        if _PARAMETER in kinds and not self._fmi2_state & (I | M):
            self._settable(vrs, Real)          # refuses: fixed after initialization
        if len(segs) == 1 and segs[0][0] == _INPUT:     # consecutive inputs: one slice
            _, _, i0, i1 = segs[0]
            self.uv[i0:i1] = map(float, values)
            self._stale = True
            return
        j = 0
        uv = self.uv
        for kind, name, i0, i1 in segs:
            if kind == _PARAMETER:          # parameters are scalars
                self._set_param(name, values[j])
                j += 1
            else:                           # inputs: a slice of uv
                n = i1 - i0
                uv[i0:i1] = map(float, values[j:j + n])
                j += n
        if _INPUT in kinds:
            self._stale = True

    def _configure(self):
        try:
            rec = self._record_cls(**self.p) if self._record_cls else None
            if rec is not None:
                _params.check(rec)
            self.params = rec
            self.configure()
            if self.LAZY_OUTPUTS:
                self._mark_pending()
        except (ValueError, ModelError) as exc:
            self._failure = None
            self._fail_instance(f"invalid parameters: {exc}")
            return
        self._failure = None
        self._dirty = False

    # ------------------------------------------------------------------ FMI hooks
    def exit_initialization_mode(self):
        self._refresh(evaluate=True)
        bad = self._bad_input() if self._failure is None else ""
        if bad:                         # a start value no output read has used
            self._fail_instance(bad)
        self._in_init = False
        if self._failure is not None:   # said again, for hosts that read the log per call
            raise Refused(f"{type(self).__name__} '{self.instance_name}': initialization "
                          f"failed: {self._failure}")

    def do_step(self, current_time: float, step_size: float) -> bool:
        # Everything inside the try, BaseException too (a host's timeout or Ctrl-C raised
        # here by its signal handler): pythonfmu turns an escaping exception into fmi2Fatal,
        # after which the instance can be neither terminated nor freed; fmi2Discard with the
        # message leaves it clean, and the host knows why it stopped.
        if self._dirty:
            self._refresh(evaluate=False)
        if self._failure is not None:
            self.log(f"{type(self).__name__} '{self.instance_name}' cannot step at t = "
                     f"{current_time!r} s: {self._failure}", Fmi2Status.error)
            return False
        bad = self._bad_input()
        if bad and not self.STEP_CHECKS_INPUTS:     # the strongest refusal pythonfmu allows
            self.log(f"{type(self).__name__} '{self.instance_name}' cannot step at t = "
                     f"{current_time!r} s: {bad}", Fmi2Status.error)
            return False
        try:
            if self._stale and self.FEEDTHROUGH and not bad:   # (else the step refuses it)
                self.evaluate()
            if self.LAZY_OUTPUTS:
                self._mark_pending()
            self.step(current_time, step_size)
            self._stale = self.REEVALUATE_AFTER_STEP
        except BaseException as exc:  # noqa: BLE001 - the host only sees the log and the status
            self.log(f"{type(self).__name__} '{self.instance_name}' failed at t = "
                     f"{current_time!r} s: {type(exc).__name__}: {exc}", Fmi2Status.error)
            return False
        if not self.LAZY_OUTPUTS and not _all_finite(self.yv):
            for n, v in self.y.items():
                if not np.all(np.isfinite(v)):
                    self.log(f"{type(self).__name__} '{self.instance_name}': output {n} is not "
                             f"finite at t = {current_time + step_size!r} s", Fmi2Status.error)
                    return False
        return True

    # ------------------------------------------------------------------ subclass API
    def configure(self):  # pragma: no cover - abstract
        raise NotImplementedError

    def step(self, t: float, h: float):  # pragma: no cover - abstract
        raise NotImplementedError

    def evaluate(self):
        """Outputs from the current inputs and state (default: nothing to do)."""

    def evaluate_lazy(self, group):  # pragma: no cover - abstract
        """LAZY_OUTPUTS: write the outputs of ``group`` from the current state (it may
        write other groups too and remove them from ``self._pending``)."""
        raise NotImplementedError

    # ------------------------------------------------------------------ FMU state
    def _get_fmu_state(self):
        def enc(v):
            if isinstance(v, np.ndarray):
                return {"__nd__": v.tolist()}
            if isinstance(v, (np.floating, np.integer)):
                return v.item()
            return v
        return {
            "p": dict(self.p), "dirty": self._dirty, "stale": self._stale, "in_init": self._in_init,
            "u": list(self.uv),
            "y": list(self.yv),
            "c": {k: enc(v) for k, v in self.c.items()},
            "hidden": {a: enc(getattr(self, a)) for a in self.STATE_ATTRS + self._COMMON_STATE_ATTRS
                       if hasattr(self, a)},
        }

    def _set_fmu_state(self, state):
        def dec(v):
            if isinstance(v, dict) and "__nd__" in v:
                return np.array(v["__nd__"], dtype=float)
            return v
        if len(state["u"]) != len(self.uv) or len(state["y"]) != len(self.yv):
            raise Refused("the FMU state to restore was saved by an FMU with other inputs or "
                          "outputs")
        self.p = dict(state["p"])
        if not state["dirty"]:
            self._configure()
        for k, v in state["c"].items():
            self.c[k] = dec(v)
        self.uv[:] = [float(v) for v in state["u"]]
        self.yv[:] = [float(v) for v in state["y"]]
        for a, v in state["hidden"].items():
            setattr(self, a, dec(v))
        self._dirty, self._stale, self._in_init = state["dirty"], state["stale"], state["in_init"]
        if self.LAZY_OUTPUTS and self._failure is None:
            self._mark_pending()        # the outputs of the restored state, on read


def _all_finite(values: list) -> bool:
    """True if every float of ``values`` is finite, else most likely False: the sum is
    NaN or +-Inf if one value is; a sum of finite values overflowing to Inf (|v| near
    1e308) also gives False, and the caller then checks each value exactly."""
    return math.isfinite(sum(values))
