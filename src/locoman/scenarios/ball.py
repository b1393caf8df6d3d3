"""The ball scenario: walk to a ball on the ground and put the palm on it (the paper's IV-C).

The grasp point is the top of the ball: the highest point of a ball on the ground, so the one
the robot reaches with the least crouching, and a hand coming from above does not push the ball
away. The palm's orientation is left free: asking for the palm down as well makes the planner
fold JVRC-1 over straight knees at their limit, a posture the walk cannot blend into. With
``grasp="side"`` the grasp point is instead the point of the ball's equator that faces the
robot's start (the origin).

Randomized placement (`BallScenario.randomized`): the centre's x and y drawn uniformly from
``RANDOM`` (1.6 to 2.4 m ahead, 0.4 m to either side), on the ground (the acceptance runs'
placements). A ball given by its centre may be anywhere on the ground at a horizontal distance
from the robot's start (the origin) within ``DISTANCE`` (1 to 3 m), in any direction
(`around`: a sweep's draw); the robot searches for one out of view (`LookPhase`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from locoman.checks import check_range, validate_point
from locoman.errors import InvalidInput, UnknownChoice
from locoman.robots import SIDES
from locoman.scenarios.disturbances import MAX_MOVE
from locoman.scenarios.scenario import Scenario
from locoman.sim.objects import Ball, ObjectState, SceneObject
from locoman.tasks import DiscObstacle, Obstacle

GRASPS = ("top", "side")
DEFAULT_CENTER = (2.0, 0.0, 0.10)  # [m]
DEFAULT_RADIUS = 0.10  # [m]
RANDOM = {"x": (1.6, 2.4), "y": (-0.4, 0.4)}  # [m], the ball's centre of a randomized scene
DISTANCE = (1.0, 3.0)
"""[m] the ball's horizontal distance from the robot's start (the origin), any bearing."""
SEARCH_FLOOR = (0.3, DISTANCE[1] + MAX_MOVE)
"""[m] the floor the look searches (`Scenario.search_floor`): from a ball at the feet (its
centre 0.3 m from the stance midpoint) out to the farthest placement rolled its longest roll."""


def around(distance: float, bearing: float, radius: float = DEFAULT_RADIUS) -> tuple[float, ...]:
    """(3,) the centre of a ball on the ground at ``distance`` [m] and ``bearing`` [rad] from
    the origin (bearing 0: +x)."""
    return (distance * math.cos(bearing), distance * math.sin(bearing), radius)


class BallScenario(Scenario):
    """A ball of ``radius`` [m] centred at ``center`` (3,) [m] (on the ground: z = radius).

    Args:
        center: the ball's centre in the world [m].
        radius: [m].
        hand: the hand that goes to the ball.
        grasp: ``"top"`` (the top of the ball) or ``"side"`` (the side facing the robot's
            start).
    """

    name = "ball"
    target_object = "ball"
    target_rolls = True
    searched_when_lost = True
    distance_range: tuple[float, float] | None = DISTANCE
    search_floor = SEARCH_FLOOR
    """[m] the centre's horizontal distance from the origin it may have (None: unchecked)."""

    def __init__(
        self,
        *,
        center: Sequence[float] | np.ndarray = DEFAULT_CENTER,
        radius: float = DEFAULT_RADIUS,
        hand: str = "right",
        grasp: str = "top",
    ):
        self.center = validate_point(center, "ball centre")
        if not (np.isfinite(radius) and radius > 0):
            raise InvalidInput(f"ball radius must be a positive number of metres, got {radius}")
        if self.center[2] < radius - 1e-9:
            raise InvalidInput(
                f"ball centre z = {self.center[2]:g} m is below its radius {radius:g} m: the ball "
                "would be in the ground"
            )
        if self.distance_range is not None:
            lo, hi = self.distance_range
            check_range(
                f"{self.name} scenario: the ball centre's horizontal distance from the robot's "
                "start (--target X Y)",
                round(float(np.hypot(*self.center[:2])), 6),
                (lo, hi),
            )
        if hand not in SIDES:
            raise UnknownChoice("hand", hand, SIDES)
        if grasp not in GRASPS:
            raise UnknownChoice("grasp", grasp, GRASPS)
        self.radius = float(radius)
        self.hand = hand
        self.grasp = grasp

    @classmethod
    def randomized(cls, seed: int) -> BallScenario:
        """The default ball moved to x, y drawn uniformly from ``RANDOM`` by ``seed``."""
        rng = np.random.default_rng(seed)
        x, y = (float(rng.uniform(*RANDOM[key])) for key in ("x", "y"))
        return cls(center=(x, y, DEFAULT_RADIUS))

    def objects(self) -> list[SceneObject]:
        return [Ball(name=self.target_object, position=tuple(self.center), radius=self.radius)]

    def footprint(self, position: np.ndarray) -> list[Obstacle]:
        """The disc the ball covers on the ground: a foot that steps on it kicks it away (seen
        in MuJoCo, a replanned last step's toe 4 cm into it)."""
        label = "the ball (--target)"
        return [DiscObstacle(float(position[0]), float(position[1]), self.radius, label=label)]

    def resting_height(self) -> float | None:
        """The radius, for a ball on the ground (its centre one radius up, as every
        randomized placement); None for one set higher (``--target X Y Z``)."""
        return self.radius if abs(self.center[2] - self.radius) < 1e-9 else None

    def grasp_point(self, state: ObjectState) -> np.ndarray:
        c = np.asarray(state.position, dtype=float)
        if self.grasp == "top":
            return c + np.array([0.0, 0.0, self.radius])
        toward = -c[:2] / max(float(np.linalg.norm(c[:2])), 1e-9)  # to the robot's start
        return c + self.radius * np.array([toward[0], toward[1], 0.0])

    def __repr__(self) -> str:
        return (
            f"BallScenario(center={np.round(self.center, 3).tolist()}, radius={self.radius:g}, "
            f"{self.hand} hand, grasp={self.grasp!r})"
        )
