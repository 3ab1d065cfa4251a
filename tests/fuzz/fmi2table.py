"""What the FMI 2.0 standard asks of a co-simulation FMU at each call, and the judge of a
call sequence's records against it.

The state table is the standard's (FMI 2.0, section 4.2.4, "State Machine of Calling
Sequence from Master to Slave"), written out here from the standard, not from any FMU's
code. The judge follows the state an FMU reports through its statuses (not the one a
sequence was planned for) and sorts every call into

- ``legal``: allowed in the state, with valid arguments;
- ``illegal``: a function the table does not allow in the state, or a variable its causality
  and variability do not let be set there: to be refused with fmi2Error;
- ``bad``: allowed, but with an argument the standard rules out (a step size <= 0, a
  non-finite time, tolerance or input, stopTime < startTime, a NULL or empty instance name,
  a NULL pointer, an unknown value reference, a wrong GUID or FMU type): to be refused
  with fmi2Error or fmi2Discard (NULL from fmi2Instantiate);
- ``undefined``: what the standard leaves to the host (a freed, foreign or made-up FMU
  state, a NULL instance): anything but a crash;
- ``huge``: a legal step far longer than the FMU's own: finished, or refused.

and reports a finding for every answer that breaks the rules: a crash, a hang, an illegal
call or a bad argument accepted, an error or a discard with no message logged, an output
read with fmi2OK as NaN or infinite while the instance had reported no failure, a step or an
initialization accepted with an input that is not finite, a call allowed in its state
refused as not allowed.

A pythonfmu FMU answers through pythonfmu's C++ layer (docs/pythonfmu.md): it refuses a call
with fmi2Fatal where the standard asks for fmi2Error (pythonfmu 0.7.0 turns a slave's
refusal into fmi2Fatal; only fmi2DoStep can return fmi2Discard), after which the judge holds
it in the state error, as a native FMU after fmi2Error; and the functions that layer
answers without calling the slave (:data:`PYTHONFMU_OWN`), the crashes it has before the
slave is called (:data:`PYTHONFMU_CRASHES`), are counted apart, as known.
"""
from __future__ import annotations

import dataclasses
import math
import xml.etree.ElementTree as ET
from pathlib import Path

I, M, C, IP, F, CA, TE, E, FA = ("instantiated", "initializationMode", "stepComplete",
                                 "stepInProgress", "stepFailed", "stepCanceled", "terminated",
                                 "error", "fatal")
SLAVE_INITIALIZED = {C, IP, F, CA}
#: the state after an undefined call that an FMU accepted (a stale FMU state that happened
#: to be a live one): not known until a call moves it to a known one
UNKNOWN = "unknown"
#: FMI 2.0, section 4.2.4: the states each function may be called in (fmi2Instantiate,
#: fmi2GetTypesPlatform and fmi2GetVersion need no instance)
ALLOWED: dict[str, set[str]] = {
    "fmi2SetDebugLogging": {I, M, C, IP, F, CA, TE, E},
    "fmi2FreeInstance": {I, M, C, F, CA, TE, E},
    "fmi2SetupExperiment": {I},
    "fmi2EnterInitializationMode": {I},
    "fmi2ExitInitializationMode": {M},
    "fmi2Terminate": {C, F},
    "fmi2Reset": {I, M, C, F, CA, TE, E},
    "fmi2GetReal": {M, C, F, CA, TE, E},
    "fmi2GetInteger": {M, C, F, CA, TE, E},
    "fmi2GetBoolean": {M, C, F, CA, TE, E},
    "fmi2GetString": {M, C, F, CA, TE, E},
    "fmi2SetReal": {I, M, C},
    "fmi2SetInteger": {I, M, C},
    "fmi2SetBoolean": {I, M, C},
    "fmi2SetString": {I, M, C},
    "fmi2GetFMUstate": {I, M, C, F, CA, TE, E},
    "fmi2SetFMUstate": {I, M, C, F, CA, TE, E},
    "fmi2FreeFMUstate": {I, M, C, F, CA, TE, E},
    "fmi2SerializedFMUstateSize": {I, M, C, F, CA, TE, E},
    "fmi2SerializeFMUstate": {I, M, C, F, CA, TE, E},
    "fmi2DeSerializeFMUstate": {I, M, C, F, CA, TE, E},
    "fmi2GetDirectionalDerivative": {M, C, F, CA, TE, E},
    "fmi2SetRealInputDerivatives": {I, M, C},
    "fmi2GetRealOutputDerivatives": {C, F, CA, TE, E},
    "fmi2DoStep": {C},
    "fmi2CancelStep": {IP},
    "fmi2GetStatus": {C, IP, F, TE},
    "fmi2GetRealStatus": {C, IP, F, TE},
    "fmi2GetIntegerStatus": {C, IP, F, TE},
    "fmi2GetBooleanStatus": {C, IP, F, TE},
    "fmi2GetStringStatus": {C, IP, F, TE},
}

