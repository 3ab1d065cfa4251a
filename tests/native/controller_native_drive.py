"""Drive a controller FMU (Python or native) with fmpy through an input table, random input
tables, and the C law of the controller (fmus/controller/native/law.c) as a library:
compiled with the FMU's flags and tests/native/controller_law_hook.c, called through ctypes
on the Python design's constants, flattened here in the order of law.h's structs."""
from __future__ import annotations

import ctypes
import subprocess
from pathlib import Path

import numpy as np

import native_drive
from fmus.controller import kinematics, law
from fmus.controller.constants import ScalarConstants
from orchestration.build import native

HERE = Path(__file__).resolve().parent
FOLDER = native.role_folder("controller")

N_STATE, N_IN, N_OUT = 21, 17, 28
#: the FMU's SourceFiles but the FMI layer (the role's, then the shared ones)
C_FILES = ("model.c", "design.c", "arm.c", "law.c", "linalg.c", "eigen.c", "twolink.c",
           "contour.c", "params.c")
#: what hook_design writes: name -> shape, in order
DESIGN_LAYOUT = (("theta0", (6,)), ("calc", (5,)), ("max_real_nominal", ()),
                 ("q_design", (2,)), ("A0", (8, 8)), ("B0", (8, 2)), ("S", (10, 10)),
                 ("F", (2, 8)), ("G", (2, 2)), ("Ad", (2, 2)), ("Bd", (2, 8)), ("law", (147,)))


def flatten(fc: ScalarConstants) -> np.ndarray:
    """The design's law constants (ScalarConstants, the nominal arm's scalar.Constants) in
    the order of LawConstants (law.h)."""
    a = fc.arm.scalar
    e = fc.edge
    v = [*a.kinematics, *a.inertia, *a.gravity, *a.mass,
         fc.l1, fc.l2, fc.phi11, fc.phi12, fc.phi21, fc.phi22, fc.dphi11, fc.dphi12,
         e.kind, e.L, e.c1, e.c2, e.R, fc.K_r, fc.K_p, fc.lambda_d, fc.K_dn, fc.v_reg,
         int(fc.fast_on), int(fc.deflected), fc.g]
    for m in (fc.Kf, fc.Ad, fc.Bd, fc.Si1, fc.Si2):
        v += [x for row in m for x in row]
    v += [fc.a1, fc.b1, fc.a2, fc.b2, int(fc.delayed)]
    assert len(v) == 147
    return np.array(v, float)


