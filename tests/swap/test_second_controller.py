"""A second controller, independent of the paper's and of the tutorial's
(tests/swap/joint_controller.py: joint-space impedance on the rigid arm's inverse
kinematics, an admittance loop normal to the edge, an integral shift along it), swapped into
the paper's scenario with `--use`: it completes the cut, and the scenario's acceptance
criteria hold for it as they do for the paper's controller."""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

from orchestration.cli.main import main

from tests.swap.test_tutorial import BIN, ROOT

SOURCE = Path(__file__).with_name("joint_controller.py")


def test_an_independent_controller_completes_the_paper_cut(dist_system, tmp_path, capsys):
    code = SOURCE.read_text()
    assert "deburr" not in code.replace("nothing of deburr's in it", "")
    assert "import orchestration" not in code and "from fmus" not in code
    (tmp_path / SOURCE.name).write_text(code)
    subprocess.run([str(BIN / "pythonfmu"), "build", "-f", SOURCE.name, "-d", str(tmp_path)],
                   cwd=tmp_path, check=True, capture_output=True)
    fmu = tmp_path / "JointController.fmu"
    rc = main(["simulate", str(ROOT / "scenarios" / "paper_simulation.toml"), "--use",
               f"Controller={fmu}", "--dist", str(dist_system), "--out", str(tmp_path / "res"),
               "--quiet", "--no-ablations"])
    err = capsys.readouterr().err
    assert rc == 0, err                              # the paper's acceptance criteria hold
    assert "does not track" not in err
    v = json.loads((tmp_path / "res" / "paper_simulation+Controller=JointController.json")
                   .read_text())["variants"]["full"]
    print("joint-space controller:", {k: v[k] for k in ("rms_lambda_error", "rms_f_t_error",
                                                        "max_feed_error_rel")})
    assert not v["tool_left_edge"]
    assert v["n_sections"] == 3
    # every burr section at the feed (f_td - b3) / b1 the burr asks for, within 10 %
    assert [round(s["expected_feed"], 6) for s in v["sections"]] == [0.02, 0.01, 0.005]
    assert max(abs(s["feed_error_rel"]) for s in v["sections"]) < 0.10
    assert v["tracking"]["feed_bound_samples"] == 0
