"""The controller's constant records: :class:`Design`, everything the law needs that does not
change (made by ``design.design``), and :class:`ScalarConstants`, the part of it the scalar law
reads, as plain floats (made by ``scalar.constants``). Records only, no computation: the
design, the reference law and the scalar law all read them.
"""
from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numpy as np

from ..plant.arm import Arm
from ..process.edge import Edge
from .params import ControllerParams


@dataclasses.dataclass(frozen=True)
class Design:
    """Everything the law needs that does not change: see ``design.design``."""
    p: ControllerParams
    arm: Arm                  # the nominal arm
    edge: Edge
    g: float                  # nominal gravity (m/s2)
    theta0: np.ndarray        # nominal theta (initial estimate)
    Kf: np.ndarray            # (4,4) modal stiffness of the nominal arm
    q_design: np.ndarray      # (2,) joint angles of the nominal configuration
    A0: np.ndarray            # (8,8) eq. 38 nominal
    B0: np.ndarray            # (8,2)
    S: np.ndarray             # (10,10) zeta = S xi (LQR / Theorem 3.3 coordinates)
    F: np.ndarray             # (2,8) eq. 39
    G: np.ndarray             # (2,2) eq. 39
    Ad: np.ndarray            # (2,2) ZOH: tau_f[k+1] = Ad tau_f[k] + Bd eta[k]
    Bd: np.ndarray            # (2,8)
    a1: float                 # ZOH of the adaptation: theta1[k+1] = a1 theta1 + b1 (...)
    b1: float
    a2: float
    b2: float
    figures: dict             # calculated figures (Theorem 3.3 margin, etc.)
    scalar: ScalarConstants | None = None   # constants of scalar.step (scalar.constants)


class ScalarConstants(NamedTuple):
    """The constants of ``scalar.step`` as plain floats (from ``scalar.constants``)."""
    arm: Arm               # the nominal arm (its M and C q' + G at the slow point)
    l1: float              # link lengths (m)
    l2: float
    phi11: float           # phi_ij(l_i): tip value of mode j of link i
    phi12: float
    phi21: float
    phi22: float
    dphi11: float          # phi'_1j(l_1): tip slope of mode j of link 1
    dphi12: float
    edge: Edge
    K_r: float
    K_p: float
    lambda_d: float
    K_dn: float
    v_reg: float
    fast_on: bool          # fast_enabled
    deflected: bool        # deflected_kinematics
    g: float               # nominal gravity (m/s2)
    Kf: tuple              # 4 x 4 modal stiffness, rows
    Ad: tuple              # 2 x 2 ZOH of eq. 39: tau_f[k+1] = Ad tau_f[k] + Bd eta[k]
    Bd: tuple              # 2 x 8
    Si1: tuple             # 4 x 4 inverse of the eta1 block of the design scaling S
    Si2: tuple             # 4 x 4 inverse of the eta2 block of S
    a1: float              # ZOH of eq. 36': theta1[k+1] = a1 theta1[k] + b1 (-w1 e_f)
    b1: float
    a2: float              # ZOH of eq. 29: theta2[k+1] = a2 theta2[k] + b2 (w2 s)
    b2: float
    delayed: bool          # compute_delay: the torque of sample k applied from k + 1
