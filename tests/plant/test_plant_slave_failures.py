"""The plant slave says what happened physically when a step fails: the integration
diverging (an arithmetic error inside, a state that is not finite, a link deflection
longer than the link), with the arithmetic's own words on a log line of their own."""
from __future__ import annotations

import pytest

from fmus.plant import model
from fmus.plant.slave import Plant


def _plant():
    s = Plant(instance_name="p")
    s.enter_initialization_mode()
    s.exit_initialization_mode()
    s.log_queue.clear()
    return s


def _messages(s):
    return [m.msg for m in s.log_queue]


@pytest.mark.parametrize("exc", [ZeroDivisionError("float division by zero"),
                                 OverflowError("math range error")])
def test_an_arithmetic_error_in_the_step_is_said_in_physical_words(monkeypatch, exc):
    s = _plant()
    x0 = list(s.x)

    def fail(*a, **k):
        raise exc
    monkeypatch.setattr(model, "step_list", fail)
    assert not s.do_step(0.1, 1 / 300)                  # fmi2Discard, no exception
    msgs = _messages(s)
    assert any(f"raised {type(exc).__name__}: {exc}" in m for m in msgs), msgs
    failure = msgs[-1]
    assert "failed at t = 0.1 s: ModelError: the integration diverged in the step from " \
           "t = 0.1 s (the mass matrix became singular at a stage of the step" in failure
    assert "the closed loop is unstable" in failure and type(exc).__name__ not in failure
    assert s.x == x0                                    # the state before the step is kept


def test_a_deflection_beyond_the_link_is_said(monkeypatch):
    s = _plant()
    x = list(s.x)
    x[2] = 1.0e3                                        # link 1's first modal coordinate
    monkeypatch.setattr(model, "step_list", lambda *a, **k: x)
    assert not s.do_step(0.0, 1 / 300)
    assert "the deflection of link 1 (" in _messages(s)[-1]
    assert "m) exceeds its length (0.6 m)" in _messages(s)[-1]
    assert s.x != x                                     # the state before the step is kept


def test_a_state_that_is_not_finite_is_said(monkeypatch):
    s = _plant()
    x = list(s.x)
    x[7] = float("nan")
    monkeypatch.setattr(model, "step_list", lambda *a, **k: x)
    assert not s.do_step(0.0, 1 / 300)
    assert "the integration diverged in the step from t = 0.0 s (the state is not finite at " \
           "t = 0.0033333333333333335 s" in _messages(s)[-1]


def test_a_healthy_step_passes_the_range_check():
    s = _plant()
    assert s.do_step(0.0, 1 / 300) and s._beyond_reach(s.x) == ""
