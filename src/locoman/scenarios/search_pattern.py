"""How the look searches for a target it does not see: a `SearchPattern`.

A pattern's gaze points are points (bearing from the stance's heading [rad], distance from the
stance midpoint [m], at the pattern's height) looked at in turn; then the robot turns in place
by ``turn``, the gaze held on the last point ahead of the turn, and looks at the ``after``
points from the turned stance. `locoman.scenarios.phases.search.floor_search` derives one from
the cameras.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from locoman.errors import InvalidInput
from locoman.geometry import Footstep
from locoman.robots import StepLimits
from locoman.tasks.limited_steps import spacing_within_step_limits, steps_within_step_limits
from locoman.walking import PatternGenerator, stance_half_width, walk_footsteps

Point = tuple[float, float]
"""A gaze point: (bearing from the stance's heading [rad], distance from its midpoint [m])."""


@dataclass(frozen=True)
class SearchPattern:
    """How the look searches for a target it does not see (see the module).

    Attributes:
        updates: perception updates with the head as it stands, before the gaze search.
        points: the gaze points, in turn (`Point`).
        after: the gaze points looked at after the turn (from the turned stance).
        settled: the gaze is on its point below this gaze error (sine of the angle off axis).
        dwell: a gaze point is held this long once the gaze is on it [s] ...
        hold: ... and at most this long in all [s].
        turn: the turn in place after the gaze search [rad] (positive: to the left).
        turn_step: the turn of each pair of steps [rad] (within the step limits' dyaw).
        face: a target seen at a bearing beyond this from the stance's heading [rad] is faced
            first: the robot turns in place toward it before it plans (a plan toward a target
            behind the feet walks backward while turning, and fell; docs/reliability.md,
            class 16).
        height: the gaze points' height above the floor [m] (a target at a height, the door's
            handle: on floor points its images were at their top edge; class 43).
    """

    updates: int = 5
    points: tuple[Point, ...] = ((-1.2, 1.8), (0.0, 1.8), (1.2, 1.8))
    after: tuple[Point, ...] = ()
    settled: float = 0.05
    dwell: float = 0.3
    hold: float = 9.0
    turn: float = math.pi
    turn_step: float = 0.4
    face: float = math.pi / 2
    height: float = 0.0

    def __post_init__(self) -> None:
        if self.updates < 1 or not self.points:
            raise InvalidInput("a search pattern needs at least one update and one gaze point")
        for points in (self.points, self.after):
            jumps = np.abs(np.diff([0.0, *(b for b, _ in points)]))
            if np.any(jumps >= math.pi / 2):
                raise InvalidInput(
                    f"search bearings must be less than pi/2 apart in turn (from 0), got "
                    f"{[b for b, _ in points]} rad"
                )
            if any(not d > 0.0 for _, d in points):
                raise InvalidInput(f"search distances must be positive, got {list(points)}")
        if not (0.0 < self.turn_step <= abs(self.turn) or self.turn == 0.0):
            raise InvalidInput(f"search turn_step must be in (0, |turn|], got {self.turn_step} rad")
        if not (math.isfinite(self.height) and self.height >= 0.0):
            raise InvalidInput(f"search height must be >= 0 m, got {self.height} m")
        if not 0.0 < self.face <= math.pi:
            raise InvalidInput(f"search face must be in (0, pi] rad, got {self.face} rad")

    @property
    def bearings(self) -> tuple[float, ...]:
        """The gaze points' bearings [rad], in turn."""
        return tuple(b for b, _ in self.points)

    def turning_steps(
        self, generator: PatternGenerator, limits: StepLimits, turn: float | None = None
    ) -> tuple[Footstep, ...]:
        """The steps that turn the generator's current stance by ``turn`` [rad] (the
        pattern's ``turn`` when None), in pairs of at most ``turn_step``, inside the step
        ``limits``: the feet's spacing as they stand, brought into the range whose turning
        steps are inside (a landing drift may have put it outside: docs/reliability.md class
        87), each step then moved into the limits from the foot it is taken from."""
        turn = self.turn if turn is None else turn
        left, right = generator.footprints[:2]
        pairs = math.ceil(abs(turn) / self.turn_step - 1e-9)
        dyaw = math.copysign(abs(turn) / pairs / 2.0, turn)
        spacing = spacing_within_step_limits(2.0 * stance_half_width(left, right), limits, 2 * dyaw)
        steps = walk_footsteps(left, right, 2 * pairs, dyaw=dyaw, half_width=spacing / 2.0)
        return steps_within_step_limits({"left": left, "right": right}, steps, limits)

    def describe(self) -> str:
        """The gaze points and the turn, for a "not found" verdict."""

        def listed(points: tuple[Point, ...]) -> str:
            return ", ".join(f"({b:+.1f} rad, {d:.1f} m)" for b, d in points)

        text = f"the gaze at {listed(self.points)}, then turning {self.turn:.2f} rad in place"
        return text + (f", then the gaze at {listed(self.after)}" if self.after else "")
