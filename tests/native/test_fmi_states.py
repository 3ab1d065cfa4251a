"""Every native FMU keeps the FMI 2.0 co-simulation state machine: each function called in
a state the standard does not allow returns fmi2Error and logs a message naming the
function and the state, and in the states it allows it is not refused.

The allowed states below are the table of the FMI 2.0 standard (section 4.2.4, "State
Machine of Calling Sequence from Master to Slave"), written out here from the standard, not
from the FMU's code. stepInProgress and stepCanceled are not reachable (the FMUs step
synchronously); stepFailed is reached through a discarded step of the plant (a force stamp
of neither state)."""
from __future__ import annotations

import functools

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Error, fmi2Terminated

from native_drive import slave

T = 1.0 / 300.0
NATIVE = ("ProcessNative", "TrajectoryNative", "PlantNative", "ControllerNative",
          "SensorsNative")

I, M, C, F, TE, E = ("instantiated", "initializationMode", "stepComplete", "stepFailed",
                     "terminated", "error")
#: FMI 2.0, section 4.2.4: the states (of those reachable here) each function is allowed in
ALLOWED = {
    "fmi2SetDebugLogging": {I, M, C, F, TE, E},
    "fmi2SetupExperiment": {I},
    "fmi2EnterInitializationMode": {I},
    "fmi2ExitInitializationMode": {M},
    "fmi2Terminate": {C, F},
    "fmi2Reset": {I, M, C, F, TE, E},
    "fmi2GetReal": {M, C, F, TE, E},
    "fmi2SetReal": {I, M, C},
    "fmi2GetFMUstate": {I, M, C, F, TE, E},
    "fmi2SetRealInputDerivatives": {I, M, C},
    "fmi2GetRealOutputDerivatives": {C, F, TE, E},
    "fmi2GetDirectionalDerivative": {M, C, F, TE, E},
    "fmi2DoStep": {C},
    "fmi2CancelStep": set(),                    # stepInProgress only
    "fmi2GetBooleanStatus": {C, F, TE},
    "fmi2GetRealStatus": {C, F, TE},
}


@functools.cache
def _unzipped(fmu) -> str:
    """One folder per FMU for all the cases (one copy of its binary loaded)."""
    return extract(str(fmu))


class Case:
    """A fresh instance of one native FMU brought to a state."""

    def __init__(self, dist, name, state):
        fmu = dist / "fmus" / f"{name}.fmu"
        self.md = read_model_description(str(fmu))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.input = next(v for v in self.md.modelVariables if v.causality == "input")
        self.output = next(v for v in self.md.modelVariables if v.causality == "output")
        self.name = name
        self.s = slave(fmu, _unzipped(fmu), "states")
        self.go(state)
        self.s.log.messages.clear()

    def go(self, state):
        s = self.s
        if state == I:
            return
        if state == F:
            s.setReal([self.vr["force_jacobian"]], [1.0])
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        if state == M:
            return
        s.exitInitializationMode()
        if state == F:      # a stamp of neither the current nor the previous state
            s.setReal([self.vr["t_s"]], [-1.0])
            with pytest.raises(FMICallException) as e:
                s.doStep(0.0, T)
            assert e.value.status == 2                          # fmi2Discard
            assert s.getBooleanStatus(fmi2Terminated)
        elif state == TE:
            s.terminate()
        elif state == E:    # any fmi2Error: here an unknown value reference
            with pytest.raises(FMICallException):
                s.setReal([10 ** 6], [0.0])

    def call(self, fn) -> int:
        """Call fn with arguments it accepts; its status."""
        s, u, y = self.s, self.input.valueReference, self.output.valueReference
        calls = {
            "fmi2SetDebugLogging": lambda: s.setDebugLogging(True, []),
            "fmi2SetupExperiment": lambda: s.setupExperiment(startTime=0.0),
            "fmi2EnterInitializationMode": s.enterInitializationMode,
            "fmi2ExitInitializationMode": s.exitInitializationMode,
            "fmi2Terminate": s.terminate,
            "fmi2Reset": s.reset,
            "fmi2GetReal": lambda: s.getReal([y]),
            "fmi2SetReal": lambda: s.setReal([u], [float(self.input.start or 0.0)]),
            "fmi2GetFMUstate": lambda: s.freeFMUstate(s.getFMUstate()),
            "fmi2SetRealInputDerivatives": lambda: s.setRealInputDerivatives([u], [1], [0.0]),
            "fmi2GetRealOutputDerivatives": lambda: s.getRealOutputDerivatives([y], [1]),
            "fmi2GetDirectionalDerivative": lambda: s.getDirectionalDerivative([y], [u], [1.0]),
            "fmi2DoStep": lambda: s.doStep(0.0, T),
            "fmi2CancelStep": s.cancelStep,
            "fmi2GetBooleanStatus": lambda: s.getBooleanStatus(fmi2Terminated),
            "fmi2GetRealStatus": lambda: s.getRealStatus(2),    # fmi2LastSuccessfulTime
        }
        try:
            calls[fn]()
        except FMICallException as exc:
            return exc.status
        return 0

    def refusals(self):
        return [m for _, st, m in self.s.log.messages if st == fmi2Error and "not allowed" in m]

    def free(self):
        self.s.freeInstance()


def _cases():
    for name in NATIVE:
        for state in (I, M, C, F, TE, E):
            if state == F and name != "PlantNative":
                continue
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
            assert status == fmi2Error
            assert case.refusals() == [f"{fn}: not allowed in state {state}"]
    finally:
        case.free()


@pytest.mark.parametrize("name", NATIVE)
def test_after_a_refusal_the_instance_is_in_the_state_error(dist, name):
    """A refused call is an fmi2Error: from there only what the state error allows (the
    getters, fmi2Reset), and fmi2Reset starts afresh."""
    case = Case(dist, name, I)
    try:
        assert case.call("fmi2DoStep") == fmi2Error
        assert case.call("fmi2SetupExperiment") == fmi2Error
        assert case.refusals() == ["fmi2DoStep: not allowed in state instantiated",
                                   "fmi2SetupExperiment: not allowed in state error"]
        assert case.call("fmi2Reset") == 0
        assert case.call("fmi2SetupExperiment") == 0
    finally:
        case.free()
