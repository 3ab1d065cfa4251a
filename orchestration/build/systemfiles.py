"""The standard system files built from the cell (:mod:`orchestration.ssp.cell`):
``dist/DeburringSystem.ssp``, its native and sensed variants (and the sensed one native), and
``dist/DeburringSystem.fmu``.
"""
from __future__ import annotations

from pathlib import Path

from fmus.units import UNITS

from ..errors import BuildError
from ..scenario.scenario import load
from ..scenario.swaps import place
from ..ssp import ssd as _ssp
from ..ssp.cell import (COMPONENTS, CONNECTIONS, DEFAULT_COUPLING_DIVISOR, JACOBIAN_CONNECTIONS,
                        NATIVE_COMPONENTS, PAPER_SCENARIO, SENSED_COMPONENTS, SENSED_CONNECTIONS,
                        SENSED_NATIVE_COMPONENTS, SENSED_PARAMETERS, SENSED_STAMP_CONNECTIONS, STAMP_CONNECTIONS)
from ..ssp.wiring import read_model
from ..validate.checks import ssp_schema_problems
from .fmus import build_system_fmu
from .native import FMI3_FOLDER


def spec_from_scenario(sc, name: str = "DeburringSystem",
                       components: dict[str, str] | None = None,
                       connections=None, parameters: dict | None = None) -> _ssp.SystemSpec:
    """A :class:`~orchestration.ssp.ssd.SystemSpec` with the scenario's parameter values;
    ``components``: component name -> FMU file (default :data:`COMPONENTS`);
    ``connections``: default :data:`CONNECTIONS`; ``parameters``: component -> values bound
    unless the scenario sets them."""
    T = float(sc.parameters.get("Controller", {}).get("T", 1.0 / 300.0))
    div = sc.coupling_divisor or DEFAULT_COUPLING_DIVISOR
    comps = [_ssp.ComponentSpec(name=c, source=f"resources/{f}",
                                parameters={**(parameters or {}).get(c, {}),
                                            **sc.parameters.get(c, {})},
                                step_divisor=div if c in ("Plant", "Process") else 1)
             for c, f in (components or COMPONENTS).items()]
    bound = {c.name: c.parameters for c in comps}

    def on(component, switch):
        return bound.get(component, {}).get(switch, 0) != 0
    jacobian, stamped = on("Plant", "force_jacobian"), on("Trajectory", "stamped")
    sensed = on("Sensors", "stamped")
    return _ssp.SystemSpec(name=name, components=comps,
                           connections=list(dict.fromkeys(
                               list(CONNECTIONS if connections is None else connections)
                               + list(JACOBIAN_CONNECTIONS if jacobian else ())
                               + list(STAMP_CONNECTIONS if stamped else ())
                               + list(SENSED_STAMP_CONNECTIONS if sensed else ()))),
                           stop_time=sc.stop_time, macro_step=T,
                           algorithm=sc.algorithm or "gauss-seidel",
                           output_divisor=sc.output_divisor, start=dict(sc.start))


def _connectors(fmus: dict[str, Path]):
    out, units = {}, {}
    for c, f in fmus.items():
        info = read_model(f)
        out[c] = [(v.name, v.causality, v.unit, v.type) for v in info.vars.values()
                  if v.causality in ("input", "output", "parameter")]
        for v in info.vars.values():
            if v.unit:
                units[v.unit] = UNITS[v.unit]
    return out, units


def build_ssp(dist: Path, scenario_path: Path = PAPER_SCENARIO,
              components: dict[str, str] | None = None,
              name: str = "DeburringSystem", use: dict[str, Path] | None = None,
              out: Path | None = None, strict: bool = False, connections=None,
              parameters: dict | None = None, fmu_dir: Path | None = None) -> Path:
    """``dist/<name>.ssp``: the four FMUs, their connections and the parameter values of
    the paper scenario. ``components`` (component -> FMU file in ``dist/fmus``, default
    :data:`COMPONENTS`) chooses the implementation of each role, e.g.
    :data:`NATIVE_COMPONENTS` for ``DeburringSystemNative.ssp``. ``use``: role -> another
    FMU file in it (:mod:`.components`; bindings it lacks are left out, with a warning),
    the system checked before it is written to ``out`` (default ``dist/<name>.ssp``);
    ``connections``: default :data:`CONNECTIONS` (:data:`SENSED_CONNECTIONS` for the sensed
    cell); ``parameters``: component -> values bound unless the scenario sets them
    (:data:`SENSED_PARAMETERS` for the sensed cell); ``fmu_dir``: where the FMU files are
    (default ``dist/fmus``; ``dist/fmi3`` for the FMI 3.0 native cell)."""
    sc = load(scenario_path, use=use)
    components = components or COMPONENTS
    spec = spec_from_scenario(sc, name=name, components=components, connections=connections,
                              parameters=parameters)
    fmus = {c: (fmu_dir or dist / "fmus") / f for c, f in components.items()}
    if use:
        fmus = place(spec, fmus, use, strict=strict)
    spec.connectors, spec.units = _connectors(fmus)
    path = _ssp.write_ssp(spec, fmus, out or dist / f"{name}.ssp")
    problems = ssp_schema_problems(path)
    if problems:
        raise BuildError(f"{path} breaks the SSP 1.0 schema:\n  " + "\n  ".join(problems))
    return path


def build_system(dist: Path) -> list[Path]:
    """Build the SSP, ``DeburringSystemNative.ssp`` when the four native FMUs were built (and
    ``fmi3/DeburringSystemNative.ssp`` when their FMI 3.0 twins were),
    ``DeburringSystemSensed.ssp`` when the Sensors FMU was, ``DeburringSystemSensedNative.ssp``
    when the five native FMUs were (and ``fmi3/DeburringSystemSensedNative.ssp``), and the
    system FMU (after the four FMUs)."""
    out = [build_ssp(dist)]
    if all((dist / "fmus" / f).exists() for f in NATIVE_COMPONENTS.values()):
        out.append(build_ssp(dist, components=NATIVE_COMPONENTS, name="DeburringSystemNative"))
    fmi3 = dist / FMI3_FOLDER
    if all((fmi3 / f).exists() for f in NATIVE_COMPONENTS.values()):
        out.append(build_ssp(dist, components=NATIVE_COMPONENTS, name="DeburringSystemNative",
                             fmu_dir=fmi3, out=fmi3 / "DeburringSystemNative.ssp"))
    if (dist / "fmus" / SENSED_COMPONENTS["Sensors"]).exists():
        out.append(build_ssp(dist, components=SENSED_COMPONENTS, name="DeburringSystemSensed",
                             connections=SENSED_CONNECTIONS, parameters=SENSED_PARAMETERS))
    for fmu_dir, folder in ((dist / "fmus", dist), (fmi3, fmi3)):
        if all((fmu_dir / f).exists() for f in SENSED_NATIVE_COMPONENTS.values()):
            out.append(build_ssp(dist, components=SENSED_NATIVE_COMPONENTS,
                                 name="DeburringSystemSensedNative", connections=SENSED_CONNECTIONS,
                                 parameters=SENSED_PARAMETERS, fmu_dir=fmu_dir,
                                 out=folder / "DeburringSystemSensedNative.ssp"))
    out.append(build_system_fmu(dist))
    return out
