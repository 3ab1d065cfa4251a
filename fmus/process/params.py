"""Parameter record of the Process FMU (``ProcessParams``): the edge geometry, the compliant
contact, the cutting force of eq. 2 and the burr profile, each field with its unit, valid range
and the source of its default; ``validate``.

Only the standard library and ``fmus.params``: the scenario loader reads this record without
loading numpy.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from ..params import param, check

#: the most burr sections a record describes (fields section_end_i, burr_height_i)
N_SECTIONS_MAX = 4


@dataclass(frozen=True)
class ProcessParams:
    """Parameters of the process FMU (SI units). See ``readme.md`` for the reasoning."""

    # -- edge geometry (edge.py)
    edge_kind: int = param(0, "1", "edge shape: 0 straight edge x1 = L, 1 circular arc, "
                                   "2 contour (the table edge)",
                           source="paper section 4 (straight edge); arc and contour added here",
                           lo=0, hi=2)
    L: float = param(0.85, "m", "straight edge position x1 = L",
                     source="paper section 4: L = 0.85 m")
    c1: float = param(1.05, "m", "arc centre, world x1",
                      source="chosen: the arc touches the straight edge x1 = 0.85 m at x2 = 0")
    c2: float = param(0.0, "m", "arc centre, world x2", source="chosen (see c1)")
    R: float = param(0.2, "m", "arc radius (workpiece = the disc)", lo=0.0, lo_open=True,
                     source="chosen: curvature visible over the ~0.2 m deburring path")

    # -- compliant contact
    k_e: float = param(2.0e4, "N/m", "contact stiffness: normal force per chamfer depth",
                       lo=0.0, lo_open=True,
                       source="reasoned: lambda_d = 2 N (paper section 4) gives a 0.1 mm chamfer")
    c_e: float = param(200.0, "N.s/m", "contact damping", lo=0.0,
                       source="reasoned: damping ratio 0.71 for a 1 kg tip mass "
                              "(c_e = 2 * 0.707 * sqrt(k_e * 1 kg))")

    # -- cutting force, eq. 2
    k_b: float = param(8.0e8, "N.s/m3", "b1 per unit burr cross-section: b1 = k_b A_b", lo=0.0,
                       source="chosen: b1 = 20..80 N.s/m, feeds 5..20 mm/s at f_td = 0.5 N "
                              "(paper section 4 force scale)")
    burr_thickness: float = param(5.0e-5, "m", "burr thickness (A_b = h * thickness)", lo=0.0,
                                  source="chosen: below the 0.1 mm chamfer depth (paper "
                                         "section 2, after [2])")
    b2: float = param(0.0, "N.s/m", "process parameter b2 of eq. 2 (normal velocity)", lo=0.0,
                      source="paper eq. 3 after [25]: b2 negligibly small")
    b3: float = param(0.1, "N", "threshold force b3 of eq. 2 (P_th / (w R))", lo=0.0,
                      source="chosen: 20 % of f_td = 0.5 N (paper section 4)")
    v_reg: float = param(1.0e-3, "m/s",
                         "speed below which the direction of the cutting force is "
                         "regularized (sgn(v) -> v / v_reg)", lo=0.0, lo_open=True,
                         source="chosen: 1/5 of the slowest feed; slope b3/v_reg = 100 N.s/m")

    # -- burr profile h(r_t): n_sections flat sections from burr_start
    n_sections: int = param(4, "1", "number of burr sections used (1..4)", lo=1,
                            hi=N_SECTIONS_MAX, source="chosen")
    burr_start: float = param(-0.1, "m", "r_t where burr section 1 begins",
                              source="chosen: before the tool start r_t = -0.08 m")
    section_end_1: float = param(-0.04, "m", "r_t where burr section 1 ends", source="chosen")
    section_end_2: float = param(0.0, "m", "r_t where burr section 2 ends", source="chosen")
    section_end_3: float = param(0.03, "m", "r_t where burr section 3 ends", source="chosen")
    section_end_4: float = param(0.1, "m", "r_t where burr section 4 ends", source="chosen")
    burr_height_1: float = param(0.5e-3, "m", "burr height in section 1", lo=0.0,
                                 source="chosen: b1 = 20 N.s/m, feed 20 mm/s")
    burr_height_2: float = param(1.0e-3, "m", "burr height in section 2", lo=0.0,
                                 source="chosen: b1 = 40 N.s/m, feed 10 mm/s")
    burr_height_3: float = param(2.0e-3, "m", "burr height in section 3", lo=0.0,
                                 source="chosen: b1 = 80 N.s/m, feed 5 mm/s")
    burr_height_4: float = param(0.8e-3, "m", "burr height in section 4", lo=0.0,
                                 source="chosen: b1 = 32 N.s/m, feed 12.5 mm/s")
    #: optional CSV table (r_t [m], h [m]) replacing the sections; '' = use the sections.
    #: A string (FMI String parameter): not in ``params.fields`` (no unit), checked by ``validate``.
    burr_table: str = dataclasses.field(default="", metadata=dict(
        doc="path of a CSV file of (r_t [m], burr height [m]) rows replacing the burr "
            "sections; empty = use the sections"))
    #: the contour of edge_kind = 2 as its table (fmus/process/contour.py): a String
    #: parameter, so that the curve travels with the system file to every host
    edge: str = dataclasses.field(default="", metadata=dict(
        doc="the contour of edge_kind = 2 as its table: 'left' or 'right' (the side of the "
            "material along the direction of travel), then '; line x0 y0 x1 y1' and "
            "'; arc cx cy R a0 phi' rows in metres and radians, in the order of travel"))
    #: the burr profile as a table in the value itself (no file): 's h; s h; ...'
    burr_profile: str = dataclasses.field(default="", metadata=dict(
        doc="burr profile as a table in the value: 'r_t h; r_t h; ...' rows in metres "
            "(r_t increasing, h >= 0, linear between rows, 0 outside) replacing the burr "
            "sections; empty = use the sections"))


def section_ends(p: ProcessParams) -> list[float]:
    """The ends of the first ``n_sections`` burr sections."""
    return [getattr(p, f"section_end_{i}") for i in range(1, int(p.n_sections) + 1)]


def section_heights(p: ProcessParams) -> list[float]:
    """The burr heights of the first ``n_sections`` sections."""
    return [getattr(p, f"burr_height_{i}") for i in range(1, int(p.n_sections) + 1)]


def validate(p: ProcessParams) -> None:
    """Raise ``ValueError`` naming the first invalid parameter."""
    check(p)
    for name in ("edge_kind", "n_sections"):
        v = getattr(p, name)
        if v != int(v):
            raise ValueError(f"parameter {name} = {v!r} must be an integer")
    prev_name, prev = "burr_start", p.burr_start
    for i, end in enumerate(section_ends(p), start=1):
        if not end > prev:
            raise ValueError(f"parameter section_end_{i} = {end!r} m must be > {prev_name} = "
                             f"{prev!r} m (section boundaries must increase)")
        prev_name, prev = f"section_end_{i}", end
    if not isinstance(p.burr_table, str):
        raise ValueError(f"parameter burr_table = {p.burr_table!r} must be a file path string")
    for name in ("edge", "burr_profile"):
        if not isinstance(getattr(p, name), str):
            raise ValueError(f"parameter {name} = {getattr(p, name)!r} must be a string")
    if p.burr_table and p.burr_profile:
        raise ValueError("parameters burr_table and burr_profile are both set: give the burr "
                         "profile once")
