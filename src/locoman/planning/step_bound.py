"""How few steps the step limits allow between two stances: a lower bound for plan reports.

A stance is the midpoint and mean heading of the last two footprints. One step replaces the
older of them, so the stance moves by half the sum of two consecutive relative steps: its
heading by at most ``(dyaw_hi - dyaw_lo) / 2`` (the feet alternate sides, and each side's dyaw
range is the mirror of the other), its midpoint by at most ``max |d_j + R(theta) d_j+1| / 2``
over the limits. The fewest steps are at least the turn and the distance so divided.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from locoman.geometry import wrap_angle
from locoman.robots import StepLimits


@lru_cache(maxsize=8)
def stance_rates(limits: StepLimits) -> tuple[float, float]:
    """``(stride, turn)``: the most a stance can move in one step [m] and turn [rad]."""
    theta = np.linspace(limits.dyaw[0], limits.dyaw[1], 181)
    c, s = np.cos(theta), np.sin(theta)
    best = 0.0
    for a in limits.dx:  # the norm is convex in the steps: its maximum is at the box corners
        for b in limits.dy:
            for dx in limits.dx:
                for dy in limits.dy:
                    x = a + c * dx + s * dy  # left step (a, b), then right step (dx, -dy)
                    y = b + s * dx - c * dy
                    best = max(best, float(np.max(np.hypot(x, y))))
    return best / 2, (limits.dyaw[1] - limits.dyaw[0]) / 2


def fewest_steps(start: np.ndarray, final: np.ndarray, limits: StepLimits) -> int:
    """Lower bound of the steps that take stance ``start`` to ``final`` (x, y, yaw)."""
    stride, turn = stance_rates(limits)
    distance = math.hypot(float(final[0] - start[0]), float(final[1] - start[1]))
    rotation = abs(wrap_angle(float(final[2] - start[2])))
    return max(math.ceil(distance / stride - 1e-9), math.ceil(rotation / turn - 1e-9))
