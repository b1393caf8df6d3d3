"""The quintic smooth step: a 0-to-1 profile with zero velocity and acceleration at both ends."""

from __future__ import annotations


def smooth_step(x: float) -> tuple[float, float, float]:
    """``(s, ds/dx, d2s/dx2)`` of ``s = 10 x^3 - 15 x^4 + 6 x^5`` on [0, 1], held at 0 before
    and at 1 after: a task ramped in, or a point moved, with it starts and stops without a jerk
    in its rate."""
    if x <= 0.0:
        return 0.0, 0.0, 0.0
    if x >= 1.0:
        return 1.0, 0.0, 0.0
    w = x * (1.0 - x)
    return x * x * x * (10.0 + x * (-15.0 + 6.0 * x)), 30.0 * w * w, 60.0 * w * (1.0 - 2.0 * x)
