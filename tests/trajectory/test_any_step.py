"""The trajectory law under any communication step a host chooses (fmus/sampling.py): each
sample at t0 + kT taken once, with the inputs of the step its instant falls in; hosts with
rounded times (libcosim's nanoseconds, a step one ulp off T); and the law in a Jacobi-type
host, where the measured position is one coupling step old (``input_age``)."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from fmus.sampling import SAMPLE_TOL
from fmus.trajectory import model as tm
from fmus.trajectory.params import TrajectoryParams

#: the law away from the end of the cut, out of reach (r_t_end: test_closed_loop.py)
P = TrajectoryParams(r_t_end=1e9)
T = P.T


def _inputs(rng, n):
    """Random inputs r_t, dr_t, f_t on both sides of the thresholds of eq. 4."""
    return np.c_[rng.uniform(-0.1, 0.1, n), rng.normal(0.0, 0.02, n),
                 np.where(rng.random(n) < 0.5, rng.uniform(0.0, 0.15, n), rng.uniform(0.1, 2, n))]


def _run(steps, u, t0=0.0, p=P):
    """Step the law from t0 by the step sizes ``steps`` with the inputs u[j] in step j;
    the state after each step."""
    st = tm.init(tuple(u[0]), p, t0)
    t, out = t0, []
    for j, h in enumerate(steps):
        st, _ = tm.step(st, tuple(u[j]), t, h, p, t0)
        t = t + h
        out.append(st)
    return out


def _reference(steps, u, t0=0.0, p=P):
    """The same, sample by sample: sample k (instant t0 + kT) is taken with the inputs of
    the last step j whose start t_j is at or before it (within the tolerance), if it lies
    before the end of the last step; the state after step j is the state after the last
    sample before t_j + h_j."""
    starts = [t0]
    for h in steps:
        starts.append(starts[-1] + h)
    tol = SAMPLE_TOL * p.T
    st = tm.init(tuple(u[0]), p, t0)
    out, k = [], 1
    for j in range(len(steps)):
        while t0 + k * p.T < starts[j + 1] - tol:
            owner = max(i for i in range(len(steps)) if starts[i] - tol <= t0 + k * p.T)
            st = tm.sample(st, tuple(u[owner]), k, p, t0)
            k += 1
        out.append(st)
    return out


@pytest.mark.parametrize("kind", ["T/10", "random up to 3T", "with zero steps", "2.5 T"])
def test_every_sample_once_with_the_inputs_of_the_step_it_falls_in(kind):
    rng = np.random.default_rng(["T/10", "random up to 3T", "with zero steps", "2.5 T"].index(kind))
    n = 300
    steps = {"T/10": np.full(n, T / 10), "2.5 T": np.full(n, 2.5 * T),
             "random up to 3T": rng.uniform(0.0, 3 * T, n),
             "with zero steps": np.where(rng.random(n) < 0.3, 0.0, rng.uniform(0, T, n))}[kind]
    u = _inputs(rng, n)
    t0 = 0.0 if kind != "random up to 3T" else 0.123
    got = _run(steps, u, t0)
    ref = _reference(steps, u, t0)
    assert got == ref
    end = t0
    for h in steps:
        end = end + h
    assert got[-1].k == max(k for k in range(2 * n * 3) if t0 + k * T < end - SAMPLE_TOL * T)


def test_nanosecond_steps_take_sample_k_in_step_k_with_its_inputs():
    """libcosim at step_size = round(1e9 / 300) ns = 3333333 ns: its times lag the grid by
    0.33 ns more each step; sample k falls 0.33 k ns after the start of step k, so it is
    taken there with that step's inputs: the law sees what it sees at h = T."""
    rng = np.random.default_rng(5)
    n = 3600                                   # 12 s
    h_ns = round(1e9 / 300) * 1e-9
    u = _inputs(rng, n)
    st, ref = tm.init(tuple(u[0]), P), tm.init(tuple(u[0]), P)
    for j in range(n):
        st, y = tm.step_flat(st, tuple(u[j]), j * h_ns, h_ns, P)
        ref, y_ref = tm.step_flat(ref, tuple(u[j]), j * T, T, P)
        assert st == ref, j
        assert st.k == j
    assert y[3:] == y_ref[3:]                   # r_tc, v_c, adapting held: the same
    assert abs(y[0] - y_ref[0]) <= abs(y[1]) * n * (T - h_ns) * 1.01 + 1e-15


