"""The C twins under gravity: ControllerNative's law (the static sag, the gravity term at the
measured deflections, the held gravity moments, z_bar at the sagged slow point) bit for bit
with the Python law; its design's refusal of an arm without static sag in Python's words;
PlantNative starting at the same static sag as the Python plant (its arm is built to
rounding, so to 1e-12), and refusing a buckling arm with the Python plant's words."""
from __future__ import annotations

import dataclasses
import shutil

import controller_native_drive as cd
import numpy as np
import plant_drive as pd
import pytest
from fmpy import extract, read_model_description
from native_drive import slave
from test_controller_native import lib  # noqa: F401 - the fixture: the compiled law hook

from fmus.controller import model as ctl
from fmus.controller.law import NoStaticSag
from fmus.plant import model as arm_model
from fmus.plant import statics
from orchestration.build import systemfiles as system
from orchestration.scenario.scenario import load
from orchestration.simulate import run
from orchestration.ssp import cell
from orchestration.ssp.cell import SCENARIOS

VERTICAL = dict(nom_gravity=1, K_r=20.0, K_p=200.0)
SOFT = dict(EI1=287.08333333333337 / 100, EI2=117.58933333333334 / 100)


def _inputs_near_rest(d, rng, n):
    """Rows of the 17 inputs near the arm at rest on the edge: the static sag plus the
    deflections, rates, forces and trajectory of a run."""
    arm = d.arm
    rows = []
    for q_r in ctl.workspace_configurations(d.p, n=n):
        q_r = q_r + rng.normal(0.0, 0.01, 2)
        s = statics.sag(arm, q_r)
        rows.append([*q_r, *rng.normal(0.0, 0.3, 2), *(s + rng.normal(0.0, 1e-3, 4)),
                     *rng.normal(0.0, 0.1, 4), rng.uniform(0.0, 4.0), rng.uniform(0.0, 2.0),
                     rng.uniform(-0.1, 0.1), rng.normal(0.0, 0.02), rng.normal(0.0, 0.1)])
    return rows


@pytest.mark.parametrize("params", [VERTICAL, {**VERTICAL, "deflected_kinematics": 0},
                                    {**VERTICAL, "fast_enabled": 0, "lambda_d": 0.0}],
                         ids=str)
def test_gravity_law_bit_for_bit(lib, params):
    d = ctl.design(ctl.ControllerParams(**params))
    c = cd.CLaw(lib, d.scalar)
    rng = np.random.default_rng(11)
    x = ctl.initial_state(d).tolist()
    for row in _inputs_near_rest(d, rng, 40):
        xn, y = ctl.step_flat(x, row, d)
        got = c.step(x, row)
        np.testing.assert_array_equal(got[0], xn)
        np.testing.assert_array_equal(got[1], y)
        assert xn[5:7] == tuple(x[5:7]) and xn[11:13] == tuple(x[11:13])  # p5, p6 held
        x = list(xn)


def test_no_static_sag_in_the_law_is_refused_by_both(lib):
    """A nominal arm without static sag swapped into the law's constants: Python raises
    NoStaticSag, C returns its code (the FMU's message is the Python one)."""
    d = ctl.design(ctl.ControllerParams(**VERTICAL))
    soft = arm_model.build(dataclasses.replace(arm_model.LAB_ARM, gravity=1, **SOFT))
    fc = d.scalar._replace(arm=soft, Kf=tuple(map(tuple, np.asarray(soft.K)[2:, 2:].tolist())))
    row = _inputs_near_rest(d, np.random.default_rng(3), 3)[1]
    x = ctl.initial_state(d).tolist()
    with pytest.raises(NoStaticSag):
        ctl.step_flat(x, row, dataclasses.replace(d, scalar=fc))
    assert cd.CLaw(lib, fc).step(x, row) == 3


