"""The sample grid of the sampled FMUs (controller, trajectory), for any communication step.

Sample k at ``t0 + k T`` [s] (computed, never accumulated); a step [t, t + h) takes every
sample before ``t + h`` less ``SAMPLE_TOL * T``, with the inputs of that step. Pure Python,
no FMI. The rule in full: docs/pythonfmu.md, "The Python slave layer".
"""
from __future__ import annotations

import math

#: an instant within SAMPLE_TOL * T of a communication point counts as that point
SAMPLE_TOL = 1e-9
#: the most samples one communication step may take: a longer step is refused (it would
#: run for minutes; a host asking for it has its step size wrong)
MAX_SAMPLES = 10000
#: the farthest a step may end from the start time, in periods: sample indices stay exact
#: integers in a double
MAX_PERIODS = 2.0 ** 53


class StepError(ValueError):
    """A communication step the sampled law cannot take (a negative or non-finite step
    size or time, a non-finite input): the FMU refuses it with an error status."""


def sample_time(k: int, T: float, t0: float = 0.0) -> float:
    """The instant of sample k: ``t0 + k * T`` (exactly ``k * T`` for t0 = 0)."""
    return t0 + k * T


def first_sample(t: float, T: float, t0: float = 0.0) -> int:
    """The index of the first sample at or after t (within the tolerance)."""
    return math.ceil((t - t0 - SAMPLE_TOL * T) / T)


def check_span(t: float, h: float, T: float, t0: float = 0.0, k_next: int | None = None) -> None:
    """Raise :class:`StepError` if the step [t, t + h) ends more than :data:`MAX_PERIODS`
    periods from ``t0``, or takes more than :data:`MAX_SAMPLES` samples from ``k_next`` on
    (None: not known yet, the first check only)."""
    end = t + h - SAMPLE_TOL * T
    if not abs(end - t0) < MAX_PERIODS * T:
        raise StepError(f"communication step doStep({t!r}, {h!r}) ends more than 2**53 "
                        f"periods T = {T!r} s from the start time {t0!r} s: its samples "
                        "cannot be counted")
    if k_next is not None and end - sample_time(k_next, T, t0) > MAX_SAMPLES * T:
        raise StepError(f"communication step doStep({t!r}, {h!r}) would take more than "
                        f"{MAX_SAMPLES} samples of T = {T!r} s: take shorter steps")


def samples_in(k_next: int, t: float, h: float, T: float, t0: float = 0.0) -> range:
    """The samples a communication step [t, t + h) takes: from ``k_next`` (the first one
    not taken yet) every k with ``t0 + k T < t + h - SAMPLE_TOL * T``. Raises
    :class:`StepError` for a step :func:`check_span` refuses."""
    check_span(t, h, T, t0, k_next)
    end = t + h - SAMPLE_TOL * T
    k = k_next
    while sample_time(k, T, t0) < end:
        k += 1
    return range(k_next, k)


def check_step(t: float, h: float, inputs, names) -> None:
    """Raise :class:`StepError` if the step [t, t + h) cannot be taken: t or h not finite,
    h < 0, or an input (``inputs[i]``, named ``names[i]``) not finite."""
    if not (math.isfinite(t) and math.isfinite(h) and h >= 0.0):
        raise StepError(f"communication step doStep({t!r}, {h!r}) cannot be taken: the time "
                        "and the step size must be finite and the step size >= 0")
    for name, v in zip(names, inputs):
        if not math.isfinite(v):
            raise StepError(f"input {name} = {v!r} is not finite at t = {t!r} s: no sample "
                            "can be taken from it")
