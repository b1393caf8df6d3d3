"""A sole of the final posture on its final footprint: on the ground, flat, with its yaw."""

from __future__ import annotations

import numpy as np

from locoman.compiled import compiled
from locoman.errors import InvalidInput
from locoman.geometry import yaw_rotation
from locoman.robots import Robot
from locoman.tasks.base import Task
from locoman.tasks.rotation import rotation_error
from locoman.tasks.state import AugmentedState


@compiled
def _sole_rows(
    offset: np.ndarray,
    e_rot: np.ndarray,
    J_frame: np.ndarray,
    J_target: np.ndarray,
    J6: np.ndarray,
    J_foot: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """`SoleTask.evaluate`'s (6,) error and (6, nv + 3k) Jacobian from the sole's ``offset``
    (3,) from its footprint [m], the rotation error ``e_rot`` (3,) [rad] with its (3, 3)
    ``J_frame`` and ``J_target``, the sole frame's (6, nv) Jacobian ``J6`` and the footprint
    pose's (3, 3k) ``J_foot`` (compiled): the footprint moves the target by ``-(x, y)`` and
    turns it about z by its yaw."""
    nv, cols = J6.shape[1], J_foot.shape[1]
    error = np.empty(6)
    J = np.zeros((6, nv + cols))
    for i in range(3):
        error[i], error[3 + i] = offset[i], e_rot[i]
        for k in range(nv):
            J[i, k] = J6[i, k]
            J[3 + i, k] = (
                J_frame[i, 0] * J6[3, k] + J_frame[i, 1] * J6[4, k] + J_frame[i, 2] * J6[5, k]
            )
        for k in range(cols):
            J[3 + i, nv + k] = J_target[i, 2] * J_foot[2, k]
    for k in range(cols):
        J[0, nv + k] = -J_foot[0, k]
        J[1, nv + k] = -J_foot[1, k]
    return error, J


class SoleTask(Task):
    """Equality task: ``T_world_sole(q)`` equals the pose of the side's final footprint.

    Six rows: ``p_world_sole - (x, y, 0)`` [m], then ``log3(R_world_sole Rz(yaw)^T)`` [rad].
    The footprint moves with the chain, so the rows depend on both the robot and the chain.

    Args:
        robot: the robot.
        side: ``left`` or ``right``.
        ground_height: height of the ground [m].
    """

    def __init__(self, robot: Robot, side: str, *, ground_height: float = 0.0):
        self.robot = robot
        self.side = side
        self.name = f"{side}_sole"
        self.frame_id = robot.frame_id(robot.sole_frame(side))
        self.ground_height = 0.0
        self.set_target(ground_height)

    def set_target(self, target: float) -> None:
        """Height of the ground on which the footprints lie [m]."""
        if not np.isfinite(target):
            raise InvalidInput(f"ground height must be a finite number of metres, got {target}")
        self.ground_height = float(target)

    def _target(self, state: AugmentedState) -> tuple[int, np.ndarray, np.ndarray]:
        row = state.final_row(self.side)
        x, y, yaw = state.footsteps[row]
        return row, np.array([x, y, self.ground_height]), yaw_rotation(float(yaw))

    def error(self, state: AugmentedState) -> np.ndarray:
        return self.evaluate(state)[0]

    def jacobian(self, state: AugmentedState) -> np.ndarray:
        return self.evaluate(state)[1]

    def evaluate(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray]:
        row, p_target, R_target = self._target(state)
        M = state.placement(self.frame_id)
        e_rot, J_frame, J_target = rotation_error(M.rotation, R_target)
        J6 = state.frame_jacobian(self.frame_id)
        J_foot = state.footstep_jacobians[row]  # (3, 3k): x, y, yaw
        return _sole_rows(M.translation - p_target, e_rot, J_frame, J_target, J6, J_foot)

    def _describe(self) -> str:
        return f"on the final {self.side} footprint at z={self.ground_height:g} m"
