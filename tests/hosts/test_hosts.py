"""The cell in other hosts: the sampled controller at any communication step (in-process),
the paper scenario under Jacobi coupling (our master's jacobi mode, composed by
``bench/inprocess.py`` bit for bit, libcosim at whole-nanosecond steps, and ecos) from the same
system file as under Gauss-Seidel, what the stamps of the tool state do there (the cell
without them, eq. 4 as published and the held force), the controller's one-sample compute
delay, and a step that cannot be taken stopping libcosim with an error.

Figures as ``tests/simulate/test_paper_scenario.py`` targets them: RMS(f_t - f_td) <= 10 % of f_td,
the feed within 10 % of (f_td - b3) / b1, RMS(lambda - lambda_d) <= 2 % of lambda_d; over
the whole 12 s, the paper scenario's own [expect] criteria on the summary the master
writes (``orchestration/analysis/figures.py``, ``orchestration/scenario/expect.py``)."""
from __future__ import annotations

import math

import hostruns
import numpy as np
import pytest
from fmpy.util import read_csv

from bench import inprocess as ip
from fmus.controller import model as cm
from fmus.controller.slave import Controller
from fmus.process import model as prm
from orchestration.analysis import figures as report
from orchestration.build import systemfiles as system
from orchestration.hosts import ecos
from orchestration.hosts import libcosim as interop
from orchestration.scenario import expect
from orchestration.scenario.scenario import load
from orchestration.simulate import run
from orchestration.ssp import cell
from orchestration.ssp import ssd as S

T = 1.0 / 300.0
F_TD, LAMBDA_D = 0.5, 2.0


# ------------------------------------------------------------------ the controller, any step

_DESIGNS: dict = {}


@pytest.fixture(autouse=True)
def _one_design(monkeypatch):
    """The controller's design (Riccati, workspace figures) once per parameter set: the
    slaves here all use the defaults."""
    design = cm.design

    def cached(p=None):
        if p not in _DESIGNS:
            _DESIGNS[p] = design(p) if p is not None else design()
        return _DESIGNS[p]
    monkeypatch.setattr(cm, "design", cached)


def _controller():
    s = Controller(instance_name="c")
    s.setup_experiment(0.0, None, None)
    s.enter_initialization_mode()
    q_r = cm.workspace_configurations(cm.design().p, n=3)[1]
    s.uv[:] = [*q_r, 0.1, -0.1, 1e-4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.5, 0.0,
               0.01, 0.0]
    s._stale = True
    s.exit_initialization_mode()
    return s


def _inputs(s, rng, j):
    """Inputs near the initial ones, new at every communication point j."""
    u = list(s.uv)
    u[12] = 2.0 + 0.1 * math.sin(j)               # lambda
    u[13] = 0.5 + 0.05 * rng.standard_normal()    # f_t
    return u


def _read(s):
    s._stale = True                               # a host set the inputs: read the torque
    s._refresh(evaluate=True)
    return list(s.yv)


@pytest.mark.parametrize("host", ["T/10", "nanoseconds", "one ulp above T", "2.5 T"])
def test_the_controller_samples_at_its_instants_for_any_step(host):
    """Reference: stepped at T, sample k with the inputs set at kT. The same inputs set at
    kT by a host stepping by T/10 (other inputs in between), by libcosim's 3333333 ns, or
    by one ulp above T give the same states and torques bit for bit; between samples the
    torque read is held whatever the inputs. With 2.5 T steps the samples inside a step
    take that step's inputs."""
    rng = np.random.default_rng(1)
    ref, s = _controller(), _controller()
    h, per = {"T/10": (T / 10, 10), "nanoseconds": (round(1e9 * T) * 1e-9, 1),
              "one ulp above T": (math.nextafter(T, 1.0), 1), "2.5 T": (2.5 * T, None)}[host]
    n = 60 if per else 24
    states, taus = [], []
    samples = 0
    for j in range(n):
        t = j * h
        u = _inputs(s, rng, j)
        s.uv[:] = u
        tau = _read(s)
        if per is None:            # several samples per step, all with the inputs of t
            due = [k for k in range(samples, samples + 4) if k * T < t + h - 1e-9 * T]
            for _ in due:
                ref.uv[:] = u
                _read(ref)
                assert ref.do_step(ref.t_now, T)
            samples += len(due)
            assert s.do_step(t, h)
            assert s.state == ref.state and s.yv == ref.yv
            continue
        if j % per == 0:
            ref.uv[:] = u
            assert tau == _read(ref)                          # fresh torque of sample j/per
            assert ref.do_step(ref.t_now, T)
            states.append(ref.state)
            taus.append(list(ref.yv))
        else:
            assert tau == taus[-1]                            # held between samples
        assert s.do_step(t, h)
        assert s.state == states[-1] and s.yv == taus[-1]


