"""`locoman robot init`: a robot profile drafted from a URDF alone.

The limbs come from the kinematic tree (`find_limbs`). At the neutral configuration:

- **soles**: the points of each foot's collision geometry within `FACE_TOLERANCE` of the
  lowest one form its lowest flat face; the sole is their bounding rectangle (the mean of
  both feet), its frame at the rectangle's centre on the foot link, axes along the world's;
- **palms**: the centre of the bounding box of the hand (the wrist link and everything
  beyond it, collision and visual geometry), on the wrist link;
- **cameras**: two frames whose names say ``camera`` or ``eye``, on either side of the
  sagittal plane (their axes turned to the OpenCV convention, z along the optical axis,
  when their x axis looks forward); else a virtual pair `BASELINE` apart at the front of the
  top `HEAD_BAND` of the leg length of the head, looking `CAMERA_PITCH` down; the gaze
  frame midway;
- **half-sitting**: `solve_half_sitting` (knees bent to `HIP_RATIO` of the leg length);
- **step limits** scaled from the leg length L, the sole width w and the half-sitting stance
  width s (between the sole centres): dx in [-0.23 L, 0.35 L], dy in [min(w + 0.08 L,
  s cos 0.45), s + 0.15 L] (the largest turn from the stance stays allowed), dyaw in
  [-0.10, 0.45] rad (JVRC-1's limits for its L = 0.85 m, s = 0.19 m);
- **walking**: CoM height `WALK_RATIO` of the half-sitting one (knees bent on long steps),
  raised to the next whole centimetre until the longest steps leave every leg joint its
  half-sitting room (`walking_height`: G1 0.604 -> 0.66 m); the swing height `SWING_RATIO`
  of the leg length (a short leg lifting JVRC-1's 0.07 m bends its knee and ankle faster:
  G1 fell so in its second step);
- **servos**: stiff position servos scaled by the robot's mass over `REFERENCE_MASS`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from locoman.errors import RobotDescriptionError
from locoman.robots.collision import collision_geometry, object_points
from locoman.robots.description import (
    DEFAULT_SERVOS,
    SIDES,
    FrameSpec,
    RobotDescription,
    SoleGeometry,
    StepLimits,
    WalkingParams,
)
from locoman.robots.half_sitting import HIP_RATIO, leg_length, solve_half_sitting
from locoman.robots.robot import Robot
from locoman.robots.stances import walking_height
from locoman.robots.tree import Limbs, find_limbs, subtree

FACE_TOLERANCE = 0.003  # [m], points this close to the lowest one are on the sole
CAMERA_WORDS = ("camera", "eye")
BASELINE = 0.06  # [m], between virtual cameras
HEAD_BAND = 0.15  # of the leg length: the top of the head in which virtual eyes sit
CAMERA_PITCH = math.radians(30.0)  # virtual cameras look this far down
WALK_RATIO = 0.9  # walking CoM height over the half-sitting one
SWING_RATIO = 0.082  # swing height over the leg length (JVRC-1: 0.07 m for 0.85 m)
REFERENCE_MASS = 60.0  # [kg], the mass the base servo gains are for


@dataclass
class Draft:
    """A drafted description, what was found and what a person should check."""

    description: RobotDescription
    found: list[str] = field(default_factory=list)
    check: list[str] = field(default_factory=list)


class _Model:
    """The full model at the neutral configuration, with its geometry points per joint."""

    def __init__(self, urdf: Path, package_dirs: list[str]):
        try:
            self.model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
        except (RuntimeError, ValueError) as e:
            raise RobotDescriptionError(f"Pinocchio cannot load {urdf}: {e}") from e
        self.data = self.model.createData()
        pin.framesForwardKinematics(self.model, self.data, pin.neutral(self.model))
        self.points: dict[int, list[np.ndarray]] = {}
        self.visual: dict[int, list[np.ndarray]] = {}
        for obj in collision_geometry(self.model, str(urdf), package_dirs).geometryObjects:
            self.points.setdefault(int(obj.parentJoint), []).append(object_points(obj))
        try:
            visual = pin.buildGeomFromUrdf(
                self.model, str(urdf), pin.GeometryType.VISUAL, package_dirs=package_dirs
            )
            for obj in visual.geometryObjects:
                self.visual.setdefault(int(obj.parentJoint), []).append(object_points(obj))
        except (RuntimeError, ValueError, RobotDescriptionError):
            pass  # visual meshes only refine the palm; collision geometry suffices

    def jid(self, name: str) -> int:
        return int(self.model.getJointId(name))

    def world_points(self, joints: list[int], *, visual: bool = False) -> np.ndarray:
        clouds = []
        for j in joints:
            M = self.data.oMi[j]
            for p in self.points.get(j, []) + (self.visual.get(j, []) if visual else []):
                clouds.append(p @ M.rotation.T + M.translation)
        return np.vstack(clouds) if clouds else np.zeros((0, 3))

    def body(self, joint: str) -> pin.Frame:
        """The link a joint moves (its first body frame)."""
        j = self.jid(joint)
        for frame in self.model.frames:
            if frame.parentJoint == j and frame.type == pin.FrameType.BODY:
                return frame
        raise RobotDescriptionError(f"joint {joint!r} moves no link")

    def placement(self, frame: pin.Frame) -> pin.SE3:
        return self.data.oMf[self.model.getFrameId(frame.name)]

    def spec(self, parent: pin.Frame, world: pin.SE3) -> FrameSpec:
        """A frame at ``world`` (its placement at neutral) on ``parent``."""
        local = self.placement(parent).actInv(world)
        rpy = pin.rpy.matrixToRpy(local.rotation)
        clean = [0.0 if abs(v) < 1e-9 else round(float(v), 6) for v in rpy]
        return FrameSpec(
            str(parent.name),
            tuple(round(float(v), 6) for v in local.translation),  # type: ignore[arg-type]
            tuple(clean),  # type: ignore[arg-type]
        )


def _soles(m: _Model, limbs: Limbs, draft: Draft) -> tuple[dict[str, FrameSpec], SoleGeometry]:
    frames, sizes = {}, []
    for side in SIDES:
        points = m.world_points([m.jid(limbs.foot[side])])
        if len(points) == 0:
            raise RobotDescriptionError(f"the {side} foot has no collision geometry")
        low = points[points[:, 2] < points[:, 2].min() + FACE_TOLERANCE]
        lo, hi = low[:, :2].min(axis=0), low[:, :2].max(axis=0)
        centre = np.array([*(0.5 * (lo + hi)), points[:, 2].min()])
        sizes.append(hi - lo)
        frames[f"{side}_sole"] = m.spec(m.body(limbs.foot[side]), pin.SE3(np.eye(3), centre))
    length, width = (round(float(v), 4) for v in np.mean(sizes, axis=0))
    draft.found.append(
        f"soles: {length:.3f} x {width:.3f} m on {frames['left_sole'].parent} and "
        f"{frames['right_sole'].parent} (lowest face of the foot collision geometry)"
    )
    return frames, SoleGeometry(length, width)


def _palms(m: _Model, limbs: Limbs, draft: Draft) -> dict[str, FrameSpec]:
    frames = {}
    for side in SIDES:
        hand = subtree(m.model, m.jid(limbs.wrist[side]))
        points = m.world_points(hand, visual=True)
        if len(points) == 0:
            raise RobotDescriptionError(f"the {side} hand has no geometry")
        centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
        wrist = m.body(limbs.wrist[side])
        frames[f"{side}_palm"] = m.spec(wrist, pin.SE3(m.placement(wrist).rotation, centre))
    draft.found.append(f"palms: centres of the hands, on {frames['left_palm'].parent} and mirror")
    draft.check.append("the palm points (frames.*_palm): the point that should touch an object")
    return frames


def _optical(R: np.ndarray) -> np.ndarray | None:
    """The rotation that turns a camera frame (world orientation R at neutral) to the OpenCV
    convention; None when neither its z nor its x axis looks forward."""
    if R[0, 2] > 0.5:
        return np.eye(3)
    if R[0, 0] > 0.5:  # x forward, y left, z up
        return np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
    return None


def _cameras(m: _Model, limbs: Limbs, length: float, draft: Draft) -> dict[str, FrameSpec]:
    named = [
        f
        for f in m.model.frames
        if any(w in str(f.name).lower() for w in CAMERA_WORDS)
        and f.type != pin.FrameType.JOINT
        and _optical(m.placement(f).rotation) is not None
    ]
    left = max(named, key=lambda f: m.placement(f).translation[1], default=None)
    right = min(named, key=lambda f: m.placement(f).translation[1], default=None)
    if left is not None and right is not None:
        yl, yr = m.placement(left).translation[1], m.placement(right).translation[1]
        if yl > 0.005 and yr < -0.005 and abs(yl + yr) < 0.01:
            poses = {}
            for side, f in (("left", left), ("right", right)):
                M = m.placement(f)
                poses[side] = (f, pin.SE3(M.rotation @ _optical(M.rotation), M.translation))
            middle = pin.SE3(
                poses["left"][1].rotation,
                0.5 * (poses["left"][1].translation + poses["right"][1].translation),
            )
            draft.found.append(f"cameras: URDF frames {left.name} and {right.name}")
            frames = {f"{s}_camera": m.spec(f, M) for s, (f, M) in poses.items()}
            frames["gaze"] = m.spec(left, middle)
            return frames
    head = m.body(limbs.head_end)
    points = m.world_points([m.jid(limbs.head_end)])
    top = points[points[:, 2] > points[:, 2].max() - HEAD_BAND * length]
    eye = np.array([top[:, 0].max(), 0.0, top[:, 2].mean()])
    c, s = math.cos(CAMERA_PITCH), math.sin(CAMERA_PITCH)
    z = np.array([c, 0.0, -s])
    x = np.array([0.0, -1.0, 0.0])
    R = np.column_stack([x, np.cross(z, x), z])
    frames = {}
    for side, sign in (("left", 1.0), ("right", -1.0)):
        frames[f"{side}_camera"] = m.spec(
            head, pin.SE3(R, eye + np.array([0.0, sign * BASELINE / 2, 0.0]))
        )
    frames["gaze"] = m.spec(head, pin.SE3(R, eye))
    draft.found.append(
        f"cameras: none named camera or eye; a virtual pair {BASELINE} m apart on {head.name}, "
        f"looking {math.degrees(CAMERA_PITCH):.0f} deg down"
    )
    draft.check.append("the virtual cameras (frames.*_camera, camera.hfov)")
    return frames


def _installed(urdf: Path) -> tuple[str, str, tuple[str, ...]] | None:
    """(distribution, URDF path, package dirs) relative to the root of the installed
    distribution whose files hold ``urdf``, if one does."""
    from importlib import metadata

    for dist in metadata.distributions():
        root = Path(str(dist.locate_file(""))).resolve()
        if root not in urdf.parents:
            continue
        relative = urdf.relative_to(root)
        if any(Path(str(f)) == relative for f in dist.files or ()):
            parents = [str(p) for p in relative.parents]  # "." (the root) last
            return str(dist.metadata["Name"]), str(relative), tuple(parents[:-6:-1][::-1])
    return None


def draft_profile(urdf: str | Path, *, name: str | None = None) -> Draft:
    """A profile of the robot of ``urdf`` (the module docstring); package:// paths resolve
    against the folders above the URDF. A URDF that an installed distribution ships is
    named through it (``urdf.distribution``), so that the profile works on any machine."""
    urdf = Path(urdf).resolve()
    if not urdf.is_file():
        raise RobotDescriptionError(f"URDF {urdf} does not exist")
    package_dirs = [str(p) for p in urdf.parents][:6]
    m = _Model(urdf, package_dirs)
    limbs = find_limbs(m.model)
    draft = Draft(description=None)  # type: ignore[arg-type]
    draft.found.append(
        f"legs: {len(limbs.legs['left'])} joints each ({limbs.legs['left'][0]} ... "
        f"{limbs.foot['left']}); arms: {len(limbs.arms['left'])} ({limbs.arms['left'][0]} ... "
        f"{limbs.wrist['left']}); torso: {len(limbs.torso)}; head: {len(limbs.head)}"
    )
    draft.found.append(f"locked: {', '.join(limbs.locked) or 'none'}")
    frames, sole = _soles(m, limbs, draft)
    frames |= _palms(m, limbs, draft)
    groups = {f"{s}_leg": limbs.legs[s] for s in SIDES} | {f"{s}_arm": limbs.arms[s] for s in SIDES}
    groups |= {"torso": limbs.torso, "head": limbs.head}
    groups |= {"legs": limbs.legs["left"] + limbs.legs["right"]}
    groups |= {"arms": limbs.arms["left"] + limbs.arms["right"]}
    locked = {}
    for j in limbs.locked:
        jid = m.jid(j)
        lo, hi = (
            m.model.lowerPositionLimit[m.model.joints[jid].idx_q],
            m.model.upperPositionLimit[m.model.joints[jid].idx_q],
        )
        locked[j] = float(np.clip(0.0, lo, hi))
    provisional = RobotDescription(
        name=name or urdf.stem,
        urdf_package=None,
        urdf_path=str(urdf),
        package_paths=tuple(package_dirs),
        locked_joints=tuple(locked),
        locked_values=locked,
        frames=frames | {k: frames["left_sole"] for k in ("left_camera", "right_camera", "gaze")},
        sole=sole,
        half_sitting={},
        groups=groups,
        step_limits=StepLimits(dy=(sole.width + 0.01, sole.width + 0.02)),
    )
    robot = Robot(provisional)
    length = leg_length(robot)
    frames |= _cameras(m, limbs, length, draft)
    robot = Robot(dataclasses.replace(provisional, frames=frames))
    half_sitting = solve_half_sitting(robot)
    draft.found.append(
        f"half-sitting: hips at {HIP_RATIO} of the leg length {length:.3f} m, soles flat, "
        "CoM over their midpoint"
    )
    robot = Robot(dataclasses.replace(robot.description, half_sitting=half_sitting))
    left, right = robot.half_sitting_feet()
    stance = math.hypot(left.x - right.x, left.y - right.y)
    w, dyaw = sole.width, (-0.10, 0.45)
    narrowest = min(w + 0.08 * length, stance * math.cos(dyaw[1]))  # turning from the stance
    limits = StepLimits(
        dx=(round(-0.23 * length, 3), round(0.35 * length, 3)),
        dy=(round(narrowest, 3), round(stance + 0.15 * length, 3)),
        dyaw=dyaw,
    )
    com_height = float(robot.com(robot.half_sitting())[2])
    walker = Robot(dataclasses.replace(robot.description, step_limits=limits))
    low_height = round(WALK_RATIO * com_height, 3)
    walk_height = walking_height(walker, low_height)
    scale = robot.mass / REFERENCE_MASS
    servos = {
        g: dataclasses.replace(s, kp=round(s.kp * scale, 1), kv=round(s.kv * scale, 2))
        for g, s in DEFAULT_SERVOS.items()
    }
    installed = _installed(urdf)
    if installed is not None:
        distribution, path, dirs = installed
        draft.found.append(f"URDF shipped by the distribution {distribution}")
        source = {"urdf_distribution": distribution, "urdf_path": path, "package_paths": dirs}
    else:
        source = {}
    draft.description = dataclasses.replace(
        robot.description,
        **source,  # type: ignore[arg-type]
        step_limits=limits,
        walking=WalkingParams(
            com_height=walk_height,
            swing_height=round(SWING_RATIO * length, 3),
        ),
        servos=servos,
    )
    raised = (
        f" (raised from {low_height} m, {WALK_RATIO} of the half-sitting one, until the longest "
        "steps leave every leg joint its half-sitting room)"
        if walk_height != low_height
        else ""
    )
    draft.found.append(
        f"step limits from the leg length: dx {list(limits.dx)}, dy {list(limits.dy)} m; "
        f"walking CoM height {draft.description.walking.com_height} m{raised}, swing height "
        f"{draft.description.walking.swing_height} m; servos for "
        f"{robot.mass:.1f} kg"
    )
    draft.check.append("camera.hfov (1.0 rad unless set) and the servo gains for the real drives")
    return draft
