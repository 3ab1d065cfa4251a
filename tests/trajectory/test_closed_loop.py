"""Closed loop of the two pure models, in process: the trajectory model (eq. 4-5) commands
r_td, a scripted tool follows it on the edge at a constant chamfer depth, the process
model (eq. 2) gives f_t back. The feed must settle in every burr section to
(f_td - b3) / b1 of that section (within 2 %), and f_t to f_td."""
import numpy as np
import pytest

from fmus.process import edge, model as pm
from fmus.process.params import ProcessParams
from fmus.trajectory import model as tm
from fmus.trajectory.params import TrajectoryParams

DEPTH = 1e-4          # m: the chamfer depth the normal force control would hold (2 N)


#: the law past the burr: the cut ends far beyond it
ENDLESS = TrajectoryParams(r_t_end=1.0)


def run(edge_kind, n_sub, t_end=19.0, tp=None, commanded=None):
    mp = pm.setup(ProcessParams(edge_kind=edge_kind))
    tp = ENDLESS if tp is None else tp
    h = tp.T / n_sub

    def tool(r_td, dr_td):
        x = edge.point(mp.edge, DEPTH, r_td)
        v = np.linalg.solve(edge.jacobian(mp.edge, x), [0.0, dr_td])
        return [x[0], x[1], v[0], v[1]]

    ps = pm.initial_state()
    u = tool(tp.r_t0, 0.0)                                # at rest at the start
    po = pm.outputs(ps, u, mp)
    ts = tm.init((po["r_t"], po["dr_t"], po["f_t"]), tp)
    to = tm.outputs(ts, 0.0, tp)
    log = []
    for n in range(int(round(t_end / h))):
        t = n * h
        if n > 0:
            u = tool(to["r_td"], to["dr_td"])                 # the tool follows r_td
        po = pm.outputs(ps, u, mp)
        if n % n_sub == 0:                                    # the sample instants
            log.append((t, po["r_t"], po["dr_t"], po["f_t"], po["b1"], po["in_contact"]))
            if commanded is not None:
                commanded.append(to["v_c"])                   # eq. 4's feed, last sample
        ts, to = tm.step(ts, (po["r_t"], po["dr_t"], po["f_t"]), t, h, tp)
        ps, _ = pm.step(ps, u, t, h, mp)
    return mp, tp, np.array(log), ps, (ts, to)


@pytest.mark.parametrize("edge_kind", [0, 1], ids=["straight", "arc"])
@pytest.mark.parametrize("n_sub", [1, 3])
def test_feed_settles_in_every_burr_section(edge_kind, n_sub):
    mp, tp, log, _, _ = run(edge_kind, n_sub)
    t, r_t, dr_t, f_t, b1, contact = log.T
    assert contact.all()
    sections = pm.feed_rates(mp, tp.f_td)
    assert len(sections) == 4
    for a, b, b1_s, feed in sections:
        inside = np.flatnonzero((r_t >= max(a, tp.r_t0)) & (r_t < b))
        assert len(inside) > 100, (a, b)
        settled = inside[3:]          # 3 samples to settle after entering the section
        assert np.all(b1[settled] == pytest.approx(b1_s))
        np.testing.assert_allclose(dr_t[settled], feed, rtol=0.02)
        np.testing.assert_allclose(f_t[settled], tp.f_td, rtol=0.02)
        # the ideal loop (f_t is eq. 3 exactly, the tool on r_td) is exact one sample
        # after entering a section (3 samples at the start-up from rest)
        first = 3 if a < tp.r_t0 else 1
        np.testing.assert_allclose(dr_t[inside[first:]], feed, rtol=1e-9)
        np.testing.assert_allclose(f_t[inside[first:]], tp.f_td, rtol=1e-9)
    # past the burr (b1 = 0): f_t = b3, the default feed v0 of eq. 4
    after = np.flatnonzero(r_t >= sections[-1][1])
    assert len(after) > 10
    np.testing.assert_allclose(dr_t[after[3:]], tp.v0, rtol=0.02)
    # the tool went through the whole path: -0.08 .. 0.1 m in about 17.6 s
    t_sections = sum((min(b, 1) - max(a, tp.r_t0)) / feed for a, b, _, feed in sections)
    assert t_sections == pytest.approx(0.04 / 0.02 + 0.04 / 0.01 + 0.03 / 0.005 + 0.07 / 0.0125)
    t_end_of_burr = t[after[0]]
    assert t_end_of_burr == pytest.approx(t_sections, abs=0.05)


