"""Faults during a run: an FMU that raises, returns fmi2Discard or fmi2Error, puts NaN or Inf
in an output, or hangs past the per-step timeout. The master stops; ``deburr simulate``
exits 4 with one line naming the component, the time and the FMU's message; the CSV keeps
every row up to the failure; the JSON records the failure; every instance is terminated
(unless it returned fmi2Fatal) and freed."""
from __future__ import annotations

import ctypes
import json
import os
import shutil
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from fault_helpers import (assert_all_freed, expire_step_timeout, logged,
                           step_timeout_runs_out_when, write_scenario, write_system)
from faulty_fmus import MODES, lifecycle
from fmpy.util import read_csv

from orchestration.master import master as M
from orchestration.ssp import ssd as S


@pytest.fixture
def fault_log(tmp_path, monkeypatch):
    """The FMUs' own account of their life cycle (DEBURR_FAULT_LOG)."""
    log = tmp_path / "lifecycle.log"
    monkeypatch.setenv("DEBURR_FAULT_LOG", str(log))
    return log


def simulate(cli, tmp_path, ssp, *args, stop_time=1.0, body=""):
    sc = write_scenario(tmp_path / "case.toml", body, system=ssp, stop_time=stop_time)
    out = tmp_path / "out"
    code, stdout, err = cli("simulate", sc, "--out", out, "--quiet", *args)
    csv = out / "case.csv"
    res = read_csv(str(csv)) if csv.exists() else None
    js = json.loads((out / "case.json").read_text())["variants"]["full"] \
        if (out / "case.json").exists() else None
    return code, err, res, js


def check_failure(js, res, component, t, category, rows):
    assert js["status"] == "failed" and js["category"] == category
    assert js["component"] == component and js["time"] == pytest.approx(t, abs=1e-12)
    assert js["rows"] == rows and js["csv"] == "case.csv"
    assert len(res) == rows
    assert np.allclose(res["time"], 0.1 * np.arange(rows), atol=1e-12)
    assert js["last_time"] == pytest.approx(0.1 * (rows - 1))
    for name, events in js["instances"].items():
        assert events[0] == "instantiated", (name, events)
        assert events[-1] == "freed" or events[-1].startswith("not terminated nor freed: it "
                                                               "returned fmi2Fatal"), (name, events)


def test_fmu_that_raises(tmp_path, cli, chain, fmi_calls, fault_log):
    code, err, res, js = simulate(cli, tmp_path, chain(mode=MODES["raise"], fail_at=0.5))
    assert code == 4
    assert err == ("deburr: error: Src failed in doStep at t = 0.5 s (fmi2Fatal): "
                   "RuntimeError('injected fault: the model raised at t = 0.5')\n")
    check_failure(js, res, "Src", 0.5, "fmu-status", rows=6)
    assert js["message"] in err
    assert js["instances"] == {
        "Src": ["instantiated", "not terminated nor freed: it returned fmi2Fatal, after which "
                "FMI 2.0 allows no further call"],
        "Sink": ["instantiated", "terminated", "freed"]}
    done = assert_all_freed(fmi_calls, expect=["Src", "Sink"])
    assert done["Src"][-1] == "fmi2DoStep"
    assert lifecycle(fault_log)["Sink"] == ["instantiated", "initialized", "terminated"]


def test_fmu_that_returns_discard(tmp_path, cli, chain, fmi_calls, fault_log):
    code, err, res, js = simulate(cli, tmp_path, chain(mode=MODES["discard"], fail_at=0.3))
    assert code == 4
    assert err == ("deburr: error: Src failed in doStep at t = 0.3 s (fmi2Discard): "
                   "injected fault: step from t = 0.30000000000000004 discarded\n")
    check_failure(js, res, "Src", 0.3, "fmu-status", rows=4)
    assert_all_freed(fmi_calls, expect=["Src", "Sink"])
    life = lifecycle(fault_log)
    assert "terminated" in life["Src"] and "terminated" in life["Sink"]


@pytest.mark.parametrize("mode,at,status,message", [
    ("raise", 0.5, "fmi2Fatal", "RuntimeError('injected fault: the model raised at t = 0.5')"),
    ("discard", 0.3, "fmi2Discard", "injected fault: step from t = 0.30000000000000004 discarded")])
