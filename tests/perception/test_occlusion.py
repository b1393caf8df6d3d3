"""The robot's own body as a known occluder: the tracker never takes its pixels for the target
and does not trust a target that borders them (`TrackStatus.OCCLUDED`), on synthetic images and
on MuJoCo renders with the robot's segmentation (`StereoCameras.self_masks`)."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.errors import InvalidInput
from locoman.perception import CamShiftTracker, TrackStatus, make_estimator
from locoman.perception.gaze import gaze_posture
from locoman.perception.synthetic import ball_on_ground

RADIUS = 0.10
ORANGE = (230, 80, 20)  # the ball's colour, as on JVRC-1's orange covers
GREY = (90, 90, 95)


def _disc(shape: tuple[int, ...], centre: np.ndarray, radius: float) -> np.ndarray:
    v, u = np.mgrid[: shape[0], : shape[1]]
    return (u - centre[0]) ** 2 + (v - centre[1]) ** 2 <= radius**2


@pytest.fixture(scope="module")
def clear_view(camera, head_poses):
    """An empty floor (the orange ball far out of view), rendered by the left camera."""
    scene = ball_on_ground([2.0, 5.0, RADIUS], seed=3)
    return scene.render(camera, head_poses[0], rng=np.random.default_rng(0))


def test_orange_pixels_of_the_robot_are_never_the_target(camera, orange, clear_view):
    """A round orange patch (a knee cover) is taken for the ball, unless it is masked."""
    image = clear_view.copy()
    patch = _disc(image.shape, np.array([200.0, 150.0]), 14.0)
    image[patch] = ORANGE
    assert CamShiftTracker(orange).update(image).found
    result = CamShiftTracker(orange).update(image, patch)
    assert result.status is TrackStatus.LOST


def test_a_ball_cut_by_the_robot_is_occluded_not_tracked(camera, orange, head_poses):
    """A grey arm over the ball's right edge: the cut blob is still round enough to be tracked,
    its centre more than a pixel off (the tracker's tolerance on whole balls: 0.6 px); with the
    arm's mask it is occluded."""
    ball = np.array([2.0, 0.1, RADIUS])
    T = head_poses[0]
    image = ball_on_ground(ball, seed=3).render(camera, T, rng=np.random.default_rng(1))
    u = round(float(camera.project(ball, T)[0]))
    arm = np.zeros(image.shape[:2], dtype=bool)
    arm[:, u + 9 : u + 21] = True
    image[arm] = GREY
    blind = CamShiftTracker(orange).update(image)
    assert blind.found
    assert (
        np.linalg.norm(camera.sphere_centre(blind.uv, blind.radius) - camera.project(ball, T)) > 1
    )
    result = CamShiftTracker(orange).update(image, arm)
    assert result.status is TrackStatus.OCCLUDED and not result.found
    clear = arm.copy()
    clear[:, : u + 30] = False  # the same arm, far from the ball
    image = ball_on_ground(ball, seed=3).render(camera, T, rng=np.random.default_rng(1))
    image[clear] = GREY
    assert CamShiftTracker(orange).update(image, clear).found


def test_bad_occluder_mask(orange, clear_view):
    with pytest.raises(InvalidInput, match=r"^occluder mask must be \(240, 320\) like its image"):
        CamShiftTracker(orange).update(clear_view, np.zeros((10, 10), dtype=bool))


def _look_at(stage, ball):
    stage.set_state(gaze_posture(stage.robot, ball), ball)
    images, poses = stage.capture()
    return images, stage.cameras.self_masks(), poses


def test_the_robots_own_pixels_are_its_geoms_not_the_ball(stage):
    """Looking down at a ball before its feet: the feet are in the self mask, the ball not."""
    ball = np.array([0.6, -0.2, RADIUS])
    images, masks, poses = _look_at(stage, ball)
    for mask, T in zip(masks, poses, strict=True):
        assert mask.any()
        u, v = np.rint(stage.camera.project(ball, T)).astype(int)
        assert not mask[v - 5 : v + 6, u - 5 : u + 6].any()
    estimate = make_estimator("camera", camera=stage.camera).update(0.0, ball, images, poses, masks)
    assert estimate.found and estimate.error < 0.01


def test_a_ball_behind_the_robots_hand_gives_no_position(stage):
    """The right hand hides part of the ball from the right camera; unmasked, the cut blob
    passes the roundness and stereo size checks and the position is off by centimetres (the
    noise model's standard deviation there: 4 mm)."""
    ball = np.array([0.22, -0.4, RADIUS])
    images, masks, poses = _look_at(stage, ball)
    blind = make_estimator("camera", camera=stage.camera).update(0.0, ball, images, poses)
    assert blind.found and blind.error > 0.02
    estimator = make_estimator("camera", camera=stage.camera)
    estimate = estimator.update(0.0, ball, images, poses, masks)
    assert not estimate.found and estimate.measurement is None
    assert estimator.last_tracks[1].status is TrackStatus.OCCLUDED
