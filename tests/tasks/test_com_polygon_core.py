"""The compiled CoM polygon rows against the numpy computation they replaced: the stance corners
with their chain Jacobians (the corners' pose derivative times the poses' chain Jacobians), and
the edge rows' values (`edge_distances`, qhull's hull) and Jacobians (finite differences of the
values in the corners and the point)."""

import numpy as np

from locoman.geometry import S2, rot2
from locoman.tasks.com_polygon import edge_distances, hull_cycle
from locoman.tasks.com_polygon_core import edge_rows, stance_corners

LOCAL = np.array([[0.126, 0.05], [-0.126, 0.05], [-0.126, -0.05], [0.126, -0.05]])


def _reference_corners(poses, jacobians):
    points, J = [], []
    for pose, F in zip(poses, jacobians, strict=True):
        R = rot2(float(pose[2]))
        points.append(pose[:2] + LOCAL @ R.T)
        J_pose = np.zeros((4, 2, 3))
        J_pose[:, 0, 0] = J_pose[:, 1, 1] = 1.0
        J_pose[:, :, 2] = LOCAL @ (S2 @ R).T
        J.append(np.einsum("mij,jk->mik", J_pose, F))
    return np.vstack(points), np.concatenate(J)


def _stance(rng, cols):
    poses = np.array([[0.0, 0.0, 0.0], [0.0, 0.2, 0.0]]) + rng.normal(0, 0.1, (2, 3))
    return poses, rng.normal(size=(2, 3, cols))


def test_corners_are_the_numpy_ones():
    rng = np.random.default_rng(7)
    for cols in (0, 3, 12):
        poses, F = _stance(rng, cols)
        points, J = stance_corners(poses, LOCAL, F)
        want_points, want_J = _reference_corners(poses, F)
        np.testing.assert_allclose(points, want_points, rtol=0, atol=1e-15)
        np.testing.assert_allclose(J, want_J, rtol=0, atol=1e-14)


def test_edge_rows_are_the_distances_and_their_derivatives():
    rng = np.random.default_rng(8)
    nv, cols, h = 5, 6, 1e-6
    for _ in range(50):
        poses, F = _stance(rng, cols)
        points, J_points = stance_corners(poses, LOCAL, F)
        p = rng.normal(0, 0.1, 2) + np.array([0.0, 0.1])
        J_p = rng.normal(size=(2, nv))
        cycle = hull_cycle(points)
        f, J = edge_rows(points, J_points, cycle, p, J_p, nv)
        np.testing.assert_allclose(f, edge_distances(points, p)[0], rtol=0, atol=1e-15)
        # d f / d x for x moving p by J_p and the corners by J_points (the same cycle)
        for col in range(nv + cols):
            dp = J_p[:, col] if col < nv else np.zeros(2)
            dP = J_points[:, :, col - nv] if col >= nv else np.zeros_like(points)
            hi = edge_rows(points + h * dP, J_points, cycle, p + h * dp, J_p, nv)[0]
            lo = edge_rows(points - h * dP, J_points, cycle, p - h * dp, J_p, nv)[0]
            np.testing.assert_allclose(J[:, col], (hi - lo) / (2 * h), rtol=1e-6, atol=1e-8)