def test_constant_feed_ablation_lets_the_force_follow_the_burr():
    """modify = 0 (constant feed v0): f_t = b1 v0 + b3 changes from section to section."""
    tp = TrajectoryParams(modify=0, v0=0.01)
    mp, tp, log, _, _ = run(0, 1, t_end=16.0, tp=tp)
    t, r_t, dr_t, f_t, b1, contact = log.T
    np.testing.assert_allclose(dr_t[3:], 0.01, rtol=1e-6)
    for a, b, b1_s, _ in pm.feed_rates(mp, tp.f_td):
        inside = np.flatnonzero((r_t >= max(a, tp.r_t0)) & (r_t < b))[3:]
        np.testing.assert_allclose(f_t[inside], b1_s * 0.01 + mp.p.b3, rtol=1e-6)


def test_removed_volume_of_the_closed_loop():
    """The tool moves once over the burr at constant depth: the removed volume is the
    integral of (A_c + A_b) along the path, whatever the feed (eq. 1)."""
    n_sub = 3
    mp, tp, log, ps, (ts, to) = run(0, n_sub)
    h = tp.T / n_sub
    r_start = tp.r_t0 + tp.v0 * tp.T          # r_td(0) = r_tc(0); flat over [0, T]
    r_end = to["r_td"]                          # where the tool is at t_end
    w = mp.p.burr_thickness
    A_c = 0.5 * DEPTH ** 2
    burr = w * (0.04 * 0.5e-3 + 0.04 * 1e-3 + 0.03 * 2e-3 + 0.07 * 0.8e-3)
    V = A_c * (r_end - r_start) + burr
    # held-input integration (inputs at the start of each step): crossing a section
    # boundary misattributes at most one step of travel, |jump of A_b| * feed * h
    jumps = [(0.5e-3, 0.02), (1e-3, 0.01), (1.2e-3, 0.005), (0.8e-3, 0.0125)]
    bound = w * h * sum(dh * v for dh, v in jumps)
    assert abs(ps[0] - V) <= bound
    assert bound < 1e-3 * V


@pytest.mark.parametrize("edge_kind", [0, 1], ids=["straight", "arc"])
def test_the_tool_comes_to_rest_at_the_end_of_the_cut_and_holds(edge_kind):
    """r_t_end = 0.1 m (the end of the burr): the tool following r_td slows by a_stop T a
    period at most (from 12.5 mm/s: over 0.25 s), then closes in on r_t_end with the time
    constant tau_stop, never past it, and rests there."""
    tp = TrajectoryParams()
    v_c = []
    mp, tp, log, _, (ts, to) = run(edge_kind, 1, t_end=21.0, tp=tp, commanded=v_c)
    t, r_t, dr_t, f_t, b1, contact = log.T
    v_c = np.array(v_c)
    assert tp.r_t_end == 0.1 and r_t.max() <= tp.r_t_end
    assert np.all(np.diff(r_t) >= 0.0)
    # the last 10 mm: the last section's feed, then the stop: the commanded feed falls by
    # a_stop T a period at most (to T / tau_stop), for about 12.5 mm/s / a_stop
    last = np.flatnonzero(r_t >= tp.r_t_end - 0.01)
    decel = -np.diff(v_c[last])
    assert decel.max() <= tp.a_stop * tp.T * (1 + tp.T / tp.tau_stop)
    braking = last[1:][decel > 0.5 * tp.a_stop * tp.T]
    assert 0.0125 / tp.a_stop - 0.01 < t[braking[-1]] - t[braking[0]] < 0.0125 / tp.a_stop
    # then like d / tau_stop: well within a_stop tau_stop^2 / 2 = 0.25 mm of the end the
    # distance left falls by about 1 - T / tau_stop a period
    d = tp.r_t_end - r_t
    d = d[(d < 1e-6) & (d > 1e-12)]
    assert len(d) > 200
    np.testing.assert_allclose(d[1:] / d[:-1], 1 - tp.T / tp.tau_stop, rtol=1e-3)
    assert tp.r_t_end - r_t[-1] < 1e-12 and dr_t[-1] < 1e-10
    assert ts.stopping == 1
