"""The FMUs' defaults describe one cell at one pose (fmus/startpose.py): the paper scenario's
start. Computed again here from the scenario's [start] with the models' own kinematics, and
from the slaves themselves: each slave at its defaults, its inputs set from the outputs they
are connected to until nothing changes (the master's initial exchange), gives exactly the
start values every slave declares."""
from __future__ import annotations

import pytest

from fmus import startpose
from fmus.controller.kinematics import inverse_kinematics
from fmus.controller.slave import Controller
from fmus.plant.params import PlantFmuParams
from fmus.plant.slave import Plant
from fmus.process import edge as E
from fmus.process.params import ProcessParams
from fmus.process.slave import Process
from fmus.sensors.slave import Sensors
from fmus.trajectory.params import TrajectoryParams
from fmus.trajectory.slave import Trajectory
from orchestration.scenario.scenario import load
from orchestration.ssp import cell

SLAVES = {"Plant": Plant, "Process": Process, "Trajectory": Trajectory,
          "Controller": Controller, "Sensors": Sensors}


def test_the_start_is_the_paper_scenarios():
    sc = load(cell.PAPER_SCENARIO)
    assert sc.start == startpose.START
    # the scenario's start sets the plant's angles the defaults already have
    assert sc.parameters["Plant"]["q_r0_1"] == PlantFmuParams().q_r0_1
    assert sc.parameters["Plant"]["q_r0_2"] == PlantFmuParams().q_r0_2
    assert sc.parameters["Trajectory"]["r_t0"] == TrajectoryParams().r_t0 == sc.start["r_t"]


def test_the_joint_angles_are_the_inverse_kinematics_of_the_start():
    arm, pp = PlantFmuParams(), ProcessParams()
    edge = E.Edge(kind=pp.edge_kind, L=pp.L, c1=pp.c1, c2=pp.c2, R=pp.R)
    x = E.point(edge, startpose.START["r_n"], startpose.START["r_t"])
    q = inverse_kinematics(arm.l1, arm.l2, x, startpose.START["elbow"])
    assert (float(q[0]), float(q[1])) == startpose.Q_R == (arm.q_r0_1, arm.q_r0_2)


def _names(slave, causality):
    return {v.name: vr for vr, v in slave.vars.items() if v.causality.name == causality}


def _exchanged():
    """Every slave at its defaults, in initialization mode, its inputs set from the outputs
    they are connected to (standard cell, the Jacobian connections and the Sensors' of the
    sensed cell) until no value changes: the slaves' input values then."""
    s = {n: cls(instance_name=n) for n, cls in SLAVES.items()}
    for x in s.values():
        x.setup_experiment(0.0, None, None)
    conns = (list(cell.CONNECTIONS) + list(cell.JACOBIAN_CONNECTIONS)
             + [c for c in cell.SENSED_CONNECTIONS if c[2] == "Sensors"])
    assert {c[2] for c in conns} == set(SLAVES)
    vr = {n: {**_names(x, "output"), **_names(x, "input")} for n, x in s.items()}
    for _ in range(len(s) + 2):
        before = {n: list(x.uv) for n, x in s.items()}
        for src, out, dst, inp in conns:
            s[dst].set_real([vr[dst][inp]], s[src].get_real([vr[src][out]]))
        if all(before[n] == x.uv for n, x in s.items()):
            break
    else:
        pytest.fail("the initial exchange does not settle")
    return {n: {name: x.get_real([k])[0] for name, k in _names(x, "input").items()}
            for n, x in s.items()}


def test_every_input_starts_at_what_its_upstream_fmu_outputs_at_the_start():
    got = _exchanged()
    for role, cls in SLAVES.items():
        fresh = cls(instance_name=role)
        declared = {v.name: v.start for v in fresh.vars.values()
                    if v.causality.name == "input"}
        assert declared == got[role], role
        # ... and what fmus/startpose.py lists, element by element
        listed = {}
        for name, value in startpose.INPUTS[role].items():
            if isinstance(value, tuple):
                listed.update({f"{name}[{i + 1}]": v for i, v in enumerate(value)})
            else:
                listed[name] = value
        assert listed == declared, role


def test_the_start_is_a_regular_pose_touching_the_edge():
    """The controller's arm is not singular there, the tool touches the edge without force
    (the first exchange's contact as the master gives it)."""
    got = _exchanged()
    p = Process(instance_name="p")
    vr = _names(p, "output")
    p.set_real([_names(p, "input")[n] for n in ("x_tip[1]", "x_tip[2]")], list(startpose.X_TIP))
    r_n, lam = p.get_real([vr["r_n"], vr["lambda"]])
    assert abs(r_n) < 1e-15 and lam == 0.0
    assert got["Controller"]["lambda"] == got["Controller"]["f_t"] == 0.0
    c = Controller(instance_name="c")
    c.setup_experiment(0.0, None, None)
    tau = c.get_real([_names(c, "output")[n] for n in ("tau[1]", "tau[2]")])
    assert tau == list(startpose.TAU) and c._failure is None
    assert PlantFmuParams().q_r0_2 > 0                               # elbow up
