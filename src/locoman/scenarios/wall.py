"""The wall scenario: a ball behind a long wall, reached by walking around it.

The robot starts at the origin facing +x. A wall (a box standing on the ground) runs along y
across its path, its centre line ``wall_distance`` ahead; the ball lies on the ground behind it,
hidden from the start (`WallScenario.hides`). The plain optimizer (zero links,
`FootstepPlanner(initial_guess="none")`) stalls with the chain pressed against the wall; the
planner's default initial guess walks a grid path around it (``docs/scenarios/wall.md``). The
ball's grasp point is its top, as in `BallScenario`.

For the planner the wall is a tall `PolygonObstacle` (`WallScenario.obstacles`): its base grown
by ``BODY_CLEARANCE`` on every side. The footprint-obstacle clearance alone would let a step
straddle a 0.1 to 0.2 m thick wall (a swing over it); being tall, the planner also keeps the
stance midpoints (the pelvis's path) a further ``STANCE_CLEARANCE`` off it, so that the arms
do not strike it while the robot turns about its end.

Ranges (checked, `InvalidInput` outside; `WallScenario.randomized` draws within ``RANDOM``):

| parameter | range | default |
|---|---|---|
| ``center``: the ball's centre; x beyond the wall's far face by | 0.6 .. 1.5 m | (2.0, 0.0, 0.10) |
| ``center`` y | -0.6 .. 0.6 m | |
| ``wall_distance``: x of the wall's centre line | 0.8 .. 1.5 m | 1.0 |
| ``wall_offset``: y of the wall's centre | -0.5 .. 0.5 m | 0.0 |
| ``wall_length`` | 1.0 .. 3.0 m | 2.0 |
| ``wall_thickness`` | 0.1 .. 0.2 m | 0.15 |
| ``wall_height`` | 1.0 .. 2.0 m | 1.2 |
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from locoman.checks import check_range
from locoman.geometry import rot2
from locoman.scenarios.ball import DEFAULT_RADIUS, BallScenario
from locoman.sim.objects import SceneObject, Wall
from locoman.tasks import Obstacle, PolygonObstacle

RANGES = {
    "behind": (0.6, 1.5),
    "ball_y": (-0.6, 0.6),
    "wall_distance": (0.8, 1.5),
    "wall_offset": (-0.5, 0.5),
    "wall_length": (1.0, 3.0),
    "wall_thickness": (0.1, 0.2),
    "wall_height": (1.0, 2.0),
}
"""Accepted range [m] of each parameter (``behind``: the ball's centre beyond the wall's far
face; ``ball_y``: its y)."""
RANDOM = {"behind": (0.8, 1.2), "ball_y": (-0.3, 0.3), "wall_offset": (-0.2, 0.2)}
"""Ranges [m] that `WallScenario.randomized` draws uniformly from (the rest at defaults)."""
BODY_CLEARANCE = 0.15
"""[m] the planner's obstacle is the wall's base grown by this much on every side."""


REACH_POSTURE_SPEED = 1.0
"""[rad/s] the wall's reach closes its posture error no faster (`Scenario.reach_posture_speed`).
The walk round the wall's end turns the torso and neck to the gaze, and its reaches start up
to 2.8 rad off their final posture (the door's and the balloon's defaults 1.5 and 1.6): at
1 rad/s the largest closes within the transfer's 3 s, and in random draws of postures 3 to
5.6 rad away the upper body's momentum rate moves the ZMP 0.2 to 0.8 cm, 1.8 to 6.7 cm at
the posture's gain (docs/reliability.md, class 83)."""


