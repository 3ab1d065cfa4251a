"""Seeded FMI 2.0 co-simulation call sequences, legal and illegal.

:func:`sequence` walks the standard's state table (fmi2table.ALLOWED) from fmi2Instantiate,
most calls legal for the state the walk is in (weighted towards stepping, so that a sequence
goes through initialization into many steps), the others drawn from the whole API: a
function the state does not allow, a legal function with a bad argument (fmi2table's
``bad``), or what the standard leaves undefined (a freed or made-up FMU state, a NULL
instance). The same seed gives the same calls.
"""
from __future__ import annotations

import math
import random

from fmi2api import INSTANCE_FUNCTIONS
from fmi2table import ALLOWED, C, E, F, I, M, TE, Model, pythonfmu_crash

NOT_FINITE = (math.nan, math.inf, -math.inf)


class _Plan:
    """The state a sequence is planned for (every legal call assumed to succeed, every other
    one to be refused with fmi2Error), and what it has made so far."""

    def __init__(self):
        self.state: str | None = None
        self.slots: set[int] = set()       # FMU states got and not freed
        self.freed: set[int] = set()
        self.bufs: set[int] = set()
        self.other: bool = False           # the second instance exists


def _instantiate(rnd, m: Model, slot=0, bad=False) -> list:
    a = {"inst": slot, "name": f"fuzz{slot}", "type": 1, "guid": "ok", "res": "ok",
         "callbacks": "ok", "visible": 0, "logging": int(rnd.random() < 0.5)}
    if bad:
        k, v = rnd.choice([("name", None), ("name", ""), ("type", 0), ("guid", "wrong"),
                           ("guid", None), ("res", None), ("res", ""), ("callbacks", "null")])
        a[k] = v
    return ["fmi2Instantiate", a]


def _value(rnd, start: float) -> float:
    """A plausible value near a start value (its own scale)."""
    scale = abs(start) if start else 1.0
    return start + rnd.choice([0.0, 0.0, 1e-3, -1e-3, 0.05, -0.05]) * scale


def _set_real(rnd, m: Model, state, bad=False) -> list:
    pool = dict(m.inputs)
    if state in (I, M):
        pool.update(m.params)
    vrs = rnd.sample(sorted(pool), k=min(len(pool), rnd.choice([1, 1, 2, 4]))) if pool else []
    values = [_value(rnd, pool[v]) for v in vrs]
    a = {"vrs": vrs, "n": len(vrs), "values": values}
    if bad:
        kind = rnd.choice(["nan", "nan", "unknown", "null", "output", "param_late"])
        if kind == "nan" and vrs:
            j = rnd.randrange(len(vrs))
            values[j] = rnd.choice(NOT_FINITE)
            # an input, so that the step or the read after it meets it
            if vrs[j] not in m.inputs and m.inputs:
                vrs[j] = rnd.choice(sorted(m.inputs))
        elif kind == "unknown":
            vrs.append(10 ** 6 + 7)
            values.append(0.0)
        elif kind == "null":
            a["vrs" if rnd.random() < 0.5 else "values"] = None
            a["n"] = max(a["n"], 1)
        elif kind == "output" and m.outputs:
            vrs.append(rnd.choice(m.outputs))
            values.append(0.0)
        elif kind == "param_late" and m.params:
            vrs.append(rnd.choice(sorted(m.params)))
            values.append(m.params[vrs[-1]])
        a["n"] = len(vrs) if a["vrs"] is not None and a["values"] is not None else a["n"]
    return ["fmi2SetReal", a]


