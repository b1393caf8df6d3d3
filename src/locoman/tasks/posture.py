"""Posture regularization: the joint angles toward a reference posture (half-sitting)."""

from __future__ import annotations

import numpy as np

from locoman.errors import InvalidInput
from locoman.robots import Robot
from locoman.tasks.state import AugmentedState
from locoman.tasks.tracking import TrackingTask


class PostureTask(TrackingTask):
    """Equality task ``e = w (q_joints - q_ref_joints)`` [rad] on every actuated joint; the
    reference may move (`set_target` with a rate: its feedforward is ``-w rate``).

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
        self.rate = np.zeros(robot.nv - 6)  # [rad/s] of the reference's joints
        if reference is not None:
            self.set_target(reference)

    def set_target(self, target: np.ndarray, *, rate: np.ndarray | None = None) -> None:
        """Aim at another reference configuration (nq,), moving at ``rate`` (nv - 6,) [rad/s]
        (None: still)."""
        ref = np.asarray(target, dtype=float)
        if ref.shape != (self.robot.nq,) or not np.all(np.isfinite(ref)):
            raise InvalidInput(
                f"posture reference must be {self.robot.nq} finite numbers, got shape {ref.shape}"
            )
        moving = np.zeros(self.robot.nv - 6) if rate is None else np.asarray(rate, dtype=float)
        if moving.shape != (self.robot.nv - 6,) or not np.all(np.isfinite(moving)):
            raise InvalidInput(
                f"posture rate must be {self.robot.nv - 6} finite numbers [rad/s], "
                f"got shape {moving.shape}"
            )
        self.reference, self.rate = ref.copy(), moving.copy()

    def target_rate(self, state: AugmentedState) -> np.ndarray:
        """``-w rate``: the error's change due to the reference's motion [rad/s]."""
        return -self.weight * self.rate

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
