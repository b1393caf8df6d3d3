"""A trail in the viser scene: a polyline through the points so far (CoM, ZMP)."""

from __future__ import annotations

import numpy as np
import viser


class Trail:
    """A polyline named ``name`` through at most the last ``limit`` points.

    Args:
        scene: the viser scene.
        name: scene node name.
        color: RGB [0-255].
        thickness: line thickness [m].
        limit: most points kept (the oldest go first).
    """

    def __init__(
        self,
        scene: viser.SceneApi,
        name: str,
        color: tuple[int, int, int],
        *,
        thickness: float = 0.008,
        limit: int = 3000,
    ):
        self.scene = scene
        self.name = name
        self.color = color
        self.thickness = thickness
        self.limit = limit
        self.points: list[np.ndarray] = []
        self._node: viser.SceneNodeHandle | None = None

    def set(self, points: np.ndarray) -> None:
        """Draw the polyline through ``points`` (n, 3) [m] (rows not finite are skipped)."""
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        p = p[np.all(np.isfinite(p), axis=1)][-self.limit :]
        self.points = list(p)
        if self._node is not None:
            self._node.remove()
            self._node = None
        if len(p) >= 2:
            segments = np.stack([p[:-1], p[1:]], axis=1)
            self._node = self.scene.add_line_segments(
                self.name, segments, self.color, thickness=self.thickness
            )

    def clear(self) -> None:
        """Remove every point."""
        self.set(np.zeros((0, 3)))