@pytest.mark.parametrize("t, h, bad, what", [
    (0.0, -T, None, "cannot be taken"), (0.0, math.inf, None, "cannot be taken"),
    (0.0, T, 13, "input f_t = nan is not finite"), (0.0, T, 0, "input q_r[1] = nan")])
def test_the_controller_refuses_a_step_it_cannot_take(t, h, bad, what):
    s = _controller()
    messages = []
    s.log = lambda msg, *a, **k: messages.append(msg)
    if bad is not None:
        s.uv[bad] = math.nan
    assert not s.do_step(t, h)
    assert any(what in m for m in messages), messages


# ------------------------------------------------------------------ the paper scenario, Jacobi

def _figures(sc, t, r_t, f_t, lam, t_from: float, t_to: float) -> dict:
    """RMS(f_t - f_td) / f_td, RMS(lambda - lambda_d) / lambda_d over [t_from, t_to) and the
    feed error per burr section of the scenario's profile that the tool is in there for at
    least 0.25 s (from 0.5 s after it entered)."""
    proc = ip.cell_from_scenario(sc).process
    win = (t >= t_from) & (t < t_to)
    keep = win.copy()
    feeds = {}
    feed = np.gradient(r_t, t)
    for a, b, b1, expected in prm.feed_rates(proc, F_TD):
        inside = (r_t >= a) & (r_t < b)
        if not inside.any():
            continue
        entered = t[np.argmax(inside)]
        if entered > t[0]:
            keep &= ~((t >= entered) & (t < entered + 0.5))
        m = inside & win & (t >= (entered + 0.5 if entered > t[0] else entered))
        if np.count_nonzero(m) >= 0.25 / T:
            feeds[b1] = float(np.mean(feed[m])) / expected - 1.0
    return {"f_t": float(np.sqrt(np.mean((f_t[keep] - F_TD) ** 2))) / F_TD,
            "lambda": float(np.sqrt(np.mean((lam[win] - LAMBDA_D) ** 2))) / LAMBDA_D,
            "feeds": feeds}


def _assert_paper_figures(fig, sections):
    assert sorted(fig["feeds"]) == sections, fig
    for b1, err in fig["feeds"].items():
        assert abs(err) <= 0.10, fig
    assert fig["f_t"] <= 0.10, fig
    assert fig["lambda"] <= 0.02, fig


def _unstamped(sc, input_age: float = 0.0):
    """The scenario's cell without the stamps of the tool state: the force held over a step
    (Plant.force_jacobian = 0) and eq. 4 on inputs of the age ``input_age`` (stamped = 0)."""
    sc.parameters["Plant"]["force_jacobian"] = 0
    sc.parameters["Trajectory"].update(stamped=0, input_age=input_age)
    return sc


def _jacobi(divisor, input_age, stop, t_from=1.0):
    sc = _unstamped(load(cell.PAPER_SCENARIO), input_age)
    res = ip.simulate(ip.cell_from_scenario(sc, coupling_divisor=divisor), stop,
                      algorithm="jacobi")
    return _figures(sc, res["time"], res["r_t"], res["f_t"], res["lambda"], t_from, stop)


