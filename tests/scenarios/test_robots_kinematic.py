"""The ball run on the kinematic simulator for the other built-in robots (JVRC-1's is
`test_ball_kinematic.py`). G1's fall in the first steps had three causes (docs/robots.md: the
walking height and step limits its ankles allow, the swing height, the gaze on a robot without
a neck); Talos's at 5.37 s was the momentum level above the posture asking its arms for the
swing leg's momentum beyond their speed limits (fixed by the momentum rows weighted in the
posture level, docs/control.md)."""

import pytest

from locoman.robots import Robot
from locoman.scenarios import run_scenario


@pytest.mark.slow
@pytest.mark.parametrize("name", ["talos", "g1"])
def test_ball_kinematic_run(name):
    result = run_scenario("ball", sim="kinematic", robot=Robot.load(name))
    assert result.success, result.reason
    assert result.task_error < 0.005
