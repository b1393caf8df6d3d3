"""Ground obstacles (discs, convex polygons) and their clearance from a footprint rectangle.

Coordinates are in the world, on the ground [m]. The clearance of a footprint is a signed
distance between the sole rectangle and the obstacle: exact for a disc, the separating-axis
gap for a polygon (a lower bound of the distance, positive exactly when they are disjoint).
An obstacle marked ``tall`` (a wall, not a kerb) also keeps the walking body off it: the planner
holds the midpoint of consecutive footprints away from it (`ObstacleClearanceTask`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from locoman.errors import InvalidInput
from locoman.geometry import S2
from locoman.robots import SoleGeometry
from locoman.tasks.footprint import sole_corners


def rectangle_sdf(p_local: np.ndarray, half: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Signed distance of points (n, 2) to a centred rectangle of half sizes ``half`` (positive
    outside) [m], (n,), and its gradients (n, 2) w.r.t. the points."""
    rows = np.arange(len(p_local))
    sign = np.where(p_local >= 0, 1.0, -1.0)
    q = np.abs(p_local) - half
    outside = np.maximum(q, 0.0)
    d_out = np.linalg.norm(outside, axis=1)
    nearest = np.argmax(q, axis=1)  # inside: the nearest edge
    grad = np.zeros_like(q)
    grad[rows, nearest] = sign[rows, nearest]
    out = d_out > 0
    grad[out] = sign[out] * outside[out] / d_out[out, None]
    return np.where(out, d_out, q[rows, nearest]), grad


