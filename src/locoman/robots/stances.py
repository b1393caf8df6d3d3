"""The room the leg joints keep in the stances of a walk at the profile's limits.

A walk puts the legs in stances the half-sitting posture does not show: a long step bends the
rear ankle, a low walking CoM bends both, a wide step or the sway over one sole rolls them. A
joint that comes near its limit in such a stance is braked by the controller's limit damper
(`HqpLaw`: ``v >= k (q_min - q)``, k = 5/s) while a sole task needs it: the levels above the
posture then cannot all be met, the upper body's rates jump (G1: 0.46 rad/s in one tick) and
the multibody ZMP with them (21 cm). `stance_margin` solves a stance by inverse kinematics
(both soles flat where it puts them, the base upright along their mean heading, the CoM at the
walking height above a point between the soles, the upper body at half-sitting; joint limits
as bounds); `stance_problems` checks the stances at the extremes of the step limits, a right
step in the frame of the left sole (a left one mirrors): the longest step forward and backward
and the widest one (the CoM midway), the largest turn at the half-sitting stance width (the
CoM midway), and that stance with the CoM `SWAY` of the way over each sole (the preview CoM's
sway in a step: 0.62 to 0.84 measured on G1), and reports a leg joint less than `MARGIN`
inside its range. `walking_height` drafts the walking CoM height from the longest steps.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from locoman.errors import HqpError
from locoman.geometry import yaw_rotation
from locoman.hqp import Level, solve
from locoman.robots.description import SIDES
from locoman.robots.half_sitting import pose_rows
from locoman.robots.robot import WORLD_ALIGNED, Robot

MARGIN = 0.1  # [rad], the room a leg joint keeps (the damper brakes it from 0.5 rad/s there)
SWAY = 0.75  # of the way from the stance's midpoint to a sole: the CoM over it in a step
ITERATIONS = 40
TOLERANCE = 1e-6  # [m, rad], largest step at convergence
MAX_STEP = 0.2  # [rad, m], largest change of a coordinate in one iteration
REACHED = 1e-3  # [m, rad], residual of the soles and the CoM at which a stance is reached
HEIGHT_STEP = 0.01  # [m], the grid on which `walking_height` raises the CoM


def stance_margin(
    robot: Robot, right: tuple[float, float, float], com: float, height: float
) -> tuple[float, str]:
    """Smallest distance of a leg joint to its limits [rad] (and that joint) with the left
    sole at the origin, the right one at ``right`` = (x, y, yaw) [m, m, rad] in its frame,
    the CoM at ``height`` [m] above the point ``com`` of the way from the right sole to the
    left one (0.5: midway); ``-inf`` when the stance cannot be reached, NaN when its QP
    fails (the cascade cycled on G1's longest drafted step at 0.646 to 0.654 m; the
    whole-hierarchy DAQP solve then takes over)."""
    model, data = robot.model, robot.data
    targets = {
        "left": pin.SE3(np.eye(3), np.zeros(3)),
        "right": pin.SE3(yaw_rotation(right[2]), np.array([right[0], right[1], 0.0])),
    }
    point = com * targets["left"].translation + (1.0 - com) * targets["right"].translation
    c_ref = np.array([point[0], point[1], height])
    heading = yaw_rotation(0.5 * right[2])
    q = robot.half_sitting()
    q[:2] += point[:2] - robot.com(q)[:2]  # the base above the CoM's point
    rest = q.copy()
    upper_body = np.setdiff1d(np.arange(6, robot.nv), robot.group_v_indices("legs"))
    lower = np.full(robot.nv, -MAX_STEP)
    residual = np.inf
    for _ in range(ITERATIONS):
        robot.forward(q)
        rows = [
            pose_rows(
                data.oMf[robot.frame_id(robot.sole_frame(s))],
                targets[s],
                pin.getFrameJacobian(
                    model, data, robot.frame_id(robot.sole_frame(s)), WORLD_ALIGNED
                ),
            )
            for s in SIDES
        ]
        soles = Level.equality(
            np.vstack([J for J, _ in rows]), np.concatenate([e for _, e in rows])
        )
        Jb = pin.getJointJacobian(model, data, 1, WORLD_ALIGNED)[3:]
        base = Level.equality(Jb, pin.log3(heading @ data.oMi[1].rotation.T))
        e_com = c_ref - robot.com(q)
        com_level = Level.equality(robot.com_jacobian(q), e_com)
        posture = Level.equality(
            np.eye(robot.nv)[upper_body], robot.difference(q, rest)[upper_body]
        )
        lb, ub = lower.copy(), -lower
        lb[6:] = np.maximum(lb[6:], robot.lower_limits - q[7:])
        ub[6:] = np.minimum(ub[6:], robot.upper_limits - q[7:])
        try:
            dq = solve([soles, base, com_level, posture], lb=lb, ub=ub).x
        except HqpError:
            try:
                dq = solve([soles, base, com_level, posture], lb=lb, ub=ub, backend="daqp").x
            except HqpError:
                return math.nan, ""
        residual = max(
            float(np.max(np.abs(np.concatenate([e for _, e in rows])))),
            float(np.max(np.abs(e_com))),
        )
        q = robot.integrate(q, dq)
        if np.max(np.abs(dq)) < TOLERANCE:
            break
    if residual > REACHED:
        return -np.inf, ""
    legs = robot.group_v_indices("legs") - 6
    joints = q[7:][legs]
    room = np.minimum(joints - robot.lower_limits[legs], robot.upper_limits[legs] - joints)
    k = int(np.argmin(room))
    return float(room[k]), robot.actuated_joint_names[int(legs[k])]


def stance_problems(robot: Robot) -> list[str]:
    """One line per checked stance (the module docstring) that the robot's profile cannot take
    at its walking CoM height with every leg joint `MARGIN` inside its range."""
    limits, height = robot.description.step_limits, robot.description.walking.com_height
    left, right = robot.half_sitting_feet()
    stance = math.hypot(left.x - right.x, left.y - right.y)
    stances = {
        f"the longest step forward (dx {limits.dx[1]} m)": ((limits.dx[1], -stance, 0.0), 0.5),
        f"the longest step back (dx {limits.dx[0]} m)": ((limits.dx[0], -stance, 0.0), 0.5),
        f"the widest step (dy {limits.dy[1]} m)": ((0.0, -limits.dy[1], 0.0), 0.5),
        f"the largest turn (dyaw {limits.dyaw[1]} rad)": ((0.0, -stance, -limits.dyaw[1]), 0.5),
        f"the sway over the left sole ({SWAY} of the way)": ((0.0, -stance, 0.0), SWAY),
        f"the sway over the right sole ({SWAY} of the way)": ((0.0, -stance, 0.0), 1.0 - SWAY),
    }
    out = []
    for what, (step, com) in stances.items():
        room, joint = stance_margin(robot, step, com, height)
        if room == -np.inf:
            out.append(f"{what} cannot be stood at the walking CoM height {height} m")
        elif math.isnan(room):
            out.append(f"{what} at the walking CoM height {height} m: its solve failed")
        elif room < MARGIN:
            out.append(
                f"{what} at the walking CoM height {height} m leaves {joint} {room:.3f} rad from "
                f"its limit (less than {MARGIN}: the limit damper brakes it while a sole needs it)"
            )
    return out


def walking_height(robot: Robot, start: float) -> float:
    """The walking CoM height [m]: ``start``, else the lowest whole centimetre above it (up to
    the half-sitting CoM height), at which the longest steps forward and back of the profile's
    limits leave every leg joint at least the room it has at half-sitting. A lower CoM bends
    the knees and ankles more on a long step: JVRC-1 and Talos keep their half-sitting room at
    0.9 of their half-sitting CoM height, G1 (0.604 m) leaves its ankle pitch 0.044 rad.
    ``start`` when no height qualifies."""
    legs = robot.group_v_indices("legs") - 6
    q = robot.half_sitting()
    joints = q[7:][legs]
    room = float(
        np.min(np.minimum(joints - robot.lower_limits[legs], robot.upper_limits[legs] - joints))
    )
    top = float(robot.com(q)[2])
    left, right = robot.half_sitting_feet()
    stance = math.hypot(left.x - right.x, left.y - right.y)
    dx = robot.description.step_limits.dx
    height = start
    while height <= top:
        margins = [stance_margin(robot, (x, -stance, 0.0), 0.5, height)[0] for x in dx]
        if all(m >= room - REACHED for m in margins):  # NaN (a failed solve) fails
            return height
        height = round((math.floor(height / HEIGHT_STEP + 1e-9) + 1) * HEIGHT_STEP, 3)
    return start
