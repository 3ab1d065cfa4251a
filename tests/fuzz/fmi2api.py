"""The whole FMI 2.0 co-simulation API of one FMU binary, called raw through ctypes, and the
executor of a call list: the host side of the call-sequence fuzzer.

A call is ``[name, args]``, JSON-serializable (``name`` an FMI 2.0 function, ``args`` a dict
of plain values: see :class:`Executor`), so that a sequence can be written down and replayed.
The executor passes exactly what a call says, NULL pointers and freed FMU states included;
it never passes an array shorter than its length argument, nor a freed instance (the
standard leaves both to the host, and no FMU can tell them from valid ones).
"""
from __future__ import annotations

import ctypes
import math
from ctypes import (POINTER, byref, c_char, c_char_p, c_double, c_int, c_size_t, c_uint,
                    c_void_p)
from pathlib import Path

from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2StepFinishedTYPE)

_P = c_void_p
_VR = POINTER(c_uint)
#: name -> (restype, argtypes) of every FMI 2.0 function a co-simulation FMU exports
SIGNATURES: dict[str, tuple] = {
    "fmi2GetTypesPlatform": (c_char_p, []),
    "fmi2GetVersion": (c_char_p, []),
    "fmi2SetDebugLogging": (c_int, [_P, c_int, c_size_t, POINTER(c_char_p)]),
    "fmi2Instantiate": (_P, [c_char_p, c_int, c_char_p, c_char_p,
                             POINTER(fmi2CallbackFunctions), c_int, c_int]),
    "fmi2FreeInstance": (None, [_P]),
    "fmi2SetupExperiment": (c_int, [_P, c_int, c_double, c_double, c_int, c_double]),
    "fmi2EnterInitializationMode": (c_int, [_P]),
    "fmi2ExitInitializationMode": (c_int, [_P]),
    "fmi2Terminate": (c_int, [_P]),
    "fmi2Reset": (c_int, [_P]),
    "fmi2GetReal": (c_int, [_P, _VR, c_size_t, POINTER(c_double)]),
    "fmi2GetInteger": (c_int, [_P, _VR, c_size_t, POINTER(c_int)]),
    "fmi2GetBoolean": (c_int, [_P, _VR, c_size_t, POINTER(c_int)]),
    "fmi2GetString": (c_int, [_P, _VR, c_size_t, POINTER(c_char_p)]),
    "fmi2SetReal": (c_int, [_P, _VR, c_size_t, POINTER(c_double)]),
    "fmi2SetInteger": (c_int, [_P, _VR, c_size_t, POINTER(c_int)]),
    "fmi2SetBoolean": (c_int, [_P, _VR, c_size_t, POINTER(c_int)]),
    "fmi2SetString": (c_int, [_P, _VR, c_size_t, POINTER(c_char_p)]),
    "fmi2GetFMUstate": (c_int, [_P, POINTER(c_void_p)]),
    "fmi2SetFMUstate": (c_int, [_P, c_void_p]),
    "fmi2FreeFMUstate": (c_int, [_P, POINTER(c_void_p)]),
    "fmi2SerializedFMUstateSize": (c_int, [_P, c_void_p, POINTER(c_size_t)]),
    "fmi2SerializeFMUstate": (c_int, [_P, c_void_p, POINTER(c_char), c_size_t]),
    "fmi2DeSerializeFMUstate": (c_int, [_P, POINTER(c_char), c_size_t, POINTER(c_void_p)]),
    "fmi2GetDirectionalDerivative": (c_int, [_P, _VR, c_size_t, _VR, c_size_t,
                                             POINTER(c_double), POINTER(c_double)]),
    "fmi2SetRealInputDerivatives": (c_int, [_P, _VR, c_size_t, POINTER(c_int),
                                            POINTER(c_double)]),
    "fmi2GetRealOutputDerivatives": (c_int, [_P, _VR, c_size_t, POINTER(c_int),
                                             POINTER(c_double)]),
    "fmi2DoStep": (c_int, [_P, c_double, c_double, c_int]),
    "fmi2CancelStep": (c_int, [_P]),
    "fmi2GetStatus": (c_int, [_P, c_int, POINTER(c_int)]),
    "fmi2GetRealStatus": (c_int, [_P, c_int, POINTER(c_double)]),
    "fmi2GetIntegerStatus": (c_int, [_P, c_int, POINTER(c_int)]),
    "fmi2GetBooleanStatus": (c_int, [_P, c_int, POINTER(c_int)]),
    "fmi2GetStringStatus": (c_int, [_P, c_int, POINTER(c_char_p)]),
}

#: the functions called on an instance (all but the three that have none)
INSTANCE_FUNCTIONS = [f for f in SIGNATURES
                      if f not in ("fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate")]


