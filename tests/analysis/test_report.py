"""The summary figures (orchestration/analysis/figures.py) on synthetic signals whose answers are known
in closed form: the RMS of a sinusoid over whole periods is A / sqrt(2), the mean of a ramp
over a window is its value at the window's mid-time, a centred moving average leaves a
straight line unchanged and removes a sinusoid with whole periods in the window."""
from __future__ import annotations

import math

import numpy as np
import pytest

from orchestration.analysis import figures as report

DT = 1.0 / 300.0                  # the paper scenario's sample period
N_ROWS = 1200                     # 4 s
LAMBDA_D, F_TD, B3 = 2.0, 0.5, 0.1
COLUMNS = ("Process.lambda", "Process.f_t", "Process.b1", "Process.r_t", "Process.dr_t",
           "Process.in_contact", "Trajectory.r_td", "Plant.tip_deflection[1]",
           "Plant.tip_deflection[2]", "Controller.tau[1]", "Controller.tau[2]")


def _result(**cols):
    """A result array of N_ROWS samples at t = k DT; unnamed columns are the figures'
    neutral values (on target, in contact, no deflection)."""
    t = np.arange(N_ROWS) / 300.0
    base = {"Process.lambda": LAMBDA_D, "Process.f_t": F_TD, "Process.b1": 20.0,
            "Process.in_contact": 1.0}
    res = np.zeros(N_ROWS, dtype=[("time", float)] + [(c, float) for c in COLUMNS])
    res["time"] = t
    for c in COLUMNS:
        v = cols.get(c, base.get(c, 0.0))
        res[c] = v(t) if callable(v) else v
    return res


def _sin(amplitude, freq, phase=0.0):
    return lambda t: amplitude * np.sin(2 * math.pi * freq * t + phase)


def test_rms_of_a_sinusoid_over_whole_periods():
    """lambda = lambda_d + A sin(2 pi 12 t): 24 whole periods in [2, 4) s, RMS = A / sqrt 2;
    what happens before t_from (a large offset) is left out."""
    A = 0.3
    res = _result(**{"Process.lambda": lambda t: LAMBDA_D + A * np.sin(2 * math.pi * 12 * t)
                     + np.where(t < 2.0, 5.0, 0.0),
                     "Process.r_t": _sin(1e-3, 12, 0.7)})
    s = report.summarize(res, LAMBDA_D, F_TD, B3, t_from=2.0)
    assert s["rms_lambda_error"] == pytest.approx(A / math.sqrt(2), rel=1e-12)
    assert s["rms_lambda_error_rel"] == pytest.approx(A / math.sqrt(2) / LAMBDA_D, rel=1e-12)
    assert s["rms_r_t_error"] == pytest.approx(1e-3 / math.sqrt(2), rel=1e-12)
    assert s["t_from"] == 2.0 and s["section_changes"] == []


def test_rms_of_a_constant_error_and_the_window_start():
    """A constant error c from t_from on is RMS c; moving t_from changes which samples count."""
    res = _result(**{"Process.lambda": lambda t: LAMBDA_D + np.where(t >= 1.0, 0.05, 1.0)})
    assert report.summarize(res, LAMBDA_D, F_TD, B3, t_from=1.0)["rms_lambda_error"] == \
        pytest.approx(0.05, rel=1e-12)
    # from 0.5 s: 150 samples of 1.0 and 900 of 0.05
    expected = math.sqrt((150 * 1.0 + 900 * 0.05 ** 2) / 1050)
    assert report.summarize(res, LAMBDA_D, F_TD, B3, t_from=0.5)["rms_lambda_error"] == \
        pytest.approx(expected, rel=1e-12)


