"""The controller slave in-process: it computes the law once for a given state and inputs
(the torque is read, then doStep commits that state), and again when either changes."""
from __future__ import annotations

from fmus.controller import model as cm
from fmus.controller.slave import Controller


def _counting(monkeypatch, module, name):
    """Count the calls of ``module.name`` (the calls of the slave; the test calls the
    original, which the module's attribute no longer is)."""
    calls = []
    f = getattr(module, name)

    def counted(*args):
        calls.append(args)
        return f(*args)
    monkeypatch.setattr(module, name, counted)
    return calls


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
    calls = _counting(monkeypatch, cm, "step_flat")
    x0 = s.state
    s.evaluate()
    s.evaluate()                                  # same state and inputs: no new call
    assert len(calls) == 0
    assert tuple(s.yv) == step_flat(x0, list(s.uv), s.design)[1]
    s.uv[12] = 2.5                                # new lambda: computed anew
    s.evaluate()
    expected = step_flat(x0, list(s.uv), s.design)
    assert len(calls) == 1 and tuple(s.yv) == expected[1]
    assert s.do_step(0.0, s.params.T)             # commits the state of the torque read
    assert s.state == expected[0] and len(calls) == 1
    s.evaluate()                                  # new state: computed anew
    assert len(calls) == 2 and tuple(s.yv) == step_flat(s.state, list(s.uv), s.design)[1]
