"""docs/interfaces.md is what the built FMUs declare."""
from pathlib import Path

from orchestration.validate import docs

ROOT = Path(__file__).resolve().parents[2]


def test_interface_tables_are_current(dist):
    assert (ROOT / "docs" / "interfaces.md").read_text() == docs.render(dist)
