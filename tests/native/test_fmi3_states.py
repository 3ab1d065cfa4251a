"""The FMI 3.0 native FMUs keep the FMI 3.0 state machines: a function called in a state the
standard does not allow returns fmi3Error and logs "<function>: not allowed in state
<State>", and in a state it allows it is not refused.

The cases are the FMI 3.0 standard's (the state machines of co-simulation and of Model
Exchange, and the functions each state allows), written out here, not taken from the FMU's
code: a few per group of functions. StepDiscarded is reached through a discarded step of the
plant (a force stamp of neither state), Error through an unknown value reference."""
from __future__ import annotations

from ctypes import POINTER, c_double

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from twin_drive import instance

T = 1.0 / 300.0
I, M, S, D, TE, E = ("Instantiated", "InitializationMode", "StepMode", "StepDiscarded",
                     "Terminated", "Error")
EV, CT = "EventMode", "ContinuousTimeMode"

#: co-simulation: (function, state, allowed by FMI 3.0)
CS_CASES = [
    ("fmi3EnterInitializationMode", I, True), ("fmi3EnterInitializationMode", S, False),
    ("fmi3EnterInitializationMode", TE, False),
    ("fmi3ExitInitializationMode", M, True), ("fmi3ExitInitializationMode", I, False),
    ("fmi3ExitInitializationMode", S, False),
    ("fmi3DoStep", S, True), ("fmi3DoStep", I, False), ("fmi3DoStep", M, False),
    ("fmi3DoStep", D, False), ("fmi3DoStep", TE, False),
    ("fmi3Terminate", S, True), ("fmi3Terminate", D, True), ("fmi3Terminate", I, False),
    ("fmi3Terminate", M, False),
    ("fmi3GetFloat64", M, True), ("fmi3GetFloat64", S, True), ("fmi3GetFloat64", TE, True),
    ("fmi3GetFloat64", I, False),
    ("fmi3SetFloat64", I, True), ("fmi3SetFloat64", S, True), ("fmi3SetFloat64", TE, False),
    ("fmi3GetFMUState", S, True), ("fmi3GetFMUState", M, True),
    ("fmi3Reset", S, True), ("fmi3Reset", E, True),
    ("fmi3EnterEventMode", I, False), ("fmi3EnterEventMode", M, False),
]
#: Model Exchange
ME_CASES = [
    ("fmi3ExitInitializationMode", M, True), ("fmi3ExitInitializationMode", EV, False),
    ("fmi3EnterContinuousTimeMode", EV, True), ("fmi3EnterContinuousTimeMode", M, False),
    ("fmi3EnterContinuousTimeMode", CT, False),
    ("fmi3UpdateDiscreteStates", EV, True), ("fmi3UpdateDiscreteStates", CT, False),
    ("fmi3SetTime", EV, True), ("fmi3SetTime", CT, True), ("fmi3SetTime", I, False),
    ("fmi3SetTime", M, False),
    ("fmi3SetContinuousStates", CT, True), ("fmi3SetContinuousStates", EV, False),
    ("fmi3SetContinuousStates", M, False),
    ("fmi3GetContinuousStateDerivatives", CT, True), ("fmi3GetContinuousStateDerivatives", EV, True),
    ("fmi3GetContinuousStateDerivatives", I, False),
    ("fmi3CompletedIntegratorStep", CT, True), ("fmi3CompletedIntegratorStep", EV, False),
    ("fmi3EnterEventMode", CT, True), ("fmi3EnterEventMode", M, False),
    ("fmi3Terminate", EV, True), ("fmi3Terminate", CT, True), ("fmi3Terminate", M, False),
    ("fmi3GetFloat64", CT, True), ("fmi3GetFloat64", I, False),
]


