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
    p = np.array([[0.5, 0.3], [0.05, 0.02], [0.0, 0.5], [-0.4, -0.05]])
    _, g = rectangle_sdf(p, half)
    eps = 1e-7
    fd = [
        (rectangle_sdf(p + eps * e, half)[0] - rectangle_sdf(p - eps * e, half)[0]) / (2 * eps)
        for e in np.eye(2)
    ]
    np.testing.assert_allclose(g, np.column_stack(fd), atol=1e-6)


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


def _separating_axis_gap(polygon: np.ndarray, pose: np.ndarray) -> float:
    """Reference: the largest gap between the projections of the sole and a convex polygon on
    the outward edge normals of either, by brute force over the axes."""
    c, s = np.cos(pose[2]), np.sin(pose[2])
    a, b = SOLE.length / 2, SOLE.width / 2
    sole = pose[:2] + np.array([[a, b], [-a, b], [-a, -b], [a, -b]]) @ np.array([[c, s], [-s, c]])
    gaps = []
    for own, other in ((polygon, sole), (sole, polygon)):
        centroid = own.mean(axis=0)
        for i in range(len(own)):
            edge = own[(i + 1) % len(own)] - own[i]
            u = np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)
            u = u if u @ (own[i] - centroid) > 0 else -u
            gaps.append(np.min(other @ u) - np.max(own @ u))
    return float(max(gaps))


@pytest.mark.parametrize(
    "obstacle",
    [
        DiscObstacle(0.4, -0.1, 0.15),
        PolygonObstacle(np.array([[0.6, -0.4], [1.0, -0.3], [0.9, 0.3], [0.5, 0.2]])),
        PolygonObstacle(np.array([[-1.0, 0.4], [1.0, 0.4], [1.0, 0.6], [-1.0, 0.6]])),  # a wall
    ],
)
def test_batched_clearances_match_single_poses_references_and_finite_differences(obstacle):
    rng = np.random.default_rng(3)
    poses = np.column_stack(
        [rng.uniform(-0.5, 1.3, 200), rng.uniform(-0.8, 1.0, 200), rng.uniform(-np.pi, np.pi, 200)]
    )
    d, grad = obstacle.clearances(poses, SOLE)
    assert d.shape == (200,) and grad.shape == (200, 3)
    assert np.any(d < 0) and np.any(d > 0)  # both sides of contact are exercised
    for pose, d_i, g_i in zip(poses, d, grad, strict=True):
        single = obstacle.clearance(pose, SOLE)  # no row of the batch depends on another
        np.testing.assert_allclose([single[0], *single[1]], [d_i, *g_i], rtol=0, atol=1e-12)
    if isinstance(obstacle, PolygonObstacle):
        reference = [_separating_axis_gap(obstacle.vertices, pose) for pose in poses]
        np.testing.assert_allclose(d, reference, atol=1e-12)
    eps = 1e-7
    fd = np.column_stack(
        [
            (
                obstacle.clearances(poses + eps * e, SOLE)[0]
                - obstacle.clearances(poses - eps * e, SOLE)[0]
            )
            / (2 * eps)
            for e in np.eye(3)
        ]
    )
    smooth = np.all(np.abs(fd - grad) < 1e-5, axis=1)
    assert smooth.mean() > 0.95  # the rest sit where the active axis or corner switches
    np.testing.assert_allclose(grad[smooth], fd[smooth], atol=1e-5)


@pytest.mark.parametrize(
    "obstacle",
    [
        DiscObstacle(0.4, -0.1, 0.15, tall=True),
        PolygonObstacle(np.array([[0.6, -0.4], [1.0, -0.3], [0.9, 0.3], [0.5, 0.2]]), tall=True),
    ],
)
def test_point_clearances_match_a_dense_boundary_and_finite_differences(obstacle):
    rng = np.random.default_rng(5)
    points = np.column_stack([rng.uniform(-0.3, 1.3, 300), rng.uniform(-0.8, 0.8, 300)])
    d, grad = obstacle.point_clearances(points)
    assert np.any(d < 0) and np.any(d > 0)
    # reference: the distance to a densely sampled boundary, signed by the inside test
    if isinstance(obstacle, DiscObstacle):
        angle = np.linspace(0, 2 * np.pi, 20001)
        boundary = obstacle.center + obstacle.radius * np.column_stack(
            [np.cos(angle), np.sin(angle)]
        )
        inside = np.linalg.norm(points - obstacle.center, axis=1) < obstacle.radius
    else:
        v = obstacle.vertices
        t = np.linspace(0, 1, 5001)[:, None]
        boundary = np.vstack(
            [a + t * (b - a) for a, b in zip(v, np.roll(v, -1, axis=0), strict=True)]
        )
        e = np.roll(v, -1, axis=0) - v
        w = points[:, None] - v[None]
        inside = np.all(e[None, :, 0] * w[..., 1] - e[None, :, 1] * w[..., 0] > 0, axis=1)
    nearest = np.linalg.norm(points[:, None] - boundary[None], axis=2).min(axis=1)
    np.testing.assert_allclose(d, np.where(inside, -nearest, nearest), atol=1e-4)
    eps = 1e-7
    fd = np.column_stack(
        [
            (
                obstacle.point_clearances(points + eps * e)[0]
                - obstacle.point_clearances(points - eps * e)[0]
            )
            / (2 * eps)
            for e in np.eye(2)
        ]
    )
    smooth = np.all(np.abs(fd - grad) < 1e-5, axis=1)
    assert smooth.mean() > 0.95  # the rest sit where the nearest feature switches
    np.testing.assert_allclose(grad[smooth], fd[smooth], atol=1e-5)
    np.testing.assert_allclose(np.linalg.norm(grad, axis=1), 1.0)
