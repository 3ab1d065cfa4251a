"""Model Exchange FMUs in a role, integrated by the master (orchestration/master/
model_exchange.py), FMI 2.0 and FMI 3.0:

* the paper's native cell (scenarios/paper_native.toml, 1 s, force_jacobian = 0: the Model
  Exchange plant has no force Jacobian) with PlantNativeME.fmu and rk4 at the co-simulation
  plant's substeps (h_max = T/2: 2) gives the co-simulation cell's every column bit for bit:
  the master's rk4 evaluates the plant's derivative at the same stage times and states and
  combines them in the same order as the plant's own plant_rk4_drives;
* with DOP853 (rtol 1e-9, atol 1e-12), the co-simulation cell at h_max = T/40 (its RK4 error
  40^4 times smaller) to 1e-5 of each column's largest magnitude (measured 4.3e-6, on the
  fastest modal velocity dq_f[4]);
* events on a bouncing ball (tests/master/bouncing/): the bounce times and apex heights of
  h0, g and the restitution e (state events located by bisection: within 1e-10 s, measured
  1.1e-11 s, rk4 and DOP853), a time event, terminateSimulation ending the run;
* bad solver settings refused, each naming its key."""
from __future__ import annotations

import csv
import math
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

from orchestration.master.master import Master
from orchestration.master.recorder import MemoryRecorder
from orchestration.scenario.scenario import ScenarioError, parse
from orchestration.scenario.swaps import ComponentError, Solver
from orchestration.simulate import run
from orchestration.ssp.archive import SystemFileError
from orchestration.ssp.ssd import ComponentSpec, SystemSpec

sys.path.insert(0, str(Path(__file__).resolve().parent / "bouncing"))
import make as ball  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
NATIVE = ROOT / "scenarios" / "paper_native.toml"
T = 1.0 / 300.0


@pytest.fixture(scope="module")
def built(dist_system):
    from orchestration.build import native, systemfiles
    if native.find_c_compiler() is None:
        pytest.skip("no C compiler")
    if not (dist_system / "DeburringSystemNative.ssp").exists():
        systemfiles.build_system(dist_system)
    return dist_system


def _scenario(stop: float, plant=None, **plant_keys):
    data = tomllib.loads(NATIVE.read_text())
    data["experiment"]["stop_time"] = stop
    del data["ablations"], data["expect"]
    data["Plant"].update(force_jacobian=0, **plant_keys)
    if plant is not None:
        data["components"] = {"Plant": plant}
    return parse(data, "me", NATIVE)


def _run(sc, ssp: Path, csv_path: Path):
    run.run_one(sc, ssp, csv_path)
    rows = list(csv.reader(csv_path.open()))
    return rows[0], np.array(rows[1:], float)


def _common(a, b):
    (ha, xa), (hb, xb) = a, b
    cols = [c for c in ha if c in hb]
    assert len(cols) >= 60 and len(xa) == len(xb)
    return cols, xa[:, [ha.index(c) for c in cols]], xb[:, [hb.index(c) for c in cols]]


@pytest.mark.parametrize("fmi", ["fmus", "fmi3"])
def test_the_me_plant_with_rk4_is_the_cs_cell_bit_for_bit(built, tmp_path, fmi):
    cs = _run(_scenario(1.0), built / "DeburringSystemNative.ssp", tmp_path / "cs.csv")
    me_fmu = str(built / fmi / "PlantNativeME.fmu")
    ssp = built / ("fmi3/" if fmi == "fmi3" else "") / "DeburringSystemNative.ssp"
    me = _run(_scenario(1.0, {"fmu": me_fmu, "solver": "rk4", "substeps": 2}), ssp,
              tmp_path / "me.csv")
    cols, a, b = _common(cs, me)
    assert len(a) == 301 and np.abs(a[-1]).max() > 0
    assert (a.view(np.int64) == b.view(np.int64)).all(), \
        [c for c, same in zip(cols, (a == b).all(0)) if not same]


def test_a_variable_step_solver_agrees_with_a_fine_cs_cell(built, tmp_path):
    fine = T / 40
    cs = _run(_scenario(1.0, h_max=fine), built / "DeburringSystemNative.ssp",
              tmp_path / "cs.csv")
    me = _run(_scenario(1.0, {"fmu": str(built / "fmus" / "PlantNativeME.fmu"),
                              "solver": "DOP853", "rtol": 1e-9, "atol": 1e-12}),
              built / "DeburringSystemNative.ssp", tmp_path / "me.csv")
    cols, a, b = _common(cs, me)
    scale = np.maximum(np.abs(a).max(0), 1e-300)
    rel = np.abs(a - b).max(0) / scale
    assert rel.max() <= 1e-5, cols[int(rel.argmax())]


