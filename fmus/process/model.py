"""Deburring process model (paper section 2, eq. 1-3 and eq. 8): compliant contact, the
cutting force of eq. 2, the burr profile and the material removal rate of eq. 1.

Takes a :class:`ProcessSetup` (or a ``ProcessParams``) and the inputs ``x_tip[1..2]`` [m],
``v_tip[1..2]`` [m/s]; gives the outputs of ``OUTPUTS`` (forces in N, curved coordinates
in m and m/s, MRR in m3/s, the force Jacobians), which depend directly on the inputs and on
the one state ``removed_volume`` [m3]. The pieces one per function; :func:`signals` the
same in plain floats (what the FMU calls). Equations: readme, "Equations".
"""
from __future__ import annotations

import bisect
import math
import os
from dataclasses import dataclass

import numpy as np

from . import contour as _contour
from . import edge as _edge
from .params import ProcessParams, section_ends, section_heights, validate

#: FMI input names, units and meanings (in the order of the ``inputs`` vector)
INPUTS = (
    ("x_tip[1]", "m", "tool tip position, world x1"),
    ("x_tip[2]", "m", "tool tip position, world x2"),
    ("v_tip[1]", "m/s", "tool tip velocity, world x1"),
    ("v_tip[2]", "m/s", "tool tip velocity, world x2"),
)

#: state vector layout
STATES = (("removed_volume", "m3", "removed volume: integral of MRR over time (eq. 1)"),)

#: FMI output names, units and meanings (keys of the dict returned by ``outputs``)
OUTPUTS = (
    ("F_tip[1]", "N", "force of the process on the tool, world x1 (normal and cutting parts)"),
    ("F_tip[2]", "N", "force of the process on the tool, world x2 (normal and cutting parts)"),
    ("lambda", "N", "contact normal force (>= 0; pushes the tool out of the workpiece)"),
    ("f_t", "N", "tangential cutting force magnitude, eq. 2 (0 out of contact)"),
    ("r_n", "m", "normal curved coordinate Phi(x), > 0 inside the workpiece (eq. 8)"),
    ("r_t", "m", "tangential curved coordinate Psi(x), arc length along the edge (eq. 8)"),
    ("dr_n", "m/s", "normal velocity d r_n/dt = grad Phi . v (eq. 8)"),
    ("dr_t", "m/s", "tangential velocity d r_t/dt = grad Psi . v (eq. 8)"),
    ("burr_height", "m", "burr height h(r_t) at the tool's foot point on the edge"),
    ("chamfer_depth", "m", "chamfer depth d = r_n in contact, else 0"),
    ("MRR", "m3/s", "material removal rate, eq. 1"),
    ("removed_volume", "m3", "removed volume, integral of MRR"),
    ("b1", "N.s/m", "burr-size process parameter b1 = k_b A_b(r_t) of eq. 2"),
    ("in_contact", "1", "1 while the tool penetrates the workpiece (r_n > 0), else 0"),
) + tuple((f"dF_dx[{k + 1}]", "N/m", f"dF_tip[{k // 2 + 1}]/dx_tip[{k % 2 + 1}]: Jacobian of "
           "F_tip by the tool position (row-major 2x2, world frame; readme, force Jacobian)")
          for k in range(4)) \
  + tuple((f"dF_dv[{k + 1}]", "N.s/m", f"dF_tip[{k // 2 + 1}]/dv_tip[{k % 2 + 1}]: Jacobian of "
           "F_tip by the tool velocity (row-major 2x2, world frame; readme, force Jacobian)")
          for k in range(4))


