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

    One kinematics pass on ``robot.data``: joint placements and the centroidal map (which the
    angular momentum task reads), then from those placements the joint Jacobians, the frame
    placements, the CoM and its Jacobian. Valid until ``robot.data`` is recomputed for another
    configuration.
    """
    model, data = robot.model, robot.data
    centroidal_map = pin.computeCentroidalMap(model, data, q)
    pin.computeJointJacobians(model, data)  # from the placements just computed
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
        centroidal_map=centroidal_map,
    )
