"""A scenario's [edge] and [reach] (orchestration/scenario/scenario.py): what the edge sets
in the components, and the checks before the first step: the reach of the cut against the
arm's closed-form workspace, the material side against the start, the start against the end.
Loading only: nothing runs."""
from __future__ import annotations

import math
from pathlib import Path

import pytest

from fmus.process import contour as C
from orchestration.scenario.scenario import ScenarioError, load

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "scenarios" / "paper_simulation.toml"
PART = ROOT / "scenarios" / "part_contour.toml"


def scenario(tmp_path, text: str, name="s.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_the_part_contour_sets_the_same_curve_in_the_process_and_the_controller():
    sc = load(PART)
    proc, ctl, traj = (sc.parameters[c] for c in ("Process", "Controller", "Trajectory"))
    assert proc["edge_kind"] == ctl["edge_kind"] == 2
    assert proc["edge"] == ctl["edge"] == sc.edge.table
    assert traj["r_t_end"] == ctl["ws_r_t_hi"] == 0.238 and ctl["ws_r_t_lo"] == 0.01
    assert proc["burr_profile"].startswith("0.0 0.0005; 0.04 0.0005; 0.040001 0.001")
    # the drawing's 15 mm fillets, its 40 mm arc; metres in the arm's frame
    c = sc.edge.contour
    assert [round(1 / abs(s[3]), 9) for s in c.segs if s[0] == C.ARC] == \
        [round(1 / 0.015, 9)] * 2 + [round(1 / 0.04, 9)]
    assert C.at(c, 0.0)[:2] == pytest.approx((0.82, -0.12), abs=1e-15)
    # the start pose: the plant's angles put the rigid tip on the edge at r_t = 0.01 m
    q1, q2 = sc.parameters["Plant"]["q_r0_1"], sc.parameters["Plant"]["q_r0_2"]
    tip = (0.6 * math.cos(q1) + 0.6 * math.cos(q1 + q2), 0.6 * math.sin(q1) + 0.6 * math.sin(q1 + q2))
    assert tip == pytest.approx(C.at(c, 0.01)[:2], abs=1e-12)


def test_the_edge_and_a_component_table_setting_it_are_refused(tmp_path):
    text = PART.read_text().replace("[Controller]\n", "[Controller]\nedge_kind = 0\n", 1)
    with pytest.raises(ScenarioError, match=r"\[Controller\] edge_kind: the \[edge\] table "
                                            r"sets it"):
        load(_beside(tmp_path, text))


def _beside(tmp_path, text):
    """The part scenario's text, in a file beside its data (scenarios/parts/ relative)."""
    (tmp_path / "parts").mkdir(exist_ok=True)
    for f in (ROOT / "scenarios" / "parts").iterdir():
        (tmp_path / "parts" / f.name).write_bytes(f.read_bytes())
    return scenario(tmp_path, text)


def test_the_first_point_out_of_reach_is_named_before_anything_runs():
    """The paper's edge x1 = 0.85 m cut to r_t = 0.9 m: the elbow comes within 20 deg of
    the stretched pose where |x| = 2 l cos(10 deg) (l1 = l2 = 0.6 m), at r_t =
    sqrt((1.2 cos 10 deg)^2 - 0.85^2) = 0.8210 m: the first point of the 1 mm grid past it."""
    with pytest.raises(ScenarioError) as err:
        load(PAPER, ["Trajectory.r_t_end=0.9"])
    msg = str(err.value)
    r = math.sqrt((1.2 * math.cos(math.radians(10))) ** 2 - 0.85 ** 2)
    first = float(msg.split("first point out of reach is r_t = ")[1].split(" m")[0])
    assert r < first <= r + 1e-3
    assert "within 20 deg of the stretched pose" in msg and "[reach] margin" in msg
    # a smaller margin lets it through to the next limit, the reach itself
    with pytest.raises(ScenarioError, match="beyond the arm's reach"):
        load(PAPER, ["Trajectory.r_t_end=0.9", "reach.margin=0.0"])
    assert load(PAPER, ["Trajectory.r_t_end=0.8"]).parameters["Trajectory"]["r_t_end"] == 0.8


def test_the_material_side_is_checked_against_the_start(tmp_path):
    text = PART.read_text().replace('material = "right"', 'material = "left"')
    with pytest.raises(ScenarioError, match=r"the material lies between the edge and the "
                                            r"arm's base.*is \[edge\] material right"):
        load(_beside(tmp_path, text))


def test_a_start_at_or_beyond_the_end_is_refused(tmp_path):
    text = PART.read_text().replace("r_t = 0.01 ", "r_t = 0.238 ")
    with pytest.raises(ScenarioError, match=r"lies at or beyond the end of the cut"):
        load(_beside(tmp_path, text))


def test_a_cut_on_a_closed_contour_keeps_away_from_where_it_closes(tmp_path):
    # a square plate of 60 mm with 10 mm fillets, counter-clockwise, material inside: left
    text = """
[edge]
polyline = [[800, -30], [860, -30], [860, 30], [800, 30], [800, -30]]
fillets = 10
units = "mm"
material = "left"
[start]
r_t = 0.0
"""
    with pytest.raises(ScenarioError, match="at least 1 mm after the point where it closes"):
        load(scenario(tmp_path, text))
    length = 4 * 0.04 + 2 * math.pi * 0.01
    # on the left side, the one facing the arm's base: the chain starts after the fillet at
    # the first vertex, which closes it (a quarter circle of 10 mm), the left side before it
    sc = load(scenario(tmp_path, text.replace("r_t = 0.0", f"r_t = {length - 0.03!r}")))
    assert sc.edge.contour.closed
    assert sc.edge.end == pytest.approx(length - 1e-3)
    assert C.at(sc.edge.contour, length - 0.03)[:2] == \
        pytest.approx((0.8, -0.02 + 0.03 - 0.005 * math.pi), abs=1e-12)


def test_the_reach_margin_must_be_an_angle_below_90_deg(tmp_path):
    with pytest.raises(ScenarioError, match=r"\[reach\] margin = 95.0 deg"):
        load(PAPER, ["reach.margin=95.0"])
