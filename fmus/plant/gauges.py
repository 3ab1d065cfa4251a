"""Strain gauges along the links: the surface bending strain at each gauge from the modal
coordinates (readme, "Strain gauges").

Gauge g on link ``GAUGE_LINK[g]`` at ``x_g`` [m] from the joint: ``eps_g = -c sum_j
phi_ij''(x_g) delta_ij`` [1], c = thick/2. :func:`gauge_strain` is the readable form;
:func:`gauge_constants` and :func:`gauge_strain_floats` the plant FMU's form (the
curvatures at the gauges computed once, the strains in floats; tied by tests).
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

#: the link (0-based) of each gauge: two on link 1, two on link 2
GAUGE_LINK = (0, 0, 1, 1)
#: the names of the gauge positions in the parameter records, in gauge order
GAUGE_FIELDS = ("x_g_1", "x_g_2", "x_g_3", "x_g_4")


def gauge_positions(p) -> tuple:
    """The gauge abscissae (m) of a record with the fields :data:`GAUGE_FIELDS`."""
    return tuple(float(getattr(p, f)) for f in GAUGE_FIELDS)


def validate_gauges(p) -> None:
    """Each gauge on its link: ``0 <= x_g <= l`` of the link it is on (the range check of
    the record gives ``x_g >= 0``). Raises ``ValueError`` naming the parameter."""
    for name, link in zip(GAUGE_FIELDS, GAUGE_LINK):
        x, l = getattr(p, name), getattr(p, f"l{link + 1}")
        if x > l:
            raise ValueError(f"parameter {name} = {x!r} m must be <= l{link + 1} = {l!r} m "
                             f"(the gauge lies on link {link + 1})")


def curvatures(arm, x_g) -> np.ndarray:
    """``phi_ij''(x_g)`` (1/(m kg^0.5)) of the two modes of each gauge's link: (4, n_e)."""
    return np.array([arm.modes[i].eval(x, 2) for i, x in zip(GAUGE_LINK, x_g)])


def gauge_strain(arm, q, x_g) -> np.ndarray:
    """Surface bending strain ``-thick_i/2 w_i''(x_g)`` at each gauge (4,), readable form."""
    q = np.asarray(q, float)
    qf = q[arm.N:].reshape(arm.N, arm.n_e)
    return np.array([-(0.5 * arm.thick[i]) * float(arm.modes[i].eval(x, 2) @ qf[i])
                     for i, x in zip(GAUGE_LINK, x_g)])


class GaugeConstants(NamedTuple):
    """Per gauge: its half thickness c, the curvatures k1, k2 of its link's two modes at
    the gauge, and the index of its link's first modal coordinate in x = [q; q']."""
    c: tuple
    k1: tuple
    k2: tuple
    j: tuple


def gauge_constants(arm, x_g) -> GaugeConstants:
    """The constants of :func:`gauge_strain_floats` (two modes per link)."""
    K = curvatures(arm, x_g)
    return GaugeConstants(c=tuple(0.5 * float(arm.thick[i]) for i in GAUGE_LINK),
                          k1=tuple(float(v) for v in K[:, 0]),
                          k2=tuple(float(v) for v in K[:, 1]),
                          j=tuple(arm.N + i * arm.n_e for i in GAUGE_LINK))


def gauge_strain_floats(gc: GaugeConstants, x) -> tuple:
    """:func:`gauge_strain` in floats from the constants: ``-c (k1 d_i1 + k2 d_i2)``."""
    return tuple(-(c * (k1 * x[j] + k2 * x[j + 1]))
                 for c, k1, k2, j in zip(gc.c, gc.k1, gc.k2, gc.j))
