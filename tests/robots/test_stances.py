"""The walk's stances at the profile's limits (`locoman.robots.stances`): the inverse
kinematics against the half-sitting posture, the physics of a lower CoM, and G1's profile
flagged where its first step braked a joint (docs/robots.md)."""

import dataclasses
import math

import numpy as np
import pytest

from locoman.robots import Robot
from locoman.robots.draft import WALK_RATIO
from locoman.robots.stances import MARGIN, stance_margin, stance_problems


def _stance(robot: Robot) -> float:
    left, right = robot.half_sitting_feet()
    return math.hypot(left.x - right.x, left.y - right.y)


def test_the_half_sitting_stance_is_solved_back_to_half_sitting():
    """Feet where half-sitting puts them and the CoM at its height over their midpoint: the
    solve must find the half-sitting legs again (the same joint margins)."""
    robot = Robot.load("jvrc1")
    q = robot.half_sitting()
    height = float(robot.com(q)[2])
    room, joint = stance_margin(robot, (0.0, -_stance(robot), 0.0), 0.5, height)
    legs = robot.group_v_indices("legs") - 6
    joints = q[7:][legs]
    expected = np.minimum(joints - robot.lower_limits[legs], robot.upper_limits[legs] - joints)
    assert room == pytest.approx(float(expected.min()), abs=2e-3)
    assert joint in robot.description.groups["legs"]


def test_a_stance_out_of_reach_is_reported():
    robot = Robot.load("jvrc1")
    room, _ = stance_margin(robot, (2.0, -_stance(robot), 0.0), 0.5, 0.78)  # 2 m stride
    assert room == -np.inf


@pytest.mark.slow
def test_g1_draft_is_flagged_where_its_first_step_braked_and_the_profile_is_not(drafts):
    """G1 drafted but walking at JVRC-1's ratio (0.9 of the half-sitting CoM height; the draft
    now raises it, `walking_height`): the longest
    step forward leaves its ankle pitch 0.04 rad from the limit, the joint whose damper broke
    its first step; a higher walking CoM leaves the ankles more room; the built-in profile
    (walking at 0.66 m, docs/robots.md) is not flagged."""
    d = drafts["g1"].description
    low_walk = round(WALK_RATIO * float(Robot(d).com(Robot(d).half_sitting())[2]), 3)
    walking = dataclasses.replace(d.walking, com_height=low_walk)
    robot = Robot(dataclasses.replace(d, walking=walking))
    lines = stance_problems(robot)
    assert any("longest step forward" in line and "ankle_pitch" in line for line in lines)
    step = (robot.description.step_limits.dx[1], -_stance(robot), 0.0)
    low = stance_margin(robot, step, 0.5, robot.description.walking.com_height)[0]
    high = stance_margin(robot, step, 0.5, robot.description.walking.com_height + 0.03)[0]
    assert low < MARGIN < high
    assert stance_problems(Robot.load("g1")) == []


@pytest.mark.slow
@pytest.mark.parametrize("name", ["jvrc1", "talos"])
def test_walking_profiles_leave_the_legs_room(name):
    assert stance_problems(Robot.load(name)) == []


@pytest.mark.slow
def test_a_failed_solve_is_a_nan_margin_not_an_error(drafts):
    """G1 drafted, its longest step (0.241 m) at 0.65 m: DAQP cycled in the cascade and the
    HqpError came out of `stance_margin` (a traceback from `robot check`); the whole-hierarchy
    DAQP solve takes over (0.2545 rad, its ankle pitch)."""
    robot = Robot(drafts["g1"].description)
    step = (robot.description.step_limits.dx[1], -_stance(robot), 0.0)
    room, _ = stance_margin(robot, step, 0.5, 0.65)
    assert 0.2 < room < 0.26
