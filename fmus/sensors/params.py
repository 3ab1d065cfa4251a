"""Parameter record of the Sensors FMU: the measurement chain between the arm and the
controller (strain gauges with their amplifier, joint encoders behind the gears, the force
sensor), its switches and its noise seed, and its own copy of the plant's fields that define
the mode shapes and the gauges (the gauges' calibration: the plant's defaults).

Standard library, :mod:`fmus.params` and the plant's record only: the scenario loader checks
records against it without loading numpy or scipy. The plant fields are copied from the plant
record (default, unit, meaning, range; ``tests/sensors/test_sensors_model.py`` checks it).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from ..params import param
from ..plant.params import PlantFmuParams

_PAPER_T = "paper section 4: the control law sampled at 300 Hz"
_SWITCH = "ablation switch (readme: imperfections); default on"
_PLANT = "the plant's default (fmus/plant/params.py): the calibration of the gauges"
_PLANT_FIELDS = {f.name: f for f in dataclasses.fields(PlantFmuParams)}


def _plant(name: str):
    """The plant record's field ``name`` (default, unit, meaning, range), sourced as the
    plant's default."""
    m = _PLANT_FIELDS[name].metadata
    return param(_PLANT_FIELDS[name].default, m["unit"], m["doc"], source=_PLANT, lo=m["lo"],
                 lo_open=m["lo_open"], hi=m["hi"], hi_open=m["hi_open"])

# Strain-gauge channel: a foil gauge (gauge factor 2.0, constantan) in a quarter bridge fed
# with 5 V by a TI INA125 bridge amplifier, input noise 38 nV/sqrt(Hz) (INA125 datasheet,
# SBOS060, RTI at 1 kHz), over the 150 Hz Nyquist band of the 300 Hz loop (an anti-alias
# filter there; noise bandwidth pi/2 times the cut-off of a first-order filter)
_EN, _V_EX, _GF, _F_BW = 38e-9, 5.0, 2.0, 150.0
_SIGMA_EPS = _EN * math.sqrt(0.5 * math.pi * _F_BW) / (_V_EX * _GF / 4.0)
_INA125 = ("TI INA125 datasheet (SBOS060): 38 nV/sqrt(Hz) RTI; quarter bridge, gauge factor "
           "2.0, 5 V excitation, first-order 150 Hz anti-alias band: e_n sqrt(pi/2 f) / "
           "(V_ex GF / 4)")
_NANO17 = "ATI Nano17 (SI-12-0.12) datasheet: Fx, Fy resolution 1/320 N (taken as 1 sigma)"
_HEDS = "Avago/HP HEDS-5500 datasheet: 500 counts per revolution on the motor shaft"


@dataclass(frozen=True)
class SensorsParams:
    """Flat parameter record of the Sensors FMU (SI units; readme: parameters)."""

    # -- sampling, seed, switches
    T: float = param(1.0 / 300.0, "s", "sample period of the measurement (the controller's T)",
                     source=_PAPER_T, lo=0.0, lo_open=True)
    seed: int = param(0, "1", "seed of every noise source (the same seed: the same noise)",
                      source="chosen", lo=0)
    noise: int = param(1, "1", "1: gauge and force-sensor noise on; 0: off", source=_SWITCH,
                       lo=0, hi=1)
    quantization: int = param(1, "1", "1: encoder quantization on; 0: exact joint angles",
                              source=_SWITCH, lo=0, hi=1)
    force_filter: int = param(1, "1", "1: the force sensor's first-order low-pass on; 0: off",
                              source=_SWITCH, lo=0, hi=1)
    stamped: int = param(0, "1", "1: a sample whose force signals (stamp t_s, the time of the "
                                 "tool state they describe) are older than the sample instant "
                                 "is refused (a Jacobi-type host: readme, hosts); 0: no check",
                         source="chosen: the sensed cell's loop does not tolerate the extra "
                                "exchange of delay (readme, hosts)", lo=0, hi=1)
    # -- strain gauges -> modal coordinates
    sigma_eps: float = param(_SIGMA_EPS, "1", "strain noise of each gauge channel, 1 sigma",
                             source=_INA125, lo=0.0)
    f_c_modal: float = param(10.0, "Hz", "cut-off of the first-order low-pass of the modal "
                                         "rates (backward difference of q_f)",
                             source="chosen (readme: rate filters)", lo=0.0, lo_open=True)
    # -- encoders and joint rates
    counts_per_rev: float = param(500.0, "1", "encoder lines per motor revolution",
                                  source=_HEDS, lo=1.0)
    decoding: float = param(4.0, "1", "quadrature decoding factor (x4: both edges of both "
                                      "channels)", source=_HEDS + ", x4 decoding", lo=1.0)
    gear_1: float = param(128.0, "1", "gear ratio of joint 1 (motor turns per joint turn)",
                          source="paper section 4: D.C. motor with ratio 128:1", lo=0.0,
                          lo_open=True)
    gear_2: float = param(100.0, "1", "gear ratio of joint 2",
                          source="paper section 4: D.C. brushless motor, gear ratio 100:1",
                          lo=0.0, lo_open=True)
    f_c_joint: float = param(100.0, "Hz", "cut-off of the first-order low-pass of the joint "
                                         "rates (backward difference of the encoder angle)",
                             source="chosen (readme: rate filters)", lo=0.0, lo_open=True)
    # -- force sensor
    sigma_force: float = param(1.0 / 320.0, "N", "force-sensor noise of each component, "
                                                 "1 sigma", source=_NANO17, lo=0.0)
    f_c_force: float = param(100.0, "Hz", "cut-off of the force sensor's first-order "
                                          "low-pass (its anti-alias filter)",
                             source="chosen: below the 150 Hz Nyquist frequency of 300 Hz",
                             lo=0.0, lo_open=True)
    offset_lambda: float = param(0.0, "N", "offset of the normal force reading",
                                 source="chosen: the sensor tared before the cut")
    offset_f_t: float = param(0.0, "N", "offset of the cutting force reading",
                              source="chosen: the sensor tared before the cut")
    # -- the plant's fields that define its mode shapes and its gauges (plant defaults)
    l1: float = _plant("l1")
    l2: float = _plant("l2")
    rho1: float = _plant("rho1")
    rho2: float = _plant("rho2")
    EI1: float = _plant("EI1")
    EI2: float = _plant("EI2")
    m_h2: float = _plant("m_h2")
    J_h2: float = _plant("J_h2")
    m_p: float = _plant("m_p")
    J_p: float = _plant("J_p")
    thick1: float = _plant("thick1")
    thick2: float = _plant("thick2")
    x_g_1: float = _plant("x_g_1")
    x_g_2: float = _plant("x_g_2")
    x_g_3: float = _plant("x_g_3")
    x_g_4: float = _plant("x_g_4")


#: the fields that are the plant's (same name, default, unit and range as in PlantFmuParams)
PLANT_FIELDS = ("l1", "l2", "rho1", "rho2", "EI1", "EI2", "m_h2", "J_h2", "m_p", "J_p",
                "thick1", "thick2", "x_g_1", "x_g_2", "x_g_3", "x_g_4")
