"""Plant FMU: the two-link planar flexible manipulator (eq. 6-12), integrated inside the
FMU with RK4 on an exact substep grid. A thin wrapper over :mod:`.model`."""
from __future__ import annotations

import math

import numpy as np

from ..slavebase import DeburrSlave, ModelError, alone
from ..startpose import INPUTS as _STARTS
from . import model
from .params import PlantFmuParams


#: the most substeps one communication step may take: a longer step is refused (it would
#: run for minutes; a host asking for it has its step size wrong)
MAX_SUBSTEPS = 10000


class Plant(DeburrSlave):
    """Two-link planar flexible manipulator, assumed modes, Lagrangian closed form (Lin & Fu eq. 6-12; De Luca & Siciliano 1991)."""

    default_experiment = alone()      # stepped as the paper scenario couples it
    STATE_ATTRS = ("x", "tau_held", "t_x", "x_prev", "t_prev")
    #: the outputs are computed on read after a step (a step only advances x), in three
    #: groups: the tip signals, read at every coupling step; the joint and modal
    #: coordinates (copies of the state), read by the controller at its samples; and the
    #: strain, tip deflection and energy, which cost a mass matrix and are read only by a
    #: recorder or a host that asks for them
    LAZY_OUTPUTS = True
    LAZY_GROUPS = {"x_tip": "tip", "v_tip": "tip", "strain": "signals",
                   "tip_deflection": "signals", "energy": "signals", "tau_applied": "drives",
                   "eps": "gauges", "t_x": "time"}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_params(PlantFmuParams)
        self.add_real("mode_freq", "calculatedParameter", "Hz",
                      "clamped-mass mode frequencies: link 1 mode 1, link 1 mode 2, link 2 mode 1, "
                      "link 2 mode 2", size=4)
        start = _STARTS["Plant"]          # the cell's start pose (fmus/startpose.py)
        self.add_real("tau", "input", "N.m", "joint torques", size=2, start=start["tau"])
        self.add_real("F_tip", "input", "N", "force on the tool tip, world frame", size=2,
                      start=start["F_tip"])
        self.add_real("dF_dx", "input", "N/m", "Jacobian dF_tip/dx_tip, row-major 2x2, world "
                      "frame (used with force_jacobian = 1)", size=4, start=start["dF_dx"])
        self.add_real("dF_dv", "input", "N.s/m", "Jacobian dF_tip/dv_tip, row-major 2x2, world "
                      "frame (used with force_jacobian = 1)", size=4, start=start["dF_dv"])
        for name, size, unit, doc in model.OUTPUTS:
            self.add_real(name, "output", unit, doc, size=size)
        # the time stamps (declared last, after the model's variables): the time of the
        # state the outputs describe, and the time of the tool state the force was
        # computed from (readme, force Jacobian: any host's coupling order)
        self.add_real("t_x", "output", "s", "time of the state the outputs describe",
                      discrete=True)
        self.add_real("t_s", "input", "s", "time of the tool state F_tip, dF_dx, dF_dv were "
                      "computed from (the process's t_s; used with force_jacobian = 1)",
                      discrete=True, start=start["t_s"])
        # where the outputs live in yv (declaration order above)
        self._sl = {n: self.out_slice(n) for n in ("q_r", "dq_r", "q_f", "dq_f", "strain",
                                                   "tip_deflection", "energy")}
        self._sl_tau, self._sl_F = self.in_slice("tau"), self.in_slice("F_tip")
        self._sl_dx, self._sl_dv = self.in_slice("dF_dx"), self.in_slice("dF_dv")
        self._i_ts, self._j_tx = self.in_slice("t_s").start, self.out_slice("t_x").start
        self._j_tip = self.out_slice("x_tip").start
        assert self.out_slice("v_tip").start == self._j_tip + 2
        self._sl_applied = self.out_slice("tau_applied")
        self.x = None
        self.tau_held = [0.0, 0.0]      # the input torque held over the last step
        self.t_x = 0.0                  # the time of the state x
        self.x_prev = self.t_prev = None    # the state before the last step, and its time

    def configure(self):
        self.arm = model.build(self.params)
        self.x = model.initial_state(self.arm).tolist()     # [q; q'] as a list of floats
        self.drives = model.drives_of(self.params)           # None: ideal drives
        self.tau_held = [0.0, 0.0]
        self.x_prev = self.t_prev = None
        self.c["mode_freq"][:] = model.mode_frequencies(self.arm)
        model.validate_gauges(self.params)
        self._gauges = model.gauge_constants(self.arm, model.gauge_positions(self.params))
        self._sl_eps = self.out_slice("eps")
        # the model's range (_beyond_reach): phi_ij(l_i) per link, the link lengths
        self._range = ([[float(v) for v in row] for row in self.arm.phiL],
                       [float(v) for v in self.arm.l])

    def setup_experiment(self, start_time, stop_time, tolerance):
        self.t_x = float(start_time)

    def evaluate_lazy(self, group):
        if group == "time":
            self.yv[self._j_tx] = self.t_x
        elif group == "tip":
            self._publish_tip()
        elif group == "signals":
            self._publish_signals()
        elif group == "drives":
            self._publish_drives()
        elif group == "gauges":
            self.yv[self._sl_eps] = model.gauge_strain_floats(self._gauges, self.x)
        else:
            self._publish_state()

    def _publish_tip(self):
        """x_tip and v_tip alone (model.tip_state: the values model.outputs gives)."""
        (px, py), (vx, vy) = model.tip_state(self.arm, self.x)
        j = self._j_tip
        self.yv[j:j + 4] = px, py, vx, vy

    def _publish_state(self):
        """q_r, dq_r, q_f, dq_f: the state itself."""
        arm, x, yv, sl = self.arm, self.x, self.yv, self._sl
        N, nq = arm.N, arm.nq
        yv[sl["q_r"]] = x[:N]
        yv[sl["q_f"]] = x[N:nq]
        yv[sl["dq_r"]] = x[nq:nq + N]
        yv[sl["dq_f"]] = x[nq + N:]

    def _publish_drives(self):
        """tau_applied: the torque held over the last step (zero before the first),
        saturated, less the joint friction at the state's joint rates."""
        nq = self.arm.nq
        self.yv[self._sl_applied] = model.applied_torque(self.drives, self.tau_held,
                                                         self.x[nq:nq + 2])

    def _publish_signals(self):
        """strain, tip_deflection, energy (and the tip group first, which the deflection
        needs, unless read already since the step)."""
        arm, x, yv, sl = self.arm, self.x, self.yv, self._sl
        if "tip" in self._pending:
            self._publish_tip()
            self._pending.discard("tip")
        strain, tip_rigid, energy = model.state_signals(arm, x)
        yv[sl["strain"]] = strain
        j = self._j_tip
        yv[sl["tip_deflection"]] = yv[j] - tip_rigid[0], yv[j + 1] - tip_rigid[1]
        yv[sl["energy"]] = (energy,)

    def step(self, t, h):
        q = h / self.params.h_max - 1e-9          # ceil(q) substeps (q may overflow to inf)
        if q > MAX_SUBSTEPS:
            raise ValueError(f"communication step h = {h!r} s would take more than "
                             f"{MAX_SUBSTEPS} substeps of h_max = {self.params.h_max!r} s: take "
                             "shorter steps (or a larger h_max)")
        n_sub = max(1, math.ceil(q))
        uv = self.uv
        x0 = self.x
        try:
            # a diverging state overflows: said below in words, not as numpy's warnings
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                tau = uv[self._sl_tau]
                lin = model.linear_force_of(self.arm, self._state_at(uv[self._i_ts]),
                                            uv[self._sl_dx], uv[self._sl_dv]) \
                    if self.params.force_jacobian else None
                x = model.step_list(self.arm, x0, tau, uv[self._sl_F], h, n_sub,
                                    method="dop853" if self.params.integrator else "rk4",
                                    drives=self.drives, lin=lin)
        except (ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
            # the arithmetic's own words for the log (deburr --log-level info), the physics
            # for the user
            self.log(f"Plant '{self.instance_name}': the step from t = {t!r} s raised "
                     f"{type(exc).__name__}: {exc}")
            raise ModelError(self._diverged(t, h, x0, "the mass matrix became singular at a "
                                            "stage of the step")) from exc
        if not (math.isfinite(sum(x)) or all(map(math.isfinite, x))):
            raise ModelError(self._diverged(t, h, x0, f"the state is not finite at "
                                            f"t = {t + h!r} s"))
        beyond = self._beyond_reach(x)
        if beyond:
            raise ModelError(self._diverged(t, h, x0, f"{beyond} at t = {t + h!r} s"))
        self.x_prev, self.t_prev = x0, self.t_x
        self.x = x
        self.t_x = t + h
        self.tau_held = [float(tau[0]), float(tau[1])]

    def _state_at(self, t_s: float) -> list:
        """The state the force inputs were computed from, by their stamp ``t_s``: the
        current state (a host that passes the outputs of this communication point, e.g.
        Gauss-Seidel) or the one before the last step (a host that passes those of the
        previous point, Jacobi). ModelError if t_s is neither (the stamp unconnected, or
        older than one step)."""
        if t_s == self.t_x:
            return self.x
        if self.t_prev is not None and t_s == self.t_prev:
            return self.x_prev
        held = f"{self.t_x!r} s" + ("" if self.t_prev is None else f" and {self.t_prev!r} s")
        raise ModelError(f"with force_jacobian = 1 the force inputs must describe the tool state at the current or the previous "
                         f"communication point ({held}), but their stamp t_s is {t_s!r} s: "
                         "connect the process's t_s to the plant's t_s")

    def _beyond_reach(self, x) -> str:
        """What puts the state x out of the model's range, or "": a link deflection
        (phi_i(l_i) q_f,i, the tip of link i off its rigid line) longer than the link. (The
        tip's distance from the base may exceed l1 + l2 by the deflection's share: the
        assumed modes bend the link across its rigid line, not along it.)"""
        arm = self.arm
        N, n_e = arm.N, arm.n_e
        phiL, lengths = self._range
        for i in range(N):
            w = sum(phiL[i][j] * x[N + i * n_e + j] for j in range(n_e))
            if abs(w) > lengths[i]:
                return (f"the deflection of link {i + 1} ({w:.3g} m) exceeds its length "
                        f"({lengths[i]:.3g} m)")
        return ""

    def _diverged(self, t, h, x0, what: str) -> str:
        """The message of a step whose integration failed, by what happened physically:
        the mass matrix at the step's start not positive definite (the link deflections
        beyond the assumed-modes model's range), else the state growing without bound."""
        arm = self.arm
        q0 = np.asarray(x0[:arm.nq], float)
        lowest = float(np.linalg.eigvalsh(model.mass_matrix(arm, q0))[0])
        if not lowest > 0.0:
            return (f"the mass matrix is not positive definite at t = {t!r} s (its lowest "
                    f"eigenvalue {lowest:.3g}; link deflections q_f = "
                    f"{[round(v, 6) for v in x0[arm.N:arm.nq]]} beyond the model's range): {what}")
        rates = max(abs(v) for v in x0[arm.nq:])
        return (f"the integration diverged in the step from t = {t!r} s ({what}; the largest "
                f"joint or modal rate at its start {rates:.3g}): the closed loop is unstable "
                f"(e.g. the controller's gains) or Plant.h_max = {self.params.h_max:g} s is "
                "too long for the arm's fastest mode")
