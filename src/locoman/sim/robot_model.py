"""The robot in a `mujoco.MjSpec`: bodies, joints and inertias of the reduced Pinocchio model,
visual meshes, collision hulls, sole boxes, servos, sites and cameras.

Names: a body is named after the URDF link its joint moves, a joint and its servo after the
Pinocchio joint (the free joint is ``root_joint``); the description's operational frames become
sites (``left_sole``, ``right_palm``, ...), the sole boxes are geoms ``left_sole``/``right_sole``,
the stereo cameras are cameras ``left_camera``/``right_camera``, and ``track`` follows the robot.
"""

from __future__ import annotations

import math
from collections import defaultdict
from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin

from locoman.errors import SimulationError
from locoman.robots import SIDES, Robot
from locoman.sim._spec import add, quat_wxyz, set_damping
from locoman.sim.meshes import VisualMesh, visual_meshes
from locoman.sim.params import ServoGains, SimParams

VISUAL_GROUP = 2
COLLISION_GROUP = 3
EXCLUDE_DEPTH = 3  # kinematic neighbours up to 3 joints apart (one spherical joint) never touch
TRACK_CAMERA = "track"
CAMERA_FRAMES = ("left_camera", "right_camera")
PALM_POINT_RADIUS = 0.005  # [m] a non-colliding sphere at each palm, for distance queries
HIDDEN_GROUP = 5

_AXES = {"RX": (1.0, 0.0, 0.0), "RY": (0.0, 1.0, 0.0), "RZ": (0.0, 0.0, 1.0)}
# MuJoCo cameras look along -z with y up; the URDF camera frames are z forward, y down
_R_CV_TO_MJ = np.diag([1.0, -1.0, -1.0])


@dataclass(frozen=True)
class RobotNames:
    """Names of the robot's elements in the compiled model.

    Attributes:
        bodies: body of each joint of the reduced model, in Pinocchio joint order (root first).
        joints: actuated joints (and their servos), in Pinocchio order.
        sole_geoms: sole box of each side.
        palm_geoms: the palm-point sphere of each side (for distance queries).
        palm_bodies: the body that carries each palm.
    """

    bodies: tuple[str, ...]
    joints: tuple[str, ...]
    sole_geoms: dict[str, str]
    palm_geoms: dict[str, str]
    palm_bodies: dict[str, str]

    @property
    def root(self) -> str:
        """The floating base body."""
        return self.bodies[0]


def robot_names(robot: Robot) -> RobotNames:
    """The names `add_robot` gives to the robot's elements."""
    bodies = _body_names(robot.model)
    palm_joints = {s: _frame_in_body(robot, robot.palm_frame(s))[0] for s in SIDES}
    return RobotNames(
        bodies=tuple(bodies[1:]),
        joints=tuple(robot.actuated_joint_names),
        sole_geoms={s: robot.sole_frame(s) for s in SIDES},
        palm_geoms={s: f"{robot.palm_frame(s)}_point" for s in SIDES},
        palm_bodies={s: bodies[palm_joints[s]] for s in SIDES},
    )


def _body_names(model: pin.Model) -> list[str]:
    """The URDF link moved by each joint (the BODY frame right after the joint frame)."""
    names = ["world"]
    for j in range(1, model.njoints):
        joint_frame = model.getFrameId(model.names[j], pin.FrameType.JOINT)
        child = [
            f.name
            for f in model.frames
            if f.type == pin.FrameType.BODY and f.parentJoint == j and f.parentFrame == joint_frame
        ]
        names.append(str(child[0]) if child else str(model.names[j]))
    return names


def _joint_axis(model: pin.Model, j: int) -> tuple[float, float, float]:
    joint = model.joints[j]
    short = joint.shortname()
    for key, axis in _AXES.items():
        if short.endswith(key) and "Unaligned" not in short:
            return axis
    if "RevoluteUnaligned" in short:
        return tuple(float(a) for a in joint.extract().axis)  # type: ignore[return-value]
    raise SimulationError(
        f"joint {model.names[j]!r} is a {short}; the MuJoCo builder handles revolute joints only"
    )


def _servo_gains(robot: Robot, params: SimParams) -> dict[str, ServoGains]:
    """Gains of each actuated joint: those of its group (the last listed group with gains wins),
    else the default."""
    gains = {name: params.servos["default"] for name in robot.actuated_joint_names}
    for group, members in robot.description.groups.items():
        if group in params.servos:
            for joint in members:
                if joint in gains:
                    gains[joint] = params.servos[group]
    return gains


