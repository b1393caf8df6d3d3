"""Triangulation: exact on exact pixels, rejects impossible pairs, 3D error against distance."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.perception import StereoStatus, rig_pose, triangulate
from locoman.perception.benchmark import perception_benchmark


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


def test_stereo_error_on_synthetic_images_grows_with_distance():
    """Ball of radius 0.10 m before a cluttered wall, JVRC-1's head at half-sitting, 320x240."""
    distances = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0)
    report = perception_benchmark(distances=distances, trials=5, seed=0, tracker_frames=3)
    print("\n" + report.table)
    rows = {r["distance"]: r for r in report.data["rows"]}
    assert all(r["found"] == r["trials"] for r in rows.values())
    assert rows[1.0]["max_error"] <= 0.03
    assert rows[3.0]["max_error"] <= 0.15
    # grows with distance: log-log slope of the RMS error near the stereo law's 2
    slope = np.polyfit(np.log(distances), np.log([rows[d]["rms_error"] for d in distances]), 1)[0]
    assert 1.4 < slope < 2.6
    assert rows[4.0]["rms_error"] > 4 * rows[1.0]["rms_error"]
    assert report.data["tracked_fraction"] == 1.0
    fitted = report.data["fitted_noise"]
    assert 0.02 < fitted["sigma_disparity"] < 0.2
