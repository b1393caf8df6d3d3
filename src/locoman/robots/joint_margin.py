"""Joint limits that keep chosen joints a margin inside the robot's (an arm holding a door).

A joint that sits on its limit cannot move toward it: an arm holding a welded handle on a limit
has no room left to follow the body that way (docs/reliability.md, class 75).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from locoman.errors import InvalidInput
from locoman.robots.robot import Robot


def limits_with_margin(
    robot: Robot,
    lower: np.ndarray,
    upper: np.ndarray,
    joints: Sequence[str],
    margin: float,
    start: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Joint limits ``lower``, ``upper`` (nq - 7,) [rad] with each of ``joints`` kept ``margin``
    [rad] inside the robot's limits, the ``start`` posture (nq,) left inside (a joint nearer its
    limit at the start may stay where it is, no nearer). A margin wider than half a joint's
    range keeps that joint at its range's middle or where it starts."""
    if not (np.isfinite(margin) and margin >= 0.0):
        raise InvalidInput(f"a joint margin must be a non-negative number of rad, got {margin!r}")
    lower, upper = np.array(lower, dtype=float), np.array(upper, dtype=float)
    for joint in joints:
        i = robot.q_index(joint) - 7
        lo, hi = robot.lower_limits[i], robot.upper_limits[i]
        inner = min(margin, 0.5 * (hi - lo))
        q = float(start[i + 7])
        lower[i] = max(lower[i], min(lo + inner, q))
        upper[i] = min(upper[i], max(hi - inner, q))
    return lower, upper