def test_jacobi_at_coupling_T_the_first_section_with_input_age():
    """Our master's jacobi mode at coupling T (bench/inprocess.py composes it bit for bit,
    tests/bench/test_bench.py), the cell without stamps: eq. 4 as published halves the feed (10 instead of 20 mm/s,
    f_t 0.30 N); with input_age = T the first burr section has the paper's figures."""
    plain = _jacobi(1, 0.0, 2.0)
    assert plain["feeds"][20.0] == pytest.approx(-0.5, abs=0.01)
    assert plain["f_t"] > 0.35
    _assert_paper_figures(_jacobi(1, T, 2.0), [20.0])


def test_jacobi_at_coupling_T_over_10_the_whole_paper_scenario_with_input_age():
    """At coupling T/10 (the plant and the process every T/10), the cell without stamps, the
    whole 12 s, summarized as the README's figures (t >= 2 s): eq. 4 leaves the feed 9 % low, input_age = T/10
    gives every section its feed."""
    plain = _jacobi(10, 0.0, 12.0, t_from=2.0)
    assert all(-0.10 < e < -0.07 for e in plain["feeds"].values()), plain
    fig = _jacobi(10, T / 10, 12.0, t_from=2.0)
    _assert_paper_figures(fig, [20.0, 40.0, 80.0])
    # and the feeds Gauss-Seidel gives (0.4, 1.9, 1.5 % above (f_td - b3) / b1), to 1 %
    sc = _unstamped(load(cell.PAPER_SCENARIO))
    res = ip.simulate(ip.cell_from_scenario(sc, coupling_divisor=10), 12.0)
    gs = _figures(sc, res["time"], res["r_t"], res["f_t"], res["lambda"], 2.0, 12.0)
    for b1, err in fig["feeds"].items():
        assert abs(err - gs["feeds"][b1]) <= 0.01, (fig, gs)


#: what the master's summary (orchestration/analysis/figures.py summarize) reads
SUMMARY_COLUMNS = [f"Process.{n}" for n in ("lambda", "f_t", "r_t", "dr_t", "b1", "in_contact")] \
    + ["Trajectory.r_td", "Plant.tip_deflection[1]", "Plant.tip_deflection[2]",
       "Controller.tau[1]", "Controller.tau[2]"]


def _summary(sc, res) -> dict:
    """The result ``res`` (time and SUMMARY_COLUMNS) summarized as the master summarizes
    a run of the scenario."""
    P = sc.parameters
    return report.summarize(res, P["Controller"]["lambda_d"], P["Trajectory"]["f_td"],
                            P["Trajectory"]["b3"], **sc.summary)


def _failed_expectations(sc, res) -> list[str]:
    """The paper scenario's [expect] criteria that the result ``res`` does not meet."""
    outcomes = expect.check(sc, {"full": {**_summary(sc, res), "status": "ok"}})
    assert len(outcomes) == 6
    return [o.text() for o in outcomes if not o.ok]


def _paper_run(tmp_path, stop=12.0, algorithm="gauss-seidel", divisor=1, unstamped=False,
               **params):
    """The paper scenario in-process (the master's result bit for bit) with parameters set
    as ``Component__field=value`` (``unstamped``: on the cell without the stamps); its
    scenario and its recorded summary columns."""
    sc = load(cell.PAPER_SCENARIO)
    if unstamped:
        _unstamped(sc)
    for key, v in params.items():
        comp, field = key.split("__")
        sc.parameters[comp][field] = v
    csv = tmp_path / f"{algorithm}_{divisor}.csv"
    ip.simulate(ip.cell_from_scenario(sc, coupling_divisor=divisor), stop, record=False,
                csv=csv, columns=SUMMARY_COLUMNS, algorithm=algorithm)
    return sc, read_csv(str(csv))


