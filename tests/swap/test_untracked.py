"""A controller that does not track its reference: the tutorial's controller of docs/swap.md
with the rigid arm's tip in place of the measured one (the links' bending unseen). The
trajectory feeds on its lead until its bounds hold the feed (fmus/trajectory readme:
bounds), and the run says so in physical words instead of cutting at a runaway feed."""
from __future__ import annotations

import json
import subprocess

from orchestration.cli.main import main
from orchestration.errors import Exit

from tests.swap.test_tutorial import BIN, ROOT, write_files

RIGID_TIP = 'x2 = self.l1 * s1 + self.l2 * s12'


def test_a_controller_blind_to_the_bending_is_held_at_the_bounds_and_warned(dist_system,
                                                                          tmp_path, capsys):
    write_files(tmp_path)
    code = (tmp_path / "pd_controller.py").read_text()
    assert code.count('x2 = u["x_tip[2]"]') == 1
    # a module of its own name: the tutorial's pd_controller may be loaded in this process
    src = tmp_path / "pd_rigid_tip.py"
    src.write_text(code.replace('x2 = u["x_tip[2]"]', RIGID_TIP))
    subprocess.run([str(BIN / "pythonfmu"), "build", "-f", src.name, "-d", str(tmp_path)],
                   cwd=tmp_path, check=True, capture_output=True)
    fmu = tmp_path / "PDController.fmu"
    assert main(["simulate", str(ROOT / "scenarios" / "paper_simulation.toml"), "--use",
                 f"Controller={fmu}", "--dist", str(dist_system), "--out",
                 str(tmp_path / "res"), "--quiet", "--no-ablations"]) == Exit.EXPECT
    err = capsys.readouterr().err
    # the paper's acceptance criteria fail, as they must: the cut is not the paper's
    assert "full.max_feed_error_rel" in err
    warned = [line for line in err.splitlines() if "the controller does not track it" in line]
    assert len(warned) == 1, err
    assert warned[0].startswith("deburr: warning: paper_simulation+Controller=PDController: "
                                "the tool leads its reference by up to ")
    summary = json.loads((tmp_path / "res" / "paper_simulation+Controller=PDController.json")
                         .read_text())["variants"]["full"]
    tr = summary["tracking"]
    assert tr["feed_bound_samples"] > 0 and tr["max_tool_lead"] > tr["e_max"]
