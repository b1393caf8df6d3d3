"""Stereo noise model: the z^2 law in samples, covariance, calibration by fit_noise_model."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.errors import InvalidInput
from locoman.perception import (
    NoiseParams,
    StereoNoiseModel,
    error_components,
    fit_noise_model,
    rig_pose,
    target_depth,
)

N = 4000
FOCAL, BASELINE = 291.5, 0.06


@pytest.fixture(scope="module")
def rig(head_poses):
    return rig_pose(*head_poses)


def _samples(model, rig, p, n=N, seed=0):
    rng = np.random.default_rng(seed)
    return np.array([model.sample(p, rig, rng) for _ in range(n)])


def test_depth_std_follows_the_square_law(rig):
    params = NoiseParams(sigma_disparity=0.1, sigma_pixel=0.3, bias_disparity=0.05)
    model = StereoNoiseModel(params, focal=FOCAL, baseline=BASELINE)
    depths, stds = [], []
    for z in (0.5, 1.0, 2.0, 3.0, 4.0):
        p = rig.act(np.array([0.2 * z, -0.1 * z, z]))
        errors = np.array([error_components(s, p, rig) for s in _samples(model, rig, p)])
        expected = z * z * 0.1 / (FOCAL * BASELINE)
        # the sample std of N Gaussian draws has a relative standard error of 1/sqrt(2N) ~ 1.1 %
        assert errors[:, 2].std(ddof=1) == pytest.approx(expected, rel=4 / np.sqrt(2 * N))
        assert errors[:, 2].mean() == pytest.approx(
            z * z * 0.05 / (FOCAL * BASELINE), abs=4 * expected / np.sqrt(N)
        )
        lateral = z * 0.3 / FOCAL
        assert errors[:, :2].std(axis=0, ddof=1) == pytest.approx([lateral] * 2, rel=0.06)
        assert target_depth(p, rig) == pytest.approx(z)
        depths.append(z)
        stds.append(errors[:, 2].std(ddof=1))
    slope = np.polyfit(np.log(depths), np.log(stds), 1)[0]
    assert slope == pytest.approx(2.0, abs=0.03)


def test_covariance_matches_the_samples(rig):
    model = StereoNoiseModel(NoiseParams(0.2, 0.5), focal=FOCAL, baseline=BASELINE)
    p = rig.act(np.array([0.6, 0.3, 2.5]))  # off-axis: the depth error runs along the ray
    samples = _samples(model, rig, p, seed=1)
    C = model.covariance(p, rig)
    np.testing.assert_allclose(np.cov(samples.T), C, atol=0.08 * np.abs(C).max())
    ray = (p - rig.translation) / np.linalg.norm(p - rig.translation)
    _, V = np.linalg.eigh(C)
    assert abs(V[:, -1] @ ray) > 0.999  # largest uncertainty along the line of sight


def test_fit_recovers_known_parameters(rig):
    truth = NoiseParams(sigma_disparity=0.17, sigma_pixel=0.4, bias_disparity=-0.03)
    model = StereoNoiseModel(truth, focal=FOCAL, baseline=BASELINE)
    rng = np.random.default_rng(2)
    depths, components = [], []
    for z in rng.uniform(0.5, 4.0, N):
        p = rig.act(np.array([*rng.uniform(-0.2, 0.2, 2) * z, z]))
        depths.append(z)
        components.append(error_components(model.sample(p, rig, rng), p, rig))
    fitted = fit_noise_model(depths, components, focal=FOCAL, baseline=BASELINE)
    assert fitted.sigma_disparity == pytest.approx(0.17, rel=0.05)
    assert fitted.bias_disparity == pytest.approx(-0.03, abs=0.01)
    assert fitted.sigma_pixel == pytest.approx(0.4, rel=0.05)
    depth_only = fit_noise_model(
        depths, np.array(components)[:, 2], focal=FOCAL, baseline=BASELINE, base=truth
    )
    assert depth_only.sigma_disparity == fitted.sigma_disparity
    assert depth_only.sigma_pixel == truth.sigma_pixel


def test_bad_noise_input(rig):
    with pytest.raises(InvalidInput, match=r"^noise sigma_disparity must be finite and >= 0 px"):
        NoiseParams(sigma_disparity=-1)
    with pytest.raises(InvalidInput, match=r"^target is not in front of the stereo rig"):
        StereoNoiseModel(focal=FOCAL, baseline=BASELINE).sample(
            rig.act(np.array([0, 0, -1.0])), rig, np.random.default_rng()
        )
    with pytest.raises(InvalidInput, match=r"^fit_noise_model needs N >= 2 depths"):
        fit_noise_model([1.0, 2.0], [0.1], focal=FOCAL, baseline=BASELINE)
