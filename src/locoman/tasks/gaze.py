"""Gaze: the target seen near the image centre of the cameras (OpenCV frame, z optical axis)."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from locoman.checks import validate_point
from locoman.robots import Robot
from locoman.tasks.state import AugmentedState
from locoman.tasks.tracking import TrackingTask

_I3 = np.eye(3)
_STILL = np.zeros(3)
_STILL.setflags(write=False)


class GazeTask(TrackingTask):
    """Equality task: the target's unit direction ``u`` in the gaze frame has ``u_x = u_y = 0``.

    ``u = d / |d|`` with ``d = R_world_gaze^T (p_world_target - p_world_gaze)``; the two rows
    ``(u_x, u_y)`` are the sines of the target's angles off the optical axis (x right, y down),
    zero when the target is at the image centre. A target moving at ``velocity`` [m/s] turns
    them at ``(I - u u^T) R^T velocity / |d|`` (`target_rate`, the feedforward that a gaze on
    a moving target needs: without it the error lags by the target's angular rate over the
    gain).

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
        self.velocity = _STILL
        if target is not None:
            self.set_target(target)

    def set_target(self, target: np.ndarray, velocity: np.ndarray | None = None) -> None:
        """Look at ``target`` (3,) in the world [m], moving at ``velocity`` (3,) [m/s] (None:
        still)."""
        self.target = validate_point(target, "gaze target")
        self.velocity = _STILL if velocity is None else validate_point(velocity, "gaze velocity")

    def target_rate(self, state: AugmentedState) -> np.ndarray:
        """(2,) the rows' change due to the target's motion alone [1/s] (zeros when still)."""
        if self.velocity is _STILL:
            return np.zeros(2)
        R, _, d, dist = self._direction(state)
        u = d / dist
        return (R.T.dot(self.velocity) - u * u.dot(R.T.dot(self.velocity)))[:2] / dist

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
