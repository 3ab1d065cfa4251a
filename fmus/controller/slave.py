"""Controller FMU: the composite adaptive hybrid force/position controller (eq. 25-42),
sampled at T. A thin wrapper over :mod:`.model`.

Sample k at t0 + kT (``fmus/sampling.py``), taken by the doStep whose step contains it,
with the inputs set for that step; the torque is a direct function of those inputs.
Sampled-data semantics in full: readme, "Module notes".
"""
from __future__ import annotations

from ..params import plain_list
from ..sampledslave import SampledSlave
from ..slavebase import ModelError, alone
from ..startpose import INPUTS as _STARTS
from . import model

#: the plant reports modal coordinates without a unit (m.kg^1/2); keep the interface equal
_UNIT = {"q_f": "1", "dq_f": "1", "theta_hat1": "1", "theta_hat2": "1"}


class Controller(SampledSlave):
    """Composite adaptive hybrid force/position controller of the flexible arm, slow + fast subsystem (Lin & Fu eq. 25-42)."""

    default_experiment = alone(model.ControllerParams().T)
    STATE_ATTRS = ("state",) + SampledSlave.CLOCK_ATTRS   # tau_k is held over the period

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_params(model.ControllerParams)
        for name, doc in (("lyapunov_margin", "Theorem 3.3: lambda_min(Q) / (2 ||P||) of the "
                                              "nominal fast design (eq. 41)"),
                          ("model_variation", "Theorem 3.3: largest ||script B|| (variation of "
                                              "eq. 38's matrices) over the design workspace"),
                          ("margin_ratio", "lyapunov_margin / model_variation (> 1: the "
                                           "condition of Theorem 3.3 holds)"),
                          ("max_real_eig", "largest real part of the eigenvalues of eq. 40 "
                                           "over the workspace (< 0: Hurwitz)"),
                          ("max_spectral_radius", "largest spectral radius of the sampled fast "
                                                  "loop over the workspace (< 1: stable)")):
            self.add_real(name, "calculatedParameter", "1", doc)
        for name, size, unit, doc in model.INPUTS:
            self.add_real(name, "input", _UNIT.get(name, unit), doc, size=size, discrete=True,
                          start=_STARTS["Controller"][name])    # fmus/startpose.py
        for name, size, unit, doc in model.OUTPUTS:
            self.add_real(name, "output", _UNIT.get(name, unit or "1"), doc, size=size,
                          discrete=True)
        # the measured tool tip, which the law does not use: after every other variable
        for name, size, unit, doc in model.TIP_INPUTS:
            self.add_real(name, "input", unit, doc, size=size, discrete=True,
                          start=_STARTS["Controller"][name])
        # the contour of edge_kind = 2: declared last, after every other variable
        self.add_string("edge", model.ControllerParams.__dataclass_fields__["edge"]
                        .metadata["doc"])
        # the outputs in yv are model.step_flat's, in that order (model.OUTPUTS); the law's
        # inputs are the first N_INPUTS of uv (model.INPUTS)
        assert len(self.yv) == sum(size or 1 for _, size, _, _ in model.OUTPUTS)
        assert len(self.uv) == model.N_INPUTS + sum(s for _, s, _, _ in model.TIP_INPUTS)
        self.state = None
        self._start_clock(model.ControllerParams().T, model.INPUTS + model.TIP_INPUTS)

    def configure(self):
        self.design = model.design(self.params)
        f = self.design.figures
        self.c.update(lyapunov_margin=f["margin"], model_variation=f["alpha"],
                      margin_ratio=f["ratio"], max_real_eig=f["max_real_workspace"],
                      max_spectral_radius=f["max_spectral_radius"])
        self.state = model.initial_state(self.design)
        self._reset_clock()

    def _law(self):
        """``model.step_flat`` at the current state and inputs (``self.uv``, in the order of
        model.INPUTS element by element), computed once for each state and input values:
        the torque read evaluates it, doStep commits the state it computed."""
        return self._memo(lambda: model.step_flat(self.state, self.uv[:model.N_INPUTS],
                                                  self.design))

    def _singular(self) -> ModelError:
        return ModelError(f"the arm is at a singular configuration (q_r = "
                          f"{plain_list(self.u['q_r'])} rad): J_rq_r is not invertible")

    def evaluate(self):
        if not self._sample_due():
            return            # no sample in the coming step: tau of the last one is held
        res = self._law()
        if res is not None:
            self.yv[:] = res[1]
            return
        if not self._in_init:
            raise self._singular()
        # initialization before the inputs are connected (some masters read the outputs
        # first): hold zero torque until the inputs are consistent
        self.log("Controller: inputs at initialization give a singular arm configuration; "
                 "torque held at 0 until they are set")
        self.yv[:] = [0.0] * len(self.yv)

    def step(self, t, h):
        def take():
            res = self._law()
            if res is None:
                raise self._singular()
            self.state, self.yv[:] = res
        self._take_samples(t, h, take)
