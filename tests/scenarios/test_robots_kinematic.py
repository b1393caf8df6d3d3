"""The ball run on the kinematic simulator for the other built-in robots (JVRC-1's is
`test_ball_kinematic.py`). Talos and G1 do not walk it yet: strict expected failures with the
measured reasons, so that the day they pass the marks must go."""

import pytest

from locoman.robots import Robot
from locoman.scenarios import run_scenario

NOT_YET = {
    "talos": "the multibody ZMP leaves the support polygon by 3 cm at t = 5.4 s, as the last "
    "step lands and the replanned reach starts (the pattern's ZMP stays inside)",
    "g1": "the stance ankle rolls to its 0.26 rad limit while the CoM moves over the foot "
    "(the hip roll joints sit 5 cm outside the soles) and the ZMP jumps out at t = 1.6 s",
}


@pytest.mark.slow
@pytest.mark.parametrize(
    "name",
    [pytest.param(n, marks=pytest.mark.xfail(reason=r, strict=True)) for n, r in NOT_YET.items()],
)
def test_ball_kinematic_run(name):
    result = run_scenario("ball", sim="kinematic", robot=Robot.load(name))
    assert result.success, result.reason
    assert result.task_error < 0.005
