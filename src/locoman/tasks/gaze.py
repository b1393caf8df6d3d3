"""Gaze: the target seen near the image centre of the cameras (OpenCV frame, z optical axis)."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from locoman.checks import validate_point
from locoman.robots import Robot
from locoman.tasks.base import Task
from locoman.tasks.state import AugmentedState

_I3 = np.eye(3)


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

    def _direction(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
        """``R_world_gaze`` (3, 3), ``r = p_world_target - p_world_gaze`` (3,) [m],
        ``d = R_world_gaze^T r`` (3,) [m] and ``max(|d|, 1e-9)`` [m]."""
        M = state.placement(self.frame_id)
        R = M.rotation
        r = self.target - M.translation
        d = R.T.dot(r)  # .dot: cheaper than @ on small arrays
        return R, r, d, max(math.hypot(*d.tolist()), 1e-9)

    def error(self, state: AugmentedState) -> np.ndarray:
        _, _, d, dist = self._direction(state)
        return d[:2] / dist

    def jacobian(self, state: AugmentedState) -> np.ndarray:
        return self.evaluate(state)[1]

    def evaluate(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray]:
        # d' = R^T (r x omega - v_gaze), u = d / |d|: u' = (I - u u^T) d' / |d|; rows x and y
        R, r, d, dist = self._direction(state)
        u = d / dist
        uu = u[:2, None] * u  # rows x and y of u u^T (np.outer's product)
        G = (_I3[:2] - uu).dot(R.T) / dist
        J6 = state.frame_jacobian(self.frame_id)
        return u[:2], state.augment(G.dot(pin.skew(r).dot(J6[3:]) - J6[:3]))

    def _describe(self) -> str:
        return f"look at {np.round(self.target, 3).tolist()}"
