"""The plant as Model Exchange (dist/fmus/PlantNativeME.fmu, FMI 2.0; dist/fmi3/
PlantNativeME.fmu, FMI 3.0). Stepped by an RK4 of the test's own with the co-simulation
plant's substeps (ceil(h / h_max) of h / n_sub, the inputs held), it gives the co-simulation
plant's outputs bit for bit: fmus/plant/native/model.c's plant_rk4_drives evaluates the same
derivative function (plant_drive_dynamics with the saturated torque and the held force) at
the same stage states, combined in the same order (but tau_applied before the first step).
fmpy's CVode on it agrees with the co-simulation plant to the error of the plant's own
fixed-step RK4."""
from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from twin_drive import bits, rk4, run

import plant_drive
from orchestration.build import native_md

T = 1.0 / 300.0
H_MAX = 1e-3                    # the plant's default substep: 4 substeps per T
ME = ("fmus/PlantNativeME.fmu", "fmi3/PlantNativeME.fmu")


@pytest.fixture(scope="module")
def built(dist):
    if not (dist / "fmus" / "PlantNativeME.fmu").exists():
        pytest.skip("the native FMUs were not built (no C compiler)")
    return dist


@pytest.mark.parametrize("name", ME)
def test_the_states_are_the_outputs_q_and_dq(built, name):
    md = read_model_description(str(built / name))
    states = [d.variable.derivative.name for d in md.derivatives]
    assert states == list(native_md.EXCHANGE["plant"].states)
    assert {v.name for v in md.modelVariables} >= {"tau[1]", "F_tip[2]", "energy", "t_x"}
    assert not {"t_s", "dF_dx[1]", "h_max"} & {v.name for v in md.modelVariables}


@pytest.mark.parametrize("name", ME)
def test_rk4_on_the_me_plant_is_the_cs_plant_bit_for_bit(built, name):
    u = plant_drive.random_table(np.random.default_rng(7), 100)
    outs, cs = run(built / "fmus" / "PlantNative.fmu", plant_drive.INPUTS, u, T)
    me = rk4(built / name, plant_drive.INPUTS, u, T, H_MAX, outs)
    assert np.isfinite(cs).all() and np.abs(cs[-1, :12]).max() > 1e-3   # it moved
    # tau_applied before the first step: the co-simulation plant's is the torque held over
    # the last step (none yet: 0), the continuous-time plant's the torque applied now
    held = [i for i, n in enumerate(outs) if n.startswith("tau_applied")]
    assert (me[0, held] == u[0, :2]).all() and (cs[0, held] == 0.0).all()
    me[0, held] = cs[0, held]
    assert (bits(me) == bits(cs)).all()


@pytest.mark.parametrize("name", ME)
def test_cvode_agrees_with_the_cs_plant(built, name):
    """At the defaults (the start pose's torques held, no tip force) over 0.5 s: CVode at a
    relative tolerance of 1e-10 against the co-simulation plant's RK4 at h_max = 1 ms.

    The difference is the plant's own fixed-step RK4 error: measured 2.2e-3 of the range of
    the fastest modal coordinate q_f[4] (its amplitude is 5e-7), 13 times less at h_max =
    0.1 ms (then CVode's own absolute tolerance, 1.6e-4 of that range); 2.7e-10 m and rad on
    the joint angles and the tip. Bounds: 5e-3 of each output's range, 1e-9 on the angles
    and the tip position."""
    stop = 0.5
    cs = simulate_fmu(str(built / "fmus" / "PlantNative.fmu"), stop_time=stop, step_size=T,
                      output_interval=T)
    me = simulate_fmu(str(built / name), fmi_type="ModelExchange", solver="CVode",
                      stop_time=stop, step_size=T, output_interval=T, relative_tolerance=1e-10)
    assert len(me) == len(cs)
    assert np.allclose(me["time"], cs["time"], rtol=0, atol=1e-12)
    for n in plant_drive.OUTPUTS:
        scale = max(np.abs(cs[n]).max(), 1e-12)
        assert np.abs(me[n] - cs[n]).max() <= 5e-3 * scale, n
    for n in ("q_r[1]", "q_r[2]", "x_tip[1]", "x_tip[2]"):
        assert np.abs(me[n] - cs[n]).max() <= 1e-9, n
