"""The controller's linearization point: the robot alone (a task state with an empty chain)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from locoman.robots import Robot
from locoman.tasks.state import AugmentedState

_NO_CHAIN = np.zeros(0)
_NO_FOOTSTEPS = np.zeros((0, 3))
_NO_FOOTSTEP_JACOBIANS = np.zeros((0, 3, 0))


def robot_state(robot: Robot, q: np.ndarray) -> AugmentedState:
    """Kinematics at ``q`` for the tasks, whose steps are then just ``v`` in R^nv.

    One pass on ``robot.data``: joint Jacobians (and joint placements), frame placements, the
    CoM and its Jacobian. Valid until ``robot.data`` is recomputed for another configuration.
    """
    model, data = robot.model, robot.data
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    J_com = pin.jacobianCenterOfMass(model, data, False)
    return AugmentedState(
        robot=robot,
        q=q,
        chain=_NO_CHAIN,
        footsteps=_NO_FOOTSTEPS,
        footstep_jacobians=_NO_FOOTSTEP_JACOBIANS,
        sides=(),
        p_world_com=np.array(data.com[0]),
        J_com=np.asarray(J_com),
    )
