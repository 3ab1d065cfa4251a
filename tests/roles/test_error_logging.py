"""Errors reach the host whatever loggingOn says (as the Reference-FMUs log errors), and say
their numbers plainly: the Controller, Python and C, at a singular arm (q_r = [0.0, 0.0])
through fmpy with debug logging off, with it on, and with it on for other categories only.
pythonfmu 0.7.0 alone would drop the message in the first and the last case
(fmus/hostlog.py)."""
from __future__ import annotations

import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException, calloc, free
from fmpy.fmi2 import FMU2Slave, fmi2Discard, fmi2Error, fmi2Terminated

NAMES = ("Controller", "ControllerNative")
SINGULAR = {"q_r[1]": 0.0, "q_r[2]": 0.0}
WORDS = ("' failed at t = 0.0 s: ModelError: the arm is at a singular configuration "
         "(q_r = [0.0, 0.0] rad): J_rq_r is not invertible")


def _fmu(dist, name):
    fmu = dist / "fmus" / f"{name}.fmu"
    if not fmu.exists():
        pytest.skip(f"{fmu.name} was not built (no C compiler)")
    return fmu


def _errors(logged):
    return [(cat, msg.decode()) for status, cat, msg in logged if status >= fmi2Error]


@pytest.mark.parametrize("debug", [False, True])
@pytest.mark.parametrize("name", NAMES)
def test_a_singular_arm_is_reported_once_with_plain_numbers(dist, name, debug):
    logged = []
    r = simulate_fmu(str(_fmu(dist, name)), start_values=SINGULAR, debug_logging=debug,
                     logger=lambda env, inst, status, cat, msg: logged.append((status, cat, msg)))
    assert r["time"][-1] == 0.0                         # the first step is discarded: it stops
    assert _errors(logged) == [(b"logStatusError", f"{name} '{name}{WORDS}")]
    assert not any(b"np.float64" in m for _, _, m in logged)


def _callbacks(logged):
    """fmpy's callbacks with its logger proxy (a C function that formats the message, as a
    C host's logger does), into ``logged``."""
    from ctypes import byref

    from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                           fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
    from fmpy.logging import addLoggerProxy
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(
        lambda env, inst, status, cat, msg: logged.append((status, cat, msg)))
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(cb))
    return cb


@pytest.mark.parametrize("logging_on,categories", [(False, None), (True, []),
                                                   (True, ["logAll"])])
@pytest.mark.parametrize("name", NAMES)
def test_the_error_reaches_the_host_whatever_logging_says(dist, name, logging_on, categories):
    """Logging off; on; on for a category that is not the error's: the host is told once,
    and the discarded step is the FMU's last (fmi2Terminated)."""
    fmu = _fmu(dist, name)
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    logged = []
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu)), instanceName=name,
                  modelIdentifier=md.coSimulation.modelIdentifier)
    cb = _callbacks(logged)
    s.instantiate(callbacks=cb, loggingOn=logging_on)
    if categories is not None:
        s.setDebugLogging(logging_on, categories)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([vr[n] for n in SINGULAR], list(SINGULAR.values()))
    s.exitInitializationMode()
    with pytest.raises(FMICallException) as exc:
        s.doStep(0.0, 1.0 / 300.0)
    assert exc.value.status == fmi2Discard
    assert s.getBooleanStatus(fmi2Terminated)
    s.terminate()
    s.freeInstance()
    assert _errors(logged) == [(b"logStatusError", f"{name} '{name}{WORDS}")]


def test_a_percent_sign_reaches_a_printf_like_logger_as_itself():
    """The host's logger takes the message as a format (FMI 2.0): a '%' is sent doubled."""
    from fmus.hostlog import HostLogger
    got = []
    h = HostLogger(0, b"x", lambda env, name, status, cat, msg: got.append(msg), 0)
    h.send(3, "logStatusError", "5 % off")
    assert got == [b"5 %% off"]
