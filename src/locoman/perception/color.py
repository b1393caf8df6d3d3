"""Colour model of a target: a hue histogram with saturation and value masks.

Hues are OpenCV's: 0-180 for 0-360 degrees. Pixels too grey (saturation below ``s_min``) or too
dark (value below ``v_min``) carry no reliable hue and never vote for the target.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np

from locoman.errors import InvalidInput

HUE_RANGE = 180
"""OpenCV's hue scale for 8-bit images: 0..179 for 0..358 degrees."""

V_MIN = 25
"""Default lowest value (0-255) of a target pixel. The limb of a ball turned away from the light
is dark but still saturated: with 50, MuJoCo renders lose it on the side of the ball facing the
image centre (MuJoCo's headlight shines along the optical axis), which pushes both centroids
outwards and measured near balls too close (-0.18 px of disparity at 0.5 m; -0.04 px with 25)."""

BALL_HUE = (4, 12)
"""OpenCV hue interval of the orange ball of the scenarios (8 to 25 degrees). MuJoCo renders the
ball (RGB 1.0, 0.3, 0.0) at hues 7-12 whatever its shading, the table top and JVRC-1's orange
links at 14-17: a wider interval (up to 20) merges the ball with the robot's hand or the table it
lies on, and the blob is then refused as not round (the ball is lost although in view). The
synthetic ball (`synthetic.BALL_RGB`, the scenarios' orange) is at hue 9."""

HANDLE_HUE = (60, 75)
"""OpenCV hue interval of the door's green handle bar (120 to 150 degrees). MuJoCo renders the
bar (`Door.HANDLE_RGBA`, RGB 0.1, 0.8, 0.25) at hues 66-69; nothing else of the door scene is
green: JVRC-1's links are orange (14-17) and grey, the ball orange (7-12), the floor and the
leaf grey, the door posts brown below the saturation mask, the sky blue (about 105) and below
it too."""


@dataclass(frozen=True, eq=False)
class ColorModel:
    """Hue histogram of a target, back-projected on images to give a target likelihood map.

    Build it with `from_hsv_range` or `from_patch`.

    Attributes:
        histogram: (bins,) float32 weights in [0, 255], 255 for the most target-like hue.
        s_min: lowest saturation (0-255) of a pixel that may belong to the target.
        v_min: lowest value (0-255) of a pixel that may belong to the target.
    """

    histogram: np.ndarray = field(repr=False)
    s_min: int = 100
    v_min: int = V_MIN

    def __post_init__(self) -> None:
        h = np.asarray(self.histogram)
        if h.ndim != 1 or h.size < 2 or h.size > HUE_RANGE or not np.all(np.isfinite(h)):
            raise InvalidInput(f"hue histogram must be 1-D with 2 to 180 bins, got {h.shape}")
        if h.max() <= 0:
            raise InvalidInput("hue histogram is empty: no pixel of the target passed the masks")
        for name in ("s_min", "v_min"):
            if not 0 <= getattr(self, name) <= 255:
                raise InvalidInput(f"{name} must be in [0, 255], got {getattr(self, name)}")

    @property
    def bins(self) -> int:
        """Number of hue bins."""
        return int(np.asarray(self.histogram).size)

    @classmethod
    def from_hsv_range(
        cls,
        hue: tuple[int, int],
        *,
        s_min: int = 100,
        v_min: int = V_MIN,
        bins: int = HUE_RANGE,
    ) -> ColorModel:
        """A flat histogram over the hues ``lo`` to ``hi`` included (OpenCV hue, 0-179): the bins
        whose centre lies in [lo, hi + 1); with the default one bin per hue, exactly those hues.

        ``lo > hi`` wraps around red: (170, 20) holds hues 170-179 and 0-20.
        """
        lo, hi = hue
        if not (0 <= lo < HUE_RANGE and 0 <= hi < HUE_RANGE):
            raise InvalidInput(f"hue bounds must be in [0, 180), got {hue}")
        centres = (np.arange(bins) + 0.5) * HUE_RANGE / bins
        above, below = centres >= lo, centres < hi + 1
        inside = above & below if lo <= hi else above | below
        return cls(255.0 * inside.astype(np.float32), s_min=s_min, v_min=v_min)

    @classmethod
    def from_patch(
        cls, patch_rgb: np.ndarray, *, s_min: int = 100, v_min: int = V_MIN, bins: int = 36
    ) -> ColorModel:
        """The hue histogram of an RGB sample of the target (uint8, (h, w, 3)), masked pixels
        left out, scaled so that its highest bin is 255."""
        patch = np.asarray(patch_rgb)
        if patch.ndim != 3 or patch.shape[2] != 3 or patch.size == 0:
            raise InvalidInput(f"colour patch must be an RGB image (h, w, 3), got {patch.shape}")
        hsv = cv2.cvtColor(patch.astype(np.uint8), cv2.COLOR_RGB2HSV)
        mask = _mask(hsv, s_min, v_min)
        hist = cv2.calcHist([hsv], [0], mask, [bins], [0, HUE_RANGE]).ravel()
        if hist.max() > 0:
            hist = hist * (255.0 / hist.max())
        return cls(hist.astype(np.float32), s_min=s_min, v_min=v_min)

    def back_project(self, image_rgb: np.ndarray, *, masked: bool = True) -> np.ndarray:
        """Target likelihood (H, W) uint8 of an RGB image: histogram weight of each pixel's hue,
        0 where the saturation or value mask rejects the pixel (unless ``masked`` is False)."""
        hsv = cv2.cvtColor(np.asarray(image_rgb, dtype=np.uint8), cv2.COLOR_RGB2HSV)
        hist = np.asarray(self.histogram, dtype=np.float32).reshape(-1, 1)
        prob = cv2.calcBackProject([hsv], [0], hist, [0, HUE_RANGE], 1)
        if masked:
            prob[_mask(hsv, self.s_min, self.v_min) == 0] = 0
        return prob


def _mask(hsv: np.ndarray, s_min: int, v_min: int) -> np.ndarray:
    return cv2.inRange(hsv, (0, s_min, v_min), (HUE_RANGE, 255, 255))
