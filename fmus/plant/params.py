"""Parameter records of the plant: the two-link arm (``PlantParams``) and the Plant FMU's
record (``PlantFmuParams``: the arm plus its integrator setting and its drives' limits), with
units, valid ranges
and the source of every default; the two named parameter sets ``LAB_ARM`` and
``REFERENCE_DE_LUCA``; ``validate``.

Only the standard library, ``fmus.params`` and ``fmus.startpose``: the scenario parser
reads these records without loading numpy or scipy.
"""
from __future__ import annotations

import dataclasses

from ..params import param, check
from ..startpose import Q_R as _Q_R0

# The defaults of the record are LAB_ARM, the default lab arm of the deburring scenarios.
# No published two-link flexible arm with reach >= 1.1 m and a complete parameter set was
# found; it is built from a chosen, documented geometry, handbook aluminium data and a
# published servo / harmonic-drive table (sources per field below).
_AL = "aluminium 6061-T6 handbook data (ASM Handbook vol. 2): E = 68.9 GPa, 2700 kg/m3"
_ROBOMECH = ("Njeri, Sasaki & Matsushita, ROBOMECH J. 5:28 (2018), Table 2: servo T511-012EL8 "
             "rotor 3.7e-5 kg m2, mass 0.95 kg; harmonic drive CSF-17-100 7.9e-6 kg m2")
_E_AL = 68.9e9
_RHO_AL = 2700.0
_B1, _H1 = 0.050, 0.010     # link 1 strip: 50 mm high (vertical), 10 mm thick (in plane)
_B2, _H2 = 0.040, 0.008     # link 2 strip: 40 mm high, 8 mm thick
_J_ROT = 3.7e-5 + 7.9e-6    # rotor + harmonic-drive inertia at the motor shaft (kg m2)
# the drives' limits: the rated torque of the same servo (the only torque of that table; a
# continuous rating), and a chosen motor-side friction (that table gives none)
_T_RATED = 0.34             # N m, T511-012EL8 rated torque at the motor shaft
_TORQUE = ("rated torque 0.34 N m of the servo T511-012EL8 (Njeri, Sasaki & Matsushita, "
           "ROBOMECH J. 5:28 (2018), Table 2)")
_FC_MOTOR = 0.01            # N m: Coulomb friction at the motor shaft (3 % of rated torque)
_FV_MOTOR = 1.0e-5          # N m s/rad: viscous friction at the motor shaft
_FRICTION = ("motor-side friction chosen (the cited drive table gives none): Coulomb 0.01 N m "
             "(3 % of the servo's rated 0.34 N m), viscous 1e-5 N m s/rad; readme, Drives")
_GAUGES = ("chosen: the two gauges of a link straddle the curvature node of its second mode "
           "(fmus/plant/readme.md, strain gauges: condition numbers)")
_GEO = "chosen: l1 = l2 = 0.6 m, reach 1.2 m (edges x1 = 0.85 and 0.96 m reachable bent)"
_START = ("the paper scenario's start: tool on the 0.85 m edge at r_t = -0.08 m, elbow up, "
          "by rigid inverse kinematics (fmus/startpose.py)")


