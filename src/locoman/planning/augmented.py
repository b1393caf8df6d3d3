"""The augmented robot: the robot's final configuration plus the virtual footstep chain.

The augmented variable is ``(q, chain)``; its steps are ``dx = (v, du)`` in R^(nv + 3k), ``v``
a robot velocity integrated on the configuration manifold, ``du`` added to the chain.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from locoman.planning.chain import FootstepChain
from locoman.robots import Robot
from locoman.tasks import AugmentedState


class AugmentedRobot:
    """Kinematics of the robot and its footstep chain, computed once per linearization point.

    Args:
        robot: the robot.
        chain: the root of the virtual chain (current feet and support side).
    """

    def __init__(self, robot: Robot, chain: FootstepChain):
        self.robot = robot
        self.chain = chain

    def state(self, q: np.ndarray, links: np.ndarray) -> AugmentedState:
        """Linearization point at ``(q, links)``: one pass of joint Jacobians, frame placements
        and CoM Jacobian on ``robot.data``, footstep poses and their Jacobians."""
        model, data = self.robot.model, self.robot.data
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        J_com = np.array(pin.jacobianCenterOfMass(model, data, False))
        footsteps = self.chain.footsteps(links)
        return AugmentedState(
            robot=self.robot,
            q=q,
            chain=links,
            footsteps=footsteps,
            footstep_jacobians=self.chain.jacobians(footsteps),
            sides=self.chain.sides(links.size // 3),
            p_world_com=np.array(data.com[0]),
            J_com=J_com,
        )

    def chain_state(self, links: np.ndarray) -> AugmentedState:
        """The chain part of a linearization point at ``links``, without kinematics: for the
        tasks of the footprints alone (its q, CoM and Jacobians are zero placeholders)."""
        footsteps = self.chain.footsteps(links)
        return AugmentedState(
            robot=self.robot,
            q=np.zeros(self.robot.nq),
            chain=links,
            footsteps=footsteps,
            footstep_jacobians=self.chain.jacobians(footsteps),
            sides=self.chain.sides(links.size // 3),
            p_world_com=np.zeros(3),
            J_com=np.zeros((3, self.robot.nv)),
        )

    def integrate(
        self, q: np.ndarray, links: np.ndarray, dx: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """``(q, links)`` moved by the augmented step ``dx``."""
        nv = self.robot.nv
        return self.robot.integrate(q, dx[:nv]), links + dx[nv:]

    def __repr__(self) -> str:
        return f"AugmentedRobot({self.robot!r}, {self.chain!r})"
