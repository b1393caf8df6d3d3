"""A frame's full pose tracking a moving target pose (the feet while walking)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from locoman.checks import validate_vector
from locoman.errors import InvalidInput
from locoman.robots import Robot
from locoman.tasks.rotation import rotation_error
from locoman.tasks.state import AugmentedState
from locoman.tasks.tracking import TrackingTask

_I3 = np.eye(3)


class FramePoseTask(TrackingTask):
    """Equality task: ``T_world_frame(q)`` equals a target pose that moves with a known twist.

    Six rows: ``p_world_frame - p_world_target`` [m], then ``log3(R_world_frame R_world_target^T)``
    [rad]. The target's twist is given world-aligned at its origin: linear velocity [m/s], then
    angular velocity [rad/s]. The target is the world origin, unrotated and still, until
    `set_target`.

    Args:
        robot: the robot.
        frame: name of the frame (e.g. ``left_sole``).
        name: task name (the frame's name by default).
    """

    def __init__(self, robot: Robot, frame: str, *, name: str | None = None):
        self.robot = robot
        self.frame = frame
        self.frame_id = robot.frame_id(frame)
        self.name = frame if name is None else name
        self.position = np.zeros(3)
        self.rotation = np.eye(3)
        self.velocity = np.zeros(6)
        self._J_target: tuple[AugmentedState, np.ndarray] | None = None

    def set_target(self, target: pin.SE3, *, velocity: np.ndarray | None = None) -> None:
        """Aim at the pose ``target`` moving with the twist ``velocity`` (6,) [m/s, rad/s]
        (world-aligned at the target's origin; still when None)."""
        if not isinstance(target, pin.SE3):
            raise InvalidInput(f"{self.name} target must be a pinocchio.SE3, got {target!r}")
        position, rotation = target.translation, target.rotation
        if not (np.isfinite(position).all() and np.abs(rotation.T @ rotation - _I3).max() < 1e-6):
            raise InvalidInput(f"{self.name} target must be a finite rigid transform")
        twist = np.zeros(6) if velocity is None else validate_vector(velocity, 6, "velocity")
        self.set_reference(position.copy(), rotation.copy(), twist)

    def set_reference(self, position: np.ndarray, rotation: np.ndarray, twist: np.ndarray) -> None:
        """`set_target` without its checks, for references computed at the control rate by
        trusted generators: position (3,) [m], rotation (3, 3), twist (6,) [m/s, rad/s]; the
        arrays are kept, not copied."""
        self.position, self.rotation, self.velocity = position, rotation, twist
        self._J_target = None

    def error(self, state: AugmentedState) -> np.ndarray:
        return self.evaluate(state)[0]

    def jacobian(self, state: AugmentedState) -> np.ndarray:
        return self.evaluate(state)[1]

    def evaluate(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray]:
        M = state.placement(self.frame_id)
        e_rot, J_frame, J_target = rotation_error(M.rotation, self.rotation)
        self._J_target = (state, J_target)
        J6 = state.frame_jacobian(self.frame_id)
        J6[3:] = J_frame.dot(J6[3:])  # .dot: cheaper than @ on small arrays
        return np.concatenate([M.translation - self.position, e_rot]), state.augment(J6)

    def target_rate(self, state: AugmentedState) -> np.ndarray:
        if self._J_target is not None and self._J_target[0] is state:
            J_target = self._J_target[1]
        else:
            _, _, J_target = rotation_error(state.placement(self.frame_id).rotation, self.rotation)
        return np.concatenate([-self.velocity[:3], J_target.dot(self.velocity[3:])])

    def _describe(self) -> str:
        return f"{self.frame} -> {np.round(self.position, 3).tolist()}"
