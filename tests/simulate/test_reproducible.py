"""What the README says a scenario run twice gives: the same CSVs and PNGs byte for byte,
the same JSON but for its wall times."""
from __future__ import annotations

import json
from pathlib import Path

from orchestration.cli.main import main
from orchestration.ssp.cell import PAPER_SCENARIO

README = Path(__file__).resolve().parents[2] / "README.md"
WALL_TIMES = ("wall_time_s", "real_time_factor", "stepping_wall_s", "pacing")


def test_the_readme_says_which_files_are_the_same():
    text = " ".join(README.read_text().split())
    assert ("Run twice, a scenario gives the same CSVs and PNGs byte for byte, the same JSON "
            "but for its wall times.") in text
    assert "gives the same bytes" not in text


def _without_wall_times(path: Path) -> dict:
    data = json.loads(path.read_text())
    for v in data["variants"].values():
        for k in WALL_TIMES:
            v.pop(k, None)
    return data


def test_a_scenario_run_twice(dist_system, tmp_path):
    for run in ("a", "b"):
        assert main(["simulate", str(PAPER_SCENARIO), "--dist", str(dist_system), "--out",
                     str(tmp_path / run), "--quiet", "--stop-time", "0.1"]) == 0
    a = sorted(f.name for f in (tmp_path / "a").iterdir())
    assert a == sorted(f.name for f in (tmp_path / "b").iterdir())
    same = [f for f in a if f.endswith((".csv", ".png"))]
    assert len(same) == 6        # the scenario's CSV, PNG and x-y PNG, two ablations' CSVs, their plot
    for f in same:
        assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes(), f
    json_a, json_b = (tmp_path / r / "paper_simulation.json" for r in "ab")
    assert _without_wall_times(json_a) == _without_wall_times(json_b)
    assert "wall_time_s" in json_a.read_text()
