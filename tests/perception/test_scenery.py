"""The camera pipeline under the scene's light and beside a distractor of the target's colour
(`locoman.scenarios.scenery`): on synthetic images (the kinematic simulator's) and on MuJoCo
renders, dim and bright, lit from the side or from above, the ball is measured where it is, and a
smaller ball of a hue inside the detector's window is seen (a stereo match) but refused by its
size, also when it is closer and images larger than the target (the tracker's largest blob)."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.bench.stage import BallStage
from locoman.errors import RendererUnavailable
from locoman.perception import BALL
from locoman.perception.pipeline import CameraEstimator
from locoman.perception.synthetic import ball_on_ground
from locoman.perception.target import BALL_SIZE_TOLERANCE, ball
from locoman.scenarios.scenery import DISTRACTOR_SCALE, ELEVATION, INTENSITY, Scenery
from locoman.sim.scenery import DistractorBall, Lighting

RADIUS = 0.10
TARGET = ball(RADIUS)
LIGHTS = [
    (INTENSITY[0], 150.0, 60.0),
    (INTENSITY[0], -30.0, 90.0),
    (1.0, 90.0, ELEVATION[0]),
    (INTENSITY[1], -120.0, ELEVATION[0]),
    (INTENSITY[1], 20.0, 60.0),
]
"""The envelope's corners: dim and bright, the sun low on a side, behind, above."""


def _estimate(images, poses, truth, *, frames=1, target=TARGET):
    """The estimator after ``frames`` updates on the same images (a detection needs one)."""
    estimator = CameraEstimator(target=target)
    found = None
    for k in range(frames):
        estimate = estimator.update(0.1 * k, truth, images[k % len(images)], poses)
        found = estimate if estimate.found else found
    return estimator, found


def _synthetic(scenery, ball_at, poses, *, seed=0, count=4):
    """``count`` stereo pairs of a synthetic scene (different pixel noise each)."""
    scene = scenery.synthetic(ball_on_ground(ball_at, radius=RADIUS, seed=seed), TARGET)
    rng = np.random.default_rng(seed)
    return [[scene.render(TARGET_CAMERA, T, rng=rng) for T in poses] for _ in range(count)]


TARGET_CAMERA = CameraEstimator().camera


@pytest.mark.parametrize("light", LIGHTS)
def test_synthetic_ball_is_measured_under_every_light_of_the_envelope(light, head_poses):
    """Within 5 cm at 2 m (the measurement's own spread there, without light: 2 to 4 cm) in a
    few frames, whatever the light."""
    truth = np.array([2.0, 0.15, RADIUS])
    images = _synthetic(Scenery(light=light), truth, head_poses, seed=2)
    estimator, found = _estimate(images, head_poses, truth, frames=4)
    assert found is not None, f"not found under {light}: {estimator.last_tracks}"
    assert found.error < 0.05


def test_a_light_beyond_the_envelope_saturates_the_ball_out_of_its_hue(head_poses, orange):
    """Twice the light clips the red channel: the lit side's hue leaves `BALL_HUE` and the ball
    falls apart (why `INTENSITY` stops at 1.25)."""
    truth = np.array([2.0, 0.15, RADIUS])
    inside, beyond = (
        _synthetic(Scenery(light=(k, 0.0, 90.0)), truth, head_poses, count=1)[0][0]
        for k in (1.0, 2.0)
    )
    uv = np.rint(TARGET_CAMERA.project(truth, head_poses[0])).astype(int)
    patch = (slice(uv[1] - 3, uv[1] + 4), slice(uv[0] - 3, uv[0] + 4))
    assert orange.back_project(inside)[patch].mean() > 200
    assert orange.back_project(beyond)[patch].mean() < 100


def test_the_distractor_hue_is_inside_the_window_and_its_size_refuses_it(head_poses):
    """A smaller ball of a hue inside `BALL_HUE` beside the target: the tracker sees two blobs,
    a stereo match of each; the target is measured, the distractor refused (its size 40 % off)."""
    truth = np.array([2.2, -0.2, RADIUS])
    scenery = Scenery(light=(1.0, 40.0, 50.0), distractor=(2.0, 0.5))
    images = _synthetic(scenery, truth, head_poses, seed=5)
    distractor = scenery.sphere(TARGET)
    assert distractor is not None
    blobs = BALL.color.back_project(images[0][0])
    assert blobs[tuple(_pixel(distractor.center, head_poses[0])[::-1])] > 0  # colour: a target
    estimator = CameraEstimator(target=TARGET)
    refused = []
    for k, pair in enumerate(images):
        estimate = estimator.update(0.1 * k, truth, pair, head_poses)
        assert not estimate.found or estimate.error < 0.05
        refused += [m.triangulation.p_world for m in estimator.last_rejected]
    assert estimator.filter.position is not None
    assert np.linalg.norm(estimator.filter.position - truth) < 0.05
    assert refused, "the distractor was never matched in stereo: the test does not test"
    assert min(np.linalg.norm(p - np.asarray(distractor.center)) for p in refused) < 0.1


