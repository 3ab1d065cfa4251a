"""Composite adaptive hybrid force/position controller (paper section 3, eq. 13-42): the
public names of the controller, gathered from the files that hold them.

* ``params.py``     the parameter record :class:`ControllerParams`;
* ``constants.py``  the constant records :class:`Design` and :class:`ScalarConstants`;
* ``design.py``     :func:`design`, everything constant (LQR/Riccati of eq. 39, the Lyapunov
  margin and model variation of Theorem 3.3, the exact ZOH at T);
* ``law.py``        the reference form of the law (Proposition 3.3, eq. 8-36, 42) and the
  controller's signals and state (``INPUTS``, ``OUTPUTS``, ``STATE_LAYOUT``);
* ``scalar.py``     the same law in scalars, :func:`step` / :func:`step_flat` (what the FMU
  calls).
"""
from __future__ import annotations

from .constants import Design, ScalarConstants
from .design import (closed_loop_matrix, design, fast_matrices, lyapunov_margin,
                     model_variation, nominal_plant_params, sampled_spectral_radius, theorem33,
                     validate)
from .kinematics import inverse_kinematics, workspace_configurations
from .scalar import N_INPUTS, step, step_flat
from .law import (INPUTS, N_F, N_Q, N_R, N_STATE, N_THETA, OUTPUTS, STATE_LAYOUT,
                  THETA_NAMES, TIP_INPUTS, THETA_UNITS, curved_kinematics, initial_state, joint_regressor,
                  quasi_static_z, regressors, rigid_coriolis, rigid_gravity, rigid_mass,
                  rigid_parameters, slow_jacobian, slow_matrices, step_reference, unpack)
from .params import NOMINAL_SKIP, ControllerParams

__all__ = [
    "ControllerParams", "NOMINAL_SKIP",
    "Design", "ScalarConstants", "design", "validate", "nominal_plant_params", "inverse_kinematics",
    "workspace_configurations", "fast_matrices", "closed_loop_matrix", "lyapunov_margin",
    "model_variation", "sampled_spectral_radius", "theorem33",
    "N_R", "N_F", "N_Q", "N_THETA", "N_STATE", "N_INPUTS", "THETA_NAMES", "THETA_UNITS",
    "STATE_LAYOUT", "INPUTS", "TIP_INPUTS", "OUTPUTS", "initial_state", "unpack",
    "rigid_parameters", "rigid_mass", "rigid_coriolis", "rigid_gravity", "joint_regressor",
    "curved_kinematics", "slow_jacobian", "slow_matrices", "regressors", "quasi_static_z",
    "step_reference", "step", "step_flat",
]
