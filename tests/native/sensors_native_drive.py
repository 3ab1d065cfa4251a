"""Drive a Sensors FMU (Python or native, by fmpy) or the Python slave in-process through one
sequence of calls: the parameters, the setup at t0, initialization with the first inputs,
then per communication step the inputs set, the outputs read (the sample the step takes,
if one is due), the step and the outputs read again. The input tables, random steps, and
the calibration G of the native FMU read through its own outputs."""
from __future__ import annotations

import atexit
import functools
import shutil
import tempfile

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException

import native_drive
from fmus.sensors import model
from fmus.sensors.slave import Sensors

T = 1.0 / 300.0
#: the inputs in the FMUs' order (model.INPUTS element by element, then the stamp t_s)
INPUTS = ("eps[1]", "eps[2]", "eps[3]", "eps[4]", "q_r_true[1]", "q_r_true[2]",
          "lambda_true", "f_t_true", "t_s")
#: the outputs element by element (model.OUTPUTS)
OUTPUTS = tuple(f"{n}[{i + 1}]" if size else n for n, size, _, _ in model.OUTPUTS
                for i in range(size or 1))
#: the outputs that the calibration of link 2's gauges feeds
LINK2 = ("q_f[3]", "q_f[4]", "dq_f[3]", "dq_f[4]")


def random_table(rng, n: int) -> np.ndarray:
    """n rows of inputs: the strains of bending at 7 and 13 Hz with noise (a few 1e-5), the
    joints moving over many encoder counts, the forces about 1 N and 0.2 N; t_s 0 (set by
    the drive: the step's start)."""
    t = np.arange(n) * T
    eps = [2e-5 * np.sin(2 * np.pi * 7 * t + g) + 5e-6 * np.sin(2 * np.pi * 13 * t - g)
           + 1e-6 * rng.standard_normal(n) for g in range(4)]
    return np.column_stack(eps + [-0.87 + 0.02 * np.sin(2 * t), 1.55 + 0.03 * np.cos(3 * t),
                                  1.0 + 0.1 * rng.standard_normal(n),
                                  0.2 + 0.05 * rng.standard_normal(n), np.zeros(n)])


def random_steps(rng, n: int) -> np.ndarray:
    """n communication step sizes: T mostly, fractions and multiples of it, and a millionth
    of it (a step of size 0 is refused, FMI 2.0)."""
    return rng.choice([T, T, T, T / 3, T / 2, 2 * T, 1.5 * T, 1e-6 * T], size=n)


@functools.lru_cache(maxsize=None)
def _extracted(fmu: str) -> str:
    """The FMU extracted once per process (a Python FMU's binary stays loaded per folder:
    docs/pythonfmu.md, many runs in one process), removed at exit."""
    where = tempfile.mkdtemp(prefix="sensors_drive_")
    atexit.register(shutil.rmtree, where, True)
    return extract(fmu, unzipdir=where)


class FmuDrive:
    """An FMU by fmpy's FMU2Slave."""

    def __init__(self, fmu):
        self.md = read_model_description(str(fmu))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.s = native_drive.slave(fmu, _extracted(str(fmu)), "drive")

    def begin(self, t0, params):
        self.s.setupExperiment(startTime=t0)
        if params:
            self.s.setReal([self.vr[k] for k in params], [float(v) for v in params.values()])
        self.s.enterInitializationMode()

    def set_inputs(self, u):
        self.s.setReal([self.vr[n] for n in INPUTS], [float(x) for x in u])

    def outputs(self):
        return self.s.getReal([self.vr[n] for n in OUTPUTS])

    def exit_init(self):
        self.s.exitInitializationMode()
        self.running = True

    def step(self, t, h):
        try:
            self.s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        except FMICallException:
            self.refused = True
            return False
        return True

    def close(self):
        if getattr(self, "running", False) and not getattr(self, "refused", False):
            self.s.terminate()
        self.s.freeInstance()


class SlaveDrive:
    """The Python slave class in-process (no FMU): the same hooks pythonfmu calls."""

    def __init__(self):
        self.s = Sensors(instance_name="drive")
        self.iu = [self.s.in_slice(n.split("[")[0]).start
                   + (int(n.split("[")[1][:-1]) - 1 if "[" in n else 0) for n in INPUTS]

    def begin(self, t0, params):
        self.s.setup_experiment(t0, None, None)
        for k, v in (params or {}).items():
            self.s._set_param(k, float(v))
        self.s.enter_initialization_mode()

    def set_inputs(self, u):
        for j, x in zip(self.iu, u):
            self.s._set_input(j, float(x))

    def outputs(self):
        self.s._refresh(evaluate=True)
        return [float(y) for y in self.s.yv]

    def exit_init(self):
        self.s.exit_initialization_mode()

    def step(self, t, h):
        return self.s.do_step(t, h)

    def close(self):
        pass


def drive(d, u: np.ndarray, steps: np.ndarray, params: dict | None = None, t0: float = 0.0,
          stamp_lag: float = 0.0) -> np.ndarray:
    """Rows of outputs: after initialization with u[0], then per step k (from t_k, the host's
    accumulated time, by steps[k]) read after u[k] is set and read after the step. t_s is
    the step's start less ``stamp_lag``. Stops at a refused step (its row: NaN)."""
    rows = []
    try:
        d.begin(t0, params)
        d.set_inputs(u[0])
        rows.append(d.outputs())
        d.exit_init()
        t = t0
        for k, h in enumerate(steps):
            row = list(u[k])
            row[-1] = t - stamp_lag
            d.set_inputs(row)
            rows.append(d.outputs())
            if not d.step(t, float(h)):
                rows.append([np.nan] * len(OUTPUTS))
                break
            rows.append(d.outputs())
            t += float(h)
    finally:
        d.close()
    return np.array(rows)


def calibration(fmu, params: dict | None = None) -> tuple:
    """The calibration G of the native FMU's setup for ``params`` (model.Setup.G: per link
    the 2 x 2 map from its gauges' strains to its q_f), read through the FMU: with the noise
    off a unit strain on one gauge of each link gives that gauge's column of G exactly
    (g * 1 + g' * 0)."""
    cols = []
    for e in ((1.0, 0.0, 1.0, 0.0), (0.0, 1.0, 0.0, 1.0)):
        d = FmuDrive(fmu)
        try:
            d.begin(0.0, {**(params or {}), "noise": 0})
            d.set_inputs([*e, -0.87, 1.55, 1.0, 0.2, 0.0])
            y = dict(zip(OUTPUTS, d.outputs()))
        finally:
            d.close()
        cols.append([y[f"q_f[{i}]"] for i in range(1, 5)])
    return tuple(((cols[0][2 * i], cols[1][2 * i]), (cols[0][2 * i + 1], cols[1][2 * i + 1]))
                 for i in range(2))


def bits(a) -> np.ndarray:
    """The doubles of a as 64-bit patterns (equality bit for bit; NaN equal to NaN)."""
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)