@pytest.mark.parametrize("fmi", ["fmus", "fmi3"])
def test_saved_and_resumed_the_me_plant_continues_as_one_run(built, tmp_path, fmi, capsys):
    """``--save-state`` at 0.5 s and ``--resume`` to 1 s with the Model Exchange plant
    (the FMU's state and the integration's beside it): the CSV of one run, byte for byte."""
    from orchestration.cli.main import main
    me_fmu = built / fmi / "PlantNativeME.fmu"
    ssp = built / ("fmi3/" if fmi == "fmi3" else "") / "DeburringSystemNative.ssp"
    text = NATIVE.read_text().replace('system = "DeburringSystemNative.ssp"', f'system = "{ssp}"')
    assert f'system = "{ssp}"' in text
    sc = tmp_path / "me.toml"
    sc.write_text(text + f'\n[components]\nPlant = {{fmu = "{me_fmu}", solver = "rk4", '
                         'substeps = 2}\n')
    args = ["--dist", str(built), "--quiet", "--no-ablations"]
    whole, part, state = tmp_path / "whole", tmp_path / "part", tmp_path / "t05.state"
    assert main(["simulate", str(sc), "--out", str(whole), "--stop-time", "1.0", *args]) == 0
    assert main(["simulate", str(sc), "--out", str(part), "--stop-time", "0.5",
                 "--save-state", str(state), *args]) == 0
    assert main(["simulate", str(sc), "--out", str(part), "--stop-time", "1.0",
                 "--resume", str(state), *args]) == 0
    capsys.readouterr()
    (a,), (b,) = (list(d.glob("*.csv")) for d in (whole, part))
    assert a.read_bytes().count(b"\n") == 1 + 301 and a.read_bytes() == b.read_bytes()


# ------------------------------------------------------------------ events: a bouncing ball
G, E, H0 = 9.81, 0.7, 1.0


@pytest.fixture(scope="module", params=[2, 3], ids=["fmi2", "fmi3"])
def ball_fmu(request, tmp_path_factory):
    from orchestration.build.native import find_c_compiler
    cc = find_c_compiler()
    if cc is None:
        pytest.skip("no C compiler")
    return ball.build(tmp_path_factory.mktemp("ball"), cc, request.param)


def _ball(fmu, solver: Solver, stop: float, h: float = 0.01, **params):
    spec = SystemSpec("ball", [ComponentSpec("Ball", str(fmu), dict(params))], [],
                      macro_step=h, stop_time=stop)
    spec.path = Path("/")
    with Master(spec, solvers={"Ball": solver}) as m:
        m.initialize()
        rec = MemoryRecorder([f"{c}.{n}" for c, n, _ in m.columns])
        m.run(stop, rec)
        inst = m.instances["Ball"]
        return m, rec.result(), list(inst.event_log)


def _bounces(n: int, h0=H0, e=E, g=G):
    """The analytic bounce times t_k and apex heights after each: dropped from rest at h0,
    t_1 = sqrt(2 h0 / g), each flight after bounce k lasts 2 e^k v_1 / g, apex e^(2k) h0."""
    v = math.sqrt(2 * g * h0)
    t, times, apexes = v / g, [], []
    for k in range(1, n + 1):
        times.append(t)
        v *= e
        apexes.append(v * v / (2 * g))
        t += 2 * v / g
    return times, apexes


@pytest.mark.parametrize("solver", [Solver("rk4", substeps=2), Solver("DOP853", rtol=1e-10,
                                                                       atol=1e-12)],
                         ids=["rk4", "DOP853"])
def test_state_events_are_the_analytic_bounces(ball_fmu, solver):
    # 2.25 s: six bounces (they accumulate at t1 (1 + 2e / (1 - e)) = 2.56 s)
    m, res, log = _ball(ball_fmu, solver, 2.25)
    times, apexes = _bounces(30)
    want = [tk for tk in times if tk < 2.25]
    # the bounces only: the ball leaving the floor (h from 0 to > 0) is no event
    seen = [t for t, kind in log if kind == "state"]
    assert len(seen) == len(want) == 6
    assert np.abs(np.array(seen) - np.array(want)).max() < 1e-10     # measured 1.1e-11
    assert res["Ball.bounces"][-1] == len(want)
    # the apex between bounce k and k+1 (sampled every 10 ms: within g (5 ms)^2 / 2)
    for k in range(len(want) - 1):
        flight = (res["time"] > want[k]) & (res["time"] < want[k + 1])
        assert 0 <= apexes[k] - res["Ball.h"][flight].max() <= G * 0.005 ** 2 / 2 + 1e-9
    assert res["Ball.h"].min() >= -1e-9


