"""Which outputs the master records: every Real output, but the plant's strain gauges only
where a connection reads them and the torque its drives apply only with the drives' limits
switched on, so that a cell without them records the columns it always had."""
from __future__ import annotations

import tempfile
from pathlib import Path

import pytest

from orchestration.ssp.ssd import read_ssp
from orchestration.ssp.wiring import load_models, recorded_columns


@pytest.fixture(scope="module")
def cell(dist_system):
    with tempfile.TemporaryDirectory() as tmp:
        spec = read_ssp(dist_system / "DeburringSystem.ssp", Path(tmp))
        yield spec, load_models(spec)


def _names(spec, models, overrides=None):
    return [f"{c}.{n}" for c, n, _ in recorded_columns(spec, models, overrides)]


def test_the_cell_records_neither_gauges_nor_applied_torques(cell):
    names = _names(*cell)
    assert not [n for n in names if ".eps[" in n or ".tau_applied[" in n]
    assert "Plant.energy" in names and "Controller.tau[1]" in names


@pytest.mark.parametrize("switch", ["saturation", "friction"])
def test_a_drives_limit_switched_on_records_the_applied_torques(cell, switch):
    spec, models = cell
    names = _names(spec, models, {"Plant": {switch: 1}})
    assert [n for n in names if "tau_applied" in n] == ["Plant.tau_applied[1]",
                                                        "Plant.tau_applied[2]"]
    assert set(names) - set(_names(spec, models)) == {"Plant.tau_applied[1]",
                                                      "Plant.tau_applied[2]"}
    assert _names(spec, models, {"Plant": {switch: 0}}) == _names(spec, models)
