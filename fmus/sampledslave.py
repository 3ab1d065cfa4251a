"""The FMI side of a slave sampled at its period ``params.T`` with direct feedthrough (the
controller, the sensors): the sample clock on the grid of :mod:`.sampling`, the doStep that
takes every sample of its communication step, and the one evaluation of the law per state
and input values that both the output read and the doStep use."""
from __future__ import annotations

from .sampling import check_step, samples_in
from .slavebase import DeburrSlave


class SampledSlave(DeburrSlave):
    """A :class:`DeburrSlave` sampled at ``params.T``: sample k at t0 + kT, taken by the
    doStep whose communication step contains it, with the inputs set for that step, its
    outputs held until the next sample. A subclass calls :meth:`_start_clock` in its
    ``__init__`` and :meth:`_reset_clock` in ``configure``, and lists :data:`CLOCK_ATTRS`
    in its ``STATE_ATTRS``."""

    FEEDTHROUGH = True
    REEVALUATE_AFTER_STEP = False   # the sample is held over the period
    STEP_CHECKS_INPUTS = True       # _take_samples: check_step
    #: the clock: the next sample to take (its instant t0 + k_next T), the communication
    #: point, and the size of the last communication step (T before the first)
    CLOCK_ATTRS = ("k_next", "t_now", "h_last")

    def _start_clock(self, T: float, inputs) -> None:
        """The clock before the experiment (``T``: the record's default period) and the
        inputs' names element by element (``inputs``: model.INPUTS), for the messages of a
        refused step."""
        self._last = None     # (state, inputs, the law's result at them): see _memo
        self.t0 = 0.0
        self.k_next = 0
        self.t_now = 0.0
        self.h_last = T
        self._input_names = [n if size is None else f"{n}[{i + 1}]"
                             for n, size, _, _ in inputs for i in range(size or 1)]

    def _reset_clock(self) -> None:
        self._last = None
        self.k_next = 0
        self.h_last = self.params.T

    def setup_experiment(self, start_time, stop_time, tolerance):
        self.t0 = self.t_now = float(start_time)

    def _memo(self, law):
        """``law()`` at the current state and inputs (``self.uv``), computed once for each
        state and input values: the output read evaluates it, doStep commits its state."""
        last = self._last
        if last is None or last[0] is not self.state or last[1] != self.uv:
            last = self._last = (self.state, list(self.uv), law())
        return last[2]

    def _sample_due(self) -> bool:
        """Whether the coming communication step (of the last step's size) takes a sample:
        the outputs read now are then that sample's, else the last sample's held."""
        return bool(samples_in(self.k_next, self.t_now, self.h_last, self.params.T, self.t0))

    def _take_samples(self, t: float, h: float, take) -> None:
        """doStep(t, h): ``take()`` for every sample in [t, t + h), with the inputs set at t;
        then the clock at t + h."""
        check_step(t, h, self.uv, self._input_names)
        due = samples_in(self.k_next, t, h, self.params.T, self.t0)
        for _ in due:
            take()
        self.k_next = due.stop
        self.t_now = t + h
        if h > 0.0:
            self.h_last = h
