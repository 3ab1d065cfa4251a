"""Trajectory FMU: on-line cutting trajectory modification (eq. 4) and the modified
first-order hold (eq. 5). A thin wrapper over :mod:`.model`.

Any communication step: the samples at t0 + kT that fall in a step are taken with the
inputs set for that step, the hold is evaluated at the step's end (``fmus/sampling.py``)."""
from __future__ import annotations

from ..slavebase import DeburrSlave, alone
from ..startpose import INPUTS as _STARTS
from . import model
from .params import TrajectoryParams, validate


class Trajectory(DeburrSlave):
    """On-line cutting trajectory modification (Lin & Fu eq. 4-5, Remark 1), sampled at T."""

    default_experiment = alone(TrajectoryParams().T)
    STATE_ATTRS = ("state_vec",)
    STEP_CHECKS_INPUTS = True         # model.step: check_step

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_params(TrajectoryParams)
        for name, unit, doc in model.INPUTS:
            self.add_real(name, "input", unit, doc, discrete=True,
                          start=_STARTS["Trajectory"][name])    # fmus/startpose.py
        for name, unit, doc in model.OUTPUTS:
            # r_td, dr_td, ddr_td move between samples when stepped finer than T
            self.add_real(name, "output", unit, doc, discrete=name in ("r_tc", "v_c", "adapting"))
        # the outputs in yv are those of model.OUTPUTS, in that order
        assert len(self.yv) == len(model.OUTPUT_NAMES) and len(self.uv) == len(model.INPUTS)
        self.state = model.TrajectoryState()
        self.t0 = 0.0

    # hidden state as a plain list for get/setFMUstate
    @property
    def state_vec(self):
        return list(self.state)

    @state_vec.setter
    def state_vec(self, v):
        self.state = model.TrajectoryState(int(v[0]), *map(float, v[1:4]), int(v[4]), int(v[5]))

    def _inputs(self):
        return self.uv              # r_t, dr_t, f_t (model.INPUTS)

    def configure(self):
        validate(self.params)
        self.state = model.TrajectoryState()
        self.yv[:] = model.outputs_flat(self.state, self.t0, self.params, self.t0)

    def setup_experiment(self, start_time, stop_time, tolerance):
        self.t0 = float(start_time)

    def evaluate(self):
        # initialization: the first sample r_td(t0) = r_tc(t0) from the initial inputs
        self.state = model.init(self._inputs(), self.params, self.t0)
        self.yv[:] = model.outputs_flat(self.state, self.t0, self.params, self.t0)

    def step(self, t, h):
        self.state, self.yv[:] = model.step_flat(self.state, self._inputs(), t, h,
                                                 self.params, self.t0)
