"""The C law of the controller (fmus/controller/native/law.c) as a library for the tests:
compiled with the FMU's flags and tests/native/controller_law_hook.c, called through ctypes
on the Python design's constants, flattened here in the order of law.h's structs."""
from __future__ import annotations

import ctypes
import subprocess
from pathlib import Path

import numpy as np

from fmus.controller import fast
from orchestration import native

HERE = Path(__file__).resolve().parent
FOLDER = native.role_folder("controller")

N_STATE, N_IN, N_OUT = 15, 17, 28


def flatten(fc: fast.FastConstants) -> np.ndarray:
    """The design's law constants (fast.FastConstants, the nominal arm's fast.Constants) in
    the order of LawConstants (law.h)."""
    a = fc.arm.fast
    e = fc.edge
    v = [*a.kinematics, *a.inertia, *a.gravity, *a.mass,
         fc.l1, fc.l2, fc.phi11, fc.phi12, fc.phi21, fc.phi22, fc.dphi11, fc.dphi12,
         e.kind, e.L, e.c1, e.c2, e.R, fc.K_r, fc.K_p, fc.lambda_d, fc.K_dn, fc.v_reg,
         int(fc.fast_on), int(fc.deflected), fc.g]
    for m in (fc.Kf, fc.Ad, fc.Bd, fc.Si1, fc.Si2):
        v += [x for row in m for x in row]
    v += [fc.a1, fc.b1, fc.a2, fc.b2]
    assert len(v) == 146
    return np.array(v, float)


def compile_hook(cc: list[str], where: Path) -> ctypes.CDLL:
    so = where / "controller_law_hook.so"
    cmd = [*cc, *native.NATIVE_CFLAGS, "-fvisibility=default", "-I", str(FOLDER),
           str(FOLDER / "law.c"), str(HERE / "controller_law_hook.c"), "-o", str(so), "-lm"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    lib = ctypes.CDLL(str(so))
    dp = ctypes.POINTER(ctypes.c_double)
    lib.hook_law.argtypes = [dp] * 5
    lib.hook_law.restype = ctypes.c_int
    lib.hook_mass_and_bias.argtypes = [dp] * 4
    return lib


def _ptr(a: np.ndarray):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


class CLaw:
    """ctl_law on one design's constants: ``step(x, u) -> (xn, y) | int``."""

    def __init__(self, lib: ctypes.CDLL, fc: fast.FastConstants):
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