#: the functions pythonfmu 0.7.0 answers in its C++ layer without calling the slave (its
#: fmi2.cpp): a pythonfmu FMU cannot check their state, nor log for them with logging off
PYTHONFMU_OWN = {"fmi2SetDebugLogging", "fmi2FreeFMUstate", "fmi2GetDirectionalDerivative",
                 "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives",
                 "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus",
                 "fmi2GetIntegerStatus", "fmi2GetBooleanStatus", "fmi2GetStringStatus",
                 # the class, not the instance, serializes: no state of the instance is seen
                 "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
                 "fmi2DeSerializeFMUstate",
                 # a new slave object: the old one is not asked
                 "fmi2Reset"}

STATUS = {0: "fmi2OK", 1: "fmi2Warning", 2: "fmi2Discard", 3: "fmi2Error", 4: "fmi2Fatal"}


@dataclasses.dataclass
class Model:
    """What the fuzzer needs of an FMU's modelDescription."""
    name: str
    guid: str
    pythonfmu: bool
    step: float                 # the DefaultExperiment's step size (s)
    params: dict[int, float]    # Real parameters: vr -> start
    inputs: dict[int, float]    # Real inputs: vr -> start
    outputs: list[int]
    calculated: list[int]
    strings: dict[int, str]     # String parameters: vr -> start
    names: dict[int, str]
    can_state: bool
    can_serialize: bool

    @classmethod
    def read(cls, folder: Path) -> "Model":
        root = ET.parse(Path(folder) / "modelDescription.xml").getroot()
        cs = root.find("CoSimulation")
        de = root.find("DefaultExperiment")
        params, inputs, outputs, calc, strings, names = {}, {}, [], [], {}, {}
        for v in root.iter("ScalarVariable"):
            vr, caus = int(v.get("valueReference")), v.get("causality", "local")
            names[vr] = v.get("name")
            real, text = v.find("Real"), v.find("String")
            if real is not None:
                start = float(real.get("start", "0"))
                if caus == "parameter":
                    params[vr] = start
                elif caus == "input":
                    inputs[vr] = start
                elif caus == "output":
                    outputs.append(vr)
                elif caus == "calculatedParameter":
                    calc.append(vr)
            elif text is not None and caus == "parameter":
                strings[vr] = text.get("start", "")
        step = float(de.get("stepSize", "0.01")) if de is not None and de.get("stepSize") else 0.01
        true = ("true", "1")
        return cls(name=cs.get("modelIdentifier"), guid=root.get("guid"),
                   pythonfmu=root.get("generationTool", "").startswith("PythonFMU"),
                   step=step, params=params, inputs=inputs, outputs=outputs, calculated=calc,
                   strings=strings, names=names,
                   can_state=cs.get("canGetAndSetFMUstate", "false") in true,
                   can_serialize=cs.get("canSerializeFMUstate", "false") in true)


@dataclasses.dataclass
class Finding:
    kind: str
    index: int                  # the call's index in the sequence
    function: str
    detail: str

    def signature(self) -> tuple[str, str]:
        return self.kind, self.function


#: the kinds of finding, in the order of the report's table
KINDS = ("crash", "hang", "illegal accepted", "bad argument accepted", "silent error",
         "nan output", "non-finite input accepted", "refused though allowed",
         "instantiation failed")


def _bad_float(v) -> bool:
    return not math.isfinite(float(v))


@dataclasses.dataclass
class _Slot:
    state: str                  # the FMI state the FMU state was taken in
    owner: int
    tainted: bool
    bad_inputs: frozenset
    freed: bool = False