def add_robot(spec: mujoco.MjSpec, robot: Robot, *, params: SimParams) -> None:
    """Add the robot to ``spec``, its base at the half-sitting pose (names: `robot_names`)."""
    model = robot.model
    body_names = _body_names(model)
    meshes_by_joint: dict[int, list[VisualMesh]] = defaultdict(list)
    for mesh in visual_meshes(robot):
        meshes_by_joint[mesh.joint].append(mesh)
    sole_joints = {s: _frame_in_body(robot, robot.sole_frame(s))[0] for s in SIDES}
    gains = _servo_gains(robot, params)
    bodies: list[mujoco.MjsBody] = [spec.worldbody]
    q0 = robot.half_sitting()
    for j in range(1, model.njoints):
        M = pin.XYZQUATToSE3(q0[:7]) if j == 1 else model.jointPlacements[j]
        inertia = model.inertias[j]
        I_com = np.asarray(inertia.inertia)
        body = add(
            bodies[model.parents[j]].add_body,
            name=body_names[j],
            pos=np.asarray(M.translation).tolist(),
            quat=quat_wxyz(np.asarray(M.rotation)),
            mass=float(inertia.mass),
            ipos=np.asarray(inertia.lever).tolist(),
            fullinertia=[
                I_com[0, 0],
                I_com[1, 1],
                I_com[2, 2],
                I_com[0, 1],
                I_com[0, 2],
                I_com[1, 2],
            ],
            explicitinertial=True,
        )
        bodies.append(body)
        name = str(model.names[j])
        if j == 1:
            body.add_freejoint().name = name
        else:
            _add_servoed_joint(spec, body, robot, j, gains[name], params)
        meshes = meshes_by_joint.get(j, [])
        _add_meshes(spec, body, meshes)
        if meshes and j not in sole_joints.values():  # a foot collides through its sole only
            _add_collision_hull(spec, body, f"{body_names[j]}_collision", meshes, params)
    names = robot_names(robot)
    _add_soles(robot, bodies, names, params)
    _add_sites(robot, bodies, names)
    _add_cameras(robot, bodies, params)
    _add_excludes(spec, model, body_names)


def _add_meshes(spec: mujoco.MjSpec, body: mujoco.MjsBody, meshes: list[VisualMesh]) -> None:
    """The visual meshes, colliding with nothing."""
    for mesh in meshes:
        add(
            spec.add_mesh,
            name=mesh.name,
            uservert=mesh.vertices.ravel().tolist(),
            userface=mesh.faces.ravel().tolist(),
        )
        add(
            body.add_geom,
            type=mujoco.mjtGeom.mjGEOM_MESH,
            meshname=mesh.name,
            rgba=list(mesh.rgba),
            contype=0,
            conaffinity=0,
            group=VISUAL_GROUP,
        )


def _add_collision_hull(
    spec: mujoco.MjSpec,
    body: mujoco.MjsBody,
    name: str,
    meshes: list[VisualMesh],
    params: SimParams,
) -> None:
    """The convex hull of all the body's meshes as its collision geom (a mesh of vertices only:
    MuJoCo collides a mesh by its convex hull), the shape the planner's self-collision task
    keeps apart (`SelfCollisionTask`). An enclosing box or capsule is much larger where a link
    tapers: the chest's box, 0.44 x 0.35 x 0.20 m, hit the thigh of a final posture rolling the
    waist 0.74 rad whose hulls were 13 cm apart, and the waist roll servo stalled at its limit."""
    add(spec.add_mesh, name=name, uservert=np.vstack([m.vertices for m in meshes]).ravel().tolist())
    add(
        body.add_geom,
        name=name,
        type=mujoco.mjtGeom.mjGEOM_MESH,
        meshname=name,
        friction=list(params.contact.friction),
        solref=list(params.contact.solref),
        solimp=list(params.contact.solimp),
        group=COLLISION_GROUP,
        rgba=[0.2, 0.6, 0.9, 0.4],
    )


def _add_servoed_joint(
    spec: mujoco.MjSpec,
    body: mujoco.MjsBody,
    robot: Robot,
    j: int,
    gains: ServoGains,
    params: SimParams,
) -> None:
    model = robot.model
    name = str(model.names[j])
    iq, iv = model.joints[j].idx_q, model.joints[j].idx_v
    joint = add(
        body.add_joint,
        name=name,
        type=mujoco.mjtJoint.mjJNT_HINGE,
        axis=list(_joint_axis(model, j)),
        range=[float(model.lowerPositionLimit[iq]), float(model.upperPositionLimit[iq])],
        limited=mujoco.mjtLimited.mjLIMITED_TRUE,
        armature=gains.armature,
    )
    set_damping(joint, gains.damping)
    servo = add(
        spec.add_actuator,
        name=name,
        target=name,
        trntype=mujoco.mjtTrn.mjTRN_JOINT,
        gaintype=mujoco.mjtGain.mjGAIN_FIXED,
        biastype=mujoco.mjtBias.mjBIAS_AFFINE,
        ctrllimited=mujoco.mjtLimited.mjLIMITED_FALSE,
    )
    servo.gainprm[0] = gains.kp
    servo.biasprm[1] = -gains.kp
    servo.biasprm[2] = -gains.kv
    if params.torque_limit_scale is not None:
        limit = float(model.effortLimit[iv]) * params.torque_limit_scale
        servo.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        servo.forcerange = [-limit, limit]


