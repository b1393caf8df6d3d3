"""Statistical model of stereo localization errors: depth noise grows with the square of depth.

A stereo pair of focal length f [px] and baseline b [m] sees a point at depth z [m] with disparity
d = f b / z [px]; an error of the disparity by e_d [px] moves the point along its viewing ray by
e_z ~ z^2 e_d / (f b) in depth, and an error e_u [px] of its image position moves it sideways by
z e_u / f. With e_d ~ N(bias_disparity, sigma_disparity^2) and e_u ~ N(0, sigma_pixel^2):

    depth std    sigma_z(z) = z^2 sigma_disparity / (f b)
    lateral std  sigma_l(z) = z sigma_pixel / f

Depth is measured along the optical axis of the stereo rig (`rig_pose`); the depth error moves
the point along the ray from the rig centre, the lateral error across the image axes.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike

from locoman.errors import InvalidInput
from locoman.perception.camera import CameraModel, Pose, pose_rt, world_to_camera


@dataclass(frozen=True)
class NoiseParams:
    """Calibration constants of the stereo noise model, in pixels of the camera model's images.

    The defaults are `fit_noise_model` on the camera pipeline's errors on MuJoCo renders
    (``locoman bench perception``: JVRC-1's head cameras at 320x240, ball of radius 0.10 m at
    0.5-4 m, 40 placements per distance, 320 image pairs): sigma_disparity 0.029 px, sigma_pixel
    0.101 px, bias_disparity -0.028 px (the pipeline measures slightly too close: -0.06 px at
    0.5 m, -0.015 to -0.038 px from 1 to 4 m; set it to 0 for unbiased noise). MuJoCo's images
    have no sensor noise or blur: re-fit on real images, and for other resolutions (the
    constants are in pixels).

    Attributes:
        sigma_disparity: standard deviation of the disparity error [px].
        sigma_pixel: standard deviation of the image position error of the target [px].
        bias_disparity: mean disparity error [px], signed so that a positive bias places the
            target too far (depth bias z^2 bias_disparity / (f b)).
    """

    sigma_disparity: float = 0.029
    sigma_pixel: float = 0.101
    bias_disparity: float = -0.028

    def __post_init__(self) -> None:
        for name in ("sigma_disparity", "sigma_pixel"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0):
                raise InvalidInput(f"noise {name} must be finite and >= 0 px, got {value}")
        if not np.isfinite(self.bias_disparity):
            raise InvalidInput(f"noise bias_disparity must be finite, got {self.bias_disparity}")


class StereoNoiseModel:
    """The stereo error model of a camera pair: standard deviations, covariance, samples.

    Args:
        params: calibration constants (defaults when None).
        focal: focal length [px].
        baseline: distance between the camera centres [m].
    """

    def __init__(self, params: NoiseParams | None = None, *, focal: float, baseline: float):
        if not (focal > 0 and baseline > 0):
            raise InvalidInput(
                f"noise model needs focal > 0 px and baseline > 0 m, got {focal}, {baseline}"
            )
        self.params = params if params is not None else NoiseParams()
        self.focal = float(focal)
        self.baseline = float(baseline)

    @classmethod
    def for_camera(
        cls, camera: CameraModel, *, baseline: float, params: NoiseParams | None = None
    ) -> StereoNoiseModel:
        """The model of a pair of ``camera`` placed ``baseline`` [m] apart."""
        return cls(params, focal=camera.fx, baseline=baseline)

    def depth_sigma(self, depth: ArrayLike) -> np.ndarray:
        """Depth standard deviation [m] at ``depth`` [m]: z^2 sigma_disparity / (f b)."""
        z = np.asarray(depth, dtype=float)
        return z * z * self.params.sigma_disparity / (self.focal * self.baseline)

    def depth_bias(self, depth: ArrayLike) -> np.ndarray:
        """Mean depth error [m] at ``depth`` [m]: z^2 bias_disparity / (f b)."""
        z = np.asarray(depth, dtype=float)
        return z * z * self.params.bias_disparity / (self.focal * self.baseline)

    def lateral_sigma(self, depth: ArrayLike) -> np.ndarray:
        """Lateral standard deviation [m] at ``depth`` [m], per image axis: z sigma_pixel / f."""
        return np.asarray(depth, dtype=float) * self.params.sigma_pixel / self.focal

    def covariance(self, p_world_target: ArrayLike, T_world_rig: Pose) -> np.ndarray:
        """Covariance (3, 3) [m^2] in the world of a measurement of ``p_world_target`` [m] by the
        rig at ``T_world_rig``."""
        depth, basis = _error_basis(p_world_target, T_world_rig)
        sigmas = np.array(
            [self.lateral_sigma(depth), self.lateral_sigma(depth), self.depth_sigma(depth)]
        )
        return (basis * sigmas**2) @ basis.T

    def sample(
        self, p_world_target: ArrayLike, T_world_rig: Pose, rng: np.random.Generator
    ) -> np.ndarray:
        """A noisy measurement (3,) [m] in the world of ``p_world_target`` [m] by the rig at
        ``T_world_rig``, drawn from ``rng``."""
        depth, basis = _error_basis(p_world_target, T_world_rig)
        lateral = self.lateral_sigma(depth)
        components = rng.normal(
            [0.0, 0.0, float(self.depth_bias(depth))], [lateral, lateral, self.depth_sigma(depth)]
        )
        return np.asarray(p_world_target, dtype=float) + basis @ components


def target_depth(p_world_target: ArrayLike, T_world_rig: Pose) -> float:
    """Depth [m] of a world point along the optical axis of the rig at ``T_world_rig``."""
    return float(world_to_camera(p_world_target, T_world_rig)[2])


def error_components(
    p_world_estimate: ArrayLike, p_world_target: ArrayLike, T_world_rig: Pose
) -> np.ndarray:
    """The error of an estimate in the model's terms (3,) [m]: lateral along the image x and y
    axes, then depth (along the viewing ray, counted along the optical axis); the inverse of
    `StereoNoiseModel.sample`. Feed many of them to `fit_noise_model`."""
    _, basis = _error_basis(p_world_target, T_world_rig)
    error = np.asarray(p_world_estimate, dtype=float) - np.asarray(p_world_target, dtype=float)
    return np.linalg.solve(basis, error)


def fit_noise_model(
    depths: ArrayLike,
    errors: ArrayLike,
    *,
    focal: float,
    baseline: float,
    base: NoiseParams | None = None,
) -> NoiseParams:
    """Calibrate the noise model from measured errors.

    Args:
        depths: (N,) true depths of the target along the rig's optical axis [m].
        errors: (N,) depth errors [m], or (N, 3) `error_components` (lateral x, lateral y, depth).
        focal: focal length [px].
        baseline: stereo baseline [m].
        base: parameters kept where the data says nothing (``sigma_pixel`` for (N,) errors).

    Returns:
        ``sigma_disparity`` and ``bias_disparity``: the sample standard deviation and mean of
        the depth errors scaled by f b / z^2 (disparity errors [px]); with (N, 3) errors also
        ``sigma_pixel``: the root mean square of the lateral errors scaled by f / z [px].
    """
    z = np.asarray(depths, dtype=float)
    e = np.asarray(errors, dtype=float)
    if z.ndim != 1 or z.size < 2 or e.shape not in ((z.size,), (z.size, 3)):
        raise InvalidInput(
            f"fit_noise_model needs N >= 2 depths and (N,) or (N, 3) errors, got {z.shape} and "
            f"{e.shape}"
        )
    if not (np.all(z > 0) and np.all(np.isfinite(z)) and np.all(np.isfinite(e))):
        raise InvalidInput("fit_noise_model needs finite errors and positive finite depths")
    if not (focal > 0 and baseline > 0):
        raise InvalidInput(
            f"fit_noise_model needs focal > 0 and baseline > 0, got {focal}, {baseline}"
        )
    depth_errors = e if e.ndim == 1 else e[:, 2]
    scaled = depth_errors * focal * baseline / z**2  # disparity errors [px]
    fitted = replace(
        base if base is not None else NoiseParams(),
        sigma_disparity=float(np.std(scaled, ddof=1)),
        bias_disparity=float(np.mean(scaled)),
    )
    if e.ndim == 2:
        lateral = e[:, :2] * focal / z[:, None]  # image position errors [px]
        fitted = replace(fitted, sigma_pixel=float(np.sqrt(np.mean(lateral**2))))
    return fitted


def _error_basis(p_world_target: ArrayLike, T_world_rig: Pose) -> tuple[float, np.ndarray]:
    """Depth [m] of the target and the world directions (3, 3) of its error components:
    image x, image y, and the viewing ray scaled to unit depth."""
    R, _ = pose_rt(T_world_rig)
    p_rig = world_to_camera(p_world_target, T_world_rig)
    depth = float(p_rig[2])
    if not depth > 0:
        raise InvalidInput(f"target is not in front of the stereo rig (depth {depth:.3f} m)")
    return depth, R @ np.column_stack([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], p_rig / depth])
