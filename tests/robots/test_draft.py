"""`locoman robot init`: the limbs, soles, cameras and half-sitting drafted from a URDF alone,
checked against the URDFs' own facts and against physics (soles flat, CoM over the feet)."""

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from locoman.robots import BUILTIN, Robot, load_description, profile_to_toml, read_profile
from locoman.robots.check import problems
from locoman.robots.description import StepLimits
from locoman.robots.draft import BASELINE, CAMERA_PITCH, SWING_RATIO, WALK_RATIO
from locoman.robots.half_sitting import HIP_RATIO, leg_length
from locoman.robots.stances import HEIGHT_STEP, stance_margin
from locoman.robots.tree import find_limbs

HAND_EDITS = {  # beyond the extra; docs/robots.md says why
    "g1": {
        "step_limits": StepLimits(dx=(-0.159, 0.18), dy=(0.123, 0.28), dyaw=(-0.1, 0.45)),
    }
}


def _urdf_model(name: str) -> pin.Model:
    urdf = str(load_description(name).resolve_urdf())
    return pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())


def test_limbs_from_the_tree_match_the_hand_written_jvrc1_profile():
    limbs = find_limbs(_urdf_model("jvrc1"))
    d = load_description("jvrc1")
    for side in ("left", "right"):
        assert limbs.legs[side] == d.groups[f"{side}_leg"]
        assert limbs.arms[side] == d.groups[f"{side}_arm"]
    assert limbs.torso == d.groups["torso"]
    assert limbs.head == d.groups["head"]
    assert set(limbs.locked) == set(d.locked_joints)  # the fingers


@pytest.mark.parametrize(("name", "torso", "head", "locked"), [("talos", 2, 2, 2), ("g1", 3, 0, 0)])
def test_limbs_of_talos_and_g1(name, torso, head, locked):
    limbs = find_limbs(_urdf_model(name))
    assert [len(limbs.legs[s]) for s in ("left", "right")] == [6, 6]
    assert [len(limbs.arms[s]) for s in ("left", "right")] == [7, 7]
    assert (len(limbs.torso), len(limbs.head), len(limbs.locked)) == (torso, head, locked)
    for side in ("left", "right"):
        assert all(side in j for j in limbs.legs[side] + limbs.arms[side])


@pytest.mark.parametrize("name", BUILTIN)
def test_drafted_half_sitting_stands(drafts, name):
    robot = Robot(drafts[name].description)
    q = robot.half_sitting()
    soles = [robot.frame_placement(robot.sole_frame(s), q) for s in ("left", "right")]
    for M in soles:
        assert abs(M.translation[2]) < 1e-6
        np.testing.assert_allclose(M.rotation, np.eye(3), atol=1e-5)
    middle = 0.5 * (soles[0].translation + soles[1].translation)
    np.testing.assert_allclose(robot.com(q)[:2], middle[:2], atol=1e-4)
    hip = robot.description.groups["left_leg"][0]
    pin.forwardKinematics(robot.model, robot.data, q)
    hip_z = robot.data.oMi[robot.joint_id(hip)].translation[2]
    assert hip_z == pytest.approx(HIP_RATIO * leg_length(robot), abs=1e-4)
    assert np.all(q[7:] >= robot.lower_limits) and np.all(q[7:] <= robot.upper_limits)
    assert problems(robot) == []


@pytest.mark.parametrize("name", BUILTIN)
def test_drafted_stance_keeps_the_legs_vertical(drafts, name):
    """The soles stand as far apart as at the neutral configuration (straight legs): the
    sideways part of each leg's slant is zero, so the ankle's roll range is left whole for the
    CoM's sway over each foot (G1's stance under its hip pitch joints slanted the legs by 0.09
    rad of its 0.26 rad ankle roll range)."""
    robot = Robot(drafts[name].description)
    neutral = pin.neutral(robot.model)
    for side in ("left", "right"):
        leg = robot.description.groups[f"{side}_leg"]
        for q in (robot.half_sitting(), neutral):
            pin.forwardKinematics(robot.model, robot.data, q)
            base = robot.data.oMi[1]  # the third hip joint (below the hip's offsets) over the ankle
            hip, ankle = (base.actInv(robot.data.oMi[robot.joint_id(j)]) for j in (leg[2], leg[-1]))
            offset = hip.translation - ankle.translation
            assert abs(np.arctan2(offset[1], offset[2])) < 0.01, side


