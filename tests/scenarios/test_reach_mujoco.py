"""The reach of a ball beside the stance foot in MuJoCo (``--placement 3``): the waist rolls
0.74 rad toward the ball. With enclosing boxes as collision shapes the chest hit the thigh, the
waist roll servo stalled at its torque limit, the left foot unloaded and the robot tipped over
once the hand moved; with the links' hulls the reach stays balanced."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.robots import Robot
from locoman.scenarios import RunResult, make_scenario, make_simulator, run


@pytest.fixture(scope="module")
def beside_the_foot() -> RunResult:
    robot = Robot()
    scenario = make_scenario("ball", placement=3)
    return run(scenario, make_simulator("mujoco", robot, scenario), sim_name="mujoco")


def _reach(result: RunResult) -> slice:
    """Trace samples after the walk's last single support."""
    walking = [i for i, support in enumerate(result.trace.support) if support != "double"]
    return slice(walking[-1] + 1, None)


def test_the_palm_reaches_the_ball_beside_the_stance_foot(beside_the_foot: RunResult) -> None:
    assert beside_the_foot.success, beside_the_foot.reason
    assert not beside_the_foot.fell
    assert beside_the_foot.task_error < 0.005


def test_the_measured_zmp_stays_inside_the_measured_support_polygon_while_reaching(
    beside_the_foot: RunResult,
) -> None:
    trace = beside_the_foot.trace
    reach = _reach(beside_the_foot)
    margin = trace.zmp_margin[reach]
    assert len(margin) > 200  # the transfer (3 s) and the hand's approach
    assert np.all(np.isfinite(margin))  # both feet keep a support polygon
    assert float(np.min(margin)) > 0.01
    assert np.any(trace.hand_active[reach])
