# joint_controller.py
"""A second controller, independent of the paper's and of docs/swap.md's: joint-space
impedance control of a rigid arm model with outer loops in the task space.

- normal to the edge, an admittance loop: the commanded tip position x1_d moves into the
  workpiece while the measured normal force is below lambda_d (dx1_d/dt = K_a e_lambda);
- along the edge, the commanded position is the reference r_td plus a shift that
  integrates the measured tool tip's lag (ds/dt = K_x (r_td - x_tip[2])): it removes the
  offset that the links' bending and the cutting force leave;
- the commanded tip position goes through the rigid arm's inverse kinematics to joint
  angles, tracked by a joint PD law tau = K_q (q_d - q_r) - D_q dq_r.

It uses no model of the flexible arm, no Jacobian transpose, no force feedforward. Plain
pythonfmu, nothing of deburr's in it: the role's names only.
"""
import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

#: the role's inputs; it reads the joints, lambda, r_td and x_tip, and ignores the rest
INPUTS = ["q_r[1]", "q_r[2]", "dq_r[1]", "dq_r[2]"] \
    + [f"q_f[{i}]" for i in range(1, 5)] + [f"dq_f[{i}]" for i in range(1, 5)] \
    + ["lambda", "f_t", "r_td", "dr_td", "ddr_td"] \
    + ["x_tip[1]", "x_tip[2]", "v_tip[1]", "v_tip[2]"]
PARAMETERS = {"l1": 0.6, "l2": 0.6, "L": 0.85, "lambda_d": 2.0, "K_a": 0.002,
              "K_x": 100.0, "K_q": 2000.0, "D_q": 60.0}


class JointController(Fmi2Slave):
    """Joint PD on the rigid inverse kinematics, admittance normal, integral shift along."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.u = {name: 0.0 for name in INPUTS}
        self.tau = [0.0, 0.0]
        self.x1_d = None          # the commanded normal position, from the first sample
        self.shift = 0.0
        self.elbow = 1.0
        for name, value in PARAMETERS.items():
            setattr(self, name, value)
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.tunable))
        for name in INPUTS:
            self.register_variable(Real(name, causality=Fmi2Causality.input,
                                        getter=lambda n=name: self.u[n],
                                        setter=lambda v, n=name: self.u.__setitem__(n, v)))
        for i in range(2):
            self.register_variable(Real(f"tau[{i + 1}]", causality=Fmi2Causality.output,
                                        getter=lambda i=i: self.tau[i]))

    def exit_initialization_mode(self):
        self.elbow = 1.0 if self.u["q_r[2]"] >= 0.0 else -1.0
        self.x1_d = self.u["x_tip[1]"]
        self.control(0.0)

    def inverse_kinematics(self, x1, x2):
        """The rigid two-link arm's joint angles that put its tip at (x1, x2)."""
        c2 = (x1 * x1 + x2 * x2 - self.l1 ** 2 - self.l2 ** 2) / (2.0 * self.l1 * self.l2)
        q2 = self.elbow * math.acos(max(-1.0, min(1.0, c2)))
        q1 = math.atan2(x2, x1) - math.atan2(self.l2 * math.sin(q2),
                                             self.l1 + self.l2 * math.cos(q2))
        return q1, q2

    def control(self, h):
        u = self.u
        self.x1_d += self.K_a * (self.lambda_d - u["lambda"]) * h
        self.shift += self.K_x * (u["r_td"] - u["x_tip[2]"]) * h
        q1_d, q2_d = self.inverse_kinematics(self.x1_d, u["r_td"] + self.shift)
        self.tau = [self.K_q * (q1_d - u["q_r[1]"]) - self.D_q * u["dq_r[1]"],
                    self.K_q * (q2_d - u["q_r[2]"]) - self.D_q * u["dq_r[2]"]]

    def do_step(self, current_time, step_size):
        self.control(step_size)
        return True
