"""Shapes of tracked targets: which blobs are plausible, and which image point stereo pairs.

A target's shape tells the tracker how to judge a blob (its fill: its area over the area of the
shape's hull around it) and tells the estimator which pixel to triangulate and how large the
target is at a distance (the stereo size check against occlusions):

- `RoundShape`, a ball: the hull is the blob's enclosing circle; the pixel is the projection of
  the sphere's centre (`CameraModel.sphere_centre`), the size its radius; a ball the robot's
  own body cuts is measured by the disc fitted to its free limb (`fit_limb`).
- `BarShape`, a handle bar: the hull is the blob's smallest rotated rectangle; the pixel is the
  centroid (the bar's visible middle, see `locoman.perception.target`), the size the radius of
  the disc of the same area.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

import cv2
import numpy as np

from locoman.errors import InvalidInput
from locoman.perception.camera import CameraModel
from locoman.perception.limb import CutBlob, fit_limb


@dataclass(frozen=True)
class TargetShape(ABC):
    """How a target images.

    Attributes:
        min_fill: smallest blob fill (area over the area of the shape's hull) of the target.
    """

    min_fill: float = 0.8

    def __post_init__(self) -> None:
        if not 0 < self.min_fill <= 1:
            raise InvalidInput(f"tracker min_fill must be in (0, 1], got {self.min_fill}")

    @abstractmethod
    def fill(self, xs: np.ndarray, ys: np.ndarray) -> float:
        """Area of the blob of pixels (columns ``xs``, rows ``ys``) [px] over its hull's."""

    @abstractmethod
    def image_point(self, camera: CameraModel, uv: np.ndarray, radius: float) -> np.ndarray:
        """Pixel (2,) [px] to triangulate, from the blob's centroid ``uv`` [px] and apparent
        radius ``sqrt(area / pi)`` [px]."""

    @abstractmethod
    def size(self, camera: CameraModel, uv: np.ndarray, radius: float, distance: float) -> float:
        """Size [m] of the target that a blob at ``uv`` of apparent radius ``radius`` [px]
        implies at ``distance`` [m] from the camera."""

    def whole(self, blob: CutBlob) -> tuple[tuple[float, float], float] | None:
        """The whole target's centroid (u, v) [px] and apparent radius [px] from a ``blob``
        that borders an occluder, or None when the blob cannot tell them (the default: an
        occluded target is not measured)."""
        del blob
        return None


@dataclass(frozen=True)
class RoundShape(TargetShape):
    """A ball. A whole ball fills 0.86 (7 px radius) to 0.97 (60 px) of its enclosing circle
    on MuJoCo renders; clutter strands, a collapsed window or a ball partly hidden (by a hand,
    a table edge) less."""

    def fill(self, xs: np.ndarray, ys: np.ndarray) -> float:
        _, enclosing = cv2.minEnclosingCircle(np.column_stack([xs, ys]).astype(np.float32))
        return xs.size / (math.pi * max(enclosing + 0.5, 1.0) ** 2)

    def image_point(self, camera: CameraModel, uv: np.ndarray, radius: float) -> np.ndarray:
        return camera.sphere_centre(uv, radius)

    def size(self, camera: CameraModel, uv: np.ndarray, radius: float, distance: float) -> float:
        return distance * math.sin(camera.sphere_fit(uv, radius)[1])

    def whole(self, blob: CutBlob) -> tuple[tuple[float, float], float] | None:
        """The disc fitted to the limb the occluder leaves free (`fit_limb`)."""
        return fit_limb(blob, self.min_fill)


@dataclass(frozen=True)
class BarShape(TargetShape):
    """A bar (a capsule seen from any side: a rounded rectangle). The door's handle on MuJoCo
    renders at 0.5 to 2.5 m fills 0.71 to 0.93 of its smallest rotated rectangle (less than 1:
    the rounded ends and the pixel grid's staircase on a 6 x 10 px blob); a ragged strand of
    clutter fills less."""

    min_fill: float = 0.65

    def fill(self, xs: np.ndarray, ys: np.ndarray) -> float:
        (_, _), (w, h), _ = cv2.minAreaRect(np.column_stack([xs, ys]).astype(np.float32))
        return xs.size / max((w + 1.0) * (h + 1.0), 1.0)

    def image_point(self, camera: CameraModel, uv: np.ndarray, radius: float) -> np.ndarray:
        del camera, radius
        return uv

    def size(self, camera: CameraModel, uv: np.ndarray, radius: float, distance: float) -> float:
        del uv
        return distance * radius / camera.fx
