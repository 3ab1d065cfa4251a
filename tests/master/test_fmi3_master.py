"""FMI 3.0 FMUs in the master: Float32 variables converted both ways; fmi3DoStep's outputs
(terminateSimulation ends the run cleanly at that FMU's step end, earlyReturn and
eventHandlingNeeded are refused, each naming the FMU); a Model Exchange only FMU without a
solver and an FMI 1.0 FMU refused in a co-simulation engineer's words; a run with an FMI 3.0 controller saved
and resumed (fmi3GetFMUState + fmi3SerializeFMUState) equals one run bit for bit."""
from __future__ import annotations

import json
import re
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

from orchestration.cli.main import main
from orchestration.master.master import Master, MasterError
from orchestration.master.recorder import MemoryRecorder
from orchestration.ssp.archive import SystemFileError
from orchestration.ssp.ssd import ComponentSpec, SystemSpec
from orchestration.ssp.wiring import read_model

from tests.master.fmi3_fmus import build_flags3
from tests.swap import pd3
from tests.swap.pd3 import build_pd3

PAPER = Path(__file__).resolve().parents[2] / "scenarios" / "paper_simulation.toml"
H = 0.01


@pytest.fixture(scope="module")
def flags3(tmp_path_factory):
    fmu = build_flags3(tmp_path_factory.mktemp("flags3"))
    if fmu is None:
        pytest.skip("no C compiler")
    return fmu


def _system(components, connections=()):
    spec = SystemSpec("fmi3", [ComponentSpec(n, str(f), dict(p)) for n, f, p in components],
                      list(connections), macro_step=H, stop_time=0.1)
    spec.path = Path("/")
    return spec


def _run(spec, stop=0.1):
    with Master(spec) as m:
        m.initialize()
        rec = MemoryRecorder([f"{c}.{n}" for c, n, _ in m.columns])
        m.run(stop, rec)
    return m, rec.result()


def test_float32_is_a_real_converted_both_ways(flags3):
    # A's inputs bound (u, u32 = 0.1); A.y32 -> B.u (Float32 to Float64: exact), A.y -> B.u32
    spec = _system([("A", flags3, {"u": 0.1, "u32": 0.1}), ("B", flags3, {})],
                   [("A", "y32", "B", "u"), ("A", "y", "B", "u32")])
    m, res = _run(spec, 0.03)
    f32 = float(np.float32(0.1))
    assert res["A.y32"][-1] == f32 and res["A.y"][-1] == f32
    assert res["B.y"][-1] == f32 and res["B.y32"][-1] == f32
    assert np.array_equal(res["A.t"], res["time"])            # t: the step's end, as recorded
    assert m.lifecycle["A"] == ["instantiated", "terminated", "freed"]


def test_terminate_simulation_ends_the_run_cleanly(flags3):
    spec = _system([("A", flags3, {"mode": 1, "at": 0.05, "u": 0, "u32": 0})])
    m, res = _run(spec)
    assert m.terminated == ("A", pytest.approx(0.06))
    assert res["time"][-1] == pytest.approx(0.06) and len(res) == 7
    assert m.lifecycle["A"][-2:] == ["terminated", "freed"]


@pytest.mark.parametrize("mode, words", [
    (2, r"A returned early from fmi3DoStep at t = 0.05 s \(lastSuccessfulTime = 0.055 s\): "
        r"the master does not support early return"),
    (3, r"A needs event handling after fmi3DoStep at t = 0.05 s \(eventHandlingNeeded\): the "
        r"master steps co-simulation FMUs without event mode"),
])
def test_early_return_and_event_handling_are_refused(flags3, mode, words):
    with pytest.raises(MasterError, match=words) as exc:
        _run(_system([("A", flags3, {"mode": mode, "at": 0.05, "u": 0, "u32": 0})]))
    assert exc.value.component == "A" and exc.value.time == pytest.approx(0.05)


def _rewritten(src: Path, dest: Path, edits) -> Path:
    with zipfile.ZipFile(src) as z:
        entries = [(i, z.read(i.filename)) for i in z.infolist()]
    with zipfile.ZipFile(dest, "w") as z:
        for info, data in entries:
            if info.filename == "modelDescription.xml":
                text = data.decode()
                for old, new in edits:
                    text = re.sub(old, new, text)
                data = text.encode()
            z.writestr(info, data)
    return dest


