"""Bounds of the augmented robot: joint limits of the robot, step limits of the virtual links.

Both are `BoundTask`s: the planner hands them to the QP as hard bounds on the step.

Step limits bound each virtual link ``(dx, dy, dyaw)``, the pose of footprint j in the frame of
footprint j-1. They are given for a left footprint placed relative to the right one; a right
footprint mirrors ``dy`` and ``dyaw`` (sign change, bounds swapped). The lower bound of ``|dy|``
exceeds the sole width, so the feet never cross. JVRC-1 defaults (`locoman.robots.jvrc1`):
``dx`` in [-0.20, 0.30] m, ``dy`` in [0.17, 0.32] m, ``dyaw`` in [-0.10, 0.45] rad.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from locoman.errors import InvalidInput, RobotDescriptionError
from locoman.geometry import Footstep, compose, relative
from locoman.robots import Robot, StepLimits
from locoman.tasks.base import BoundTask
from locoman.tasks.state import AugmentedState


class JointLimitsTask(BoundTask):
    """Joint angles inside ``[lower, upper]`` of the URDF [rad] (one-DoF joints)."""

    name = "joint_limits"

    def __init__(self, robot: Robot):
        if robot.nq - 7 != robot.nv - 6:
            raise RobotDescriptionError("JointLimitsTask needs one-DoF joints after the free flyer")
        self.robot = robot
        self.lower = robot.lower_limits.copy()
        self.upper = robot.upper_limits.copy()

    def set_target(self, target: tuple[np.ndarray, np.ndarray]) -> None:
        """Use other ``(lower, upper)`` joint limits, each (nq - 7,) [rad]."""
        lower, upper = (np.asarray(t, dtype=float) for t in target)
        n = self.robot.nq - 7
        if lower.shape != (n,) or upper.shape != (n,) or np.any(lower > upper):
            raise InvalidInput(f"joint limits must be two arrays of {n} values with lower <= upper")
        self.lower, self.upper = lower.copy(), upper.copy()

    def indices(self, state: AugmentedState) -> np.ndarray:
        return np.arange(6, self.robot.nv)

    def error(self, state: AugmentedState) -> np.ndarray:
        return np.asarray(state.q[7:], dtype=float)

    def limits(self, state: AugmentedState, m: int) -> tuple[np.ndarray, np.ndarray]:
        return self.lower, self.upper

    def _describe(self) -> str:
        return f"{self.lower.size} joints"


def side_step_limits(limits: StepLimits, side: str) -> np.ndarray:
    """(3, 2) bounds ``[[dx_lo, dx_hi], [dy_lo, dy_hi], [dyaw_lo, dyaw_hi]]`` of a step that
    places a footprint of ``side`` relative to the previous (other) footprint [m, m, rad]."""
    box = np.array([limits.dx, limits.dy, limits.dyaw], dtype=float)
    if side == "right":
        box[1:] = -box[1:, ::-1]
    return box


def within_step_limits(stance: Footstep, step: Footstep, limits: StepLimits) -> Footstep:
    """``step`` moved into the step limits of its side from the ``stance`` (other) foot: its
    relative pose (dx, dy, dyaw) [m, m, rad] in the stance's frame clipped to the box, so a
    step already inside is returned as it is."""
    box = side_step_limits(limits, step.side)
    d = relative(stance.pose, step.pose)
    clipped = np.clip(d, box[:, 0], box[:, 1])
    if np.array_equal(clipped, d):
        return step
    return Footstep.at(step.side, compose(stance.pose, clipped))


class StepLimitsTask(BoundTask):
    """Every virtual link inside the step limits of its side.

    Args:
        limits: bounds of a left step (a right step mirrors them).
    """

    name = "step_limits"

    def __init__(self, limits: StepLimits):
        self.set_target(limits)

    def set_target(self, target: StepLimits) -> None:
        """Use other step limits (of a left step)."""
        if not isinstance(target, StepLimits):
            raise InvalidInput(f"step limits must be a StepLimits, got {type(target).__name__}")
        self.limits_left = target
        self._boxes: dict[tuple[str, ...], tuple[np.ndarray, np.ndarray]] = {}

    def indices(self, state: AugmentedState) -> np.ndarray:
        return np.arange(state.nv, state.n)

    def error(self, state: AugmentedState) -> np.ndarray:
        return np.asarray(state.chain, dtype=float)

    def boxes(self, sides: Sequence[str]) -> tuple[np.ndarray, np.ndarray]:
        """(3k,) lower and upper bounds of the links that place footprints of ``sides``
        (read-only arrays, kept for the next call with the same sides)."""
        key = tuple(sides)
        cached = self._boxes.get(key)
        if cached is None:
            boxes = np.array([side_step_limits(self.limits_left, s) for s in key]).reshape(-1, 2)
            cached = boxes[:, 0].copy(), boxes[:, 1].copy()
            for bound in cached:
                bound.flags.writeable = False
            self._boxes[key] = cached
        return cached

    def clip(self, links: np.ndarray, sides: Sequence[str]) -> np.ndarray:
        """``links`` (3k,) clipped into the limits of their footprints' ``sides``."""
        if not len(sides):
            return links
        lower, upper = self.boxes(sides)
        return np.clip(links, lower, upper)

    def limits(self, state: AugmentedState, m: int) -> tuple[np.ndarray, np.ndarray]:
        return self.boxes(state.sides[2:])

    def _describe(self) -> str:
        lim = self.limits_left
        return f"left step dx={lim.dx}, dy={lim.dy}, dyaw={lim.dyaw}"
