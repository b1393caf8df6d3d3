"""Where a run starts: standing at the origin, the CoM over the feet at the walking height
(`ready`), turned by the start yaw (`turned`, within `START_YAW`)."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from locoman.control.standing import standing_configuration
from locoman.errors import InvalidInput
from locoman.robots import SIDES, Robot
from locoman.scenarios.recorder import Recorder

START_YAW = (-math.pi, math.pi)
"""[rad] the range of the robot's start heading (`run`'s ``start_yaw``)."""


def check_start_yaw(start_yaw: float, largest: float = math.pi, scenario: str = "") -> float:
    """``start_yaw`` [rad] as a float; InvalidInput outside `START_YAW` or beyond
    ``largest`` [rad] either way (the ``scenario``'s measured range)."""
    lo, hi = START_YAW
    value = float(start_yaw)
    if not lo <= value <= hi:
        raise InvalidInput(
            f"start yaw must be in [-pi, pi] rad ([{lo:.4f}, {hi:.4f}]), got {start_yaw!r}"
        )
    if abs(value) > largest:
        raise InvalidInput(
            f"the {scenario} scenario's start yaw must be in [-{largest:g}, {largest:g}] rad "
            f"(the range it is measured to work over, docs/reliability.md), got {start_yaw!r}"
        )
    return value


def turned(q: np.ndarray, yaw: float) -> np.ndarray:
    """(nq,) ``q`` with its floating base turned by ``yaw`` [rad] about the world's z axis."""
    if yaw == 0.0:
        return q
    out = np.array(q, dtype=float)
    R = pin.rpy.rpyToMatrix(0.0, 0.0, yaw)
    base = pin.XYZQUATToSE3(out[:7])
    out[:7] = pin.SE3ToXYZQUAT(pin.SE3(R, np.zeros(3)) * base)
    return out


def ready(robot: Robot, walk_height: float) -> np.ndarray:
    """(nq,) the standing configuration a run's walk starts from: the CoM over the midpoint
    of the feet at half-sitting, at ``walk_height`` [m]."""
    q_half = robot.half_sitting()
    feet = [Recorder(robot).sole_pose(q_half, side) for side in SIDES]
    middle = np.mean([[f.x, f.y] for f in feet], axis=0)
    try:
        return standing_configuration(
            robot, q_half, com=np.array([middle[0], middle[1], walk_height])
        )
    except InvalidInput as e:
        raise InvalidInput(f"walk_height {walk_height} m: {e}") from e