def test_a_failure_reads_the_same_without_the_call_spy(tmp_path, cli, chain, mode, at, status,
                                                     message):
    """Without the spy on fmpy's calls (fmi_calls), the stepping loop's status checks give
    the same error, exit code and failure record as with it (the tests above)."""
    code, err, res, js = simulate(cli, tmp_path, chain(mode=MODES[mode], fail_at=at))
    assert code == 4
    assert err == f"deburr: error: Src failed in doStep at t = {at} s ({status}): {message}\n"
    check_failure(js, res, "Src", at, "fmu-status", rows=round(at / 0.1) + 1)


def test_the_stepping_loop_calls_fmpys_own_functions(tmp_path, chain):
    """The stepping loop calls each instance's fmpy functions (fmi2GetReal, fmi2SetReal,
    fmi2DoStep) with buffers made once: fmpy's call logger and a function replaced on the
    object see every call."""
    logged, steps = [], []
    with M.Master(S.read_ssp(chain(), tmp_path / "x")) as m:
        m.initialize()
        m.instances["Src"].fmu.fmiCallLogger = logged.append
        fmu = m.instances["Sink"].fmu
        orig = fmu.fmi2DoStep

        def step(*args):
            steps.append(args[1])
            return orig(*args)
        fmu.fmi2DoStep = step
        m.run(0.3)
    assert steps == [0.0, 0.1, 0.2]
    assert sum(msg.startswith("fmi2DoStep") for msg in logged) == 3
    assert any(msg.startswith("fmi2GetReal") for msg in logged)


def test_fmu_that_returns_error(tmp_path, cli, fault_fmus, fmi_calls):
    if fault_fmus["Native"] is None:
        pytest.skip("no C compiler for the native fault FMU")
    ssp = write_system(tmp_path / "native.ssp", fault_fmus,
                       {"Native": {"u": 1.0, "fail_at": 0.7}, "Sink": {}},
                       [("Native", "y", "Sink", "u")])
    code, err, res, js = simulate(cli, tmp_path, ssp)
    assert code == 4
    assert err == ("deburr: error: Native failed in doStep at t = 0.7 s (fmi2Error): "
                   "NativeFault 'Native' failed at t = 0.7000000000000001 s: "
                   "injected fault: doStep returns fmi2Error from fail_at = 0.7 s on\n")
    check_failure(js, res, "Native", 0.7, "fmu-status", rows=8)
    done = assert_all_freed(fmi_calls, expect=["Native", "Sink"])
    # after fmi2Error FMI 2.0 allows fmi2Reset or fmi2FreeInstance only (section 2.1.3)
    assert "fmi2Terminate" not in done["Native"] and done["Native"][-1] == "fmi2FreeInstance"


@pytest.mark.parametrize("mode,value", [("nan", "nan"), ("inf", "inf")])
def test_fmu_that_returns_a_non_finite_output(tmp_path, cli, chain, fmi_calls, mode, value):
    code, err, res, js = simulate(cli, tmp_path, chain(mode=MODES[mode], fail_at=0.5))
    assert code == 4
    # the step from 0.5 produced it; the master sees it at 0.6, before recording that row
    assert err == f"deburr: error: Src returned a non-finite output at t = 0.6 s: y = {value}\n"
    check_failure(js, res, "Src", 0.6, "non-finite", rows=6)
    assert np.all(np.isfinite(res["Src.y"]))
    assert_all_freed(fmi_calls, expect=["Src", "Sink"])


def test_fmu_that_raises_in_initialization(tmp_path, cli, chain, fmi_calls):
    code, err, res, js = simulate(cli, tmp_path, chain(mode=MODES["init_raise"]))
    assert code == 4
    assert err == ("deburr: error: Src failed in exitInitializationMode at t = 0 s (fmi2Fatal): "
                   "RuntimeError('injected fault in exitInitializationMode')\n")
    assert res is None and js["status"] == "failed" and js["rows"] == 0 and js["time"] == 0.0
    assert_all_freed(fmi_calls, expect=["Src", "Sink"])


#: the step timeout of the tests below: far above anything a run does before its hang (loading
#: and initializing the FMUs, the steps before), on any machine; the tests do not wait it out,
#: they let it run out once the run hangs (step_timeout_runs_out_when)
STEP_TIMEOUT = 75.0


