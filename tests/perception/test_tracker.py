"""CAMShift tracker on synthetic images: no detection among distractors of other colours on a
cluttered floor, which the MuJoCo scene does not have; input errors. Tracking through head motion
and rolling, loss and re-acquisition are tested on MuJoCo renders (test_rendered.py)."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.errors import InvalidInput
from locoman.perception import (
    CamShiftTracker,
    ColorModel,
    RoundShape,
    TrackerParams,
    TrackStatus,
)
from locoman.perception.synthetic import ball_on_ground

RADIUS = 0.10


def test_no_target_no_detection(camera, orange, head_poses):
    """Green, blue and grey balls and a cluttered floor, but no orange ball: lost, every frame."""
    tracker = CamShiftTracker(orange)
    scene = ball_on_ground([2.0, 5.0, RADIUS], seed=3)  # the orange ball is far out of view
    for k in range(3):
        image = scene.render(camera, head_poses[0], rng=np.random.default_rng(k))
        assert tracker.update(image).status is TrackStatus.LOST


def test_the_ball_is_found_among_distractors(camera, orange, head_poses):
    ball = np.array([2.0, 0.3, RADIUS])
    T = head_poses[0]
    image = ball_on_ground(ball, seed=3).render(camera, T, rng=np.random.default_rng(0))
    result = CamShiftTracker(orange).update(image)
    assert result.found
    centre = camera.sphere_centre(result.uv, result.radius)
    assert np.linalg.norm(centre - camera.project(ball, T)) < 0.6


def test_bad_tracker_input():
    with pytest.raises(InvalidInput, match=r"^tracker min_fill must be in \(0, 1\], got 2$"):
        RoundShape(min_fill=2)
    with pytest.raises(InvalidInput, match=r"^tracker threshold must be in \(0, 255\), got 300$"):
        TrackerParams(threshold=300)
    with pytest.raises(InvalidInput, match=r"^tracker image must be RGB \(H, W, 3\), got shape"):
        CamShiftTracker(ColorModel.from_hsv_range((0, 20))).update(np.zeros((10, 10)))
    with pytest.raises(InvalidInput, match="no pixel of the target passed the masks"):
        ColorModel.from_patch(np.zeros((5, 5, 3), np.uint8))
