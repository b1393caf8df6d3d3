"""A standing configuration with the CoM at a given point: the posture a walk starts from.

The pattern generator starts with the CoM still above the midpoint of the feet at the height
``zc``; the robot must start there too, or the CoM task begins with an error (half-sitting has
its CoM 2 cm behind the feet's midpoint, 0.86 m high). Solved by Gauss-Newton on the
controller's own stack (full steps: each level asks for ``J dq = -e``): soles where they are and
CoM at the point, then the waist upright with its heading, then the upper body's joints as they
are; the legs follow. Iterates until the step is below ``tolerance``.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from locoman.control.controller import upper_body_rows
from locoman.control.projected import ProjectedLaw
from locoman.control.stack import StackLevel, StackTask
from locoman.control.state import robot_state
from locoman.errors import InvalidInput
from locoman.geometry import yaw_rotation
from locoman.robots import SIDES, Robot
from locoman.tasks.com import ComTask
from locoman.tasks.frame_pose import FramePoseTask
from locoman.tasks.posture import PostureTask


def standing_configuration(
    robot: Robot,
    q: np.ndarray,
    *,
    com: np.ndarray,
    tolerance: float = 1e-10,
    max_iterations: int = 100,
) -> np.ndarray:
    """``q`` (nq,) moved so that its CoM is at ``com`` (3,) [m], the soles unmoved, the waist
    upright; raises `InvalidInput` if that is out of reach or leaves the joint limits."""
    robot.forward(q)
    soles = [_held(robot, robot.sole_frame(side)) for side in SIDES]
    waist = _held(robot, robot.joint_names[0])
    R = waist.rotation
    waist.set_target(pin.SE3(yaw_rotation(math.atan2(R[1, 0], R[0, 0])), waist.position))
    upper = upper_body_rows(robot)
    levels = [
        StackLevel(
            "feet_com", [StackTask(task, gain=1.0) for task in (*soles, ComTask(target=com))]
        ),
        StackLevel("waist", [StackTask(waist, gain=1.0, rows=np.arange(3, 6))]),
        StackLevel("posture", [StackTask(PostureTask(robot, reference=q), gain=1.0, rows=upper)]),
    ]
    law = ProjectedLaw(damping=1e-6)
    for _ in range(max_iterations):
        state = robot_state(robot, q)
        dq = law.solve([level.rows(state, _STILL) for level in levels], q)
        q = robot.integrate(q, dq)
        if float(np.max(np.abs(dq))) < tolerance:
            break
    else:
        raise InvalidInput(f"no standing posture with the CoM at {np.round(com, 3).tolist()}")
    if np.any(q[7:] < robot.lower_limits) or np.any(q[7:] > robot.upper_limits):
        raise InvalidInput(
            f"standing with the CoM at {np.round(com, 3).tolist()} leaves the joint limits"
        )
    return q


_STILL = np.zeros(0)  # the previous step, unused: every task is fully active


def _held(robot: Robot, frame: str) -> FramePoseTask:
    """A task holding ``frame`` at its pose in ``robot.data``."""
    task = FramePoseTask(robot, frame)
    task.set_target(robot.data.oMf[task.frame_id].copy())
    return task
