"""The two-hand task: both palm points around a target, across the stance (``hand="both"``).

The palm points go to ``target +/- spacing / 2 * a``, the left palm on the ``+a`` side, where
``a`` is the stance's lateral axis: horizontal, to the left of the mean heading of the two soles
(in the planner the soles sit on the final footprints, so the pair turns with the final stance;
in the controller it is the stance the feet hold). Position only (6 rows) [m]: the palms'
orientation is left to the posture. A hand pair holds an object between them, e.g. a balloon of
diameter ``spacing``.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from locoman.checks import validate_point
from locoman.errors import InvalidInput, UnknownChoice
from locoman.robots import SIDES, Robot
from locoman.tasks.base import Task
from locoman.tasks.hand import HandTask, Orientation
from locoman.tasks.state import AugmentedState

DEFAULT_SPACING = 0.26  # [m], between the palm points
HANDS = (*SIDES, "both")


def hand_task(
    robot: Robot, hand: str, *, target: np.ndarray | None = None, orientation: Orientation = None
) -> HandTask | BothHandsTask:
    """The manipulation task of ``hand``: `HandTask` of one side, or `BothHandsTask`."""
    if hand == "both":
        return BothHandsTask(robot, target=target, orientation=orientation)
    if hand not in SIDES:
        raise UnknownChoice("hand", hand, HANDS)
    return HandTask(robot, hand, target=target, orientation=orientation)


def palm_point(robot: Robot, data: pin.Data, hand: str) -> np.ndarray:
    """(3,) the palm point of ``hand`` in ``data``'s frame placements [m]; for ``both``, the
    midpoint of the two palm points."""
    sides = SIDES if hand == "both" else (hand,)
    points = [data.oMf[robot.frame_id(robot.palm_frame(side))].translation for side in sides]
    return np.mean(points, axis=0)


class BothHandsTask(Task):
    """Equality task on both palm points (left rows first), ``spacing`` [m] apart across the
    stance, centred on the target (see the module).

    Args:
        robot: the robot.
        target: (3,) the palms' midpoint target in the world [m] (None: set it later).
        orientation: None only (`set_target`).
        spacing: distance between the two palm points [m].
    """

    name = "hand"
    side = "both"
    orientation: Orientation = None
    position_rows = 6

    def __init__(
        self,
        robot: Robot,
        *,
        target: np.ndarray | None = None,
        orientation: Orientation = None,
        spacing: float = DEFAULT_SPACING,
    ):
        if not (math.isfinite(spacing) and spacing > 0):
            raise InvalidInput(f"the palms' spacing must be > 0 m, got {spacing}")
        self.robot = robot
        self.spacing = float(spacing)
        self.palms = [robot.frame_id(robot.palm_frame(side)) for side in SIDES]
        self.soles = [robot.frame_id(robot.sole_frame(side)) for side in SIDES]
        self.target = np.zeros(3)
        if target is not None:
            self.set_target(target, orientation=orientation)

    def set_target(self, target: np.ndarray, *, orientation: Orientation = None) -> None:
        """Aim the palms' midpoint at ``target`` (3,) [m]; no orientation can be asked."""
        if orientation is not None:
            raise InvalidInput("a two-hand target takes no palm orientation (None only)")
        self.target = validate_point(target, "hand target")

    def position_error(self, state: AugmentedState) -> float:
        """Norm of both palms' position errors [m] (each palm is at most that far off)."""
        return float(np.linalg.norm(self.error(state)))

    def error(self, state: AugmentedState) -> np.ndarray:
        return self.evaluate(state)[0]

    def jacobian(self, state: AugmentedState) -> np.ndarray:
        return self.evaluate(state)[1]

    def evaluate(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray]:
        psis = []
        J_heading = np.zeros(state.nv)
        for frame in self.soles:  # heading of each sole's x axis, and its derivative
            R = state.placement(frame).rotation
            c, s = R[0, 0], R[1, 0]
            n = c * c + s * s
            psis.append(math.atan2(s, c))
            dpsi = np.array([-R[2, 0] * c / n, -R[2, 0] * s / n, 1.0])
            J_heading += 0.5 * dpsi @ state.frame_jacobian(frame)[3:]
        turn = math.remainder(psis[0] - psis[1], math.tau)
        psi = psis[1] + 0.5 * turn  # the mean heading
        half = 0.5 * self.spacing
        lateral = np.array([-math.sin(psi), math.cos(psi), 0.0])
        d_lateral = np.array([-math.cos(psi), -math.sin(psi), 0.0])
        errors, rows = [], []
        for frame, sign in zip(self.palms, (1.0, -1.0), strict=True):
            p = state.placement(frame).translation
            errors.append(p - self.target - sign * half * lateral)
            J = state.frame_jacobian(frame)[:3] - sign * half * np.outer(d_lateral, J_heading)
            rows.append(J)
        return np.concatenate(errors), state.augment(np.vstack(rows))

    def _describe(self) -> str:
        return f"both palms {self.spacing:g} m apart around {np.round(self.target, 3).tolist()}"
