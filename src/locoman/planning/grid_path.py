"""Collision-free paths of the stance centre on a grid, for the chain's initial guess.

The ground is a grid of ``resolution`` cells [m]; a cell is blocked when its centre is closer
than ``clearance`` to an obstacle (the stance's footprint radius plus a margin). Dijkstra over
the 8-connected free cells (scipy's csgraph) gives the shortest grid path from the start to
every cell; line-of-sight shortcuts then make each path a short polyline.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from locoman.tasks import DiscObstacle, Obstacle

NEIGHBOURS = np.array([(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)])


def extent(o: Obstacle) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper corners (2,) of the obstacle's bounding box [m]."""
    if isinstance(o, DiscObstacle):
        return o.center - o.radius, o.center + o.radius
    return o.vertices.min(axis=0), o.vertices.max(axis=0)


def point_distance(o: Obstacle, p: np.ndarray) -> float:
    """Signed distance [m] of the obstacle ``o`` to the point ``p`` (2,) [m]."""
    return float(o.signed_distance(np.asarray(p, dtype=float)[None])[0])


class Grid:
    """Blocked cells around a set of points, and shortest paths from a start among them.

    Args:
        start: (2,) start of every path; its cell is free even when blocked (the robot stands
            there), and an obstacle it stands nearer than ``clearance`` blocks only the cells
            nearer to it still (the robot may walk away from it) [m].
        points: (m, 2) points the grid must cover, e.g. candidate goals [m].
        obstacles: ground obstacles.
        clearance: minimal distance of a free cell centre to every obstacle [m].
        resolution: cell size [m].
        border: extra room around the points [m]; the grid also covers every obstacle that
            reaches into that room, with ``clearance`` and two cells around it (so that a path
            can go around it).
    """

    def __init__(
        self,
        start: np.ndarray,
        points: np.ndarray,
        obstacles: Sequence[Obstacle],
        *,
        clearance: float,
        resolution: float = 0.05,
        border: float = 1.0,
    ):
        self.resolution = resolution
        every = np.vstack([start, points])
        self.origin = every.min(axis=0) - border
        top = every.max(axis=0) + border
        room = clearance + 2 * resolution
        for o in obstacles:
            low, high = extent(o)
            if np.all(low <= top) and np.all(high >= self.origin):
                self.origin = np.minimum(self.origin, low - room)
                top = np.maximum(top, high + room)
        self.shape = tuple(int(v) for v in np.ceil((top - self.origin) / resolution) + 1)
        ii, jj = np.meshgrid(np.arange(self.shape[0]), np.arange(self.shape[1]), indexing="ij")
        centres = np.column_stack([ii.ravel(), jj.ravel()]) * resolution + self.origin
        self.start = np.asarray(start, dtype=float)
        blocked = np.zeros(centres.shape[0], dtype=bool)
        for o in obstacles:  # one the start stands nearer: only the cells nearer still
            own = min(clearance, point_distance(o, self.start))
            blocked |= o.signed_distance(centres) < own
        self.blocked = blocked.reshape(self.shape)
        self.blocked[self.cell(self.start)] = False
        self._predecessors = self._shortest_tree()

    def cell(self, p: np.ndarray) -> tuple[int, int]:
        """Index of the cell that holds ``p`` (clamped into the grid)."""
        i, j = self.cells(np.asarray(p, dtype=float)[None])[0]
        return int(i), int(j)

    def cells(self, points: np.ndarray) -> np.ndarray:
        """(m, 2) indices of the cells that hold ``points`` (m, 2) (clamped into the grid)."""
        index = np.round((points - self.origin) / self.resolution).astype(int)
        return np.clip(index, 0, np.array(self.shape) - 1)

    def point(self, cell: tuple[int, int]) -> np.ndarray:
        """Centre of a cell [m]."""
        return np.array(cell, dtype=float) * self.resolution + self.origin

    def farthest_visible(self, points: np.ndarray, i: int) -> int:
        """The largest ``j > i`` such that the segment from ``points[i]`` to ``points[j]``
        ((m, 2) [m]) crosses free cells only; ``i + 1`` when there is none."""
        ends = points[i + 1 :] - points[i]
        longest = float(np.max(np.linalg.norm(ends, axis=1)))
        n = int(np.ceil(longest / (0.5 * self.resolution))) + 1
        samples = points[i] + np.linspace(0.0, 1.0, n)[None, :, None] * ends[:, None, :]
        row, col = self.cells(samples.reshape(-1, 2)).T
        clear = np.flatnonzero(~self.blocked[row, col].reshape(len(ends), n).any(axis=1))
        return i + 1 + int(clear[-1]) if clear.size else i + 1

    def _shortest_tree(self) -> np.ndarray:
        """Predecessor of every cell on its shortest 8-connected path from the start."""
        n0, n1 = self.shape
        free = ~self.blocked
        index = np.arange(n0 * n1).reshape(self.shape)
        rows, cols, weights = [], [], []
        for di, dj in NEIGHBOURS:
            a = (slice(max(0, -di), n0 - max(0, di)), slice(max(0, -dj), n1 - max(0, dj)))
            b = (slice(max(0, di), n0 - max(0, -di)), slice(max(0, dj), n1 - max(0, -dj)))
            ok = free[a] & free[b]
            rows.append(index[a][ok])
            cols.append(index[b][ok])
            weights.append(np.full(int(ok.sum()), np.hypot(di, dj)))
        graph = coo_matrix(
            (np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))),
            shape=(n0 * n1, n0 * n1),
        ).tocsr()
        start = int(np.ravel_multi_index(self.cell(self.start), self.shape))
        _, predecessors = dijkstra(graph, indices=start, return_predecessors=True)
        return np.asarray(predecessors)

    def path(self, goal: np.ndarray) -> np.ndarray | None:
        """Waypoints (m, 2) from the start to ``goal`` [m] over free cells, shortcut by line of
        sight; None when the goal's cell is blocked or cut off from the start."""
        c = self.cell(goal)
        if self.blocked[c]:
            return None
        start = int(np.ravel_multi_index(self.cell(self.start), self.shape))
        node = int(np.ravel_multi_index(c, self.shape))
        cells = []
        while node != start:
            if node < 0:
                return None
            cells.append(np.unravel_index(node, self.shape))
            node = int(self._predecessors[node])
        inner = [self.point((int(i), int(j))) for i, j in cells[::-1][:-1]]
        points = np.array([self.start, *inner, np.asarray(goal, dtype=float)])
        waypoints = [points[0]]
        i = 0
        while i < len(points) - 1:
            i = self.farthest_visible(points, i)
            waypoints.append(points[i])
        return np.array(waypoints)


def grid_path(
    start: np.ndarray,
    goal: np.ndarray,
    obstacles: Sequence[Obstacle],
    *,
    clearance: float,
    resolution: float = 0.05,
) -> np.ndarray | None:
    """Waypoints (m, 2) from ``start`` to ``goal`` [m] that keep ``clearance`` from every
    obstacle, or None when the goal is blocked or unreachable."""
    grid = Grid(start, goal[None], obstacles, clearance=clearance, resolution=resolution)
    return grid.path(goal)
