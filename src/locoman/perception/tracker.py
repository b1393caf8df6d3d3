"""CAMShift tracking of a coloured target in one camera, with loss detection and re-acquisition.

Per frame: back-project the target's hue histogram (`ColorModel`), run ``cv2.CamShift`` from the
previous window, then refine the centre to sub-pixel accuracy from the blob of likely pixels
under the CAMShift ellipse (CAMShift's own centre is the centre of an integer window, biased by
half a pixel): the centroid of the blob's silhouette, its interior pixels weighing 1 and its edge
pixels the share of them that the target covers. The target is lost when that blob is too small
or does not fill its shape's hull (`TargetShape`: a round ball, an elongated bar; drift to
clutter, window collapse); while lost, every frame searches the whole image for the largest
plausible blob and re-acquires it.

A frame may come with an occluder mask: the pixels of known occluders, the robot's own arms,
hands and feet (`locoman.sim.StereoCameras.capture` renders them). Those pixels are never the
target, and a blob that borders them is `TrackStatus.OCCLUDED`: an occluder in front of the
target cuts its silhouette, which biases its centre and its size. Unless its shape recovers the
whole target from the blob (`TargetShape.whole`: a ball from the limb the occluder leaves free,
`locoman.perception.limb`): then it is tracked, at that disc's centre and radius. (Before, a
ball that rolled against the robot's foot, 0.1 to 0.2 of its radius cut by the toe in the
images, was never measured again, and the hand went 7.6 cm off: docs/reliability.md class 81.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

import cv2
import numpy as np

from locoman.errors import InvalidInput
from locoman.perception.color import ColorModel
from locoman.perception.limb import CutBlob
from locoman.perception.shape import RoundShape, TargetShape

Window = tuple[int, int, int, int]
"""An image rectangle (x, y, w, h) [px]: top-left corner, width and height."""


class TrackStatus(StrEnum):
    """What the tracker saw in a frame."""

    TRACKING = "tracking"
    """The whole target is in view; its centre is trustworthy."""
    TRUNCATED = "truncated"
    """The target touches the image border: still followed, but its visible centre is biased."""
    OCCLUDED = "occluded"
    """The target borders a known occluder (the robot's own body): followed, but its visible
    centre is biased."""
    LOST = "lost"
    """No plausible target in the image."""


@dataclass(frozen=True)
class TrackerParams:
    """Thresholds of the tracker.

    Attributes:
        threshold: back-projection level (0-255) above which a pixel belongs to a blob.
        min_area: smallest blob area [px^2] accepted as the target.
        max_iterations: CAMShift iterations per frame.
        epsilon: CAMShift convergence, window shift [px].
    """

    threshold: int = 64
    min_area: float = 12.0
    max_iterations: int = 10
    epsilon: float = 0.5

    def __post_init__(self) -> None:
        if not 0 < self.threshold < 255:
            raise InvalidInput(f"tracker threshold must be in (0, 255), got {self.threshold}")
        if self.min_area <= 0:
            raise InvalidInput(f"tracker min_area must be > 0 px^2, got {self.min_area}")


@dataclass(frozen=True)
class TrackResult:
    """The tracker's output for one frame.

    Attributes:
        status: tracking, truncated, occluded or lost.
        uv: centroid of the target in the image (u right, v down) [px] (a cut ball's: the
            whole disc's, `TargetShape.whole`); None when lost.
        radius: apparent radius, ``sqrt(area / pi)`` [px] (a cut ball's: the whole disc's);
            0 when lost.
        confidence: in [0, 1]: the blob's fill of its shape's hull (`TargetShape.fill`) times
            its mean back-projection / 255; 0 when lost.
        window: the CAMShift search window carried to the next frame; None when lost.
    """

    status: TrackStatus
    uv: tuple[float, float] | None = None
    radius: float = 0.0
    confidence: float = 0.0
    window: Window | None = None

    @property
    def found(self) -> bool:
        """Whether the whole target is in view and its centre may be used."""
        return self.status is TrackStatus.TRACKING


LOST = TrackResult(TrackStatus.LOST)


@dataclass(frozen=True, eq=False)
class _Occluders:
    pixels: np.ndarray  # (H, W) bool: the occluders' pixels
    near: np.ndarray  # (H, W) bool: those and the pixels within 2 px of them


@dataclass(frozen=True, eq=False)
class _Blob:
    xs: np.ndarray  # columns of its pixels in the image [px]
    ys: np.ndarray  # rows of its pixels in the image [px]
    fill: float  # area over the area of the shape's hull

    @property
    def area(self) -> float:
        """Number of pixels [px^2]."""
        return float(self.xs.size)


class CamShiftTracker:
    """Follows one target of a known colour and shape through a sequence of RGB images of one
    camera.

    Args:
        color: colour model of the target.
        shape: how the target images (a `RoundShape` when None).
        params: thresholds (defaults when None).
    """

    def __init__(
        self,
        color: ColorModel,
        *,
        shape: TargetShape | None = None,
        params: TrackerParams | None = None,
    ):
        self.color = color
        self.shape = shape if shape is not None else RoundShape()
        self.params = params if params is not None else TrackerParams()
        self._criteria = (
            cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT,
            self.params.max_iterations,
            self.params.epsilon,
        )
        self._window: Window | None = None

    @property
    def window(self) -> Window | None:
        """Current search window, None while the target is lost."""
        return self._window

    def reset(self) -> None:
        """Forget the target: the next frame searches the whole image."""
        self._window = None

    def update(self, image_rgb: np.ndarray, occluder: np.ndarray | None = None) -> TrackResult:
        """Track the target in the next RGB image (H, W, 3) uint8; ``occluder`` (H, W) bool
        marks the pixels of known occluders (None: there are none)."""
        image, prob, occluders = self._likelihood(image_rgb, occluder)
        result = LOST
        if self._window is not None:
            result = self._track(image, prob, self._window, occluders)
        if result.status is TrackStatus.LOST:
            window = self._acquire(prob)
            if window is not None:
                result = self._track(image, prob, window, occluders)
        self._window = result.window
        return result

    def candidates(
        self, image_rgb: np.ndarray, occluder: np.ndarray | None = None
    ) -> list[TrackResult]:
        """Every plausible blob of the target's colour and shape in the image, largest first,
        as the track result it would give (the window is left as it is; `lock` takes one)."""
        image, prob, occluders = self._likelihood(image_rgb, occluder)
        blobs = sorted(self._blobs(prob, (0, 0)), key=lambda b: -b.area)
        return [self._result(image, prob, blob, occluders) for blob in blobs]

    def lock(self, result: TrackResult) -> None:
        """Follow the blob of ``result`` (one of `candidates`) from the next frame on."""
        self._window = result.window

    def _likelihood(
        self, image_rgb: np.ndarray, occluder: np.ndarray | None
    ) -> tuple[np.ndarray, np.ndarray, _Occluders | None]:
        """The checked image, its target likelihood with the occluders' pixels at 0, and the
        occluders (None: no occluder mask)."""
        image = np.asarray(image_rgb)
        if image.ndim != 3 or image.shape[2] != 3:
            raise InvalidInput(f"tracker image must be RGB (H, W, 3), got shape {image.shape}")
        prob = self.color.back_project(image)
        if occluder is None:
            return image, prob, None
        mask = np.asarray(occluder, dtype=bool)
        if mask.shape != image.shape[:2]:
            raise InvalidInput(
                f"occluder mask must be {image.shape[:2]} like its image, got {mask.shape}"
            )
        prob[mask] = 0
        near = cv2.dilate(mask.astype(np.uint8), _SQUARE, iterations=2) > 0
        return image, prob, _Occluders(mask, near)

    def _track(
        self, image: np.ndarray, prob: np.ndarray, window: Window, occluders: _Occluders | None
    ) -> TrackResult:
        """CAMShift from ``window``, then the sub-pixel centroid of the blob it converged on."""
        x, y, w, h = window
        if w < 1 or h < 1 or not prob[y : y + h, x : x + w].any():
            return LOST
        (cu, cv), (ew, eh), _ = cv2.CamShift(prob, window, self._criteria)[0]
        half = max(ew, eh, 2.0) + 4.0  # twice the ellipse's box, with a margin
        blob = self._blob_near(prob, (cu, cv), half)
        return LOST if blob is None else self._result(image, prob, blob, occluders)

    def _blob_near(
        self, prob: np.ndarray, centre: tuple[float, float], half: float
    ) -> _Blob | None:
        """The largest plausible blob in the square of half side ``half`` [px] around ``centre``."""
        height, width = prob.shape
        x0, y0 = max(math.floor(centre[0] - half), 0), max(math.floor(centre[1] - half), 0)
        x1 = min(math.ceil(centre[0] + half) + 1, width)
        y1 = min(math.ceil(centre[1] + half) + 1, height)
        if x1 <= x0 or y1 <= y0:
            return None
        blobs = self._blobs(prob[y0:y1, x0:x1], (x0, y0))
        return max(blobs, key=lambda b: b.area) if blobs else None

    def _acquire(self, prob: np.ndarray) -> Window | None:
        """Global search: window around the largest plausible blob in the whole image."""
        blobs = self._blobs(prob, (0, 0))
        if not blobs:
            return None
        best = max(blobs, key=lambda b: b.area)
        return _bounding_window(best.xs, best.ys)

    def _blobs(self, prob: np.ndarray, origin: tuple[int, int]) -> list[_Blob]:
        """Blobs of ``prob >= threshold`` that are large enough and fill their shape's hull.

        Blobs are found after a morphological opening (speckle removed), then take back every
        likely pixel within 2 px of them, so that their centroid and area use the whole target.
        """
        above = (prob >= self.params.threshold).astype(np.uint8)
        core = cv2.morphologyEx(above, cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
        count, labels, stats, _ = cv2.connectedComponentsWithStats(core, connectivity=8)
        grow = np.ones((5, 5), np.uint8)
        blobs = []
        for label in range(1, count):
            if stats[label, cv2.CC_STAT_AREA] < self.params.min_area:
                continue
            x, y, w, h = (int(value) for value in stats[label, :4])
            box = (slice(max(y - 2, 0), y + h + 2), slice(max(x - 2, 0), x + w + 2))
            near = cv2.dilate((labels[box] == label).astype(np.uint8), grow) > 0
            ys, xs = np.nonzero(near & (above[box] > 0))
            x0, y0 = box[1].start, box[0].start
            xs, ys = xs + x0 + origin[0], ys + y0 + origin[1]
            fill = self.shape.fill(xs, ys)
            if fill >= self.shape.min_fill:
                blobs.append(_Blob(xs, ys, fill))
        return blobs

    def _result(
        self, image: np.ndarray, prob: np.ndarray, blob: _Blob, occluders: _Occluders | None
    ) -> TrackResult:
        """Track result of a blob: coverage-weighted centroid and radius, confidence, window;
        occluded when a pixel of it is within 2 px of an occluder, unless its shape recovers
        the whole target (`TargetShape.whole`: then its centroid and radius)."""
        xs, ys = blob.xs, blob.ys
        px, py, coverage, interior = self._coverage(image, blob)
        total = float(coverage.sum())
        height, width = prob.shape
        touches = xs.min() == 0 or ys.min() == 0 or xs.max() == width - 1 or ys.max() == height - 1
        status = TrackStatus.TRUNCATED if touches else TrackStatus.TRACKING
        uv = (float(coverage @ px / total), float(coverage @ py / total))
        radius = math.sqrt(total / math.pi)
        if occluders is not None and occluders.near[ys, xs].any():
            whole = None  # a blob at the image's border is cut by it as well: not recovered
            if status is TrackStatus.TRACKING:
                cut = CutBlob(px, py, coverage, ~interior, occluders.near, occluders.pixels)
                whole = self.shape.whole(cut)
            if whole is None:
                status = TrackStatus.OCCLUDED
            else:
                uv, radius = whole
        return TrackResult(
            status=status,
            uv=uv,
            radius=radius,
            confidence=float(min(blob.fill, 1.0) * prob[ys, xs].mean() / 255.0),
            window=_bounding_window(xs, ys),
        )

    def _coverage(
        self, image: np.ndarray, blob: _Blob
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Pixels (columns, rows) [px] of the blob and of its one-pixel ring, with the share of
        each that the target covers, in [0, 1], and whether each is interior.

        Interior pixels (the blob eroded by one pixel) are covered. An edge pixel mixes the
        target with the background; against a background of low chroma (max - min of RGB) its
        chroma is that of the target times the coverage, so the coverage is its chroma over the
        largest chroma of the interior within 2 px (the limb turned away from the light is
        darker, so the reference is local). Ring pixels whose hue is not the target's, even
        unmasked, are left out. A blob without interior is taken as it is.
        """
        height, width = image.shape[:2]
        x0, y0 = max(int(blob.xs.min()) - 2, 0), max(int(blob.ys.min()) - 2, 0)
        x1, y1 = min(int(blob.xs.max()) + 3, width), min(int(blob.ys.max()) + 3, height)
        mask = np.zeros((y1 - y0, x1 - x0), np.uint8)
        mask[blob.ys - y0, blob.xs - x0] = 1
        inner = cv2.erode(mask, _CROSS, borderType=cv2.BORDER_REPLICATE) > 0
        if not inner.any():
            return blob.xs, blob.ys, np.ones(blob.xs.size), np.zeros(blob.xs.size, bool)
        patch = image[y0:y1, x0:x1].astype(np.int16)
        chroma = (patch.max(axis=2) - patch.min(axis=2)).astype(np.float32)
        reference = cv2.dilate(np.where(inner, chroma, 0.0).astype(np.float32), np.ones((5, 5)))
        edge = (cv2.dilate(mask, _SQUARE) > 0) & ~inner
        edge &= self.color.back_project(image[y0:y1, x0:x1], masked=False) > 0
        share = np.divide(chroma, reference, out=np.zeros_like(chroma), where=reference > 0)
        coverage = np.where(inner, 1.0, np.where(edge, np.clip(share, 0.0, 1.0), 0.0))
        ys, xs = np.nonzero(coverage)
        return xs + x0, ys + y0, coverage[ys, xs], inner[ys, xs]


_CROSS = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))
_SQUARE = np.ones((3, 3), np.uint8)


def _bounding_window(xs: np.ndarray, ys: np.ndarray) -> Window:
    """Smallest window holding the pixels (xs, ys)."""
    return (int(xs.min()), int(ys.min()), int(np.ptp(xs)) + 1, int(np.ptp(ys)) + 1)
