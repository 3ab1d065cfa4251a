"""The process slave in-process: it computes the signals once for given inputs (the outputs
are read, then the step holds the same inputs), and again when they change."""
from __future__ import annotations

from fmus.process import model as pm
from fmus.process.slave import Process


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


def test_the_process_computes_its_signals_once_per_inputs(monkeypatch):
    s = Process(instance_name="p")
    s.enter_initialization_mode()
    s.exit_initialization_mode()
    signals = pm.signals
    calls = _counting(monkeypatch, pm, "signals")
    s.uv[:] = [0.8501, 0.01, 0.0, 0.01]
    s.evaluate()
    assert s.do_step(0.0, 1e-3)                 # the signals of the outputs read
    assert len(calls) == 1
    assert tuple(s.yv) == pm.step_of(0.0, signals(s.setup, s.uv), 1e-3)[1]
    s.uv[3] = 0.02
    s.evaluate()
    assert len(calls) == 2                      # new inputs: computed anew
