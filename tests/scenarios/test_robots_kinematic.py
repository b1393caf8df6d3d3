"""The ball run on the kinematic simulator for the other built-in robots (JVRC-1's is
`test_ball_kinematic.py`). G1 walks it (its fall in the first steps had three causes,
docs/robots.md: the walking height and step limits its ankles allow, the swing height, the
gaze on a robot without a neck); Talos does not yet: a strict expected failure with the
measured reason, so that the day it passes the mark must go."""

import pytest

from locoman.robots import Robot
from locoman.scenarios import run_scenario

NOT_YET = {
    "talos": "at t = 5.37 s, in the double support after the fifth step: the momentum level "
    "asks the arms for the swing leg's momentum along directions where they deliver 0.012 "
    "m^2/s per rad/s (JVRC-1 0.041), 7 rad/s beyond their 3.7 to 4.6 rad/s limits: the "
    "arms flip between their speed limits every tick and the multibody ZMP with them; "
    "passes with the momentum rows in the posture level (branch balloon, b3fb796)",
}


@pytest.mark.slow
@pytest.mark.parametrize(
    "name",
    [
        pytest.param(
            n, marks=[pytest.mark.xfail(reason=NOT_YET[n], strict=True)] if n in NOT_YET else []
        )
        for n in ("talos", "g1")
    ],
)
def test_ball_kinematic_run(name):
    result = run_scenario("ball", sim="kinematic", robot=Robot.load(name))
    assert result.success, result.reason
    assert result.task_error < 0.005
