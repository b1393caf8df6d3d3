"""`hull_cycle` is `scipy.spatial.ConvexHull(points).vertices`, cycle start included: the CoM
polygon's rows come in that order, and the plans depend on it (docs/planning.md). Its compiled
part, `qhull_cycle`, builds the hull in qhull's order: on soles in general position it answers
itself (no near tie); aligned soles (collinear corners) are left to qhull."""

import numpy as np
from scipy.spatial import ConvexHull

from locoman.tasks.com_polygon import hull_cycle
from locoman.tasks.hull_order import qhull_cycle


def _stance(rng, aligned):
    """The 8 corners of two soles 0.252 x 0.10 m, the second beside the first."""
    local = np.array([[0.126, 0.05], [-0.126, 0.05], [-0.126, -0.05], [0.126, -0.05]])
    x, y, yaw = rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-np.pi, np.pi)
    step = (0.0, 0.19, 0.0) if aligned else (rng.uniform(-0.3, 0.3), rng.uniform(0.15, 0.35), 0.3)
    corners = []
    for dx, dy, turn in ((0.0, 0.0, 0.0), step):
        c, s = np.cos(yaw), np.sin(yaw)
        px, py, heading = x + c * dx - s * dy, y + s * dx + c * dy, yaw + rng.uniform(-1, 1) * turn
        R = np.array([[np.cos(heading), -np.sin(heading)], [np.sin(heading), np.cos(heading)]])
        corners.append(np.array([px, py]) + local @ R.T)
    return np.vstack(corners)


def test_hull_cycle_is_convex_hull_vertices():
    rng = np.random.default_rng(3)
    for trial in range(3000):
        points = _stance(rng, aligned=trial % 3 == 0)  # aligned soles: collinear corners
        np.testing.assert_array_equal(hull_cycle(points), ConvexHull(points).vertices)
    for _ in range(300):
        points = rng.normal(size=(int(rng.integers(3, 12)), 2))
        np.testing.assert_array_equal(hull_cycle(points), ConvexHull(points).vertices)


def test_stances_in_general_position_get_qhulls_cycle_without_qhull():
    rng = np.random.default_rng(12)
    for _ in range(4000):
        points = _stance(rng, aligned=False)
        cycle, ok = qhull_cycle(points)
        assert ok
        np.testing.assert_array_equal(cycle, ConvexHull(points).vertices)


def test_random_point_sets_get_qhulls_cycle_when_answered():
    rng = np.random.default_rng(13)
    answered = 0
    for _ in range(3000):
        points = rng.normal(size=(int(rng.integers(3, 13)), 2)) * rng.uniform(0.05, 3.0)
        cycle, ok = qhull_cycle(points)
        if ok:
            answered += 1
            np.testing.assert_array_equal(cycle, ConvexHull(points).vertices)
    assert answered > 2500  # near ties are rare: most sets are answered


def test_aligned_soles_are_left_to_qhull():
    rng = np.random.default_rng(14)
    for _ in range(50):
        cycle, ok = qhull_cycle(_stance(rng, aligned=True))
        assert not ok and cycle.size == 0
