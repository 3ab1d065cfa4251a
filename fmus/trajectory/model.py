"""On-line cutting trajectory modification (paper section 2, eq. 3-5, Remark 1): a discrete law
sampled with period T exactly on the grid t0 + k T (computed, never accumulated).

:func:`step` / :func:`step_flat` advance a :class:`TrajectoryState` over a communication step
[t, t + h), any h >= 0, taking the samples due in it with the inputs of time t (r_t [m],
dr_t [m/s], f_t [N], t_s [s]), and give ``OUTPUTS`` at t + h (r_td [m], dr_td [m/s],
ddr_td [m/s2], r_tc [m], v_c [m/s], adapting [1]): no direct feedthrough. Eq. 4 is
:func:`command`, eq. 5 :func:`hold`, Remark 1 :func:`pe_term`, the hosts' input age
:func:`anchor`; the reading of eq. 5 and the state machine: readme.
"""
from __future__ import annotations

import math
from typing import NamedTuple

from ..sampling import SAMPLE_TOL, StepError, check_step, first_sample, samples_in  # noqa: F401
from ..sampling import sample_time as grid_time
from .params import TrajectoryParams, validate

#: FMI input names, units and meanings (in the order of the ``inputs`` vector)
INPUTS = (
    ("r_t", "m", "measured tangential tool position along the edge (process output r_t)"),
    ("dr_t", "m/s", "measured tangential tool velocity (process output dr_t)"),
    ("f_t", "N", "measured tangential cutting force (process output f_t)"),
    ("t_s", "s", "time of the tool state r_t, dr_t, f_t describe (process output t_s; used "
                 "with stamped = 1)"),
)

#: FMI output names, units and meanings (keys of the dict returned by ``outputs``)
OUTPUTS = (
    ("r_td", "m", "desired tangential position r_td' = r_td + PE term (eq. 5, Remark 1)"),
    ("dr_td", "m/s", "desired tangential velocity: slope of the hold + PE term"),
    ("ddr_td", "m/s2", "desired tangential acceleration: 0 inside a hold interval + PE term "
                       "(the slope jumps at the samples are not output)"),
    ("r_tc", "m", "position command of the last sample, eq. 4"),
    ("v_c", "m/s", "commanded feed (r_tc(kT) - r_t(kT)) / T of the last sample"),
    ("adapting", "1", "1 if the last sample used the force-adaptive branch of eq. 4, else 0"),
)


class TrajectoryState(NamedTuple):
    """State of the sampled law. ``k``: index of the last sample taken (-1: none yet);
    the hold on [kT, (k+1)T) runs from ``r_td_k`` = r_td(kT) to ``r_tc`` = r_tc(kT);
    ``v_c`` and ``adapting`` describe the last sample (outputs only); ``stopping``: 1 from
    the first sample whose hold the end of the cut bounded (:func:`bounded_stop`)."""
    k: int = -1
    r_td_k: float = 0.0
    r_tc: float = 0.0
    v_c: float = 0.0
    adapting: int = 0
    stopping: int = 0


STATE_NAMES = TrajectoryState._fields


def sample_time(k: int, p: TrajectoryParams, t0: float = 0.0) -> float:
    """The instant of sample k: exactly ``t0 + k * T`` (never accumulated)."""
    return grid_time(k, p.T, t0)


def stamped_age(t_k: float, t_s: float, p: TrajectoryParams) -> float:
    """The age of inputs stamped t_s at the sample instant t_k (``stamped``): t_k - t_s, 0
    within the sample tolerance (as a host with rounded times meets the sample instants).
    StepError for an age beyond [-T, 2T] (readme: hosts that pass on old inputs)."""
    age = t_k - t_s
    if abs(age) <= SAMPLE_TOL * p.T:
        return 0.0
    if not -p.T <= age <= 2.0 * p.T:
        raise StepError(f"the inputs r_t, dr_t, f_t at the sample t = {t_k!r} s are stamped "
                        f"t_s = {t_s!r} s: their age {age!r} s lies beyond [-T, 2T] (T = "
                        f"{p.T!r} s); is the process's t_s connected to the trajectory's t_s?")
    return age


def anchor(r_t: float, age: float, state: "TrajectoryState", p: TrajectoryParams) -> float:
    """The tool position at the sample instant from a position r_t measured ``age``
    earlier (``input_age`` or :func:`stamped_age`): r_t plus the hold's advance over that age, ``r_t + age
    dr_td`` with dr_td the slope of the running hold interval (exact for 0 <= age <= T,
    an extrapolation along it beyond) (readme: hosts that pass on old inputs); r_t itself
    for age = 0 (eq. 4 as published) and before the first sample."""
    if age == 0.0 or state.k < 0:
        return r_t
    return r_t + age * ((state.r_tc - state.r_td_k) / p.T)


