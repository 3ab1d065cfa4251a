"""The trajectory's bounds (readme: bounds): the hold's feed at most v_max, the anchor of eq. 4
at most e_max from the reference, and the warning of a run that reached them.

What must hold: within the bounds the law is eq. 4-5 as published, bit for bit; a tool that
leads its reference by a steady offset e feeds at v + e / T (the bias the bounds exist for)
until the anchor's bound caps it at v + e_max / T, and the feed's bound at v_max; the
summary counts the samples at a bound and says why in words."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import fmus.trajectory.model as tm
from fmus.trajectory.params import TrajectoryParams
from orchestration.analysis.figures import tracking, tracking_warning

#: the law away from the end of the cut, out of reach (r_t_end: test_closed_loop.py)
P = TrajectoryParams(r_t_end=1e9)
T = P.T
OFF = dataclasses.replace(P, v_max=1e9, e_max=1e9)     # the bounds out of reach


def _lead_loop(e: float, p: TrajectoryParams, n: int = 60, b1: float = 20.0) -> float:
    """A tool that runs ``e`` ahead of its reference at the reference's feed (and the cutting
    force of eq. 3): the feed the hold settles at."""
    st = tm.init((0.0, 0.0, p.b3, 0.0), p)
    y = tm.outputs_flat(st, 0.0, p)
    for j in range(n):
        r_td, dr_td = y[0], y[1]
        st, y = tm.step_flat(st, (r_td + e, dr_td, b1 * abs(dr_td) + p.b3, 0.0), j * T, T, p)
    return y[1]


def test_within_the_bounds_the_law_is_eq4_as_published():
    rng = np.random.default_rng(7)
    for _ in range(200):
        st = tm.init((0.0, 0.01, 0.3, 0.0), P)
        k = 1
        for _ in range(5):
            r = st.r_tc + rng.uniform(-0.9, 0.9) * P.e_max
            u = (r, rng.uniform(0.0, 0.02), rng.uniform(0.0, 0.6), 0.0)
            a, b = tm.sample(st, u, k, P), tm.sample(st, u, k, OFF)
            if abs(b.r_tc - b.r_td_k) <= 0.99 * P.v_max * T:
                assert a == b
            st, k = b, k + 1


def test_a_steady_lead_is_a_feed_bias_which_the_bounds_cap():
    v = (P.f_td - P.b3) / 20.0
    e = 0.3e-3
    # eq. 4 as published: the lead is a bias e / T (90 mm/s at 300 Hz)
    assert _lead_loop(e, OFF) == pytest.approx(v + e / T, rel=1e-6)
    # the anchor's bound caps it at e_max / T
    p = dataclasses.replace(P, v_max=1e9, e_max=0.1e-3)
    assert _lead_loop(e, p) == pytest.approx(v + p.e_max / T, rel=1e-6)
    # and the feed's bound at v_max, the hold's slope exactly that
    p = dataclasses.replace(P, v_max=0.05)
    assert _lead_loop(e, p) == pytest.approx(p.v_max, rel=1e-12)
    assert _lead_loop(-e, p) == pytest.approx(v - e / T if v - e / T > -p.v_max else -p.v_max,
                                              rel=1e-6)


def _res(r_t, r_td, dr_td):
    n = len(r_t)
    out = np.zeros(n, dtype=[("Process.r_t", float), ("Trajectory.r_td", float),
                             ("Trajectory.dr_td", float)])
    out["Process.r_t"], out["Trajectory.r_td"], out["Trajectory.dr_td"] = r_t, r_td, dr_td
    return out


def test_a_run_at_the_bounds_is_counted_and_warned_in_words():
    t = np.arange(301) * T
    r_td = 0.01 * t
    quiet = tracking(_res(r_td + 1e-6, r_td, np.full(301, 0.01)))
    assert quiet["feed_bound_samples"] == quiet["offset_bound_samples"] == 0
    assert quiet["max_tool_lead"] == pytest.approx(1e-6) and tracking_warning(quiet) is None
    lead = np.where(t > 0.5, 0.8e-3, 1e-6)
    feed = np.where(t > 0.5, P.v_max, 0.01)
    tr = tracking(_res(r_td + lead, r_td, feed))
    n = int(np.count_nonzero(t[1:] > 0.5))
    assert tr["feed_bound_samples"] == tr["offset_bound_samples"] == n
    said = tracking_warning(tr)
    assert said.startswith("the tool leads its reference by up to 0.8 mm: the controller does "
                           "not track it")
    assert f"held its feed at 100 mm/s in {n} samples" in said
    lag = tracking(_res(r_td - lead, r_td, feed))
    assert tracking_warning(lag).startswith("the tool lags its reference by up to 0.8 mm")
