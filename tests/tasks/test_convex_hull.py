"""The support polygon's hull (`convex_hull`) against qhull (scipy): the same corners in the
same counter-clockwise cycle, on random point sets, on stances and with collinear points."""

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from locoman.tasks.com_polygon import convex_hull


def _same_cycle(ours: np.ndarray, qhull: np.ndarray) -> bool:
    """True when the two index sequences are one cycle, up to its start."""
    if len(ours) != len(qhull):
        return False
    start = int(np.flatnonzero(qhull == ours[0])[0]) if ours[0] in qhull else -1
    return start >= 0 and list(np.roll(qhull, -start)) == list(ours)


@pytest.mark.parametrize("seed", range(50))
def test_random_points_agree_with_qhull(seed):
    points = np.random.default_rng(seed).normal(size=(8, 2))
    assert _same_cycle(convex_hull(points), ConvexHull(points).vertices)


@pytest.mark.parametrize("yaw", [0.0, 0.3, -0.7])
def test_two_soles_side_by_side_leave_collinear_corners_out(yaw):
    half = np.array([[0.12, 0.05], [0.12, -0.05], [-0.12, -0.05], [-0.12, 0.05]])
    c, s = np.cos(yaw), np.sin(yaw)
    R = np.array([[c, -s], [s, c]])
    offset = np.array([0.0, 0.1])  # [m], each sole centre from the stance centre
    points = np.vstack([half + offset, half - offset]) @ R.T
    hull = convex_hull(points)
    assert len(hull) == 4  # the inner corners lie inside, the outer ones on the hull
    assert _same_cycle(hull, ConvexHull(points).vertices)


def test_counter_clockwise_from_lowest_x():
    points = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0], [0.1, 0.1]])
    assert list(convex_hull(points)) == [2, 3, 0, 1]