def compile_hook(cc: list[str], where: Path) -> ctypes.CDLL:
    so = where / "controller_law_hook.so"
    cmd = [*cc, *native.NATIVE_CFLAGS, "-fvisibility=default", "-I", str(FOLDER),
           "-I", str(native.SHARED), *[str(native.source_path("controller", f)) for f in C_FILES],
           str(HERE / "controller_law_hook.c"), "-o", str(so), "-lm"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    lib = ctypes.CDLL(str(so))
    dp = ctypes.POINTER(ctypes.c_double)
    lib.hook_law.argtypes = [dp] * 5
    lib.hook_law.restype = ctypes.c_int
    lib.hook_mass_and_bias.argtypes = [dp] * 4
    lib.hook_design.argtypes = [dp, dp, ctypes.c_char_p, ctypes.c_int]
    lib.hook_design.restype = ctypes.c_int
    return lib


def _ptr(a: np.ndarray):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


def c_design(lib: ctypes.CDLL, p: dict[str, float]) -> dict | str:
    """The C design of the parameters ``p`` (every parameter of the record, by name, in
    value-reference order; the String ``edge``, a contour's table, is not among the hook's
    numbers): the arrays of DESIGN_LAYOUT, or the C message if it refuses."""
    vec = np.ascontiguousarray([v for v in p.values() if not isinstance(v, str)], float)
    out = np.zeros(sum(int(np.prod(s)) for _, s in DESIGN_LAYOUT))
    msg = ctypes.create_string_buffer(1024)
    if lib.hook_design(_ptr(vec), _ptr(out), msg, len(msg)):
        return msg.value.decode()
    res, j = {}, 0
    for name, shape in DESIGN_LAYOUT:
        n = int(np.prod(shape))
        res[name] = out[j:j + n].reshape(shape) if shape else float(out[j])
        j += n
    return res


class CLaw:
    """ctl_law on one design's constants: ``step(x, u) -> (xn, y) | int``."""

    def __init__(self, lib: ctypes.CDLL, fc: ScalarConstants):
        self.lib = lib
        self.flat = np.ascontiguousarray(flatten(fc))

    def step(self, x, u):
        x = np.ascontiguousarray(x, float)
        u = np.ascontiguousarray(u, float)
        xn, y = np.zeros(N_STATE), np.zeros(N_OUT)
        rc = self.lib.hook_law(_ptr(self.flat), _ptr(x), _ptr(u), _ptr(xn), _ptr(y))
        return rc if rc else (xn, y)

    def mass_and_bias(self, q, dq):
        q = np.ascontiguousarray(q, float)
        dq = np.ascontiguousarray(dq, float)
        mh = np.zeros(27)
        self.lib.hook_mass_and_bias(_ptr(self.flat), _ptr(q), _ptr(dq), _ptr(mh))
        return mh


#: the controller's inputs and outputs element by element (fmus/controller/law.py)
INPUTS = tuple(f"{n}[{i}]" if size else n for n, size, _, _ in law.INPUTS
               for i in range(1, (size or 1) + 1))
OUTPUTS = tuple(f"{n}[{i}]" if size else n for n, size, _, _ in law.OUTPUTS
                for i in range(1, (size or 1) + 1))
CALCULATED = ("lyapunov_margin", "model_variation", "margin_ratio", "max_real_eig",
              "max_spectral_radius")
T = 1.0 / 300.0


def drive(fmu, u: np.ndarray, params: dict | None = None, t0: float = 0.0,
          times: np.ndarray | None = None, h: float | None = None,
          strings: dict | None = None):
    """Start at ``times[0]`` with the inputs ``u[0]``, then per row k: set ``u[k]``, read the
    outputs (the torque a host sees at that communication point), step from ``times[k]`` by
    h (if given, else to ``times[k + 1]``). Without times: the grid t0 + k T, steps of T
    (the parameter T if given). Returns (the calculated parameters, the outputs read before
    each step: len(u) rows)."""
    if times is None:
        h = float((params or {}).get("T", T))
        times = t0 + np.arange(len(u) + 1) * h
    return native_drive.drive(fmu, u, times[:len(u) + 1], INPUTS, OUTPUTS, params=params,
                              h=h, initial=None, before=True, after=False, extra=CALCULATED,
                              strings=strings)


def random_inputs(rng: np.random.Generator, n: int, l1: float = 0.6, l2: float = 0.6,
                  x1: float = 0.85, near=None) -> np.ndarray:
    """n rows of the 17 inputs: the tool near the edge x1 (rigid inverse kinematics), or near
    the point ``near(rng)`` gives, joint rates, deflections and their rates of the size a run
    shows, contact and cutting forces, and a desired trajectory along the edge."""
    rows = []
    for _ in range(n):
        x = near(rng) if near else [x1 + rng.normal(0.0, 0.01), rng.uniform(-0.1, 0.1)]
        q = kinematics.inverse_kinematics(l1, l2, x)
        rows.append([*q, *rng.normal(0.0, 0.5, 2), *rng.normal(0.0, 0.01, 4),
                     *rng.normal(0.0, 0.3, 4), rng.uniform(0.0, 4.0), rng.uniform(0.0, 2.0),
                     rng.uniform(-0.1, 0.1), rng.normal(0.0, 0.02), rng.normal(0.0, 0.1)])
    return np.array(rows)
