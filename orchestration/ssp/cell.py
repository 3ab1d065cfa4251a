"""The deburring cell as data: its components, their connections and the paper's scenario
(the files built from them: :mod:`orchestration.build.systemfiles`).

The connections below are the whole wiring of the cell; the master knows nothing else
about it. Signal names are the same in every FMU (docs/interfaces.md).
"""
from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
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


#: the measured tool tip, offered to a controller without a model of the arm (ours does not
#: use it: it has the deflected kinematics of q_r, q_f); a controller may lack these inputs,
#: and a swap leaves the connections out then (orchestration/scenario/swaps.py)
TIP_CONNECTIONS = tuple(_vec("Plant", "Controller", "x_tip", 2)
                        + _vec("Plant", "Controller", "v_tip", 2))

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
    + list(TIP_CONNECTIONS)
    # the actuators
    + _vec("Controller", "Plant", "tau", 2)
)

#: the sensed cell (DeburringSystemSensed.ssp): the standard cell with the Sensors FMU
#: between the arm and the controller (fmus/sensors/readme.md)
SENSED_COMPONENTS = {**COMPONENTS, "Sensors": "Sensors.fmu"}
#: the sensed cell with the C twin of every role (DeburringSystemSensedNative.ssp): no Python
#: in the host
SENSED_NATIVE_COMPONENTS = {c: f.replace(".fmu", "Native.fmu")
                            for c, f in SENSED_COMPONENTS.items()}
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
    # the experiment measured no tool position: the tip goes to the controller as it is
    + list(TIP_CONNECTIONS)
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