def test_tip_deflection_on_a_circle_and_the_torque_peak():
    """A tip deflection of constant magnitude R (a circle) has RMS R; the torque's peak is
    the cosine's amplitude B (reached at t = 2 s exactly), a larger peak before t_from not."""
    R, B = 7e-4, 1.5
    res = _result(**{"Plant.tip_deflection[1]": lambda t: R * np.cos(2 * math.pi * 12 * t),
                     "Plant.tip_deflection[2]": lambda t: R * np.sin(2 * math.pi * 12 * t),
                     "Controller.tau[1]": lambda t: B * np.cos(2 * math.pi * 12 * t)
                     + np.where(t < 2.0, 9.0, 0.0),
                     "Controller.tau[2]": lambda t: -2 * B * np.cos(2 * math.pi * 6 * t)})
    s = report.summarize(res, LAMBDA_D, F_TD, B3, t_from=2.0)
    assert s["rms_tip_deflection"] == pytest.approx(R, rel=1e-12)
    assert s["max_abs_tau"] == [pytest.approx(B, rel=1e-12), pytest.approx(2 * B, rel=1e-12)]


def test_tool_left_edge():
    lost_early = _result(**{"Process.in_contact": lambda t: np.where(t < 1.9, 0.0, 1.0)})
    assert not report.summarize(lost_early, LAMBDA_D, F_TD, B3)["tool_left_edge"]
    lost_once = _result(**{"Process.in_contact": lambda t: np.where(np.isclose(t, 3.0), 0.0, 1.0)})
    assert report.summarize(lost_once, LAMBDA_D, F_TD, B3)["tool_left_edge"]


def test_vibration_is_the_sinusoid_above_the_moving_average():
    """Tip deflection = a static offset + a drift linear in t + a 12 Hz circle of radius A.
    The 0.25 s window holds 75 samples at 300 Hz, three whole periods of the circle: its
    moving average is the offset and the drift exactly, so the vibration is A; the first
    and last 37 samples (half a window) are NaN."""
    A, w = 2e-5, 2 * math.pi * 12
    res = _result(**{"Plant.tip_deflection[1]": lambda t: 7e-4 + 1e-4 * t + A * np.cos(w * t),
                     "Plant.tip_deflection[2]": lambda t: -3e-4 - 2e-4 * t + A * np.sin(w * t)})
    v = report.vibration(res, window=0.25)
    assert np.all(np.isnan(v[:37])) and np.all(np.isnan(v[-37:]))
    np.testing.assert_allclose(v[37:-37], A, rtol=1e-9)
    s = report.summarize(res, LAMBDA_D, F_TD, B3, t_from=2.0)
    assert s["rms_tip_vibration"] == pytest.approx(A, rel=1e-9)
    assert s["rms_tip_vibration_whole_run"] == pytest.approx(A, rel=1e-9)
    assert s["rms_tip_deflection"] > 10 * A


@pytest.mark.parametrize("window", [0.25, 0.24, 0.5])
def test_vibration_of_a_straight_line_is_zero(window):
    """A centred moving average of a straight line is the line, whatever the window's
    number of samples (0.24 s is 72 samples: an even count has no middle sample)."""
    res = _result(**{"Plant.tip_deflection[1]": lambda t: 1e-3 * t,
                     "Plant.tip_deflection[2]": lambda t: 5e-4 - 2e-3 * t})
    v = report.vibration(res, window=window)
    inner = v[np.isfinite(v)]
    assert inner.size >= N_ROWS - round(window / DT) - 1
    assert np.max(inner) < 1e-15


def test_vibration_of_a_run_shorter_than_the_window():
    res = _result()[:50]
    assert np.all(np.isnan(report.vibration(res, window=0.25)))


