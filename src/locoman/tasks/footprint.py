"""Footprint rectangles on the ground: corners of a sole placed at a pose, and their derivatives.

A footprint pose is ``(x, y, yaw)``: the sole centre on the ground [m] and its heading [rad].
The sole rectangle is centred on it, ``length`` along its x axis and ``width`` along y.
"""

from __future__ import annotations

import numpy as np

from locoman.geometry import S2, rot2
from locoman.robots import SoleGeometry


def sole_corners(sole: SoleGeometry) -> np.ndarray:
    """(4, 2) corners of the sole rectangle in its frame, counter-clockwise from front-left."""
    return sole.corners()


def world_corners(pose: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """(m, 2) world positions of ``corners`` (m, 2) of a footprint at ``pose`` (x, y, yaw)."""
    return pose[:2] + corners @ rot2(float(pose[2])).T


def local_point_jacobian(pose: np.ndarray, point: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A fixed world ``point`` (2,) in the frame of the footprint at ``pose``, and its (2, 3)
    derivative w.r.t. the pose: ``p_local = R(yaw)^T (point - t)``."""
    R = rot2(float(pose[2]))
    p_local = R.T @ (point - pose[:2])
    J = np.empty((2, 3))
    J[:, :2] = -R.T
    J[:, 2] = -S2 @ p_local
    return p_local, J
