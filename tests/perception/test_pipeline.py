"""Estimators by name: ideal, noisy, camera; rate, input errors. The camera estimator on images
is tested on MuJoCo renders (test_rendered.py)."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.errors import ImageShapeError, InvalidInput, UnknownChoice
from locoman.perception import ESTIMATORS, make_estimator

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
