"""Drive a native FMU in FMI 2.0 (fmpy's FMU2Slave) or FMI 3.0 (FMU3Slave) through one input
table with the same calls, and a Model Exchange FMU (FMU2Model, FMU3Model) through a
fixed-step RK4 of this file's own."""
from __future__ import annotations

import math
import shutil
from ctypes import POINTER, c_double

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model
from fmpy.fmi3 import FMU3Model, FMU3Slave

import native_drive


class Log3:
    """An FMI 3.0 logger that keeps the messages (status, message), for the FMU's lifetime."""

    def __init__(self):
        self.messages: list[tuple[int, str]] = []

    def __call__(self, env, status, category, message):
        self.messages.append((status, message.decode()))


def instance(fmu, unzip, name, *, model_exchange=False):
    """An instantiated FMU (FMI 2.0 or 3.0, co-simulation or Model Exchange) with its log
    (``.log``: an FMI 2.0 :func:`native_drive.Log`, or a :class:`Log3`)."""
    md = read_model_description(str(fmu))
    kind = md.modelExchange if model_exchange else md.coSimulation
    kw = dict(guid=md.guid, unzipDirectory=unzip, modelIdentifier=kind.modelIdentifier,
              instanceName=name)
    if md.fmiVersion == "3.0":
        s = (FMU3Model if model_exchange else FMU3Slave)(**kw)
        s.log = Log3()
        s.instantiate(loggingOn=True, logMessage=s.log)
    elif model_exchange:
        s = FMU2Model(**kw)
        s.log = native_drive.Log()
        s.instantiate(callbacks=s.log.callbacks, loggingOn=True)
    else:
        return native_drive.slave(fmu, unzip, name)
    return s


def set_real(s, vr, values):
    """fmi2SetReal or fmi3SetFloat64."""
    (s.setFloat64 if hasattr(s, "setFloat64") else s.setReal)(vr, [float(x) for x in values])


def get_real(s, vr):
    """fmi2GetReal or fmi3GetFloat64."""
    return (s.getFloat64 if hasattr(s, "getFloat64") else s.getReal)(vr)


def initialize(s, t0: float = 0.0, before=None):
    """Into initialization mode at t0 (``before(s)`` first: parameters)."""
    if hasattr(s, "setupExperiment"):
        if before:
            before(s)
        s.setupExperiment(startTime=t0)
        s.enterInitializationMode()
    else:
        if before:
            before(s)
        s.enterInitializationMode(startTime=t0)


def run(fmu, inputs, u: np.ndarray, h: float, params: dict | None = None):
    """Step ``fmu`` on t_k = k h with the inputs ``u[k]`` (columns: ``inputs``) set before
    step k, ``u[0]`` in initialization mode too. Returns the output names and the outputs
    after initialization and after each step (len(u) + 1 rows)."""
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outs = [v.name for v in md.modelVariables if v.causality == "output"]
    ivr, ovr = [vr[n] for n in inputs], [vr[n] for n in outs]
    unzip = extract(str(fmu))
    try:
        s = instance(fmu, unzip, "twin")
        initialize(s, 0.0, (lambda s: set_real(s, [vr[k] for k in params], params.values()))
                   if params else None)
        set_real(s, ivr, u[0])
        s.exitInitializationMode()
        rows = [get_real(s, ovr)]
        for k in range(len(u)):
            set_real(s, ivr, u[k])
            s.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
            rows.append(get_real(s, ovr))
        s.terminate()
        s.freeInstance()
    finally:
        shutil.rmtree(unzip, ignore_errors=True)
    return outs, np.array(rows)


#: integrators.RK4_WEIGHTS as fmus/plant/native/model.c writes them
RK4_B = (1.0 / 6.0, 2.0 / 6.0, 2.0 / 6.0, 1.0 / 6.0)


def rk4(fmu, inputs, u: np.ndarray, h: float, h_max: float, outputs):
    """A Model Exchange FMU stepped as the co-simulation plant steps itself (slave.Plant.step):
    per communication step k, the inputs ``u[k]`` held, ceil(h / h_max) classical RK4
    substeps of h / n_sub on der(x) from the FMU; then the time t_k + h, the state, and the
    outputs (columns: ``outputs``) read. Returns len(u) + 1 rows (the first after
    initialization)."""
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    ivr, ovr = [vr[n] for n in inputs], [vr[n] for n in outputs]
    nx = len(md.derivatives)
    x, dx = np.zeros(nx), np.zeros(nx)
    px, pdx = x.ctypes.data_as(POINTER(c_double)), dx.ctypes.data_as(POINTER(c_double))
    unzip = extract(str(fmu))
    fmi3 = md.fmiVersion == "3.0"
    try:
        s = instance(fmu, unzip, "me", model_exchange=True)
        derivative = s.getContinuousStateDerivatives if fmi3 else s.getDerivatives
        initialize(s)
        set_real(s, ivr, u[0])
        s.exitInitializationMode()
        (s.updateDiscreteStates if fmi3 else s.newDiscreteStates)()
        s.enterContinuousTimeMode()
        rows = [get_real(s, ovr)]
        s.getContinuousStates(px, nx)
        state = x.copy()

        def f(t, y):
            x[:] = y
            s.setTime(t)
            s.setContinuousStates(px, nx)
            derivative(pdx, nx)
            return dx.copy()

        n_sub = max(1, math.ceil(h / h_max - 1e-9))
        hs = h / n_sub
        hh = 0.5 * hs
        b0, b1, b2, b3 = RK4_B
        for k in range(len(u)):
            set_real(s, ivr, u[k])
            t0 = k * h
            for j in range(n_sub):
                t = t0 + j * hs
                k1 = f(t, state)
                k2 = f(t + hh, state + hh * k1)
                k3 = f(t + hh, state + hh * k2)
                k4 = f(t + hs, state + hs * k3)
                state = state + hs * (b0 * k1 + b1 * k2 + b2 * k3 + b3 * k4)
            x[:] = state
            s.setTime(t0 + h)
            s.setContinuousStates(px, nx)
            s.completedIntegratorStep()
            rows.append(get_real(s, ovr))
        s.terminate()
        s.freeInstance()
    finally:
        shutil.rmtree(unzip, ignore_errors=True)
    return np.array(rows)


def bits(a: np.ndarray) -> np.ndarray:
    """The doubles of a as their 64-bit patterns (for equality bit for bit: -0.0 != 0.0)."""
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)
