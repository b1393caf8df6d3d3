"""A ball's disc from the part of its outline that no occluder touches.

A ball the robot's own body cuts (a foot in front of its lower edge, a hand over its top)
images as a disc with a bite out of it: its centroid and ``sqrt(area / pi)`` are biased toward
the uncut side and small. The outline the occluder leaves alone is still the ball's limb, a
circle: a circle fitted to it (least squares, algebraic: Kasa's fit) gives the disc's centre and
radius whatever the bite. It is trusted only when the free limb covers more than half a turn
about the fitted centre (a shorter arc leaves the centre undetermined along its axis) and the
fitted disc is the blob plus the occluder's pixels (every pixel of it either the target's or the
occluder's, within the round shape's own ``min_fill``): else something else bit the blob.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class CutBlob:
    """A blob that borders an occluder: its pixels (columns ``px``, rows ``py``) [px], the share
    of each that the target covers (``coverage``, in (0, 1]) and whether each is on its edge
    (``edge``: not interior), with the occluder's pixels (``occluder``, (H, W) bool) and those
    within 2 px of them (``near``)."""

    px: np.ndarray
    py: np.ndarray
    coverage: np.ndarray
    edge: np.ndarray
    near: np.ndarray
    occluder: np.ndarray


def fit_limb(blob: CutBlob, min_fill: float) -> tuple[tuple[float, float], float] | None:
    """The disc ((u, v) centre [px], radius [px]) of ``blob`` fitted to its edge pixels outside
    ``near``, or None when it is not trusted (see the module). The centre is the circle fitted
    to the edge pixels (those more than 1 px off the median outline, the rims of holes in the
    blob, left out of a second fit); the radius that of the disc of the blob's covered area plus
    the occluder's pixels in the fitted circle (its outline at the mean of the edge pixels'
    distances from the centre, each moved out by its coverage less a half), as an unoccluded
    blob's (``sqrt(area / pi)``)."""
    px, py, coverage, occluder = blob.px, blob.py, blob.coverage, blob.occluder
    free = blob.edge & ~blob.near[py, px]
    u, v, share = px[free].astype(float), py[free].astype(float), coverage[free]
    for _ in range(2):  # the second fit without the edges of holes (a highlight) inside
        if u.size < 8:
            return None
        design = np.column_stack([u, v, np.ones_like(u)])
        (a, b, _), *_ = np.linalg.lstsq(design, -(u**2 + v**2), rcond=None)
        cu, cv = -a / 2.0, -b / 2.0
        outline = np.hypot(u - cu, v - cv) + share - 0.5
        on_limb = np.abs(outline - np.median(outline)) <= 1.0
        u, v, share = u[on_limb], v[on_limb], share[on_limb]
    limb = float(np.mean(np.hypot(u - cu, v - cv) + share - 0.5))
    if limb <= 0 or _arc(u - cu, v - cv) <= math.pi:
        return None
    covered, hidden = _disc_cover(cu, cv, limb, px, py, occluder)
    if covered < min_fill:
        return None
    return (float(cu), float(cv)), math.sqrt((float(coverage.sum()) + hidden) / math.pi)


def _arc(du: np.ndarray, dv: np.ndarray) -> float:
    """[rad] the turn that points at offsets (du, dv) [px] from a centre cover: a full turn less
    the widest gap between consecutive bearings."""
    bearings = np.sort(np.arctan2(dv, du))
    gaps = np.diff(np.concatenate([bearings, bearings[:1] + math.tau]))
    return math.tau - float(gaps.max())


def _disc_cover(
    cu: float, cv: float, radius: float, xs: np.ndarray, ys: np.ndarray, occluder: np.ndarray
) -> tuple[float, int]:
    """For the disc (centre (cu, cv), ``radius``) [px]: the share of the image's pixels in it
    that are the blob's (columns ``xs``, rows ``ys``) or the ``occluder``'s (H, W) bool, and how
    many are the occluder's alone."""
    height, width = occluder.shape
    x0, y0 = max(math.floor(cu - radius), 0), max(math.floor(cv - radius), 0)
    x1, y1 = min(math.ceil(cu + radius) + 1, width), min(math.ceil(cv + radius) + 1, height)
    if x1 <= x0 or y1 <= y0:
        return 0.0, 0
    rows, cols = np.mgrid[y0:y1, x0:x1]
    disc = (cols - cu) ** 2 + (rows - cv) ** 2 <= radius**2
    blob = np.zeros(disc.shape, dtype=bool)
    inside = (xs >= x0) & (xs < x1) & (ys >= y0) & (ys < y1)
    blob[ys[inside] - y0, xs[inside] - x0] = True
    hidden = occluder[y0:y1, x0:x1] & ~blob & disc
    total = int(disc.sum())
    share = float((blob | hidden)[disc].sum()) / total if total else 0.0
    return share, int(hidden.sum())
