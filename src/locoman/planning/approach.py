"""Where to stand to reach a target and how to walk there: the chain's initial guess.

The goal stance puts a nominal reach point (palm target in the stance frame) on the target:
0.30 m ahead at table height, up to 0.60 m near the ground where the robot bends over (the
arm then clears the legs), 0.22 m to the hand's side (straight ahead for both hands). When
obstacles block the straight walk, candidate stances around the target are tried (reach
shortened, approach direction turned by up to 60 degrees), each reached along its shortest grid
path, and the walk with the fewest steps wins; a second walk, whose steps keep the soles off
the obstacles, is the fallback.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np

from locoman.errors import InvalidInput
from locoman.planning.chain import FootstepChain
from locoman.planning.grid_path import Grid, point_distance
from locoman.planning.initial_guess import WalkGuess, goal_candidates
from locoman.tasks import Obstacle
from locoman.tasks.grasp_stance import GraspStance, GraspStanceTask

GRID_RESOLUTION = 0.1  # [m], cells of the detour search


def reach_point(height: float, hand: str) -> np.ndarray:
    """(2,) nominal palm target in the goal stance frame for a target at ``height`` [m]."""
    ahead = 0.30 + 0.30 * float(np.clip((0.9 - height) / 0.8, 0.0, 1.0))
    return np.array([ahead, {"right": -0.22, "left": 0.22}.get(hand, 0.0)])


def grasp_stance_task(
    target: np.ndarray, hand: str, stance: GraspStance | None
) -> GraspStanceTask | None:
    """The planner's `GraspStanceTask` of ``stance`` for the ``hand``'s palm on ``target`` (3,)
    [m] about the nominal `reach_point` (None without a ``stance``); InvalidInput for both
    hands."""
    if stance is None:
        return None
    if hand not in ("left", "right"):
        raise InvalidInput(f"a grasp stance needs one hand (left or right), got {hand!r}")
    return GraspStanceTask(stance, target=target, reach=reach_point(float(target[2]), hand))


def segment_clearance(o: Obstacle, a: np.ndarray, b: np.ndarray) -> float:
    """Smallest signed distance of the obstacle to points along the segment [a, b] [m]."""
    t = np.linspace(0.0, 1.0, max(2, int(np.linalg.norm(b - a) / 0.05) + 1))
    return float(np.min(o.signed_distance(a + t[:, None] * (b - a))))


class Approach:
    """Goal stance and footsteps toward a palm target, around ground obstacles.

    Args:
        walk: the footstep generator.
        clearance: smallest distance of a stance centre to an obstacle [m].
    """

    def __init__(self, walk: WalkGuess, *, clearance: float):
        self.walk = walk
        self.clearance = clearance

    def goals(
        self, start: np.ndarray, target: np.ndarray, hand: str, obstacles: Sequence[Obstacle]
    ) -> np.ndarray:
        """(m, 3) free goal stances for a palm ``target`` (3,), the preferred one first."""
        reach = reach_point(float(target[2]), hand)
        return np.array(
            [
                g
                for g in goal_candidates(start[:2], target[:2], reach)
                if all(o.signed_distance(g[None, :2])[0] >= self.clearance for o in obstacles)
            ]
        ).reshape(-1, 3)

    def blocked(self, start: np.ndarray, goal: np.ndarray, obstacles: Sequence[Obstacle]) -> bool:
        """True when an obstacle lies within the clearance of the straight walk to ``goal``;
        one the ``start`` already stands nearer, only when the walk comes nearer still (a ball
        that rolled to the feet blocked every walk away from it: docs/reliability.md class 90)."""
        a = start[:2]
        return any(
            segment_clearance(o, a, goal[:2]) < min(self.clearance, point_distance(o, a))
            for o in obstacles
        )

    def walks(
        self,
        chain: FootstepChain,
        start: np.ndarray,
        goals: np.ndarray,
        obstacles: Sequence[Obstacle],
    ) -> Iterator[np.ndarray]:
        """Footprints 1..k (k, 3) of walks to a goal, best first: to the first of ``goals``
        when its straight walk is clear, else to the goal whose grid-path walk takes the fewest
        steps; then, near obstacles, the same with every step's sole kept free of them (a walk
        that cuts a corner of the path can put a footprint in an obstacle, out of which the
        optimizer may find no way). Nothing when no goal is reachable. ``start`` is the
        current stance (x, y, yaw)."""
        if not self.blocked(start, goals[0], obstacles):
            yield self.walk.footsteps(chain, goals[0])
            if obstacles:
                yield self.walk.footsteps(chain, goals[0], obstacles=obstacles)
            return
        grid = Grid(
            start[:2], goals[:, :2], obstacles, clearance=self.clearance, resolution=GRID_RESOLUTION
        )
        routes = [(g, path) for g in goals if (path := grid.path(g[:2])) is not None]
        for avoid in ((), obstacles):
            walks = [self.walk.footsteps(chain, g, path, avoid) for g, path in routes]
            if walks:
                yield min(walks, key=len)
