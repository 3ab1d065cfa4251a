"""The built Sensors FMU: fmpy's validator finds no problem; run by fmpy it gives the
model's samples (model.step_flat) bit for bit, the same numbers on a rerun with one seed and
others with another; a bad parameter is refused with the model's words."""
from __future__ import annotations

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from fmus.sensors import model

T = 1.0 / 300.0
START = {"eps[1]": 2e-5, "eps[2]": -1e-5, "eps[3]": 3e-6, "eps[4]": 1e-6, "q_r_true[1]": -0.7,
         "q_r_true[2]": 1.6, "lambda_true": 1.0, "f_t_true": 0.2}


@pytest.fixture(scope="module")
def fmu(dist):
    return dist / "fmus" / "Sensors.fmu"


def _run(fmu, **params):
    return simulate_fmu(str(fmu), stop_time=0.1, step_size=T, output_interval=T,
                        start_values={**START, **params})


def test_fmpy_validate_reports_no_problem(fmu):
    assert validate_fmu(str(fmu)) == []


def test_runs_are_the_model_and_seeded(fmu):
    a, b, c = _run(fmu, seed=2), _run(fmu, seed=2), _run(fmu, seed=9)
    names = [n for n in a.dtype.names if n != "time"]
    for n in names:
        np.testing.assert_array_equal(a[n], b[n])
    assert np.any(a["lambda"] != c["lambda"]) and np.any(a["q_f[1]"] != c["q_f[1]"])
    s = model.setup(model.SensorsParams(seed=2))
    st = model.initial_state()
    uv = [START[n] for n in ("eps[1]", "eps[2]", "eps[3]", "eps[4]", "q_r_true[1]",
                             "q_r_true[2]", "lambda_true", "f_t_true")]
    out = [f"{n}[{i + 1}]" if size else n for n, size, _, _ in model.OUTPUTS
           for i in range(size or 1)]
    # row 0: sample 0 read at initialization; row k + 1: sample k, held after the step
    # that took it (fmpy sets no input between steps here)
    for k in range(len(a) - 1):
        st, y = model.step_flat(s, st, uv)
        assert [a[n][k + 1] for n in out] == y, k
        if k == 0:
            assert [a[n][0] for n in out] == y


def test_a_bad_parameter_is_refused(fmu):
    """fmi2ExitInitializationMode refuses it (fmpy raises), the cause in the FMU's message."""
    msgs = []
    with pytest.raises(FMICallException, match="fmi2ExitInitializationMode"):
        simulate_fmu(str(fmu), stop_time=0.02, step_size=T, debug_logging=True,
                     start_values={"x_g_1": 0.2, "x_g_2": 0.2},
                     logger=lambda *a: msgs.append(a[-1].decode()))
    assert ("Sensors 'Sensors': invalid parameters: the gauges x_g_1 = 0.2 m and x_g_2 = 0.2 m "
            "cannot tell link 1's two modes apart") in msgs[0]


def test_stamped_refuses_force_signals_older_than_the_sample(fmu):
    """With stamped = 1 samples whose force signals are stamped at their own instant (what a
    Gauss-Seidel host gives) are taken, and the outputs equal those without the check;
    signals one exchange older (a Jacobi-type host) stop the run at the second sample with
    the cause in the FMU's message, whatever loggingOn says."""
    said = []

    def logger(component, instance, status, category, message):
        said.append(message.decode())

    def run(stamped, lag):
        t = np.arange(31) * T
        signal = np.array(list(zip(t, np.maximum(t - lag, 0.0))),
                          dtype=[("time", float), ("t_s", float)])
        return simulate_fmu(str(fmu), stop_time=0.1, step_size=T, output_interval=T,
                            start_values={**START, "stamped": stamped}, input=signal,
                            logger=logger,      # loggingOn false: errors still arrive
                            output=["lambda", "q_r[1]", "dq_f[1]"])

    base = run(0, T)
    assert len(base) == 31 and not [m for m in said if "failed" in m]
    same = run(1, 0.0)
    assert all(np.array_equal(same[n], base[n]) for n in base.dtype.names)
    assert not [m for m in said if "failed" in m]
    res = run(1, T)
    assert res["time"][-1] < 2.5 * T          # fmpy ends the run at the refused step
    assert any("describe the tool at t_s = 0.0 s" in m and "a Jacobi-type host" in m
               and "the standard DeburringSystem.ssp in this host" in m for m in said), said