def test_a_closer_distractor_that_images_larger_is_not_taken(head_poses):
    """Regression: the tracker acquires the largest blob; a distractor at 1.9 m images larger
    than the target at 3.5 m, and its stereo match was taken as the ball (2 m off)."""
    truth = np.array([3.2, 0.3, RADIUS])
    scenery = Scenery(distractor=(1.2, -0.3))
    images = _synthetic(scenery, truth, head_poses, seed=1)
    distractor = scenery.sphere(TARGET)
    assert distractor is not None
    d_near = np.linalg.norm(np.asarray(distractor.center) - head_poses[0].translation)
    d_far = np.linalg.norm(truth - head_poses[0].translation)
    assert distractor.radius / d_near > RADIUS / d_far  # it does image larger
    _, found = _estimate(images, head_poses, truth, frames=4)
    assert found is not None and found.error < 0.08


def test_without_a_size_two_balls_of_its_colour_are_ambiguous_not_guessed(head_poses):
    """A target of any size (`BALL`) and a second ball of its colour at start: no estimate to
    tell them apart, so nothing is measured (never the wrong ball silently)."""
    truth = np.array([2.2, -0.2, RADIUS])
    images = _synthetic(Scenery(distractor=(2.0, 0.5)), truth, head_poses, seed=5)
    estimator = CameraEstimator(target=BALL)
    estimate = estimator.update(0.0, truth, images[0], head_poses)
    assert not estimate.found and len(estimator.last_rejected) >= 2


def _pixel(point, T) -> np.ndarray:
    return np.rint(TARGET_CAMERA.project(np.asarray(point), T)).astype(int)


@pytest.fixture(scope="module")
def lit_stages(tmp_path_factory, without_renderer):
    """MuJoCo stages of the ball with a distractor under a dim and a bright light."""
    stages = {}
    cache = tmp_path_factory.mktemp("mujoco_cache")
    distractor = Scenery(distractor=(1.6, -0.45)).sphere(TARGET)
    assert distractor is not None
    ball_geom = DistractorBall(distractor.center, distractor.radius, (*distractor.rgb, 1.0))
    try:
        for light in (LIGHTS[0], LIGHTS[3]):
            stages[light] = BallStage(objects=[Lighting(*light), ball_geom], cache_dir=cache)
    except RendererUnavailable as e:
        without_renderer(e)
    yield stages, distractor
    for stage in stages.values():
        stage.close()


@pytest.mark.parametrize("which", [0, 1], ids=["dim", "bright"])
def test_mujoco_ball_is_measured_and_its_distractor_refused(lit_stages, which):
    """MuJoCo renders at the dim and the bright corner of the envelope: the ball within 3 cm
    at 1.8 m, the distractor (hue inside the window, 0.6 of the ball's radius) refused."""
    stages, distractor = lit_stages
    stage = list(stages.values())[which]
    truth = np.array([1.8, 0.2, RADIUS])
    stage.set_state(None, truth)
    images, poses = stage.capture()
    estimator = CameraEstimator(target=TARGET, camera=stage.camera)
    estimate = estimator.update(0.0, truth, images, poses)
    assert estimate.found and estimate.error < 0.03
    hue = BALL.color.back_project(images[0])[tuple(_pixel(distractor.center, poses[0])[::-1])]
    assert hue > 0  # the distractor images inside the detector's hue window
    assert [m.size < (1 - BALL_SIZE_TOLERANCE) * RADIUS for m in estimator.last_rejected] == [
        True
    ]  # seen, as one stereo match, and refused
    # refused when alone: the target hidden away
    stage.set_state(None, [1.0, 6.0, RADIUS])
    images, poses = stage.capture()
    fresh = CameraEstimator(target=TARGET, camera=stage.camera)
    assert not fresh.update(0.0, None, images, poses).found
    sizes = [m.size / (DISTRACTOR_SCALE * RADIUS) for m in fresh.last_rejected]
    assert len(sizes) == 1 and 0.8 < sizes[0] < 1.1