class Judge:
    """Classifies each call of a sequence and judges its record (:meth:`step`)."""

    def __init__(self, model: Model):
        self.m = model
        self.state: dict[int, str] = {}          # instance slot -> FMI state
        self.tainted: dict[int, bool] = {}       # a failure was reported since the start
        self.bad_inputs: dict[int, set] = {}     # inputs set to a value that is not finite
        self.logger: dict[int, bool] = {}
        self.slots: dict[int, _Slot] = {}
        self.bufs: dict[int, _Slot] = {}
        self.findings: list[Finding] = []
        self.counts: dict[str, int] = {}         # category -> calls
        self.known: dict[str, int] = {}          # pythonfmu's own answers, counted apart

    # ------------------------------------------------------------------ classification
    def classify(self, name: str, a: dict) -> str:
        m = self.m
        if name in ("fmi2GetTypesPlatform", "fmi2GetVersion"):
            return "legal"
        if name == "fmi2Instantiate":
            slot = a.get("inst", 0)
            if slot in self.state:
                return "undefined"          # a second instance in an occupied slot: never planned
            if not (a["name"] not in (None, "") and a["type"] == 1 and a["guid"] == "ok"
                    and a["callbacks"] != "null"):
                return "bad"
            # no resources location: an FMU that needs none may go without (FMI 2.0 asks a
            # host for a URI, the FMU's answer is its own)
            return "legal" if a["res"] == "ok" else "undefined"
        if a.get("inst", 0) == "null":
            return "undefined"
        slot = a.get("inst", 0)
        st = self.state.get(slot)
        if st is None:
            return "skipped"
        if st == UNKNOWN:
            return "undefined"
        if st not in ALLOWED[name]:
            return "illegal"
        return self._arguments(name, a, st, slot)

    def _vr_kind(self, vr):
        m = self.m
        if vr in m.params:
            return "param"
        if vr in m.inputs:
            return "input"
        if vr in m.outputs:
            return "output"
        if vr in m.calculated:
            return "calculated"
        if vr in m.strings:
            return "string"
        return None

    def _arguments(self, name, a, st, slot) -> str:
        m = self.m
        if name == "fmi2SetDebugLogging":
            return "bad" if a["cats"] is None and a["n"] > 0 else "legal"
        if name == "fmi2SetupExperiment":
            if any(_bad_float(a[k]) for k in ("start",)) or (a["tol_def"] and (
                    _bad_float(a["tol"]) or float(a["tol"]) <= 0)):
                return "bad"
            if a["stop_def"] and (_bad_float(a["stop"]) or float(a["stop"]) < float(a["start"])):
                return "bad"
            return "legal"
        if name in ("fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString",
                    "fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString"):
            vrs, n = a.get("vrs"), a["n"]
            if n > 0 and (vrs is None or (name.startswith("fmi2Get") and a.get("null_values"))
                          or (name.startswith("fmi2Set") and a.get("values") is None)):
                return "bad"
            vrs = vrs or []
            typ = name[7:]
            kinds = [self._vr_kind(vr) for vr in vrs]
            want = {"Real": {"param", "input", "output", "calculated"},
                    "String": {"string"}}.get(typ, set())
            if any(k not in want for k in kinds):
                return "bad"                # unknown value reference (for the type)
            if name.startswith("fmi2Set"):
                settable = {I: {"param", "input", "string"}, M: {"param", "input", "string"},
                            C: {"input"}}[st]
                if any(k not in settable for k in kinds):
                    return "illegal"        # causality / variability (footnotes 1, 3, 6)
                if typ == "String" and any(v is None for v in a["values"][:n]):
                    return "bad"
            return "legal"
        if name in ("fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
                    "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
                    "fmi2DeSerializeFMUstate"):
            cap = m.can_serialize if "erializ" in name else m.can_state
            if not cap:
                return "illegal"
            return self._state_args(name, a, slot)
        if name == "fmi2DoStep":
            t = a["t"]
            if t != "now" and _bad_float(t):
                return "bad"
            h = float(a["h"])
            if not math.isfinite(h) or h <= 0:
                return "bad"
            if t != "now":
                return "undefined"          # a communication point off the FMU's time
            return "huge" if h > 1e4 * m.step else "legal"
        if name in ("fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
                    "fmi2GetBooleanStatus", "fmi2GetStringStatus"):
            return "bad" if a.get("null_value") else "legal"
        return "legal"

    def _state_args(self, name, a, slot) -> str:
        if a.get("null") or a.get("null_size") or a.get("null_bytes"):
            return "bad"
        if a.get("garbage") or a.get("stale"):
            return "undefined"
        if name == "fmi2DeSerializeFMUstate":
            if a.get("mangle") or a["buf"] not in self.bufs:
                return "bad" if a.get("mangle") in ("truncate", "empty", "garbage") \
                    or a["buf"] not in self.bufs else "legal"
            return "legal"
        if name == "fmi2GetFMUstate":
            s = self.slots.get(a["slot"])
            return "undefined" if s is not None and not s.freed and s.owner != slot else "legal"
        s = self.slots.get(a["slot"])
        if s is None:
            # no state in the slot: a NULL state (fmi2FreeFMUstate of NULL is a no-op)
            return "legal" if name == "fmi2FreeFMUstate" else "bad"
        if s.freed:
            return "legal" if name == "fmi2FreeFMUstate" else "bad"
        if s.owner != slot:
            return "undefined"
        if name == "fmi2SerializeFMUstate" and a.get("size") != "known":
            return "bad"
        return "legal"

    # ------------------------------------------------------------------ judging
    def _find(self, kind, i, name, detail):
        self.findings.append(Finding(kind, i, name, detail))

    def _known(self, what):
        self.known[what] = self.known.get(what, 0) + 1

    def step(self, i: int, name: str, a: dict, rec: dict | None, category: str):
        """Judge the record ``rec`` of call ``i`` (None: the process died or hung in it,
        said by ``rec`` being None and the caller's finding) and move the tracked state."""
        self.counts[category] = self.counts.get(category, 0) + 1
        m = self.m
        slot = a.get("inst", 0)
        if "skipped" in rec:
            return
        status = rec.get("status")
        msgs = rec.get("messages", [])
        own = m.pythonfmu and name in PYTHONFMU_OWN
        if name == "fmi2Instantiate":
            if status == "instance":
                self.state[slot], self.tainted[slot], self.bad_inputs[slot] = I, False, set()
                self.logger[slot] = a["callbacks"] == "ok"
                if category == "bad" and m.pythonfmu and a["name"] and a["callbacks"] != "null":
                    # pythonfmu passes neither the GUID nor the FMU type to the slave
                    self._known(f"{name} with fmuType {a['type']} and GUID {a['guid']} accepted")
                elif category == "bad":
                    self._find("bad argument accepted", i, name, _args(a))
            elif category == "legal":
                self._find("instantiation failed", i, name, _said(msgs))
            elif a["callbacks"] == "ok" and not msgs:
                self._find("silent error", i, name, f"NULL returned for {_args(a)}")
            return
        if category == "undefined" and slot == "null":
            return
        st = self.state.get(slot)
        logged = self.logger.get(slot, False)
        if name == "fmi2FreeInstance":
            self.state.pop(slot, None)
            for s in self.slots.values():
                if s.owner == slot:
                    s.freed = True
            return
        if status is None:
            return
        if status not in STATUS:
            self._find("bad argument accepted", i, name, f"status {status!r}")
            return
        refusal = 4 if m.pythonfmu else 3
        said = f"{STATUS[status]}" + (f": {msgs[0][2][:160]}" if msgs else "")
        # ---- the answer against the call's category
        if category == "illegal":
            ok = status >= 3 if m.pythonfmu else status == 3
            if m.pythonfmu and name == "fmi2DoStep" and status == 2:
                ok = True                   # pythonfmu's strongest non-fatal refusal
            if not ok:
                if own:
                    self._known(f"{name} in state {st} answered {STATUS[status]}")
                else:
                    self._find("illegal accepted", i, name, f"in state {st}: {said}")
        elif category == "bad":
            if status < 2:
                if own:
                    self._known(f"{name} with a bad argument answered {STATUS[status]}")
                else:
                    self._find("bad argument accepted", i, name, f"{_args(a)}: {said}")
        elif category in ("legal", "huge"):
            refused = [t for s_, _, t in msgs if s_ >= 3 and "not allowed in state" in t]
            if refused:
                self._find("refused though allowed", i, name, f"in state {st}: {refused[0][:160]}")
            if status == 4 and not m.pythonfmu:
                self._find("bad argument accepted", i, name, f"fmi2Fatal: {said}")
        # ---- an error or a discard says why
        if status >= 2 and logged and not msgs:
            if own:
                self._known(f"{name} {STATUS[status]} without a message")
            else:
                self._find("silent error", i, name, f"{STATUS[status]} in state {st}")
        # ---- values
        if name == "fmi2GetReal" and status == 0 and "values" in rec and not self.tainted[slot]:
            for vr, v in zip(a.get("vrs") or [], rec["values"]):
                if (vr in m.outputs or vr in m.calculated) and not math.isfinite(v):
                    self._find("nan output", i, name, f"{m.names.get(vr, vr)} = {v!r} with fmi2OK")
                    break
        if name in ("fmi2ExitInitializationMode", "fmi2DoStep") and status == 0 \
                and self.bad_inputs.get(slot):
            vr = sorted(self.bad_inputs[slot])[0]
            self._find("non-finite input accepted", i, name,
                       f"input {m.names.get(vr, vr)} is not finite: {said}")
        if name == "fmi2SetReal" and status < 3 and a.get("values") is not None:
            for vr, v in zip(a.get("vrs") or [], a["values"][:a["n"]]):
                if vr in m.inputs:
                    (self.bad_inputs[slot].add if _bad_float(v) else self.bad_inputs[slot].discard)(vr)
        # ---- the state the FMU reports
        self._move(name, a, status, slot, st, category)

    def _move(self, name, a, status, slot, st, category):
        m = self.m
        if status >= 2:
            self.tainted[slot] = True
            if m.pythonfmu and name in PYTHONFMU_OWN:
                return          # pythonfmu's own answer: the slave, never told, is where it was
        if status == 4:
            self.state[slot] = E if m.pythonfmu else FA
            return
        if status == 3:
            self.state[slot] = E
            return
        if status == 2:
            if name == "fmi2DoStep":     # (a refusal in the wrong state: pythonfmu's error)
                self.state[slot] = F if st in SLAVE_INITIALIZED and category != "illegal" else E
            return
        nxt = {"fmi2EnterInitializationMode": M, "fmi2ExitInitializationMode": C,
               "fmi2Terminate": TE, "fmi2Reset": I, "fmi2DoStep": C}.get(name)
        if nxt is not None:
            self.state[slot] = nxt
            if name == "fmi2Reset":
                self.tainted[slot], self.bad_inputs[slot] = False, set()
            return
        if name == "fmi2GetFMUstate" and not a.get("null"):
            self.slots[a["slot"]] = _Slot(st, slot, self.tainted[slot],
                                          frozenset(self.bad_inputs[slot]))
        elif name == "fmi2FreeFMUstate" and not a.get("null") and not a.get("stale"):
            if a["slot"] in self.slots:
                self.slots[a["slot"]].freed = True
        elif name == "fmi2SerializeFMUstate" and a["slot"] in self.slots:
            self.bufs[a["buf"]] = dataclasses.replace(self.slots[a["slot"]])
        elif name == "fmi2DeSerializeFMUstate" and not a.get("null"):
            src = self.bufs.get(a["buf"])
            if src is not None and not a.get("mangle"):
                self.slots[a["slot"]] = dataclasses.replace(src, owner=slot, freed=False)
        elif name == "fmi2SetFMUstate" and category != "legal":
            self.state[slot] = UNKNOWN
        elif name == "fmi2SetFMUstate":
            s = self.slots[a["slot"]]
            self.state[slot] = s.state
            self.tainted[slot] = s.tainted or self.tainted[slot]
            self.bad_inputs[slot] = set(s.bad_inputs)

    def crashed(self, i: int, name: str, a: dict, how: str, category: str):
        """The process ended abnormally (``how``: "crash: SIGSEGV", "hang", ...) in call i."""
        known = self.m.pythonfmu and pythonfmu_crash(name, a)
        if known:
            self._known(f"{name}: {known} ({how})")
            return
        self._find("hang" if how == "hang" else "crash", i, name, f"{how}, {category}: {_args(a)}")


