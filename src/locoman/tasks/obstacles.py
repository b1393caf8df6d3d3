"""Ground obstacles (discs, convex polygons) and their clearance from a footprint rectangle.

Coordinates are in the world, on the ground [m]. The clearance of a footprint is a signed
distance between the sole rectangle and the obstacle: exact for a disc, the separating-axis
gap for a polygon (a lower bound of the distance, positive exactly when they are disjoint).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from locoman.errors import InvalidInput
from locoman.robots import SoleGeometry
from locoman.tasks.footprint import (
    corner_pose_jacobians,
    local_point_jacobian,
    rot2,
    sole_corners,
    world_corners,
)


def rectangle_sdf(p_local: np.ndarray, half: np.ndarray) -> tuple[float, np.ndarray]:
    """Signed distance of a point (2,) to a centred rectangle of half sizes ``half`` (positive
    outside) [m], and its gradient w.r.t. the point."""
    sign = np.where(p_local >= 0, 1.0, -1.0)
    q = np.abs(p_local) - half
    outside = np.maximum(q, 0.0)
    d_out = float(np.linalg.norm(outside))
    if d_out > 0:
        return d_out, sign * outside / d_out
    i = int(np.argmax(q))
    grad = np.zeros(2)
    grad[i] = sign[i]
    return float(q[i]), grad


@dataclass(frozen=True)
class DiscObstacle:
    """A disc on the ground: centre ``(x, y)`` [m] and ``radius`` [m]."""

    x: float
    y: float
    radius: float

    def __post_init__(self) -> None:
        values = (self.x, self.y, self.radius)
        if not all(np.isfinite(v) for v in values):
            raise InvalidInput(f"disc obstacle needs finite x, y, radius [m], got {values}")
        if self.radius < 0:
            raise InvalidInput(f"disc obstacle radius must be >= 0 m, got {self.radius}")

    @property
    def center(self) -> np.ndarray:
        """(2,) centre [m]."""
        return np.array([self.x, self.y], dtype=float)

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        """(m,) signed distance of points (m, 2) to the disc, negative inside [m]."""
        return np.linalg.norm(points - self.center, axis=1) - self.radius

    def clearance(self, pose: np.ndarray, sole: SoleGeometry) -> tuple[float, np.ndarray]:
        """Distance between the footprint at ``pose`` and the disc [m] and its (3,) gradient."""
        p_local, J_local = local_point_jacobian(pose, self.center)
        d, grad = rectangle_sdf(p_local, np.array([sole.length, sole.width]) / 2)
        return d - self.radius, grad @ J_local

    def to_dict(self) -> dict[str, Any]:
        """JSON form."""
        return {"type": "disc", "x": self.x, "y": self.y, "radius": self.radius}


@dataclass(frozen=True)
class PolygonObstacle:
    """A convex polygon on the ground, vertices (m, 2) [m] in either order (stored CCW)."""

    vertices: np.ndarray

    def __post_init__(self) -> None:
        try:
            v = np.asarray(self.vertices, dtype=float)
        except (TypeError, ValueError) as e:
            raise InvalidInput(
                f"polygon obstacle vertices must be (x, y) pairs, got {self.vertices!r}"
            ) from e
        if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3 or not np.all(np.isfinite(v)):
            raise InvalidInput(
                f"polygon obstacle needs at least 3 finite (x, y) vertices, got shape {v.shape}"
            )
        edge = np.roll(v, -1, axis=0) - v
        after = np.roll(edge, -1, axis=0)
        cross = edge[:, 0] * after[:, 1] - edge[:, 1] * after[:, 0]
        if not (np.all(cross > 0) or np.all(cross < 0)):
            raise InvalidInput(
                "polygon obstacle must be strictly convex (no repeated or collinear vertices)"
            )
        if cross[0] < 0:
            v = v[::-1].copy()
        v.setflags(write=False)
        object.__setattr__(self, "vertices", v)

    def _edges(self) -> tuple[np.ndarray, np.ndarray]:
        """Edge start points (E, 2) and outward unit normals (E, 2)."""
        v = self.vertices
        e = np.roll(v, -1, axis=0) - v
        n = np.column_stack([e[:, 1], -e[:, 0]])
        return v, n / np.linalg.norm(n, axis=1, keepdims=True)

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        """(m,) signed distance of points (m, 2) to the polygon, negative inside [m]."""
        a, n = self._edges()
        b = np.roll(a, -1, axis=0)
        w = points[:, None, :] - a[None]  # (m, E, 2)
        e = b - a
        t = np.clip(np.einsum("mei,ei->me", w, e) / np.einsum("ei,ei->e", e, e), 0.0, 1.0)
        seg = np.linalg.norm(w - t[..., None] * e[None], axis=2).min(axis=1)
        depth = np.einsum("mei,ei->me", w, n).max(axis=1)
        return np.where(depth > 0, seg, depth)

    def clearance(self, pose: np.ndarray, sole: SoleGeometry) -> tuple[float, np.ndarray]:
        """Separating-axis gap between the footprint at ``pose`` and the polygon [m] (the
        largest over the edge normals of both) and its (3,) gradient w.r.t. the pose."""
        local = sole_corners(sole)
        corners = world_corners(pose, local)
        a, n = self._edges()
        # axes of the polygon: gap = min over the sole's corners of n.(c - a)
        proj = np.einsum("eki,ei->ek", corners[None, :, :] - a[:, None, :], n)
        k_min = np.argmin(proj, axis=1)
        gaps = proj[np.arange(len(a)), k_min]
        i = int(np.argmax(gaps))
        best, grad = float(gaps[i]), n[i] @ corner_pose_jacobians(pose, local)[k_min[i]]
        # axes of the sole: gap = min over the polygon's vertices of the local coordinate - half
        half = np.array([sole.length, sole.width]) / 2
        p_local = (self.vertices - pose[:2]) @ rot2(float(pose[2]))
        for axis in range(2):
            for sign in (1.0, -1.0):
                values = sign * p_local[:, axis] - half[axis]
                j = int(np.argmin(values))
                if values[j] > best:
                    _, J_local = local_point_jacobian(pose, self.vertices[j])
                    best, grad = float(values[j]), sign * J_local[axis]
        return best, grad

    def to_dict(self) -> dict[str, Any]:
        """JSON form."""
        return {"type": "polygon", "vertices": self.vertices.tolist()}


Obstacle = DiscObstacle | PolygonObstacle