def command(r_t: float, dr_t: float, f_t: float, p: TrajectoryParams) -> tuple[float, bool]:
    """Eq. 4: the position command r_tc(kT) and whether the force-adaptive branch was used."""
    if p.modify and f_t - p.b3 > p.v_e:
        return r_t + dr_t * (p.f_td - p.b3) * p.T / (f_t - p.b3), True
    return r_t + p.v0 * p.T, False


def pe_term(t: float, p: TrajectoryParams) -> tuple[float, float, float]:
    """Remark 1: alpha w_pe(t) = pe_amp sin(2 pi pe_freq t) and its two time derivatives."""
    if p.pe_amp == 0.0:
        return 0.0, 0.0, 0.0
    w = 2.0 * math.pi * p.pe_freq
    s, c = math.sin(w * t), math.cos(w * t)
    return p.pe_amp * s, p.pe_amp * w * c, -p.pe_amp * w * w * s


def sample(state: TrajectoryState, inputs, k: int, p: TrajectoryParams,
           t0: float = 0.0) -> TrajectoryState:
    """Take sample k (at t0 + kT) with the inputs ``(r_t, dr_t, f_t)``: eq. 4 (anchored on
    :func:`anchor`), then start the hold interval [t0 + kT, t0 + (k+1)T) of eq. 5 at
    r_td(kT) (the end of the previous interval, = r_tc((k-1)T); for the first sample
    r_td(kT) = r_tc(kT)).

    The excitation of Remark 1 that the tool follows is removed from the measured r_t
    before eq. 4 (otherwise the hold would integrate it sample after sample)."""
    r_t, dr_t, f_t = float(inputs[0]), float(inputs[1]), float(inputs[2])
    t_k = sample_time(k, p, t0)
    if state.k < 0:
        age = 0.0
    elif p.stamped:
        age = stamped_age(t_k, float(inputs[3]), p)
    else:
        age = p.input_age
    r_t_base = anchor(r_t, age, state, p) - pe_term(t_k, p)[0]
    r_a = bounded_anchor(r_t_base, state, p)
    r_tc, adapt = command(r_a, dr_t, f_t, p)
    r_tc, stopping = bounded_stop(r_a, r_tc, state.stopping, p)
    if state.k < 0:
        r_td_k = r_tc
    else:
        r_td_k = state.r_tc
        r_tc = bounded_end(r_td_k, r_tc, p)
    return TrajectoryState(k=int(k), r_td_k=r_td_k, r_tc=r_tc, v_c=(r_tc - r_t_base) / p.T,
                           adapting=int(adapt), stopping=stopping)


def bounded_anchor(r_t: float, state: TrajectoryState, p: TrajectoryParams) -> float:
    """The position eq. 4 anchors on: the measured r_t, but at most e_max from the reference
    r_td(kT) = ``state.r_tc`` (readme: bounds). The hold starts each period from the
    measured position, so a steady offset e of the tool on its reference is a feed bias
    e / T, which a controller that does not track would feed on."""
    if state.k < 0:
        return r_t
    if r_t - state.r_tc > p.e_max:
        return state.r_tc + p.e_max
    if r_t - state.r_tc < -p.e_max:
        return state.r_tc - p.e_max
    return r_t


def bounded_end(r_td_k: float, r_tc: float, p: TrajectoryParams) -> float:
    """The end r_tc of the hold interval starting at ``r_td_k``, moved back so that its
    slope |dr_td| is at most v_max (readme: bounds)."""
    if r_tc - r_td_k > p.v_max * p.T:
        return r_td_k + p.v_max * p.T
    if r_tc - r_td_k < -p.v_max * p.T:
        return r_td_k - p.v_max * p.T
    return r_tc


