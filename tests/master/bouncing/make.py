"""The bouncing-ball Model Exchange FMU (bouncing.c) built for a test: FMI 2.0 or FMI 3.0,
compiled with the build's C compiler, zipped with its modelDescription."""
from __future__ import annotations

import subprocess
import zipfile
from pathlib import Path

import fmpy

HERE = Path(__file__).resolve().parent
NAME = "BouncingBall"

#: name, value reference, causality, variability, start (None: none), initial
VARIABLES = (
    ("h", 0, "output", "continuous", None), ("v", 1, "output", "continuous", None),
    ("g", 2, "parameter", "fixed", "9.81"), ("e", 3, "parameter", "fixed", "0.7"),
    ("h0", 4, "parameter", "fixed", "1.0"), ("t_kick", 5, "parameter", "fixed", "0.0"),
    ("kick", 6, "parameter", "fixed", "0.0"), ("v_stop", 7, "parameter", "fixed", "0.001"),
    ("bounces", 8, "output", "discrete", None),
    ("der(h)", 9, "local", "continuous", None), ("der(v)", 10, "local", "continuous", None),
)


def _md2() -> str:
    rows = []
    for name, vr, caus, var, start in VARIABLES:
        attrs = f' derivative="{ {9: 1, 10: 2}[vr] }"' if vr in (9, 10) else ""
        st = f' start="{start}"' if start is not None else ""
        rows.append(f'    <ScalarVariable name="{name}" valueReference="{vr}" '
                    f'causality="{caus}" variability="{var}"><Real{attrs}{st}/></ScalarVariable>')
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="{NAME}" guid="{{bouncing-ball}}"
    numberOfEventIndicators="1">
  <ModelExchange modelIdentifier="{NAME}"/>
  <ModelVariables>
{chr(10).join(rows)}
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1" dependencies=""/><Unknown index="2" dependencies=""/>
      <Unknown index="9" dependencies=""/></Outputs>
    <Derivatives><Unknown index="10"/><Unknown index="11"/></Derivatives>
  </ModelStructure>
</fmiModelDescription>
"""


def _md3() -> str:
    rows = []
    for name, vr, caus, var, start in VARIABLES:
        attrs = f' derivative="{ {9: 0, 10: 1}[vr] }"' if vr in (9, 10) else ""
        st = f' start="{start}"' if start is not None else ""
        rows.append(f'    <Float64 name="{name}" valueReference="{vr}" causality="{caus}" '
                    f'variability="{var}"{attrs}{st}/>')
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="{NAME}" instantiationToken="{{bouncing-ball}}">
  <ModelExchange modelIdentifier="{NAME}"/>
  <ModelVariables>
    <Float64 name="time" valueReference="11" causality="independent" variability="continuous"/>
{chr(10).join(rows)}
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="0" dependencies=""/><Output valueReference="1" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <ContinuousStateDerivative valueReference="9"/>
    <ContinuousStateDerivative valueReference="10"/>
    <EventIndicator valueReference="0"/>
  </ModelStructure>
</fmiModelDescription>
"""


def build(dest: Path, cc: list[str], fmi_version: int = 2) -> Path:
    """``dest/BouncingBall<2|3>.fmu``."""
    work = dest / f"ball{fmi_version}"
    work.mkdir(parents=True, exist_ok=True)
    lib = work / f"{NAME}{fmpy.sharedLibraryExtension}"
    include = Path(fmpy.__file__).parent / "c-code"
    flags = ["-DFMI3"] if fmi_version == 3 else []
    subprocess.run([*cc, "-std=c99", "-O2", "-shared", "-fPIC", *flags, f"-I{include}",
                    str(HERE / "bouncing.c"), str(HERE / "stubs.c"), "-o", str(lib)],
                   check=True)
    platform = fmpy.platform if fmi_version == 2 else fmpy.platform_tuple
    fmu = dest / f"{NAME}{fmi_version}.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.writestr("modelDescription.xml", _md2() if fmi_version == 2 else _md3())
        z.write(lib, f"binaries/{platform}/{lib.name}")
    return fmu
