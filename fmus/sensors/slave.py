"""Sensors FMU: strain gauges, joint encoders and force sensor between the cell and the
controller, sampled at T. A thin wrapper over :mod:`.model`.

Sampled-data semantics as the controller's (``fmus/controller/slave.py``,
``fmus/sampling.py``): sample k at t_k = t0 + kT, taken by the doStep whose communication
step contains t_k, with the inputs set for that step; its outputs are a direct function of
those inputs (feedthrough: read after setting the inputs at t_k they are sample k's, which
the controller takes at the same instant), held until the next sample."""
from __future__ import annotations

import math

from ..sampledslave import SampledSlave
from ..slavebase import alone
from ..startpose import INPUTS as _STARTS
from ..sampling import SAMPLE_TOL, StepError, sample_time, samples_in
from . import model


class Sensors(SampledSlave):
    """Measurement chain of the deburring cell: strain gauges to modal coordinates, joint encoders behind the gears, force sensor; sampled at T."""

    default_experiment = alone(model.SensorsParams().T)
    STATE_ATTRS = ("state_vec",) + SampledSlave.CLOCK_ATTRS

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_params(model.SensorsParams)
        for name, size, unit, doc in model.INPUTS:
            self.add_real(name, "input", unit, doc, size=size, discrete=True,
                          start=_STARTS["Sensors"][name])       # fmus/startpose.py
        for name, size, unit, doc in model.OUTPUTS:
            self.add_real(name, "output", unit, doc, size=size, discrete=True)
        assert len(self.yv) == sum(size or 1 for _, size, _, _ in model.OUTPUTS)
        # the stamp of the force signals (declared last, after the model's variables)
        self.add_real("t_s", "input", "s", "time of the tool state lambda_true, f_t_true "
                      "describe (the process's t_s; used with stamped = 1)", discrete=True,
                      start=_STARTS["Sensors"]["t_s"])
        self._i_ts = self.in_slice("t_s").start
        self.state = model.initial_state()
        self._start_clock(model.SensorsParams().T, model.INPUTS)

    # hidden state as plain lists for get/setFMUstate
    @property
    def state_vec(self):
        s = self.state
        return [s.k, list(s.q_f), list(s.dq_f), list(s.q_r), list(s.dq_r), list(s.force)]

    @state_vec.setter
    def state_vec(self, v):
        self.state = model.State(int(v[0]), *(tuple(map(float, x)) for x in v[1:]))
        self._last = None

    def configure(self):
        self.setup = model.setup(self.params)
        self.state = model.initial_state()
        self._reset_clock()

    def _sample(self):
        """``model.step_flat`` at the current state and inputs, computed once for each."""
        return self._memo(lambda: model.step_flat(self.setup, self.state,
                                                  self.uv[:self._i_ts]))

    def evaluate(self):
        if self._sample_due():
            self.yv[:] = self._sample()[1]

    def _check_stamp(self, t, h):
        """``stamped``: StepError if the first sample of the step [t, t + h) gets force
        signals older than its instant, as a Jacobi-type host passes them (readme, hosts)."""
        p = self.params
        if not (math.isfinite(t) and math.isfinite(h) and h >= 0.0):
            return              # no such step: check_step refuses it (an infinite h: no end)
        due = samples_in(self.k_next, t, h, p.T, self.t0)
        if not due:
            return
        t_k, t_s = sample_time(due.start, p.T, self.t0), self.uv[self._i_ts]
        if t_k - t_s > SAMPLE_TOL * p.T:
            raise StepError(
                f"the force signals of the sample at t = {t_k!r} s describe the tool at t_s = "
                f"{t_s!r} s, {t_k - t_s:.6g} s earlier: the host steps every FMU on the "
                "outputs of the previous exchange (a Jacobi-type host), so these measurements "
                "reach the controller one more exchange late, a delay the sensed cell's loop "
                "does not tolerate (it diverges); run this system in a Gauss-Seidel host (deburr "
                "simulate), or the standard DeburringSystem.ssp in this host "
                "(fmus/sensors/readme.md, hosts)")

    def step(self, t, h):
        if self.params.stamped:
            self._check_stamp(t, h)

        def take():
            self.state, self.yv[:] = self._sample()
        self._take_samples(t, h, take)
