"""Estimators by name: ideal, noisy, camera; rate, input errors; the camera estimator's
measurement covariance under a stereo size mismatch (synthetic images). The camera estimator on
images is tested on MuJoCo renders (test_rendered.py)."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.errors import ImageShapeError, InvalidInput, UnknownChoice
from locoman.perception import ESTIMATORS, NoiseParams, StereoNoiseModel, make_estimator, rig_pose
from locoman.perception.synthetic import ball_on_ground

BALL = np.array([2.0, -0.1, 0.10])


def test_estimators_by_name():
    assert ESTIMATORS == ("ideal", "noisy", "camera")
    for name in ESTIMATORS:
        estimator = make_estimator(name)
        assert estimator.name == name and estimator.rate == 10.0
    assert make_estimator("camera").needs_images and not make_estimator("noisy").needs_images
    with pytest.raises(UnknownChoice) as info:
        make_estimator("magic")
    assert str(info.value) == "unknown perception 'magic'; valid: ideal, noisy, camera"


def test_ideal_is_the_ground_truth():
    estimate = make_estimator("ideal").update(0.3, BALL)
    assert estimate.found and estimate.error == 0.0
    np.testing.assert_array_equal(estimate.position, BALL)


def test_perception_runs_at_its_rate_of_simulated_time():
    estimator = make_estimator("ideal", rate=10.0)
    ticks = [k * 0.005 for k in range(400)]  # 2 s of 200 Hz control
    updates = [t for t in ticks if estimator.due(t) and estimator.update(t, BALL)]
    assert len(updates) == 20
    np.testing.assert_allclose(np.diff(updates), 0.1, atol=1e-9)


def test_noisy_is_seeded_filtered_and_blind_outside_the_view(head_poses):
    runs = []
    for seed in (1, 1, 2):
        estimator = make_estimator("noisy", seed=seed)
        runs.append([estimator.update(0.1 * k, BALL, None, head_poses) for k in range(20)])
    same = [e.position for e in runs[0]], [e.position for e in runs[1]]
    np.testing.assert_array_equal(same[0], same[1])
    assert not np.allclose(runs[0][-1].position, runs[2][-1].position)
    last = runs[0][-1]
    assert last.found and last.error < 0.02
    raw = [np.linalg.norm(e.measurement - BALL) for e in runs[0]]
    assert last.error < np.mean(raw)
    behind = make_estimator("noisy").update(0.0, [-2.0, 0.0, 0.1], None, head_poses)
    assert not behind.found and behind.position is None and behind.error is None


def test_bad_estimator_input(head_poses):
    camera_estimator = make_estimator("camera")
    good = np.zeros((240, 320, 3), np.uint8)
    with pytest.raises(ImageShapeError) as info:
        camera_estimator.update(0.0, BALL, [good, np.zeros((240, 321, 3), np.uint8)], head_poses)
    assert str(info.value) == (
        "right image has shape (240, 321, 3); the camera model expects (240, 320, 3)"
    )
    with pytest.raises(InvalidInput) as missing:
        camera_estimator.update(0.0, BALL, None, head_poses)
    assert str(missing.value) == "camera perception needs images"
    with pytest.raises(InvalidInput) as no_truth:
        make_estimator("noisy").update(0.0, None, None, head_poses)
    assert str(no_truth.value) == "noisy perception needs truth_world"
    with pytest.raises(InvalidInput) as bad_truth:
        make_estimator("ideal").update(0.0, [1.0, 2.0])
    assert str(bad_truth.value) == "true target position must be 3 finite numbers [m], got (2,)"
    with pytest.raises(InvalidInput) as bad_rate:
        make_estimator("ideal", rate=0.0)
    assert str(bad_rate.value) == "perception rate must be > 0 Hz, got 0.0"


def test_a_stereo_size_mismatch_grows_the_measurement_covariance(camera, head_poses):
    """The right image sees a slightly larger ball (as an occluder cutting the left one would
    make it): the mismatch m [px] adds to the disparity noise, sigma_disparity^2 + m^2."""
    ball = np.array([1.5, 0.05, 0.1])
    left = ball_on_ground(ball, radius=0.1, seed=3).render(
        camera, head_poses[0], rng=np.random.default_rng(0)
    )
    traces = []
    for grown in (0.0, 0.0003):
        right = ball_on_ground(ball, radius=0.1 + grown, seed=3).render(
            camera, head_poses[1], rng=np.random.default_rng(1)
        )
        estimator = make_estimator("camera", camera=camera)
        estimate = estimator.update(0.0, ball, (left, right), head_poses)
        assert estimate.found and estimator.last_triangulation is not None
        p = estimator.last_triangulation.p_world
        m = estimator.size_mismatch(estimator.last_tracks, p, *head_poses)
        noise = NoiseParams(sigma_disparity=float(np.hypot(NoiseParams().sigma_disparity, m)))
        baseline = float(np.linalg.norm(head_poses[0].translation - head_poses[1].translation))
        model = StereoNoiseModel.for_camera(camera, baseline=baseline, params=noise)
        expected = model.covariance(p, rig_pose(*head_poses))
        np.testing.assert_allclose(estimate.measurement_covariance, expected, rtol=1e-9)
        e = estimate.measurement - ball
        assert e @ np.linalg.solve(estimate.measurement_covariance, e) < 16.27  # within its gate
        traces.append((m, np.trace(estimate.measurement_covariance)))
    (m_whole, whole), (m_grown, grown_trace) = traces
    assert m_grown > 2 * m_whole and grown_trace > 2 * whole
