"""Stereo triangulation of one point from its pixels in two calibrated cameras.

The two rays (camera centre through pixel, in the world) generally miss each other; the estimate
is the midpoint of their shortest connecting segment, which for a rectified pair (JVRC-1's two
parallel cameras) is the least-squares point of the horizontal disparity. Because the camera poses
come from the robot's measured joint state, the point comes out directly in the world frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from locoman.errors import InvalidInput
from locoman.perception.camera import CameraModel, Pose, pose_rt


class StereoStatus(StrEnum):
    """Outcome of a triangulation."""

    OK = "ok"
    PARALLEL = "parallel rays"
    """The rays do not converge (zero disparity): the point is at infinity."""
    NOT_IN_FRONT = "not in front"
    """The rays meet behind (or too close to) a camera: negative disparity, a mismatch."""
    REPROJECTION = "reprojection error"
    """The point reprojects too far from a pixel: the two pixels are not the same point."""


@dataclass(frozen=True, eq=False)
class Triangulation:
    """A triangulated point and the evidence for trusting it.

    Attributes:
        p_world: the point, world frame [m] (midpoint of the rays' common perpendicular).
        status: `StereoStatus.OK` when every check passed.
        depth_left: depth of the point along the left optical axis [m].
        depth_right: depth of the point along the right optical axis [m].
        reprojection_error: largest distance between a pixel and the point's projection [px].
        ray_gap: length of the rays' common perpendicular [m].
    """

    p_world: np.ndarray
    status: StereoStatus
    depth_left: float
    depth_right: float
    reprojection_error: float
    ray_gap: float

    @property
    def valid(self) -> bool:
        """Whether every check passed."""
        return self.status is StereoStatus.OK


def rig_pose(T_world_left: Pose, T_world_right: Pose) -> pin.SE3:
    """Pose of the stereo rig: the left camera's orientation at the midpoint of the centres."""
    R, t_left = pose_rt(T_world_left)
    _, t_right = pose_rt(T_world_right)
    return pin.SE3(R.copy(), 0.5 * (t_left + t_right))


def triangulate(
    camera: CameraModel,
    uv_left: ArrayLike,
    uv_right: ArrayLike,
    T_world_left: Pose,
    T_world_right: Pose,
    *,
    min_depth: float = 0.05,
    max_reprojection: float = 2.0,
) -> Triangulation:
    """Triangulate one point seen at ``uv_left`` and ``uv_right`` [px] by two cameras with the
    same intrinsics ``camera`` at world poses ``T_world_left`` and ``T_world_right``.

    Checks, in order: the rays are not parallel; the point lies at least ``min_depth`` [m] in
    front of both cameras (positive disparity); it reprojects within ``max_reprojection`` [px] of
    both pixels (the vertical disparity of a rectified pair stays small).
    """
    if min_depth < 0 or max_reprojection <= 0:
        raise InvalidInput(
            f"triangulation needs min_depth >= 0 and max_reprojection > 0, got {min_depth}, "
            f"{max_reprojection}"
        )
    R_left, c_left = pose_rt(T_world_left)
    R_right, c_right = pose_rt(T_world_right)
    d_left = camera.backproject(uv_left, T_world_left)
    d_right = camera.backproject(uv_right, T_world_right)
    w = c_left - c_right
    cosine = float(d_left @ d_right)
    denominator = 1.0 - cosine * cosine
    if denominator < 1e-14:
        nan = np.full(3, np.nan)
        return Triangulation(nan, StereoStatus.PARALLEL, np.inf, np.inf, np.inf, np.inf)
    a, b = float(d_left @ w), float(d_right @ w)
    s = (cosine * b - a) / denominator  # distance along the left ray [m]
    t = (b - cosine * a) / denominator  # distance along the right ray [m]
    on_left, on_right = c_left + s * d_left, c_right + t * d_right
    p_world = 0.5 * (on_left + on_right)
    depth_left = float((p_world - c_left) @ R_left[:, 2])
    depth_right = float((p_world - c_right) @ R_right[:, 2])
    reprojection = max(
        float(np.linalg.norm(camera.project(p_world, T_world_left) - np.asarray(uv_left))),
        float(np.linalg.norm(camera.project(p_world, T_world_right) - np.asarray(uv_right))),
    )
    if min(s, t, depth_left, depth_right) < min_depth:
        status = StereoStatus.NOT_IN_FRONT
    elif not reprojection <= max_reprojection:
        status = StereoStatus.REPROJECTION
    else:
        status = StereoStatus.OK
    return Triangulation(
        p_world=p_world,
        status=status,
        depth_left=depth_left,
        depth_right=depth_right,
        reprojection_error=reprojection,
        ray_gap=float(np.linalg.norm(on_left - on_right)),
    )
