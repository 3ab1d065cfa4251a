"""Build pd_native/ (the tutorial's controller in C: the hooks of fmus/native/role.h) on the
product's FMI layer into PDNative.fmu, as the native roles are built; its modelDescription
declares the Controller role's names and units."""
from __future__ import annotations

import sys
from pathlib import Path

from fmus.units import UNITS
from orchestration.build import native

PARAMETERS = [("l1", "m", 0.6), ("l2", "m", 0.6), ("L", "m", 0.85), ("lambda_d", "N", 2.0),
              ("K_f", None, 0.5), ("K_i", "1/s", 5.0), ("D_n", "N.s/m", 20.0),
              ("K_t", "N/m", 4000.0), ("D_t", "N.s/m", 200.0), ("K_ti", None, 20000.0)]
INPUTS = [("q_r[1]", "rad"), ("q_r[2]", "rad"), ("dq_r[1]", "rad/s"), ("dq_r[2]", "rad/s")] \
    + [(f"q_f[{i}]", None) for i in range(1, 5)] + [(f"dq_f[{i}]", None) for i in range(1, 5)] \
    + [("lambda", "N"), ("f_t", "N"), ("r_td", "m"), ("dr_td", "m/s"), ("ddr_td", "m/s2")] \
    + [("x_tip[1]", "m"), ("x_tip[2]", "m"), ("v_tip[1]", "m/s"), ("v_tip[2]", "m/s")]
OUTPUTS = [("tau[1]", "N.m"), ("tau[2]", "N.m")]


def _real(unit, start=None):
    attrs = (f' unit="{unit}"' if unit else "") + (f' start="{start!r}"' if start is not None else "")
    return f"<Real{attrs}/>"


def model_description() -> str:
    rows = [f'<ScalarVariable name="{n}" valueReference="{vr}" causality="parameter" '
            f'variability="fixed">{_real(u, s)}</ScalarVariable>'
            for vr, (n, u, s) in enumerate(PARAMETERS)]
    rows += [f'<ScalarVariable name="{n}" valueReference="{len(PARAMETERS) + k}" '
             f'causality="input" variability="continuous">{_real(u, 0.0)}</ScalarVariable>'
             for k, (n, u) in enumerate(INPUTS)]
    first_out = len(PARAMETERS) + len(INPUTS)
    rows += [f'<ScalarVariable name="{n}" valueReference="{first_out + k}" causality="output" '
             f'variability="continuous" initial="calculated">{_real(u)}</ScalarVariable>'
             for k, (n, u) in enumerate(OUTPUTS)]
    inputs = " ".join(str(len(PARAMETERS) + k + 1) for k in range(len(INPUTS)))
    outs = [first_out + k + 1 for k in range(len(OUTPUTS))]
    units = sorted({u for _, u, *_ in PARAMETERS + INPUTS + OUTPUTS if u})
    unit_defs = "".join(f'<Unit name="{u}"><BaseUnit '
                        + " ".join(f'{b}="{e}"' for b, e in UNITS[u].items()) + "/></Unit>"
                        for u in units)
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PDNative"
  guid="{{5d1f0c52-8a4e-4b55-9a1e-6b0c3f2d7e10}}" generationTool="deburr swap tests"
  variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="PDNative" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true" canSerializeFMUstate="true">
    <SourceFiles><File name="model.c"/><File name="fmi2.c"/><File name="params.c"/></SourceFiles>
  </CoSimulation>
  <UnitDefinitions>{unit_defs}</UnitDefinitions>
  <ModelVariables>{"".join(rows)}</ModelVariables>
  <ModelStructure>
    <Outputs>{"".join(f'<Unknown index="{i}" dependencies="{inputs}"/>' for i in outs)}</Outputs>
    <InitialUnknowns>{"".join(f'<Unknown index="{i}"/>' for i in outs)}</InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"""


def build_pd_native(dest: Path) -> Path | None:
    """``dest/PDNative.fmu``; None without a C compiler (or off Linux)."""
    if native.find_c_compiler() is None or not sys.platform.startswith("linux"):
        return None
    return native.build_folder(Path(__file__).with_name("pd_native"), "PDNative", dest,
                               md=model_description().encode(),
                               platforms=[native.host_platform()])