@pytest.mark.parametrize("name", BUILTIN)
def test_drafted_sole_touches_the_lowest_collision_points(drafts, name):
    """No collision point of the foot lies below the sole plane; some lie on it, and the
    rectangle sits within the foot's footprint."""
    from locoman.robots.collision import collision_geometry, object_points

    robot = Robot(drafts[name].description)
    q = pin.neutral(robot.model)
    geometry = collision_geometry(
        robot.model, str(robot.description.resolve_urdf()), robot.description.package_dirs()
    )
    robot.forward(q)
    sole = robot.frame_placement("left_sole", q)
    joint = robot.model.frames[robot.frame_id("left_sole")].parentJoint
    points = np.vstack(
        [object_points(o) for o in geometry.geometryObjects if o.parentJoint == joint]
    )
    world = points @ robot.data.oMi[joint].rotation.T + robot.data.oMi[joint].translation
    um = 1e-6  # the profile is written to the micrometre
    assert world[:, 2].min() == pytest.approx(sole.translation[2], abs=um)
    half = np.array([robot.description.sole.length, robot.description.sole.width]) / 2
    assert np.all(world[:, :2].min(axis=0) <= sole.translation[:2] - half + 1e-4)
    assert np.all(world[:, :2].max(axis=0) >= sole.translation[:2] + half - 1e-4)


def test_talos_sole_agrees_with_the_urdf_sole_link(drafts):
    """Talos's URDF has its own sole link, 0.107 m below the ankle: the draft finds the same
    plane from the ankle's collision mesh alone."""
    robot = Robot(drafts["talos"].description)
    q = robot.half_sitting()
    ours = robot.frame_placement("left_sole", q).translation
    theirs = robot.frame_placement("left_sole_link", q).translation
    assert ours[2] == pytest.approx(theirs[2], abs=1e-3)


def test_jvrc1_cameras_are_its_urdf_stereo_pair(drafts):
    """JVRC-1 names its cameras: the draft puts its camera frames on them, unturned (they
    already follow the OpenCV convention), 0.06 m apart, the gaze midway."""
    robot = Robot(drafts["jvrc1"].description)
    q = robot.half_sitting()
    for side, urdf_frame in (("left", "lcamera"), ("right", "rcamera")):
        ours, theirs = (
            robot.frame_placement(f"{side}_camera", q),
            robot.frame_placement(urdf_frame, q),
        )
        np.testing.assert_allclose(ours.homogeneous, theirs.homogeneous, atol=1e-6)
    gaze, dcamera = robot.frame_placement("gaze", q), robot.frame_placement("dcamera", q)
    np.testing.assert_allclose(gaze.translation, dcamera.translation, atol=1e-5)


@pytest.mark.parametrize("name", ["talos", "g1"])
def test_virtual_cameras_on_the_head_look_forward_and_down(drafts, name):
    robot = Robot(drafts[name].description)
    q = pin.neutral(robot.model)
    left, right = (robot.frame_placement(f"{s}_camera", q) for s in ("left", "right"))
    assert np.linalg.norm(left.translation - right.translation) == pytest.approx(BASELINE)
    axis = left.rotation[:, 2]
    np.testing.assert_allclose(axis, [np.cos(CAMERA_PITCH), 0.0, -np.sin(CAMERA_PITCH)], atol=1e-6)
    np.testing.assert_allclose(left.rotation[:, 0], [0.0, -1.0, 0.0], atol=1e-6)  # x right