def load_burr_table(path: str) -> tuple[np.ndarray, np.ndarray]:
    """Read a burr profile CSV: rows ``r_t, h`` in metres, comma separated; lines starting
    with ``#`` and a first line that is not numeric (a header) are skipped.

    Raises ``ValueError`` naming ``burr_table`` when the file is missing or malformed
    (fewer than 2 rows, not 2 columns, r_t not strictly increasing, h negative or not finite).
    """
    if not os.path.isfile(path):
        raise ValueError(f"parameter burr_table = {path!r}: no such file")
    rows = []
    with open(path, encoding="utf-8") as fh:
        for lineno, line in enumerate(fh, start=1):
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            cells = [c.strip() for c in s.split(",")]
            try:
                vals = [float(c) for c in cells]
            except ValueError:
                if not rows:          # a header line
                    continue
                raise ValueError(f"parameter burr_table = {path!r}: line {lineno} is not "
                                 f"numeric: {s!r}") from None
            if len(vals) != 2:
                raise ValueError(f"parameter burr_table = {path!r}: line {lineno} has "
                                 f"{len(vals)} columns, expected 2 (r_t, h)")
            rows.append(vals)
    if len(rows) < 2:
        raise ValueError(f"parameter burr_table = {path!r}: needs at least 2 rows (r_t, h)")
    return _profile(rows, f"parameter burr_table = {path!r}")


def _profile(rows, what: str) -> tuple[np.ndarray, np.ndarray]:
    """The rows (r_t, h) of a burr profile, checked (``what`` names it in the messages)."""
    a = np.asarray(rows, dtype=float)
    r, h = a[:, 0], a[:, 1]
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{what}: values must be finite")
    if not np.all(np.diff(r) > 0):
        raise ValueError(f"{what}: r_t must be strictly increasing")
    if np.any(h < 0):
        raise ValueError(f"{what}: burr heights must be >= 0")
    return r, h


def parse_burr_profile(value: str) -> tuple[np.ndarray, np.ndarray]:
    """The burr profile of the String parameter ``burr_profile``: rows ``r_t h`` (metres)
    separated by ``;``. ValueError naming ``burr_profile`` and the row."""
    rows = []
    for i, row in enumerate((r.split() for r in value.split(";")), start=1):
        if not row:
            continue
        if len(row) != 2:
            raise ValueError(f"parameter burr_profile: row {i} has {len(row)} numbers, "
                             "expected 2 (r_t h)")
        try:
            rows.append([float(w) for w in row])
        except ValueError:
            raise ValueError(f"parameter burr_profile: row {i} is not numeric: "
                             f"{' '.join(row)!r}") from None
    if len(rows) < 2:
        raise ValueError("parameter burr_profile: needs at least 2 rows (r_t h)")
    return _profile(rows, "parameter burr_profile")


@dataclass(frozen=True)
class ProcessSetup:
    """A validated parameter record with the derived data the step functions need
    (the edge, the burr profile as breakpoints). Build it once with :func:`setup`."""
    p: ProcessParams
    edge: _edge.Edge
    bounds: tuple          # burr_start, section_end_1..n  (sections) -- or table r_t
    heights: tuple         # section heights (sections)              -- or table h
    table: bool            # True: piecewise linear table; False: piecewise constant sections


def setup(p: ProcessParams | None = None) -> ProcessSetup:
    """Validate ``p`` (default: the default record), build the edge, load the burr table."""
    p = ProcessParams() if p is None else p
    validate(p)
    e = _edge.of(p)
    if p.burr_table or p.burr_profile:
        r, h = load_burr_table(p.burr_table) if p.burr_table else \
            parse_burr_profile(p.burr_profile)
        return ProcessSetup(p, e, tuple(float(v) for v in r), tuple(float(v) for v in h), True)
    bounds = (p.burr_start, *section_ends(p))
    return ProcessSetup(p, e, bounds, tuple(section_heights(p)), False)


def _setup(m) -> ProcessSetup:
    return m if isinstance(m, ProcessSetup) else setup(m)


# --------------------------------------------------------------------------- pieces

def curved_state(m: ProcessSetup, x, v) -> tuple[float, float, float, float]:
    """(r_n, r_t, dr_n, dr_t) of the tool at x moving with v (eq. 8: dr = J(x) v)."""
    r_n, r_t = _edge.curved(m.edge, x)
    J = _edge.jacobian(m.edge, x)
    dr_n = J[0, 0] * v[0] + J[0, 1] * v[1]
    dr_t = J[1, 0] * v[0] + J[1, 1] * v[1]
    return float(r_n), float(r_t), float(dr_n), float(dr_t)


