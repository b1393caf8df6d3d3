"""The kinematic simulator's support polygon: the hull of the corners of the soles on the ground,
counter-clockwise (as Qhull finds it), after a step of the robot standing; the ZMP's margin
in it (`polygon_margin`) as `edge_distances` gives it."""

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial import ConvexHull

from locoman.geometry import convex_hull, polygon_margin
from locoman.robots import SIDES, Robot
from locoman.scenarios import RunSettings
from locoman.scenarios.runner import ready
from locoman.sim.kinematic import KinematicSim
from locoman.tasks.com_polygon import edge_distances
from locoman.tasks.footprint import sole_corners


def test_standing_the_support_polygon_is_the_hull_of_both_soles_corners():
    robot = Robot()
    sim = KinematicSim(robot, [])
    q = ready(robot, RunSettings().for_robot(robot).control.zc)
    sim.reset(q)
    sim.step(q)
    polygon = sim.support_polygon()
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    local = sole_corners(robot.description.sole)
    corners = []
    for side in SIDES:
        M = data.oMf[robot.frame_id(robot.sole_frame(side))]
        corners.append((np.column_stack([local, np.zeros(len(local))]) @ M.rotation.T)[:, :2])
        corners[-1] += M.translation[:2]
    points = np.vstack(corners)
    expected = points[ConvexHull(points).vertices]
    assert len(polygon) == len(expected) == 4  # two soles side by side, aligned: a rectangle
    start = int(np.argmin(np.linalg.norm(expected - polygon[0], axis=1)))
    np.testing.assert_allclose(polygon, np.roll(expected, -start, axis=0), atol=1e-9)


def test_the_polygon_margin_is_the_nearest_hull_edge_distance():
    rng = np.random.default_rng(5)
    for _ in range(200):
        points = rng.normal(size=(8, 2))
        p = rng.normal(size=2)
        expected = float(np.min(edge_distances(points, p)[0]))  # Qhull's hull, then distances
        assert polygon_margin(convex_hull(points), p) == pytest.approx(expected, abs=1e-12)


def test_soles_side_by_side_with_rounding_errors_make_a_rectangle():
    rng = np.random.default_rng(2)
    left = np.array([[0.126, 0.146], [-0.126, 0.146], [-0.126, 0.046], [0.126, 0.046]])
    right = left - [0.0, 0.192]
    for _ in range(50):
        points = np.vstack([left, right]) + rng.uniform(-1e-12, 1e-12, size=(8, 2))
        hull = convex_hull(points)
        assert len(hull) == 4  # (Qhull may keep a fifth, 1e-12 m off an edge)
        np.testing.assert_allclose(np.ptp(hull, axis=0), [0.252, 0.292], atol=1e-9)