def pythonfmu_crash(name: str, a: dict) -> str:
    """Why pythonfmu 0.7.0's C++ layer may crash on this call before the slave is called
    (fmi2.cpp, PySlaveInstance.cpp: it dereferences or copies the argument), or "": a NULL
    instance, string, array or pointer, or a freed or made-up FMU state."""
    if a.get("inst") == "null":
        return "NULL instance"
    if name == "fmi2Instantiate" and (a["name"] is None or a["res"] is None):
        return "NULL instanceName or fmuResourceLocation (a std::string of NULL)"
    if name == "fmi2Instantiate" and a["res"] == "":
        return "an empty fmuResourceLocation (pythonfmu goes on with no slave class)"
    if a.get("stale") or a.get("garbage"):
        return "a freed or made-up FMU state"
    if a.get("null") or a.get("null_size") or a.get("null_value") or a.get("null_bytes"):
        return "a NULL pointer argument"
    if a.get("n", 0) > 0 and (a.get("vrs") is None or a.get("null_values")
                              or ("values" in a and a["values"] is None)):
        return "a NULL array"
    if name == "fmi2SetString" and a.get("values") and None in a["values"]:
        return "a NULL string"
    if name == "fmi2SetDebugLogging" and a.get("cats") is None:
        return "a NULL categories array"
    return ""


def _args(a: dict) -> str:
    return ", ".join(f"{k}={v!r}" for k, v in a.items() if k != "inst")[:200]


def _said(msgs) -> str:
    return msgs[0][2][:200] if msgs else "no message"
