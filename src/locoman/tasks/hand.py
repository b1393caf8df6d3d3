"""The manipulation task: the palm point at a target, optionally with a palm orientation."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from locoman.checks import validate_point
from locoman.errors import InvalidInput, RobotDescriptionError
from locoman.robots import Robot
from locoman.tasks.base import Task
from locoman.tasks.rotation import axis_error, rotation_error
from locoman.tasks.state import AugmentedState

Orientation = str | np.ndarray | None
"""None, ``"palm_down"`` or a (3, 3) rotation ``R_world_palm``."""

DOWN = np.array([0.0, 0.0, -1.0])


def validate_orientation(orientation: object) -> Orientation:
    """None, ``"palm_down"`` or a (3, 3) rotation matrix; `InvalidInput` otherwise."""
    if orientation is None or (isinstance(orientation, str) and orientation == "palm_down"):
        return orientation
    if isinstance(orientation, str):
        raise InvalidInput(
            f"unknown hand orientation {orientation!r}; valid: None, 'palm_down', a 3x3 rotation"
        )
    R = np.asarray(orientation, dtype=float)
    if (
        R.shape != (3, 3)
        or not np.all(np.isfinite(R))
        or not np.allclose(R.T @ R, np.eye(3), atol=1e-6)
        or np.linalg.det(R) < 0
    ):
        raise InvalidInput("hand orientation must be None, 'palm_down' or a 3x3 rotation matrix")
    return R


class HandTask(Task):
    """Equality task on the palm frame of one hand.

    Rows: the palm point position minus the target (3) [m], then, per target, the orientation:
    ``"palm_down"`` aligns the hand's axis (from the palm frame's parent origin to the palm
    point, e.g. wrist to palm) with the world's -z (the hand points at the ground, approaching
    from above; 3 rows of rank 2), a rotation matrix is a full orientation (3 rows, log3) [rad].

    Args:
        robot: the robot.
        side: ``left`` or ``right``.
        target: (3,) palm point target in the world [m] (None: set it later with `set_target`).
        orientation: None, ``"palm_down"`` or a (3, 3) rotation ``R_world_palm``.
    """

    name = "hand"
    position_rows = 3  # the first rows, of the palm position

    def __init__(
        self,
        robot: Robot,
        side: str,
        *,
        target: np.ndarray | None = None,
        orientation: Orientation = None,
    ):
        self.robot = robot
        self.side = side
        self.frame_id = robot.frame_id(robot.palm_frame(side))
        spec = robot.description.frames[robot.palm_frame(side)]
        offset = np.array(spec.translation, dtype=float)
        R_parent_palm = np.asarray(pin.rpy.rpyToMatrix(*spec.rpy))
        norm = float(np.linalg.norm(offset))
        if norm == 0:
            raise RobotDescriptionError(
                f"palm frame of the {side} hand needs an offset from its parent"
            )
        self.axis_palm = R_parent_palm.T @ offset / norm
        self.target = np.zeros(3)
        self.orientation: Orientation = None
        if target is not None:
            self.set_target(target, orientation=orientation)

    def set_target(self, target: np.ndarray, *, orientation: Orientation = None) -> None:
        """Aim the palm point at ``target`` (3,) [m], with an optional orientation."""
        self.target = validate_point(target, "hand target")
        self.orientation = validate_orientation(orientation)

    def position_error(self, state: AugmentedState) -> float:
        """Distance from the palm point to the target [m]."""
        return float(np.linalg.norm(state.placement(self.frame_id).translation - self.target))

    def error(self, state: AugmentedState) -> np.ndarray:
        return self.evaluate(state)[0]

    def jacobian(self, state: AugmentedState) -> np.ndarray:
        return self.evaluate(state)[1]

    def evaluate(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray]:
        M = state.placement(self.frame_id)
        e = M.translation - self.target
        J6 = state.frame_jacobian(self.frame_id)
        if self.orientation is None:
            return e, state.augment(J6[:3])
        if isinstance(self.orientation, str):
            e_rot, W = axis_error(M.rotation, self.axis_palm, DOWN)
        else:
            e_rot, W, _ = rotation_error(M.rotation, self.orientation)
        J6[3:] = W.dot(J6[3:])  # .dot: cheaper than @ on small arrays
        return np.concatenate([e, e_rot]), state.augment(J6)

    def _describe(self) -> str:
        o = (
            ""
            if self.orientation is None
            else (", palm down" if isinstance(self.orientation, str) else ", rotation")
        )
        return f"{self.side} palm -> {np.round(self.target, 3).tolist()}{o}"
