"""Trajectory model (fmus/trajectory/model.py): eq. 4, the hold of eq. 5, Remark 1, and
the sampled state machine on the exact grid k*T."""
import dataclasses
import math

import numpy as np
import pytest

from fmus.params import fields, table
from fmus.trajectory import model as tm
from fmus.trajectory.params import TrajectoryParams

#: the law away from the end of the cut, out of reach (r_t_end: test_closed_loop.py)
P = TrajectoryParams(r_t_end=1e9)


def rounding(slope, t, r):
    """Floating-point bound of evaluating the hold at time t: the time carries
    spacing(t), the position spacing(r)."""
    return 4.0 * (abs(slope) * np.spacing(abs(t)) + np.spacing(abs(r)))


def eq3(b1, dr_t, b3=P.b3):
    """The cutting force of eq. 3 (the process model with b2 = 0, in contact)."""
    return b1 * abs(dr_t) + b3


# ------------------------------------------------------------------ eq. 4

@pytest.mark.parametrize("b1", [10.0, 20.0, 40.0, 80.0, 250.0])
@pytest.mark.parametrize("dr_t", [0.0025, 0.004, 0.03, -0.01])
def test_commanded_feed_is_the_force_balancing_feed(b1, dr_t):
    r_t = 0.0123
    r_tc, adapt = tm.command(r_t, dr_t, eq3(b1, dr_t), P)
    assert adapt
    assert (r_tc - r_t) / P.T == pytest.approx(math.copysign((P.f_td - P.b3) / b1, dr_t),
                                               rel=1e-9)


@pytest.mark.parametrize("b1, v_start", [(20.0, 0.002), (40.0, 0.05), (80.0, 0.011)])
def test_feed_reaches_the_force_balancing_feed_after_one_sample(b1, v_start):
    """The tool follows r_td; one sample at the tool's speed v_start makes the hold's
    slope, and so the tool's next feed, (f_td - b3) / b1."""
    st = tm.TrajectoryState(k=10, r_td_k=0.02 - v_start * P.T, r_tc=0.02)   # slope v_start
    t = tm.sample_time(11, P)
    r_t, dr_t = tm.hold(st, t, P)
    assert dr_t == pytest.approx(v_start)
    st, o = tm.step(st, (r_t, dr_t, eq3(b1, dr_t)), t, P.T, P)
    v = (P.f_td - P.b3) / b1
    assert st.k == 11 and st.adapting == 1
    assert st.v_c == pytest.approx(v, rel=1e-9)
    assert o["dr_td"] == pytest.approx(v, rel=1e-9)
    assert o["r_td"] == pytest.approx(r_t + v * P.T, rel=1e-12)
    # the next sample, at that feed: f_t = f_td, and the feed stays
    st, o = tm.step(st, (o["r_td"], o["dr_td"], eq3(b1, o["dr_td"])), t + P.T, P.T, P)
    assert eq3(b1, v) == pytest.approx(P.f_td)
    assert o["dr_td"] == pytest.approx(v, rel=1e-9)


@pytest.mark.parametrize("f_t", [0.0, P.b3, P.b3 + 0.5 * P.v_e, P.b3 + 0.999 * P.v_e, 0.05])
def test_default_feed_below_v_e(f_t):
    r_tc, adapt = tm.command(0.01, 0.02, f_t, P)
    assert not adapt
    assert r_tc == 0.01 + P.v0 * P.T
    r_tc, adapt = tm.command(0.01, 0.02, P.b3 + 1.001 * P.v_e, P)
    assert adapt


def test_default_feed_at_exactly_v_e():
    """f_t - b3 = v_e exactly (dyadic values): eq. 4 needs f_t - b3 > v_e."""
    p = dataclasses.replace(P, b3=0.125, v_e=0.0625)
    assert not tm.command(0.01, 0.02, 0.1875, p)[1]


def test_modify_off_is_the_constant_feed_v0():
    p = dataclasses.replace(P, modify=0)
    for f_t in (0.0, 0.3, 5.0):
        r_tc, adapt = tm.command(0.01, 0.02, f_t, p)
        assert not adapt and r_tc == 0.01 + p.v0 * p.T


# ------------------------------------------------------------------ eq. 5