def _get_real(rnd, m: Model, bad=False) -> list:
    every = m.outputs + m.calculated + sorted(m.inputs) + sorted(m.params)
    pick = rnd.random()
    if pick < 0.5:
        vrs = list(m.outputs)
    elif pick < 0.8:
        vrs = rnd.sample(every, k=min(len(every), rnd.randint(1, 6)))
    else:
        vrs = list(every)
    a = {"vrs": vrs, "n": len(vrs)}
    if bad:
        kind = rnd.choice(["unknown", "null_vrs", "null_values"])
        if kind == "unknown":
            a["vrs"] = vrs + [10 ** 6 + 3]
            a["n"] += 1
        elif kind == "null_vrs":
            a["vrs"] = None
        else:
            a["null_values"] = True
    return ["fmi2GetReal", a]


def _strings(rnd, m: Model, get: bool, state, bad=False) -> list:
    vrs = sorted(m.strings)
    if get:
        a = {"vrs": vrs, "n": len(vrs)}
        if bad:
            a["vrs"], a["n"] = vrs + [10 ** 6 + 5], len(vrs) + 1
        return ["fmi2GetString", a]
    vals = [rnd.choice(["", "no/such/file.csv"]) for _ in vrs] if state in (I, M) else []
    a = {"vrs": vrs if state in (I, M) else [], "n": len(vals), "values": vals}
    if bad:
        if vrs and rnd.random() < 0.5:
            a = {"vrs": vrs[:1], "n": 1, "values": [None]}
        else:
            a = {"vrs": [10 ** 6 + 9], "n": 1, "values": ["x"]}
    return ["fmi2SetString", a]


def _setup(rnd, m: Model, bad=False) -> list:
    start = rnd.choice([0.0, 0.0, 0.0, 1.5, -2.0])
    a = {"tol_def": int(rnd.random() < 0.3), "tol": 1e-6, "start": start,
         "stop_def": int(rnd.random() < 0.4), "stop": start + 1000.0}
    if bad:
        k = rnd.choice(["start", "stop", "tol", "order"])
        if k == "start":
            a["start"] = rnd.choice(NOT_FINITE)
        elif k == "stop":
            a["stop_def"], a["stop"] = 1, rnd.choice(NOT_FINITE)
        elif k == "tol":
            a["tol_def"], a["tol"] = 1, rnd.choice(NOT_FINITE + (-1.0, 0.0))
        else:
            a["stop_def"], a["stop"] = 1, start - 1.0
    return ["fmi2SetupExperiment", a]


def _do_step(rnd, m: Model, bad=False, huge=False) -> list:
    h = m.step * rnd.choice([1, 1, 1, 1, 2, 0.5, 0.25, 3.7])
    a = {"t": "now", "h": h, "nsp": 1}
    if huge:
        a["h"] = rnd.choice([1e6, 1e12, 1e300, 1e4 * m.step * 1.5])
    if bad:
        k = rnd.choice(["zero", "negative", "h_nan", "t_nan"])
        if k == "zero":
            a["h"] = 0.0
        elif k == "negative":
            a["h"] = -h
        elif k == "h_nan":
            a["h"] = rnd.choice(NOT_FINITE)
        else:
            a["t"] = rnd.choice(NOT_FINITE)
    return ["fmi2DoStep", a]


def _state_call(rnd, m: Model, plan: _Plan, slot: int, illegal_ok: bool) -> list:
    """One of the FMU-state functions with valid arguments for the plan."""
    live = sorted(plan.slots)
    choices = ["get"]
    if live:
        choices += ["set", "set", "free", "size", "serialize"]
    if plan.bufs:
        choices.append("deserialize")
    k = rnd.choice(choices)
    if k == "get":
        s = rnd.choice(live + [max(live + list(plan.freed) + [-1]) + 1]) if live and rnd.random() < 0.3 \
            else max(live + list(plan.freed) + [-1]) + 1
        return ["fmi2GetFMUstate", {"inst": slot, "slot": s}]
    s = rnd.choice(live) if live else 0
    if k == "set":
        return ["fmi2SetFMUstate", {"inst": slot, "slot": s}]
    if k == "free":
        return ["fmi2FreeFMUstate", {"inst": slot, "slot": s}]
    if k == "size":
        return ["fmi2SerializedFMUstateSize", {"inst": slot, "slot": s}]
    if k == "serialize":
        return ["fmi2SerializeFMUstate", {"inst": slot, "slot": s, "buf": s, "size": "known"}]
    b = rnd.choice(sorted(plan.bufs))
    return ["fmi2DeSerializeFMUstate", {"inst": slot, "buf": b,
                                        "slot": max(live + list(plan.freed) + [-1]) + 1}]


