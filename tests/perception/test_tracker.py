"""CAMShift tracker: follows the ball through head motion and rolling, reports lost when the ball
leaves the view and re-acquires it when it comes back."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from locoman.errors import InvalidInput
from locoman.perception import CamShiftTracker, ColorModel, TrackerParams, TrackStatus
from locoman.perception.synthetic import ball_on_ground

RADIUS = 0.10


def _walking_head(T0: pin.SE3, t: float) -> pin.SE3:
    """Camera pose while walking: sway (1.6 s period), bob and pitch (0.8 s), yaw oscillation."""
    sway, bob = math.sin(2 * math.pi * t / 1.6), math.sin(2 * math.pi * t / 0.8)
    rotation = pin.rpy.rpyToMatrix(0.0, 0.04 * bob, 0.08 * sway) @ T0.rotation
    return pin.SE3(rotation, T0.translation + np.array([0.25 * t, 0.04 * sway, 0.012 * bob]))


def _visibility(camera, p_world, T) -> str:
    """'full' if the whole ball is in the image, 'out' if none of it is, else 'partial'."""
    p = T.actInv(p_world)
    uv = camera.project_camera(p)
    r = camera.fx * RADIUS / math.sqrt(p @ p - RADIUS**2) * 1.3 + 1  # generous silhouette bound
    inside = [uv[0] - r, camera.width - 1 - uv[0] - r, uv[1] - r, camera.height - 1 - uv[1] - r]
    if min(inside) > 0:
        return "full"
    outside = [-(uv[0] + r), uv[0] - r - camera.width, -(uv[1] + r), uv[1] - r - camera.height]
    return "out" if max(outside) > 0 else "partial"


def _run(camera, color, frames):
    """Track a sequence of (p_world_ball, T_world_camera); per frame: result, truth, visibility."""
    tracker = CamShiftTracker(color)
    rng = np.random.default_rng(7)
    out = []
    for p, T in frames:
        image = ball_on_ground(p, seed=3).render(camera, T, rng=rng)
        result = tracker.update(image)
        out.append((result, camera.project(p, T), _visibility(camera, p, T)))
    return out


def _centre_error(camera, result, truth) -> float:
    return float(np.linalg.norm(camera.sphere_centre(result.uv, result.radius) - truth))


def test_tracker_keeps_the_ball_while_the_head_moves(camera, orange, head_poses):
    ball = np.array([2.0, 0.15, RADIUS])
    frames = [(ball, _walking_head(head_poses[0], 0.1 * k)) for k in range(30)]
    track = _run(camera, orange, frames)
    image_motion = np.ptp([truth for _, truth, _ in track], axis=0)
    assert image_motion.max() > 40  # the ball really moves in the image [px]
    for result, truth, seen in track:
        assert seen == "full"
        assert result.found and result.confidence > 0.5
        assert _centre_error(camera, result, truth) < 0.6


def test_tracker_follows_a_rolling_ball(camera, orange, head_poses):
    frames = [
        (np.array([1.8 + 0.02 * k, 0.75 - 0.05 * k, RADIUS]), head_poses[0]) for k in range(30)
    ]
    track = _run(camera, orange, frames)
    for result, truth, _ in track:
        assert result.found
        assert _centre_error(camera, result, truth) < 0.6
        expected_radius = (
            camera.fx * RADIUS / np.linalg.norm(frames[0][0] - head_poses[0].translation)
        )
        assert result.radius == pytest.approx(expected_radius, rel=0.25)


def test_tracker_reports_lost_out_of_view_and_reacquires(camera, orange, head_poses):
    """The ball rolls out of the view to the left, stays out, and rolls back."""
    ys = np.concatenate([np.linspace(0.0, 2.4, 14), np.full(4, 2.4), np.linspace(2.4, -0.2, 14)])
    frames = [(np.array([2.0, y, RADIUS]), head_poses[0]) for y in ys]
    track = _run(camera, orange, frames)
    seen = [s for _, _, s in track]
    assert seen.count("out") >= 6 and seen[0] == seen[-1] == "full"
    for result, truth, visibility in track:
        if visibility == "out":
            assert result.status is TrackStatus.LOST
            assert result.uv is None and result.window is None and not result.found
        elif visibility == "full":
            assert result.found, "fully visible ball must be (re-)acquired"
            assert _centre_error(camera, result, truth) < 0.6
        elif result.found:  # partly visible: either not found or right
            assert _centre_error(camera, result, truth) < 0.6
    back = seen.index("full", seen.index("out"))
    assert track[back][0].found


def test_no_target_no_detection(camera, orange, head_poses):
    """Green, blue and grey balls and a cluttered floor, but no orange ball: lost, every frame."""
    tracker = CamShiftTracker(orange)
    scene = ball_on_ground([2.0, 5.0, RADIUS], seed=3)  # the orange ball is far out of view
    for k in range(3):
        image = scene.render(camera, head_poses[0], rng=np.random.default_rng(k))
        assert tracker.update(image).status is TrackStatus.LOST


def test_colour_model_from_a_sample_patch(camera, head_poses):
    ball = np.array([2.0, 0.0, RADIUS])
    T = head_poses[0]
    image = ball_on_ground(ball, seed=3).render(camera, T, rng=np.random.default_rng(0))
    u, v = np.rint(camera.project(ball, T)).astype(int)
    patch_model = ColorModel.from_patch(image[v - 4 : v + 5, u - 4 : u + 5])
    assert patch_model.histogram.max() == 255
    result = CamShiftTracker(patch_model).update(image)
    assert result.found
    assert _centre_error(camera, result, camera.project(ball, T)) < 0.6


def test_bad_tracker_input():
    with pytest.raises(InvalidInput, match=r"^tracker min_fill must be in \(0, 1\], got 2$"):
        TrackerParams(min_fill=2)
    with pytest.raises(InvalidInput, match=r"^tracker image must be RGB \(H, W, 3\), got shape"):
        CamShiftTracker(ColorModel.from_hsv_range((0, 20))).update(np.zeros((10, 10)))
    with pytest.raises(InvalidInput, match="no pixel of the target passed the masks"):
        ColorModel.from_patch(np.zeros((5, 5, 3), np.uint8))
