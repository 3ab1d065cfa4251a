"""The measurement chain of the cell as pure functions (readme: equations): what the controller
gets of the arm and the cut, sampled at T.

Takes the plant's strains, joint angles and rates and the process's forces; gives the
modal coordinates [m kg^0.5] and rates, the encoders' joint angles [rad] and rates, and the
force sensor's forces [N], with the noise a function of (seed, sample, channel) only.
:func:`sample` is the readable form of one sample; :func:`step_flat` the FMU's call in flat
lists. The chain in words: readme, "Module notes".
"""
from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np

from ..plant import gauges
from ..plant.arm import build
from ..plant.params import PlantParams
from ..params import check
from .params import PLANT_FIELDS, SensorsParams

#: inputs: (name, size, unit, meaning)
INPUTS = (
    ("eps", 4, "1", "surface bending strain at the plant's gauges (Plant.eps)"),
    ("q_r_true", 2, "rad", "joint angles of the arm (Plant.q_r)"),
    ("lambda_true", None, "N", "normal contact force on the tool (Process.lambda)"),
    ("f_t_true", None, "N", "cutting force on the tool (Process.f_t)"),
)
#: outputs: the controller's measurement inputs, with its names
OUTPUTS = (
    ("q_r", 2, "rad", "joint angles from the encoders (quantized)"),
    ("dq_r", 2, "rad/s", "joint rates: filtered backward difference of q_r"),
    ("q_f", 4, "1", "modal coordinates from the strain gauges, in m.kg^(1/2)"),
    ("dq_f", 4, "1", "modal rates: filtered backward difference of q_f, in m.kg^(1/2)/s"),
    ("lambda", None, "N", "normal contact force from the force sensor"),
    ("f_t", None, "N", "cutting force from the force sensor"),
)
#: the noise channels of a sample: the four gauges, then lambda and f_t
N_NOISE = 6


class Setup(NamedTuple):
    """A validated record and what the samples need of it."""
    params: SensorsParams
    G: tuple          # per link, the 2 x 2 map from its two gauges' strains to its q_f
    counts: tuple     # encoder counts per joint revolution, per joint
    a_modal: float    # pole of the modal-rate low-pass exp(-2 pi f_c T)
    a_joint: float
    a_force: float


class State(NamedTuple):
    """After sample k - 1: the next sample's index, and the previous sample's measured
    angles and filter outputs (q_f, dq_f, q_r, dq_r, forces)."""
    k: int
    q_f: tuple
    dq_f: tuple
    q_r: tuple
    dq_r: tuple
    force: tuple


def plant_record(p: SensorsParams) -> PlantParams:
    """The plant record with the Sensors' copy of the fields that define the modes."""
    return dataclasses.replace(PlantParams(), **{f: getattr(p, f) for f in PLANT_FIELDS
                                                 if hasattr(PlantParams, f)})


def strain_to_modes(arm, x_g) -> tuple:
    """Per link the matrix ``G_i = -(c_i K_i)^-1`` that gives its q_f from its two gauges'
    strains (``K_i[g, j] = phi_ij''(x_g)``); ``ValueError`` if a link's two gauges cannot
    separate its modes."""
    K = gauges.curvatures(arm, x_g)
    out = []
    for i in range(arm.N):
        Ki = K[2 * i:2 * i + 2]
        cond = np.linalg.cond(Ki / np.abs(arm.modes[i].eval(0.0, 2)))
        if not cond < 1e6:
            raise ValueError(f"the gauges x_g_{2 * i + 1} = {x_g[2 * i]!r} m and x_g_{2 * i + 2}"
                             f" = {x_g[2 * i + 1]!r} m cannot tell link {i + 1}'s two modes "
                             f"apart (condition number {cond:.3g} of their curvatures)")
        out.append(-np.linalg.inv(0.5 * arm.thick[i] * Ki))
    return tuple(out)


def setup(p: SensorsParams) -> Setup:
    """Validate the record (ranges, the gauges on their links and apart) and precompute."""
    check(p)
    for name in ("noise", "quantization", "force_filter"):
        if getattr(p, name) not in (0, 1):
            raise ValueError(f"parameter {name} = {getattr(p, name)!r} must be 0 or 1")
    if p.seed != int(p.seed):
        raise ValueError(f"parameter seed = {p.seed!r} must be an integer")
    rec = plant_record(p)
    gauges.validate_gauges(p)
    arm = build(rec)
    G = strain_to_modes(arm, gauges.gauge_positions(p))
    T = p.T
    return Setup(params=p, G=tuple(tuple(map(tuple, g.tolist())) for g in G),
                 counts=(p.counts_per_rev * p.decoding * p.gear_1,
                         p.counts_per_rev * p.decoding * p.gear_2),
                 a_modal=math.exp(-2 * math.pi * p.f_c_modal * T),
                 a_joint=math.exp(-2 * math.pi * p.f_c_joint * T),
                 a_force=math.exp(-2 * math.pi * p.f_c_force * T))