def _bad_state_call(rnd, plan: _Plan, slot: int) -> list:
    """An FMU-state call the standard rules out or leaves undefined."""
    freed = sorted(plan.freed)
    k = rnd.choice(["null_get", "null_set", "stale_set", "stale_free", "garbage_set",
                    "null_size", "short", "mangled", "stale_serialize"])
    if k == "null_get":
        return ["fmi2GetFMUstate", {"inst": slot, "null": True}]
    if k == "null_set":
        return ["fmi2SetFMUstate", {"inst": slot, "null": True}]
    if k in ("stale_set", "stale_free", "stale_serialize") and freed:
        s = rnd.choice(freed)
        name = {"stale_set": "fmi2SetFMUstate", "stale_free": "fmi2FreeFMUstate",
                "stale_serialize": "fmi2SerializedFMUstateSize"}[k]
        return [name, {"inst": slot, "slot": s, "stale": True}]
    if k == "garbage_set":
        return ["fmi2SetFMUstate", {"inst": slot, "garbage": True}]
    if k == "null_size" and plan.slots:
        return ["fmi2SerializedFMUstateSize", {"inst": slot, "slot": min(plan.slots),
                                               "null_size": True}]
    if k == "short" and plan.slots:
        s = min(plan.slots)
        return ["fmi2SerializeFMUstate", {"inst": slot, "slot": s, "buf": 90 + s,
                                          "size": "short"}]
    b = min(plan.bufs) if plan.bufs else 0
    return ["fmi2DeSerializeFMUstate", {"inst": slot, "buf": b, "slot": 50,
                                        "mangle": rnd.choice(["truncate", "garbage", "empty"])}]


def _legal(rnd, m: Model, plan: _Plan) -> list:
    """A call allowed in the planned state with valid arguments, weighted to move on."""
    st = plan.state
    slot = 0
    common = [("getreal", 3)]
    if m.can_state:
        common.append(("state", 1))
    if st == I:
        opts = [("setup", 3), ("enter", 4), ("setreal", 3), ("state", 1 if m.can_state else 0),
                ("setstring", 1 if m.strings else 0), ("debug", 1), ("free", 0.3),
                ("reset", 0.3)]
    elif st == M:
        opts = common + [("exit", 5), ("setreal", 3), ("getstring", 1 if m.strings else 0),
                         ("reset", 0.2), ("debug", 0.5), ("setstring", 0.5 if m.strings else 0)]
    elif st == C:
        opts = common + [("step", 14), ("setreal", 4), ("terminate", 0.5), ("reset", 0.3),
                         ("status", 1), ("debug", 0.3), ("free", 0.2), ("empty", 0.5)]
    elif st in (F, TE, E):
        opts = [("getreal", 2), ("reset", 3), ("free", 1), ("debug", 0.5),
                ("state", 1 if m.can_state else 0)]
        if st == F:
            opts += [("terminate", 2), ("status", 2)]
        if st == TE:
            opts += [("status", 1)]
    else:
        opts = [("free", 1)]
    names, weights = zip(*[(n, w) for n, w in opts if w > 0])
    k = rnd.choices(names, weights)[0]
    if k == "setup":
        return _setup(rnd, m)
    if k == "enter":
        return ["fmi2EnterInitializationMode", {"inst": slot}]
    if k == "exit":
        return ["fmi2ExitInitializationMode", {"inst": slot}]
    if k == "setreal":
        return _set_real(rnd, m, st)
    if k == "getreal":
        return _get_real(rnd, m)
    if k == "getstring":
        return _strings(rnd, m, True, st)
    if k == "setstring":
        return _strings(rnd, m, False, st)
    if k == "state":
        return _state_call(rnd, m, plan, slot, False)
    if k == "step":
        return _do_step(rnd, m, huge=rnd.random() < 0.02)
    if k == "terminate":
        return ["fmi2Terminate", {"inst": slot}]
    if k == "reset":
        return ["fmi2Reset", {"inst": slot}]
    if k == "free":
        return ["fmi2FreeInstance", {"inst": slot}]
    if k == "debug":
        return ["fmi2SetDebugLogging", {"inst": slot, "on": rnd.choice([0, 1]),
                                        "cats": rnd.choice([[], ["logStatusError"], ["logAll"]]),
                                        "n": 0}]
    if k == "status":
        name = rnd.choice(["fmi2GetBooleanStatus", "fmi2GetRealStatus"])
        kind = 3 if name == "fmi2GetBooleanStatus" else 2
        return [name, {"inst": slot, "kind": kind}]
    # the empty calls: no variable
    name = rnd.choice(["fmi2GetInteger", "fmi2GetBoolean", "fmi2SetInteger", "fmi2SetBoolean"])
    a = {"inst": slot, "vrs": [], "n": 0}
    if name.startswith("fmi2Set"):
        a["values"] = []
    return [name, a]


