"""Parameter record of the Trajectory FMU (``TrajectoryParams``): the desired cutting force,
the feed of eq. 4, the sample period, the excitation of Remark 1 and the hosts' input age, each
field with its unit, valid range and the source of its default; ``validate``.

Only the standard library and ``fmus.params``: the scenario loader reads this record without
loading the law.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..params import param, check


@dataclass(frozen=True)
class TrajectoryParams:
    """Parameters of the trajectory FMU (SI units)."""
    f_td: float = param(0.5, "N", "desired tangential cutting force",
                        source="paper section 4 (simulation): f_td = 0.5 N", lo=0.0)
    b3: float = param(0.1, "N", "threshold force b3 of eq. 3 (known to the trajectory law)",
                      lo=0.0, source="same value as the process parameter b3")
    v0: float = param(0.005, "m/s", "default feed rate of eq. 4 (when f_t - b3 <= v_e)",
                      lo=0.0, source="chosen: the slowest burr-section feed of the process "
                                     "defaults (5 mm/s)")
    v_e: float = param(0.02, "N", "offset v_e > 0 of eq. 4: the force-adaptive branch needs "
                                  "f_t - b3 > v_e", lo=0.0, lo_open=True,
                       source="chosen: 5 % of f_td - b3 (detects feeds >= 1 mm/s at b1 = 20)")
    T: float = param(1.0 / 300.0, "s", "sample period", lo=0.0, lo_open=True,
                     source="paper section 4: sampling rate 300 Hz")
    pe_amp: float = param(0.0, "m", "amplitude alpha of the persistently exciting term "
                                    "(Remark 1); 0 = off", lo=0.0,
                          source="default off; e.g. 1e-4 m (its speed 2 pi f a must stay "
                                 "below the feed)")
    pe_freq: float = param(2.0, "Hz", "frequency of the persistently exciting term", lo=0.0,
                           source="chosen: well below the 300 Hz sampling")
    r_t0: float = param(-0.08, "m", "r_td reported before the first sample (initialization)",
                        source="chosen: the tool start of the default scenario")
    modify: int = param(1, "1", "1 = on-line modification (eq. 4); 0 = constant feed v0 "
                                "(ablation)", lo=0, hi=1, source="paper eq. 4")
    input_age: float = param(0.0, "s", "age of the inputs r_t, dr_t, f_t at a sample (<= T): "
                                       "eq. 4 anchors on r_t + input_age dr_td; 0 where the "
                                       "host passes the process outputs of the sample instant "
                                       "(Gauss-Seidel), the process's communication step in a "
                                       "Jacobi-type host (e.g. libcosim)", lo=0.0,
                             source="0: eq. 4 as published (readme: hosts that pass on old "
                                    "inputs)")
    stamped: int = param(0, "1", "1: the inputs' age at a sample is the sample instant less "
                                 "their stamp t_s (any host's coupling order); 0: input_age",
                         lo=0, hi=1, source="0: eq. 4 as published (readme: hosts that pass on "
                                            "old inputs)")

    v_max: float = param(0.1, "m/s", "largest feed the hold commands, abs(dr_td) <= v_max (the "
                                     "end of eq. 5's interval moved back to it)",
                         lo=0.0, lo_open=True,
                         source="chosen: 5x the fastest feed of the paper's burr sections "
                                "(20 mm/s at b1 = 20 N.s/m), 2.5x the fastest transient of "
                                "the shipped scenarios (40 mm/s); readme: bounds")
    e_max: float = param(5e-4, "m", "largest lead or lag of the tool on its reference that "
                                    "eq. 4 anchors on, abs(r_t - r_td) <= e_max at a sample",
                         lo=0.0, lo_open=True,
                         source="chosen: 4.5x the largest of the shipped scenarios "
                                "(0.111 mm, the Jacobi start); readme: bounds")
    r_t_end: float = param(0.1, "m", "r_t where the cut ends: the hold brings the tool to rest "
                                     "there and holds it (readme: the end of the cut)",
                           source="chosen: the end of the paper edge's burr profile (process "
                                  "defaults: burr on -0.1 m <= r_t < 0.1 m)")
    a_stop: float = param(0.05, "m/s2", "deceleration of the feed before r_t_end",
                          lo=0.0, lo_open=True,
                          source="chosen: from the fastest burr-section feed (20 mm/s) to rest "
                                 "within 4 mm and 0.4 s, slow for the tangential loop "
                                 "(K_r = 20 1/s)")
    tau_stop: float = param(0.1, "s", "time constant of the last approach to r_t_end: the "
                                      "feed there about the distance left / tau_stop",
                            lo=0.0, lo_open=True,
                            source="chosen: 30 periods T, slow for the tangential loop "
                                   "(K_r = 20 1/s); readme: the end of the cut")

def validate(p: TrajectoryParams) -> None:
    """Raise ``ValueError`` naming the first invalid parameter."""
    check(p)
    if p.modify != int(p.modify):
        raise ValueError(f"parameter modify = {p.modify!r} must be 0 or 1")
    if p.stamped != int(p.stamped):
        raise ValueError(f"parameter stamped = {p.stamped!r} must be 0 or 1")
    if p.stamped and p.input_age != 0.0:
        raise ValueError(f"parameter input_age = {p.input_age!r} s must be 0 with stamped = 1 "
                         "(the stamp gives the inputs' age)")
    if not p.input_age <= p.T:
        raise ValueError(f"parameter input_age = {p.input_age!r} s must be <= T = {p.T!r} s "
                         "(the hold reaches back one period)")
    if not p.f_td > p.b3:
        raise ValueError(f"parameter f_td = {p.f_td!r} N must be > b3 = {p.b3!r} N "
                         "(eq. 4 would command no or a backward feed)")
