"""An estimate conditioned on the known height of its target: a ball resting on the ground.

Stereo measures depth along the cameras' line of sight far worse than across it (at 1 m, a
3 mm depth sigma against 0.5 mm across, on JVRC-1's 6 cm baseline), and a filtered estimate
keeps that shape: its error lies along the view ray. When the target's height is known (the
centre of a ball on the ground is one radius up), the Gaussian estimate conditioned on that
height moves the whole estimate along its covariance's long axis, so the known height corrects
the depth error, not only the height.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def at_height(position: ArrayLike, covariance: ArrayLike, height: float) -> np.ndarray:
    """The mean of the Gaussian (``position`` (3,) [m], ``covariance`` (3, 3) [m^2]) given
    that its z is ``height`` [m]: ``p - P[:, 2] / P[2, 2] (p_z - height)``; with no variance in
    z (an exact estimate) the position itself."""
    p = np.asarray(position, dtype=float)
    P = np.asarray(covariance, dtype=float)
    if not P[2, 2] > 0:
        return p.copy()
    return p - P[:, 2] / P[2, 2] * (p[2] - height)