@pytest.mark.parametrize("hang", ["busy_loop", "sleep"])
def test_the_step_timer_stops_python_code_after_its_interval(hang):
    """The timer itself (aborts.Alarm): armed for 0.2 s, it stops a busy loop and a sleep in
    Python code with StepTimeout, not before its interval, and leaves no timer and no
    handler of its own behind."""
    import signal

    from orchestration.master.aborts import Alarm, StepTimeout, take_pending
    before = signal.getsignal(signal.SIGALRM)
    with Alarm(0.2) as alarm:
        t0 = time.monotonic()
        with pytest.raises(StepTimeout) as exc:
            alarm.arm()
            deadline = t0 + 120.0                   # a broken timer fails, it does not hang
            while time.monotonic() < deadline:
                if hang == "sleep":
                    time.sleep(120.0)
        elapsed = time.monotonic() - t0
    take_pending()
    assert exc.value.seconds == 0.2 and elapsed >= 0.2
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)
    assert signal.getsignal(signal.SIGALRM) is before


@pytest.mark.parametrize("mode", ["hang", "hang_sleep"], ids=["busy_loop", "sleep"])
def test_fmu_that_hangs_is_stopped_by_the_step_timeout(tmp_path, cli, chain, fmi_calls, mode,
                                                       fault_log):
    with step_timeout_runs_out_when(logged(fault_log, "Src hanging")) as left:
        code, err, res, js = simulate(cli, tmp_path, chain(mode=MODES[mode], fail_at=0.4),
                                      "--step-timeout", f"{STEP_TIMEOUT:g}")
    assert code == 4
    assert 0 < left[0] <= STEP_TIMEOUT              # the step was timed, by --step-timeout
    assert err == ("deburr: error: Src did not finish doStep within the step timeout of 75 s "
                   "at t = 0.4 s: stopped\n")
    check_failure(js, res, "Src", 0.4, "timeout", rows=5)
    assert_all_freed(fmi_calls, expect=["Src", "Sink"])


def test_step_timeout_from_the_scenario(tmp_path, cli, chain, fault_log):
    with step_timeout_runs_out_when(logged(fault_log, "Src hanging")) as left:
        code, err, res, js = simulate(cli, tmp_path, chain(mode=MODES["hang"], fail_at=0.2),
                                      body="[master]\nstep_timeout = 90.0")
    assert 0 < left[0] <= 90.0
    assert code == 4 and "within the step timeout of 90 s at t = 0.2 s" in err
    assert js["category"] == "timeout" and len(res) == 3


def test_step_timeout_leaves_no_alarm_behind(tmp_path, cli, chain, fault_log):
    """After a run (failed or not) the timer is off and SIGALRM has its old handler."""
    import signal
    before = signal.getsignal(signal.SIGALRM)
    with step_timeout_runs_out_when(logged(fault_log, "Src hanging")) as left:
        code, *_ = simulate(cli, tmp_path, chain(mode=MODES["hang"], fail_at=0.1),
                            "--step-timeout", f"{STEP_TIMEOUT:g}")
    assert code == 4 and left[0] > 0
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)
    assert signal.getsignal(signal.SIGALRM) is before
    again = tmp_path / "again"
    again.mkdir()
    code, err, res, js = simulate(cli, again, chain("ok"), stop_time=0.5)
    assert code == 0 and js["status"] == "ok" and len(res) == 6


def test_a_healthy_run_of_the_small_system(tmp_path, cli, chain, fmi_calls, fault_log):
    """The positive control of the cases above: the same system without a fault."""
    code, err, res, js = simulate(cli, tmp_path, chain())
    assert code == 0, err
    assert js["status"] == "ok" and js["rows"] == 11 and len(res) == 11
    x = 1.0 - 0.9 ** np.arange(11)                     # explicit Euler of x' = 1 - x, h = 0.1
    assert np.allclose(res["Src.y"], x, rtol=0, atol=1e-12)
    assert_all_freed(fmi_calls, expect=["Src", "Sink"])
    life = lifecycle(fault_log)
    assert life == {c: ["instantiated", "initialized", "terminated"] for c in ("Src", "Sink")}