class WallScenario(BallScenario):
    """A ball on the ground behind a wall across the robot's path.

    Args (all [m], ranges in ``RANGES``):
        center: the ball's centre (on the ground: z = radius).
        wall_distance: x of the wall's centre line; the wall runs along y.
        wall_offset: y of the wall's centre.
        wall_length, wall_thickness, wall_height: the wall's box.
        radius: the ball's radius.
        hand: the hand that goes to the ball.
    """

    name = "wall"
    target_rolls = False  # its ball stays put behind the wall
    searched_when_lost = False
    distance_range = None  # the wall's own ranges (``RANGES``) place its ball
    reach_posture_speed = REACH_POSTURE_SPEED

    def __init__(
        self,
        *,
        center: Sequence[float] | np.ndarray = (2.0, 0.0, DEFAULT_RADIUS),
        wall_distance: float = 1.0,
        wall_offset: float = 0.0,
        wall_length: float = 2.0,
        wall_thickness: float = 0.15,
        wall_height: float = 1.2,
        radius: float = DEFAULT_RADIUS,
        hand: str = "right",
    ):
        super().__init__(center=center, radius=radius, hand=hand, grasp="top")
        values = {
            "wall_distance": wall_distance,
            "wall_offset": wall_offset,
            "wall_length": wall_length,
            "wall_thickness": wall_thickness,
            "wall_height": wall_height,
        }
        for key, value in values.items():
            check_range(f"wall scenario: {key}", value, RANGES[key])
        far_face = wall_distance + wall_thickness / 2
        lo, hi = RANGES["behind"]
        check_range(
            f"wall scenario: the ball's centre (--target) X, {lo:g} to {hi:g} m beyond the "
            f"wall's far face at {far_face:g} m,",
            self.center[0],
            (round(far_face + lo, 6), round(far_face + hi, 6)),
        )
        check_range(
            "wall scenario: the ball's centre (--target) Y", self.center[1], RANGES["ball_y"]
        )
        self.wall = Wall(
            name="wall",
            position=(float(wall_distance), float(wall_offset)),
            length=float(wall_length),
            yaw=np.pi / 2,
            thickness=float(wall_thickness),
            height=float(wall_height),
        )

    @classmethod
    def randomized(cls, seed: int, *, hand: str = "right") -> WallScenario:
        """The default scene with the ball's ``behind`` and ``ball_y`` and the wall's
        ``wall_offset`` drawn uniformly from ``RANDOM`` by ``seed``."""
        rng = np.random.default_rng(seed)
        draw = {key: float(rng.uniform(lo, hi)) for key, (lo, hi) in RANDOM.items()}
        wall = cls()
        far_face = wall.wall.position[0] + wall.wall.thickness / 2
        center = (far_face + draw["behind"], draw["ball_y"], wall.radius)
        return cls(center=center, wall_offset=draw["wall_offset"], radius=wall.radius, hand=hand)

    def objects(self) -> list[SceneObject]:
        return [*super().objects(), self.wall]

    def obstacles(self, grow: float = BODY_CLEARANCE) -> list[Obstacle]:
        """The planner's obstacles: the wall's base rectangle grown by ``grow`` [m], tall."""
        w = self.wall
        half = np.array([w.length / 2 + grow, w.thickness / 2 + grow])
        corners = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * half
        return [PolygonObstacle(corners @ rot2(w.yaw).T + w.position, tall=True)]

    def assumed_position(self) -> np.ndarray:
        """(3,) where the robot takes the ball to be while it is hidden: a ball in the middle
        of the ``RANDOM`` ranges behind this wall [m]."""
        far_face = self.wall.position[0] + self.wall.thickness / 2
        behind, ball_y = (float(np.mean(RANDOM[key])) for key in ("behind", "ball_y"))
        return np.array([far_face + behind, ball_y, self.radius])

    def first_guess(self) -> np.ndarray:
        """(3,) the grasp point the robot heads for while the ball is hidden: that of the
        `assumed_position` [m]."""
        return self.assumed_position() + np.array([0.0, 0.0, self.radius])

    def visible(self, eye: np.ndarray, point: np.ndarray) -> bool:
        """Not `hides`: the wall leaves ``point`` in sight of ``eye``."""
        return not self.hides(eye, point)

    def hides(self, eye: Sequence[float] | np.ndarray, point: Sequence[float] | np.ndarray) -> bool:
        """True when the wall blocks the sight line from ``eye`` (3,) to ``point`` (3,) [m]
        (sampled every centimetre)."""
        (base,) = self.obstacles(grow=0.0)
        a, b = np.asarray(eye, dtype=float), np.asarray(point, dtype=float)
        t = np.linspace(0.0, 1.0, max(2, int(np.linalg.norm(b[:2] - a[:2]) / 0.01) + 1))
        line = a + t[:, None] * (b - a)
        return bool(
            np.any((base.signed_distance(line[:, :2]) < 0) & (line[:, 2] < self.wall.height))
        )

    def __repr__(self) -> str:
        w = self.wall
        return (
            f"WallScenario(wall at ({w.position[0]:g}, {w.position[1]:g}), {w.length:g} x "
            f"{w.thickness:g} x {w.height:g} m, ball at {np.round(self.center, 3).tolist()}, "
            f"{self.hand} hand)"
        )
