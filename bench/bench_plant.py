"""Micro-benchmark of the plant's physics (fmus/plant/model.py): microseconds per call.

    python bench/bench_plant.py [--reps 7] [--number 2000] [--json FILE]

LAB_ARM (two links, two modes) at a generic state (deflected, moving, with a tip force).
Each function is timed on the closed-form scalar path (``arm``) and on the generic N-link
path (``dataclasses.replace(arm, scalar=None)``), side by side in the same run; the table
gives the median over ``reps`` repetitions of ``number`` calls (steps: number / 10), and
the speed-up. ``step rk4`` is the Plant FMU's default: one RK4 substep over the
communication step 1/3000 s (T/10 of the paper's 3.33 ms sample period).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import sys
import timeit
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from fmus.plant import model  # noqa: E402


def _time(fn, number: int, reps: int) -> float:
    fn()
    return statistics.median(t / number * 1e6
                             for t in timeit.repeat(fn, number=number, repeat=reps))


def cases(arm):
    rng = np.random.default_rng(0)
    q = np.concatenate([arm.q0[:arm.N] + 0.1 * rng.normal(size=arm.N),
                        1e-3 * rng.normal(size=arm.nq - arm.N)])
    dq = np.concatenate([rng.normal(size=arm.N), 0.05 * rng.normal(size=arm.nq - arm.N)])
    x = np.concatenate([q, dq])
    tau = np.array([0.7, -0.3])
    F = np.array([-2.0, 1.0])
    h = 1.0 / 3000.0
    return [
        ("forward_dynamics", lambda: model.forward_dynamics(arm, q, dq, tau, F)),
        ("forward_dynamics F_tip=0", lambda: model.forward_dynamics(arm, q, dq, tau)),
        ("step rk4 h=1/3000", lambda: model.step(arm, x, tau, F, h, 1, method="rk4")),
        ("step dop853 h=1ms", lambda: model.step(arm, x, tau, F, 1e-3, 1)),
        ("outputs", lambda: model.outputs(arm, x)),
        ("tip_position", lambda: model.tip_position(arm, q)),
        ("tip_velocity", lambda: model.tip_velocity(arm, q, dq)),
        ("tip_jacobian", lambda: model.tip_jacobian(arm, q)),
        ("tip_jacobian_dot", lambda: model.tip_jacobian_dot(arm, q, dq)),
        ("root_strain", lambda: model.root_strain(arm, q)),
        ("total_energy", lambda: model.total_energy(arm, x)),
        ("mass_matrix", lambda: model.mass_matrix(arm, q)),
        ("bias", lambda: model.bias(arm, q, dq)),
    ]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--number", type=int, default=2000)
    ap.add_argument("--json", type=Path, help="also write the table as JSON")
    a = ap.parse_args(argv)

    arm = model.build()
    gen = dataclasses.replace(arm, scalar=None)
    print(f"plant micro-benchmark, LAB_ARM (N = {arm.N}, n_e = {arm.n_e}): us per call, "
          f"median of {a.reps} x {a.number} calls")
    print(f"{'function':26s} {'scalar':>9s} {'generic':>9s} {'speed-up':>9s}")
    rows = {}
    for (name, fn), (_, fg) in zip(cases(arm), cases(gen)):
        n = max(1, a.number // 10) if name.startswith("step") else a.number
        tf, tg = _time(fn, n, a.reps), _time(fg, n, a.reps)
        rows[name] = {"scalar_us": tf, "generic_us": tg}
        print(f"{name:26s} {tf:9.2f} {tg:9.2f} {tg / tf:8.1f}x")
    if a.json:
        a.json.write_text(json.dumps(rows, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
