"""Compiled loops of the CoM polygon rows (`ComPolygonTask`): the final stance's corners with
their chain Jacobians, and the edge rows of their hull. Each writes out, per corner or edge, the
numpy computation it replaces (8 corners and about 6 edges: numpy's per-call cost on arrays
this small exceeded the arithmetic).
"""

from __future__ import annotations

import math

import numpy as np

from locoman.compiled import compiled


@compiled
def stance_corners(
    poses: np.ndarray, local: np.ndarray, pose_jacobians: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(4f, 2) world corners of footprints at ``poses`` (f, 3) (x, y, yaw) with the sole's
    ``local`` corners (4, 2) [m], and their (4f, 2, 3k) derivatives w.r.t. the chain, from each
    pose's (f, 3, 3k) ``pose_jacobians`` (compiled)."""
    count, corners = poses.shape[0], local.shape[0]
    cols = pose_jacobians.shape[2]
    points = np.empty((count * corners, 2))
    J = np.empty((count * corners, 2, cols))
    for f in range(count):
        x, y, yaw = poses[f, 0], poses[f, 1], poses[f, 2]
        c, s = math.cos(yaw), math.sin(yaw)
        F = pose_jacobians[f]
        for i in range(corners):
            u, v = local[i, 0], local[i, 1]
            row = f * corners + i
            points[row, 0] = x + (u * c + v * -s)
            points[row, 1] = y + (u * s + v * c)
            turn_x = u * -s + v * -c  # d corner / d yaw: S2 R(yaw) (u, v)
            turn_y = u * c + v * -s
            for k in range(cols):
                J[row, 0, k] = F[0, k] + turn_x * F[2, k]
                J[row, 1, k] = F[1, k] + turn_y * F[2, k]
    return points, J


@compiled
def edge_rows(
    points: np.ndarray,
    J_points: np.ndarray,
    cycle: np.ndarray,
    p: np.ndarray,
    J_p: np.ndarray,
    nv: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Signed distances (m,) of the point ``p`` (2,) to the edges of the counter-clockwise hull
    ``cycle`` (m,) of ``points`` (n, 2) [m], positive inside, and their (m, nv + 3k) Jacobian:
    ``J_p`` (2, nv) moves ``p`` with the robot, ``J_points`` (n, 2, 3k) the corners with the
    chain (compiled)."""
    m, cols = cycle.shape[0], J_points.shape[2]
    f = np.empty(m)
    J = np.zeros((m, nv + cols))
    for r in range(m):
        a, b = cycle[r], cycle[(r + 1) % m]
        ex, ey = points[b, 0] - points[a, 0], points[b, 1] - points[a, 1]
        wx, wy = p[0] - points[a, 0], p[1] - points[a, 1]
        length = math.sqrt(ex * ex + ey * ey)
        f[r] = (ex * wy - ey * wx) / length
        dw_x, dw_y = -ey / length, ex / length  # d f / d w
        de_x = wy / length - f[r] * ex / length**2  # d f / d e
        de_y = -wx / length - f[r] * ey / length**2
        for k in range(nv):
            J[r, k] = dw_x * J_p[0, k] + dw_y * J_p[1, k]
        for k in range(cols):
            J[r, nv + k] = (de_x * J_points[b, 0, k] + de_y * J_points[b, 1, k]) - (
                (de_x + dw_x) * J_points[a, 0, k] + (de_y + dw_y) * J_points[a, 1, k]
            )
    return f, J