def test_initial_value_is_the_first_command_and_the_hold_reaches_each_command():
    st = tm.init((-0.08, 0.0, 0.0), P)                     # at rest: v0 branch
    o = tm.outputs(st, 0.0, P)
    assert o["r_td"] == -0.08 + P.v0 * P.T == st.r_tc       # r_td(0) = r_tc(0)
    assert o["dr_td"] == 0.0 and o["ddr_td"] == 0.0
    rng = np.random.default_rng(5)
    for k in range(1, 50):
        t = tm.sample_time(k, P)
        prev = st
        r_t, dr_t = rng.uniform(-0.1, 0.1), rng.uniform(0.001, 0.02)
        st, o = tm.step(st, (r_t, dr_t, eq3(40.0, dr_t)), t, P.T, P)
        # interval [kT, (k+1)T) runs from r_tc((k-1)T) to r_tc(kT)
        assert st.r_td_k == prev.r_tc
        assert abs(o["r_td"] - st.r_tc) <= rounding(o["dr_td"], t + P.T, st.r_tc)
        assert o["dr_td"] == pytest.approx((st.r_tc - prev.r_tc) / P.T, rel=1e-9)
        assert o["ddr_td"] == 0.0


@pytest.mark.parametrize("pe_amp", [0.0, 1e-4])
def test_r_td_continuous_across_samples(pe_amp):
    p = dataclasses.replace(P, pe_amp=pe_amp, pe_freq=3.0)
    rng = np.random.default_rng(1)
    n_sub = 4
    h = p.T / n_sub
    st = tm.init((0.0, 0.0, 0.0), p)
    slope_jumps = []
    for n in range(1, 400 * n_sub):
        t = n * h
        before = tm.outputs(st, t, p)                        # end of the previous step
        # a tool near r_td, random speeds and forces (both branches of eq. 4)
        inputs = (before["r_td"] + rng.uniform(-1e-4, 1e-4), rng.uniform(-0.02, 0.02),
                  rng.uniform(0, 2))
        st, _ = tm.step(st, inputs, t, h, p)
        after = tm.outputs(st, t, p)                         # after the sample (if any)
        bound = rounding(max(abs(before["dr_td"]), abs(after["dr_td"])), t, before["r_td"])
        assert abs(after["r_td"] - before["r_td"]) <= bound, n
        slope_jumps.append(abs(after["dr_td"] - before["dr_td"]))
    assert max(slope_jumps) > 1e-3                           # the slope does jump at samples
    assert st.k == 399


def test_pe_term_of_remark_1():
    p = dataclasses.replace(P, pe_amp=1e-4, pe_freq=2.0)
    st = tm.TrajectoryState(k=3, r_td_k=0.01, r_tc=0.01 + 0.005 * p.T)
    w = 2 * math.pi * 2.0
    for t in np.linspace(3 * p.T, 4 * p.T, 5):
        o = tm.outputs(st, t, p)
        base, slope = tm.hold(st, t, p)
        assert o["r_td"] == pytest.approx(base + 1e-4 * math.sin(w * t), abs=1e-16)
        assert o["dr_td"] == pytest.approx(0.005 + 1e-4 * w * math.cos(w * t), rel=1e-12)
        assert o["ddr_td"] == pytest.approx(-1e-4 * w * w * math.sin(w * t), rel=1e-12,
                                            abs=1e-18)


def test_pe_term_does_not_drag_the_trajectory():
    """The tool follows r_td' = r_td + PE at constant b1: r_td itself advances at the
    force-balancing feed, the excitation does not accumulate."""
    p = dataclasses.replace(P, pe_amp=1e-4, pe_freq=2.0)
    b1 = 40.0
    st = tm.init((0.0, 0.0, 0.0), p)
    o = tm.outputs(st, 0.0, p)
    v = (p.f_td - p.b3) / b1
    n = 3000
    for k in range(n):
        t = tm.sample_time(k, p)
        o = tm.outputs(st, t, p)
        st, _ = tm.step(st, (o["r_td"], o["dr_td"], eq3(b1, o["dr_td"])), t, p.T, p)
        if k == 1000:
            base_1000 = tm.hold(st, t, p)[0]
        if k > 10:
            assert tm.hold(st, t, p)[1] == pytest.approx(v, rel=1e-9), k
    base, slope = tm.hold(st, tm.sample_time(n - 1, p), p)
    assert base - base_1000 == pytest.approx(v * p.T * (n - 1 - 1000), rel=1e-9)


# ------------------------------------------------------------------ the sample grid

def test_sample_grid_exact_over_1e5_samples():
    n = 100_000
    st = tm.init((0.0, 0.0, 0.0), P)
    ks = np.empty(n, dtype=np.int64)
    ts = np.empty(n)
    for i in range(n):
        st, _ = tm.step(st, (0.0, 0.005, 0.3), i * P.T, P.T, P)   # takes sample i (0: init)
        ks[i], ts[i] = st.k, tm.sample_time(st.k, P)
    assert np.array_equal(ks, np.arange(n))
    assert np.array_equal(ts, np.arange(n) * P.T)           # bitwise
    acc = np.cumsum(np.full(n, P.T)) - P.T                  # accumulating would drift
    assert not np.array_equal(acc, np.arange(n) * P.T)


