"""Parameter record of the controller FMU: gains of Lin & Fu section 3, switches, the edge,
and the controller's own nominal copy of the arm (``nom_*``).

Standard library and :mod:`fmus.params` only: the scenario loader checks records against
it without loading numpy or scipy. Every field carries its unit, meaning, valid range and
the source of its default (``fmus.params.param``); the FMU exposes them one by one.

The ``nom_*`` fields are the plant record's fields (``fmus.plant.model.PlantParams``, less
the initial angles and the strain-gauge thicknesses) with the defaults of the plant's lab
arm ``LAB_ARM``; ``tests/controller/test_controller_params.py`` ties them to the plant
record (names, order, types, defaults, units and ranges).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from ..params import param

_CHOSEN = "chosen (readme: default gains)"
_ABLATION = "ablation switch of the paper scenario (readme: deviations); "
_AS_PROCESS = "as the process FMU"
_WORKSPACE = "scenarios: r_t in [-0.1, 0.1] m"
_LAB_ARM = "the plant's default arm LAB_ARM (sources in fmus/plant/readme.md)"

#: plant fields the nominal model does not need (initial angles, strain-gauge thickness)
NOMINAL_SKIP = ("q_r0_1", "q_r0_2", "thick1", "thick2")


@dataclass(frozen=True)
class ControllerParams:
    """Flat parameter record of the controller (SI units). See ``readme.md`` for the
    reasoning behind the defaults."""

    # -- sampling and the slow law (eq. 25-36)
    T: float = param(1.0 / 300.0, "s", "sample period of the control law",
                     source="paper section 4: 300 Hz", lo=0.0, lo_open=True)
    K_r: float = param(5.0, "1/s", "K_r of eq. 26: s = de_t + K_r e_t",
                       source=_CHOSEN, lo=0.0, lo_open=True)
    K_p: float = param(30.0, "N.s/m", "K_p of eq. 28: tangential feedback -K_p s",
                       source=_CHOSEN, lo=0.0, lo_open=True)
    Gamma1_inv: float = param(10.0, "m2.s3", "Gamma_1^-1 of eq. 36 (scalar times identity); "
                                             "0 freezes theta_hat1", source=_CHOSEN, lo=0.0)
    Gamma2_inv: float = param(300.0, "kg.m2.s2",
                              "Gamma_2^-1 of eq. 29 (scalar times identity); "
                              "0 freezes theta_hat2", source=_CHOSEN, lo=0.0)
    sigma1: float = param(5.0e-4, "1/(m2.s4)", "sigma of Remark 2 in the force adaptation eq. 36",
                          source=_CHOSEN, lo=0.0)
    sigma2: float = param(2.0e-5, "1/(kg.m2.s3)",
                          "sigma of Remark 2 in the motion adaptation eq. 29",
                          source=_CHOSEN, lo=0.0)
    lambda_d: float = param(2.0, "N", "desired contact normal force lambda_d of eq. 33",
                            source="paper section 4 (simulation: 2.0 N)", lo=0.0)
    K_dn: float = param(0.0, "N.s/m", "added normal damping f_mn -= K_dn dr_n (deviation for "
                                      "the compliant contact; 0 = the paper's eq. 33)",
                        source="readme: deviations", lo=0.0)
    v_reg: float = param(1.0e-3, "m/s", "regularization speed of the cutting-force direction "
                                        "sgn(dr_td) -> clip(dr_td / v_reg, -1, 1)",
                         source="as the process model (process v_reg)", lo=0.0, lo_open=True)

    # -- switches
    fast_enabled: int = param(1, "1", "1: fast-subsystem law eq. 39 on; 0: tau_f = 0",
                              source=_ABLATION + "0 leaves the slow law alone", lo=0, hi=1)
    adaptive_enabled: int = param(1, "1", "1: adaptation eq. 29/36 on; 0: Gamma^-1 = 0 "
                                          "(theta_hat frozen at the nominal value)",
                                  source=_ABLATION + "0 is the law with the nominal parameters",
                                  lo=0, hi=1)
    deflected_kinematics: int = param(1, "1", "1: r, dr and J_rq_r of the slow law from the "
                                              "measured deflections (eq. 8 with J_rq_f); 0: "
                                              "rigid kinematics q_f = 0 (the eps -> 0 slow "
                                              "variables)",
                                      source="readme: slow variables", lo=0, hi=1)
    compute_delay: int = param(0, "1", "1: the torque computed from the samples at kT is "
                                       "applied from (k+1)T (a controller computing between "
                                       "samples); 0: from kT",
                               source="0: the paper's law (readme: deviations, one-sample "
                                      "delay)", lo=0, hi=1)

    # -- fast law eq. 39 (LQR weights) and its design workspace
    fast_E_max: float = param(1.0e-4, "N.m", "LQR (eq. 39): vibration energy weighted as 1 "
                                             "(Bryson scale of eta)",
                              source=_CHOSEN, lo=0.0, lo_open=True)
    fast_tau_max: float = param(0.5, "N.m", "LQR (eq. 39): fast torque tau_f weighted as 1",
                                source=_CHOSEN, lo=0.0, lo_open=True)
    fast_dtau_max: float = param(50.0, "N.m/s", "LQR (eq. 39): torque rate d tau_f/dt "
                                                "weighted as 1",
                                 source=_CHOSEN, lo=0.0, lo_open=True)
    fast_beta: float = param(1.0, "1/s", "LQR prescribed degree of stability: all poles of "
                                         "eq. 40 left of -fast_beta", source=_CHOSEN, lo=0.0)
    ws_r_t_lo: float = param(-0.1, "m", "workspace of the fast design (edge points r_n = 0): "
                                        "lowest r_t", source=_WORKSPACE)
    ws_r_t_hi: float = param(0.1, "m", "workspace of the fast design (edge points r_n = 0): "
                                       "highest r_t", source=_WORKSPACE)
    elbow: int = param(1, "1", "inverse-kinematics branch for the design points: "
                               "1 = q2 > 0, -1 = q2 < 0", source="chosen", lo=-1, hi=1)

    # -- edge (the process FMU's names and meanings, fmus/process/edge.py)
    edge_kind: int = param(0, "1", "edge shape: 0 straight edge x1 = L, 1 circular arc, "
                                   "2 contour (the table edge)",
                           source=_AS_PROCESS, lo=0, hi=2)
    L: float = param(0.85, "m", "straight edge position x1 = L",
                     source="paper section 4: L = 0.85 m")
    c1: float = param(1.05, "m", "arc centre, world x1", source=_AS_PROCESS)
    c2: float = param(0.0, "m", "arc centre, world x2", source=_AS_PROCESS)
    R: float = param(0.2, "m", "arc radius", source=_AS_PROCESS, lo=0.0, lo_open=True)
    #: the contour of edge_kind = 2 (fmus/process/contour.py): a String parameter, the
    #: process's own table (no unit: not in fmus.params.fields, the slave declares it)
    edge: str = dataclasses.field(default="", metadata=dict(
        doc="the contour of edge_kind = 2 as its table, the process's parameter edge "
            "(fmus/process/contour.py)"))

    # -- nominal arm: the plant record's fields and LAB_ARM's values
    nom_l1: float = param(0.6, "m", "nominal model: length of link 1",
                          source=_LAB_ARM, lo=0.0, lo_open=True)
    nom_l2: float = param(0.6, "m", "nominal model: length of link 2",
                          source=_LAB_ARM, lo=0.0, lo_open=True)
    nom_rho1: float = param(1.35, "kg/m", "nominal model: linear mass density of link 1",
                            source=_LAB_ARM, lo=0.0, lo_open=True)
    nom_rho2: float = param(0.864, "kg/m", "nominal model: linear mass density of link 2",
                            source=_LAB_ARM, lo=0.0, lo_open=True)
    nom_EI1: float = param(287.08333333333337, "N.m2",
                           "nominal model: flexural rigidity of link 1",
                           source=_LAB_ARM, lo=0.0, lo_open=True)
    nom_EI2: float = param(117.58933333333334, "N.m2",
                           "nominal model: flexural rigidity of link 2",
                           source=_LAB_ARM, lo=0.0, lo_open=True)
    nom_m_h2: float = param(1.3, "kg", "nominal model: mass of hub 2 (elbow drive), at the tip "
                                       "of link 1", source=_LAB_ARM, lo=0.0)
    nom_J_h1: float = param(2.5e-4, "kg.m2", "nominal model: inertia of hub 1, rotating with "
                                             "link 1's root frame", source=_LAB_ARM, lo=0.0)
    nom_J_h2: float = param(1.0e-3, "kg.m2", "nominal model: inertia of hub 2, rotating with "
                                             "link 2's root frame", source=_LAB_ARM, lo=0.0)
    nom_m_p: float = param(0.5, "kg", "nominal model: payload (tool) mass at the tip of link 2",
                           source=_LAB_ARM, lo=0.0)
    nom_J_p: float = param(2.0e-4, "kg.m2", "nominal model: payload (tool) inertia about the "
                                            "tip of link 2", source=_LAB_ARM, lo=0.0)
    nom_zeta: float = param(0.01, "1", "nominal model: modal viscous damping ratio of every "
                                       "flexible mode", source=_LAB_ARM, lo=0.0)
    nom_J_m1: float = param(0.7356416, "kg.m2", "nominal model: reflected rotor inertia of "
                                                "drive 1, n^2 J_rotor, on theta_1",
                            source=_LAB_ARM, lo=0.0)
    nom_J_m2: float = param(0.449, "kg.m2", "nominal model: reflected rotor inertia of drive 2, "
                                            "n^2 J_rotor, on theta_2", source=_LAB_ARM, lo=0.0)
    nom_gravity: int = param(0, "1", "nominal model: 1: gravity 9.81 m/s2 along -x2; 0: none",
                             source=_LAB_ARM, lo=0, hi=1)


#: fields whose value must be 0 or 1 (a range cannot say "integer")
SWITCHES = ("fast_enabled", "adaptive_enabled", "deflected_kinematics", "compute_delay",
            "nom_gravity")
