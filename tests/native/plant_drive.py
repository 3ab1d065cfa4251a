"""Drive a plant FMU (Python or native) with fmpy through an input table on any list of
communication points, and the random input tables of the agreement tests."""
from __future__ import annotations

import numpy as np

import native_drive

INPUTS = ("tau[1]", "tau[2]", "F_tip[1]", "F_tip[2]")
OUTPUTS = ("q_r[1]", "q_r[2]", "dq_r[1]", "dq_r[2]", "q_f[1]", "q_f[2]", "q_f[3]", "q_f[4]",
           "dq_f[1]", "dq_f[2]", "dq_f[3]", "dq_f[4]", "x_tip[1]", "x_tip[2]", "v_tip[1]",
           "v_tip[2]", "strain[1]", "strain[2]", "tip_deflection[1]", "tip_deflection[2]",
           "energy")
MODE_FREQ = tuple(f"mode_freq[{i}]" for i in range(1, 5))
T = 1.0 / 300.0


def drive(fmu, u: np.ndarray, times, params: dict | None = None,
          h: float | None = None, outputs=OUTPUTS, inputs=INPUTS) -> tuple[np.ndarray, np.ndarray]:
    """Start at ``times[0]``, then step from ``times[k]`` to ``times[k + 1]`` (step size
    ``times[k + 1] - times[k]``, or ``h`` if given) with the inputs ``u[k]`` (columns:
    INPUTS) set before the step. Returns mode_freq and the outputs (columns: ``outputs``)
    after initialization and after each step: len(times) rows."""
    return native_drive.drive(fmu, u, times, inputs, outputs, params=params, h=h,
                              extra=MODE_FREQ)


def random_table(rng: np.random.Generator, n: int, tau=(3.0, 1.5), F=1.0) -> np.ndarray:
    """Joint torques (N m) and tip forces (N), normal with the given spreads, held for a
    random number of rows (1 to 10) each, as a sampled controller holds them."""
    rows, k = [], 0
    while k < n:
        m = int(rng.integers(1, 11))
        rows += [np.r_[rng.normal(0.0, tau), rng.normal(0.0, F, 2)]] * m
        k += m
    return np.array(rows[:n])


def column_rel_diff(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Per column: max |a - b| over max |a| (0 where a column is 0 throughout)."""
    scale = np.max(np.abs(a), axis=0)
    d = np.max(np.abs(a - b), axis=0)
    return np.where(scale == 0, d, d / np.where(scale == 0, 1.0, scale))