def test_a_time_event_changes_the_velocity_at_its_time(ball_fmu):
    # a kick upwards at t = 0.2 s (between communication points: 10 ms grid + 3 ms)
    m, res, log = _ball(ball_fmu, Solver("rk4", substeps=1), 0.5, t_kick=0.203, kick=3.0)
    assert (0.203, "time") in [(round(t, 12), k) for t, k in log]
    v_kick = -G * 0.203 + 3.0
    i = int(np.argmin(np.abs(res["time"] - 0.3)))
    t_after = res["time"][i] - 0.203
    assert res["Ball.v"][i] == pytest.approx(v_kick - G * t_after, abs=1e-12)
    h_kick = H0 - G * 0.203 ** 2 / 2
    assert res["Ball.h"][i] == pytest.approx(h_kick + v_kick * t_after - G * t_after ** 2 / 2,
                                             abs=1e-12)


def test_terminate_simulation_ends_the_run_cleanly(ball_fmu):
    # the ball leaves the floor at e v_1 = 3.1 m/s < v_stop: the FMU asks to end the run
    m, res, log = _ball(ball_fmu, Solver("rk4", substeps=1), 2.0, v_stop=5.0)
    t1 = _bounces(1)[0][0]
    assert m.terminated is not None and m.terminated[0] == "Ball"
    assert t1 < m.terminated[1] <= t1 + 0.01 + 1e-12
    assert res["time"][-1] <= m.terminated[1] + 1e-12
    assert res["Ball.bounces"][-1] == 1


# ------------------------------------------------------------------ refused
def test_an_me_only_fmu_without_a_solver_is_refused_by_name(ball_fmu):
    spec = SystemSpec("ball", [ComponentSpec("Ball", str(ball_fmu))], [], macro_step=0.01)
    spec.path = Path("/")
    with pytest.raises(SystemFileError, match=rf"{ball_fmu.name} is Model Exchange only: the "
                       r"master integrates it with the solver its role names, e.g. "
                       r"\[components\] Ball = \{fmu = "):
        Master(spec)


def test_a_solver_for_a_cs_fmu_is_refused(built):
    spec = SystemSpec("one", [ComponentSpec("Plant", str(built / "fmus" / "PlantNative.fmu"))],
                      [], macro_step=T)
    spec.path = Path("/")
    with pytest.raises(SystemFileError, match="PlantNative.fmu is not a Model Exchange FMU: "
                       "it takes no solver"):
        Master(spec, solvers={"Plant": Solver()})


@pytest.mark.parametrize("table, message", [
    ({"solver": "rk5"}, r"\[components\] Plant.solver = 'rk5': expected one of rk4, RK45, "),
    ({}, r"\[components\] Plant: no solver"),
    ({"solver": "rk4", "substeps": 0}, r"Plant.substeps = 0: expected an integer >= 1"),
    ({"solver": "rk4", "substeps": 2.5}, r"Plant.substeps = 2.5: expected an integer >= 1"),
    ({"solver": "rk4", "rtol": 1e-6}, r"Plant.rtol: not a setting of solver 'rk4'"),
    ({"solver": "BDF", "substeps": 4}, r"Plant.substeps: not a setting of solver 'BDF'"),
    ({"solver": "RK45", "atol": -1}, r"Plant.atol = -1: expected a number > 0"),
    ({"solver": "RK45", "rtol": float("nan")}, r"Plant.rtol = nan: expected a number > 0"),
    ({"solver": "rk4", "substep": 4}, r"\[components\] Plant: unknown key 'substep'"),
    ({"solver": "rk4"}, r"\[components\] Plant: no fmu"),
])
def test_bad_solver_settings_are_refused_naming_the_key(table, message):
    fmu = {} if message.endswith("no fmu") else {"fmu": str(NATIVE)}
    with pytest.raises(ComponentError, match=message):
        _scenario(1.0, {**fmu, **table})
    assert issubclass(ComponentError, Exception) and ScenarioError
