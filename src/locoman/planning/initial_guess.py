"""Initial guess of the chain: footsteps that turn and walk to a goal stance, within the limits.

Used where the plain gradient of the hand task would stall (targets to the side, behind, or
past an obstacle). A *stance* is the midpoint of two footprints and their mean heading
``(x, y, yaw)``; each foot sits ``width / 2`` to its side. Each step is the one, among a grid
spanning the step limits (shrunk by a stride factor), that brings the stance nearest to its aim
(distance over the stride plus turn over the turn rate): a point of the path ``lookahead``
ahead, facing along it, then the goal stance itself. It turns and walks at once, so a target
behind is approached walking backward while turning. Near obstacles, the steps that put the
sole's centre within ``free`` of one are avoided (the aim cuts the corners of the path). The
walk ends with the two feet on the goal stance.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from locoman.geometry import compose, other_side, rot2, stance_midpoint, wrap_angle
from locoman.planning.chain import FootstepChain
from locoman.robots import StepLimits
from locoman.tasks import Obstacle, side_step_limits


def foot_of(stance: np.ndarray, side: str, width: float) -> np.ndarray:
    """Pose of the ``side`` footprint of a stance with feet ``width`` apart."""
    sign = 1.0 if side == "left" else -1.0
    return compose(stance, np.array([0.0, sign * width / 2, 0.0]))


def goal_stance(start: np.ndarray, target_xy: np.ndarray, reach: np.ndarray) -> np.ndarray:
    """Stance facing away from ``start`` (2,) such that ``reach`` (2,), the palm point in the
    stance frame, lands on ``target_xy`` [m]. A target nearer than the reach is faced: the
    stance steps back (before, facing along that backward walk turned the stance around to
    the far side of the target, a walk of 8 to 12 steps for a goal 0.25 m ahead:
    docs/reliability.md class 37)."""
    heading = float(np.arctan2(*(target_xy - start)[::-1]))
    for _ in range(5):  # fixed point: face along the walk from the start to the stance
        walk = target_xy - rot2(heading) @ reach - start
        if np.linalg.norm(walk) < 1e-6 or walk @ rot2(heading)[:, 0] < 0.0:
            break  # there already, or a walk backward: keep facing the target
        heading = float(np.arctan2(walk[1], walk[0]))
    centre = target_xy - rot2(heading) @ reach
    return np.array([centre[0], centre[1], heading])


def goal_candidates(start: np.ndarray, target_xy: np.ndarray, reach: np.ndarray) -> np.ndarray:
    """(m, 3) goal stances that put ``reach`` on ``target_xy``: `goal_stance` first, then the
    same with the reach shortened to 3/4 ahead and the approach direction turned around the
    target by 20 to 60 degrees either way (for obstacles in the way)."""
    straight = goal_stance(start, target_xy, reach)
    out = []
    for turn in np.deg2rad([0, 20, -20, 40, -40, 60, -60]):
        for ahead in (1.0, 0.75):
            heading = straight[2] + turn
            centre = target_xy - rot2(heading) @ (reach * [ahead, 1.0])
            out.append([centre[0], centre[1], heading])
    return np.array(out)


def lookahead(path: np.ndarray, p: np.ndarray, distance: float) -> np.ndarray:
    """The point of the polyline ``path`` (m, 2) that lies ``distance`` [m] further along it
    than the point of the path nearest to ``p`` (the path's end at most)."""
    a, b = path[:-1], path[1:]
    d = b - a
    length = np.linalg.norm(d, axis=1)
    t = np.clip(np.einsum("ij,ij->i", p - a, d) / np.maximum(length**2, 1e-12), 0.0, 1.0)
    nearest = int(np.argmin(np.linalg.norm(a + t[:, None] * d - p, axis=1)))
    start = np.concatenate([[0.0], np.cumsum(length)])
    s = start[nearest] + t[nearest] * length[nearest] + distance
    if s >= start[-1]:
        return path[-1].copy()
    i = int(np.searchsorted(start, s, side="right") - 1)
    return a[i] + (s - start[i]) / max(length[i], 1e-12) * d[i]


class WalkGuess:
    """Footsteps from the current feet to a goal stance, within the step limits.

    Args:
        limits: step limits (of a left step).
        width: distance between the sole centres of a stance [m].
        stride: fraction of the step limits used per step (keeps room for the optimizer).
        lookahead: the stance aims at the point of the path this far ahead [m].
        max_steps: give up after this many steps.
        free: smallest distance of a sole's centre to an obstacle [m] (steps closer are taken
            only when no other step is free).
    """

    def __init__(
        self,
        limits: StepLimits,
        *,
        width: float,
        stride: float = 0.95,
        lookahead: float = 0.5,
        max_steps: int = 150,
        free: float = 0.0,
    ):
        self.limits = limits
        self.width = width
        self.stride = stride
        self.lookahead = lookahead
        self.max_steps = max_steps
        self.free = free
        self._steps = {side: self._step_grid(side) for side in ("left", "right")}
        self._stride = float(self._steps["left"][:, 0].max())
        self._turn = float(np.ptp(self._steps["left"][:, 2])) / 2

    def _step_grid(self, side: str) -> np.ndarray:
        """(m, 3) candidate steps spanning the side's (shrunk) step limits."""
        box = self._box(side)
        dx, dy, dyaw = (np.linspace(lo, hi, n) for (lo, hi), n in zip(box, (9, 4, 9), strict=True))
        return np.stack(np.meshgrid(dx, dy, dyaw, indexing="ij"), axis=-1).reshape(-1, 3)

    def _box(self, side: str) -> np.ndarray:
        """Step limits of a side, shrunk by the stride toward the nominal step."""
        box = side_step_limits(self.limits, side)
        nominal = np.array([0.0, (1.0 if side == "left" else -1.0) * self.width, 0.0])
        nominal = np.clip(nominal, box[:, 0], box[:, 1])
        return nominal[:, None] + self.stride * (box - nominal[:, None])

    def footsteps(
        self,
        chain: FootstepChain,
        goal: np.ndarray,
        waypoints: np.ndarray | None = None,
        obstacles: Sequence[Obstacle] = (),
    ) -> np.ndarray:
        """(k, 3) poses of footprints 1..k that walk from the chain's root to ``goal``.

        ``waypoints`` (m, 2), when given, is a path of the stance centre ending at the goal;
        the steps keep the soles' centres ``free`` from the ``obstacles`` where they can.
        """
        previous, side = chain.support, chain.support_side
        stance = stance_midpoint(chain.support, chain.other)
        inner = waypoints[1:-1] if waypoints is not None else np.zeros((0, 2))
        path = np.vstack([stance[:2], inner, goal[:2]])
        goal_feet = {s: foot_of(goal, s, self.width) for s in ("left", "right")}
        poses: list[np.ndarray] = []
        for _ in range(self.max_steps):
            side = other_side(side)
            if np.linalg.norm(goal[:2] - stance[:2]) < self.lookahead:
                aim = goal
            else:
                point = lookahead(path, stance[:2], self.lookahead)
                d = point - stance[:2]
                aim = np.array([point[0], point[1], np.arctan2(d[1], d[0])])
            foot = self._best_step(previous, side, aim, obstacles)
            poses.append(foot)
            stance = foot_of(foot, other_side(side), self.width)
            previous = foot
            if (
                len(poses) >= 2
                and self._at(poses[-1], goal_feet[side])
                and self._at(poses[-2], goal_feet[other_side(side)])
            ):
                break
        return np.array(poses).reshape(-1, 3)

    def _best_step(
        self, previous: np.ndarray, side: str, aim: np.ndarray, obstacles: Sequence[Obstacle]
    ) -> np.ndarray:
        """The footprint of ``side``, one step within the limits from ``previous``, whose stance
        is nearest to ``aim`` (x, y, yaw): distance over the stride plus turn over the turn
        rate, i.e. the steps still to go; among the steps free of ``obstacles`` if any."""
        steps = self._steps[side]
        c, s = np.cos(previous[2]), np.sin(previous[2])
        x = previous[0] + c * steps[:, 0] - s * steps[:, 1]
        y = previous[1] + s * steps[:, 0] + c * steps[:, 1]
        yaw = previous[2] + steps[:, 2]
        sign = 1.0 if side == "left" else -1.0  # the stance centre is width/2 to the other side
        cx = x + np.sin(yaw) * sign * self.width / 2
        cy = y - np.cos(yaw) * sign * self.width / 2
        turn = np.abs((yaw - aim[2] + np.pi) % (2 * np.pi) - np.pi)
        cost = np.hypot(cx - aim[0], cy - aim[1]) / self._stride + turn / self._turn
        if obstacles:
            centres = np.column_stack([x, y])
            gap = np.min([o.signed_distance(centres) for o in obstacles], axis=0)
            cost = np.where(gap < self.free, cost + 1e3 + 1e3 * (self.free - gap), cost)
        i = int(np.argmin(cost))
        return np.array([x[i], y[i], yaw[i]])

    @staticmethod
    def _at(pose: np.ndarray, goal: np.ndarray) -> bool:
        """Close enough for a guess: the optimizer moves the final stance anyway."""
        return bool(
            np.linalg.norm(pose[:2] - goal[:2]) < 0.05 and abs(wrap_angle(pose[2] - goal[2])) < 0.1
        )