def test_jacobi_with_plant_and_process_at_T_over_2_meets_the_paper_expectations(tmp_path):
    """Our master's jacobi mode on the cell without stamps, plant and process coupled every
    T/2 (the controller and the trajectory sample at T) and Trajectory.input_age = T/2: the
    whole 12 s meet every [expect] criterion of the paper scenario. (At T the held force
    closes the contact through one more step of delay and diverges in the b1 = 80 N s/m
    section: fmus/trajectory/readme.md, hosts that pass on old inputs.)"""
    sc, res = _paper_run(tmp_path, algorithm="jacobi", divisor=2, unstamped=True,
                         Trajectory__input_age=T / 2)
    assert _failed_expectations(sc, res) == []


def test_the_paper_scenario_meets_its_expectations_in_either_coupling_order(tmp_path):
    """The paper scenario's own parameters (the system file every host gets) under our
    master's jacobi mode, every FMU at T: the whole 12 s meet every [expect] criterion, and
    each section's feed is the Gauss-Seidel run's to 1 %. The stamps do it: the plant
    linearizes the process's force about the tool state it was computed from (one exchange
    old here) and the trajectory anchors eq. 4 one step along the hold; the same scenario
    under Gauss-Seidel is eq. 4 as published (the stamps' age 0) with the force linearized
    about the step's start. Without the stamps the Jacobi run halves the feed."""
    sc, res = _paper_run(tmp_path, algorithm="jacobi")
    assert _failed_expectations(sc, res) == []
    jac = load(cell.JACOBI_SCENARIO)
    assert (jac.algorithm, jac.coupling_divisor) == ("jacobi", 1)
    _, gs = _paper_run(tmp_path)
    assert _failed_expectations(sc, gs) == []
    feeds = [[x["feed_error_rel"] for x in _summary(sc, r)["sections"]] for r in (res, gs)]
    np.testing.assert_allclose(*feeds, rtol=0, atol=0.01)
    _, plain = _paper_run(tmp_path, stop=2.0, algorithm="jacobi", unstamped=True)
    assert any("max_feed_error_rel" in f for f in _failed_expectations(sc, plain))


def test_a_controller_computing_between_samples_keeps_the_paper_figures(tmp_path):
    """Controller.compute_delay = 1 (the torque of the samples at kT applied from (k+1)T)
    under Gauss-Seidel: the whole 12 s meet every [expect] criterion without any
    compensation (the delay sample by sample: tests/controller/test_compute_delay.py)."""
    sc, res = _paper_run(tmp_path, Controller__compute_delay=1)
    assert _failed_expectations(sc, res) == []


# ------------------------------------------------------------------ libcosim

def _cell_ssp(dist, tmp, divisor, input_age, sampled_divisor=None):
    """The paper cell without the stamps as an SSP whose plant and process communicate every
    T / divisor and whose trajectory and controller every T / sampled_divisor (default:
    divisor; libcosim's step size hints), with Trajectory.input_age bound."""
    sc = _unstamped(load(cell.PAPER_SCENARIO), input_age)
    spec = system.spec_from_scenario(sc)
    for c in spec.components:
        c.step_divisor = divisor if c.name in ("Plant", "Process") or sampled_divisor is None \
            else sampled_divisor
    fmus = {c: dist / "fmus" / f for c, f in cell.COMPONENTS.items()}
    spec.connectors, spec.units = system._connectors(fmus)
    return sc, S.write_ssp(spec, fmus, tmp / f"cell_{divisor}.ssp")


def _libcosim_figures(dist, tmp_path, divisor, input_age, stop=2.0):
    sc, path = _cell_ssp(dist, tmp_path, divisor, input_age)
    h = round(1e9 * T / divisor) * 1e-9            # whole nanoseconds: 3333333 ns
    cols = [("Process", "lambda"), ("Process", "r_t"), ("Process", "f_t")]
    lc = interop.run_libcosim(path, stop, h, cols, record_every=divisor)
    return _figures(sc, lc["time"], lc["Process.r_t"], lc["Process.f_t"],
                    lc["Process.lambda"], 1.0, stop)