def initial_state() -> State:
    return State(0, (), (), (), (), ())


# ------------------------------------------------------------------ the parts

def noise(seed: int, k: int) -> np.ndarray:
    """The standard normal draws of sample k (:data:`N_NOISE` channels): a function of
    (seed, k) alone (numpy's SeedSequence of the pair, PCG64)."""
    return np.random.default_rng([int(seed), int(k)]).standard_normal(N_NOISE)


def modes_from_strain(G, eps) -> tuple:
    """q_f (4) from the four gauges' strains: link i's two from its two gauges."""
    out = []
    for i, g in enumerate(G):
        e1, e2 = eps[2 * i], eps[2 * i + 1]
        out += [g[0][0] * e1 + g[0][1] * e2, g[1][0] * e1 + g[1][1] * e2]
    return tuple(out)


def quantize(q: float, counts: float) -> float:
    """The angle an encoder of ``counts`` per joint revolution reports: the nearest count."""
    step = 2.0 * math.pi / counts
    return step * round(q / step)


def rate_filter(a: float, T: float, y_prev: float, u: float, u_prev: float) -> float:
    """One sample of the rate filter: the backward difference through a first-order
    low-pass of pole a, ``y_k = a y_(k-1) + (1 - a) (u_k - u_(k-1)) / T``, i.e.
    ``H(z) = (1 - a)/T (1 - z^-1) / (1 - a z^-1)`` (:func:`rate_filter_tf`)."""
    return a * y_prev + (1.0 - a) * (u - u_prev) / T


def rate_filter_tf(a: float, T: float) -> tuple:
    """(b, a) of the rate filter's transfer function in z^-1, as scipy.signal takes them."""
    return ([(1.0 - a) / T, -(1.0 - a) / T], [1.0, -a])


def rate_filter_lag(a: float, T: float, f: float) -> tuple:
    """(phase lag in rad, gain) of the rate filter behind the ideal derivative at frequency
    f (Hz): ``H(e^jw) / (j 2 pi f)`` with ``w = 2 pi f T`` is ``gain * exp(-j lag)``. The
    backward difference lags half a sample (``w / 2``), the low-pass
    ``atan2(a sin w, 1 - a cos w)``."""
    w = 2.0 * math.pi * f * T
    lag = 0.5 * w + math.atan2(a * math.sin(w), 1.0 - a * math.cos(w))
    gain = (1.0 - a) * (2.0 * math.sin(0.5 * w) / T) / abs(complex(1.0 - a * math.cos(w),
                                                                  a * math.sin(w)))
    return lag, gain / (2.0 * math.pi * f)


def lowpass(a: float, y_prev: float, u: float) -> float:
    """One sample of the first-order low-pass ``y_k = a y_(k-1) + (1 - a) u_k``."""
    return a * y_prev + (1.0 - a) * u


# ------------------------------------------------------------------ one sample

def sample(s: Setup, state: State, eps, q_r_true, lambda_true: float, f_t_true: float):
    """Sample ``state.k``: (the next state, the outputs by name). The first sample starts
    the filters at rest: zero rates, the force low-pass at its first reading."""
    p = s.params
    z = noise(p.seed, state.k) if p.noise else np.zeros(N_NOISE)
    eps_m = [float(e) + p.sigma_eps * float(zi) for e, zi in zip(eps, z[:4])]
    q_f = modes_from_strain(s.G, eps_m)
    q_r = tuple(quantize(float(q), c) if p.quantization else float(q)
                for q, c in zip(q_r_true, s.counts))
    first = state.k == 0
    forces = (float(lambda_true), float(f_t_true))
    if first:
        dq_f, dq_r = (0.0,) * 4, (0.0,) * 2
        filtered = forces
    else:
        dq_f = tuple(rate_filter(s.a_modal, p.T, y, u, u0)
                     for y, u, u0 in zip(state.dq_f, q_f, state.q_f))
        dq_r = tuple(rate_filter(s.a_joint, p.T, y, u, u0)
                     for y, u, u0 in zip(state.dq_r, q_r, state.q_r))
        filtered = tuple(lowpass(s.a_force, y, u) if p.force_filter else u
                         for y, u in zip(state.force, forces))
    lam = filtered[0] + p.offset_lambda + p.sigma_force * float(z[4])
    f_t = filtered[1] + p.offset_f_t + p.sigma_force * float(z[5])
    new = State(state.k + 1, q_f, dq_f, q_r, dq_r, filtered)
    return new, {"q_r": q_r, "dq_r": dq_r, "q_f": q_f, "dq_f": dq_f, "lambda": lam, "f_t": f_t}


def step_flat(s: Setup, state: State, uv) -> tuple:
    """:func:`sample` on the FMU's flat inputs (INPUTS order): (state, outputs in OUTPUTS
    order)."""
    new, y = sample(s, state, uv[0:4], uv[4:6], uv[6], uv[7])
    return new, [*y["q_r"], *y["dq_r"], *y["q_f"], *y["dq_f"], y["lambda"], y["f_t"]]
