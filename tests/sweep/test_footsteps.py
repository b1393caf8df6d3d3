"""The sweep's footstep checks: a step outside the step limits and a footprint on an obstacle
are found, steps inside are not."""

from __future__ import annotations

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
