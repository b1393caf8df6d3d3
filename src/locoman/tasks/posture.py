"""Posture regularization: the joint angles toward a reference posture (half-sitting)."""

from __future__ import annotations

import numpy as np

from locoman.errors import InvalidInput
from locoman.robots import Robot
from locoman.tasks.base import Task
from locoman.tasks.state import AugmentedState


class PostureTask(Task):
    """Equality task ``e = w (q_joints - q_ref_joints)`` [rad] on every actuated joint.

    Args:
        robot: the robot.
        reference: (nq,) reference configuration; half-sitting when None (its free flyer is
            ignored).
        weight: scale of the rows, to balance them against others of the same QP level.
    """

    name = "posture"

    def __init__(self, robot: Robot, *, reference: np.ndarray | None = None, weight: float = 1.0):
        self.robot = robot
        self.weight = float(weight)
        self._jacobian, self._jacobian_weight = np.zeros((0, 0)), self.weight
        self.reference = robot.half_sitting()
        if reference is not None:
            self.set_target(reference)

    def set_target(self, target: np.ndarray) -> None:
        """Aim at another reference configuration (nq,)."""
        ref = np.asarray(target, dtype=float)
        if ref.shape != (self.robot.nq,) or not np.all(np.isfinite(ref)):
            raise InvalidInput(
                f"posture reference must be {self.robot.nq} finite numbers, got shape {ref.shape}"
            )
        self.reference = ref.copy()

    def error(self, state: AugmentedState) -> np.ndarray:
        return self.weight * self.robot.difference(self.reference, state.q)[6:]

    def jacobian(self, state: AugmentedState) -> np.ndarray:
        """The constant (nv - 6, n) selection of the joints times the weight (read-only: it is
        shared between calls)."""
        if self._jacobian.shape[1] != state.n or self._jacobian_weight != self.weight:
            nj = self.robot.nv - 6
            J = np.zeros((nj, state.n))
            J[:, 6 : self.robot.nv] = self.weight * np.eye(nj)
            J.setflags(write=False)
            self._jacobian, self._jacobian_weight = J, self.weight
        return self._jacobian

    def _describe(self) -> str:
        return f"{self.robot.nv - 6} joints toward the reference, weight={self.weight:g}"