# ---------------------------------------------------------------- the real system
def test_real_plant_that_goes_unstable(tmp_path, cli, dist_system, fmi_calls):
    """The real cell with the plant's integrator made unstable (one RK4 step per 3.3 ms,
    FACTS: the joint-2 pole near -8.6e3 1/s): the plant's own guard reports it."""
    from orchestration.ssp.cell import PAPER_SCENARIO
    sc = tmp_path / "unstable.toml"
    sc.write_text(PAPER_SCENARIO.read_text().replace("coupling_divisor = 10", "coupling_divisor = 1"))
    out = tmp_path / "out"
    code, _, err = cli("simulate", sc, "--dist", dist_system, "--out", out, "--quiet",
                       "--no-ablations", "--stop-time", "3", "--set", "Plant.h_max=1")
    assert code == 4, err
    assert err.startswith("deburr: error: Plant failed in doStep at t = ")
    assert "(fmi2Discard): Plant 'Plant' failed at t = " in err or "non-finite" in err
    js = json.loads((out / "paper_simulation.json").read_text())["variants"]["full"]
    res = read_csv(str(out / "paper_simulation.csv"))
    assert js["component"] == "Plant" and 0 < js["time"] < 3
    assert len(res) == js["rows"] > 1 and res["time"][-1] <= js["time"]
    assert np.all(np.isfinite(res["Plant.q_r[1]"]))
    assert_all_freed(fmi_calls, expect=["Plant", "Process", "Trajectory", "Controller"])


@pytest.fixture(scope="module")
def faulty_trajectory(tmp_path_factory):
    """The real Trajectory FMU with a fault injected (its step raises from t >= 0.2 s), built
    from the real slave by subclassing it; same interface, so it takes the real one's place."""
    from orchestration.build import fmus as build
    d = tmp_path_factory.mktemp("faulty_trajectory")
    stage = d / "stage"
    build.stage("trajectory", stage).unlink()          # the faulty script below instead
    script = stage / "faulty_trajectory_fmu.py"
    script.write_text(
        '"""The Trajectory FMU with an injected fault (deburr fault tests)."""\n'
        "from _deburr_trajectory.trajectory.slave import Trajectory\n\n\n"
        "class FaultyTrajectory(Trajectory):\n"
        '    """Trajectory whose step fails from t >= 0.2 s."""\n\n'
        "    def step(self, t, h):\n"
        "        if t >= 0.2 - 1e-12:\n"
        "            raise ZeroDivisionError('injected: feed rate division by zero')\n"
        "        super().step(t, h)\n\n\n"
        f"_NAMESPACE_GUARD = [globals()] * {build.NAMESPACE_REFS}\n")
    return build.write_fmu(script, d / "FaultyTrajectory.fmu", options=build.STATE_OPTIONS)


def test_faulty_component_swapped_into_the_real_system(tmp_path, cli, dist_system,
                                                       faulty_trajectory, fmi_calls):
    from orchestration.ssp import ssd as S
    from orchestration.ssp.cell import PAPER_SCENARIO
    spec = S.read_ssp(dist_system / "DeburringSystem.ssp", tmp_path / "x")
    fmus = {c.name: spec.path / c.source for c in spec.components}
    fmus["Trajectory"] = faulty_trajectory
    ssp = S.write_ssp(spec, fmus, tmp_path / "swapped.ssp")
    sc = tmp_path / "swapped.toml"
    sc.write_text(f'system = "{ssp}"\n' + PAPER_SCENARIO.read_text())
    out = tmp_path / "out"
    code, _, err = cli("simulate", sc, "--dist", dist_system, "--out", out, "--quiet",
                       "--no-ablations", "--stop-time", "0.5")
    assert code == 4, err
    from orchestration.scenario.scenario import load
    N = load(PAPER_SCENARIO).coupling_divisor
    t = 60 * N * (0.0033333333333333335 / N)    # the master's grid: t0 + m h_micro
    assert err == (f"deburr: error: Trajectory failed in doStep at t = {t:.9g} s (fmi2Discard): "
                   f"FaultyTrajectory 'Trajectory' failed at t = {t!r} s: ZeroDivisionError: "
                   "injected: feed rate division by zero\n")
    js = json.loads((out / "paper_simulation.json").read_text())["variants"]["full"]
    res = read_csv(str(out / "paper_simulation.csv"))
    assert js["component"] == "Trajectory" and js["time"] == pytest.approx(t)
    assert len(res) == js["rows"] == 61 and res["time"][-1] == pytest.approx(t)
    assert_all_freed(fmi_calls, expect=["Plant", "Process", "Trajectory", "Controller"])