def _poses(poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Footprint poses (n, 3) (x, y, yaw) [m, rad] checked finite, and their rotations (n, 2, 2)."""
    poses = np.asarray(poses, dtype=float)
    if poses.ndim != 2 or poses.shape[1] != 3 or not np.all(np.isfinite(poses)):
        raise InvalidInput(f"footprint poses must be finite (n, 3) (x, y, yaw), got {poses.shape}")
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    return poses, np.stack([np.stack([c, -s], axis=1), np.stack([s, c], axis=1)], axis=1)


def _local_points(poses: np.ndarray, R: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(n, m, 2) world ``points`` (m, 2) in the frame of each footprint: R^T (point - t)."""
    return np.einsum("nji,nmj->nmi", R, points[None] - poses[:, None, :2])


def _local_point_gradients(p_local: np.ndarray, grad: np.ndarray, R: np.ndarray) -> np.ndarray:
    """(n, 3) derivative w.r.t. the footprint pose of ``grad . p_local`` for one fixed world point
    per footprint, given its local coordinates (n, 2) and the gradient (n, 2) in them:
    d p_local / d t = -R^T and d p_local / d yaw = -S2 p_local."""
    out = np.empty((len(grad), 3))
    out[:, :2] = -np.einsum("nji,ni->nj", R, grad)
    out[:, 2] = -np.einsum("ni,ij,nj->n", grad, S2, p_local)
    return out


@dataclass(frozen=True)
class DiscObstacle:
    """A disc on the ground: centre ``(x, y)`` [m] and ``radius`` [m]; ``tall``: the body must
    keep off it too; ``label``: how messages name it (default "obstacle N", N its index)."""

    x: float
    y: float
    radius: float
    tall: bool = False
    label: str = field(default="", compare=False)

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
        return self.point_clearances(points)[0]

    def point_clearances(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Signed distance of points (m, 2) to the disc [m], (m,), and its gradients (m, 2)
        w.r.t. the points (any unit vector at the centre)."""
        w = np.asarray(points, dtype=float) - self.center
        r = np.linalg.norm(w, axis=1)
        grad = np.zeros_like(w)
        grad[:, 0] = 1.0
        away = r > 0
        grad[away] = w[away] / r[away, None]
        return r - self.radius, grad

    def clearance(self, pose: np.ndarray, sole: SoleGeometry) -> tuple[float, np.ndarray]:
        """Distance between the footprint at ``pose`` and the disc [m] and its (3,) gradient."""
        d, grad = self.clearances(np.asarray(pose, dtype=float)[None], sole)
        return float(d[0]), grad[0]

    def clearances(self, poses: np.ndarray, sole: SoleGeometry) -> tuple[np.ndarray, np.ndarray]:
        """`clearance` of the footprints at ``poses`` (n, 3): (n,) [m] and (n, 3) gradients."""
        poses, R = _poses(poses)
        p_local = _local_points(poses, R, self.center[None])[:, 0]
        d, grad = rectangle_sdf(p_local, np.array([sole.length, sole.width]) / 2)
        return d - self.radius, _local_point_gradients(p_local, grad, R)

    def to_dict(self) -> dict[str, Any]:
        """JSON form (``"tall": true`` only for a tall disc)."""
        out = {"type": "disc", "x": self.x, "y": self.y, "radius": self.radius}
        return {**out, "tall": True} if self.tall else out


@dataclass(frozen=True)
class PolygonObstacle:
    """A convex polygon on the ground, vertices (m, 2) [m] in either order (stored CCW);
    ``tall``: the body must keep off it too; ``label``: how messages name it (default
    "obstacle N", N its index)."""

    vertices: np.ndarray
    tall: bool = False
    label: str = field(default="", compare=False)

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
        return self.point_clearances(points)[0]

    def point_clearances(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Signed distance of points (m, 2) to the polygon, negative inside [m], (m,), and its
        gradients (m, 2) w.r.t. the points: outside, the unit vector from the nearest boundary
        point; inside, the outward normal of the nearest edge."""
        points = np.asarray(points, dtype=float)
        rows = np.arange(len(points))
        a, n = self._edges()
        e = np.roll(a, -1, axis=0) - a
        w = points[:, None, :] - a[None]  # (m, E, 2)
        t = np.clip(np.einsum("mei,ei->me", w, e) / np.einsum("ei,ei->e", e, e), 0.0, 1.0)
        offset = w - t[..., None] * e[None]  # from the nearest point of each edge
        seg = np.linalg.norm(offset, axis=2)
        nearest = np.argmin(seg, axis=1)
        depth = np.einsum("mei,ei->me", w, n)
        deepest = np.argmax(depth, axis=1)
        outside = depth[rows, deepest] > 0
        d = np.where(outside, seg[rows, nearest], depth[rows, deepest])
        grad = n[deepest].copy()
        out = outside & (seg[rows, nearest] > 0)
        grad[out] = offset[rows[out], nearest[out]] / seg[rows[out], nearest[out], None]
        return d, grad

    def clearance(self, pose: np.ndarray, sole: SoleGeometry) -> tuple[float, np.ndarray]:
        """Separating-axis gap between the footprint at ``pose`` and the polygon [m] (the
        largest over the edge normals of both) and its (3,) gradient w.r.t. the pose."""
        d, grad = self.clearances(np.asarray(pose, dtype=float)[None], sole)
        return float(d[0]), grad[0]

    def clearances(self, poses: np.ndarray, sole: SoleGeometry) -> tuple[np.ndarray, np.ndarray]:
        """`clearance` of the footprints at ``poses`` (n, 3): (n,) [m] and (n, 3) gradients."""
        poses, R = _poses(poses)
        n_rows = np.arange(len(poses))
        local = sole_corners(sole)  # (4, 2)
        corners = poses[:, None, :2] + np.einsum("nij,kj->nki", R, local)  # (n, 4, 2)
        a, normal = self._edges()
        # axes of the polygon: gap = min over the sole's corners of n.(c - a)
        proj = np.einsum("nkei,ei->nek", corners[:, :, None, :] - a[None, None], normal)
        k_min = np.argmin(proj, axis=2)  # (n, E)
        gaps = np.take_along_axis(proj, k_min[..., None], axis=2)[..., 0]
        # axes of the sole: gap = min over the polygon's vertices of +-(local coordinate) - half
        half = np.array([sole.length, sole.width]) / 2
        p_local = _local_points(poses, R, self.vertices)  # (n, V, 2)
        signed = np.stack(  # (n, V, 4): axes +x, -x, +y, -y
            [p_local[..., 0], -p_local[..., 0], p_local[..., 1], -p_local[..., 1]], axis=2
        ) - np.repeat(half, 2)
        j_min = np.argmin(signed, axis=1)  # (n, 4)
        sole_gaps = np.take_along_axis(signed, j_min[:, None, :], axis=1)[:, 0]
        # the largest gap; ties go to the polygon's axes, then to the sole's in that order
        e = np.argmax(gaps, axis=1)
        candidates = np.column_stack([gaps[n_rows, e], sole_gaps])
        best = np.argmax(candidates, axis=1)
        # polygon axis: d/d pose of n.(corner) with d corner / d yaw = S2 R local
        k = k_min[n_rows, e]
        grad = np.empty((len(poses), 3))
        grad[:, :2] = normal[e]
        grad[:, 2] = np.einsum("ni,ij,njl,nl->n", normal[e], S2, R, local[k])
        on_sole = best > 0
        if np.any(on_sole):
            axis = best[on_sole] - 1
            rows = n_rows[on_sole]
            vertex = p_local[rows, j_min[rows, axis]]
            direction = np.zeros((len(rows), 2))
            direction[np.arange(len(rows)), axis // 2] = np.where(axis % 2 == 0, 1.0, -1.0)
            grad[on_sole] = _local_point_gradients(vertex, direction, R[on_sole])
        return candidates[n_rows, best], grad

    def to_dict(self) -> dict[str, Any]:
        """JSON form (``"tall": true`` only for a tall polygon)."""
        out = {"type": "polygon", "vertices": self.vertices.tolist()}
        return {**out, "tall": True} if self.tall else out


Obstacle = DiscObstacle | PolygonObstacle
