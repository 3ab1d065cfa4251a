"""SensorsNative against the Python Sensors FMU.

* The interface: the Python FMU's variables, value references, starts, units, descriptions.
* The noise: noise.c (compiled alone) draws numpy's numbers bit for bit:
  ``numpy.random.default_rng([seed, k]).standard_normal(n)`` for seeds and sample indices of
  one, two and more 32-bit words, and along a stream long enough to take the ziggurat's
  wedges and its tail.
* The calibration G (read through the FMU's own outputs) is the Python setup's to rounding:
  within 1e-14 of each link's largest entry (the shared modes' quadrature, readme).
* Given that calibration, the FMU is the Python slave bit for bit: every output of every
  sample, read before and after each step, over random communication steps (fractions and
  multiples of T, zero steps) from a start time off zero, on seven parameter sets.
* Against the Python FMU as built: the encoders, the joint rates and the forces bit for
  bit, the modal coordinates and rates within 1e-13 of each one's largest magnitude.
* The same refusals in the same words: invalid parameters, a step that cannot be taken,
  force signals older than their sample (``stamped``), an angle no encoder count can hold.
"""
from __future__ import annotations

import ctypes
import math
import subprocess
from unittest import mock

import numpy as np
import pytest
from fmpy import read_model_description

import sensors_native_drive as sd
from fmus.sensors import model
from orchestration.build import native
from orchestration.validate import interface

#: the ziggurat's tail starts at r (numpy's ziggurat_nor_r)
ZIGGURAT_R = 3.6541528853610087963519472518
PARAMS = [{}, {"seed": 3, "f_c_modal": 25.0, "f_c_joint": 60.0},
          {"seed": 2**40 + 7, "sigma_eps": 1e-6, "sigma_force": 0.05},
          {"noise": 0, "offset_lambda": 0.1, "offset_f_t": -0.02},
          {"quantization": 0, "force_filter": 0},
          {"x_g_1": 0.05, "x_g_4": 0.55, "l2": 0.7, "m_p": 0.8, "EI1": 200.0},
          {"T": 0.002, "counts_per_rev": 100.0, "decoding": 1.0, "gear_2": 7.0}]


@pytest.fixture(scope="module")
def c_fmu(dist):
    fmu = dist / "fmus" / "SensorsNative.fmu"
    if not fmu.exists():
        pytest.skip("SensorsNative.fmu was not built (no C compiler)")
    return fmu


@pytest.fixture(scope="module")
def py_fmu(dist):
    return dist / "fmus" / "Sensors.fmu"


