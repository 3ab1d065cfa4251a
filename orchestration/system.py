"""The deburring cell as data: its components, their connections, and the files built
from them (``dist/DeburringSystem.ssp`` and ``dist/DeburringSystem.fmu``).

The connections below are the whole wiring of the cell; the master knows nothing else
about it. Signal names are the same in every FMU (docs/interfaces.md).
"""
from __future__ import annotations

from pathlib import Path

from . import ssp as _ssp
from .build import UNITS, build_system_fmu
from .builderror import BuildError
from .checks import ssp_schema_problems
from .components import place
from .scenario import load
from .wiring import read_model

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ROOT / "scenarios"
PAPER_SCENARIO = SCENARIOS / "paper_simulation.toml"
#: the paper scenario under our master's Jacobi coupling, on the same system file
JACOBI_SCENARIO = SCENARIOS / "paper_jacobi.toml"

#: component name -> FMU file name (in dist/fmus and in the SSP's resources/)
COMPONENTS = {"Plant": "Plant.fmu", "Process": "Process.fmu",
              "Trajectory": "Trajectory.fmu", "Controller": "Controller.fmu"}
#: the same cell with the C twin of every role (DeburringSystemNative.ssp): no Python in
#: the host
NATIVE_COMPONENTS = {c: f.replace(".fmu", "Native.fmu") for c, f in COMPONENTS.items()}


def _vec(a: str, b: str, name: str, n: int, name_b: str | None = None):
    return [(a, f"{name}[{i}]", b, f"{name_b or name}[{i}]") for i in range(1, n + 1)]


#: (start component, output, end component, input)
CONNECTIONS = (
    # physical coupling: the tool tip and the process force
    _vec("Plant", "Process", "x_tip", 2) + _vec("Plant", "Process", "v_tip", 2)
    + _vec("Process", "Plant", "F_tip", 2)
    # the trajectory modification measures the cut (eq. 4)
    + [("Process", "r_t", "Trajectory", "r_t"), ("Process", "dr_t", "Trajectory", "dr_t"),
       ("Process", "f_t", "Trajectory", "f_t")]
    # the controller's sensors: encoders, strain gauges, force sensor; and the reference
    + _vec("Plant", "Controller", "q_r", 2) + _vec("Plant", "Controller", "dq_r", 2)
    + _vec("Plant", "Controller", "q_f", 4) + _vec("Plant", "Controller", "dq_f", 4)
    + [("Process", "lambda", "Controller", "lambda"), ("Process", "f_t", "Controller", "f_t"),
       ("Trajectory", "r_td", "Controller", "r_td"), ("Trajectory", "dr_td", "Controller", "dr_td"),
       ("Trajectory", "ddr_td", "Controller", "ddr_td")]
    # the actuators
    + _vec("Controller", "Plant", "tau", 2)
)

#: the sensed cell (DeburringSystemSensed.ssp): the standard cell with the Sensors FMU
#: between the arm and the controller (fmus/sensors/readme.md)
SENSED_COMPONENTS = {**COMPONENTS, "Sensors": "Sensors.fmu"}
#: what the controller measures comes from the Sensors FMU: strain gauges (Plant.eps), the
#: encoders (Plant.q_r) and the force sensor (Process.lambda, f_t); the trajectory
#: modification takes the force sensor's f_t too (eq. 4 runs on the measured cutting force)
SENSED_CONNECTIONS = (
    [c for c in CONNECTIONS if not (c[2] == "Controller" and c[0] in ("Plant", "Process"))
         and c != ("Process", "f_t", "Trajectory", "f_t")]
    + _vec("Plant", "Sensors", "eps", 4) + _vec("Plant", "Sensors", "q_r", 2, "q_r_true")
    + [("Process", "lambda", "Sensors", "lambda_true"), ("Process", "f_t", "Sensors", "f_t_true")]
    + _vec("Sensors", "Controller", "q_r", 2) + _vec("Sensors", "Controller", "dq_r", 2)
    + _vec("Sensors", "Controller", "q_f", 4) + _vec("Sensors", "Controller", "dq_f", 4)
    + [("Sensors", "lambda", "Controller", "lambda"), ("Sensors", "f_t", "Controller", "f_t"),
       ("Sensors", "f_t", "Trajectory", "f_t")]
)

