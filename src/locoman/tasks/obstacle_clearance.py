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
        poses = np.asarray(state.footsteps[2:], dtype=float).reshape(-1, 3)
        J_feet = state.footstep_jacobians[2:]  # (n, 3, 3k)
        values = np.empty((len(poses), len(self.obstacles)))
        J_chain = np.empty((len(poses), len(self.obstacles), state.chain.size))
        for i, o in enumerate(self.obstacles):
            values[:, i], g = o.clearances(poses, self.sole)
            J_chain[:, i] = np.einsum("ni,nij->nj", g, J_feet)
        m = values.size  # rows: footprint-major, one per obstacle
        return values.reshape(m), state.augment(
            np.zeros((m, state.nv)), J_chain.reshape(m, state.chain.size)
        )

    def _describe(self) -> str:
        return f"{len(self.obstacles)} obstacles, {super()._describe()}"