def _num(v) -> float:
    """A float of a call's JSON ("nan", "inf", "-inf" or a number)."""
    return float(v)


def _array(ctype, values):
    """A ctypes array of ``values`` (None: a NULL pointer)."""
    if values is None:
        return None
    return (ctype * max(len(values), 1))(*values)


class Executor:
    """Runs calls on one FMU binary and records what each returned and logged.

    Arguments of the calls (``args`` of ``[name, args]``):

    - ``inst``: the instance slot (0 or 1), or ``"null"`` for a NULL component;
    - fmi2Instantiate: ``name`` (str or None), ``type`` (0 Model Exchange, 1 co-simulation),
      ``guid`` (``"ok"``, ``"wrong"`` or None), ``res`` (``"ok"``, ``""`` or None: the
      resources URI), ``callbacks`` (``"ok"``, ``"null"``: no struct, ``"nologger"``),
      ``visible``, ``logging``;
    - fmi2SetDebugLogging: ``on``, ``cats`` (list of str, or None for NULL), ``n``;
    - fmi2SetupExperiment: ``tol_def``, ``tol``, ``start``, ``stop_def``, ``stop``;
    - get/set: ``vrs`` (list, or None for NULL), ``n`` (the length passed), ``values``
      (set: list, or None for NULL; strings may hold None), get: ``null_values`` (pass NULL);
    - FMU states: ``slot`` (an index of the executor's state slots), ``stale`` (pass the
      slot's pointer from before its last fmi2FreeFMUstate), ``garbage`` (a pointer to
      memory that is no state), ``null`` (a NULL state or pointer); serialized bytes live in
      ``buf`` slots, ``size`` ``"known"`` (the size last reported for the slot) or
      ``"short"``; ``mangle`` (fmi2DeSerializeFMUstate): ``"truncate"``, ``"garbage"``,
      ``"empty"``;
    - fmi2DoStep: ``t`` (``"now"``: the host's current time, else a number), ``h``, ``nsp``;
    - status functions: ``kind``, ``null_value``.

    The host's time: the start of the last fmi2SetupExperiment (0 before), advanced by every
    fmi2DoStep that returned fmi2OK, back to 0 at fmi2Reset, and the time of an FMU state
    at its fmi2SetFMUstate.
    """

    def __init__(self, library: Path, guid: str, resources: Path, model_identifier: str):
        self.lib = ctypes.CDLL(str(library))
        self.fn = {}
        for name, (res, args) in SIGNATURES.items():
            f = getattr(self.lib, name, None)
            if f is None:
                continue
            f.restype, f.argtypes = res, args
            self.fn[name] = f
        self.guid = guid
        self.resources_uri = Path(resources).resolve().as_uri()
        self.messages: list[tuple[int, str, str]] = []
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self._callbacks = fmi2CallbackFunctions()
        self._callbacks.logger = self._logger
        self._callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(_calloc)
        self._callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(_free)
        self._callbacks.stepFinished = fmi2StepFinishedTYPE()
        self._callbacks.componentEnvironment = None
        self._nologger = fmi2CallbackFunctions()
        self._nologger.allocateMemory = self._callbacks.allocateMemory
        self._nologger.freeMemory = self._callbacks.freeMemory
        self._nologger.stepFinished = fmi2StepFinishedTYPE()
        self.inst: dict[int, int] = {}           # slot -> component pointer
        self.has_logger: dict[int, bool] = {}
        self.time: dict[int, float] = {}
        self.states: dict[int, c_void_p] = {}     # state slots
        self.stale: dict[int, int] = {}           # a slot's pointer before it was freed
        self.state_time: dict[int, float] = {}
        self.sizes: dict[int, int] = {}
        self.bufs: dict[int, bytes] = {}
        self._garbage = (c_char * 4096)()         # memory that is no FMU state
        self._keep: list = []                     # strings the FMU may hold on to

    # ------------------------------------------------------------------ the host's logger
    def _log(self, env, name, status, category, message):
        self.messages.append((int(status), (category or b"").decode("utf-8", "replace"),
                              (message or b"").decode("utf-8", "replace")[:400]))

    # ------------------------------------------------------------------ one call
    def call(self, name: str, a: dict) -> dict:
        """Run one call; its record: ``status`` (None for a void function, "null" for a NULL
        component returned by fmi2Instantiate), ``messages`` logged during it, ``values``
        (fmi2GetReal: the values read, if fmi2OK), ``skipped`` if it needed an instance
        that the slot does not hold."""
        self.messages = []
        rec: dict = {}
        f = self.fn.get(name)
        if f is None:
            return {"skipped": f"{name} not exported"}
        if name == "fmi2GetTypesPlatform" or name == "fmi2GetVersion":
            rec["result"] = (f() or b"").decode()
            return rec
        if name == "fmi2Instantiate":
            return self._instantiate(f, a)
        slot = a.get("inst", 0)
        if slot == "null":
            comp = None
        elif slot in self.inst:
            comp = self.inst[slot]
        else:
            return {"skipped": "no instance"}
        method = getattr(self, "_" + name[4:], None)
        status = method(f, comp, a) if method else f(comp)
        if name == "fmi2FreeInstance":
            if slot != "null":
                del self.inst[slot]
            status = None
        rec["status"] = status if status is None or not isinstance(status, tuple) else status[0]
        if isinstance(status, tuple):
            rec["values"] = status[1]
        if slot != "null" and name == "fmi2DoStep" and rec["status"] == 0:
            self.time[slot] = self._t(a, slot) + _num(a["h"])
        return rec

    def _t(self, a, slot):
        return self.time.get(slot, 0.0) if a["t"] == "now" else _num(a["t"])

    def _instantiate(self, f, a):
        cb = {"ok": self._callbacks, "nologger": self._nologger, "null": None}[a["callbacks"]]
        guid = {"ok": self.guid, "wrong": "{00000000-0000-0000-0000-000000000000}",
                None: None}[a["guid"]]
        res = {"ok": self.resources_uri, "": "", None: None}[a["res"]]
        enc = (lambda s: None if s is None else s.encode())
        name = enc(a["name"])
        self._keep += [name, enc(guid), enc(res)]
        comp = f(name, a["type"], enc(guid), enc(res), byref(cb) if cb is not None else None,
                 a.get("visible", 0), a.get("logging", 0))
        slot = a.get("inst", 0)
        if comp:
            self.inst[slot] = comp
            self.has_logger[slot] = a["callbacks"] == "ok"
            self.time[slot] = 0.0
            return {"status": "instance"}
        return {"status": "null"}

    # ------------------------------------------------------------------ the functions
    def _SetDebugLogging(self, f, c, a):
        cats = a.get("cats")
        arr = None if cats is None else (c_char_p * max(len(cats), 1))(*[s.encode() for s in cats])
        return f(c, a["on"], a["n"], arr)

    def _SetupExperiment(self, f, c, a):
        st = f(c, a["tol_def"], _num(a["tol"]), _num(a["start"]), a["stop_def"], _num(a["stop"]))
        if st == 0 and a.get("inst", 0) != "null":
            self.time[a.get("inst", 0)] = _num(a["start"])
        return st

    def _Reset(self, f, c, a):
        st = f(c)
        if st == 0 and a.get("inst", 0) != "null":
            self.time[a.get("inst", 0)] = 0.0
        return st

    def _get(self, f, c, a, ctype, convert):
        vrs = a.get("vrs")
        n = a["n"]
        out = None if a.get("null_values") else (ctype * max(n, 1))()
        st = f(c, _array(c_uint, vrs), n, out)
        if st == 0 and out is not None:
            return st, [convert(out[i]) for i in range(n)]
        return st

    def _GetReal(self, f, c, a):
        return self._get(f, c, a, c_double, float)

    def _GetInteger(self, f, c, a):
        return self._get(f, c, a, c_int, int)

    def _GetBoolean(self, f, c, a):
        return self._get(f, c, a, c_int, int)

    def _GetString(self, f, c, a):
        return self._get(f, c, a, c_char_p, lambda b: None if b is None else b.decode("utf-8", "replace"))

    def _set(self, f, c, a, ctype, convert):
        values = a.get("values")
        arr = None if values is None else (ctype * max(len(values), 1))(*[convert(v) for v in values])
        self._keep.append(arr)
        return f(c, _array(c_uint, a.get("vrs")), a["n"], arr)

    def _SetReal(self, f, c, a):
        return self._set(f, c, a, c_double, _num)

    def _SetInteger(self, f, c, a):
        return self._set(f, c, a, c_int, int)

    def _SetBoolean(self, f, c, a):
        return self._set(f, c, a, c_int, int)

    def _SetString(self, f, c, a):
        return self._set(f, c, a, c_char_p, lambda s: None if s is None else s.encode())

    def _state(self, a):
        """The FMU state a call passes: a slot's, its stale pointer, garbage, or NULL."""
        if a.get("null"):
            return None
        if a.get("garbage"):
            return ctypes.addressof(self._garbage)
        if a.get("stale"):
            return self.stale.get(a["slot"])
        s = self.states.get(a["slot"])
        return s.value if s is not None else None

    def _GetFMUstate(self, f, c, a):
        if a.get("null"):
            return f(c, None)
        slot = a["slot"]
        s = self.states.setdefault(slot, c_void_p())
        st = f(c, byref(s))
        if st == 0:
            self.state_time[slot] = self.time.get(a.get("inst", 0), 0.0)
        return st

    def _SetFMUstate(self, f, c, a):
        st = f(c, self._state(a))
        slot = a.get("slot")
        if st == 0 and a.get("inst", 0) != "null" and slot in self.state_time:
            self.time[a.get("inst", 0)] = self.state_time[slot]
        return st

    def _FreeFMUstate(self, f, c, a):
        if a.get("null"):
            return f(c, None)
        slot = a["slot"]
        s = self.states.setdefault(slot, c_void_p())
        before = s.value
        if a.get("stale"):
            s = c_void_p(self.stale.get(slot))
        st = f(c, byref(s))
        if not a.get("stale") and before:
            self.stale[slot] = before
        return st

    def _SerializedFMUstateSize(self, f, c, a):
        size = None if a.get("null_size") else c_size_t(0)
        st = f(c, self._state(a), byref(size) if size is not None else None)
        if st == 0 and size is not None:
            self.sizes[a.get("slot", -1)] = size.value
        return st

    def _SerializeFMUstate(self, f, c, a):
        known = self.sizes.get(a.get("slot", -1), 0)
        size = known if a.get("size") == "known" else max(known // 2, 1)
        buf = None if a.get("null_bytes") else (c_char * max(size, 1))()
        st = f(c, self._state(a), buf, size)
        if st == 0 and buf is not None:
            self.bufs[a["buf"]] = bytes(buf[:size])
            self.state_time[("buf", a["buf"])] = self.state_time.get(a.get("slot"), 0.0)
        return st

    def _DeSerializeFMUstate(self, f, c, a):
        data = self.bufs.get(a["buf"], b"")
        mangle = a.get("mangle")
        if mangle == "truncate":
            data = data[:len(data) // 2]
        elif mangle == "garbage":
            data = bytes((i * 37 + 11) % 256 for i in range(max(len(data), 64)))
        elif mangle == "empty":
            data = b""
        buf = (c_char * max(len(data), 1)).from_buffer_copy(data.ljust(1, b"\0"))
        if a.get("null"):
            return f(c, buf, len(data), None)
        slot = a["slot"]
        s = self.states.setdefault(slot, c_void_p())
        st = f(c, buf, len(data), byref(s))
        if st == 0:
            self.state_time[slot] = self.state_time.get(("buf", a["buf"]), 0.0)
        return st

    def _GetDirectionalDerivative(self, f, c, a):
        u, k = a["unknown"], a["known"]
        return f(c, _array(c_uint, u), len(u), _array(c_uint, k), len(k),
                 _array(c_double, [1.0] * len(k)), (c_double * max(len(u), 1))())

    def _SetRealInputDerivatives(self, f, c, a):
        vrs = a["vrs"]
        return f(c, _array(c_uint, vrs), len(vrs), _array(c_int, [1] * len(vrs)),
                 _array(c_double, [0.0] * len(vrs)))

    def _GetRealOutputDerivatives(self, f, c, a):
        vrs = a["vrs"]
        return f(c, _array(c_uint, vrs), len(vrs), _array(c_int, [1] * len(vrs)),
                 (c_double * max(len(vrs), 1))())

    def _DoStep(self, f, c, a):
        slot = a.get("inst", 0)
        t = self._t(a, slot) if slot != "null" or a["t"] != "now" else 0.0
        return f(c, t, _num(a["h"]), a.get("nsp", 1))

    def _status(self, f, c, a, ctype):
        v = None if a.get("null_value") else ctype()
        return f(c, a["kind"], byref(v) if v is not None else None)

    def _GetStatus(self, f, c, a):
        return self._status(f, c, a, c_int)

    def _GetRealStatus(self, f, c, a):
        return self._status(f, c, a, c_double)

    def _GetIntegerStatus(self, f, c, a):
        return self._status(f, c, a, c_int)

    def _GetBooleanStatus(self, f, c, a):
        return self._status(f, c, a, c_int)

    def _GetStringStatus(self, f, c, a):
        return self._status(f, c, a, c_char_p)


_libc = ctypes.CDLL(None)
_libc.calloc.restype = c_void_p
_libc.calloc.argtypes = [c_size_t, c_size_t]
_libc.free.argtypes = [c_void_p]


def _calloc(n, size):
    return _libc.calloc(n, size)


def _free(p):
    _libc.free(p)


def finite(v) -> bool:
    """True for a finite float (False for NaN and the infinities)."""
    return isinstance(v, float) and math.isfinite(v)
