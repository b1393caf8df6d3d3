"""The sweep's footstep checks: a step outside the step limits and a footprint on an obstacle
are found, steps inside are not."""

from __future__ import annotations

import math

import pytest

from locoman.robots import Robot
from locoman.scenarios.ball import BallScenario
from locoman.scenarios.wall import WallScenario
from locoman.sweep.footsteps import check_footsteps


@pytest.fixture(scope="module")
def description():
    return Robot().description


def _feet(*steps):
    start = [
        {"side": "right", "x": 0.0, "y": -0.096, "yaw": 0.0},
        {"side": "left", "x": 0.0, "y": 0.096, "yaw": 0.0},
    ]
    return start + [{"side": s, "x": x, "y": y, "yaw": yaw} for s, x, y, yaw in steps]


def test_steps_inside_the_limits_pass_and_one_too_long_is_named(description):
    ok = _feet(("right", 0.25, -0.096, 0.0), ("left", 0.5, 0.096, 0.0))
    assert check_footsteps(ok, description, BallScenario()) == {
        "step_violations": [],
        "obstacle_overlaps": [],
        "foot_slips": [],
    }
    too_long = _feet(("right", 0.25, -0.096, 0.0), ("left", 0.65, 0.096, 0.0))  # dx 0.40
    (bad,) = check_footsteps(too_long, description, BallScenario())["step_violations"]
    assert bad["index"] == 3 and bad["step"][0] == pytest.approx(0.4)
    crossed = _feet(("right", 0.2, 0.15, 0.0))  # the right foot left of the left one
    assert check_footsteps(crossed, description, BallScenario())["step_violations"]


def test_a_footprint_on_the_wall_is_an_overlap(description):
    wall = WallScenario()
    on_it = _feet(("right", 0.3, -0.096, 0.0), ("left", 1.0, 0.096, 0.0))
    overlaps = check_footsteps(on_it, description, wall)["obstacle_overlaps"]
    assert [o["index"] for o in overlaps] == [3] and overlaps[0]["clearance"] < 0


def test_a_step_is_its_commanded_target_from_where_the_stance_foot_landed(description):
    # the right foot landed 4 cm out (drift): the left step commanded from it is inside the
    # limits (dy 0.26), though the left sole then landed 4 cm further out again (dy 0.34)
    landed = _feet(("right", 0.25, -0.136, 0.0), ("left", 0.5, 0.204, 0.0))
    commanded = _feet(("right", 0.25, -0.096, 0.0), ("left", 0.5, 0.124, 0.0))
    checks = check_footsteps(landed, description, BallScenario(), commanded=commanded)
    assert checks["step_violations"] == []
    (bad,) = check_footsteps(landed, description, BallScenario())["step_violations"]  # landed
    assert bad["index"] == 3 and bad["step"][1] == pytest.approx(0.34)
    # a step commanded beyond the limits from the landed stance foot is one
    planned_from_the_plan = _feet(("right", 0.25, -0.096, 0.0), ("left", 0.5, 0.2, 0.0))
    checks = check_footsteps(landed, description, BallScenario(), commanded=planned_from_the_plan)
    (bad,) = checks["step_violations"]
    assert bad["index"] == 3 and bad["step"][1] == pytest.approx(0.336)
    with pytest.raises(ValueError, match="commanded"):
        check_footsteps(landed, description, BallScenario(), commanded=commanded[:3])


def _turned(feet, dx, dy, dyaw):
    """``feet`` moved rigidly: turned by ``dyaw`` [rad] about the origin, then shifted."""
    c, s = math.cos(dyaw), math.sin(dyaw)
    return [
        {
            **f,
            "x": c * f["x"] - s * f["y"] + dx,
            "y": s * f["x"] + c * f["y"] + dy,
            "yaw": f["yaw"] + dyaw,
        }
        for f in feet
    ]


def test_a_step_is_judged_from_the_held_stance_foot_and_a_slide_is_a_slip(description):
    # the door's pull in MuJoCo (class 50): the robot slid 8 cm and turned 0.3 rad on the
    # ground after its first step's lift-off; the steps were commanded inside the limits from
    # where the controller held the feet (dy 0.22), the landed soles are the held ones moved
    held = _feet(("left", -0.1, 0.1, 0.0), ("right", -0.1, -0.12, 0.0), ("left", -0.2, 0.1, 0.0))
    slid = _turned(held[3:], 0.06, 0.05, 0.3)
    landed = held[:3] + slid
    checks = check_footsteps(landed, description, BallScenario(), commanded=held, held=held)
    assert checks["step_violations"] == []
    (slip,) = checks["foot_slips"]  # at the first landing after the slide, once
    assert slip["index"] == 3 and slip["slip"][2] == pytest.approx(0.3)
    # judged from the measured stance sole, the slide looks like a step off the limits
    assert check_footsteps(landed, description, BallScenario(), commanded=held)["step_violations"]
    # a foot held where it landed did not slip, whatever the drift put between the two
    assert check_footsteps(landed, description, BallScenario(), held=landed)["foot_slips"] == []
    with pytest.raises(ValueError, match="held"):
        check_footsteps(landed, description, BallScenario(), held=held[:3])


def test_a_foot_that_steps_twice_in_turn_is_judged_from_the_other_foot(description):
    # the first step of a turn in place after a walk's last step: the left foot lands, then
    # steps again from the same right stance foot (docs/reliability.md class 87: the MuJoCo
    # ball sweep seed 138, run 7, step 8, dy 0.3214 from the held right sole, went unchecked)
    inside = _feet(("left", 0.2, 0.1, 0.0), ("left", 0.2, 0.15, 0.2))
    assert check_footsteps(inside, description, BallScenario())["step_violations"] == []
    wide = _feet(("left", 0.2, 0.1, 0.0), ("left", 0.2, 0.25, 0.2))  # dy 0.346 from the right
    (bad,) = check_footsteps(wide, description, BallScenario())["step_violations"]
    assert bad["index"] == 3 and bad["step"][1] == pytest.approx(0.346)
    # the next step of the other foot is from the left foot's latest landing
    back = _feet(("left", 0.2, 0.1, 0.0), ("left", 0.2, 0.15, 0.0), ("right", 0.2, -0.05, 0.0))
    assert check_footsteps(back, description, BallScenario())["step_violations"] == []
