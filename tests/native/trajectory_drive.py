"""Drive a trajectory FMU (Python or native) with fmpy through an input table on any list of
communication points, and the input tables of the agreement tests: the inputs the
trajectory FMU sees in the paper scenario (recorded from a run), and random ones."""
from __future__ import annotations

import numpy as np

import native_drive

INPUTS = ("r_t", "dr_t", "f_t")
#: with the stamp of the tool state they describe (stamped = 1)
STAMPED = INPUTS + ("t_s",)
OUTPUTS = ("r_td", "dr_td", "ddr_td", "r_tc", "v_c", "adapting")
T = 1.0 / 300.0


def drive(fmu, u: np.ndarray, times, params: dict | None = None,
          h: float | None = None, inputs=INPUTS) -> np.ndarray:
    """Start at ``times[0]`` with the inputs ``u[0]``, then step from ``times[k]`` to
    ``times[k + 1]`` (step size ``times[k + 1] - times[k]``, or ``h`` if given, as a master
    stepping by a fixed h passes it) with the inputs ``u[k]`` (columns: ``inputs``) set
    before the step. Returns the outputs (columns: OUTPUTS) after initialization and after
    each step: len(times) rows."""
    return native_drive.drive(fmu, u, times, inputs, OUTPUTS, params=params, h=h)[1]


def random_table(rng: np.random.Generator, n: int) -> np.ndarray:
    """Inputs r_t, dr_t, f_t: positions about the edge, feeds of either sign, and forces on
    both sides of the thresholds b3 and b3 + v_e (both branches of eq. 4)."""
    r_t = rng.uniform(-0.1, 0.1, n)
    dr_t = rng.normal(0.0, 0.02, n)
    low = rng.random(n) < 0.5
    f_t = np.where(low, rng.uniform(0.0, 0.15, n), rng.uniform(0.1, 2.0, n))
    return np.c_[r_t, dr_t, f_t]


def random_times(rng: np.random.Generator, t0: float, n: int, h_max: float) -> np.ndarray:
    """n + 1 communication points from t0: steps in (0, h_max], off the grid k T (some of
    them exactly h_max, some a millionth of it: a step of size 0 is refused, FMI 2.0)."""
    h = rng.uniform(0.0, h_max, n)
    h[rng.integers(0, n, max(1, n // 20))] = h_max
    h[rng.integers(0, n, max(1, n // 50))] = 1e-6 * h_max
    h[h <= 0.0] = h_max
    return t0 + np.r_[0.0, np.cumsum(h)]

