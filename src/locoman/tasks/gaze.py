"""Gaze: the target seen near the image centre of the cameras (OpenCV frame, z optical axis)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from locoman.robots import Robot
from locoman.tasks.base import Task
from locoman.tasks.hand import validate_point
from locoman.tasks.state import AugmentedState


class GazeTask(Task):
    """Equality task: the target's unit direction ``u`` in the gaze frame has ``u_x = u_y = 0``.

    ``u = d / |d|`` with ``d = R_world_gaze^T (p_world_target - p_world_gaze)``; the two rows
    ``(u_x, u_y)`` are the sines of the target's angles off the optical axis (x right, y down),
    zero when the target is at the image centre.

    Args:
        robot: the robot.
        target: (3,) point to look at, in the world [m].
        frame: the gaze frame (between the two cameras).
    """

    name = "gaze"

    def __init__(self, robot: Robot, *, target: np.ndarray | None = None, frame: str = "gaze"):
        self.robot = robot
        self.frame_id = robot.frame_id(frame)
        self.target = np.zeros(3)
        if target is not None:
            self.set_target(target)

    def set_target(self, target: np.ndarray) -> None:
        """Look at ``target`` (3,) in the world [m]."""
        self.target = validate_point(target, "gaze target")

    def _direction(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray, float]:
        M = state.placement(self.frame_id)
        r = self.target - M.translation
        d = M.rotation.T @ r
        return r, d, float(np.linalg.norm(d))

    def error(self, state: AugmentedState) -> np.ndarray:
        _, d, dist = self._direction(state)
        return d[:2] / max(dist, 1e-9)

    def jacobian(self, state: AugmentedState) -> np.ndarray:
        r, d, dist = self._direction(state)
        dist = max(dist, 1e-9)
        R = state.placement(self.frame_id).rotation
        J6 = state.frame_jacobian(self.frame_id)
        J_d = R.T @ (pin.skew(r) @ J6[3:] - J6[:3])
        u = d / dist
        J_u = (np.eye(3) - np.outer(u, u)) @ J_d / dist
        return state.augment(J_u[:2])

    def _describe(self) -> str:
        return f"look at {np.round(self.target, 3).tolist()}"
