"""Clearance of every planned footprint from the ground obstacles."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from locoman.errors import InvalidInput
from locoman.robots import SoleGeometry
from locoman.tasks.base import MinimumTask
from locoman.tasks.obstacles import DiscObstacle, Obstacle, PolygonObstacle
from locoman.tasks.state import AugmentedState


class ObstacleClearanceTask(MinimumTask):
    """Inequality task: one row per planned footprint and obstacle, clearance >= ``margin`` [m].

    The two current feet (rows 0 and 1) do not move and get no rows; the planner checks them
    once before planning.

    Args:
        sole: the sole rectangle.
        obstacles: discs and convex polygons on the ground.
        margin: minimal clearance [m].
    """

    name = "obstacle_clearance"
    what = "obstacle margin"

    def __init__(
        self, sole: SoleGeometry, *, obstacles: Sequence[Obstacle] = (), margin: float = 0.02
    ):
        self.sole = sole
        self.set_target(margin)
        self.obstacles: tuple[Obstacle, ...] = ()
        self.set_obstacles(obstacles)

    def set_obstacles(self, obstacles: Sequence[Obstacle]) -> None:
        """Replace the obstacles (a sequence of `DiscObstacle` and `PolygonObstacle`)."""
        try:
            obstacles = tuple(obstacles)
        except TypeError as e:
            raise InvalidInput(
                "obstacles must be a sequence of DiscObstacle or PolygonObstacle, "
                f"got {obstacles!r}"
            ) from e
        for o in obstacles:
            if not isinstance(o, (DiscObstacle, PolygonObstacle)):
                raise InvalidInput(
                    f"obstacles must be DiscObstacle or PolygonObstacle, got {type(o).__name__}"
                )
        self.obstacles = obstacles

    def evaluate(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray]:
        values, grads = [], []
        for row in range(2, len(state.sides)):
            pose = state.footsteps[row]
            for o in self.obstacles:
                d, g = o.clearance(pose, self.sole)
                values.append(d)
                grads.append(g @ state.footstep_jacobians[row])
        m = len(values)
        J_chain = np.array(grads, dtype=float).reshape(m, state.chain.size)
        return np.array(values, dtype=float), state.augment(np.zeros((m, state.nv)), J_chain)

    def _describe(self) -> str:
        return f"{len(self.obstacles)} obstacles, {super()._describe()}"
