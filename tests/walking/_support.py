"""Helpers of the walking tests: test walks, sole rectangles, support polygons."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import ConvexHull

from locoman.walking import Footstep, WalkTrajectory, walk_footsteps

SOLE_LENGTH = 0.22  # conservative test sole [m] (JVRC-1: 0.252 x 0.10), centred on the footprint
SOLE_WIDTH = 0.10
ZC = 0.814
LEFT = Footstep("left", 0.0, 0.095)
RIGHT = Footstep("right", 0.0, -0.095)

WALKS = {
    "forward": walk_footsteps(LEFT, RIGHT, 10, dx=0.2),
    "sideways": walk_footsteps(LEFT, RIGHT, 6, dy=0.05),
    "turn": walk_footsteps(LEFT, RIGHT, 8, dyaw=math.pi / 16),
    "backward": walk_footsteps(LEFT, RIGHT, 4, dx=-0.15),
}


def sole_corners(x: float, y: float, yaw: float) -> NDArray[np.float64]:
    """(4, 2) corners of the test sole at a sole centre pose."""
    half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * [SOLE_LENGTH / 2, SOLE_WIDTH / 2]
    rotation = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    return half @ rotation.T + [x, y]


def support_margins(trajectory: WalkTrajectory, points: NDArray[np.float64]) -> NDArray[np.float64]:
    """(n,) signed distance [m] of points (n, 2) inside the support polygon of each sample
    (negative outside): the stance sole in single support, the hull of both in double."""
    feet = {"left": trajectory.left, "right": trajectory.right}
    hulls: dict[tuple[tuple[float, float, float], ...], NDArray[np.float64]] = {}
    margins = np.empty(len(points))
    for i, (point, support) in enumerate(zip(points, trajectory.support, strict=True)):
        used = ["left", "right"] if support == "double" else [str(support)]
        poses = tuple(
            (float(feet[side].position[i, 0]), float(feet[side].position[i, 1]), feet[side].yaw[i])
            for side in used
        )
        if poses not in hulls:
            corners = np.vstack([sole_corners(*pose) for pose in poses])
            hulls[poses] = ConvexHull(corners).equations  # a x + b y + c <= 0 inside, |(a, b)| = 1
        equations = hulls[poses]
        margins[i] = -np.max(equations[:, :2] @ point + equations[:, 2])
    return margins