def _three_sections():
    """b1 = 20, 40, 80 N s/m changing at t = 1.5 s and 2.9 s (the first samples at or after
    those instants); in each section the feed is a ramp c_i + s_i t, with a transient of
    1 m/s inside the 0.5 s after each change, and f_t off by +-c (alternating) outside those
    windows and by 3 N inside them."""
    t = np.arange(N_ROWS) / 300.0
    c1, c2 = t[450], t[870]                          # 1.5 s and 2.9 s
    b1 = np.select([t < c1, t < c2], [20.0, 40.0], 80.0)
    ramp = np.select([t < c1, t < c2], [0.02 + 1e-3 * t, 0.01 - 2e-3 * t], 0.005 + 4e-4 * t)
    skipped = ((t >= c1) & (t < c1 + 0.5)) | ((t >= c2) & (t < c2 + 0.5))
    sign = np.where(np.arange(N_ROWS) % 2 == 0, 1.0, -1.0)
    return _result(**{"Process.b1": b1, "Process.dr_t": np.where(skipped, 1.0, ramp),
                      "Process.f_t": F_TD + np.where(skipped, 3.0, 0.02 * sign)})


def test_section_changes_are_the_first_samples_of_each_new_burr_size():
    res = _three_sections()
    assert report.section_changes(res) == [float(res["time"][450]), float(res["time"][870])]
    assert res["time"][449] < 1.5 <= res["time"][450] and res["time"][869] < 2.9 <= res["time"][870]


def test_cutting_force_error_leaves_out_the_window_after_each_change():
    """Outside the 0.5 s after each change f_t - f_td is +-0.02 N: RMS 0.02 N exactly."""
    s = report.summarize(_three_sections(), LAMBDA_D, F_TD, B3, t_from=1.0,
                         skip_after_change=0.5)
    assert s["rms_f_t_error"] == pytest.approx(0.02, rel=1e-12)
    assert s["rms_f_t_error_rel"] == pytest.approx(0.02 / F_TD, rel=1e-12)


def test_feed_per_section_is_the_ramps_mean_over_the_section_window():
    """Section i's window starts at max(its start + skip, t_from) (the first section at
    t_from) and ends before the next change; the mean of c_i + s_i t over samples k0..k1 is
    c_i + s_i (t_k0 + t_k1) / 2. The expected feed is (f_td - b3) / b1."""
    res = _three_sections()
    t = res["time"]
    s = report.summarize(res, LAMBDA_D, F_TD, B3, t_from=1.0, skip_after_change=0.5)
    first = lambda x: int(np.argmax(t >= x))        # noqa: E731
    windows = [(300, 449), (first(t[450] + 0.5), 869), (first(t[870] + 0.5), N_ROWS - 1)]
    ramps = [(0.02, 1e-3), (0.01, -2e-3), (0.005, 4e-4)]
    assert [x["b1"] for x in s["sections"]] == [20.0, 40.0, 80.0]
    for sec, (k0, k1), (c, slope), b1, a in zip(s["sections"], windows, ramps,
                                                (20.0, 40.0, 80.0), (0.0, t[450], t[870])):
        mean = c + slope * (t[k0] + t[k1]) / 2
        expected = (F_TD - B3) / b1
        assert sec["t_start"] == a
        assert sec["mean_feed"] == pytest.approx(mean, rel=1e-12, abs=1e-15)
        assert sec["expected_feed"] == pytest.approx(expected, rel=1e-15)
        assert sec["feed_error_rel"] == pytest.approx((mean - expected) / expected, rel=1e-9)
        assert sec["mean_f_t"] == pytest.approx(F_TD + 0.02 * ((k1 - k0 + 1) % 2)
                                                * (1 if k0 % 2 == 0 else -1) / (k1 - k0 + 1),
                                                rel=1e-12)
    assert s["sections"][-1]["t_end"] == t[-1]


def test_a_section_of_fewer_than_ten_samples_is_left_out():
    t = np.arange(N_ROWS) / 300.0
    b1 = np.where(t < 3.49, 20.0, 40.0)     # the last section: 3 samples after 3.49 + 0.5 s
    s = report.summarize(_result(**{"Process.b1": b1}), LAMBDA_D, F_TD, B3)
    assert [x["b1"] for x in s["sections"]] == [20.0]
