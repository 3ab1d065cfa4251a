"""The input clocks of FMI 3.0 co-simulation FMUs: the time-based periodic ones, which the
master activates.

An FMU with such clocks (``intervalVariability`` constant or fixed) is instantiated with
``eventModeUsed``. In initialization mode the master reads each clock's interval and shift
(fmi3GetIntervalDecimal, fmi3GetShiftDecimal); they must be whole multiples of the FMU's
communication step, so that every activation instant is one of its communication points.
At such a point the master enters Event Mode (the first time: the one after
fmi3ExitInitializationMode), activates the clocks due there (fmi3SetClock), exchanges as at
any point, then updates the discrete states (fmi3UpdateDiscreteStates, until no further
update is needed) and enters Step Mode before fmi3DoStep. Other clocks (tunable, changing,
countdown, triggered, output clocks) are refused, in the user's words, before anything runs.
"""
from __future__ import annotations

import ctypes
import math
from dataclasses import dataclass

from ..ssp.wiring import ModelInfo

#: the interval kinds of a time-based periodic clock the master activates on a fixed grid
PERIODIC = ("constant", "fixed")

#: discrete-state updates allowed at one event before the master gives up
MAX_UPDATES = 100


def _clock_vars(info: ModelInfo) -> list:
    return [v for v in info.md.modelVariables if v.type == "Clock"]


def input_clocks(info: ModelInfo) -> list[int]:
    """The value references of the FMU's input clocks (none for FMI 2.0 and Model
    Exchange)."""
    if info.fmi_version != "3.0":
        return []
    return [v.valueReference for v in _clock_vars(info) if v.causality == "input"]


def clock_problems(name: str, info: ModelInfo, model_exchange: bool) -> list[str]:
    """Why the master cannot drive the clocks of component ``name`` (none: it can)."""
    if info.fmi_version != "3.0":
        return []
    fmu = info.path.name
    out = []
    for v in _clock_vars(info):
        kind = v.intervalVariability
        if model_exchange:
            out.append(f"{name}: {fmu} has the clock {v.name!r}: the master integrates Model "
                       "Exchange FMUs without clocks; use its co-simulation interface")
        elif v.causality != "input":
            out.append(f"{name}: {fmu} has the output clock {v.name!r}: the master activates "
                       "input clocks only (time-based periodic ones)")
        elif kind not in PERIODIC:
            out.append(f"{name}: {fmu}'s input clock {v.name!r} is {kind or 'of no interval'} "
                       f"(intervalVariability): the master activates periodic clocks only "
                       f"({' or '.join(PERIODIC)})")
    cs = info.md.coSimulation
    if not out and input_clocks(info) and cs is not None and not cs.hasEventMode:
        out.append(f"{name}: {fmu} has input clocks but no event mode (hasEventMode = false): "
                   "its clocks cannot be activated")
    return out


@dataclass(frozen=True)
class Schedule:
    """When an FMU's clocks are active: clock ``vrs[i]`` at the FMU's communication points
    ``j = shifts[i] + k * periods[i]`` (k = 0, 1, ...), in units of its step."""
    vrs: tuple[int, ...]
    periods: tuple[int, ...]
    shifts: tuple[int, ...]

    def due(self, j: int) -> list[int]:
        """The clocks active at the FMU's communication point ``j``."""
        return [vr for vr, n, s in zip(self.vrs, self.periods, self.shifts)
                if j >= s and (j - s) % n == 0]


def _steps(name: str, what: str, clock: str, seconds: float, h: float) -> int:
    """``seconds`` as a whole number of steps ``h``; else a message naming the clock."""
    ratio = seconds / h
    n = round(ratio)
    if not math.isfinite(ratio) or abs(ratio - n) > 1e-9 * max(1.0, abs(n)):
        raise ValueError(f"{name}: the {what} {seconds!r} s of its clock {clock!r} is not a "
                         f"multiple of its communication step {h!r} s: its activations must "
                         "fall on communication points (set the step size or the clock's "
                         "interval so that it is)")
    return n


def read_timing(fmu, vrs: list[int]) -> tuple[list[float], list[float]]:
    """The intervals and shifts (s) of the clocks ``vrs`` of an FMU (fmpy's FMU3Slave) in
    initialization mode."""
    n = len(vrs)
    refs = (ctypes.c_uint32 * n)(*vrs)
    intervals, shifts = (ctypes.c_double * n)(), (ctypes.c_double * n)()
    qualifiers = (ctypes.c_int * n)()
    fmu.getIntervalDecimal(refs, intervals, qualifiers)
    fmu.getShiftDecimal(refs, shifts)
    return list(intervals), list(shifts)


def make_schedule(name: str, info: ModelInfo, intervals: list[float], shifts: list[float],
                  h: float) -> Schedule:
    """The schedule of component ``name``'s input clocks (:func:`input_clocks` order) from
    their intervals and shifts, its communication step ``h``; a ValueError names a clock
    whose instants are not communication points."""
    vrs = input_clocks(info)
    names = {v.valueReference: v.name for v in _clock_vars(info)}
    periods, offsets = [], []
    for vr, T, s in zip(vrs, intervals, shifts):
        p = _steps(name, "interval", names[vr], T, h)
        if p < 1:
            raise ValueError(f"{name}: the interval {T!r} s of its clock {names[vr]!r} is "
                             f"shorter than its communication step {h!r} s")
        periods.append(p)
        offsets.append(_steps(name, "shift", names[vr], s, h))
    return Schedule(tuple(vrs), tuple(periods), tuple(offsets))
