"""A half-sitting posture found by the hierarchical QP, for a robot without one.

Priorities, highest first: both soles flat on the ground as far apart as at the neutral
configuration (the legs straight, as URDFs draw them: the leg then stands vertical under the
hip's roll joint and the ankle's roll starts at zero), centred on the origin; the base upright
and facing +x; the CoM above the midpoint of the soles; each hip (the first joint of a leg) at
`HIP_RATIO` of the leg length above the ground, which bends the knees; the joints but the legs'
at a rest posture (zero, except the arms: elbows bent forward by `ELBOW` and shoulders rolled
out by `SHOULDER_ROLL`, signs found from how each joint moves the palm). Joint limits are hard
bounds. Gauss-Newton on these levels, from the knees bent by `KNEE_START` (a straight knee is
singular).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from locoman.errors import RobotDescriptionError
from locoman.hqp import Level, solve
from locoman.robots.description import SIDES
from locoman.robots.knees import knee_joints
from locoman.robots.robot import WORLD_ALIGNED, Robot

HIP_RATIO = 0.95  # hip height over leg length (JVRC-1 0.97, Unitree's G1 stance 0.95)
ELBOW = 0.5  # [rad], elbow bend, palm forward
SHOULDER_ROLL = 0.15  # [rad], shoulder roll, palm outward
KNEE_START = 0.3  # [rad], half the knee bend the solve starts from
ITERATIONS = 60
TOLERANCE = 1e-7  # [m, rad], largest step at convergence
MAX_STEP = 0.2  # [rad, m], largest change of a coordinate in one iteration


def leg_length(robot: Robot, side: str = "left") -> float:
    """Height of the hip (first leg joint) above the sole at the neutral configuration [m]."""
    q = pin.neutral(robot.model)
    hip = robot.description.groups[f"{side}_leg"][0]
    pin.forwardKinematics(robot.model, robot.data, q)
    hip_z = robot.data.oMi[robot.joint_id(hip)].translation[2]
    return float(hip_z - robot.frame_placement(robot.sole_frame(side), q).translation[2])


def _arm_rest(robot: Robot, q: np.ndarray) -> np.ndarray:
    """``q`` with each arm's elbow bent forward and shoulder rolled outward."""
    q = q.copy()
    robot.forward(q)
    for side in SIDES:
        J = robot.frame_jacobian(robot.palm_frame(side))[:3]
        arm = robot.description.groups[f"{side}_arm"]
        outward = 1.0 if side == "left" else -1.0
        cols = {j: J[:, robot.v_index(j)] for j in arm}
        roll = max(arm[:3], key=lambda j: abs(cols[j][1]))
        elbow = max(arm[2:5], key=lambda j: abs(cols[j][0]) - abs(cols[j][1]))
        for joint, amount, axis, sign in ((roll, SHOULDER_ROLL, 1, outward), (elbow, ELBOW, 0, 1)):
            i = robot.q_index(joint)
            q[i] = np.sign(cols[joint][axis] * sign) * amount
    return robot.clip_to_limits(q)


def _axis(robot: Robot, joint: str) -> np.ndarray:
    """World axis of a revolute joint at the configuration of the last `Robot.forward`."""
    J = pin.getJointJacobian(robot.model, robot.data, robot.joint_id(joint), WORLD_ALIGNED)
    return np.asarray(J[3:, robot.v_index(joint)])


def _bent_knees(robot: Robot, q: np.ndarray) -> np.ndarray:
    """``q`` with each knee (the leg joint nearest the middle of the leg) bent by twice
    `KNEE_START` toward its wider limit, and the leg joints whose axes are parallel to it
    (hip and ankle pitch) turned back by `KNEE_START` each, so the soles stay parallel to
    the pelvis: a straight knee is singular, and the solve starts off it."""
    q = q.copy()
    for side, (knee, sign) in knee_joints(robot, q).items():  # runs `Robot.forward`
        leg = robot.description.groups[f"{side}_leg"]
        axis = {j: _axis(robot, j) for j in leg}
        bend = sign * KNEE_START
        for joint in leg:
            parallel = float(axis[joint] @ axis[knee])
            if joint == knee:
                q[robot.q_index(joint)] = 2.0 * bend
            elif abs(parallel) > 0.99:
                q[robot.q_index(joint)] = -bend * np.sign(parallel)
    return robot.clip_to_limits(q)