@pytest.mark.parametrize("n_sub", [2, 3, 7])
def test_substeps_take_every_sample_once_at_the_start_of_its_step(n_sub):
    h = P.T / n_sub
    n_samples = 3000
    st = tm.init((0.0, 0.0, 0.0), P)
    for n in range(n_samples * n_sub):
        t = n * h
        k_before = st.k
        st, _ = tm.step(st, (0.0, 0.005, 0.3), t, h, P)
        due = n % n_sub == 0 and n > 0
        assert st.k == k_before + (1 if due else 0), (n, t)
    assert st.k == n_samples - 1


def test_substeps_equal_full_steps_with_inputs_constant_over_a_period():
    rng = np.random.default_rng(3)
    inputs = [(rng.uniform(-.1, .1), rng.uniform(0, .02), rng.uniform(0, 1)) for _ in range(200)]
    a = b = tm.init((0.0, 0.0, 0.0), P)
    for k, u in enumerate(inputs):
        a, oa = tm.step(a, u, k * P.T, P.T, P)
        for j in range(5):
            b, ob = tm.step(b, u, k * P.T + j * (P.T / 5), P.T / 5, P)
        assert a == b
        assert abs(oa["r_td"] - ob["r_td"]) <= rounding(oa["dr_td"], (k + 1) * P.T, oa["r_td"])
        assert oa["dr_td"] == ob["dr_td"]


def test_first_step_without_init_takes_sample_zero():
    st = tm.initial_state(P)
    assert tm.outputs(st, 0.0, P)["r_td"] == P.r_t0
    st, _ = tm.step(st, (0.01, 0.0, 0.0), 0.0, P.T / 2, P)
    assert st.k == 0 and st.r_td_k == st.r_tc == 0.01 + P.v0 * P.T


def test_steps_that_cannot_be_taken_raise_a_step_error():
    st = tm.init((0.0, 0.0, 0.0), P)
    for t, h in ((0.0, -P.T / 2), (0.0, math.nan), (math.inf, P.T), (0.0, math.inf)):
        with pytest.raises(tm.StepError, match=r"communication step doStep\(.*cannot be taken"):
            tm.step(st, (0.0, 0.0, 0.0), t, h, P)
    with pytest.raises(tm.StepError, match="input dr_t = nan is not finite at t = 0.0 s"):
        tm.step(st, (0.0, math.nan, 0.0), 0.0, P.T, P)
    with pytest.raises(tm.StepError, match="input f_t = inf"):
        tm.init((0.0, 0.0, math.inf), P)


def test_the_first_sample_is_at_the_start_time_on_or_off_the_grid():
    for t0 in (10 * P.T, 0.4 * P.T, 1.2345):
        st = tm.init((0.0, 0.0, 0.0), P, t0=t0)
        assert st.k == 0
        st, _ = tm.step(st, (0.0, 0.0, 0.0), t0, P.T, P, t0)
        assert st.k == 0                              # sample 1 at t0 + T: the next step's
        st, _ = tm.step(st, (0.0, 0.0, 0.0), t0 + P.T, P.T, P, t0)
        assert st.k == 1


# ------------------------------------------------------------------ parameters

@pytest.mark.parametrize("change, name", [
    (dict(T=0.0), "T"), (dict(T=-1.0), "T"), (dict(v_e=0.0), "v_e"), (dict(v0=-0.01), "v0"),
    (dict(f_td=0.05), "f_td"), (dict(f_td=0.1), "f_td"), (dict(b3=-0.1), "b3"),
    (dict(pe_amp=-1e-4), "pe_amp"), (dict(pe_freq=-1.0), "pe_freq"),
    (dict(modify=2), "modify"), (dict(modify=0.5), "modify"), (dict(f_td=float("inf")), "f_td"),
])
def test_bad_parameters_raise_naming_the_parameter(change, name):
    with pytest.raises(ValueError, match=rf"\b{name}\b"):
        tm.init((0.0, 0.0, 0.0), dataclasses.replace(P, **change))


def test_every_parameter_is_documented_and_the_readme_table_is_current():
    from pathlib import Path
    for f in fields(TrajectoryParams):
        assert f.metadata["doc"] and f.metadata["unit"] and f.metadata["source"], f.name
    readme = (Path(tm.__file__).parent / "readme.md").read_text()
    assert table(TrajectoryParams) in readme
    for name, unit, doc in tm.OUTPUTS + tm.INPUTS:
        assert f"`{name}`" in readme, name