def burr_height(m: ProcessSetup, r_t: float) -> float:
    """Burr height h(r_t) [m]. Sections: h = burr_height_i on [end_{i-1}, end_i) with
    end_0 = burr_start; table: linear interpolation. 0 outside the profile (no burr)."""
    b = m.bounds
    if r_t < b[0] or r_t >= b[-1]:
        return 0.0
    if m.table:
        return float(np.interp(r_t, b, m.heights))
    i = int(np.searchsorted(b, r_t, side="right")) - 1      # b[i] <= r_t < b[i+1]
    return float(m.heights[i])


def burr_area(m: ProcessSetup, r_t: float) -> float:
    """Burr cross-section A_b = h(r_t) * burr_thickness [m2] (Fig. 1 of the paper)."""
    return burr_height(m, r_t) * m.p.burr_thickness


def b1_of(m: ProcessSetup, r_t: float) -> float:
    """b1 = k_b A_b(r_t) [N.s/m]: b1 proportional to the burr cross-section (ref. [25])."""
    return m.p.k_b * burr_area(m, r_t)


def chamfer_area(d: float) -> float:
    """Cross-section of a 45-degree chamfer of depth d (both legs d): A_c = d^2 / 2 [m2]."""
    return 0.5 * d * d if d > 0.0 else 0.0


def normal_force(p: ProcessParams, r_n: float, dr_n: float) -> float:
    """lambda = max(0, k_e r_n + c_e dr_n) for r_n > 0, else 0: no force out of contact,
    no pulling (the damper cannot pull the tool in while it leaves)."""
    if r_n <= 0.0:
        return 0.0
    return max(0.0, p.k_e * r_n + p.c_e * dr_n)


def cutting_force(p: ProcessParams, b1: float, r_n: float, dr_n: float, dr_t: float) -> float:
    """Eq. 2: f_t = b1 |dr_t| + b2 |dr_n| + b3 while in contact (r_n > 0), else 0."""
    if r_n <= 0.0:
        return 0.0
    return b1 * abs(dr_t) + p.b2 * abs(dr_n) + p.b3


def mrr(m: ProcessSetup, r_n: float, r_t: float, dr_t: float) -> float:
    """Eq. 1: MRR = (A_c + A_b) |v_t| with v_t = dr_t, in contact only [m3/s]."""
    if r_n <= 0.0:
        return 0.0
    return (chamfer_area(r_n) + burr_area(m, r_t)) * abs(dr_t)


# --------------------------------------------------------------------------- FMU form

def initial_state(m=None) -> np.ndarray:
    """State vector ``[removed_volume]`` at the start: nothing removed."""
    return np.zeros(len(STATES))


#: the output names in the order of ``OUTPUTS`` (of the tuples of ``outputs_flat``)
OUTPUT_NAMES = tuple(n for n, _, _ in OUTPUTS)
_I_RV = OUTPUT_NAMES.index("removed_volume")


def outputs(state, inputs, m) -> dict:
    """All outputs (names of ``OUTPUTS``) for the state and the inputs
    ``(x_tip[1], x_tip[2], v_tip[1], v_tip[2])``. ``m``: ProcessSetup (or ProcessParams)."""
    return dict(zip(OUTPUT_NAMES, outputs_flat(state, inputs, _setup(m))))


def outputs_flat(state, inputs, m: ProcessSetup) -> tuple:
    """:func:`outputs` as a tuple of floats in the order of ``OUTPUTS`` (the FMU's)."""
    return outputs_of(state, signals(m, inputs))


def outputs_of(state, sig: tuple[tuple, float]) -> tuple:
    """:func:`outputs_flat` from the :func:`signals` of the inputs."""
    vals = sig[0]
    v = float(state[0])
    return vals if vals[_I_RV] == v else vals[:_I_RV] + (v,) + vals[_I_RV + 1:]