@dataclasses.dataclass(frozen=True)
class PlantParams:
    """Flat parameter record of the two-link flexible arm (the FMU contract).

    Defaults: LAB_ARM. ``REFERENCE_DE_LUCA`` is De Luca & Siciliano's example."""

    l1: float = param(0.6, "m", "length of link 1", source=_GEO, lo=0.0, lo_open=True)
    l2: float = param(0.6, "m", "length of link 2", source=_GEO, lo=0.0, lo_open=True)
    rho1: float = param(_RHO_AL * _B1 * _H1, "kg/m", "linear mass density of link 1",
                        source=f"{_AL}; 50 x 10 mm strip (chosen)", lo=0.0, lo_open=True)
    rho2: float = param(_RHO_AL * _B2 * _H2, "kg/m", "linear mass density of link 2",
                        source=f"{_AL}; 40 x 8 mm strip (chosen)", lo=0.0, lo_open=True)
    EI1: float = param(_E_AL * _B1 * _H1 ** 3 / 12.0, "N.m2", "flexural rigidity of link 1",
                       source=f"{_AL}; 50 x 10 mm strip, in-plane I = b h^3/12",
                       lo=0.0, lo_open=True)
    EI2: float = param(_E_AL * _B2 * _H2 ** 3 / 12.0, "N.m2", "flexural rigidity of link 2",
                       source=f"{_AL}; 40 x 8 mm strip, in-plane I = b h^3/12",
                       lo=0.0, lo_open=True)
    m_h2: float = param(1.3, "kg", "mass of hub 2 (elbow drive), at the tip of link 1",
                        source=f"0.95 kg motor ({_ROBOMECH}) + 0.35 kg gear and clamps (chosen)",
                        lo=0.0)
    J_h1: float = param(2.5e-4, "kg.m2", "inertia of hub 1, rotating with link 1's root frame",
                        source="chosen: 0.3 kg clamp at 40 mm radius", lo=0.0)
    J_h2: float = param(1.0e-3, "kg.m2", "inertia of hub 2, rotating with link 2's root frame",
                        source="chosen: 1.3 kg drive and clamp, radius 40 mm, m r^2/2", lo=0.0)
    m_p: float = param(0.5, "kg", "payload (tool) mass at the tip of link 2",
                       source="chosen: small spindle with grinding wheel", lo=0.0)
    J_p: float = param(2.0e-4, "kg.m2", "payload (tool) inertia about the tip of link 2",
                       source="chosen: 0.5 kg cylinder of radius 28 mm", lo=0.0)
    zeta: float = param(0.01, "1", "modal viscous damping ratio of every flexible mode",
                        source="chosen: typical of bolted aluminium strips (0.5-2 %)", lo=0.0)
    q_r0_1: float = param(_Q_R0[0], "rad", "initial angle of joint 1", source=_START)
    q_r0_2: float = param(_Q_R0[1], "rad", "initial angle of joint 2 (relative to link 1's tip)",
                          source=_START)
    thick1: float = param(_H1, "m", "thickness of link 1 in the bending plane (for strain)",
                          source="chosen geometry (10 mm)", lo=0.0, lo_open=True)
    thick2: float = param(_H2, "m", "thickness of link 2 in the bending plane (for strain)",
                          source="chosen geometry (8 mm)", lo=0.0, lo_open=True)
    J_m1: float = param(128 ** 2 * _J_ROT, "kg.m2",
                        "reflected rotor inertia of drive 1, n^2 J_rotor, on theta_1",
                        source=f"128^2 x (rotor + gear) of {_ROBOMECH}; 128:1 as the paper's arm",
                        lo=0.0)
    J_m2: float = param(100 ** 2 * _J_ROT, "kg.m2",
                        "reflected rotor inertia of drive 2, n^2 J_rotor, on theta_2",
                        source=f"100^2 x (rotor + gear) of {_ROBOMECH}; 100:1 as the paper's arm",
                        lo=0.0)
    gravity: int = param(0, "1", "1: gravity 9.81 m/s2 along -x2; 0: none",
                         source="paper: gravity neglected (arm in a horizontal plane)",
                         lo=0, hi=1)


#: the default lab arm (the record's defaults)
LAB_ARM = PlantParams()

REFERENCE_SOURCE = ("De Luca & Siciliano, IEEE T-SMC 21(4):826-839, 1991, numerical example "
                    "(the reference parameter set); zeta, thickness, rotor inertia and initial "
                    "angles are not part of it")
#: De Luca & Siciliano's reference example, exactly
REFERENCE_DE_LUCA = PlantParams(l1=0.5, l2=0.5, rho1=0.2, rho2=0.2, EI1=1.0, EI2=1.0,
                                m_h2=1.0, J_h1=0.1, J_h2=0.1, m_p=0.1, J_p=0.0005, zeta=0.0,
                                q_r0_1=0.0, q_r0_2=0.0, thick1=0.001, thick2=0.001,
                                J_m1=0.0, J_m2=0.0, gravity=0)

#: gravity acceleration (m/s2) along -x2 when ``gravity = 1``
G_ACC = 9.81
#: the drives' switches of ``PlantFmuParams`` (0 or 1, checked after ``gravity``)
DRIVE_SWITCHES = ("saturation", "friction")


def validate(p: PlantParams) -> None:
    """Range check of every field (``params.check``) plus geometric checks.

    Raises ``ValueError`` naming the parameter."""
    check(p)
    for name in ("gravity", "force_jacobian") + DRIVE_SWITCHES:   # the FMU's record has
        v = getattr(p, name, 0)
        if v not in (0, 1):
            raise ValueError(f"parameter {name} = {v!r} must be 0 or 1")
    for i in (1, 2):
        if getattr(p, f"thick{i}") >= getattr(p, f"l{i}"):
            raise ValueError(f"parameter thick{i} = {getattr(p, f'thick{i}')!r} m must be "
                             f"smaller than l{i} (slender beam)")