def test_step_timeout_inside_a_real_fmu_leaves_it_freeable(tmp_path, cli, dist_system,
                                                            fmi_calls, monkeypatch):
    """The real plant made to hang in its integrator (its model module, loaded into this
    process by the FMU, patched to wait from t = 0.2 s on until the timeout stops it): the
    timeout fires inside the FMU's Python code, the slave turns it into a refused step (never
    fmi2Fatal), the master reports the timeout, and every instance is terminated and freed.
    The step timeout (75 s) is far above an initialization call (the controller's design) on
    any machine; it runs out once the plant hangs."""
    from orchestration.scenario.scenario import load
    from orchestration.ssp.cell import PAPER_SCENARIO
    N = load(PAPER_SCENARIO).coupling_divisor
    orig_run = M.Master.run
    hanging = threading.Event()

    def run(self, *a, **k):
        mod = sys.modules["_deburr_plant.plant.model"]
        orig_step, calls = mod.step_list, [0]   # what the plant slave steps with

        def step(*args, **kw):
            calls[0] += 1
            if calls[0] > 60 * N:           # 60 N plant steps of T / N: t = 0.2 s
                hanging.set()
                deadline = time.monotonic() + 120.0
                while time.monotonic() < deadline:
                    time.sleep(0.01)
                raise AssertionError("the step timeout did not stop the hanging plant")
            return orig_step(*args, **kw)
        monkeypatch.setattr(mod, "step_list", step)
        return orig_run(self, *a, **k)
    monkeypatch.setattr(M.Master, "run", run)
    out = tmp_path / "out"
    with step_timeout_runs_out_when(hanging.is_set) as left:
        code, _, err = cli("simulate", PAPER_SCENARIO, "--dist", dist_system, "--out", out,
                           "--quiet", "--no-ablations", "--stop-time", "0.5",
                           "--step-timeout", f"{STEP_TIMEOUT:g}")
    assert code == 4, err
    assert 0 < left[0] <= STEP_TIMEOUT
    assert err == ("deburr: error: Plant did not finish doStep within the step timeout of 75 s "
                   "at t = 0.2 s: stopped\n")
    js = json.loads((out / "paper_simulation.json").read_text())["variants"]["full"]
    assert js["category"] == "timeout" and js["component"] == "Plant" and js["rows"] == 61
    for comp, events in js["instances"].items():
        assert events == ["instantiated", "terminated", "freed"], (comp, events)
    assert_all_freed(fmi_calls, expect=["Plant", "Process", "Trajectory", "Controller"])


def test_timeout_during_initialization_keeps_the_working_folder(tmp_path, cli, dist_system,
                                                                monkeypatch):
    """A timeout that runs out while an FMU's binary is loaded: reported as such, and the
    process is still in its working folder (fmpy changes into the binary's folder while
    loading it). The first binary's loading waits, inside that folder, until the timeout
    stops it."""
    from fmpy import fmi1

    from orchestration.ssp.cell import PAPER_SCENARIO
    monkeypatch.chdir(tmp_path)
    loads = []

    class HeldLoader:
        """fmpy's ctypes loader, whose first load waits in the binary's folder."""

        def LoadLibrary(self, path):
            if not loads:
                loads.append((os.getcwd(), expire_step_timeout()))
                deadline = time.monotonic() + 120.0
                while time.monotonic() < deadline:
                    time.sleep(0.01)
                raise AssertionError("the step timeout did not stop the loading")
            return ctypes.cdll.LoadLibrary(path)
    monkeypatch.setattr(fmi1, "cdll", HeldLoader())
    code, _, err = cli("simulate", PAPER_SCENARIO, "--dist", dist_system, "--out", "out",
                       "--quiet", "--no-ablations", "--stop-time", "0.5",
                       "--step-timeout", f"{STEP_TIMEOUT:g}")
    assert code == 4, err
    (cwd, left), = loads
    assert Path(cwd).parent.name == "binaries"         # held inside the loading
    assert 0 < left <= STEP_TIMEOUT                    # and timed by --step-timeout
    assert "did not finish" in err and "within the step timeout of 75 s at t = 0 s" in err
    assert Path.cwd() == tmp_path
    js = json.loads((tmp_path / "out" / "paper_simulation.json").read_text())["variants"]["full"]
    assert js["category"] == "timeout" and js["rows"] == 0