def signals(m: ProcessSetup, inputs) -> tuple[tuple, float]:
    """The outputs (in the order of ``OUTPUTS``, with removed_volume 0), and the MRR, from
    the inputs ``(x_tip[1], x_tip[2], v_tip[1], v_tip[2])``: eq. 1-2 and 8 in plain floats,
    the same values as the pieces above (curved_state, b1_of, normal_force, cutting_force,
    edge.sgn_reg, mrr; ``tests/process/test_process_scalar.py``)."""
    p = m.p
    x1, x2, v1, v2 = float(inputs[0]), float(inputs[1]), float(inputs[2]), float(inputs[3])
    r_n, r_t, E00, E01, E10, E11, n1, n2, t1, t2 = _edge.local(m.edge, x1, x2)
    dr_n = E00 * v1 + E01 * v2
    dr_t = E10 * v1 + E11 * v2
    contact = r_n > 0.0
    b = m.bounds
    if r_t < b[0] or r_t >= b[-1]:
        h_b = 0.0
    elif m.table:
        h_b = float(np.interp(r_t, b, m.heights))
    else:
        h_b = float(m.heights[bisect.bisect_right(b, r_t) - 1])   # b[i] <= r_t < b[i+1]
    A_b = h_b * p.burr_thickness
    b1 = p.k_b * A_b
    if contact:
        lam = max(0.0, p.k_e * r_n + p.c_e * dr_n)
        f_t = b1 * abs(dr_t) + p.b2 * abs(dr_n) + p.b3
        rate = (0.5 * r_n * r_n + A_b) * abs(dr_t)
    else:
        lam = f_t = rate = 0.0
    fs = f_t * _edge.sgn_reg(dr_t, p.v_reg)
    jac = force_jacobians(m, x1, x2, v1, v2) if contact else _NO_JACOBIANS
    # in the order of OUTPUTS: F_tip[1], F_tip[2], lambda, f_t, r_n, r_t, dr_n, dr_t,
    # burr_height, chamfer_depth, MRR, removed_volume, b1, in_contact, dF_dx[1..4], dF_dv[1..4]
    return (-lam * n1 - fs * t1, -lam * n2 - fs * t2, lam, f_t, r_n, r_t, dr_n, dr_t, h_b,
            r_n if contact else 0.0, rate, 0.0, b1, 1.0 if contact else 0.0) + jac, rate


#: the Jacobians out of contact (F_tip = 0 around the point)
_NO_JACOBIANS = (0.0,) * 8


def _sgn(v: float) -> float:
    """d|v|/dv: the sign of v, 0 at v = 0 (the subgradient's midpoint)."""
    return 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)


def burr_slope(m: ProcessSetup, r_t: float) -> float:
    """dh/dr_t [1] of :func:`burr_height` where it is differentiable: 0 on the flat sections
    and outside the profile, the slope of the table's segment b[i] <= r_t < b[i+1] (the
    derivative from the right at a breakpoint: a section's jump is not a force gradient)."""
    b = m.bounds
    if not m.table or r_t < b[0] or r_t >= b[-1]:
        return 0.0
    i = bisect.bisect_right(b, r_t) - 1
    return (m.heights[i + 1] - m.heights[i]) / (b[i + 1] - b[i])


