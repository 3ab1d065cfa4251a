"""A real LocalCluster of two worker processes (one thread each) for the study tests, and a
base scenario: the paper's, with its figures taken from t = 0.1 s so that short runs have
them."""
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


@pytest.fixture
def base(tmp_path) -> Path:
    text = (ROOT / "scenarios" / "paper_simulation.toml").read_text()
    text = text.replace("t_from = 2.0", "t_from = 0.1").replace(
        "skip_after_change = 0.5", "skip_after_change = 0.05")
    assert "t_from = 0.1" in text
    p = tmp_path / "base.toml"
    p.write_text(text)
    return p


def write_study(folder: Path, body: str, name: str = "study.toml") -> Path:
    p = folder / name
    p.write_text('scenario = "base.toml"\n' + body)
    return p
