"""An estimate conditioned on its target's known height (`at_height`)."""

from __future__ import annotations

import numpy as np

from locoman.perception import NoiseParams, StereoNoiseModel, rig_pose
from locoman.perception.support import at_height


def test_the_conditioned_mean_is_the_closest_point_at_that_height_under_the_covariance():
    """Two algorithms agree: the closed form and the equality-constrained least squares
    (minimize (x - p)' P^-1 (x - p) subject to x_z = h, by its KKT system)."""
    rng = np.random.default_rng(0)
    for _ in range(20):
        A = rng.normal(size=(3, 3))
        P = A @ A.T + 1e-3 * np.eye(3)
        p, h = rng.normal(size=3), float(rng.normal())
        W = np.linalg.inv(P)
        e = np.array([0.0, 0.0, 1.0])
        K = np.block([[2 * W, e[:, None]], [e[None, :], np.zeros((1, 1))]])
        x = np.linalg.solve(K, np.concatenate([2 * W @ p, [h]]))[:3]
        np.testing.assert_allclose(at_height(p, P, h), x, atol=1e-9)
        assert abs(at_height(p, P, h)[2] - h) < 1e-12


def test_a_ball_on_the_ground_seen_in_stereo_loses_its_depth_error(head_poses, camera):
    """Stereo measurements of a ball 1.5 m ahead on the ground, with the noise model's
    covariance (long along the view ray): conditioned on the centre one radius up, their
    error shrinks several times (the depth error is corrected, not only the height)."""
    rig = rig_pose(*head_poses)
    model = StereoNoiseModel.for_camera(camera, baseline=0.06, params=NoiseParams(0.1, 0.2, 0.0))
    ball = np.array([1.5, -0.2, 0.10])
    R = model.covariance(ball, rig)
    rng = np.random.default_rng(1)
    raw, conditioned = [], []
    for _ in range(200):
        z = model.sample(ball, rig, rng)
        raw.append(np.linalg.norm(z - ball))
        conditioned.append(np.linalg.norm(at_height(z, R, 0.10) - ball))
    assert np.mean(conditioned) < 0.3 * np.mean(raw)


def test_an_exact_estimate_is_left_as_it_is():
    p = np.array([2.0, 0.1, 0.0996])
    np.testing.assert_array_equal(at_height(p, np.zeros((3, 3)), 0.10), p)
