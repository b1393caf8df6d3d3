"""Triangulation: exact on exact pixels, rejects impossible pairs (the error against distance on
rendered images is in test_rendered.py)."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.perception import StereoStatus, rig_pose, triangulate


def test_exact_pixels_give_the_exact_point(camera, head_poses):
    left, right = head_poses
    rng = np.random.default_rng(1)
    for _ in range(20):
        p = rig_pose(left, right).act(np.array([*rng.uniform(-0.5, 0.5, 2), rng.uniform(0.3, 6)]))
        result = triangulate(camera, camera.project(p, left), camera.project(p, right), left, right)
        assert result.valid, result.status
        np.testing.assert_allclose(result.p_world, p, atol=1e-9)
        assert result.reprojection_error < 1e-6
        assert result.ray_gap < 1e-9
        assert result.depth_left == pytest.approx(
            float((p - left.translation) @ left.rotation[:, 2])
        )


def test_impossible_pixel_pairs_are_rejected(camera, head_poses):
    left, right = head_poses
    p = rig_pose(left, right).act(np.array([0.1, 0.05, 2.0]))
    uv_left, uv_right = camera.project(p, left), camera.project(p, right)
    # negative disparity: rays converge behind the cameras
    swapped = triangulate(camera, uv_right, uv_left, left, right)
    assert swapped.status is StereoStatus.NOT_IN_FRONT
    # same pixel in both parallel cameras: zero disparity
    assert triangulate(camera, uv_left, uv_left, left, right).status is StereoStatus.PARALLEL
    # a vertical disparity of 5 px: not the same point in both images
    shifted = triangulate(camera, uv_left, uv_right + np.array([0.0, 5.0]), left, right)
    assert shifted.status is StereoStatus.REPROJECTION
    assert shifted.reprojection_error > 2.0
    assert triangulate(camera, uv_left, uv_right + np.array([0.0, 1.0]), left, right).valid


def test_rig_pose_is_the_midpoint_with_the_left_orientation(head_poses):
    left, right = head_poses
    rig = rig_pose(left, right.homogeneous)
    np.testing.assert_allclose(rig.translation, (left.translation + right.translation) / 2)
    np.testing.assert_allclose(rig.rotation, left.rotation)