def pose_rows(M: pin.SE3, target: pin.SE3, J: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(J, e)``: the rows that move the frame at ``M`` to ``target`` (position, then the
    rotation vector, world axes) [m, rad]."""
    error = np.concatenate(
        [target.translation - M.translation, pin.log3(target.rotation @ M.rotation.T)]
    )
    return J, error


def solve_half_sitting(robot: Robot) -> dict[str, float]:
    """Joint angles of a half-sitting posture of ``robot`` [rad] (the module docstring);
    RobotDescriptionError when the levels cannot all be met (e.g. the knees cannot bend)."""
    model = robot.model
    q = _arm_rest(robot, pin.neutral(model))
    rest = q.copy()
    q = _bent_knees(robot, q)
    length = leg_length(robot)
    robot.forward(q)
    soles = {s: robot.data.oMf[robot.frame_id(robot.sole_frame(s))].translation for s in SIDES}
    middle = 0.5 * (soles["left"] + soles["right"])
    q[:3] -= middle  # soles on the ground, centred on the origin
    rest[:3] = q[:3]
    neutral = pin.neutral(model)
    sole_y = {s: robot.frame_placement(robot.sole_frame(s), neutral).translation[1] for s in SIDES}
    centre = 0.5 * (sole_y["left"] + sole_y["right"])
    targets = {s: pin.SE3(np.eye(3), np.array([0.0, y - centre, 0.0])) for s, y in sole_y.items()}
    upper_body = np.setdiff1d(np.arange(6, robot.nv), robot.group_v_indices("legs"))
    hips = [robot.joint_id(robot.description.groups[f"{s}_leg"][0]) for s in SIDES]
    lower = np.concatenate([np.full(6, -MAX_STEP), -np.full(robot.nv - 6, MAX_STEP)])
    upper = -lower
    for _ in range(ITERATIONS):
        robot.forward(q)
        levels = []
        for s in SIDES:
            fid = robot.frame_id(robot.sole_frame(s))
            J = pin.getFrameJacobian(model, robot.data, fid, WORLD_ALIGNED)
            levels.append(pose_rows(robot.data.oMf[fid], targets[s], J))
        soles_level = Level.equality(
            np.vstack([r[0] for r in levels]), np.concatenate([r[1] for r in levels]), name="soles"
        )
        Jc = robot.com_jacobian(q)[:2]
        com = Level.equality(Jc, -robot.com(q)[:2], name="com")
        Jh = np.array([pin.getJointJacobian(model, robot.data, h, WORLD_ALIGNED)[2] for h in hips])
        zh = np.array([robot.data.oMi[h].translation[2] for h in hips])
        hip = Level.equality(Jh, HIP_RATIO * length - zh, name="hips")
        base = robot.data.oMi[1]
        Jb = pin.getJointJacobian(model, robot.data, 1, WORLD_ALIGNED)[3:]
        upright = Level.equality(Jb, pin.log3(base.rotation.T), name="base")
        posture = Level.equality(
            np.eye(robot.nv)[upper_body], robot.difference(q, rest)[upper_body], name="posture"
        )
        lb, ub = lower.copy(), upper.copy()
        lb[6:] = np.maximum(lb[6:], robot.lower_limits - q[7:])
        ub[6:] = np.minimum(ub[6:], robot.upper_limits - q[7:])
        sol = solve([soles_level, upright, posture, hip, com], lb=lb, ub=ub)
        dq = sol.x
        q = robot.integrate(q, dq)
        if np.max(np.abs(dq)) < TOLERANCE:
            break
    robot.forward(q)
    residual = max(
        float(
            np.linalg.norm(
                pose_rows(
                    robot.data.oMf[robot.frame_id(robot.sole_frame(s))], targets[s], np.zeros(1)
                )[1]
            )
        )
        for s in SIDES
    )
    if residual > 1e-4:
        raise RobotDescriptionError(
            f"no half-sitting posture of {robot.description.name!r} puts both soles flat "
            f"(sole error {residual:.4f}); give [half_sitting] in the profile"
        )
    return {name: float(q[robot.q_index(name)]) for name in robot.actuated_joint_names}
