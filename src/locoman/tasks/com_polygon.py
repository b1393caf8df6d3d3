"""The CoM projection inside the final support polygon, with a margin.

The support polygon is the convex hull of the two final sole rectangles. Each hull edge gives a
row: the signed distance of the CoM's ground projection to the edge's line, positive inside
[m]. Its smallest value is the CoM margin. Both the CoM (robot) and the hull's corners (chain)
move, so the rows depend on both.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull

from locoman.robots import SoleGeometry
from locoman.tasks.base import MinimumTask
from locoman.tasks.com_polygon_core import edge_rows, stance_corners
from locoman.tasks.footprint import sole_corners
from locoman.tasks.hull_order import qhull_cycle
from locoman.tasks.state import AugmentedState


def edge_distances(points: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Signed distances of ``p`` (2,) to the hull edges of ``points`` (positive inside) [m].

    Returns ``(f, ia, ib)``: (m,) distances and the indices of each edge's start and end points
    (counter-clockwise).
    """
    ia = hull_cycle(points)
    ib = np.concatenate((ia[1:], ia[:1]))  # each edge's end: the next corner
    e = points[ib] - points[ia]
    w = p - points[ia]
    return (e[:, 0] * w[:, 1] - e[:, 1] * w[:, 0]) / _lengths(e), ia, ib


def hull_cycle(points: np.ndarray) -> np.ndarray:
    """Indices of the convex hull's vertices of 2D ``points`` (n, 2), counter-clockwise:
    ``ConvexHull(points).vertices``, cycle start included (`hull_order.qhull_cycle`, compiled;
    qhull itself when a near tie leaves the order to it, as for aligned soles)."""
    cycle, ok = qhull_cycle(np.ascontiguousarray(points, dtype=float))
    return cycle if ok else np.asarray(ConvexHull(points).vertices, dtype=np.int64)


def _lengths(e: np.ndarray) -> np.ndarray:
    """(m,) norms of the rows of ``e`` (m, 2) [m] (`np.linalg.norm` without its overhead)."""
    return np.sqrt(np.add.reduce(e * e, axis=1))


class ComPolygonTask(MinimumTask):
    """Inequality task: every hull edge's signed distance to the CoM projection >= ``margin``.

    Args:
        sole: the sole rectangle.
        margin: minimal distance of the CoM projection from the polygon's boundary [m].
    """

    name = "com_polygon"
    what = "CoM margin"

    def __init__(self, sole: SoleGeometry, *, margin: float = 0.02):
        self.sole = sole
        self._local = np.ascontiguousarray(sole_corners(sole), dtype=float)
        self.set_target(margin)

    def com_margin(self, state: AugmentedState) -> float:
        """Signed distance of the CoM projection inside the final support polygon [m]."""
        last = len(state.sides) - 2
        points, _ = stance_corners(
            state.footsteps[last:], self._local, state.footstep_jacobians[last:]
        )
        return float(np.min(edge_distances(points, state.p_world_com[:2])[0]))

    def evaluate(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray]:
        last = len(state.sides) - 2
        points, J_points = stance_corners(
            state.footsteps[last:], self._local, state.footstep_jacobians[last:]
        )
        cycle = hull_cycle(points)
        return edge_rows(points, J_points, cycle, state.p_world_com[:2], state.J_com[:2], state.nv)
