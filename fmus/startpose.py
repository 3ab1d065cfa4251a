"""The cell at its start pose, the start values of every FMU's inputs.

The paper scenario's start (tool on the edge x1 = 0.85 m at r_t = -0.08 m, touching, elbow
up, at rest): ``Q_R`` [rad] and ``INPUTS`` (FMU -> input -> start value, SI units), exact
floats that ``tests/roles/test_start_pose.py`` computes again. Standard library only: the
parameter records read it. How they were made: docs/design.md, "The start pose".
"""
from __future__ import annotations

#: the tool's start on the edge: scenarios/paper_simulation.toml's [start]
START = {"r_t": -0.08, "r_n": 0.0, "elbow": 1}

#: the plant's initial joint angles (rad): inverse_kinematics(0.6, 0.6, (0.85, -0.08), 1)
Q_R = (-0.8730586630652782, 1.5584349008718834)
#: the tool tip there (m), the plant's forward kinematics of Q_R (r_n = -1.1e-16: touching,
#: out of contact, so no contact or cutting force)
X_TIP = (0.8499999999999999, -0.08000000000000002)
#: the process's r_t of X_TIP (m)
R_T = -0.08000000000000002
#: the trajectory's first sample r_td(0) = r_tc(0) = r_t + v0 T (m), the default feed v0
#: (no cutting force yet)
R_TD = -0.07998333333333335
#: the controller's torque at the start (N.m): its defaults' law at these inputs, pushing
#: towards the edge with lambda_d = 2 N (tau_bar; tau_f = 0)
TAU = (0.1621249999999998, -0.7583959275098768)

_Z2, _Z4 = (0.0, 0.0), (0.0, 0.0, 0.0, 0.0)
#: the time stamp of the tool state there (s): the start time (the plant's t_x, passed on as
#: the process's t_s)
T_0 = 0.0

#: role -> input name -> start value (a tuple for an array input ``name[1..n]``)
INPUTS = {
    "Plant": {"tau": TAU, "F_tip": _Z2, "dF_dx": _Z4, "dF_dv": _Z4, "t_s": T_0},
    "Process": {"x_tip": X_TIP, "v_tip": _Z2, "t_x": T_0},
    "Trajectory": {"r_t": R_T, "dr_t": 0.0, "f_t": 0.0, "t_s": T_0},
    "Controller": {"q_r": Q_R, "dq_r": _Z2, "q_f": _Z4, "dq_f": _Z4, "lambda": 0.0,
                   "f_t": 0.0, "r_td": R_TD, "dr_td": 0.0, "ddr_td": 0.0,
                   "x_tip": X_TIP, "v_tip": _Z2},
    "Sensors": {"eps": _Z4, "q_r_true": Q_R, "lambda_true": 0.0, "f_t_true": 0.0, "t_s": T_0},
}
