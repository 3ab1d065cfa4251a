"""Process FMU: workpiece edge, compliant tool-workpiece contact, burr and cutting force
(eq. 1-3, 8). A thin wrapper over :mod:`.model`. Direct feedthrough: the force on the
tool is a function of the tool's position and velocity at the same instant."""
from __future__ import annotations

from pythonfmu import Fmi2Causality, Fmi2Variability, String

from ..slavebase import DeburrSlave, alone
from ..startpose import INPUTS as _STARTS
from . import model


class Process(DeburrSlave):
    """Deburring process: edge in curved coordinates, compliant contact, burr-dependent cutting force (Lin & Fu eq. 1-3)."""

    default_experiment = alone()      # stepped as the paper scenario couples it
    FEEDTHROUGH = True
    STATE_ATTRS = ("state",)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_params(model.ProcessParams)
        self.p["burr_table"] = ""
        self.register_variable(String(
            "burr_table", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
            description="CSV file of (r_t [m], burr height [m]) rows replacing the burr "
                        "sections (absolute, or relative to the host's working folder); "
                        "empty = use the sections",
            getter=lambda: self.p["burr_table"],
            setter=lambda v: self._set_param("burr_table", v)))
        self.fmi_units["burr_table"] = ""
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
        # the outputs in yv are those of model.OUTPUTS, in that order (F_tip[1], F_tip[2], ...)
        assert len(self.yv) == len(model.OUTPUT_NAMES) and len(self.uv) == len(model.INPUTS)
        self.state = [0.0]            # [removed_volume]
        self._sig_inputs = None       # the inputs of self._sig
        self._sig = None              # model.signals of those inputs

    def _signals(self):
        """``model.signals`` of the current inputs, computed once for each input values
        (the outputs are read after the inputs are set, then the step holds them)."""
        if self._sig_inputs != self.uv:
            self._sig = model.signals(self.setup, self.uv)
            self._sig_inputs = list(self.uv)
        return self._sig

    def _inputs(self):
        return self.uv              # x_tip[1], x_tip[2], v_tip[1], v_tip[2] (model.INPUTS)

    def configure(self):
        self.setup = model.setup(self.params)
        self._sig_inputs = None
        self.state = model.initial_state(self.setup).tolist()
        if not self._bad_input():     # (an input that is not finite: _refresh refuses it)
            self.evaluate()

    def evaluate(self):
        self.yv[:] = model.outputs_of(self.state, self._signals())

    def step(self, t, h):
        v, self.yv[:] = model.step_of(self.state[0], self._signals(), h)
        self.state = [v]
