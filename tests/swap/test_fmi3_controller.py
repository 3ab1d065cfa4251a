"""An FMI 3.0 controller (pythonfmu3, docs/swap.md's ``pd_controller3.py``) in the
Controller role beside our FMI 2.0 FMUs: the same law as the FMI 2.0 tutorial controller
gives its CSV bit for bit, under Gauss-Seidel and Jacobi, with ``tau`` (and ``q_r``,
``dq_r``) as scalars or as FMI 3.0 arrays of dimension 2; check-interface, fmu-metadata,
validate and system work on it, and the SSP that `deburr system` writes runs."""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.validation import validate_fmu

from orchestration.cli.main import main
from orchestration.master.master import Master
from orchestration.master.recorder import MemoryRecorder
from orchestration.ssp.ssd import read_ssp
from orchestration.ssp.wiring import check_system, read_model

from tests.swap.pd3 import build_pd3
from tests.swap.test_tutorial import build_tutorial_controller

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


@pytest.fixture(scope="module")
def controllers(tmp_path_factory):
    """FMI 2.0 (the tutorial's), FMI 3.0 with scalars, FMI 3.0 with arrays."""
    root = tmp_path_factory.mktemp("pd3")
    (root / "fmi2").mkdir()
    return {"fmi2": build_tutorial_controller(root / "fmi2"),
            "fmi3": build_pd3(root / "fmi3"),
            "arrays": build_pd3(root / "arrays", array=True)}


def test_the_wiring_reads_fmi3(controllers):
    info = read_model(controllers["arrays"])
    assert info.fmi_version == "3.0"
    tau = [info.vars["tau[1]"], info.vars["tau[2]"]]
    assert [(v.type, v.fmi_type, v.index) for v in tau] == [("Real", "Float64", 0),
                                                            ("Real", "Float64", 1)]
    assert tau[0].vr == tau[1].vr and info.sizes[tau[0].vr] == 2
    assert info.vars["q_r[2]"].key == (info.vars["q_r[1]"].vr, 1)
    assert "tau" not in info.vars and "q_r" not in info.vars


@pytest.mark.parametrize("scenario", ["paper_simulation", "paper_jacobi"])
def test_fmi3_controller_gives_the_fmi2_csv_bit_for_bit(dist_system, controllers, tmp_path,
                                                         scenario):
    csv = {}
    for label, fmu in controllers.items():
        assert main(["simulate", str(SCENARIOS / f"{scenario}.toml"), "--use",
                     f"Controller={fmu}", "--out", str(tmp_path / label), "--dist",
                     str(dist_system), "--quiet", "--no-ablations", "--stop-time", "0.5"]) == 0
        csv[label] = (tmp_path / label / f"{scenario}+Controller={fmu.stem}.csv").read_bytes()
    assert csv["fmi3"] == csv["fmi2"]
    assert csv["arrays"] == csv["fmi2"]
    header = csv["fmi3"].split(b"\n", 1)[0]
    assert b'"Controller.tau[1]","Controller.tau[2]"' in header


