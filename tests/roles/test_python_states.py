"""Every Python FMU keeps the FMI 2.0 co-simulation state machine (fmus/fmi2states.py) for
the functions pythonfmu 0.7.0 passes to the slave: a call in a state the standard does not
allow is refused and logged ("Plant 'states': fmi2DoStep: not allowed in state
initializationMode"), with fmi2Discard from fmi2DoStep and fmi2Fatal from the others
(pythonfmu's only answers: docs/pythonfmu.md); in the states it allows it is not refused.
The allowed states are the standard's table (FMI 2.0, section 4.2.4), written out here.

A refusal leaves pythonfmu's references right: the slave's class keeps its reference count
and the refused instance is released at fmi2FreeInstance, neither freed twice nor kept."""
from __future__ import annotations

import functools
import gc
import sys

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2Terminated

from orchestration.master.instance import Logger

T = 1.0 / 300.0
PYTHON = ("Plant", "Process", "Trajectory", "Controller", "Sensors")
I, M, C, F, TE, E = ("instantiated", "initializationMode", "stepComplete", "stepFailed",
                     "terminated", "error")
#: FMI 2.0, section 4.2.4: the states each function the slave sees is allowed in
ALLOWED = {
    "fmi2SetupExperiment": {I},
    "fmi2EnterInitializationMode": {I},
    "fmi2ExitInitializationMode": {M},
    "fmi2Terminate": {C, F},
    "fmi2GetReal": {M, C, F, TE, E},
    "fmi2SetReal": {I, M, C},
    "fmi2GetFMUstate": {I, M, C, F, TE, E},
    "fmi2DoStep": {C},
}


@functools.cache
def _unzipped(fmu) -> str:
    return extract(str(fmu))


class Case:
    """A fresh instance of one Python FMU brought to a state."""

    def __init__(self, dist, name, state):
        fmu = dist / "fmus" / f"{name}.fmu"
        md = read_model_description(str(fmu))
        self.input = next(v for v in md.modelVariables if v.causality == "input")
        self.output = next(v for v in md.modelVariables if v.causality == "output")
        self.name = name
        self.log = Logger(proxy=False)
        self.s = FMU2Slave(guid=md.guid, unzipDirectory=_unzipped(fmu),
                           modelIdentifier=md.coSimulation.modelIdentifier, instanceName="states")
        self.s.instantiate(callbacks=self.log.callbacks, loggingOn=False)
        self.go(state)
        self.log.messages.clear()

    def go(self, state):
        s = self.s
        if state == I:
            return
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        if state == M:
            return
        s.exitInitializationMode()
        if state == F:          # a step the FMU refuses (its size), a discard
            with pytest.raises(FMICallException) as e:
                s.doStep(0.0, -T)
            assert e.value.status == 2 and s.getBooleanStatus(fmi2Terminated)
        elif state == TE:
            s.terminate()
        elif state == E:        # any refusal: here an unknown value reference
            with pytest.raises(FMICallException):
                s.setReal([10 ** 6], [0.0])

    def call(self, fn) -> int:
        s, u, y = self.s, self.input.valueReference, self.output.valueReference
        calls = {
            "fmi2SetupExperiment": lambda: s.setupExperiment(startTime=0.0),
            "fmi2EnterInitializationMode": s.enterInitializationMode,
            "fmi2ExitInitializationMode": s.exitInitializationMode,
            "fmi2Terminate": s.terminate,
            "fmi2GetReal": lambda: s.getReal([y]),
            "fmi2SetReal": lambda: s.setReal([u], [float(self.input.start or 0.0)]),
            "fmi2GetFMUstate": lambda: s.freeFMUstate(s.getFMUstate()),
            "fmi2DoStep": lambda: s.doStep(0.0, T),
        }
        try:
            calls[fn]()
        except FMICallException as exc:
            return exc.status
        return 0

    def refusals(self):
        return [m for _, st, m in self.log.messages if st >= 3 and "not allowed" in m]


def _cases():
    for name in PYTHON:
        for state in (I, M, C, F, TE, E):
            for fn in ALLOWED:
                yield name, state, fn


@pytest.mark.parametrize("name,state,fn", list(_cases()))
def test_each_function_in_each_state(dist, name, state, fn):
    case = Case(dist, name, state)
    try:
        status = case.call(fn)
        if state in ALLOWED[fn]:
            assert case.refusals() == []
        else:
            assert status == (2 if fn == "fmi2DoStep" else 4)
            assert case.refusals() == [f"{name} 'states': {fn}: not allowed in state {state}"]
    finally:
        case.s.freeInstance()


def test_a_refusal_leaves_pythonfmus_references_right(dist):
    """pythonfmu 0.7.0 releases the slave, its log queue and its class once more after a
    refusal than it took them; the slave takes that reference beforehand. Measured on the
    class: an instance refused (three times) and freed changes its reference count as a
    plain one does (each instantiation keeps one: findClass's list of the class's
    ``__mro__`` is never released); the refused instance is gone (not kept alive by the
    references taken)."""
    def plain():
        case = Case(dist, "Plant", C)
        case.s.terminate()
        case.s.freeInstance()
        gc.collect()
        return sys.getrefcount(cls)

    cls = None
    Case(dist, "Plant", I).s.freeInstance()
    cls = sys.modules["_deburr_plant.plant.slave"].Plant
    first = plain()
    second = plain()
    # instances other tests of this process left alive (pythonfmu keeps a slave it failed
    # to free) are not this test's
    before = {id(o) for o in gc.get_objects() if type(o) is cls}
    case = Case(dist, "Plant", M)
    assert case.call("fmi2DoStep") == 2                   # refused, fmi2Discard: no exception
    assert case.call("fmi2SetupExperiment") == 4          # refused, fmi2Fatal
    assert case.call("fmi2SetupExperiment") == 4          # again
    case.s.freeInstance()
    gc.collect()
    assert sys.getrefcount(cls) - second == second - first
    assert [o for o in gc.get_objects() if type(o) is cls and id(o) not in before] == []