def test_steps_one_ulp_off_T_take_one_sample_each():
    """fmusim steps at a size one ulp above T (and a host may step one below): every step
    still takes the sample at its start, the same states as at h = T."""
    rng = np.random.default_rng(6)
    n = 1000
    u = _inputs(rng, n)
    for h in (math.nextafter(T, 1.0), math.nextafter(T, 0.0)):
        st, ref = tm.init(tuple(u[0]), P), tm.init(tuple(u[0]), P)
        for j in range(n):
            st, _ = tm.step(st, tuple(u[j]), j * h, h, P)
            ref, _ = tm.step(ref, tuple(u[j]), j * T, T, P)
            assert st == ref, (h, j)


def test_between_samples_the_command_is_held_and_r_td_follows_the_hold():
    """At T/10 with inputs changing every sub-step, only the sub-step starting at a sample
    instant changes the command (from its own inputs); r_td moves along the hold."""
    rng = np.random.default_rng(7)
    n = 200
    u = _inputs(rng, n)
    st = tm.init(tuple(u[0]), P)
    coarse = tm.init(tuple(u[0]), P)
    last = None
    for j in range(n):
        st, y = tm.step_flat(st, tuple(u[j]), j * T / 10, T / 10, P)
        if j % 10 == 0:
            coarse, _ = tm.step(coarse, tuple(u[j]), (j // 10) * T, T, P)
            assert st == coarse
        else:
            assert y[3:] == last[3:]
            assert y[1] == last[1] and y[0] != last[0] or y[1] == 0.0
        last = y


# ------------------------------------------------------------------ Jacobi-type hosts

def _ideal_loop(age_of_inputs: float, input_age: float, b1: float = 20.0, n_samples: int = 600,
                stamped: int = 0, commands: list | None = None):
    """The law with an ideal tool that follows r_td exactly (and the cutting force of eq. 3,
    f_t = b1 |dr_t| + b3), in a host that gives it the process outputs computed from the
    tool state ``age_of_inputs`` earlier (0: Gauss-Seidel; one coupling step: Jacobi),
    stamped with the time of that state, stepping it at that coupling step (T for age 0).
    Returns the settled feed: the command's advance over the last two samples / 2T (at age
    T, eq. 4 alternates about its mean); ``commands``: filled with r_tc of every sample."""
    # eq. 4 as published: the bounds out of reach (at age T its command alternates with a
    # growing amplitude, which v_max would cut: readme, bounds)
    p = dataclasses.replace(P, input_age=input_age, stamped=stamped, v_max=1e9, e_max=1e9)
    h = age_of_inputs or T
    m = round(T / h)
    st = tm.init((p.r_t0, 0.0, 0.0, 0.0), p)
    history = [tm.outputs_flat(st, 0.0, p)]          # the tool's r_td, dr_td at t_j
    commands = [] if commands is None else commands
    for j in range(n_samples * m):
        old = bool(age_of_inputs and j)
        r, dr = history[-2][:2] if old else history[-1][:2]
        t_s = (j - 1) * h if old else j * h
        st, y = tm.step_flat(st, (r, dr, b1 * abs(dr) + p.b3, t_s), j * h, h, p)
        history.append(y)
        if j % m == 0:
            commands.append(st.r_tc)
    return (commands[-1] - commands[-3]) / (2 * T)


@pytest.mark.parametrize("age", [T, T / 10])
def test_in_a_jacobi_host_eq4_loses_the_feed_and_input_age_restores_it(age):
    """Derivation (readme, hosts that pass on old inputs): with r_t one age d old, eq. 4's
    command advances r_t(kT - d) + v T per sample, so the feed settles at v T / (T + d):
    half of v at d = T, 9 % low at d = T/10. Anchored on r_t + d dr_td it is v again."""
    v = (P.f_td - P.b3) / 20.0
    gauss_seidel = _ideal_loop(0.0, 0.0)
    assert gauss_seidel == pytest.approx(v, rel=1e-12)
    assert _ideal_loop(age, 0.0) == pytest.approx(v * T / (T + age), rel=1e-6)
    assert _ideal_loop(age, age) == pytest.approx(v, rel=1e-9)


@pytest.mark.parametrize("age", [T, T / 10])
def test_stamped_inputs_give_the_feed_in_either_host(age):
    """With ``stamped`` the law takes the inputs' age from their stamp (the time of the tool
    state they describe): under Gauss-Seidel (age 0) that is eq. 4 bit for bit, and in a
    Jacobi host (inputs one coupling step old) the feed is v again, as with input_age set
    to the step, from the same parameter set in both hosts."""
    v = (P.f_td - P.b3) / 20.0
    eq4, stamped = [], []
    _ideal_loop(0.0, 0.0, commands=eq4)
    _ideal_loop(0.0, 0.0, stamped=1, commands=stamped)
    assert stamped == eq4
    assert _ideal_loop(age, 0.0, stamped=1) == pytest.approx(v, rel=1e-9)
    assert _ideal_loop(age, age) == pytest.approx(v, rel=1e-9)


@pytest.mark.parametrize("t_s, ok", [(1.0, True), (1.0 - 1e-13, True), (1.0 + 0.99 * T, True),
                                     (1.0 - 1.99 * T, True), (1.0 - 2.01 * T, False),
                                     (1.0 + 1.01 * T, False), (0.0, False)])
def test_stamped_ages_beyond_minus_T_to_2T_are_refused(t_s, ok):
    """An age within the sample tolerance counts as 0 (the anchor is r_t itself), one
    within [-T, 2T] moves the anchor along the hold's slope, one beyond (an unconnected
    stamp, here 0 at t = 1 s) is a refused step naming the stamp."""
    # the anchor of eq. 4 alone: the bounds out of reach of this made-up state
    p = dataclasses.replace(P, stamped=1, v_max=1e9, e_max=1e9)
    k = round(1.0 / T)
    st = tm.sample(tm.init((0.0, 0.01, 0.3, 0.0), p), (0.001, 0.01, 0.3, 0.0), 1, p)
    st = st._replace(k=k - 1)          # the running interval ends at sample k, t = kT
    t_k = tm.sample_time(k, p)
    if ok:
        age = tm.stamped_age(t_k, t_s, p)
        assert age == (0.0 if abs(t_k - t_s) <= tm.SAMPLE_TOL * T else t_k - t_s)
        new = tm.sample(st, (0.002, 0.01, 0.3, t_s), k, p)
        slope = (st.r_tc - st.r_td_k) / T
        assert new.r_tc == tm.command(0.002 + age * slope if age else 0.002, 0.01, 0.3, p)[0]
    else:
        with pytest.raises(tm.StepError, match=rf"stamped t_s = {t_s!r} s: their age .* "
                                               r"beyond \[-T, 2T\]"):
            tm.sample(st, (0.002, 0.01, 0.3, t_s), k, p)


def test_stamped_needs_input_age_0_and_is_0_or_1():
    with pytest.raises(ValueError, match=r"parameter input_age = .* must be 0 with stamped = 1"):
        tm.init((0.0, 0.0, 0.0, 0.0), dataclasses.replace(P, stamped=1, input_age=T))
    with pytest.raises(ValueError, match=r"parameter stamped = 0.5 must be 0 or 1"):
        tm.init((0.0, 0.0, 0.0, 0.0), dataclasses.replace(P, stamped=0.5))


def test_input_age_beyond_one_period_is_refused():
    with pytest.raises(ValueError, match=r"parameter input_age = .* must be <= T"):
        tm.init((0.0, 0.0, 0.0), dataclasses.replace(P, input_age=2 * T))