@pytest.fixture(scope="module")
def noise_lib(tmp_path_factory):
    """fmus/sensors/native/noise.c alone, with the FMU's flags, its functions visible."""
    cc = native.find_c_compiler()
    if cc is None:
        pytest.skip("no C compiler")
    so = tmp_path_factory.mktemp("noise") / "noise.so"
    cmd = [*cc, *native.NATIVE_CFLAGS, "-fvisibility=default", "-I", str(native.SHARED),
           "-I", str(native.role_folder("sensors")),
           str(native.source_path("sensors", "noise.c")), "-o", str(so), "-lm"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    lib = ctypes.CDLL(str(so))
    lib.noise_normals.argtypes = [ctypes.c_double, ctypes.c_longlong, ctypes.c_int,
                                  ctypes.POINTER(ctypes.c_double)]
    lib.noise_normals.restype = None
    return lib


def test_the_interface_is_the_python_fmus(c_fmu, py_fmu):
    """The same variables, starts, units (deburr check-interface --starts), and the same value
    references and descriptions."""
    assert interface.compare(py_fmu, c_fmu, starts=True) == []
    a, b = (read_model_description(str(f)) for f in (py_fmu, c_fmu))
    assert [(v.name, v.valueReference, v.description) for v in a.modelVariables] == \
        [(v.name, v.valueReference, v.description) for v in b.modelVariables]


def _normals(lib, seed, k, n):
    z = np.zeros(n)
    lib.noise_normals(float(seed), k, n, z.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
    return z


@pytest.mark.parametrize("seed", [0, 1, 7, 2**32 - 1, 2**32, 2**40 + 3, 2**53, 10**20, 2.0**100,
                                  1.7e308])
def test_the_noise_is_numpys_bit_for_bit(noise_lib, seed):
    for k in (0, 1, 2, 3599, 2**32 - 1, 2**32, 2**62):
        want = np.random.default_rng([int(seed), k]).standard_normal(model.N_NOISE)
        assert (sd.bits(_normals(noise_lib, seed, k, model.N_NOISE)) == sd.bits(want)).all(), k


def test_a_long_stream_takes_the_wedges_and_the_tail_as_numpy(noise_lib):
    n = 300_000
    z = _normals(noise_lib, 5, 11, n)
    assert (sd.bits(z) == sd.bits(np.random.default_rng([5, 11]).standard_normal(n))).all()
    assert np.sum(np.abs(z) > ZIGGURAT_R) > 20        # ~2.6e-4 of the draws: the tail


@pytest.mark.parametrize("params", PARAMS[:1] + PARAMS[5:])
def test_the_calibration_is_the_python_setups_to_rounding(c_fmu, params):
    G = sd.calibration(c_fmu, params)
    Gp = model.setup(model.SensorsParams(**params)).G
    for i in range(2):
        scale = max(abs(v) for row in Gp[i] for v in row)
        np.testing.assert_allclose(G[i], Gp[i], rtol=0, atol=1e-14 * scale)


@pytest.mark.parametrize("case", range(len(PARAMS)))
def test_on_its_calibration_the_fmu_is_the_python_slave_bit_for_bit(c_fmu, case):
    params = PARAMS[case]
    rng = np.random.default_rng(40 + case)
    u, steps = sd.random_table(rng, 300), sd.random_steps(rng, 300)
    y_c = sd.drive(sd.FmuDrive(c_fmu), u, steps, params, t0=0.25)
    G, setup = sd.calibration(c_fmu, params), model.setup
    with mock.patch.object(model, "setup", lambda rec: setup(rec)._replace(G=G)):
        y_py = sd.drive(sd.SlaveDrive(), u, steps, params, t0=0.25)
    assert y_c.shape == (2 * len(u) + 1, len(sd.OUTPUTS)) and np.isfinite(y_c).all()
    assert (sd.bits(y_c) == sd.bits(y_py)).all()


@pytest.mark.parametrize("case", [0, 1, 4])
def test_against_the_python_fmu(c_fmu, py_fmu, case):
    params = PARAMS[case]
    rng = np.random.default_rng(60 + case)
    u, steps = sd.random_table(rng, 300), sd.random_steps(rng, 300)
    y_c = sd.drive(sd.FmuDrive(c_fmu), u, steps, params)
    y_py = sd.drive(sd.FmuDrive(py_fmu), u, steps, params)
    for j, name in enumerate(sd.OUTPUTS):
        if name.startswith(("q_f", "dq_f")):
            scale = np.max(np.abs(y_py[:, j]))
            np.testing.assert_allclose(y_c[:, j], y_py[:, j], rtol=0, atol=1e-13 * scale,
                                       err_msg=name)
        else:
            assert (sd.bits(y_c[:, j]) == sd.bits(y_py[:, j])).all(), name
    q_r = y_c[:, sd.OUTPUTS.index("q_r[1]")]
    if params.get("quantization", 1):        # the encoder's counts, many of them
        assert len(np.unique(np.round(q_r / (2 * np.pi / 256000.0)))) > 50


def _errors(fmu, params=None, h=sd.T, inputs=None, t0=0.0):
    """The errors the FMU logs (their texts) when it starts at t0 with the parameters, its
    outputs read, and takes one step of h (``inputs`` set before it); and whether the step
    was taken."""
    d = sd.FmuDrive(fmu)
    taken = None
    try:
        d.begin(t0, params)
        for call in (d.outputs, d.exit_init):
            try:
                call()
            except Exception:  # noqa: BLE001 - an error status: its message is the result
                pass
        if inputs:
            d.s.setReal([d.vr[k] for k in inputs], [float(v) for v in inputs.values()])
        taken = d.step(t0, h)
    finally:
        d.close()
    return [m for _, status, m in d.s.log.messages if status >= 3], taken


@pytest.mark.parametrize("bad", [
    {"noise": 2}, {"noise": 0.5}, {"quantization": 0.25}, {"T": 0.0}, {"sigma_eps": -1e-6},
    {"seed": 1.5}, {"seed": -1.0}, {"f_c_force": float("nan")}, {"x_g_2": 0.7},
    {"x_g_4": 0.61}, {"thick2": 0.6}, {"EI2": float("inf")}, {"counts_per_rev": 0.5},
    {"x_g_1": 0.2, "x_g_2": 0.2 + 1e-7}, {"x_g_3": 0.3, "x_g_4": 0.3},
    {"offset_lambda": float("inf")},
])
def test_invalid_parameters_give_the_python_message(c_fmu, py_fmu, bad):
    msgs = {f.stem: _errors(f, bad)[0] for f in (py_fmu, c_fmu)}
    said = msgs["Sensors"][0].split("invalid parameters: ")[1]
    assert msgs["SensorsNative"][0] == f"SensorsNative 'drive': invalid parameters: {said}"


@pytest.mark.parametrize("h, inputs, params", [
    (-sd.T / 2, None, None), (float("nan"), None, None), (float("inf"), None, {"stamped": 1}),
    (sd.T, {"eps[3]": float("nan")}, None), (sd.T, {"f_t_true": float("-inf")}, {"stamped": 1}),
    (sd.T, {"t_s": -sd.T}, {"stamped": 1}),     # the sample at 0: force signals of t = -T
    (2 * sd.T, {"t_s": -1.0}, {"stamped": 1}),
    (1e6, None, None), (1e6, None, {"stamped": 1}),     # more than 10000 samples
    (1e300, None, None), (1e300, None, {"stamped": 1}),  # more than 2**53 periods
])
def test_refused_steps_give_the_python_message(c_fmu, py_fmu, h, inputs, params):
    """Neither takes the step, and both say why in the same words (the native FMU with
    fmi2Error, the Python FMU with fmi2Discard: pythonfmu 0.7.0 has no fmi2Error for a
    step). An infinite step with the stamp checked is refused, not followed to no end."""
    (py, py_taken), (c, c_taken) = (_errors(f, params, h, inputs) for f in (py_fmu, c_fmu))
    assert py_taken is False and c_taken is False
    assert len(py) == 1
    # a step of size <= 0 or not finite: the FMI layer's words, else the model's StepError
    layer = not (h > 0 and math.isfinite(h))
    assert (": the step size must be > 0" in py[0] or "must be finite" in py[0]) if layer \
        else "StepError: " in py[0]
    assert c == [py[0].replace("Sensors '", "SensorsNative '", 1)]


def test_stamps_of_the_samples_own_instant_are_taken(c_fmu, py_fmu):
    """stamped = 1 with the force signals stamped at each step's start (a Gauss-Seidel
    host): the same outputs as without the check."""
    rng = np.random.default_rng(3)
    u, steps = sd.random_table(rng, 100), np.full(100, sd.T)
    a = sd.drive(sd.FmuDrive(c_fmu), u, steps, {"stamped": 1})
    b = sd.drive(sd.FmuDrive(c_fmu), u, steps)
    assert np.isfinite(a).all() and (sd.bits(a) == sd.bits(b)).all()


def test_an_angle_beyond_every_count_is_refused(c_fmu, py_fmu):
    """q_r_true / (2 pi / counts) beyond the doubles: Python's round raises OverflowError,
    and the native FMU says the same when the outputs are read; neither gives outputs."""
    said = {}
    for fmu, ident in ((py_fmu, "Sensors"), (c_fmu, "SensorsNative")):
        d = sd.FmuDrive(fmu)
        try:
            d.begin(0.0, None)
            d.set_inputs([0.0] * 4 + [1e305, 1.5, 1.0, 0.2, 0.0])
            try:
                said[ident] = d.outputs()
            except Exception:  # noqa: BLE001 - refused: the failure logged
                said[ident] = None
        finally:
            d.close()
        assert [m for _, s, m in d.s.log.messages if s >= 3][0] == \
            f"{ident} 'drive': OverflowError: cannot convert float infinity to integer"
    assert said == {"Sensors": None, "SensorsNative": None}      # both refuse the read