def force_jacobians(m: ProcessSetup, x1: float, x2: float, v1: float, v2: float) -> tuple:
    """The exact derivatives of F_tip (``signals``) by the tool position and velocity,
    ``(dF_dx[1..4], dF_dv[1..4])`` row-major (entry 2 (i - 1) + j is dF_i/dx_j), world frame.

    With g_n = grad Phi, g_t = grad Psi (the rows of E), H_n, H_t their Hessians, n, t the
    frame (straight edge: all constant, H = 0; arc: g_n = n, g_t = (R/rho) t,
    H_n = dn/dx = -t t^T / rho, H_t = (R/rho^2)(t n^T + n t^T), dt/dx = n t^T / rho)::

        F = -lambda n - fs t,   fs = f_t s,   s = sgn_reg(dr_t)
        dlambda/dx = k_e g_n + c_e H_n v,       dlambda/dv = c_e g_n   (0 where lambda is
                                                                        clamped at 0)
        df_t/dx = b1' |dr_t| g_t + b1 sgn(dr_t) H_t v + b2 sgn(dr_n) H_n v
        df_t/dv = b1 sgn(dr_t) g_t + b2 sgn(dr_n) g_n
        ds/dx = s' H_t v,  ds/dv = s' g_t,  s' = 1/v_reg for |dr_t| < v_reg, else 0
        dF/dx = -n dlambda/dx^T - lambda dn/dx - t dfs/dx^T - fs dt/dx
        dF/dv = -n dlambda/dv^T - t dfs/dv^T

    b1' = k_b thickness dh/dr_t (:func:`burr_slope`). Out of contact (r_n <= 0) F = 0 and
    so are both (the caller gives ``_NO_JACOBIANS``)."""
    p, e = m.p, m.edge
    r_n, r_t, E00, E01, E10, E11, n1, n2, t1, t2 = _edge.local(e, x1, x2)
    dr_n = E00 * v1 + E01 * v2
    dr_t = E10 * v1 + E11 * v2
    if e.kind == _edge.STRAIGHT:
        Hn00 = Hn01 = Hn11 = Ht00 = Ht01 = Ht11 = 0.0
        dn00 = dn01 = dn10 = dn11 = dt00 = dt01 = dt10 = dt11 = 0.0
    elif e.kind == _edge.CONTOUR:
        # curvature k, g = 1 / (1 - k r_n): H_n = dn/dx = -k g t t^T, dt/dx = k g n t^T,
        # H_t = k g^2 (t n^T + n t^T) (readme, "Contour")
        k = _contour.locate(e.contour, x1, x2)[6]
        g = 1.0 / (1.0 - k * r_n)
        a, b = k * g, k * g * g
        Hn00, Hn01, Hn11 = -a * t1 * t1, -a * t1 * t2, -a * t2 * t2
        Ht00, Ht01, Ht11 = b * 2.0 * t1 * n1, b * (t1 * n2 + n1 * t2), b * 2.0 * t2 * n2
        dn00, dn01, dn10, dn11 = Hn00, Hn01, Hn01, Hn11
        dt00, dt01, dt10, dt11 = a * n1 * t1, a * n1 * t2, a * n2 * t1, a * n2 * t2
    else:
        rho = math.hypot(x1 - e.c1, x2 - e.c2)
        Hn00, Hn01, Hn11 = -t1 * t1 / rho, -t1 * t2 / rho, -t2 * t2 / rho
        k = e.R / (rho * rho)
        Ht00, Ht01, Ht11 = k * 2.0 * t1 * n1, k * (t1 * n2 + n1 * t2), k * 2.0 * t2 * n2
        dn00, dn01, dn10, dn11 = Hn00, Hn01, Hn01, Hn11
        dt00, dt01, dt10, dt11 = n1 * t1 / rho, n1 * t2 / rho, n2 * t1 / rho, n2 * t2 / rho
    Hnv1, Hnv2 = Hn00 * v1 + Hn01 * v2, Hn01 * v1 + Hn11 * v2      # d dr_n / dx
    Htv1, Htv2 = Ht00 * v1 + Ht01 * v2, Ht01 * v1 + Ht11 * v2      # d dr_t / dx
    b1 = p.k_b * (burr_height(m, r_t) * p.burr_thickness)
    lam_raw = p.k_e * r_n + p.c_e * dr_n
    lam = max(0.0, lam_raw)
    if lam_raw > 0.0:
        lx1, lx2 = p.k_e * E00 + p.c_e * Hnv1, p.k_e * E01 + p.c_e * Hnv2
        lv1, lv2 = p.c_e * E00, p.c_e * E01
    else:
        lx1 = lx2 = lv1 = lv2 = 0.0
    f_t = b1 * abs(dr_t) + p.b2 * abs(dr_n) + p.b3
    s = _edge.sgn_reg(dr_t, p.v_reg)
    ds = 1.0 / p.v_reg if abs(dr_t) < p.v_reg else 0.0
    st, sn = _sgn(dr_t), _sgn(dr_n)
    db1 = p.k_b * burr_slope(m, r_t) * p.burr_thickness * abs(dr_t)
    fx1 = db1 * E10 + b1 * st * Htv1 + p.b2 * sn * Hnv1
    fx2 = db1 * E11 + b1 * st * Htv2 + p.b2 * sn * Hnv2
    fv1 = b1 * st * E10 + p.b2 * sn * E00
    fv2 = b1 * st * E11 + p.b2 * sn * E01
    fs = f_t * s
    sx1, sx2 = s * fx1 + f_t * ds * Htv1, s * fx2 + f_t * ds * Htv2     # d fs / dx
    sv1, sv2 = s * fv1 + f_t * ds * E10, s * fv2 + f_t * ds * E11       # d fs / dv
    return (-n1 * lx1 - lam * dn00 - t1 * sx1 - fs * dt00,
            -n1 * lx2 - lam * dn01 - t1 * sx2 - fs * dt01,
            -n2 * lx1 - lam * dn10 - t2 * sx1 - fs * dt10,
            -n2 * lx2 - lam * dn11 - t2 * sx2 - fs * dt11,
            -n1 * lv1 - t1 * sv1, -n1 * lv2 - t1 * sv2,
            -n2 * lv1 - t2 * sv1, -n2 * lv2 - t2 * sv2)


