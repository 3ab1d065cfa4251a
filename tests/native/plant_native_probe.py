"""PlantNative's C functions (fmus/plant/native) compiled with tests/native/plant_probe.c
into a shared library and called through ctypes, with the arm's constants as the 77
doubles of scalar.Constants: the C arithmetic fed the Python plant's own constants."""
from __future__ import annotations

import ctypes
import subprocess
from pathlib import Path

import numpy as np

from orchestration.build import native

HERE = Path(__file__).resolve().parent
#: the FMU's C files but the FMI layer (the role's, then the shared arm dynamics)
SOURCES = ("model.c", "dynamics.c", "setup.c", "gauges.c", "twolink.c", "params.c")


def flat_constants(c) -> np.ndarray:
    """scalar.Constants as the 77 doubles of the C PlantConstants (same order)."""
    return np.array([*c.kinematics, *c.inertia, *c.gravity, *c.mass, *c.stiffness,
                     *c.strain, *c.factor], float)


def _d(a: np.ndarray):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


class Probe:
    """The C functions on numpy arrays."""

    def __init__(self, lib: Path):
        self.lib = ctypes.CDLL(str(lib))
        self.lib.probe_frequency_function.restype = ctypes.c_double
        self.lib.probe_frequency_function.argtypes = [ctypes.c_double] * 3
        self.lib.probe_roots.argtypes = [ctypes.c_double, ctypes.c_double,
                                         ctypes.POINTER(ctypes.c_double)]
        self.lib.probe_step.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_void_p,
                                        ctypes.c_void_p, ctypes.c_double, ctypes.c_double,
                                        ctypes.c_double, ctypes.c_longlong]
        self.lib.probe_step_linear.argtypes = self.lib.probe_step.argtypes \
            + [ctypes.c_void_p] * 3
        self.lib.probe_mass_and_bias.argtypes = [ctypes.c_void_p] * 3 + [ctypes.c_double] * 2 \
            + [ctypes.c_void_p] * 2
        self.lib.probe_forward_dynamics.argtypes = [ctypes.c_void_p] * 3 \
            + [ctypes.c_double] * 2 + [ctypes.c_void_p] * 2
        assert self.lib.probe_n_constants() == 77

    def build(self, p: np.ndarray):
        """(constants, roots b l (2 x 2), mode_freq (4)) of the C setup."""
        p = np.ascontiguousarray(p, float)
        k, roots, freq = np.zeros(77), np.zeros(4), np.zeros(4)
        self.lib.probe_build(_d(p), _d(k), _d(roots), _d(freq))
        return k, roots.reshape(2, 2), freq

    def validate(self, p) -> str | None:
        p = np.ascontiguousarray(p, float)
        buf = ctypes.create_string_buffer(1024)
        return buf.value.decode() if self.lib.probe_validate(_d(p), buf, 1024) else None

    def frequency_function(self, lam, mbar, jbar) -> float:
        return self.lib.probe_frequency_function(lam, mbar, jbar)

    def roots(self, mbar, jbar) -> np.ndarray:
        r = np.zeros(2)
        self.lib.probe_roots(mbar, jbar, _d(r))
        return r

    def mass_and_bias(self, k, q, dq, F):
        k, q, dq = (np.ascontiguousarray(a, float) for a in (k, q, dq))
        m, h = np.zeros(21), np.zeros(6)
        rc = self.lib.probe_mass_and_bias(k.ctypes.data, q.ctypes.data, dq.ctypes.data,
                                          F[0], F[1], m.ctypes.data, h.ctypes.data)
        return None if rc else np.r_[m, h]

    def forward_dynamics(self, k, q, dq, tau, F):
        k, q, dq, tau = (np.ascontiguousarray(a, float) for a in (k, q, dq, tau))
        a = np.zeros(6)
        rc = self.lib.probe_forward_dynamics(k.ctypes.data, q.ctypes.data, dq.ctypes.data,
                                             F[0], F[1], tau.ctypes.data, a.ctypes.data)
        return None if rc else a

    def step(self, k, x, tau, F, hs, n_sub, dop853=False):
        k, tau = (np.ascontiguousarray(a, float) for a in (k, tau))
        x = np.array(x, float)
        rc = self.lib.probe_step(k.ctypes.data, int(dop853), x.ctypes.data, tau.ctypes.data,
                                 F[0], F[1], hs, n_sub)
        return None if rc else x

    def step_linear(self, k, x, tau, F, hs, n_sub, lin, dop853=False):
        """``step`` with the force linear in the tool's state (integrators.LinearForce)."""
        k, tau, A, B, tip0 = (np.ascontiguousarray(a, float)
                              for a in (k, tau, lin.dF_dx, lin.dF_dv, lin.tip0))
        x = np.array(x, float)
        rc = self.lib.probe_step_linear(k.ctypes.data, int(dop853), x.ctypes.data,
                                        tau.ctypes.data, F[0], F[1], hs, n_sub, A.ctypes.data,
                                        B.ctypes.data, tip0.ctypes.data)
        return None if rc else x

    def outputs(self, k, x):
        k, x = (np.ascontiguousarray(a, float) for a in (k, x))
        y = np.zeros(21)
        rc = self.lib.probe_outputs(_d(k), _d(x), _d(y))
        return None if rc else y


def compile_probe(where: Path) -> Path:
    """The probe library, compiled as orchestration/build/native.py compiles the FMU."""
    cc = native.find_c_compiler()
    folder = native.role_folder("plant")
    lib = where / "plant_probe.so"
    flags = [f for f in native.NATIVE_CFLAGS if f != "-fvisibility=hidden"]
    cmd = [*cc, *flags, "-I", str(native.fmi2_headers()), "-I", str(folder),
           "-I", str(native.SHARED), str(HERE / "plant_probe.c"),
           *[str(native.source_path("plant", s)) for s in SOURCES], "-o", str(lib), "-lm"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return lib
