"""The scenario's world in the viser scene: the target object, its grasp point, the ground
obstacles (discs as flat cylinders, polygons as prisms: tall ones 1 m high)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import viser

from locoman.tasks import DiscObstacle, Obstacle, PolygonObstacle

OBSTACLE_COLOUR = (140, 140, 140)
TARGET_COLOUR = (255, 120, 0)
GRASP_COLOUR = (255, 230, 0)
TALL = 1.0  # [m] drawn height of a tall obstacle
FLAT = 0.01  # [m] drawn height of a ground obstacle


class WorldView:
    """The target object (a sphere of ``radius`` [m]) and its grasp point under ``/world``."""

    def __init__(self, scene: viser.SceneApi, *, radius: float):
        self.scene = scene
        self.target = scene.add_icosphere(
            "/world/target", radius=radius, color=TARGET_COLOUR, opacity=0.8
        )
        self.grasp = scene.add_icosphere("/world/grasp_point", radius=0.02, color=GRASP_COLOUR)
        self._obstacles: list[viser.SceneNodeHandle] = []

    def show_target(self, position: np.ndarray, grasp: np.ndarray) -> None:
        """Put the object at ``position`` (3,) and the grasp marker at ``grasp`` (3,) [m]."""
        self.target.position = np.asarray(position, dtype=float)
        self.grasp.position = np.asarray(grasp, dtype=float)

    def show_obstacles(self, obstacles: Sequence[Obstacle]) -> None:
        """Draw ``obstacles`` in place of the previous ones."""
        for node in self._obstacles:
            node.remove()
        self._obstacles = [self._obstacle(i, o) for i, o in enumerate(obstacles)]

    def _obstacle(self, i: int, o: Obstacle) -> viser.SceneNodeHandle:
        name = f"/world/obstacles/{i}"
        height = TALL if o.tall else FLAT
        if isinstance(o, DiscObstacle):
            return self.scene.add_cylinder(
                name,
                radius=o.radius,
                height=height,
                color=OBSTACLE_COLOUR,
                opacity=0.6,
                position=(o.x, o.y, height / 2),
            )
        assert isinstance(o, PolygonObstacle)  # the two kinds of `Obstacle`
        vertices, faces = _prism(np.asarray(o.vertices, dtype=float), height)
        return self.scene.add_mesh_simple(
            name, vertices, faces, color=OBSTACLE_COLOUR, opacity=0.6, side="double"
        )


def _prism(polygon: np.ndarray, height: float) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (2m, 3) and triangles of the convex ``polygon`` (m, 2) [m] raised to
    ``height`` [m] (bottom ring first, then the top ring)."""
    m = len(polygon)
    vertices = np.vstack(
        [np.column_stack([polygon, np.zeros(m)]), np.column_stack([polygon, np.full(m, height)])]
    )
    faces = []
    for i in range(m):
        j = (i + 1) % m
        faces += [[i, j, m + j], [i, m + j, m + i]]  # the sides
    for i in range(1, m - 1):
        faces += [[m, m + i, m + i + 1], [0, i + 1, i]]  # top and bottom fans
    return vertices, np.array(faces, dtype=np.int32)