def test_design_refuses_an_arm_without_static_sag_with_pythons_words(lib):
    p = {**dataclasses.asdict(ctl.ControllerParams()), "nom_gravity": 1,
         **{f"nom_{k}": v for k, v in SOFT.items()}}
    with pytest.raises(ValueError) as e:
        ctl.design(ctl.ControllerParams(**p))
    assert "no static sag" in str(e.value)
    assert cd.c_design(lib, p) == str(e.value)


@pytest.fixture(scope="module")
def plants(dist):
    fmus = {f: dist / "fmus" / f"{f}.fmu" for f in ("Plant", "PlantNative")}
    if not fmus["PlantNative"].exists():
        pytest.skip("PlantNative.fmu was not built (no C compiler)")
    return fmus


def test_plants_start_at_the_same_static_sag(plants):
    q_r0 = (-0.873, 1.558)
    params = {"gravity": 1, "q_r0_1": q_r0[0], "q_r0_2": q_r0[1]}
    u = np.zeros((2, 4))
    out = {k: pd.drive(f, u, [0.0, pd.T], params)[1][0] for k, f in plants.items()}
    arm = arm_model.build(dataclasses.replace(arm_model.LAB_ARM, gravity=1))
    s = statics.sag(arm, q_r0)
    q_f = [pd.OUTPUTS.index(f"q_f[{i}]") for i in range(1, 5)]
    np.testing.assert_array_equal(out["Plant"][q_f], s)
    np.testing.assert_allclose(out["PlantNative"][q_f], s, rtol=1e-12, atol=0)
    assert np.all(out["PlantNative"][2:4] == 0.0)             # at rest


def _init_errors(fmu, params) -> list[str]:
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = slave(fmu, extract(str(fmu)), "bad")
    s.setupExperiment(startTime=0.0)
    s.setReal([vr[k] for k in params], [float(v) for v in params.values()])
    s.enterInitializationMode()
    try:
        s.exitInitializationMode()
    except Exception:  # noqa: BLE001 - the FMU's fmi2Error
        pass
    s.freeInstance()
    return [m for inst, status, m in s.log.messages if inst == "bad" and status >= 3]


def test_plants_refuse_a_buckling_arm_with_the_same_words(plants):
    params = {"gravity": 1, "q_r0_1": -0.873, "q_r0_2": 1.558, **SOFT}
    msgs = {k: _init_errors(f, params)[0] for k, f in plants.items()}
    assert "has no static sag under gravity" in msgs["Plant"]
    assert msgs["Plant"].split("invalid parameters: ")[1] == \
        msgs["PlantNative"].split("invalid parameters: ")[1]


def test_the_c_twins_hold_the_vertical_arm_as_the_python_cell(dist, plants, tmp_path):
    """paper_vertical (its first 3 s) with ControllerNative and PlantNative in their roles:
    every recorded signal as in the Python cell to 1e-9 of its largest magnitude (the C
    designs and arms are built to rounding; seen: 6e-11 over 12 s)."""
    c_fmu = dist / "fmus" / "ControllerNative.fmu"
    if not c_fmu.exists():
        pytest.skip("ControllerNative.fmu was not built (no C compiler)")
    shutil.copytree(dist / "fmus", tmp_path / "fmus")
    sc = dataclasses.replace(load(SCENARIOS / "paper_vertical.toml"), stop_time=3.0)
    results = {}
    for name, roles in (("py", {}), ("c", {"Controller": c_fmu.name,
                                           "Plant": plants["PlantNative"].name})):
        ssp = system.build_ssp(tmp_path, components={**cell.COMPONENTS, **roles},
                               name=f"Vertical_{name}")
        rec, _, _ = run.run_one(sc, ssp, tmp_path / f"{name}.csv")
        results[name] = rec.result()
    got, ref = results["c"], results["py"]
    assert got.dtype.names == ref.dtype.names
    for n in ref.dtype.names:
        scale = np.max(np.abs(ref[n]))
        assert np.max(np.abs(got[n] - ref[n])) <= 1e-9 * scale, n
    assert np.max(ref["Plant.tip_deflection[2]"]) < -0.013              # sagged throughout
