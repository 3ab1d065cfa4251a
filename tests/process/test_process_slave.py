"""The process slave in-process: it computes the signals once for given inputs (the outputs
are read, then the step holds the same inputs), and again when they change."""
from __future__ import annotations

from unittest import mock

from fmus.process import model as pm
from fmus.process.slave import Process


def test_the_process_computes_its_signals_once_per_inputs(monkeypatch):
    s = Process(instance_name="p")
    s.enter_initialization_mode()
    s.exit_initialization_mode()
    signals = pm.signals
    calls = mock.Mock(wraps=signals)          # counts the slave's calls
    monkeypatch.setattr(pm, "signals", calls)
    s.uv[:] = [0.8501, 0.01, 0.0, 0.01]
    s.evaluate()
    assert s.do_step(0.0, 1e-3)                 # the signals of the outputs read
    assert calls.call_count == 1
    assert tuple(s.yv) == pm.step_of(0.0, signals(s.setup, s.uv), 1e-3)[1]
    s.uv[3] = 0.02
    s.evaluate()
    assert calls.call_count == 2                # new inputs: computed anew
