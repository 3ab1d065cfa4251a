"""The slave base (fmus/slavebase.py) without a host: the flat input and output lists in
declaration order, batched get/set by value reference, and a restored state of another
interface refused before anything of it is restored (fmus/fmi2states.py's Refused: under
pythonfmu, fmi2Fatal)."""
from __future__ import annotations

import math

import pytest

from fmus.fmi2states import Refused
from fmus.trajectory.slave import Trajectory
from fmus.controller.slave import Controller


def _vr(slave, name):
    return next(v.value_reference for v in slave.vars.values() if v.name == name)


def test_inputs_and_outputs_are_flat_lists_in_declaration_order():
    s = Controller(instance_name="c")
    names = [v.name for v in s.vars.values() if v.causality.name == "input"]
    assert names[:4] == ["q_r[1]", "q_r[2]", "dq_r[1]", "dq_r[2]"] and len(s.uv) == len(names)
    vrs = [_vr(s, n) for n in names]
    s.set_real(vrs, [float(i) for i in range(len(vrs))])
    assert s.uv == [float(i) for i in range(len(vrs))]
    assert list(s.u["q_f"]) == [4.0, 5.0, 6.0, 7.0] and s.u["lambda"] == 12.0
    assert s.get_real(vrs[::-1]) == s.uv[::-1]          # any order, any subset
    with pytest.raises(Refused, match="3 values for 2 value references"):
        s.set_real(vrs[:2], [1.0, 2.0, 3.0])
    outs = [v.name for v in s.vars.values() if v.causality.name == "output"]
    assert outs[:2] == ["tau[1]", "tau[2]"] and len(s.yv) == len(outs)


def test_a_state_of_another_interface_is_refused():
    s = Trajectory(instance_name="t")
    s.enter_initialization_mode()
    s.exit_initialization_mode()
    before = s._get_fmu_state()
    state = s._get_fmu_state()
    state["u"] = state["u"][:-1]
    state["p"] = dict(state["p"], T=2 * state["p"]["T"])
    with pytest.raises(Refused, match="other inputs or outputs"):
        s._set_fmu_state(state)
    assert s._get_fmu_state() == before     # nothing of it restored
    assert s.do_step(0.0, s.params.T)       # the instance steps on