def _other(rnd, m: Model, plan: _Plan) -> list:
    """A call drawn from the whole API: illegal in the state, a bad argument, or undefined."""
    st = plan.state
    r = rnd.random()
    if r < 0.35:                                     # a function the state does not allow
        name = rnd.choice([f for f in INSTANCE_FUNCTIONS
                           if st not in ALLOWED[f] and f != "fmi2FreeInstance"] or ["fmi2DoStep"])
        return _any_call(rnd, m, plan, name)
    if r < 0.85:                                     # a bad argument
        if st == I:
            pool = ["setup", "setreal", "setstring", "debug"]
        elif st == M:
            pool = ["setreal", "getreal", "getstring", "setstring"]
        elif st == C:
            pool = ["step", "step", "step", "setreal", "setreal", "getreal", "status"]
        else:
            pool = ["getreal", "debug"]
        if m.can_state:
            pool.append("state")
        k = rnd.choice(pool)
        if k == "setup":
            return _setup(rnd, m, bad=True)
        if k == "setreal":
            return _set_real(rnd, m, st, bad=True)
        if k == "getreal":
            return _get_real(rnd, m, bad=True)
        if k == "getstring":
            return _strings(rnd, m, True, st, bad=True)
        if k == "setstring":
            return _strings(rnd, m, False, st, bad=True)
        if k == "debug":
            return ["fmi2SetDebugLogging", {"inst": 0, "on": 1, "cats": None, "n": 2}]
        if k == "status":
            return [rnd.choice(["fmi2GetBooleanStatus", "fmi2GetRealStatus"]),
                    {"inst": 0, "kind": 3, "null_value": True}]
        if k == "state":
            return _bad_state_call(rnd, plan, 0)
        return _do_step(rnd, m, bad=True)
    if r < 0.92 and m.can_state:
        return _bad_state_call(rnd, plan, 0)
    if r < 0.96:                                     # a huge step
        return _do_step(rnd, m, huge=True)
    name = rnd.choice(INSTANCE_FUNCTIONS)
    call = _any_call(rnd, m, plan, name)
    call[1]["inst"] = "null"                         # a NULL instance
    return call


