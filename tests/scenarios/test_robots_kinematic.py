"""The ball run on the kinematic simulator for the other built-in robots (JVRC-1's is
`test_ball_kinematic.py`). Talos and G1 do not walk it yet: strict expected failures with the
measured reasons, so that the day they pass the marks must go."""

import pytest

from locoman.robots import Robot
from locoman.scenarios import run_scenario

NOT_YET = {
    "talos": "at t = 5.36 s, in the double support after the fifth step (0.28 m, at its "
    "limit): the multibody ZMP swings 5 to 10 cm from one tick to the next about the shifting "
    "reference and leaves the soles by 1.1 cm",
    "g1": "at t = 1.55 s, in the first swing: the CoM sways 0.10 m toward the stance sole "
    "(0.12 m out), the pelvis 1.5 times that (the legs are 43 % of the mass) and both legs "
    "slant to the 0.26 rad ankle roll limit; the joints brake and the ZMP jumps out",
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
