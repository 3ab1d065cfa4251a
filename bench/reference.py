"""A reference solution of the deburring cell at tight tolerance.

The continuous part, the arm (eq. 6-7) with the process's contact and cutting force
(eq. 1-3, 8) as a function of the arm's state (no hold between communication points), is
integrated with scipy's ``solve_ivp`` (DOP853, rtol 1e-10) from one controller sample to
the next. The sampled parts run exactly as in the co-simulation: at t_k = t0 + k T the
trajectory's hold value at t_k and the process's outputs at the exact state go into the
controller, whose torque is held over [t_k, t_k + T); then the trajectory takes sample k.

What the co-simulation adds is the coupling error (the force held over each plant <->
process communication step) and the plant's fixed-step RK4: the deviation from this
solution, as the communication step shrinks, is the co-simulation's error
(``bench/run.py``, accuracy).
"""
from __future__ import annotations

import math

import numpy as np


def simulate(cell, stop_time: float, rtol: float = 1e-10, atol: float = 1e-12,
             method: str = "DOP853"):
    """Reference run of ``cell`` (``bench.inprocess.Cell``) to ``stop_time``; returns the
    same dict of arrays at the controller instants as ``bench.inprocess.simulate`` (and
    ``n_rhs``, the number of right-hand-side evaluations)."""
    from scipy.integrate import solve_ivp
    from fmus.plant import model as pm
    from fmus.process import model as prm
    from fmus.trajectory import model as tm
    from fmus.controller import model as cm

    arm, proc, tp, d = cell.arm, cell.process, cell.trajectory, cell.design
    T, t0 = cell.T, cell.t0
    n_T = round((stop_time - t0) / T)
    if not math.isclose(t0 + n_T * T, stop_time, rel_tol=1e-12, abs_tol=1e-12):
        raise ValueError(f"stop time {stop_time!r} s is not a multiple of T = {T!r} s")
    nq, NR = arm.nq, arm.N
    pstate = prm.initial_state(proc)
    count = [0]

    def force(x):
        q, dq = x[:nq], x[nq:]
        xt = pm.tip_position(arm, q)
        vt = pm.tip_velocity(arm, q, dq)
        out = prm.outputs(pstate, (xt[0], xt[1], vt[0], vt[1]), proc)
        return out, xt

    def rhs(t, x, tau):
        count[0] += 1
        out, _ = force(x)
        F = (out["F_tip[1]"], out["F_tip[2]"])
        return np.concatenate([x[nq:], pm.forward_dynamics(arm, x[:nq], x[nq:], tau, F)])

    x = pm.initial_state(arm)
    out, xt = force(x)
    # the process's outputs at the exact state of their instant: stamped with it (age 0)
    tstate = tm.init((out["r_t"], out["dr_t"], out["f_t"], t0), tp, t0)
    tout = tm.outputs(tstate, t0, tp)
    cstate = cm.initial_state(d)
    rec = {k: [] for k in ("time", "lambda", "r_t", "f_t", "tau1", "tau2", "x_tip1",
                           "x_tip2")}
    for k in range(n_T + 1):
        t = t0 + k * T
        out, xt = force(x)
        u = {"q_r": x[:NR], "dq_r": x[nq:nq + NR], "q_f": x[NR:nq], "dq_f": x[nq + NR:],
             "lambda": out["lambda"], "f_t": out["f_t"], "r_td": tout["r_td"],
             "dr_td": tout["dr_td"], "ddr_td": tout["ddr_td"]}
        cstate_next, cout = cm.step(cstate, u, d)
        tau = np.array(cout["tau"], float)
        for key, v in (("time", t), ("lambda", out["lambda"]), ("r_t", out["r_t"]),
                       ("f_t", out["f_t"]), ("tau1", tau[0]), ("tau2", tau[1]),
                       ("x_tip1", xt[0]), ("x_tip2", xt[1])):
            rec[key].append(v)
        if k == n_T:
            break
        tstate, tout = tm.step(tstate, (out["r_t"], out["dr_t"], out["f_t"], t), t, T, tp)
        cstate = cstate_next
        sol = solve_ivp(rhs, (t, t0 + (k + 1) * T), x, method=method, rtol=rtol, atol=atol,
                        args=(tau,))
        if not sol.success:
            raise RuntimeError(f"reference integration failed at t = {t!r} s: {sol.message}")
        x = sol.y[:, -1]
    res = {key: np.asarray(v, float) for key, v in rec.items()}
    res["n_rhs"] = count[0]
    return res