def test_model_exchange_only_and_fmi1_are_refused_by_name(flags3, dist, tmp_path, capsys):
    me3 = _rewritten(flags3, tmp_path / "ME3.fmu", [("<CoSimulation", "<ModelExchange")])
    me2 = _rewritten(dist / "fmus" / "Controller.fmu", tmp_path / "ME2.fmu",
                     [(r"<CoSimulation(\s)", r"<ModelExchange\1"), ("</CoSimulation>",
                                                                   "</ModelExchange>")])
    fmi1 = _rewritten(flags3, tmp_path / "Old.fmu", [('fmiVersion="3.0"', 'fmiVersion="1.0"')])
    for fmu in (me3, me2):
        assert read_model(fmu).md.coSimulation is None      # read: it may take a solver
        spec = _system([("A", fmu, {})])
        with pytest.raises(SystemFileError, match=f"{fmu.name} is Model Exchange only: the "
                           "master integrates it with the solver its role names"):
            Master(spec)
    with pytest.raises(SystemFileError, match="an FMI 1.0 FMU; the master runs FMI 2.0 and "
                       "FMI 3.0 co-simulation FMUs"):
        read_model(fmi1)
    # its interface is the role's: it fits (the run then names the solver it needs)
    assert main(["check-interface", "--role", "Controller", str(me2), "--dist", str(dist)]) == 0


def test_save_state_and_resume_with_an_fmi3_controller(dist_system, tmp_path):
    pd3 = build_pd3(tmp_path / "pd3")
    args = ["--dist", str(dist_system), "--quiet", "--use", f"Controller={pd3}"]
    whole, part = tmp_path / "whole", tmp_path / "part"
    assert main(["simulate", str(PAPER), "--out", str(whole), "--no-ablations",
                 "--stop-time", "1.0", *args]) == 0
    state = tmp_path / "t05.state"
    assert main(["simulate", str(PAPER), "--out", str(part), "--stop-time", "0.5",
                 "--save-state", str(state), *args]) == 0
    assert main(["simulate", str(PAPER), "--out", str(part), "--stop-time", "1.0",
                 "--resume", str(state), *args]) == 0
    a = (whole / f"paper_simulation+Controller={pd3.stem}.csv").read_bytes()
    b = (part / f"paper_simulation+Controller={pd3.stem}.csv").read_bytes()
    assert a.count(b"\n") == 1 + 301 and a == b


def test_a_pythonfmu3_controller_that_ends_the_simulation(dist_system, tmp_path, capsys):
    # pythonfmu3 0.3.4 passes terminateSimulation from do_step's Fmi3StepResult (not
    # eventHandlingNeeded nor earlyReturn: Flags3 returns those)
    text = pd3.source().replace(
        "        self.control(step_size)\n        return True",
        "        self.control(step_size)\n"
        "        return Fmi3StepResult(terminateSimulation=current_time >= 0.1)").replace(
        "from pythonfmu3 import", "from pythonfmu3 import Fmi3StepResult,").replace(
        "class PDController3(", "class PDStop3(")
    assert "Fmi3StepResult(terminateSimulation" in text and "PDStop3" in text
    where = tmp_path / "stop"
    where.mkdir()
    # a module name of its own: the tutorial's pd_controller3 is loaded in this process
    (where / "pd_stop3.py").write_text(text)
    subprocess.run([str(pd3.BIN / "pythonfmu3"), "build", "-f", "pd_stop3.py", "-d",
                    str(where)], cwd=where, check=True, capture_output=True)
    fmu = where / "PDStop3.fmu"
    assert main(["simulate", str(PAPER), "--use", f"Controller={fmu}", "--out",
                 str(tmp_path / "r"), "--dist", str(dist_system), "--quiet", "--no-ablations",
                 "--stop-time", "0.5"]) == 0
    err = capsys.readouterr().err
    assert err.count("Controller (PDStop3.fmu) asked to end the simulation "
                     "(fmi3DoStep's terminateSimulation): the run stopped at t = 0.103333333 s, "
                     "before the stop time 0.5 s") == 1
    rows = (tmp_path / "r" / "paper_simulation+Controller=PDStop3.csv").read_text().splitlines()
    assert len(rows) == 1 + 32 and rows[-1].startswith("0.10333333333333")
    full = json.loads((tmp_path / "r" / "paper_simulation+Controller=PDStop3.json")
                      .read_text())["variants"]["full"]
    assert full["status"] == "ok" and full["terminated"]["component"] == "Controller"


def test_fmi3_types_a_role_does_not_take_are_named(flags3, tmp_path):
    from orchestration.ssp.wiring import check_system
    ints = _rewritten(flags3, tmp_path / "Ints3.fmu",
                      [(r'<Float64 name="y" ', '<Int32 name="y" '),
                       (r'<Float64 name="t" ', '<Int8 name="t" ')])
    spec = _system([("A", ints, {"u": 0, "u32": 0}), ("B", flags3, {"u32": 0})],
                   [("A", "y", "B", "u")])
    assert check_system(spec) == ["connection A.y -> B.u: types differ "
                                  "(Integer (FMI 3.0 Int32) -> Real (FMI 3.0 Float64))"]
    spec.connections = [("A", "t", "B", "u")]
    assert check_system(spec) == ["connection A.t -> B.u: types differ "
                                  "(Int8 -> Real (FMI 3.0 Float64))"]