def bounded_stop(r_a: float, r_tc: float, stopping: int,
                 p: TrajectoryParams) -> tuple[float, int]:
    """Eq. 4's command r_tc (anchored on ``r_a``, the measured position) with its feed
    bounded by the end of the cut, and whether the stop has begun (readme: the end of the
    cut): the feed towards r_t_end at most v(d) = sqrt(2 a d + (a tau)^2) - a tau, d the
    distance left, a = a_stop, tau = tau_stop (it falls at a_stop at most, like sqrt(2 a d)
    far from the end, like d / tau near it); from the first sample it bounds on, that feed
    (also back, past the end), whatever eq. 4 says. Anchored as eq. 4 is, the hold keeps
    eq. 4's give: at rest the reference follows the tool."""
    room = p.r_t_end - r_a
    d = abs(room)
    c = p.a_stop * p.tau_stop
    v = math.sqrt(2.0 * p.a_stop * d + c * c) - c
    step = (v if room >= 0.0 else -v) * p.T
    if stopping or r_tc - r_a > step:
        return r_a + step, 1
    return r_tc, stopping


def hold(state: TrajectoryState, t: float, p: TrajectoryParams,
         t0: float = 0.0) -> tuple[float, float]:
    """Eq. 5 without the PE term: (r_td(t), dr_td(t)) for t in [t0 + kT, t0 + (k+1)T]."""
    if state.k < 0:
        return p.r_t0, 0.0
    u = (t - sample_time(state.k, p, t0)) / p.T
    return state.r_td_k + (state.r_tc - state.r_td_k) * u, (state.r_tc - state.r_td_k) / p.T


#: the output names in the order of ``OUTPUTS`` (of the tuples of ``outputs_flat``)
OUTPUT_NAMES = tuple(n for n, _, _ in OUTPUTS)
#: the input names in the order of ``INPUTS`` (of the ``inputs`` vector)
INPUT_NAMES = tuple(n for n, _, _ in INPUTS)


def outputs(state: TrajectoryState, t: float, p: TrajectoryParams, t0: float = 0.0) -> dict:
    """The outputs (names of ``OUTPUTS``) at time t (after the samples due at t)."""
    return dict(zip(OUTPUT_NAMES, outputs_flat(state, t, p, t0)))


def outputs_flat(state: TrajectoryState, t: float, p: TrajectoryParams,
                 t0: float = 0.0) -> tuple:
    """:func:`outputs` as a tuple of floats in the order of ``OUTPUTS`` (r_td, dr_td,
    ddr_td, r_tc, v_c, adapting)."""
    r, dr = hold(state, t, p, t0)
    w, dw, ddw = pe_term(t, p)
    return (r + w, dr + dw, 0.0 + ddw, state.r_tc if state.k >= 0 else p.r_t0,
            state.v_c, float(state.adapting))


def initial_state(p: TrajectoryParams | None = None) -> TrajectoryState:
    """The state before any sample (outputs r_td = r_t0)."""
    if p is not None:
        validate(p)
    return TrajectoryState()


def init(inputs, p: TrajectoryParams, t0: float = 0.0) -> TrajectoryState:
    """Validate p and take the first sample (k = 0, at the start time t0) with the inputs
    at t0: r_td(t0) = r_tc(t0). For the FMU's exitInitializationMode."""
    validate(p)
    check_step(t0, 0.0, inputs, INPUT_NAMES)
    return sample(TrajectoryState(), inputs, 0, p, t0)


def step(state: TrajectoryState, inputs, t: float, h: float, p: TrajectoryParams,
         t0: float = 0.0) -> tuple[TrajectoryState, dict]:
    """Advance the law over [t, t+h): :func:`step_flat`, with the outputs as a dict."""
    state, vals = step_flat(state, inputs, t, h, p, t0)
    return state, dict(zip(OUTPUT_NAMES, vals))


def step_flat(state: TrajectoryState, inputs, t: float, h: float, p: TrajectoryParams,
              t0: float = 0.0) -> tuple[TrajectoryState, tuple]:
    """Advance the law over the communication step [t, t+h), any h >= 0.

    Takes every sample k (next after ``state.k``; the first one: the sample at or after t)
    with t0 + kT < t + h - SAMPLE_TOL*T, all with the inputs of time t (held over the step).
    A sample at t + h is left to the next step, which gets the inputs of t + h. With h = T
    or T/n on the grid every sample is taken at the start of a step with its own inputs.
    Returns ``(new_state, outputs_flat(new_state, t + h))``. Raises :class:`StepError` for a
    step that cannot be taken (h < 0, t or h or an input not finite)."""
    check_step(t, h, inputs, INPUT_NAMES)
    k0 = state.k + 1 if state.k >= 0 else first_sample(t, p.T, t0)
    for k in samples_in(k0, t, h, p.T, t0):
        state = sample(state, inputs, k, p, t0)
    return state, outputs_flat(state, t + h, p, t0)
