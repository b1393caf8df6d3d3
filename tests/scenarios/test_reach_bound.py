"""The reach aims at a moving goal only within ``reach_bound`` of the plan's palm target."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.scenarios.phases.reach import within


def test_a_goal_beyond_the_radius_is_cut_to_it_along_its_direction():
    centre = np.array([1.0, 0.2, 1.0])
    far = np.array([1.0 + 0.3, 0.2 + 0.4, 1.05])  # 0.5 m away horizontally
    cut = within(far, centre, 0.1)
    assert np.hypot(*(cut[:2] - centre[:2])) == pytest.approx(0.1)
    assert np.allclose((cut[:2] - centre[:2]) / 0.1, [0.6, 0.8])  # same heading
    assert cut[2] == far[2]  # the height is the goal's


def test_a_goal_within_the_radius_is_kept():
    centre = np.array([1.0, 0.2, 1.0])
    near = np.array([1.05, 0.25, 0.9])
    assert np.array_equal(within(near, centre, 0.1), near)