#: the time of the tool state, from the plant through the process to the users of the
#: process's outputs: any host's coupling order (fmus/plant/readme.md, force Jacobian)
_TOOL_STAMP = ("Plant", "t_x", "Process", "t_x")
#: the applied-force coupling with the interface Jacobian, about the tool state the force
#: was computed from (a cell whose Plant has force_jacobian = 1; fmus/plant/readme.md)
JACOBIAN_CONNECTIONS = tuple(_vec("Process", "Plant", "dF_dx", 4)
                             + _vec("Process", "Plant", "dF_dv", 4)
                             + [_TOOL_STAMP, ("Process", "t_s", "Plant", "t_s")])
#: the age of the trajectory's inputs from their stamp (a cell whose Trajectory has
#: stamped = 1; fmus/trajectory/readme.md, hosts that pass on old inputs)
STAMP_CONNECTIONS = (_TOOL_STAMP, ("Process", "t_s", "Trajectory", "t_s"))
#: the sensed cell's check of the host's coupling order: the Sensors refuse force signals
#: older than their sample (Sensors.stamped = 1; fmus/sensors/readme.md, hosts)
SENSED_STAMP_CONNECTIONS = (("Process", "t_s", "Sensors", "t_s"),)
SENSED_PARAMETERS = {"Sensors": {"stamped": 1}}
#: every connection a cell may add to CONNECTIONS (the ports of a role's contract that a
#: part may lack)
COUPLING_CONNECTIONS = tuple(dict.fromkeys(JACOBIAN_CONNECTIONS + STAMP_CONNECTIONS
                                           + SENSED_STAMP_CONNECTIONS))

#: communication step divisors (of the controller period T) used when a scenario names none
DEFAULT_COUPLING_DIVISOR = 10


def spec_from_scenario(sc, name: str = "DeburringSystem",
                       components: dict[str, str] | None = None,
                       connections=None, parameters: dict | None = None) -> _ssp.SystemSpec:
    """A :class:`~orchestration.ssp.SystemSpec` with the scenario's parameter values;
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
        out[c] = [(v.name, v.causality, v.unit) for v in info.vars.values()
                  if v.causality in ("input", "output", "parameter")]
        for v in info.vars.values():
            if v.unit:
                units[v.unit] = UNITS[v.unit]
    return out, units


def build_ssp(dist: Path, scenario_path: Path = PAPER_SCENARIO,
              components: dict[str, str] | None = None,
              name: str = "DeburringSystem", use: dict[str, Path] | None = None,
              out: Path | None = None, strict: bool = False, connections=None,
              parameters: dict | None = None) -> Path:
    """``dist/<name>.ssp``: the four FMUs, their connections and the parameter values of
    the paper scenario. ``components`` (component -> FMU file in ``dist/fmus``, default
    :data:`COMPONENTS`) chooses the implementation of each role, e.g.
    :data:`NATIVE_COMPONENTS` for ``DeburringSystemNative.ssp``. ``use``: role -> another
    FMU file in it (:mod:`.components`; bindings it lacks are left out, with a warning),
    the system checked before it is written to ``out`` (default ``dist/<name>.ssp``);
    ``connections``: default :data:`CONNECTIONS` (:data:`SENSED_CONNECTIONS` for the sensed
    cell); ``parameters``: component -> values bound unless the scenario sets them
    (:data:`SENSED_PARAMETERS` for the sensed cell)."""
    sc = load(scenario_path, use=use)
    components = components or COMPONENTS
    spec = spec_from_scenario(sc, name=name, components=components, connections=connections,
                              parameters=parameters)
    fmus = {c: dist / "fmus" / f for c, f in components.items()}
    if use:
        fmus = place(spec, fmus, use, strict=strict)
    spec.connectors, spec.units = _connectors(fmus)
    path = _ssp.write_ssp(spec, fmus, out or dist / f"{name}.ssp")
    problems = ssp_schema_problems(path)
    if problems:
        raise BuildError(f"{path} breaks the SSP 1.0 schema:\n  " + "\n  ".join(problems))
    return path


def build_system(dist: Path) -> list[Path]:
    """Build the SSP, ``DeburringSystemNative.ssp`` when the four native FMUs were built,
    ``DeburringSystemSensed.ssp`` when the Sensors FMU was, and the system FMU (after the
    four FMUs)."""
    out = [build_ssp(dist)]
    if all((dist / "fmus" / f).exists() for f in NATIVE_COMPONENTS.values()):
        out.append(build_ssp(dist, components=NATIVE_COMPONENTS, name="DeburringSystemNative"))
    if (dist / "fmus" / SENSED_COMPONENTS["Sensors"]).exists():
        out.append(build_ssp(dist, components=SENSED_COMPONENTS, name="DeburringSystemSensed",
                             connections=SENSED_CONNECTIONS, parameters=SENSED_PARAMETERS))
    out.append(build_system_fmu(dist))
    return out
