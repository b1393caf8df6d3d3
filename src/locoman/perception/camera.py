"""Pinhole camera model in the OpenCV convention: z optical axis, x right, y down.

Pixel centres sit at integer coordinates: pixel (0, 0) covers u, v in [-0.5, 0.5], so the
principal point of a centred sensor is ((width - 1) / 2, (height - 1) / 2). Square pixels: the
focal length comes from the horizontal field of view, ``fx = fy = width / 2 / tan(hfov / 2)``.
A renderer configured by vertical field of view (MuJoCo's ``fovy``) must use `CameraModel.vfov`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, TypeAlias

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from locoman.errors import ImageShapeError, InvalidInput

if TYPE_CHECKING:
    from locoman.robots import RobotDescription

Pose: TypeAlias = "pin.SE3 | np.ndarray"
"""A rigid transform: a `pinocchio.SE3` or a (4, 4) homogeneous matrix."""


def pose_rt(T: Pose) -> tuple[np.ndarray, np.ndarray]:
    """Rotation (3, 3) and translation (3,) of a pose given as `pin.SE3` or a 4x4 matrix."""
    if isinstance(T, pin.SE3):
        return np.asarray(T.rotation, dtype=float), np.asarray(T.translation, dtype=float)
    M = np.asarray(T, dtype=float)
    if M.shape != (4, 4) or not np.all(np.isfinite(M)):
        raise InvalidInput(f"a pose must be a pin.SE3 or a finite 4x4 matrix, got shape {M.shape}")
    return M[:3, :3], M[:3, 3]


@dataclass(frozen=True)
class CameraModel:
    """A pinhole camera without distortion.

    Attributes:
        width: image width [px].
        height: image height [px].
        hfov: horizontal field of view [rad], in (0, pi).
    """

    width: int = 320
    height: int = 240
    hfov: float = 1.0

    def __post_init__(self) -> None:
        for name in ("width", "height"):
            value = getattr(self, name)
            if not isinstance(value, int) or value <= 0:
                raise InvalidInput(f"camera {name} must be a positive integer, got {value!r}")
        if not (0.0 < self.hfov < math.pi):
            raise InvalidInput(f"camera hfov must be in (0, pi) rad, got {self.hfov}")

    @classmethod
    def from_description(
        cls, description: RobotDescription, *, width: int = 320, height: int = 240
    ) -> CameraModel:
        """The camera of a robot description (its ``camera_hfov``) at a given resolution."""
        return cls(width=width, height=height, hfov=description.camera_hfov)

    @property
    def fx(self) -> float:
        """Horizontal focal length [px]."""
        return 0.5 * self.width / math.tan(0.5 * self.hfov)

    @property
    def fy(self) -> float:
        """Vertical focal length [px] (square pixels: equal to `fx`)."""
        return self.fx

    @property
    def cx(self) -> float:
        """Principal point, column [px]."""
        return 0.5 * (self.width - 1)

    @property
    def cy(self) -> float:
        """Principal point, row [px]."""
        return 0.5 * (self.height - 1)

    @property
    def vfov(self) -> float:
        """Vertical field of view [rad] (what MuJoCo calls ``fovy``)."""
        return 2.0 * math.atan(0.5 * self.height / self.fy)

    @property
    def K(self) -> np.ndarray:
        """Intrinsic matrix (3, 3)."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @property
    def shape(self) -> tuple[int, int, int]:
        """Shape of an RGB image of this camera: (height, width, 3)."""
        return (self.height, self.width, 3)

    def check_image(self, image: np.ndarray, *, name: str = "image") -> np.ndarray:
        """``image`` as an array; raises `ImageShapeError` unless it is (height, width, 3), and
        `InvalidInput` unless it holds uint8 RGB values."""
        array = np.asarray(image)
        if array.shape != self.shape:
            raise ImageShapeError(name, tuple(array.shape), self.shape)
        if array.dtype != np.uint8:
            raise InvalidInput(f"{name} must hold uint8 RGB values, got {array.dtype}")
        return array

    def project_camera(self, p_camera: ArrayLike) -> np.ndarray:
        """Pixel coordinates (..., 2) [px] of points (..., 3) in the camera frame [m].

        Points at or behind the camera centre (z <= 0) give NaN.
        """
        p = np.asarray(p_camera, dtype=float)
        z = p[..., 2]
        inv_z = np.divide(1.0, z, out=np.full_like(z, np.nan), where=z > 0.0)
        u = self.fx * p[..., 0] * inv_z + self.cx
        v = self.fy * p[..., 1] * inv_z + self.cy
        return np.stack([u, v], axis=-1)

    def project(self, p_world: ArrayLike, T_world_camera: Pose) -> np.ndarray:
        """Pixel coordinates (..., 2) [px] of world points (..., 3) [m] seen from a camera pose."""
        return self.project_camera(world_to_camera(p_world, T_world_camera))

    def ray_camera(self, uv: ArrayLike) -> np.ndarray:
        """Unit directions (..., 3) in the camera frame of the rays through pixels (..., 2)."""
        q = np.asarray(uv, dtype=float)
        d = np.stack(
            [
                (q[..., 0] - self.cx) / self.fx,
                (q[..., 1] - self.cy) / self.fy,
                np.ones(q.shape[:-1]),
            ],
            axis=-1,
        )
        return d / np.linalg.norm(d, axis=-1, keepdims=True)

    def backproject(self, uv: ArrayLike, T_world_camera: Pose) -> np.ndarray:
        """Unit directions (..., 3) in the world of the rays through pixels (..., 2).

        Every ray starts at the camera centre, the translation of ``T_world_camera``.
        """
        R, _ = pose_rt(T_world_camera)
        return self.ray_camera(uv) @ R.T

    def sphere_centre(self, uv: ArrayLike, radius: float, *, iterations: int = 6) -> np.ndarray:
        """Pixel (2,) [px] of the centre of a sphere from the centroid ``uv`` [px] of its image
        and its apparent radius ``sqrt(area / pi)`` [px] (`sphere_fit`).

        A sphere seen off-axis images as an ellipse stretched away from the principal point, its
        centroid further out than the sphere centre's projection (by 2.2 px for a 0.10 m ball at
        0.5 m, 10 degrees off-axis).
        """
        return self.sphere_fit(uv, radius, iterations=iterations)[0]

    def sphere_fit(
        self, uv: ArrayLike, radius: float, *, iterations: int = 6
    ) -> tuple[np.ndarray, float]:
        """(pixel (2,) [px] of the sphere's centre, angular radius [rad] of the sphere) from the
        centroid ``uv`` [px] and the apparent radius ``sqrt(area / pi)`` [px] of its image.

        Solves for the angle off-axis and the angular radius of the tangent cone that give the
        measured centroid and area; a sphere of radius R at distance d has sin(alpha) = R / d.
        """
        u, v = np.asarray(uv, dtype=float)
        m = np.array([(u - self.cx) / self.fx, (v - self.cy) / self.fy])
        rho = float(np.hypot(*m))
        alpha = math.atan(max(radius, 0.0) / self.fx)
        if rho < 1e-12 or radius <= 0:
            return np.array([u, v]), alpha
        area = math.pi * (radius / self.fx) ** 2  # in normalized image units
        theta = math.atan(rho)
        for _ in range(iterations):
            centre, semi_major, semi_minor = _sphere_image(theta, alpha)
            theta = math.atan(math.tan(theta) + rho - centre)
            alpha *= math.sqrt(area / (math.pi * semi_major * semi_minor))
        centre_m = m * (math.tan(theta) / rho)
        return np.array([self.fx * centre_m[0] + self.cx, self.fy * centre_m[1] + self.cy]), alpha

    def in_image(self, uv: ArrayLike, *, margin: float = 0.0) -> np.ndarray:
        """Whether pixel coordinates (..., 2) fall inside the image, ``margin`` [px] from its edges.

        NaN coordinates (points behind the camera) are outside.
        """
        q = np.asarray(uv, dtype=float)
        lo = margin - 0.5
        return (
            (q[..., 0] >= lo)
            & (q[..., 0] <= self.width - 0.5 - margin)
            & (q[..., 1] >= lo)
            & (q[..., 1] <= self.height - 0.5 - margin)
        )


def _sphere_image(theta: float, alpha: float) -> tuple[float, float, float]:
    """Ellipse imaged on the plane z = 1 by a sphere whose centre is ``theta`` [rad] off the
    optical axis and whose angular radius is ``alpha`` [rad]: distance of the ellipse centre from
    the principal point, semi-major and semi-minor axes (normalized image units)."""
    denominator = math.cos(2 * theta) + math.cos(2 * alpha)
    centre = math.sin(2 * theta) / denominator
    semi_major = math.sin(2 * alpha) / denominator
    # the cone (p . a)^2 = cos^2(alpha) |p|^2 with a = (sin theta, 0, cos theta), cut at x = centre
    reach = (centre * math.sin(theta) + math.cos(theta)) / math.cos(alpha)
    semi_minor = math.sqrt(max(reach**2 - centre**2 - 1.0, 0.0))
    return centre, semi_major, semi_minor


def world_to_camera(p_world: ArrayLike, T_world_camera: Pose) -> np.ndarray:
    """Points (..., 3) expressed in the camera frame [m], from world points [m]."""
    R, t = pose_rt(T_world_camera)
    return (np.asarray(p_world, dtype=float) - t) @ R
