"""A controller in C (pd_native/: the hooks of fmus/native/role.h, compiled here on the
product's FMI layer) swapped in with --use through a short paper scenario: it fits the
Controller role with no error, `fmpy validate` finds no problem, and it computes the
tutorial's law exactly as the Python FMU of docs/swap.md does (the same operations on the
same doubles: the two runs' CSVs are identical)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fmpy.util import read_csv
from fmpy.validation import validate_fmu

from orchestration.cli.main import main

from tests.swap.native_pd import build_pd_native
from tests.swap.test_tutorial import build_tutorial_controller

PAPER = Path(__file__).resolve().parents[2] / "scenarios" / "paper_simulation.toml"


def test_c_controller_swapped_in(dist_system, tmp_path, capsys):
    native = build_pd_native(tmp_path / "c")
    if native is None:
        pytest.skip("no C compiler")
    assert validate_fmu(str(native)) == []
    assert main(["check-interface", "--role", "Controller", str(native),
                 "--dist", str(dist_system)]) == 0
    assert "0 error(s), 1 warning(s)" in capsys.readouterr().out    # its diagnostics absent
    (tmp_path / "py").mkdir()
    python = build_tutorial_controller(tmp_path / "py")
    csv = {}
    for label, fmu in (("c", native), ("py", python)):
        assert main(["simulate", str(PAPER), "--use", f"Controller={fmu}", "--out",
                     str(tmp_path / label / "res"), "--dist", str(dist_system), "--quiet",
                     "--no-ablations", "--stop-time", "0.5"]) == 0
        csv[label] = (tmp_path / label / "res" /
                      f"paper_simulation+Controller={fmu.stem}.csv").read_bytes()
        err = capsys.readouterr().err
        assert err.count(f"Controller ({fmu.name}) has no parameter K_p, K_r, T,") == 1
        # the C FMU declares its units; the plain pythonfmu one connects unchecked
        assert ("declares no unit" in err) == (label == "py")
    assert csv["c"] == csv["py"]
    res = read_csv(str(tmp_path / "c" / "res" / f"paper_simulation+Controller={native.stem}.csv"))
    assert np.max(np.abs(res["Controller.tau[1]"])) > 0.1        # it does control the arm
    assert np.max(res["Process.lambda"]) > 1.0                    # pressing on the edge