class Case:
    """A fresh instance of an FMI 3.0 FMU brought to a state."""

    def __init__(self, fmu, state, me):
        self.md = read_model_description(str(fmu))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.unzip = extract(str(fmu))
        self.s = instance(fmu, self.unzip, "states", model_exchange=me)
        self.x = np.zeros(12)
        self.px = self.x.ctypes.data_as(POINTER(c_double))
        self.go(state)
        self.s.log.messages.clear()

    def go(self, state):
        s = self.s
        if state == I:
            return
        if state == D:
            s.setFloat64([self.vr["force_jacobian"]], [1.0])
        s.enterInitializationMode(startTime=0.0)
        if state == M:
            return
        s.exitInitializationMode()
        if state == D:      # a stamp of neither the current nor the previous state
            s.setFloat64([self.vr["t_s"]], [-1.0])
            with pytest.raises(FMICallException) as e:
                s.doStep(0.0, T)
            assert e.value.status == 2                          # fmi3Discard
        elif state == TE:
            s.terminate()
        elif state == E:
            with pytest.raises(FMICallException):
                s.setFloat64([10 ** 6], [0.0])
        elif state == CT:
            s.updateDiscreteStates()
            s.enterContinuousTimeMode()

    def call(self, fn) -> int:
        s, vr = self.s, self.vr
        calls = {
            "fmi3EnterInitializationMode": lambda: s.enterInitializationMode(startTime=0.0),
            "fmi3ExitInitializationMode": lambda: s.exitInitializationMode(),
            "fmi3DoStep": lambda: s.doStep(0.0, T),
            "fmi3Terminate": lambda: s.terminate(),
            "fmi3Reset": lambda: s.reset(),
            "fmi3GetFloat64": lambda: s.getFloat64([vr["q_r[1]"]]),
            "fmi3SetFloat64": lambda: s.setFloat64([vr["tau[1]"]], [0.1]),
            "fmi3GetFMUState": lambda: s.freeFMUState(s.getFMUState()),
            "fmi3EnterEventMode": lambda: s.enterEventMode(),
            "fmi3EnterContinuousTimeMode": lambda: s.enterContinuousTimeMode(),
            "fmi3UpdateDiscreteStates": lambda: s.updateDiscreteStates(),
            "fmi3SetTime": lambda: s.setTime(0.0),
            "fmi3SetContinuousStates": lambda: s.setContinuousStates(self.px, 12),
            "fmi3GetContinuousStateDerivatives":
                lambda: s.getContinuousStateDerivatives(self.px, 12),
            "fmi3CompletedIntegratorStep": lambda: s.completedIntegratorStep(),
        }
        if fn == "fmi3SetContinuousStates" and self.md.modelExchange is not None:
            try:                        # a valid state: the current one
                s.getContinuousStates(self.px, 12)
            except FMICallException:
                pass
            self.s.log.messages.clear()
        try:
            calls[fn]()
        except FMICallException as exc:
            return exc.status
        return 0

    def refusals(self):
        return [m for st, m in self.s.log.messages if st == 3 and "not allowed" in m]


def _check(fmu, fn, state, ok, me):
    case = Case(fmu, state, me)
    try:
        status = case.call(fn)
        if ok:
            assert case.refusals() == [] and status in (0, 1), (status, case.s.log.messages)
        else:
            assert status == 3                                   # fmi3Error
            assert case.refusals() == [f"{fn}: not allowed in state {state}"]
    finally:
        case.s.freeInstance()


@pytest.mark.parametrize("fn,state,ok", CS_CASES)
def test_co_simulation(dist, fn, state, ok):
    fmu = dist / "fmi3" / "PlantNative.fmu"
    if not fmu.exists():
        pytest.skip("the native FMUs were not built (no C compiler)")
    _check(fmu, fn, state, ok, me=False)


@pytest.mark.parametrize("fn,state,ok", ME_CASES)
def test_model_exchange(dist, fn, state, ok):
    fmu = dist / "fmi3" / "PlantNativeME.fmu"
    if not fmu.exists():
        pytest.skip("the native FMUs were not built (no C compiler)")
    _check(fmu, fn, state, ok, me=True)


def test_after_a_refusal_the_instance_is_in_the_state_error(dist):
    case = Case(dist / "fmi3" / "TrajectoryNative.fmu", I, me=False)
    try:
        assert case.call("fmi3DoStep") == 3
        assert case.call("fmi3EnterInitializationMode") == 3
        assert case.refusals()[-1] == "fmi3EnterInitializationMode: not allowed in state Error"
        assert case.call("fmi3Reset") == 0
        assert case.call("fmi3EnterInitializationMode") == 0
    finally:
        case.s.freeInstance()