def _any_call(rnd, m: Model, plan: _Plan, name: str) -> list:
    """``name`` with arguments that would be valid in a state that allows it."""
    if name == "fmi2SetupExperiment":
        return _setup(rnd, m)
    if name == "fmi2SetReal":
        return _set_real(rnd, m, C)
    if name == "fmi2GetReal":
        return _get_real(rnd, m)
    if name == "fmi2GetString":
        return _strings(rnd, m, True, M)
    if name == "fmi2SetString":
        return _strings(rnd, m, False, I)
    if name == "fmi2DoStep":
        return _do_step(rnd, m)
    if name in ("fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
                "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate"):
        return _state_call(rnd, m, plan, 0, True) if rnd.random() < 0.5 else \
            [name, {"inst": 0, "slot": min(plan.slots) if plan.slots else 0, "buf": 0,
                    "size": "known"}]
    if name == "fmi2SetDebugLogging":
        return [name, {"inst": 0, "on": 1, "cats": [], "n": 0}]
    if name in ("fmi2GetInteger", "fmi2GetBoolean", "fmi2SetInteger", "fmi2SetBoolean"):
        a = {"inst": 0, "vrs": [], "n": 0}
        if name.startswith("fmi2Set"):
            a["values"] = []
        return [name, a]
    if name == "fmi2GetDirectionalDerivative":
        return [name, {"inst": 0, "unknown": m.outputs[:1], "known": sorted(m.inputs)[:1]}]
    if name == "fmi2SetRealInputDerivatives":
        return [name, {"inst": 0, "vrs": sorted(m.inputs)[:1]}]
    if name == "fmi2GetRealOutputDerivatives":
        return [name, {"inst": 0, "vrs": m.outputs[:1]}]
    if name in ("fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
                "fmi2GetBooleanStatus", "fmi2GetStringStatus"):
        return [name, {"inst": 0, "kind": rnd.choice([0, 1, 2, 3])}]
    return [name, {"inst": 0}]


def _advance(plan: _Plan, call: list, legal: bool):
    """The planned state after ``call`` (a legal call succeeds, any other is refused)."""
    name, a = call
    if a.get("inst", 0) != 0:
        return
    if name == "fmi2Instantiate":
        plan.state = I if legal else None
        return
    if name == "fmi2FreeInstance":
        plan.state = None
        plan.freed |= plan.slots
        plan.slots = set()
        return
    if not legal:
        if plan.state is not None:
            plan.state = E
        return
    nxt = {"fmi2EnterInitializationMode": M, "fmi2ExitInitializationMode": C,
           "fmi2Terminate": TE, "fmi2Reset": I, "fmi2DoStep": C}.get(name)
    if nxt:
        plan.state = nxt
    elif name in ("fmi2GetFMUstate", "fmi2DeSerializeFMUstate") and "slot" in a:
        plan.slots.add(a["slot"])
        plan.freed.discard(a["slot"])
    elif name == "fmi2FreeFMUstate" and "slot" in a and not a.get("stale"):
        plan.slots.discard(a["slot"])
        plan.freed.add(a["slot"])
    elif name == "fmi2SerializeFMUstate":
        plan.bufs.add(a["buf"])


def sequence(m: Model, seed: int, length: int = 60, p_legal: float = 0.8,
             known_crashes: bool | None = None) -> list:
    """``length`` calls (about; fmi2Instantiate first, fmi2FreeInstance last if an instance
    is left), from ``seed``. ``known_crashes`` (default: not for a pythonfmu FMU): also the
    calls that crash pythonfmu's C++ layer before the slave is called
    (fmi2table.pythonfmu_crash), which would end most sequences early."""
    rnd = random.Random(f"{m.name}:{seed}")
    if known_crashes is None:
        known_crashes = not m.pythonfmu
    plan = _Plan()
    calls = []
    while len(calls) < length:
        if plan.state is None:
            bad = rnd.random() < 0.15
            call = _instantiate(rnd, m, bad=bad)
            legal = not bad
        else:
            legal = rnd.random() < p_legal
            call = _legal(rnd, m, plan) if legal else _other(rnd, m, plan)
        if not known_crashes and pythonfmu_crash(*call):
            continue
        calls.append(call)
        _advance(plan, call, legal)
    if plan.state is not None:
        calls.append(["fmi2FreeInstance", {"inst": 0}])
    return calls
