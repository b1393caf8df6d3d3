"""An upper bound of how high a palm can reach with both soles on the ground."""

from __future__ import annotations

from itertools import pairwise

import numpy as np
import pinocchio as pin

from locoman.robots import SIDES, Robot


def _ancestors(model: pin.Model, joint: int) -> list[int]:
    """``joint`` and its ancestors up to the universe (0)."""
    chain = [joint]
    while chain[-1] != 0:
        chain.append(int(model.parents[chain[-1]]))
    return chain


def reach_height(robot: Robot, hand: str) -> float:
    """Length of the kinematic path from a sole centre on the ground to the palm point [m].

    Every link is rigid, so the palm point can rise at most that far above the ground (the
    whole path straight up); the smaller of the two soles' paths is returned.
    """
    model, data = robot.model, robot.data
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    palm = robot.frame_id(robot.palm_frame(hand))
    up = _ancestors(model, int(model.frames[palm].parentJoint))
    lengths = []
    for side in SIDES:
        sole = robot.frame_id(robot.sole_frame(side))
        down = _ancestors(model, int(model.frames[sole].parentJoint))
        common = next(j for j in down if j in up)
        joints = down[: down.index(common) + 1] + up[: up.index(common)][::-1]
        points = [data.oMf[sole].translation] + [data.oMi[j].translation for j in joints]
        points.append(data.oMf[palm].translation)
        lengths.append(float(sum(np.linalg.norm(b - a) for a, b in pairwise(points))))
    return min(lengths)
