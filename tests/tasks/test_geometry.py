"""Footprint geometry: obstacles' clearances and signed distances, capsules and segments."""

import numpy as np
import pytest

from locoman.errors import InvalidInput
from locoman.robots import SoleGeometry
from locoman.tasks import DiscObstacle, PolygonObstacle
from locoman.tasks.capsules import fit_capsule, segment_distances
from locoman.tasks.obstacles import rectangle_sdf

SOLE = SoleGeometry(0.252, 0.10)


def test_disc_clearance_is_the_exact_distance():
    disc = DiscObstacle(1.0, 0.0, 0.3)
    d, _ = disc.clearance(np.array([0.0, 0.0, 0.0]), SOLE)
    assert d == pytest.approx(1.0 - 0.126 - 0.3)
    d, _ = disc.clearance(np.array([0.0, 0.0, np.pi / 2]), SOLE)
    assert d == pytest.approx(1.0 - 0.05 - 0.3)
    d, _ = disc.clearance(np.array([1.0, 0.0, 0.0]), SOLE)
    assert d == pytest.approx(-0.05 - 0.3)  # centre inside: depth to the nearest edge


def test_polygon_clearance_separates_and_detects_overlap():
    square = PolygonObstacle(np.array([[1, -0.5], [1, 0.5], [2, 0.5], [2, -0.5]]))  # clockwise in
    assert square.vertices[0].tolist() == [2.0, -0.5]  # stored counter-clockwise
    d, _ = square.clearance(np.array([0.0, 0.0, 0.0]), SOLE)
    assert d == pytest.approx(1.0 - 0.126)
    d, _ = square.clearance(np.array([1.0, 0.0, 0.0]), SOLE)
    assert d < 0
    np.testing.assert_allclose(
        square.signed_distance(np.array([[0.0, 0.0], [1.5, 0.0], [2.0, 1.5]])), [1.0, -0.5, 1.0]
    )


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: DiscObstacle(1.0, 0.0, -0.1), "disc obstacle radius must be >= 0 m, got -0.1"),
        (lambda: DiscObstacle(float("nan"), 0.0, 0.1), "disc obstacle needs finite x, y, radius"),
        (
            lambda: PolygonObstacle(np.array([[0, 0], [1, 0]])),
            "polygon obstacle needs at least 3 finite",
        ),
        (
            lambda: PolygonObstacle(np.array([[0, 0], [1, 0], [2, 0]])),
            "polygon obstacle must be strictly convex",
        ),
    ],
)
def test_bad_obstacles_are_invalid_input(make, message):
    with pytest.raises(InvalidInput, match=message):
        make()


def test_rectangle_sdf_gradient():
    half = np.array([0.2, 0.1])
    for p in ([0.5, 0.3], [0.05, 0.02], [0.0, 0.5], [-0.4, -0.05]):
        p = np.array(p)
        _, g = rectangle_sdf(p, half)
        eps = 1e-7
        fd = [
            (rectangle_sdf(p + eps * e, half)[0] - rectangle_sdf(p - eps * e, half)[0]) / (2 * eps)
            for e in np.eye(2)
        ]
        np.testing.assert_allclose(g, fd, atol=1e-6)


def test_capsule_bounds_its_points_and_segment_distance():
    rng = np.random.default_rng(1)
    points = rng.normal(size=(200, 3)) * [0.3, 0.05, 0.05]
    a, b, r = fit_capsule(points)
    assert np.linalg.norm(b - a) > 0.5
    t = np.linspace(0, 1, 2001)[:, None]
    seg = a + t * (b - a)
    dist = np.min(np.linalg.norm(points[:, None, :] - seg[None], axis=2), axis=1)
    assert dist.max() <= r + 1e-3
    # segment distances against brute force
    p1, q1, p2, q2 = (rng.normal(size=(50, 3)) for _ in range(4))
    d = segment_distances(p1, q1, p2, q2)
    s = np.linspace(0, 1, 401)
    for i in range(50):
        A = p1[i] + s[:, None] * (q1[i] - p1[i])
        B = p2[i] + s[:, None] * (q2[i] - p2[i])
        brute = np.min(np.linalg.norm(A[:, None] - B[None], axis=2))
        assert d[i] <= brute + 1e-9
        assert d[i] >= brute - 5e-3