@dataclasses.dataclass(frozen=True)
class PlantFmuParams(PlantParams):
    """The arm's parameters plus the FMU's integrator setting and its drives' limits."""
    h_max: float = param(1.0e-3, "s", "largest internal integrator substep; a communication "
                         "step h is split into ceil(h / h_max) equal substeps", lo=0.0,
                         lo_open=True, source="integrator error study in fmus/plant/readme.md")
    integrator: int = param(0, "1", "internal integrator: 0 classical RK4 (4 evaluations per "
                            "substep), 1 Dormand-Prince 8th order on the fixed grid (12)",
                            lo=0, hi=1, source="fmus/plant/readme.md (integrator)")

    # -- the drives' limits (readme, "Drives"): torque saturation and joint friction, both
    # at the joint (output) side of the gears, both off by default (ideal torque sources)
    saturation: int = param(0, "1", "1: each joint torque clipped to [-tau_max_i, tau_max_i]; "
                            "0: ideal drives", source="chosen: off, as the paper's model",
                            lo=0, hi=1)
    tau_max1: float = param(128 * _T_RATED, "N.m", "torque limit of drive 1 at the joint, "
                            "n x motor torque", source=f"128 x {_TORQUE}", lo=0.0)
    tau_max2: float = param(100 * _T_RATED, "N.m", "torque limit of drive 2 at the joint, "
                            "n x motor torque", source=f"100 x {_TORQUE}", lo=0.0)
    friction: int = param(0, "1", "1: Coulomb and viscous joint friction "
                          "f_c_i tanh(dq_r_i / dq_reg) + f_v_i dq_r_i opposes each joint; 0: none",
                          source="chosen: off, as the paper's model", lo=0, hi=1)
    f_c1: float = param(128 * _FC_MOTOR, "N.m", "Coulomb friction of joint 1 (joint side, "
                        "n x motor side)", source=f"128 x {_FRICTION}", lo=0.0)
    f_c2: float = param(100 * _FC_MOTOR, "N.m", "Coulomb friction of joint 2 (joint side, "
                        "n x motor side)", source=f"100 x {_FRICTION}", lo=0.0)
    f_v1: float = param(128 ** 2 * _FV_MOTOR, "N.m.s/rad", "viscous friction of joint 1 "
                        "(joint side, n^2 x motor side)", source=f"128^2 x {_FRICTION}", lo=0.0)
    f_v2: float = param(100 ** 2 * _FV_MOTOR, "N.m.s/rad", "viscous friction of joint 2 "
                        "(joint side, n^2 x motor side)", source=f"100^2 x {_FRICTION}", lo=0.0)
    dq_reg: float = param(1.0e-3, "rad/s", "regularization rate of the Coulomb friction: "
                          "sign(dq) -> tanh(dq / dq_reg)",
                          source="chosen: below the paper scenario's joint rates (5-30 mrad/s); "
                          "readme, Drives", lo=0.0, lo_open=True)
    # -- strain gauges (fmus/plant/gauges.py): positions along their link from its joint
    x_g_1: float = param(0.13, "m", "strain gauge 1 on link 1: distance from joint 1",
                         source=_GAUGES, lo=0.0)
    x_g_2: float = param(0.46, "m", "strain gauge 2 on link 1: distance from joint 1",
                         source=_GAUGES, lo=0.0)
    x_g_3: float = param(0.10, "m", "strain gauge 3 on link 2: distance from joint 2",
                         source=_GAUGES, lo=0.0)
    x_g_4: float = param(0.37, "m", "strain gauge 4 on link 2: distance from joint 2",
                         source=_GAUGES, lo=0.0)
    force_jacobian: int = param(0, "1", "1: F_tip linear in the tool's state over a step, "
                                "F_tip + dF_dx (x_tip - x_tip0) + dF_dv (v_tip - v_tip0) about "
                                "the tool state the force was computed from (inputs dF_dx, "
                                "dF_dv, and its time t_s); 0: F_tip held",
                                lo=0, hi=1, source="Kuebler & Schiehlen 2000, applied-force "
                                "coupling with the interface Jacobian (fmus/plant/readme.md)")
