"""The controller's parameter record (fmus/controller/params.py): a plain dataclass that
loads without numpy or scipy, whose nominal arm ``nom_*`` is the plant record field by
field (names, order, types, defaults, units, ranges)."""
from __future__ import annotations

import dataclasses
import subprocess
import sys

from fmus.controller.params import NOMINAL_SKIP, SWITCHES, ControllerParams
from fmus.params import fields
from fmus.plant import model as arm_model

_RANGE = ("unit", "lo", "lo_open", "hi", "hi_open")


def test_the_record_loads_without_numpy_or_scipy():
    code = ("import sys, fmus.controller.params; "
            "print('numpy' in sys.modules, 'scipy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["False", "False"]


def test_the_nominal_arm_is_the_plant_record_field_by_field():
    plant = [f for f in fields(arm_model.PlantParams) if f.name not in NOMINAL_SKIP]
    nominal = [f for f in fields(ControllerParams) if f.name.startswith("nom_")]
    assert [f.name for f in nominal] == ["nom_" + f.name for f in plant]
    for fp, fc in zip(plant, nominal):
        default = getattr(arm_model.LAB_ARM, fp.name)
        assert fc.default == default and type(fc.default) is type(default), fc.name
        assert fc.type == fp.type, fc.name
        assert {k: fc.metadata[k] for k in _RANGE} == {k: fp.metadata[k] for k in _RANGE}, \
            fc.name
        assert fc.metadata["doc"].startswith("nominal model: "), fc.name
        assert fc.metadata["source"], fc.name


def test_every_field_is_typed_documented_and_sourced():
    # every field but the String edge (the contour's table, a text without a unit)
    assert [f.name for f in dataclasses.fields(ControllerParams)
            if f not in fields(ControllerParams)] == ["edge"]
    assert isinstance(ControllerParams().edge, str)
    for f in fields(ControllerParams):
        assert f.type in ("float", "int"), f.name
        assert type(f.default).__name__ == f.type, f.name
        assert f.metadata["doc"] and f.metadata["unit"] and f.metadata["source"], f.name
    for name in SWITCHES:
        assert getattr(ControllerParams(), name) in (0, 1), name
