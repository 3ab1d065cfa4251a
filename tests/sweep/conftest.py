"""A real LocalCluster of two worker processes (one thread each) for the study tests, a base
scenario: the paper's on the cell of the fixture ``cell_system``, with its figures taken
from t = 0.1 s so that short runs have them, and the same scenario on that cell with a gate
(tests/gates.py), whose cases a test holds while it kills their process or interrupts the
study."""
from __future__ import annotations

import logging
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None,
                                  silence_logs=logging.CRITICAL) as c:
        yield c


def _paper(system: str) -> str:
    """The scenario's text, on ``system`` (the paper scenario's own when it is that)."""
    text = (ROOT / "scenarios" / "paper_simulation.toml").read_text()
    text = text.replace("t_from = 2.0", "t_from = 0.1").replace(
        "skip_after_change = 0.5", "skip_after_change = 0.05")
    assert "t_from = 0.1" in text and "\nsystem =" not in text
    return text if system == "DeburringSystem.ssp" else f'system = "{system}"\n' + text


@pytest.fixture
def base(tmp_path, cell_system) -> Path:
    p = tmp_path / "base.toml"
    p.write_text(_paper(cell_system))
    return p


@pytest.fixture
def gated(tmp_path, dist_system, cell_system, gate_fmu):
    """``gated(gate, at)``: a file ``gated_<channel>.toml``, the base scenario on its cell with
    the gate ``gate`` holding each case at its first step with t >= ``at``."""
    from gates import gated_system

    def make(gate, at: float) -> Path:
        ssp = gated_system(dist_system / cell_system,
                           tmp_path / f"gated_{gate.channel}.ssp", gate_fmu[0],
                           gate.params(at), tmp_path / f"ssp_{gate.channel}")
        p = tmp_path / f"gated_{gate.channel}.toml"
        p.write_text(_paper(str(ssp)))
        return p
    return make


def write_study(folder: Path, body: str, name: str = "study.toml",
                scenario: str = "base.toml") -> Path:
    p = folder / name
    p.write_text(f'scenario = "{scenario}"\n' + body)
    return p