def test_libcosim_at_whole_nanosecond_steps_gives_the_paper_figures(dist, tmp_path):
    """libcosim (a Jacobi-type host) stepping every FMU at round(1e9/300) ns, the cell
    without stamps: the sampled FMUs take its steps (3333333 ns is 0.33 ns short of T, and
    the lag grows), and with input_age = the step the first burr section has the paper's
    figures."""
    pytest.importorskip("libcosimpy")
    fig = _libcosim_figures(dist, tmp_path, 1, round(1e9 * T) * 1e-9)
    _assert_paper_figures(fig, [20.0])


def _libcosim_run(path, h, divisor):
    """libcosim at the base step h over the whole 12 s, recorded every T."""
    cols = [tuple(c.split(".", 1)) for c in SUMMARY_COLUMNS]
    lc = interop.run_libcosim(path, 12.0, h, cols, record_every=divisor)
    assert lc["time"][-1] == pytest.approx(12.0)
    return lc


def test_libcosim_runs_the_standard_ssp_with_the_paper_expectations(dist_system, tmp_path):
    """The standard SSP (DeburringSystem.ssp, the one our master runs under Gauss-Seidel) in
    libcosim at step_size = round(1e9/300) ns = 3333333 ns, every FMU at that step: the
    whole 12 s meet every [expect] criterion of the paper scenario, the stamps connected in
    the file (Plant.t_x -> Process.t_x, Process.t_s -> Plant.t_s and Trajectory.t_s) and no
    parameter set for the host. The same cell without the stamps, with input_age = T (the
    setting a Jacobi host needed before), diverges at 7.67 s in the b1 = 80 N s/m section (the
    trajectory's bounds slow the runaway: 7.23 s without them)."""
    pytest.importorskip("libcosimpy")
    lc = hostruns.run(dist_system, "libcosim", "DeburringSystem.ssp")   # docs/hosts.md's run
    assert not isinstance(lc, hostruns.Refused), str(lc)
    assert _failed_expectations(load(cell.PAPER_SCENARIO), lc) == []
    spec = S.read_ssp(dist_system / "DeburringSystem.ssp", tmp_path / "standard")
    assert {c for c in cell.COUPLING_CONNECTIONS if c[2] != "Sensors"} <= set(spec.connections)
    _, path = _cell_ssp(dist_system, tmp_path, 1, round(1e9 * T) * 1e-9)
    with pytest.raises(interop.LibcosimStepError, match=r"Plant 'Plant' failed at t = 7\.67"):
        _libcosim_run(path, 3333333e-9, 1)


def test_libcosim_with_plant_and_process_at_T_over_2_meets_the_paper_expectations(
        dist, tmp_path):
    """The coarsest coupling that keeps the figures (T/2), in libcosim: base step 1666666 ns,
    rounded down so that its communication points lag the sample instants t0 + kT and each
    sample is taken at the start of its step (1666667 ns would run ahead, and make the
    inputs one step older), the trajectory and the controller every T, the cell without
    stamps and input_age = the base step: the whole 12 s meet every [expect] criterion."""
    pytest.importorskip("libcosimpy")
    h = 1666666e-9
    sc, path = _cell_ssp(dist, tmp_path, 2, h, sampled_divisor=1)
    assert _failed_expectations(sc, _libcosim_run(path, h, 2)) == []


def test_the_jacobi_scenario_is_the_paper_scenario_but_for_the_algorithm():
    """scenarios/paper_jacobi.toml differs from paper_simulation.toml only in its name, its
    description and the master's algorithm: the same system file and parameters."""
    a, b = load(cell.PAPER_SCENARIO), load(cell.JACOBI_SCENARIO)
    assert (a.algorithm, b.algorithm) == ("gauss-seidel", "jacobi")
    assert b.system == a.system and b.parameters == a.parameters
    for key in ("stop_time", "start", "summary", "expect", "ablations", "output_divisor",
                "coupling_divisor"):
        assert getattr(b, key) == getattr(a, key), key