@pytest.mark.parametrize("name", BUILTIN)
def test_draft_round_trips_and_builtin_profiles_are_drafts(drafts, name, tmp_path):
    path = tmp_path / f"{name}.toml"
    path.write_text(profile_to_toml(drafts[name].description))
    again = read_profile(path)
    assert again.half_sitting == pytest.approx(
        dict(drafts[name].description.half_sitting), abs=1e-6
    )
    if name != "jvrc1":  # talos and g1 are robot init's output plus the hand edits
        builtin = load_description(name)
        assert builtin.frames == again.frames
        assert builtin.half_sitting == pytest.approx(dict(again.half_sitting), abs=1e-6)
        assert builtin.sole == again.sole
        assert builtin.urdf_extra == "robots" and again.urdf_extra is None
        edits = HAND_EDITS.get(name, {})
        limits, walking = edits.get("step_limits", again.step_limits), again.walking
        if "com_height" in edits:
            walking = dataclasses.replace(walking, com_height=edits["com_height"])
        assert builtin.step_limits == limits and builtin.walking == walking
    d = drafts[name].description
    assert d.step_limits.dy[0] > d.sole.width


@pytest.mark.parametrize("name", BUILTIN)
def test_the_stance_is_a_step_the_limits_allow(name):
    """A step back into the half-sitting stance is within the profile's dy range (Talos's
    drafted lower bound, w + 0.08 L = 0.189 m, was wider than its 0.17 m stance)."""
    robot = Robot.load(name)
    left, right = robot.half_sitting_feet()
    lo, hi = robot.description.step_limits.dy
    assert lo <= abs(left.y - right.y) <= hi


@pytest.mark.parametrize("name", BUILTIN)
def test_swing_height_in_proportion_to_the_leg(drafts, name):
    """The swing height is `SWING_RATIO` of the leg length: JVRC-1's own 0.07 m comes back
    from its URDF, and a shorter leg lifts its foot less (G1 lifting 0.07 m fell in its
    second step, the knee and ankle bending faster)."""
    robot = Robot(drafts[name].description)
    swing = drafts[name].description.walking.swing_height
    assert swing == pytest.approx(SWING_RATIO * leg_length(robot), abs=5e-4)
    if name == "jvrc1":
        assert swing == load_description("jvrc1").walking.swing_height == 0.07


def _room_at_longest_steps(robot: Robot, height: float) -> tuple[float, float]:
    """(smallest leg-joint room at the longest steps forward and back at ``height``, that
    room at half-sitting) [rad]; NaN when a solve fails."""
    left, right = robot.half_sitting_feet()
    stance = float(np.hypot(left.x - right.x, left.y - right.y))
    dx = robot.description.step_limits.dx
    margins = [stance_margin(robot, (x, -stance, 0.0), 0.5, height)[0] for x in dx]
    legs = robot.group_v_indices("legs") - 6
    q = robot.half_sitting()[7:][legs]
    room = np.minimum(q - robot.lower_limits[legs], robot.upper_limits[legs] - q)
    return min(margins), float(room.min())


@pytest.mark.slow
@pytest.mark.parametrize("name", BUILTIN)
def test_walking_height_keeps_the_half_sitting_room_at_the_longest_steps(drafts, name):
    """The drafted walking CoM height is 0.9 of the half-sitting one unless the longest steps
    there take a leg joint nearer its limit than half-sitting does; then the first whole
    centimetre above at which they do not (G1: 0.604 m left its ankle pitch 0.044 rad, the
    joint whose damper broke its first step; 0.66 m, the height its runs were measured at)."""
    d = drafts[name].description
    robot = Robot(d)
    height = d.walking.com_height
    start = round(WALK_RATIO * float(robot.com(robot.half_sitting())[2]), 3)
    at, room = _room_at_longest_steps(robot, height)
    assert at >= room - 1e-3
    if name == "g1":
        assert height == 0.66
        below, _ = _room_at_longest_steps(robot, height - HEIGHT_STEP)
        first, _ = _room_at_longest_steps(robot, start)
        assert not below >= room - 1e-3  # NaN (a failed solve) counts as not kept
        assert first < 0.05
    else:
        assert height == start