def _frame_in_body(robot: Robot, frame: str) -> tuple[int, pin.SE3]:
    f = robot.model.frames[robot.frame_id(frame)]
    return int(f.parentJoint), f.placement


def _add_soles(
    robot: Robot, bodies: list[mujoco.MjsBody], names: RobotNames, params: SimParams
) -> None:
    """Sole boxes exactly matching the sole rectangles, their bottom on the sole plane."""
    sole = robot.description.sole
    contact = params.contact
    for side in SIDES:
        frame = robot.sole_frame(side)
        j, M = _frame_in_body(robot, frame)
        centre = M.act(np.array([0.0, 0.0, contact.sole_thickness / 2.0]))
        add(
            bodies[j].add_geom,
            name=names.sole_geoms[side],
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[sole.length / 2.0, sole.width / 2.0, contact.sole_thickness / 2.0],
            pos=np.asarray(centre).tolist(),
            quat=quat_wxyz(np.asarray(M.rotation)),
            friction=list(contact.sole_friction),
            solref=list(contact.solref),
            solimp=list(contact.solimp),
            condim=3,
            group=COLLISION_GROUP,
            rgba=[0.9, 0.3, 0.2, 0.5],
        )


def _add_sites(robot: Robot, bodies: list[mujoco.MjsBody], names: RobotNames) -> None:
    """A site at each operational frame of the description, a point geom at each palm."""
    for name in robot.description.frames:
        j, M = _frame_in_body(robot, name)
        pos = np.asarray(M.translation).tolist()
        add(bodies[j].add_site, name=name, pos=pos, quat=quat_wxyz(np.asarray(M.rotation)))
    for side in SIDES:
        j, M = _frame_in_body(robot, robot.palm_frame(side))
        add(
            bodies[j].add_geom,
            name=names.palm_geoms[side],
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[PALM_POINT_RADIUS, 0.0, 0.0],
            pos=np.asarray(M.translation).tolist(),
            contype=0,
            conaffinity=0,
            group=HIDDEN_GROUP,
        )


def _look_at(eye: np.ndarray, target: np.ndarray) -> tuple[float, float, float, float]:
    """Quaternion of a MuJoCo camera at ``eye`` looking at ``target`` with z up in the world."""
    back = eye - target
    back /= np.linalg.norm(back)
    right = np.cross(np.array([0.0, 0.0, 1.0]), back)
    right /= np.linalg.norm(right)
    up = np.cross(back, right)
    return quat_wxyz(np.column_stack([right, up, back]))


def _add_cameras(robot: Robot, bodies: list[mujoco.MjsBody], params: SimParams) -> None:
    width, height = params.camera_size
    hfov = robot.description.camera_hfov
    fovy = math.degrees(2.0 * math.atan(math.tan(hfov / 2.0) * height / width))
    for name in CAMERA_FRAMES:
        j, M = _frame_in_body(robot, name)
        add(
            bodies[j].add_camera,
            name=name,
            pos=np.asarray(M.translation).tolist(),
            quat=quat_wxyz(np.asarray(M.rotation) @ _R_CV_TO_MJ),
            fovy=fovy,
            resolution=[float(width), float(height)],
        )
    eye = np.array(params.track_camera_offset)
    add(
        bodies[1].add_camera,
        name=TRACK_CAMERA,
        mode=mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM,
        pos=eye.tolist(),
        quat=_look_at(eye, np.zeros(3)),
        fovy=45.0,
    )


def _add_excludes(spec: mujoco.MjSpec, model: pin.Model, body_names: list[str]) -> None:
    """No contact between two bodies at most `EXCLUDE_DEPTH` joints below their common ancestor
    (a descendant's ancestor is itself the common one), one of them less than that: a link and
    the link beyond a spherical joint made of three revolute ones are neighbours, and so are
    the links around one parent (the chest's box and a hip roll link around the pelvis)."""
    chains = {j: _ancestors(model, j) for j in range(1, model.njoints)}
    for a in range(1, model.njoints):
        for b in range(a + 1, model.njoints):
            common = next(x for x in chains[b] if x in chains[a])
            da, db = chains[a].index(common), chains[b].index(common)
            if max(da, db) <= EXCLUDE_DEPTH and min(da, db) < EXCLUDE_DEPTH:
                add(spec.add_exclude, bodyname1=body_names[a], bodyname2=body_names[b])


def _ancestors(model: pin.Model, joint: int) -> list[int]:
    """``joint`` and its ancestors up to the universe (0), nearest first."""
    out = [joint]
    while out[-1] > 0:
        out.append(model.parents[out[-1]])
    return out
