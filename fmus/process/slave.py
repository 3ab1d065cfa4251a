"""Process FMU: workpiece edge, compliant tool-workpiece contact, burr and cutting force
(eq. 1-3, 8). A thin wrapper over :mod:`.model`. Direct feedthrough: the force on the
tool is a function of the tool's position and velocity at the same instant."""
from __future__ import annotations

import dataclasses

from ..slavebase import DeburrSlave, alone
from ..startpose import INPUTS as _STARTS
from . import model
from .params import ProcessParams


class Process(DeburrSlave):
    """Deburring process: edge in curved coordinates, compliant contact, burr-dependent cutting force (Lin & Fu eq. 1-3)."""

    default_experiment = alone()      # stepped as the paper scenario couples it
    FEEDTHROUGH = True
    STATE_ATTRS = ("state",)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_params(ProcessParams)
        self.add_string("burr_table", "CSV file of (r_t [m], burr height [m]) rows replacing "
                        "the burr sections (absolute, or relative to the host's working "
                        "folder); empty = use the sections")
        fields = {f.name: f for f in dataclasses.fields(ProcessParams)}
        for name in ("edge", "burr_profile"):
            self.add_string(name, fields[name].metadata["doc"])
        self._in = [n.split("[")[0] for n, _, _ in model.INPUTS]
        start = _STARTS["Process"]        # the cell's start pose (fmus/startpose.py)
        self.add_real("x_tip", "input", "m", "tool tip position in the world frame", size=2,
                      start=start["x_tip"])
        self.add_real("v_tip", "input", "m/s", "tool tip velocity in the world frame", size=2,
                      start=start["v_tip"])
        arrays = {"F_tip": (2, "force of the process on the tool, world frame (normal and "
                               "cutting parts)"),
                  "dF_dx": (4, "Jacobian dF_tip/dx_tip, row-major 2x2, world frame: the force's "
                               "change per tool displacement (for a plant's force_jacobian)"),
                  "dF_dv": (4, "Jacobian dF_tip/dv_tip, row-major 2x2, world frame: the force's "
                               "change per tool velocity (for a plant's force_jacobian)")}
        for name, unit, doc in model.OUTPUTS:
            base = name.split("[")[0]
            if base in arrays:
                if name.endswith("[1]"):
                    self.add_real(base, "output", unit, arrays[base][1], size=arrays[base][0])
                continue
            self.add_real(name, "output", unit, doc,
                          feedthrough=name not in [s for s, _, _ in model.STATES])
        # the time stamp of the tool state, passed through (declared last, after the
        # model's variables): the outputs' own time in any host's coupling order
        self.add_real("t_x", "input", "s", "time of the tool state x_tip, v_tip (the plant's "
                      "t_x)", discrete=True, start=start["t_x"])
        self.add_real("t_s", "output", "s", "time of the tool state every other output is "
                      "computed from: the input t_x (for a plant's force_jacobian and the "
                      "trajectory's stamped inputs)", discrete=True, feedthrough=True)
        # yv: the outputs of model.OUTPUTS in that order (F_tip[1], F_tip[2], ...), then t_s;
        # uv: the inputs of model.INPUTS, then t_x
        self._n_model = len(model.INPUTS)
        assert len(self.yv) == len(model.OUTPUT_NAMES) + 1 and len(self.uv) == self._n_model + 1
        self.state = [0.0]            # [removed_volume]
        self._sig_inputs = None       # the inputs of self._sig
        self._sig = None              # model.signals of those inputs

    def _signals(self):
        """``model.signals`` of the current inputs, computed once for each input values
        (the outputs are read after the inputs are set, then the step holds them)."""
        u = self.uv[:self._n_model]    # x_tip[1], x_tip[2], v_tip[1], v_tip[2] (model.INPUTS)
        if self._sig_inputs != u:
            self._sig = model.signals(self.setup, u)
            self._sig_inputs = u
        return self._sig

    def _inputs(self):
        return self.uv[:self._n_model]

    def configure(self):
        self.setup = model.setup(self.params)
        self._sig_inputs = None
        self.state = model.initial_state(self.setup).tolist()
        if not self._bad_input():     # (an input that is not finite: _refresh refuses it)
            self.evaluate()

    def evaluate(self):
        self.yv[:-1] = model.outputs_of(self.state, self._signals())
        self.yv[-1] = self.uv[-1]

    def step(self, t, h):
        v, self.yv[:-1] = model.step_of(self.state[0], self._signals(), h)
        self.yv[-1] = self.uv[-1]
        self.state = [v]