def test_tools_on_the_fmi3_controller(dist_system, controllers, tmp_path, capsys):
    fmu = tmp_path / "PD3.fmu"
    fmu.write_bytes(controllers["fmi3"].read_bytes())
    dist = ["--dist", str(dist_system)]
    assert main(["check-interface", "--role", "Controller", str(fmu), *dist]) == 0
    out = capsys.readouterr().out
    assert "0 error(s)" in out and "tau[1]: no unit declared (the role's is N.m)" in out
    # pythonfmu3 declares no independent variable: FMI 3.0 asks for one
    assert "Exactly one independent variable must be defined." in validate_fmu(str(fmu))
    assert main(["fmu-metadata", "--role", "Controller", str(fmu), *dist]) == 0
    assert validate_fmu(str(fmu)) == []
    assert main(["validate", str(fmu), *dist]) == 0
    assert main(["check-interface", "--role", "Controller", str(fmu), *dist]) == 0
    assert "no unit declared" not in capsys.readouterr().out
    info = read_model(fmu)
    assert info.vars["tau[1]"].unit == "N.m" and info.vars["lambda"].unit == "N"
    assert info.vars["tau[1]"].depends and "lambda" in info.vars["tau[1]"].depends
    # the array controller completed the same way: its elements take the role's units
    arrays = tmp_path / "Arrays.fmu"
    arrays.write_bytes(controllers["arrays"].read_bytes())
    assert main(["fmu-metadata", "--role", "Controller", str(arrays), *dist]) == 0
    assert validate_fmu(str(arrays)) == []
    assert read_model(arrays).vars["q_r[2]"].unit == "rad"
    # the two FMI 3.0 forms offer the same interface
    assert main(["check-interface", str(fmu), str(arrays)]) == 0
    # deburr system: an SSP 1.0 file whose Controller is the FMI 3.0 FMU
    ssp = tmp_path / "PD3.ssp"
    assert main(["system", "--use", f"Controller={fmu}", "-o", str(ssp), *dist]) == 0
    assert main(["validate", str(ssp), *dist]) == 0
    with tempfile.TemporaryDirectory() as tmp:
        spec = read_ssp(ssp, Path(tmp))
        assert check_system(spec) == []
        assert (Path(tmp) / "resources" / "Controller.fmu").read_bytes() == fmu.read_bytes()
        spec.stop_time = 0.2
        with Master(spec) as m:
            m.initialize()
            rec = MemoryRecorder([f"{c}.{n}" for c, n, _ in m.columns])
            m.run(0.2, rec)
        assert m.instances["Controller"].version == "3.0"
    res = rec.result()
    assert np.max(np.abs(res["Controller.tau[1]"])) > 0.1          # it controls the arm


def test_the_fmi3_section_runs_as_written(dist_system, tmp_path):
    # docs/swap.md's FMI 3.0 commands, after the FMI 2.0 ones (test_tutorial.py)
    from tests.swap.test_tutorial import ROOT, commands, sh, write_files
    write_files(tmp_path)
    (tmp_path / "dist").symlink_to(dist_system)
    (tmp_path / "scenarios").symlink_to(ROOT / "scenarios")
    lines = commands()[5:10]
    assert [line.split()[:2] for line in lines] == [
        ["pythonfmu3", "build"], ["deburr", "check-interface"], ["deburr", "fmu-metadata"],
        ["deburr", "simulate"], ["deburr", "system"]]
    for line in lines:
        r = sh(line, tmp_path)
        assert r.returncode == 0, (line, r.stdout, r.stderr)
    assert "declares no unit" not in r.stderr
    assert validate_fmu(str(tmp_path / "PDController3.fmu")) == []
    assert (tmp_path / "PD3.ssp").stat().st_size > 0


def test_pythonfmu3_beside_pythonfmu_in_one_process_exits_cleanly(dist_system, controllers,
                                                                   tmp_path):
    # the FMI 2.0 and FMI 3.0 controllers, each beside our pythonfmu FMUs, the FMI 2.0 one
    # loaded twice, in one interpreter that then ends with its own teardown (pytest's process
    # does not: tests/conftest.py)
    import subprocess
    import sys
    script = (
        "import sys\nfrom orchestration.cli.main import main\n"
        f"for k, fmu in enumerate([{str(controllers['fmi2'])!r}, {str(controllers['fmi3'])!r}, "
        f"{str(controllers['fmi2'])!r}]):\n"
        f"    assert main(['simulate', {str(SCENARIOS / 'paper_simulation.toml')!r}, '--use', "
        f"'Controller=' + fmu, '--dist', {str(dist_system)!r}, '--out', "
        f"{str(tmp_path)!r} + f'/r{{k}}', '--quiet', '--no-ablations', '--stop-time', "
        "'0.1']) == 0\n")
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                       timeout=600, cwd=Path(__file__).resolve().parents[2])
    assert r.returncode == 0, r.stderr[-2000:]
    assert "corrupted" not in r.stderr and "double free" not in r.stderr
    name = "paper_simulation+Controller={}.csv".format
    assert (tmp_path / "r0" / name(controllers["fmi2"].stem)).read_bytes() == \
        (tmp_path / "r1" / name(controllers["fmi3"].stem)).read_bytes()
