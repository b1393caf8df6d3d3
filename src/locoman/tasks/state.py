"""The linearization point of the augmented robot, shared by every task of one iteration.

The augmented variable is the robot's configuration ``q`` (free flyer + joints; its steps are
velocities ``v`` in R^nv) followed by the chain of ``k`` virtual links, 3 parameters each
(``dx, dy, dyaw`` of footprint j in the frame of footprint j-1 [m, m, rad]). A step of the
augmented variable is ``dx = (v, du)`` in R^(nv + 3k).

Footsteps are numbered as in a plan: row 0 is the other current foot, row 1 the current
support foot (footprint 0, fixed), row 1 + j footprint j. The final stance is the last two rows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from locoman.robots import Robot

WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@dataclass(frozen=True)
class AugmentedState:
    """Kinematics of the augmented robot at one point; `robot.data` holds the robot's part.

    Valid until the robot's data are recomputed for another configuration.

    Attributes:
        robot: the robot whose ``data`` hold joint Jacobians and frame placements at ``q``.
        q: (nq,) robot configuration.
        chain: (3k,) virtual-link parameters ``dx, dy, dyaw`` per link [m, m, rad].
        footsteps: (k+2, 3) ``x, y, yaw`` of each footprint's sole centre in the world [m, rad].
        footstep_jacobians: (k+2, 3, 3k) derivative of each footstep pose w.r.t. the chain.
        sides: side (``left``/``right``) of each footstep row.
        p_world_com: (3,) centre of mass in the world [m].
        J_com: (3, nv) Jacobian of the centre of mass.
        centroidal_map: (6, nv) centroidal momentum matrix (linear then angular momentum
            about the CoM, world axes) when the kinematics pass computed it, else None.
    """

    robot: Robot
    q: np.ndarray
    chain: np.ndarray
    footsteps: np.ndarray
    footstep_jacobians: np.ndarray
    sides: tuple[str, ...]
    p_world_com: np.ndarray
    J_com: np.ndarray
    centroidal_map: np.ndarray | None = None

    @property
    def nv(self) -> int:
        """Size of the robot's part of a step."""
        return self.robot.nv

    @property
    def n_links(self) -> int:
        """Number of virtual links k."""
        return int(self.chain.size // 3)

    @property
    def n(self) -> int:
        """Size of an augmented step (nv + 3k)."""
        return self.robot.nv + self.chain.size

    def final_row(self, side: str) -> int:
        """Footstep row of the final footprint of a side (one of the last two rows)."""
        last = len(self.sides) - 1
        return last if self.sides[last] == side else last - 1

    def placement(self, frame_id: int) -> pin.SE3:
        """World pose ``T_world_frame`` of a frame of the robot's model."""
        return self.robot.data.oMf[frame_id]

    def frame_jacobian(self, frame_id: int) -> np.ndarray:
        """(6, nv) Jacobian of a frame, linear part first, world-aligned at the frame origin."""
        return pin.getFrameJacobian(self.robot.model, self.robot.data, frame_id, WORLD_ALIGNED)

    def joint_jacobian(self, joint_id: int) -> np.ndarray:
        """(6, nv) Jacobian of a joint frame, linear part first, world-aligned at its origin."""
        return pin.getJointJacobian(self.robot.model, self.robot.data, joint_id, WORLD_ALIGNED)

    def augment(self, J_robot: np.ndarray, J_chain: np.ndarray | None = None) -> np.ndarray:
        """(m, n) augmented Jacobian from its robot (m, nv) and chain (m, 3k) blocks; ``J_robot``
        itself when there is no chain block and the state has no chain."""
        if J_chain is None and self.chain.size == 0:
            return J_robot
        J = np.zeros((J_robot.shape[0], self.n))
        J[:, : self.nv] = J_robot
        if J_chain is not None:
            J[:, self.nv :] = J_chain
        return J
