"""Target models: what the camera pipeline looks for, and where the object is from what it sees.

A `TargetModel` is a colour (`ColorModel`, per target), a shape (`TargetShape`: round ball or
elongated bar) and the fixed offset [m] from the object's reported position to the point whose
image the pipeline triangulates. The estimate is of the object's position (the point the scenario's
grasp point is computed from): the triangulated point less the offset.

- `BALL`: the orange ball (`BALL_HUE`), round, its centre (no offset).
- A door's handle (`DoorScenario.camera_target`): the green bar (`HANDLE_HUE`), elongated; the
  door reports its leaf's origin on the hinge axis at the ground, and the pipeline measures the
  middle of the bar's visible part (`Door.handle_centre`), a fixed offset from the hinge origin
  while the door is closed.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from locoman.errors import InvalidInput
from locoman.perception.color import BALL_HUE, ColorModel
from locoman.perception.shape import RoundShape, TargetShape
from locoman.perception.synthetic import SyntheticScene


@dataclass(frozen=True, eq=False)
class TargetModel:
    """What the camera pipeline tracks.

    Attributes:
        color: the target's colour model.
        shape: how the target images (`RoundShape`, `BarShape`).
        offset: (3,) world vector [m] from the object's reported position to the point the
            pipeline triangulates.
        max_size_mismatch: largest difference [px] between the apparent sizes of the target
            that the two images imply at the same distance (`CameraEstimator.size_mismatch`).
        scene: the synthetic scene (`SyntheticScene`) of the object at a position [m], for a
            simulator that renders nothing (None: a ball on a tiled floor, `ball_on_ground`).
        size: (lo, hi) the sizes [m] (`TargetShape.size`) the target may image at; a stereo
            pair of blobs implying another is something else of its colour (None: any size).
    """

    color: ColorModel
    shape: TargetShape = field(default_factory=RoundShape)
    offset: np.ndarray = field(default_factory=lambda: np.zeros(3))
    max_size_mismatch: float = 0.1
    scene: Callable[[np.ndarray], SyntheticScene] | None = None
    size: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if self.size is not None and not 0 < self.size[0] <= self.size[1]:
            raise InvalidInput(f"target size range must be 0 < lo <= hi [m], got {self.size}")
        offset = np.asarray(self.offset, dtype=float)
        if offset.shape != (3,) or not np.all(np.isfinite(offset)):
            raise InvalidInput(f"target offset must be 3 finite numbers [m], got {offset.shape}")
        if not self.max_size_mismatch > 0:
            raise InvalidInput(
                f"target max_size_mismatch must be > 0 px, got {self.max_size_mismatch}"
            )
        object.__setattr__(self, "offset", offset)

    def seen_point(self, position: ArrayLike) -> np.ndarray:
        """(3,) the point the pipeline triangulates for the object at ``position`` [m]."""
        return np.asarray(position, dtype=float) + self.offset

    def fits(self, size: float) -> bool:
        """Whether a blob pair implying a target of ``size`` [m] may be this target."""
        return self.size is None or self.size[0] <= size <= self.size[1]


BALL = TargetModel(ColorModel.from_hsv_range(BALL_HUE))
"""The orange ball of the scenarios: round, its centre measured, of any size."""

BALL_SIZE_TOLERANCE = 0.2
"""Relative error of a whole ball's radius measured by stereo (`RoundShape.size`): within 3 %
on MuJoCo renders and synthetic images from 0.5 to 3 m, dim or bright (tests/perception)."""


def ball(radius: float) -> TargetModel:
    """The orange ball `BALL` of ``radius`` [m], sizes beyond `BALL_SIZE_TOLERANCE` refused."""
    if not radius > 0:
        raise InvalidInput(f"ball radius must be > 0 m, got {radius}")
    lo, hi = (1.0 - BALL_SIZE_TOLERANCE) * radius, (1.0 + BALL_SIZE_TOLERANCE) * radius
    return TargetModel(BALL.color, size=(lo, hi))