@pytest.mark.parametrize("fmu", ["Trajectory", "TrajectoryNative"])
def test_a_step_that_cannot_be_taken_stops_libcosim_with_an_error(dist, tmp_path, fmu):
    """A non-finite input forced in (libcosim's override of dr_t = NaN): the trajectory
    refuses its first step (native: fmi2Error; Python: fmi2Discard, pythonfmu's strongest
    short of fmi2Fatal), libcosim's step() fails and the run stops with the FMU's message."""
    pytest.importorskip("libcosimpy")
    path = dist / "fmus" / f"{fmu}.fmu"
    if not path.exists():
        pytest.skip(f"{fmu}.fmu was not built")
    spec = S.SystemSpec(name="Refused", components=[S.ComponentSpec(
        name="Trajectory", source="resources/Trajectory.fmu")], connections=[],
        macro_step=T, stop_time=0.1)
    ssp = S.write_ssp(spec, {"Trajectory": path}, tmp_path / "refused.ssp")
    h = round(1e9 * T) * 1e-9
    assert len(interop.run_libcosim(ssp, 0.1, h, [("Trajectory", "r_td")])) == 30
    with pytest.raises(interop.LibcosimStepError, match="input dr_t = nan is not finite"):
        interop.run_libcosim(ssp, 0.1, h, [("Trajectory", "r_td")],
                             force=(("Trajectory", "dr_t", math.nan),))


# ------------------------------------------------------------------ ecos

def test_ecos_runs_the_standard_ssp_with_the_paper_expectations(dist_system):
    """DeburringSystem.ssp in ecos (a C++ Jacobi-type host) at the SSP's own step, T (every
    FMU's step size hint: ecos steps each every base step), its ParameterSet applied by
    name: the whole 12 s meet every [expect] criterion of the paper scenario, from ecos's
    own outputs; and they are our master's jacobi run of the same file but for the clocks:
    ecos hands the FMUs communication points accumulated by addition, ours are t0 + k T, and
    the stamps carry those times into the trajectory's input age (about 1e-15 s apart at
    12 s). Over the first 2 s every signal agrees to 1e-10 of its largest magnitude
    (measured 2.6e-11); the closed loop, its adaptive estimates integrating, carries the
    rounding on to 1.05e-9 at 12 s, and the summary figures agree to 1e-7. docs/hosts.md's
    runs."""
    ssp = dist_system / "DeburringSystem.ssp"
    assert ecos.ecos_steps(ssp, T) == ecos.step_size_hints(ssp) == dict.fromkeys(
        cell.COMPONENTS, T)
    res = hostruns.run(dist_system, "ecos", "DeburringSystem.ssp")
    assert not isinstance(res, hostruns.Refused), str(res)
    np.testing.assert_array_equal(res["time"], np.arange(3601) * T)
    assert _failed_expectations(load(cell.PAPER_SCENARIO), res) == []
    ours = hostruns.run(dist_system, "deburr simulate, Jacobi", "DeburringSystem.ssp")
    np.testing.assert_array_equal(ours["time"], res["time"])
    common = [n for n in res.dtype.names if n in ours.dtype.names and n != "time"]
    assert len(common) > 60
    early = res["time"] <= 2.0
    for n in common:
        scale = max(np.max(np.abs(ours[n])), 1e-300)
        assert np.max(np.abs(res[n][early] - ours[n][early])) <= 1e-10 * scale, n
    a, b = hostruns.summary(res), hostruns.summary(ours)
    for key in ("rms_lambda_error", "rms_f_t_error", "rms_r_t_error", "rms_tip_vibration"):
        assert a[key] == pytest.approx(b[key], rel=1e-7), key


