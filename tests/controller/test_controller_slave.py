"""The controller slave in-process: it computes the law once for a given state and inputs
(the torque is read, then doStep commits that state), and again when either changes."""
from __future__ import annotations

from unittest import mock

from fmus.controller import model as cm
from fmus.controller.slave import Controller


def _controller_inputs(d):
    q_r = cm.workspace_configurations(d.p, n=3)[1]
    return [*q_r, 0.1, -0.1, 1e-4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.5, 0.0,
            0.01, 0.0]


def test_the_controller_computes_the_law_once_per_state_and_inputs(monkeypatch):
    s = Controller(instance_name="c")
    s.enter_initialization_mode()
    s.uv[:] = _controller_inputs(cm.design())
    s._stale = True
    s.exit_initialization_mode()
    step_flat = cm.step_flat
    calls = mock.Mock(wraps=step_flat)          # counts the slave's calls
    monkeypatch.setattr(cm, "step_flat", calls)
    x0 = s.state
    s.evaluate()
    s.evaluate()                                  # same state and inputs: no new call
    assert calls.call_count == 0
    assert tuple(s.yv) == step_flat(x0, list(s.uv), s.design)[1]
    s.uv[12] = 2.5                                # new lambda: computed anew
    s.evaluate()
    expected = step_flat(x0, list(s.uv), s.design)
    assert calls.call_count == 1 and tuple(s.yv) == expected[1]
    assert s.do_step(0.0, s.params.T)             # commits the state of the torque read
    assert s.state == expected[0] and calls.call_count == 1
    s.evaluate()                                  # new state: computed anew
    assert calls.call_count == 2 and tuple(s.yv) == step_flat(s.state, list(s.uv), s.design)[1]
