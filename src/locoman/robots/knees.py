"""The knees of a humanoid, found from its legs' geometry, and joint limits that keep them bent.

A leg's knee is its joint nearest the middle of the leg (hip to ankle, at the configuration
given); it bends toward its wider limit. A straight knee is a singular leg: the joint rates
that hold a sole while the pelvis moves along the leg grow as the knee straightens (docs/
reliability.md, class 24).
"""

from __future__ import annotations

import numpy as np

from locoman.robots.description import SIDES
from locoman.robots.robot import Robot


def knee_joints(robot: Robot, q: np.ndarray) -> dict[str, tuple[str, float]]:
    """By side: the knee joint's name and its bend's sign (+1: toward the upper limit), the
    legs' geometry read at ``q`` (nq,) (runs `Robot.forward`)."""
    robot.forward(q)
    knees = {}
    for side in SIDES:
        leg = robot.description.groups[f"{side}_leg"]
        z = {j: robot.data.oMi[robot.joint_id(j)].translation[2] for j in leg}
        middle = 0.5 * (z[leg[0]] + z[leg[-1]])
        knee = min(leg, key=lambda j: abs(z[j] - middle))
        i = robot.q_index(knee) - 7
        knees[side] = knee, 1.0 if robot.upper_limits[i] >= -robot.lower_limits[i] else -1.0
    return knees


def bent_knee_limits(
    robot: Robot, lower: np.ndarray, upper: np.ndarray, bend: float, start: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Joint limits ``lower``, ``upper`` (nq - 7,) [rad] with each knee kept at least ``bend``
    [rad] bent, the ``start`` posture (nq,) left inside (a start bent less keeps its bend)."""
    lower, upper = np.array(lower, dtype=float), np.array(upper, dtype=float)
    for knee, sign in knee_joints(robot, start).values():
        i = robot.q_index(knee) - 7
        if sign > 0:
            lower[i] = min(max(lower[i], bend), start[i + 7])
        else:
            upper[i] = max(min(upper[i], -bend), start[i + 7])
    return lower, upper
