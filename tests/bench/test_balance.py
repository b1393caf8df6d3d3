"""The balance benchmark: its walks stay within each robot's step limits, and JVRC-1's forward
walk keeps the ZMP in the soles (kinematic simulator)."""

import numpy as np
import pytest

from locoman.bench import balance
from locoman.errors import InvalidInput
from locoman.geometry import relative, stance_midpoint
from locoman.robots import BUILTIN, Robot


@pytest.mark.parametrize("name", BUILTIN)
@pytest.mark.parametrize("walk", balance.MOTIONS)
def test_walks_are_within_the_step_limits(name, walk):
    robot = Robot.load(name)
    limits = robot.description.step_limits
    left, right = robot.half_sitting_feet()
    steps = balance.footsteps(robot, balance.motion(robot, walk))
    feet = {"left": left, "right": right}
    for step in steps:
        other = feet["right" if step.side == "left" else "left"]
        d = relative(other.pose, step.pose)
        if step.side == "right":  # a right step mirrors dy and dyaw
            d[1:] = -d[1:]
        for value, (lo, hi) in zip(d, (limits.dx, limits.dy, limits.dyaw), strict=True):
            assert lo - 1e-9 <= value <= hi + 1e-9, (walk, step)
        feet[step.side] = step
    start = stance_midpoint(left.pose, right.pose)
    moved = relative(start, stance_midpoint(feet["left"].pose, feet["right"].pose))
    axis = {"forward": 0, "sideways": 1, "turning": 2}[walk]
    assert moved[axis] > 0.0, moved  # the body went that way
    if walk != "turning":  # a turn about the stance centre also moves it
        assert np.count_nonzero(np.abs(moved) > 1e-6) == 1, moved


def test_forward_walk_keeps_the_kinematic_zmp_inside(robot):
    w = balance.walk_balance(robot, "forward", sim="kinematic")
    assert w["fell"] is None
    assert w["landed"] == w["steps"] == balance.STEPS + 1  # the closing step
    assert w["inside"] >= balance.INSIDE
    assert w["min_margin"] > 0.0


def test_unknown_walk_is_refused(robot):
    with pytest.raises(InvalidInput, match="sideways"):
        balance.motion(robot, "backflip")


def test_table():
    walk = {
        "motion": "forward",
        "increments": {"dx": 0.15},
        "steps": 7,
        "landed": 7,
        "inside": 0.99,
        "min_margin": 0.012,
        "fell": None,
    }
    result = {"robot": "jvrc1", "sim": "mujoco", "load": 1.0, "inside_required": 0.95}
    result["walks"] = [walk, walk | {"motion": "turning", "inside": 0.5}]
    lines = balance.format_table(result).splitlines()
    assert lines[0].startswith("6-step walks of jvrc1 on mujoco (load 1.0)")
    assert lines[2].split() == ["forward", "dx", "0.150", "7/7", "99.0%", "1.2", "cm", "ok"]
    assert lines[3].endswith("ZMP outside too often")