def derivatives(state, inputs, m) -> np.ndarray:
    """d state / dt = [MRR]."""
    m = _setup(m)
    x = (float(inputs[0]), float(inputs[1]))
    v = (float(inputs[2]), float(inputs[3]))
    r_n, r_t, _, dr_t = curved_state(m, x, v)
    return np.array([mrr(m, r_n, r_t, dr_t)])


def step(state, inputs, t: float, h: float, m) -> tuple[np.ndarray, dict]:
    """Advance from t to t + h with the inputs held over the step (FMI co-simulation
    semantics). The removed volume grows by MRR(inputs) * h, exact for inputs constant
    over the step. Returns ``(new_state, outputs(new_state, inputs))``; ``t`` is unused
    (the process is time invariant) but kept for the common step signature."""
    v, vals = step_flat(float(state[0]), inputs, h, _setup(m))
    return np.array([v]), dict(zip(OUTPUT_NAMES, vals))


def step_flat(removed_volume: float, inputs, h: float, m: ProcessSetup) -> tuple[float, tuple]:
    """:func:`step` in plain floats: (the new removed volume, the outputs as a tuple in
    the order of ``OUTPUTS``)."""
    return step_of(removed_volume, signals(m, inputs), h)


def step_of(removed_volume: float, sig: tuple[tuple, float], h: float) -> tuple[float, tuple]:
    """:func:`step_flat` from the :func:`signals` of the inputs held over the step."""
    if not h >= 0.0:
        raise ValueError(f"step size h = {h!r} s must be >= 0")
    vals, rate = sig
    v = removed_volume + h * rate
    return v, vals[:_I_RV] + (v,) + vals[_I_RV + 1:]


def contact_frequency(p: ProcessParams, mass: float) -> tuple[float, float]:
    """Undamped natural frequency [Hz] and damping ratio of the contact with a tip mass."""
    wn = math.sqrt(p.k_e / mass)
    return wn / (2.0 * math.pi), p.c_e / (2.0 * math.sqrt(p.k_e * mass))


def feed_rates(m, f_td: float) -> list[tuple[float, float, float, float]]:
    """For each burr section: (start, end, b1, feed (f_td - b3) / b1) -- the feed rate the
    trajectory modification (eq. 3-4) settles to; inf where b1 = 0."""
    m = _setup(m)
    out = []
    for a, b, _ in zip(m.bounds[:-1], m.bounds[1:], m.heights):
        b1 = b1_of(m, 0.5 * (a + b))
        out.append((a, b, b1, (f_td - m.p.b3) / b1 if b1 > 0 else math.inf))
    return out
