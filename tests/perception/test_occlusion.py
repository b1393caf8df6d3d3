"""The robot's own body as a known occluder: the tracker never takes its pixels for the target
and does not trust a target that borders them (`TrackStatus.OCCLUDED`) unless the limb they leave
free gives the whole ball (`locoman.perception.limb`), on synthetic images and on MuJoCo renders
with the robot's segmentation (`StereoCameras.self_masks`)."""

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


def test_a_ball_cut_by_the_robot_is_measured_by_its_free_limb(camera, orange, head_poses):
    """A grey arm over the ball's right edge: the cut blob is still round enough to be tracked,
    its centre more than a pixel off (the tracker's tolerance on whole balls: 0.6 px); with the
    arm's mask its centre is the disc fitted to the limb the arm leaves free, within a pixel,
    its radius the whole ball's; an arm over more than half the ball leaves it occluded."""
    ball = np.array([2.0, 0.1, RADIUS])
    T = head_poses[0]
    truth = camera.project(ball, T)
    image = ball_on_ground(ball, seed=3).render(camera, T, rng=np.random.default_rng(1))
    whole = CamShiftTracker(orange).update(image)
    u = round(float(truth[0]))
    arm = np.zeros(image.shape[:2], dtype=bool)
    arm[:, u + 9 : u + 21] = True
    cut = image.copy()
    cut[arm] = GREY
    blind = CamShiftTracker(orange).update(cut)
    assert blind.found
    assert np.linalg.norm(camera.sphere_centre(blind.uv, blind.radius) - truth) > 1
    result = CamShiftTracker(orange).update(cut, arm)
    assert result.found
    assert np.linalg.norm(camera.sphere_centre(result.uv, result.radius) - truth) < 1
    assert abs(result.radius - whole.radius) < 0.05 * whole.radius
    over = np.zeros(image.shape[:2], dtype=bool)
    over[:, u - 3 :] = True  # past the centre: less than half the limb left
    cut = image.copy()
    cut[over] = GREY
    assert not CamShiftTracker(orange).update(cut, over).found
    clear = arm.copy()
    clear[:, : u + 30] = False  # the same arm, far from the ball
    image = ball_on_ground(ball, seed=3).render(camera, T, rng=np.random.default_rng(1))
    image[clear] = GREY
    assert CamShiftTracker(orange).update(image, clear).found


def test_balls_cut_by_a_foot_or_an_arm_at_random_are_measured(camera, orange, head_poses):
    """Balls on the floor 0.6 to 3 m ahead, each cut by a grey band (a toe, a forearm) from a
    random side, up to 0.25 of its radius deep (class 81: a ball against the toe, 0.1 to 0.2 of
    it cut; deeper, the cut blob no longer fills its enclosing circle as a ball does and is no
    blob at all, `RoundShape.min_fill`): every one whole in the image is tracked, its centre
    within the whole ball's tolerance (0.6 px) of the whole ball's and its radius within 5 % of
    it; a band past the centre leaves it unmeasured."""
    rng = np.random.default_rng(81)
    T = head_poses[0]
    v, u = np.mgrid[:240, :320]
    measured = 0
    while measured < 12:
        ball = np.array([rng.uniform(0.6, 3.0), rng.uniform(-0.5, 0.5), RADIUS])
        truth = camera.project(ball, T)
        image = ball_on_ground(ball, seed=3).render(camera, T, rng=rng)
        whole = CamShiftTracker(orange).update(image)
        if not whole.found:  # out of the image, or cut by its edge
            continue
        measured += 1
        angle = rng.uniform(-np.pi, np.pi)
        normal = np.array([np.cos(angle), np.sin(angle)])
        depth = rng.uniform(0.05, 0.25) * whole.radius
        along = (u - truth[0]) * normal[0] + (v - truth[1]) * normal[1]
        band = (along >= whole.radius - depth) & (along <= whole.radius + 6)
        cut = image.copy()
        cut[band] = GREY
        result = CamShiftTracker(orange).update(cut, band)
        assert result.found, (ball, angle, depth)
        centre = camera.sphere_centre(result.uv, result.radius)
        seen = camera.sphere_centre(whole.uv, whole.radius)
        assert np.linalg.norm(centre - seen) < 0.6, (ball, angle, depth)
        assert abs(result.radius - whole.radius) < 0.05 * whole.radius
        past = along >= -0.2 * whole.radius
        cut = image.copy()
        cut[past] = GREY
        assert not CamShiftTracker(orange).update(cut, past).found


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


def test_a_ball_behind_the_robots_hand_is_measured_by_its_free_limb(stage):
    """The right hand hides part of the ball from the right camera; unmasked, the cut blob
    passes the roundness and stereo size checks and the position is off by centimetres (the
    noise model's standard deviation there: 4 mm); masked, the disc fitted to the limb the
    hand leaves free puts it within a centimetre (before class 81: no position at all)."""
    ball = np.array([0.22, -0.4, RADIUS])
    images, masks, poses = _look_at(stage, ball)
    blind = make_estimator("camera", camera=stage.camera).update(0.0, ball, images, poses)
    assert blind.found and blind.error > 0.02
    estimator = make_estimator("camera", camera=stage.camera)
    estimate = estimator.update(0.0, ball, images, poses, masks)
    assert estimate.found and estimate.error < 0.01
    assert masks[1][estimator.last_tracks[1].window[1] :].any()  # the hand by the right blob