def test_ecos_runs_the_fmi3_cell_as_the_fmi2_cell_bit_for_bit(dist_system):
    """dist/fmi3/DeburringSystemNative.ssp (the native twins as FMI 3.0 FMUs) in ecos gives
    every output of dist/DeburringSystemNative.ssp in ecos bit for bit over the whole 12 s:
    the same C sources, driven through FMI 3.0 by another host. docs/hosts.md's runs."""
    if not (dist_system / "fmi3" / "DeburringSystemNative.ssp").exists():
        pytest.skip("the native FMUs were not built (no C compiler)")
    a = hostruns.run(dist_system, "ecos", "DeburringSystemNative.ssp")
    b = hostruns.run(dist_system, "ecos", "fmi3/DeburringSystemNative.ssp")
    assert not isinstance(b, hostruns.Refused), str(b)
    assert a.dtype.names == b.dtype.names and len(a) == len(b) == 3601
    for n in a.dtype.names:
        assert np.array_equal(a[n].view(np.uint64), b[n].view(np.uint64)), n


def test_ecos_applies_the_standard_ssps_parameters(dist_system, tmp_path):
    """DeburringSystem.ssp in ecos: init(parameter_set=PARAMETER_SET) applies every value
    the SSP binds, in every component (K_p = 200, not the FMU's default); with no set named,
    ecos applies none, and a name no component's set carries is an error of the runner."""
    from fmus.controller.params import ControllerParams
    ssp = dist_system / "DeburringSystem.ssp"
    spec = S.read_ssp(ssp, tmp_path / "std")
    bound = tuple((c.name, k) for c in spec.components for k in c.parameters)
    assert len({c for c, _ in bound}) == 4
    res = ecos.run_ecos(ssp, 0.1, also=bound)
    for c, k in bound:
        assert res[f"{c}.{k}"][0] == spec.component(c).parameters[k], (c, k)
    assert res["Controller.K_p"][0] == 200.0 != ControllerParams().K_p
    plain = ecos.run_ecos(ssp, 0.1, parameter_set=None, also=(("Controller", "K_p"),))
    assert plain["Controller.K_p"][0] == ControllerParams().K_p
    with pytest.raises(ecos.EcosError, match=r"applied the ParameterSet 'Controller-parameters'"
                                             r" .* to 0 of the 4 components"):
        ecos.run_ecos(ssp, 0.1, parameter_set="Controller-parameters")


def test_ecos_runner_refuses_a_base_step_that_changes_an_fmus_step(dist_system):
    """ecos steps an FMU every ceil(hint / base step) base steps: one ulp below T doubles
    every FMU's step, which the runner refuses before ecos runs."""
    ssp = dist_system / "DeburringSystem.ssp"
    h = math.nextafter(T, 0.0)
    assert ecos.ecos_steps(ssp, h) == dict.fromkeys(cell.COMPONENTS, 2 * h)
    with pytest.raises(ecos.EcosError, match=r"ecos steps Plant every .* not at its step size "
                                             r"hint 0\.0033333333333333335 s"):
        ecos.run_ecos(ssp, 0.1, base_step=h)


def test_the_system_fmus_refusal_reaches_ecos(dist_system, tmp_path):
    """DeburringSystem.fmu as the one component of an SSP binding Controller.lambda_d = -1:
    ecos instantiates with logging off, and still logs the FMU's error, which stops the
    runner with the FMU's words."""
    spec = S.SystemSpec(name="Cell", components=[S.ComponentSpec(
        name="Cell", source="resources/DeburringSystem.fmu",
        parameters={"Controller.lambda_d": -1.0})], connections=[], macro_step=T,
        stop_time=0.1)
    path = S.write_ssp(spec, {"Cell": dist_system / "DeburringSystem.fmu"}, tmp_path / "c.ssp")
    with pytest.raises(ecos.EcosError, match=r"fmi2Error deburr: error: Controller\.lambda_d: "
                                             r"parameter lambda_d = -1\.0 N is out of range"):
        ecos.run_ecos(path, 0.1)
