"""The centroidal angular momentum: kept at a reference (zero) so that the motion of the limbs
does not shift the ZMP (the swing leg's momentum is balanced by the arms and the torso)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from locoman.checks import validate_point
from locoman.robots import Robot
from locoman.tasks.state import AugmentedState
from locoman.tasks.tracking import TrackingTask


class AngularMomentumTask(TrackingTask):
    """Velocity-level task: ``A_L(q) v / m = L_ref / m`` (3 rows) [m^2/s].

    ``A_L`` is the angular part of the centroidal momentum matrix (angular momentum about the
    CoM, world axes) and ``m`` the robot's mass, which scales the rows to metres. The momentum is
    a rate, not a position: the task has no position-level error (`error` is zero) and asks for
    its reference through `target_rate`, so that a stack row reads ``A_L v / m = L_ref / m``.

    Args:
        robot: the robot.
    """

    name = "angular_momentum"

    def __init__(self, robot: Robot):
        self.robot = robot
        self.reference = np.zeros(3)
        self._data = robot.model.createData()  # a map computed here leaves the state's data alone

    def set_target(self, target: np.ndarray) -> None:
        """Aim at the angular momentum ``target`` (3,) about the CoM [kg m^2/s]."""
        self.reference = validate_point(target, "angular momentum reference")

    def error(self, state: AugmentedState) -> np.ndarray:
        return np.zeros(3)

    def jacobian(self, state: AugmentedState) -> np.ndarray:
        """``A_L / m`` (3, n): the state's centroidal map when it has one, else computed."""
        A = state.centroidal_map
        if A is None:
            A = pin.computeCentroidalMap(self.robot.model, self._data, state.q)
        return state.augment(A[3:] / self.robot.mass)

    def target_rate(self, state: AugmentedState) -> np.ndarray:
        return -self.reference / self.robot.mass

    def _describe(self) -> str:
        return f"L -> {np.round(self.reference, 3).tolist()} kg m^2/s"
